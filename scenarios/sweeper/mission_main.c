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

/* The scalar parameters, as keys of the common command line (--set,
 * --help-keys, --config); the targets are a list in the --config file. The
 * defaults are the built-in example's (example() below). */
static const fx_param_def mission_keys[] = {
    {"parking.alt_p", FX_T_DOUBLE, "600e3", 0, 100e3, 1e8, NULL, "m", "parking orbit perigee altitude"},
    {"parking.alt_a", FX_T_DOUBLE, "600e3", 0, 100e3, 1e8, NULL, "m", "parking orbit apogee altitude"},
    {"parking.i_deg", FX_T_DOUBLE, "98", 0, 0, 180, NULL, "deg", "parking orbit inclination"},
    {"parking.raan_deg", FX_T_DOUBLE, "0", 0, -360, 360, NULL, "deg", "parking orbit right ascension of the node"},
    {"parking.argp_deg", FX_T_DOUBLE, "0", 0, -360, 360, NULL, "deg", "parking orbit argument of perigee"},
    {"sweeper.dry_mass", FX_T_DOUBLE, "920", FX_P_POS, 0, 0, NULL, "kg", "sweeper mass without fuel"},
    {"sweeper.fuel", FX_T_DOUBLE, "800", FX_P_NONNEG, 0, 0, NULL, "kg", "fuel at the start"},
    {"sweeper.isp", FX_T_DOUBLE, "300", FX_P_POS, 0, 0, NULL, "s", "specific impulse"},
    {"deorbit.perigee", FX_T_DOUBLE, "200e3", 0, 0, 1e8, NULL, "m", "perigee altitude the de-orbit aims at"},
    {"deorbit.at", FX_T_STRING, "perigee", 0, 0, 0, "perigee|apogee", "", "where the de-orbit burn is"},
    {"phasing_revs", FX_T_INT, "15", 0, 1, 10000, NULL, "", "revolutions of each phasing orbit"},
    {0},
};

static const char usage_extra[] =
    "The targets are a list in the --config file (default: the built-in example):\n"
    "  targets = ( { name = \"stage-700\"; mass = 1000.0; alt_p = 700e3; alt_a = 700e3; i_deg = 98.1;\n"
    "                raan_deg = 0.5; argp_deg = 0.0; phase_deg = 30.0; }, ... );\n"
    "beside the keys above as groups (parking = { alt_p = 600e3; }; ...). Altitudes in m,\n"
    "masses in kg, isp in s, angles in degrees. Outputs in --out: mission.txt, mission.json.\n";

static void example(fx_mission_params *p)
{
    /* a 600 km sun-synchronous parking orbit and three upper stages at the
     * docs/model.md §5 altitudes, each in a slightly different plane */
    static const struct { const char *name; double alt, m, i, raan, phase; } T[] = {
        {"stage-700", 700e3, 1000, 98.1, 0.5, 30}, {"stage-800", 800e3, 1400, 98.3, 1.0, -60}, {"stage-900", 900e3, 1000, 98.4, 1.5, 90}};
    memset(p, 0, sizeof *p);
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
}

/* The keys in force into the parameters (the sweeper: 4 x 200 + 100 + 20 kg
 * dry, larger tanks than its 4 x 50 kg, which cover one de-orbit). */
static void from_keys(const fx_config *c, fx_mission_params *p)
{
    snprintf(p->parking.name, sizeof p->parking.name, "parking");
    p->parking.rp = FX_R_EARTH + fx_cfg_d(c, "parking.alt_p");
    p->parking.ra = FX_R_EARTH + fx_cfg_d(c, "parking.alt_a");
    p->parking.i = fx_cfg_d(c, "parking.i_deg") * DEG;
    p->parking.raan = fx_cfg_d(c, "parking.raan_deg") * DEG;
    p->parking.argp = fx_cfg_d(c, "parking.argp_deg") * DEG;
    p->dry = fx_cfg_d(c, "sweeper.dry_mass");
    p->fuel = fx_cfg_d(c, "sweeper.fuel");
    p->isp = fx_cfg_d(c, "sweeper.isp");
    p->rp_deorbit = FX_R_EARTH + fx_cfg_d(c, "deorbit.perigee");
    p->deorbit_at_apogee = !strcmp(fx_cfg_s(c, "deorbit.at"), "apogee");
    p->phasing_revs = fx_cfg_i(c, "phasing_revs");
}

/* ---- the targets list ---- */

