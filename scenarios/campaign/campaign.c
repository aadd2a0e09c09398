/* scenarios/campaign/campaign.c — the campaign file, the capture's
 * configuration, and the model's closed forms (docs/campaign.md). */
#include "campaign.h"

#include <errno.h>
#include <libconfig.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "orbit.h"
#include "sweeper.h"

#define DEG (M_PI / 180.0)

const fx_param_def fx_camp_keys[] = {
    {"fuel", FX_T_DOUBLE, "50", FX_P_NONNEG, 0, 0, NULL, "kg", "fuel per module at launch (flexode-sweeper's module.fuel)"},
    {"parking.altitude", FX_T_DOUBLE, "600e3", FX_P_POS, 0, 0, NULL, "m", "the sweeper's circular orbit at launch"},
    {"parking.inclination", FX_T_DOUBLE, "98", 0, 0, 180, NULL, "deg", "its inclination"},
    {"parking.raan", FX_T_DOUBLE, "0", 0, -360, 360, NULL, "deg", "its right ascension of the ascending node"},
    {"campaign.on_failure", FX_T_STRING, "skip", 0, 0, 0, "skip|abort", "", "after a failed capture: recover and go on, or stop"},
    {"campaign.reentry_altitude", FX_T_DOUBLE, "200e3", FX_P_POS, 0, 0, NULL, "m", "debris perigee the de-orbit burn aims at"},
    {"campaign.removal_tolerance", FX_T_DOUBLE, "10e3", FX_P_NONNEG, 0, 0, NULL, "m", "removed: capture ok and perigee within this of the re-entry altitude"},
    {"campaign.working_altitude", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "m", "circular orbit the sweeper recovers to (0: circularize at its apoapsis)"},
    {"campaign.phasing_revs", FX_T_INT, "15", 0, 1, 1000, NULL, "", "revolutions of each phasing orbit (flexode-mission's phasing_revs)"},
    {"campaign.deorbit_margin", FX_T_DOUBLE, "1.2", 0, 1, 10, NULL, "", "go only if fuel >= transfer + margin x the rocket-equation de-orbit fuel"},
    {"campaign.reserve", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "kg", "fuel (all modules) the campaign may not spend (the sweeper's own disposal)"},
    {"campaign.order", FX_T_STRING, "", 0, 0, 0, NULL, "", "visiting order: target numbers from 1, e.g. \"3,1,2\" (empty: as listed)"},
    {0},
};

/* A target; shape, dims, inertia, spin and offset left out keep the sweeper's. */
const fx_param_def fx_camp_target_keys[] = {
    {"name", FX_T_STRING, "", 0, 0, 0, NULL, "", "name (capture directory NN-name)"},
    {"mass", FX_T_DOUBLE, "1000", FX_P_POS, 0, 0, NULL, "kg", "debris mass (required)"},
    {"altitude", FX_T_DOUBLE, "800e3", FX_P_POS, 0, 0, NULL, "m", "its circular orbit's altitude (required)"},
    {"inclination", FX_T_DOUBLE, "98", 0, 0, 180, NULL, "deg", "inclination"},
    {"raan", FX_T_DOUBLE, "0", 0, -360, 360, NULL, "deg", "right ascension of the ascending node"},
    {"phase", FX_T_DOUBLE, "0", 0, -360, 360, NULL, "deg", "how far it leads the sweeper once the sweeper is on its orbit"},
    {"shape", FX_T_STRING, "cylinder", 0, 0, 0, "cylinder|box", "", "debris.shape"},
    {"dims", FX_T_VEC3, "0.6,1.8,0", FX_P_NONNEG, 0, 0, NULL, "m", "debris.dims (cylinder: radius, length)"},
    {"inertia", FX_T_VEC3, "0,0,0", FX_P_NONNEG, 0, 0, NULL, "kg m^2", "debris.inertia (0,0,0: solid shape)"},
    {"spin", FX_T_VEC3, "0,0.02,0", 0, 0, 0, NULL, "rad/s", "debris.spin"},
    {"offset", FX_T_VEC3, "0.3,0,0.2", 0, 0, 0, NULL, "m", "debris.offset: capture offset from the membrane centre"},
    {0},
};

/* Sweeper keys the campaign sets itself, per target or from its own keys. */
static const char *const owned[][2] = {
    {"module.fuel", "set the campaign's fuel instead"},
    {"debris.mass", "set each target's mass instead"},
    {"orbit.altitude", "set each target's altitude instead"},
    {"orbit.perigee_target", "set campaign.reentry_altitude instead"},
    {"burn.dv", "the de-orbit dv follows from campaign.reentry_altitude"},
};

