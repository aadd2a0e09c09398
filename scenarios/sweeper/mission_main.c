/* scenarios/sweeper/mission_main.c — flexode-mission: the seed's dv budget
 * for a sweeper going from a parking orbit through a list of debris targets
 * (orbital elements in a libconfig file, or the built-in example), with the
 * de-orbit dv of each. Writes a table (stdout and mission.txt) and
 * mission.json to --out. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <libconfig.h>

#include "cli.h"
#include "mission.h"
#include "orbit.h"

#define DEG (M_PI / 180.0)

static const char usage[] =
    "flexode-mission — dv budget of a multi-target debris sweep (seed 001)\n\n"
    "Usage: flexode-mission [--config FILE] [--out DIR] [--quiet]\n\n"
    "  --config FILE   mission file (libconfig), see docs/sweeper.md; default: the built-in example\n"
    "  --out DIR       output directory for mission.json and mission.txt (default out/mission)\n"
    "  --quiet         no table on stdout\n"
    "  --help, --version\n\n"
    "File: parking = { alt_p; alt_a; i_deg; raan_deg; argp_deg; };\n"
    "      sweeper = { dry_mass; fuel; isp; };  deorbit = { perigee; at = \"perigee\"|\"apogee\"; };\n"
    "      phasing_revs = 15;  targets = ( { name; mass; alt_p; alt_a; i_deg; raan_deg; argp_deg; phase_deg; }, ... );\n"
    "Altitudes in m, masses in kg, isp in s, angles in degrees.\n"
    "Exit status: 0 ok, 2 bad input.\n";

static void example(fx_mission_params *p)
{
    /* a 600 km sun-synchronous parking orbit and three upper stages at the
     * physics.md §5 altitudes, each in a slightly different plane */
    static const struct { const char *name; double alt, m, i, raan, phase; } T[] = {
        {"stage-700", 700e3, 1000, 98.1, 0.5, 30}, {"stage-800", 800e3, 1400, 98.3, 1.0, -60}, {"stage-900", 900e3, 1000, 98.4, 1.5, 90}};
    memset(p, 0, sizeof *p);
    snprintf(p->parking.name, sizeof p->parking.name, "parking");
    p->parking.rp = p->parking.ra = FX_R_EARTH + 600e3;
    p->parking.i = 98.0 * DEG;
    for (int k = 0; k < 3; k++) {
        fx_elements *t = &p->targets[k];
        snprintf(t->name, sizeof t->name, "%s", T[k].name);
        t->rp = t->ra = FX_R_EARTH + T[k].alt;
        t->mass = T[k].m;
        t->i = T[k].i * DEG;
        t->raan = T[k].raan * DEG;
        t->phase = T[k].phase * DEG;
    }
    p->ntargets = 3;
    p->rp_deorbit = FX_R_EARTH + 200e3;
    p->dry = 920;   /* the sweeper scenario's stack without fuel: 4 x 200 + 100 + 20 kg */
    p->fuel = 800;  /* larger tanks than its 4 x 50 kg, which cover one de-orbit */
    p->isp = 300;
    p->phasing_revs = 15; /* about a day of phasing per target */
}

/* ---- the file ---- */

static int num(const config_setting_t *g, const char *key, double *out, int required, fx_err *err)
{
    const config_setting_t *s = config_setting_get_member(g, key);
    if (!s) return required ? fx_errf(err, FX_EINPUT, "%s.%s: missing", config_setting_name(g) ? config_setting_name(g) : "target", key) : FX_OK;
    int t = config_setting_type(s);
    if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64 && t != CONFIG_TYPE_FLOAT)
        return fx_errf(err, FX_EINPUT, "%s: must be a number", key);
    *out = config_setting_get_float(s);
    if (t != CONFIG_TYPE_FLOAT) *out = (double)config_setting_get_int64(s);
    if (!isfinite(*out)) return fx_errf(err, FX_EINPUT, "%s = %g: must be finite", key, *out);
    return FX_OK;
}

static int known(const config_setting_t *g, const char *const *keys, const char *where, fx_err *err)
{
    for (int i = 0; i < config_setting_length(g); i++) {
        const char *n = config_setting_name(config_setting_get_elem(g, (unsigned)i));
        int ok = 0;
        for (const char *const *k = keys; *k; k++) ok |= n && !strcmp(n, *k);
        if (!ok) return fx_errf(err, FX_EINPUT, "%s.%s: unknown key", where, n ? n : "?");
    }
    return FX_OK;
}