/* One member of target k: typed and in range (as a key of the table would be). */
static int target_num(const config_setting_t *g, int k, const char *key, int required, double lo, double hi,
                      const char *unit, double *out, fx_err *err)
{
    const config_setting_t *s = config_setting_get_member(g, key);
    int line = s ? config_setting_source_line(s) : config_setting_source_line(g);
    if (!s) return required ? fx_errf(err, FX_EINPUT, "targets[%d].%s (line %d): missing (%s)", k, key, line, unit) : FX_OK;
    int t = config_setting_type(s);
    if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64 && t != CONFIG_TYPE_FLOAT) {
        const char *got = t == CONFIG_TYPE_STRING ? config_setting_get_string(s) : t == CONFIG_TYPE_BOOL ? (config_setting_get_bool(s) ? "true" : "false")
                        : t == CONFIG_TYPE_GROUP ? "{...}" : "[...]";
        return fx_errf(err, FX_EINPUT, "targets[%d].%s (line %d) = %s: %s where a number (%s) belongs", k, key, line, got,
                       t == CONFIG_TYPE_STRING ? "a string" : t == CONFIG_TYPE_BOOL ? "a boolean" : "a group or list", unit);
    }
    double v = t == CONFIG_TYPE_FLOAT ? config_setting_get_float(s) : (double)config_setting_get_int64(s);
    if (!isfinite(v) || v < lo || v > hi)
        return fx_errf(err, FX_EINPUT, "targets[%d].%s (line %d) = %g: must be between %g and %g (%s)", k, key, line, v, lo, hi, unit);
    *out = v;
    return FX_OK;
}

static int read_target(const config_setting_t *g, int k, fx_elements *e, fx_err *err)
{
    static const char *const keys[] = {"name", "mass", "alt_p", "alt_a", "i_deg", "raan_deg", "argp_deg", "phase_deg", NULL};
    if (!config_setting_is_group(g))
        return fx_errf(err, FX_EINPUT, "targets[%d] (line %d): must be a group { name = ...; mass = ...; ... }", k, config_setting_source_line(g));
    for (int i = 0; i < config_setting_length(g); i++) {
        const config_setting_t *m = config_setting_get_elem(g, (unsigned)i);
        int ok = 0;
        for (const char *const *kk = keys; *kk; kk++) ok |= !strcmp(config_setting_name(m), *kk);
        if (!ok) return fx_errf(err, FX_EINPUT, "targets[%d].%s (line %d): unknown key (%s, %s, %s, %s, %s, %s, %s or %s)", k,
                                config_setting_name(m), config_setting_source_line(m), keys[0], keys[1], keys[2], keys[3], keys[4], keys[5], keys[6], keys[7]);
    }
    const config_setting_t *nm = config_setting_get_member(g, "name");
    if (nm) {
        int t = config_setting_type(nm);
        if (t != CONFIG_TYPE_STRING) {
            char v[64] = "{...}";
            if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64) snprintf(v, sizeof v, "%lld", config_setting_get_int64(nm));
            else if (t == CONFIG_TYPE_FLOAT) snprintf(v, sizeof v, "%g", config_setting_get_float(nm));
            else if (t == CONFIG_TYPE_BOOL) snprintf(v, sizeof v, "%s", config_setting_get_bool(nm) ? "true" : "false");
            return fx_errf(err, FX_EINPUT, "targets[%d].name (line %d) = %s: a %s where a string belongs", k, config_setting_source_line(nm),
                           v, t == CONFIG_TYPE_BOOL ? "boolean" : t == CONFIG_TYPE_GROUP ? "group" : "number");
        }
        const char *n = config_setting_get_string(nm);
        if (!*n || strlen(n) >= sizeof e->name)
            return fx_errf(err, FX_EINPUT, "targets[%d].name = \"%s\": must have 1 to %zu characters", k, n, sizeof e->name - 1);
        snprintf(e->name, sizeof e->name, "%s", n);
    }
    double hp = 0, ha = NAN, i = 0, O = 0, w = 0, ph = 0, m = 0;
    int rc = target_num(g, k, "mass", 1, 1e-3, 1e8, "kg", &m, err);
    if (!rc) rc = target_num(g, k, "alt_p", 1, 100e3, 1e8, "m", &hp, err);
    ha = hp;
    if (!rc) rc = target_num(g, k, "alt_a", 0, hp, 1e8, "m, >= alt_p", &ha, err);
    if (!rc) rc = target_num(g, k, "i_deg", 1, 0, 180, "deg", &i, err);
    if (!rc) rc = target_num(g, k, "raan_deg", 0, -360, 360, "deg", &O, err);
    if (!rc) rc = target_num(g, k, "argp_deg", 0, -360, 360, "deg", &w, err);
    if (!rc) rc = target_num(g, k, "phase_deg", 0, -360, 360, "deg", &ph, err);
    e->rp = FX_R_EARTH + hp; e->ra = FX_R_EARTH + ha;
    e->i = i * DEG; e->raan = O * DEG; e->argp = w * DEG; e->phase = ph * DEG; e->mass = m;
    return rc;
}