/* ---- the file ---- */

static int push_set(fx_camp_input *in, const char *key, const char *val, fx_err *err)
{
    if (in->nsweeper_sets >= FX_CAMP_MAX_SETS) return fx_errf(err, FX_EINPUT, "sweeper: more than %d keys", FX_CAMP_MAX_SETS);
    size_t n = strlen(key) + strlen(val) + 2;
    char *s = malloc(n);
    if (!s) return fx_errf(err, FX_ENOMEM, "out of memory");
    snprintf(s, n, "%s=%s", key, val);
    in->sweeper_sets[in->nsweeper_sets++] = s;
    return FX_OK;
}

/* Walks a group into dotted keys: into cfg (when not NULL) or, for the
 * sweeper's group, into its assignment list. where prefixes the messages. */
static int walk(fx_camp_input *in, fx_config *cfg, const config_setting_t *g, const char *prefix, const char *where,
                const char *path, fx_err *err)
{
    for (int k = 0; k < config_setting_length(g); k++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)k);
        char key[200], text[256];
        snprintf(key, sizeof key, "%s%s%s", prefix, *prefix ? "." : "", config_setting_name(s));
        int line = config_setting_source_line(s), rc;
        if (config_setting_is_group(s)) {
            if ((rc = walk(in, cfg, s, key, where, path, err))) return rc;
            continue;
        }
        /* the campaign's and the targets' keys by their rows; the sweeper's
         * are typed when flexode-sweeper's table reads them (NULL row here) */
        char shown[260];
        snprintf(shown, sizeof shown, "%s%s", where, key);
        if ((rc = fx_config_leaf_text(s, cfg ? fx_config_def(cfg, key) : NULL, shown, text, sizeof text, err))) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            return fx_errf(err, rc, "%s (line %d): %s", path, line, inner);
        }
        rc = cfg ? fx_config_set(cfg, key, text, "config", err) : push_set(in, key, text, err);
        if (rc) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            return fx_errf(err, rc, "%s (line %d): %s%s", path, line, where, inner);
        }
    }
    return FX_OK;
}

static int read_targets(fx_camp_input *in, const config_setting_t *ts, const char *path, fx_err *err)
{
    if (!config_setting_is_list(ts) && !config_setting_is_array(ts))
        return fx_errf(err, FX_EINPUT, "%s: targets: must be a list ( { ... }, ... )", path);
    int n = config_setting_length(ts);
    if (n > FX_CAMP_MAX_TARGETS) return fx_errf(err, FX_EINPUT, "%s: targets: %d listed, at most %d", path, n, FX_CAMP_MAX_TARGETS);
    for (int k = 0; k < n; k++) {
        const config_setting_t *g = config_setting_get_elem(ts, (unsigned)k);
        int rc;
        if ((rc = fx_config_init(&in->tcfg[k], fx_camp_target_keys, err))) return rc;
        in->ntargets = k + 1;
        char where[48];
        snprintf(where, sizeof where, "targets.%d.", k + 1);
        if (!config_setting_is_group(g))
            return fx_errf(err, FX_EINPUT, "%s (line %d): targets.%d: must be a group { ... }", path, config_setting_source_line(g), k + 1);
        if ((rc = walk(in, &in->tcfg[k], g, "", where, path, err))) return rc;
    }
    return FX_OK;
}