static int elements(const config_setting_t *g, fx_elements *e, int target, fx_err *err)
{
    static const char *const keys[] = {"name", "mass", "alt_p", "alt_a", "i_deg", "raan_deg", "argp_deg", "phase_deg", NULL};
    const char *name = NULL;
    if (config_setting_lookup_string(g, "name", &name)) snprintf(e->name, sizeof e->name, "%s", name);
    int rc = known(g, keys, e->name, err);
    double hp = NAN, ha = NAN, i = 0, O = 0, w = 0, ph = 0, m = 0;
    if (!rc) rc = num(g, "alt_p", &hp, 1, err);
    ha = hp;
    if (!rc) rc = num(g, "alt_a", &ha, 0, err);
    if (!rc) rc = num(g, "i_deg", &i, 1, err);
    if (!rc) rc = num(g, "raan_deg", &O, 0, err);
    if (!rc) rc = num(g, "argp_deg", &w, 0, err);
    if (!rc) rc = num(g, "phase_deg", &ph, 0, err);
    if (!rc && target) rc = num(g, "mass", &m, 1, err);
    e->rp = FX_R_EARTH + hp; e->ra = FX_R_EARTH + ha;
    e->i = i * DEG; e->raan = O * DEG; e->argp = w * DEG; e->phase = ph * DEG; e->mass = m;
    return rc;
}

static int read_groups(config_t *c, fx_mission_params *p, fx_err *err)
{
    static const char *const top[] = {"parking", "sweeper", "deorbit", "phasing_revs", "targets", NULL};
    static const char *const sw[] = {"dry_mass", "fuel", "isp", NULL}, *const dk[] = {"perigee", "at", NULL};
    int rc = known(config_root_setting(c), top, "file", err);
    config_setting_t *g;
    if (!rc && (g = config_lookup(c, "parking"))) rc = elements(g, &p->parking, 0, err);
    if (!rc && (g = config_lookup(c, "sweeper"))) {
        rc = known(g, sw, "sweeper", err);
        if (!rc) rc = num(g, "dry_mass", &p->dry, 0, err);
        if (!rc) rc = num(g, "fuel", &p->fuel, 0, err);
        if (!rc) rc = num(g, "isp", &p->isp, 0, err);
    }
    if (!rc && (g = config_lookup(c, "deorbit"))) {
        double hp = p->rp_deorbit - FX_R_EARTH;
        const char *at = "perigee";
        rc = known(g, dk, "deorbit", err);
        if (!rc) rc = num(g, "perigee", &hp, 0, err);
        config_setting_lookup_string(g, "at", &at);
        if (!rc && strcmp(at, "perigee") && strcmp(at, "apogee")) rc = fx_errf(err, FX_EINPUT, "deorbit.at = %s: must be perigee or apogee", at);
        p->rp_deorbit = FX_R_EARTH + hp;
        p->deorbit_at_apogee = !strcmp(at, "apogee");
    }
    int revs;
    if (!rc && config_lookup_int(c, "phasing_revs", &revs)) p->phasing_revs = revs;
    return rc;
}

static int load(const char *path, fx_mission_params *p, fx_err *err)
{
    config_t c;
    config_init(&c);
    config_set_options(&c, CONFIG_OPTION_AUTOCONVERT);
    int rc = FX_OK;
    if (!config_read_file(&c, path)) {
        rc = config_error_type(&c) == CONFIG_ERR_FILE_IO
                 ? fx_errf(err, FX_EINPUT, "--config %s: cannot read (%s)", path, strerror(errno))
                 : fx_errf(err, FX_EINPUT, "--config %s:%d: %s", path, config_error_line(&c), config_error_text(&c));
    }
    if (!rc) rc = read_groups(&c, p, err);
    config_setting_t *ts = rc ? NULL : config_lookup(&c, "targets");
    if (!rc && ts) {
        p->ntargets = config_setting_length(ts);
        if (p->ntargets > FX_MISSION_MAX_TARGETS) rc = fx_errf(err, FX_EINPUT, "targets: more than %d", FX_MISSION_MAX_TARGETS);
        for (int k = 0; !rc && k < p->ntargets; k++) {
            snprintf(p->targets[k].name, sizeof p->targets[k].name, "target%d", k + 1);
            rc = elements(config_setting_get_elem(ts, (unsigned)k), &p->targets[k], 1, err);
        }
    }
    config_destroy(&c);
    return rc;
}

/* ---- outputs ---- */

static void table(FILE *f, const fx_mission_params *p, const fx_leg *L)
{
    fprintf(f, "%-12s %7s %7s %7s %7s %7s %7s %8s %9s %9s %9s %s\n", "target", "dv_i", "dv_H1", "dv_H2", "dv_node",
            "dv_argp", "dv_ph", "dv_leg", "dv_deorb", "fuel_kg", "left_kg", "");
    double tot = 0, totd = 0;
    for (int k = 0; k < p->ntargets; k++) {
        tot += L[k].dv_leg;
        totd += L[k].dv_deorbit;
        fprintf(f, "%-12s %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %8.2f %9.2f %9.2f %9.2f %s\n", p->targets[k].name, L[k].dv_i,
                L[k].dv_h1, L[k].dv_h2, L[k].dv_node, L[k].dv_argp, L[k].dv_ph, L[k].dv_leg, L[k].dv_deorbit,
                L[k].fuel_leg + L[k].fuel_deorbit, L[k].fuel_left, L[k].feasible ? "" : "OUT OF FUEL");
    }
    fprintf(f, "%-12s %56s %8.2f %9.2f   (m/s; dv_deorb is given to debris + sweeper together)\n", "total", "", tot, totd);
}