static int load_targets(const char *path, fx_mission_params *p, fx_err *err)
{
    config_t c;
    config_init(&c);
    int rc = FX_OK;
    if (!fx_config_read_file(&c, path)) /* fx_config_load has read it already: only a race gets here */
        rc = fx_errf(err, FX_EINPUT, "--config %s: line %d: %s", path, config_error_line(&c), config_error_text(&c));
    config_setting_t *ts = rc ? NULL : config_lookup(&c, "targets");
    if (ts) {
        if (!config_setting_is_list(ts) && !config_setting_is_array(ts))
            rc = fx_errf(err, FX_EINPUT, "%s (line %d): targets: must be a list ( { ... }, ... )", path, config_setting_source_line(ts));
        else if (config_setting_length(ts) < 1 || config_setting_length(ts) > FX_MISSION_MAX_TARGETS)
            rc = fx_errf(err, FX_EINPUT, "%s: targets: %d targets, must be 1 to %d", path, config_setting_length(ts), FX_MISSION_MAX_TARGETS);
        else {
            memset(p->targets, 0, sizeof p->targets);
            p->ntargets = config_setting_length(ts);
            for (int k = 0; !rc && k < p->ntargets; k++) {
                snprintf(p->targets[k].name, sizeof p->targets[k].name, "target%d", k + 1);
                rc = read_target(config_setting_get_elem(ts, (unsigned)k), k, &p->targets[k], err);
            }
            if (rc) {
                char inner[sizeof err->msg];
                snprintf(inner, sizeof inner, "%s", err->msg);
                fx_errf(err, rc, "%s: %s", path, inner);
            }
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

static int close_checked(FILE *f, const char *path, fx_err *err)
{
    errno = 0;
    int bad = fflush(f) != 0 || ferror(f), e = errno;
    if (fclose(f) != 0 && !bad) { bad = 1; e = errno; }
    return bad ? fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(e ? e : EIO)) : FX_OK;
}

static int write_out(const char *dir, const fx_mission_params *p, const fx_leg *L, fx_err *err)
{
    char path[1100];
    FILE *f = fopen(fx_path(path, sizeof path, dir, "mission.txt"), "w");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    table(f, p, L);
    int rc = close_checked(f, path, err);
    if (rc) return rc;
    cJSON *o = json(p, L);
    char *s = cJSON_Print(o);
    cJSON_Delete(o);
    if (!s) return fx_errf(err, FX_ENOMEM, "mission.json: out of memory");
    f = fopen(fx_path(path, sizeof path, dir, "mission.json"), "w");
    if (!f) { free(s); return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno)); }
    fprintf(f, "%s\n", s);
    free(s);
    return close_checked(f, path, err);
}

int main(int argc, char **argv)
{
    static fx_mission_params p;
    static fx_leg legs[FX_MISSION_MAX_TARGETS];
    static fx_cli cli = {.prog = "flexode-mission", .purpose = "dv budget of a multi-target debris sweep (seed 001)",
                         .usage_extra = usage_extra, .out = "out/mission"};
    fx_config cfg = {0};
    fx_err err = {{0}};
    int rc = fx_cli_parse(&cli, argc, argv, mission_keys, &err);
    if (rc == 1) return 0;
    example(&p);
    if (!rc) rc = fx_config_init(&cfg, mission_keys, &err);
    if (!rc) cfg.foreign = "targets"; /* read below, as a list */
    if (!rc) rc = fx_cli_config(&cli, &cfg, NULL, &err);
    if (!rc && (cli.frames || cli.video)) rc = fx_errf(&err, FX_EINPUT, "--frames: flexode-mission draws no frames");
    if (!rc) from_keys(&cfg, &p);
    if (!rc && cli.config_path) rc = load_targets(cli.config_path, &p, &err);
    if (!rc && p.parking.ra < p.parking.rp)
        rc = fx_errf(&err, FX_EINPUT, "parking.alt_a = %g: below parking.alt_p = %g (m)", p.parking.ra - FX_R_EARTH, p.parking.rp - FX_R_EARTH);
    if (!rc) rc = fx_mission_run(&p, legs, &err);
    if (rc) {
        fprintf(stderr, "flexode-mission: %s\n", err.msg);
        fx_config_free(&cfg);
        return fx_exit_status(rc) == 1 ? 2 : fx_exit_status(rc);
    }
    const char *out = cli.out;
    rc = fx_outdir_prepare(cli.out, &out, &err);
    if (rc) {
        fprintf(stderr, "flexode-mission: %s\n", err.msg);
        fx_config_free(&cfg);
        return 2;
    }
    char path[1200];
    rc = write_out(out, &p, legs, &err);
    if (!rc) rc = fx_config_write(&cfg, fx_path(path, sizeof path, out, "run.cfg"),
                                  "# flexode-mission: the effective parameters (the targets are not repeated here).\n", &err);
    if (!rc) rc = fx_outdir_finish(&err);
    fx_config_free(&cfg);
    if (rc) {
        fprintf(stderr, "flexode-mission: %s\n", err.msg);
        fx_outdir_abort();
        return 1;
    }
    if (!cli.quiet) table(stdout, &p, legs);
    return 0;
}