static int read_file(fx_camp_input *in, const char *path, fx_err *err)
{
    static const fx_config_kind kind = {"", "campaign file", ": line %d", "duplicate key (each key may appear once)"};
    config_t c;
    int rc = fx_config_read(&c, path, &kind, err);
    if (rc) return rc;
    const config_setting_t *root = config_root_setting(&c);
    for (int k = 0; !rc && k < config_setting_length(root); k++) {
        const config_setting_t *s = config_setting_get_elem(root, (unsigned)k);
        const char *name = config_setting_name(s);
        if (!strcmp(name, "sweeper")) {
            if (!config_setting_is_group(s)) rc = fx_errf(err, FX_EINPUT, "%s: sweeper: must be a group { ... }", path);
            else rc = walk(in, NULL, s, "", "sweeper.", path, err);
        } else if (!strcmp(name, "sweeper_set")) {
            for (int j = 0; !rc && j < config_setting_length(s); j++) {
                const char *a = config_setting_get_string_elem(s, (unsigned)j);
                const char *eq = a ? strchr(a, '=') : NULL;
                if (!eq || eq == a) {
                    char v[300];
                    fx_config_value_text(config_setting_get_elem(s, (unsigned)j), v, sizeof v);
                    rc = fx_errf(err, FX_EINPUT, "%s: sweeper_set[%d] = %s: expected \"key=value\"", path, j, a ? a : v);
                    break;
                }
                char key[96];
                snprintf(key, sizeof key, "%.*s", (int)(eq - a), a);
                rc = push_set(in, key, eq + 1, err);
            }
        } else if (!strcmp(name, "targets")) {
            rc = read_targets(in, s, path, err);
        } else if (config_setting_is_group(s)) {
            rc = walk(in, &in->cfg, s, name, "", path, err);
        } else {
            char text[256];
            if ((rc = fx_config_leaf_text(s, fx_config_def(&in->cfg, name), name, text, sizeof text, err)) ||
                (rc = fx_config_set(&in->cfg, name, text, "config", err))) {
                char inner[sizeof err->msg];
                snprintf(inner, sizeof inner, "%s", err->msg);
                rc = fx_errf(err, rc, "%s (line %d): %s", path, config_setting_source_line(s), inner);
            }
        }
    }
    config_destroy(&c);
    return rc;
}

/* --set: sweeper.KEY=V, targets.N.KEY=V, or a campaign key. */
static int apply_set(fx_camp_input *in, const char *a, fx_err *err)
{
    const char *eq = strchr(a, '=');
    if (!eq || eq == a) return fx_errf(err, FX_EINPUT, "--set %s: expected key=value", a);
    char key[128];
    if ((size_t)(eq - a) >= sizeof key) return fx_errf(err, FX_EINPUT, "--set %s: key too long", a);
    snprintf(key, sizeof key, "%.*s", (int)(eq - a), a);
    int rc;
    if (!strncmp(key, "sweeper.", 8)) return push_set(in, key + 8, eq + 1, err);
    if (!strncmp(key, "targets.", 8)) {
        char *end;
        long n = strtol(key + 8, &end, 10);
        if (end == key + 8 || *end != '.' || n < 1 || n > in->ntargets)
            return fx_errf(err, FX_EINPUT, "--set %s: expected targets.N.key with N from 1 to %d", a, in->ntargets);
        if ((rc = fx_config_set(&in->tcfg[n - 1], end + 1, eq + 1, "set", err))) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            return fx_errf(err, rc, "--set targets.%ld.%s", n, inner);
        }
        return FX_OK;
    }
    if ((rc = fx_config_set(&in->cfg, key, eq + 1, "set", err))) {
        char inner[sizeof err->msg];
        snprintf(inner, sizeof inner, "%s", err->msg);
        return fx_errf(err, rc, "--set %s", inner);
    }
    return FX_OK;
}

static int parse_order(fx_camp_input *in, fx_err *err)
{
    const char *o = fx_cfg_s(&in->cfg, "campaign.order");
    int seen[FX_CAMP_MAX_TARGETS] = {0};
    in->norder = 0;
    if (!*o) {
        for (int k = 0; k < in->ntargets; k++) in->order[in->norder++] = k;
        return FX_OK;
    }
    const char *p = o;
    while (*p) {
        char *end;
        long n = strtol(p, &end, 10);
        if (end == p || n < 1 || n > in->ntargets || seen[n - 1] || (*end && *end != ','))
            return fx_errf(err, FX_EINPUT, "campaign.order = %s: expected distinct target numbers 1..%d separated by commas", o,
                           in->ntargets);
        seen[n - 1] = 1;
        in->order[in->norder++] = (int)n - 1;
        p = *end ? end + 1 : end;
    }
    return FX_OK;
}

static const char *origin(const fx_config *c, const char *key)
{
    for (int i = 0; i < c->n; i++)
        if (!strcmp(c->defs[i].key, key)) return c->vals[i].origin;
    return "";
}

/* Every sweeper key on its own (naming it as the campaign file does) and the
 * keys the campaign owns. */
static int check_sweeper_sets(const fx_camp_input *in, fx_err *err)
{
    fx_config c;
    int rc = fx_config_init(&c, fx_sw_keys, err);
    for (int i = 0; !rc && i < in->nsweeper_sets; i++) {
        const char *a = in->sweeper_sets[i];
        for (size_t k = 0; k < sizeof owned / sizeof *owned; k++) {
            size_t l = strlen(owned[k][0]);
            if (!strncmp(a, owned[k][0], l) && a[l] == '=')
                rc = fx_errf(err, FX_EINPUT, "sweeper.%s: the campaign sets it (%s)", a, owned[k][1]);
        }
        if (!rc && (rc = fx_config_assign(&c, a, "config", err))) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            rc = fx_errf(err, rc, "sweeper.%s", inner);
        }
    }
    fx_config_free(&c);
    return rc;
}