static cJSON *json(const fx_mission_params *p, const fx_leg *L)
{
    cJSON *o = cJSON_CreateObject(), *a = cJSON_AddArrayToObject(o, "legs");
    cJSON_AddStringToObject(o, "tool", "mission");
    cJSON_AddStringToObject(o, "version", FX_VERSION);
    cJSON_AddNumberToObject(o, "deorbit_perigee_alt", p->rp_deorbit - FX_R_EARTH);
    cJSON_AddStringToObject(o, "deorbit_at", p->deorbit_at_apogee ? "apogee" : "perigee");
    cJSON_AddNumberToObject(o, "sweeper_dry_mass", p->dry);
    cJSON_AddNumberToObject(o, "sweeper_fuel", p->fuel);
    cJSON_AddNumberToObject(o, "isp", p->isp);
    double tot = 0, fuel = 0;
    for (int k = 0; k < p->ntargets; k++) {
        cJSON *l = cJSON_CreateObject();
        cJSON_AddStringToObject(l, "target", p->targets[k].name);
        const char *names[] = {"dv_i", "dv_H1", "dv_H2", "dv_node", "dv_argp", "dv_ph", "dv_leg", "dv_deorbit", "fuel_leg", "fuel_deorbit", "fuel_left"};
        const double v[] = {L[k].dv_i, L[k].dv_h1, L[k].dv_h2, L[k].dv_node, L[k].dv_argp, L[k].dv_ph, L[k].dv_leg,
                            L[k].dv_deorbit, L[k].fuel_leg, L[k].fuel_deorbit, L[k].fuel_left};
        for (int j = 0; j < 11; j++) cJSON_AddNumberToObject(l, names[j], v[j]);
        cJSON_AddBoolToObject(l, "feasible", L[k].feasible);
        cJSON_AddItemToArray(a, l);
        tot += L[k].dv_leg + L[k].dv_deorbit;
        fuel += L[k].fuel_leg + L[k].fuel_deorbit;
    }
    cJSON_AddNumberToObject(o, "dv_total", tot);
    cJSON_AddNumberToObject(o, "fuel_total", fuel);
    cJSON_AddBoolToObject(o, "feasible", p->ntargets && L[p->ntargets - 1].feasible);
    return o;
}

static int write_out(const char *dir, const fx_mission_params *p, const fx_leg *L, fx_err *err)
{
    char path[1100];
    FILE *f = fopen(fx_path(path, sizeof path, dir, "mission.txt"), "w");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    table(f, p, L);
    fclose(f);
    cJSON *o = json(p, L);
    char *s = cJSON_Print(o);
    cJSON_Delete(o);
    f = fopen(fx_path(path, sizeof path, dir, "mission.json"), "w");
    if (!f || !s) { free(s); if (f) fclose(f); return fx_errf(err, FX_EIO, "%s: cannot write", path); }
    fprintf(f, "%s\n", s);
    free(s);
    return fclose(f) ? fx_errf(err, FX_EIO, "%s: write failed", path) : FX_OK;
}

static int args(int argc, char **argv, const char **cfg, const char **out, int *quiet, fx_err *err)
{
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) { fputs(usage, stdout); return 1; }
        if (!strcmp(o, "--version")) { printf("flexode-mission %s\n", FX_VERSION); return 1; }
        if (!strcmp(o, "--quiet")) { *quiet = 1; continue; }
        if (strcmp(o, "--config") && strcmp(o, "--out")) return fx_errf(err, FX_EINPUT, "%s: unknown option (see --help)", o);
        if (i + 1 >= argc) return fx_errf(err, FX_EINPUT, "%s: missing value", o);
        *(strcmp(o, "--config") ? out : cfg) = argv[++i];
    }
    return FX_OK;
}

int main(int argc, char **argv)
{
    static fx_mission_params p;
    static fx_leg legs[FX_MISSION_MAX_TARGETS];
    const char *cfg = NULL, *out = "out/mission";
    int quiet = 0;
    fx_err err = {{0}};
    int rc = args(argc, argv, &cfg, &out, &quiet, &err);
    if (rc == 1) return 0;
    example(&p);
    if (!rc && cfg) {
        p.ntargets = 0;
        rc = load(cfg, &p, &err);
    }
    if (!rc) rc = fx_mission_run(&p, legs, &err);
    int prepared = 0;
    if (!rc && !(rc = fx_outdir_prepare(out, &out, &err))) prepared = 1;
    if (!rc) rc = write_out(out, &p, legs, &err);
    if (!rc) rc = fx_outdir_finish(&err);
    if (rc) {
        fprintf(stderr, "flexode-mission: %s\n", err.msg);
        if (prepared) fx_outdir_abort();
        return prepared ? 1 : fx_exit_status(rc) == 1 ? 2 : fx_exit_status(rc);
    }
    if (!quiet) table(stdout, &p, legs);
    return 0;
}