static int check(fx_camp_input *in, fx_err *err)
{
    if (in->ntargets < 1) return fx_errf(err, FX_EINPUT, "targets: none listed (need at least one)");
    int rc = check_sweeper_sets(in, err);
    if (rc) return rc;
    double h_re = fx_cfg_d(&in->cfg, "campaign.reentry_altitude"), h_park = fx_cfg_d(&in->cfg, "parking.altitude");
    if (h_park <= h_re)
        return fx_errf(err, FX_EINPUT, "parking.altitude = %g: must be above campaign.reentry_altitude = %g (m)", h_park, h_re);
    double h_w = fx_cfg_d(&in->cfg, "campaign.working_altitude");
    if (h_w > 0 && h_w <= h_re)
        return fx_errf(err, FX_EINPUT, "campaign.working_altitude = %g: must be 0 or above campaign.reentry_altitude = %g (m)", h_w, h_re);
    for (int k = 0; k < in->ntargets; k++) {
        const fx_config *t = &in->tcfg[k];
        if (!strcmp(origin(t, "mass"), "default")) return fx_errf(err, FX_EINPUT, "targets.%d.mass: missing (kg)", k + 1);
        if (!strcmp(origin(t, "altitude"), "default")) return fx_errf(err, FX_EINPUT, "targets.%d.altitude: missing (m)", k + 1);
        double h = fx_cfg_d(t, "altitude");
        if (h <= h_re)
            return fx_errf(err, FX_EINPUT, "targets.%d.altitude = %g: must be above campaign.reentry_altitude = %g (m)", k + 1, h, h_re);
        const char *nm = fx_cfg_s(t, "name");
        for (const char *p = nm; *p; p++)
            if (!(('a' <= *p && *p <= 'z') || ('A' <= *p && *p <= 'Z') || ('0' <= *p && *p <= '9') || *p == '-' || *p == '_' || *p == '.'))
                return fx_errf(err, FX_EINPUT, "targets.%d.name = %s: letters, digits, '-', '_' and '.' only (it names a directory)", k + 1, nm);
    }
    return parse_order(in, err);
}

int fx_camp_load(fx_camp_input *in, const char *path, const char *const *sets, int nsets, fx_err *err)
{
    memset(in, 0, sizeof *in);
    int rc = fx_config_init(&in->cfg, fx_camp_keys, err);
    if (!rc) rc = read_file(in, path, err);
    for (int i = 0; !rc && i < nsets; i++) rc = apply_set(in, sets[i], err);
    if (!rc) rc = check(in, err);
    return rc;
}

void fx_camp_free(fx_camp_input *in)
{
    fx_config_free(&in->cfg);
    for (int k = 0; k < in->ntargets; k++) fx_config_free(&in->tcfg[k]);
    for (int i = 0; i < in->nsweeper_sets; i++) free(in->sweeper_sets[i]);
    in->ntargets = in->nsweeper_sets = 0;
}

/* ---- a capture's configuration ---- */

static int set_num(fx_config *c, const char *key, double v, fx_err *err)
{
    char t[40];
    snprintf(t, sizeof t, "%.17g", v);
    return fx_config_set(c, key, t, "config", err);
}

int fx_camp_capture_config(const fx_camp_input *in, int t, double fuel, fx_config *cfg, fx_err *err)
{
    const fx_config *tc = &in->tcfg[t];
    int rc = fx_config_init(cfg, fx_sw_keys, err);
    for (int i = 0; !rc && i < in->nsweeper_sets; i++) rc = fx_config_assign(cfg, in->sweeper_sets[i], "config", err);
    static const char *const debris[][2] = {{"shape", "debris.shape"}, {"dims", "debris.dims"}, {"inertia", "debris.inertia"},
                                            {"spin", "debris.spin"}, {"offset", "debris.offset"}};
    for (size_t k = 0; !rc && k < sizeof debris / sizeof *debris; k++) {
        if (!strcmp(origin(tc, debris[k][0]), "default")) continue;
        char text[200];
        const fx_param_def *d = fx_config_def(tc, debris[k][0]);
        if (d->type == FX_T_STRING) snprintf(text, sizeof text, "%s", fx_cfg_s(tc, debris[k][0]));
        else {
            double v[3];
            fx_cfg_v3(tc, debris[k][0], v);
            snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v[0], v[1], v[2]);
        }
        rc = fx_config_set(cfg, debris[k][1], text, "config", err);
    }
    if (!rc) rc = set_num(cfg, "debris.mass", fx_cfg_d(tc, "mass"), err);
    if (!rc) rc = set_num(cfg, "orbit.altitude", fx_cfg_d(tc, "altitude"), err);
    if (!rc) rc = set_num(cfg, "orbit.perigee_target", fx_cfg_d(&in->cfg, "campaign.reentry_altitude"), err);
    if (!rc) rc = set_num(cfg, "module.fuel", fuel, err);
    if (!rc && in->duration > 0) rc = set_num(cfg, "run.duration", in->duration, err);
    if (rc) {
        char inner[sizeof err->msg];
        snprintf(inner, sizeof inner, "%s", err->msg);
        rc = fx_errf(err, rc, "targets.%d (%s): %s", t + 1, fx_cfg_s(tc, "name"), inner);
    }
    return rc;
}

/* ---- the model ---- */

void fx_camp_target_orbit(const fx_config *tc, fx_elements *e)
{
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "%s", fx_cfg_s(tc, "name"));
    e->rp = e->ra = FX_R_EARTH + fx_cfg_d(tc, "altitude");
    e->i = fx_cfg_d(tc, "inclination") * DEG;
    e->raan = fx_cfg_d(tc, "raan") * DEG;
    e->phase = fx_cfg_d(tc, "phase") * DEG;
    e->mass = fx_cfg_d(tc, "mass");
}

double fx_camp_burn_fuel(double m, double dv, double isp)
{
    if (!isfinite(isp) || dv == 0) return 0;
    return m * -expm1(-dv / (isp * FX_G0));
}

void fx_camp_elements(double mu, const double r[3], const double v[3], fx_elements *e)
{
    double h[3], ev[3], rn = fx_v3_norm(r), vr = fx_v3_dot(r, v), v2 = fx_v3_dot(v, v);
    fx_v3_cross(h, r, v);
    double hn = fx_v3_norm(h);
    /* e = ((v^2 - mu/r) r - (r.v) v) / mu */
    for (int k = 0; k < 3; k++) ev[k] = ((v2 - mu / rn) * r[k] - vr * v[k]) / mu;
    double ecc = fx_v3_norm(ev), p = hn * hn / mu;
    e->rp = p / (1 + ecc);
    e->ra = ecc < 1 ? p / (1 - ecc) : INFINITY;
    e->i = acos(fmax(-1.0, fmin(1.0, h[2] / hn)));
    double nd[3] = {-h[1], h[0], 0}, nn = hypot(nd[0], nd[1]);
    e->raan = nn > 0 ? atan2(nd[1], nd[0]) : 0;
    if (nn > 0 && ecc > 1e-12) {
        double c = fx_v3_dot(nd, ev) / (nn * ecc);
        e->argp = acos(fmax(-1.0, fmin(1.0, c)));
        if (ev[2] < 0) e->argp = 2 * M_PI - e->argp;
    } else {
        e->argp = 0;
    }
}

void fx_camp_inertial(double r0, double n, double i, double raan, double t, const double x[3], const double v[3],
                      double r[3], double va[3])
{
    fx_orbit o = {.mu = FX_MU_EARTH, .r0 = r0, .n = n, .model = FX_GRAV_HCW};
    double rp[3], vp[3];
    fx_orbit_absolute(&o, t, x, v, rp, vp); /* orbit plane = xy, node line = x */
    double ci = cos(i), si = sin(i), cO = cos(raan), sO = sin(raan);
    /* Rz(raan) Rx(i) */
    const double R[9] = {cO, -sO * ci, sO * si, sO, cO * ci, -cO * si, 0, si, ci};
    fx_m3_mul(r, R, rp);
    fx_m3_mul(va, R, vp);
}

double fx_camp_recovery_dv(double mu, double rp, double ra, double rw)
{
    double va = fx_vis_viva(mu, ra, 0.5 * (rp + ra));
    if (rw <= 0 || rw == ra) return fabs(sqrt(mu / ra) - va);
    double at = 0.5 * (rw + ra), v1 = fx_vis_viva(mu, ra, at);
    double v2 = fx_vis_viva(mu, rw, at), vc = sqrt(mu / rw);
    return fabs(v1 - va) + fabs(vc - v2);
}
