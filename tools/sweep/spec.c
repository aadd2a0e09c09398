/* tools/sweep/spec.c — reads and checks a sweep spec (libconfig).
 *
 * Every group accepts only the keys listed in its table below, so a typo is an
 * error naming the key, never a silently ignored setting. All checks happen
 * here, before anything runs (issue 6: unknown key, empty range, bad
 * distribution -> exit 2). See docs/sweep.md for the format. */
#define _XOPEN_SOURCE 700 /* realpath, mkdtemp */
#include "sweep.h"
#include "config.h"

#include <errno.h>
#include <libconfig.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const TOP_KEYS[] = {"scenario", "duration", "args", "set", "grid", "montecarlo",
                                       "collect", "outcome", "outcome_log", "fail_if", NULL};
static const char *const AXIS_KEYS[] = {"key", "template", "values", "scale", "from", "to", "n", NULL};
static const char *const MC_KEYS[] = {"seed", "draws", "keys", NULL};
static const char *const DIST_KEYS[] = {"key", "template", "dist", "min", "max", "mean", "sd",
                                        "median", "sigma", NULL};

/* The spec's own name for a setting: grid[1].scale */
static void where(char *out, size_t n, const config_setting_t *st)
{
    if (!st) { snprintf(out, n, "(spec)"); return; } /* a caller's missing setting: never a crash */
    const config_setting_t *par = config_setting_parent(st);
    char up[256] = "";
    if (par && config_setting_parent(par)) where(up, sizeof up, par);
    const char *name = config_setting_name(st);
    if (name) snprintf(out, n, "%s%s%s", up, up[0] ? "." : "", name);
    else snprintf(out, n, "%s[%d]", up, config_setting_index(st));
}

static int bad(fx_err *err, const sw_spec *s, const config_setting_t *st, const char *fmt, const char *v)
{
    char w[256];
    where(w, sizeof w, st);
    char reason[256];
    snprintf(reason, sizeof reason, fmt, v);
    return fx_errf(err, FX_EINPUT, "%s: %s%s%s", s->path, w, reason[0] == ':' ? "" : " = ", reason);
}

static int check_keys(const sw_spec *s, const config_setting_t *g, const char *const *known, fx_err *err)
{
    for (int i = 0; i < config_setting_length(g); i++) {
        const config_setting_t *c = config_setting_get_elem(g, (unsigned)i);
        int ok = 0;
        for (int k = 0; known[k] && !ok; k++) ok = strcmp(known[k], config_setting_name(c)) == 0;
        if (!ok) return bad(err, s, c, ": unknown key in the spec%s", "");
    }
    return FX_OK;
}

static int get_num(const config_setting_t *st, double *v)
{
    switch (config_setting_type(st)) {
    case CONFIG_TYPE_INT: *v = config_setting_get_int(st); return 0;
    case CONFIG_TYPE_INT64: *v = (double)config_setting_get_int64(st); return 0;
    case CONFIG_TYPE_FLOAT: *v = config_setting_get_float(st); return 0;
    default: return -1;
    }
}

/* A required (req) or optional number member of group g; stays NaN when absent. */
static int member_num(const sw_spec *s, const config_setting_t *g, const char *name, int req,
                      double *v, fx_err *err)
{
    const config_setting_t *m = config_setting_get_member(g, name);
    *v = NAN;
    if (!m) {
        if (!req) return FX_OK;
        char w[256];
        where(w, sizeof w, g);
        return fx_errf(err, FX_EINPUT, "%s: %s.%s: missing (a number)", s->path, w, name);
    }
    char txt[200];
    if (get_num(m, v) != 0 || !isfinite(*v)) return bad(err, s, m, "%s: must be a finite number", fx_config_value_text(m, txt, sizeof txt));
    return FX_OK;
}

static int member_str(const sw_spec *s, const config_setting_t *g, const char *name, char *out,
                      size_t n, fx_err *err)
{
    const config_setting_t *m = config_setting_get_member(g, name);
    if (!m) return FX_OK;
    const char *v = config_setting_get_string(m);
    if (!v) return bad(err, s, m, ": must be a string%s", "");
    if (snprintf(out, n, "%s", v) >= (int)n) return bad(err, s, m, "\"%s\": too long", v);
    return FX_OK;
}

/* A list/array of strings into a malloc'd vector. */
static int str_list(const sw_spec *s, const config_setting_t *m, char ***out, int *n, fx_err *err)
{
    if (!m) return FX_OK;
    if (!config_setting_is_aggregate(m) || config_setting_is_group(m))
        return bad(err, s, m, ": must be a list of strings such as [\"a\", \"b\"]%s", "");
    *n = config_setting_length(m);
    *out = calloc((size_t)*n + 1, sizeof **out);
    if (!*out) return FX_ENOMEM;
    for (int i = 0; i < *n; i++) {
        const config_setting_t *e = config_setting_get_elem(m, (unsigned)i);
        const char *v = config_setting_get_string(e);
        char txt[200];
        if (!v) return bad(err, s, e, "%s: must be a string", fx_config_value_text(e, txt, sizeof txt));
        if (!((*out)[i] = sw_strdup(v))) return FX_ENOMEM;
    }
    return FX_OK;
}

static int check_key_name(const sw_spec *s, const config_setting_t *g, const char *key, fx_err *err)
{
    const config_setting_t *m = config_setting_get_member(g, "key");
    if (!key[0]) {
        char w[256];
        where(w, sizeof w, g);
        return fx_errf(err, FX_EINPUT, "%s: %s.key: missing (the scenario key to vary)", s->path, w);
    }
    for (const char *c = key; *c; c++)
        if (*c == '=' || *c == ' ' || *c == '\t')
            return bad(err, s, m, "\"%s\": not a key name (no '=', spaces)", key);
    return FX_OK;
}

static int check_tmpl(const sw_spec *s, const config_setting_t *g, const char *tmpl, fx_err *err)
{
    if (!tmpl[0]) return FX_OK;
    const char *a = strstr(tmpl, "{}");
    if (!a || strstr(a + 2, "{}"))
        return bad(err, s, config_setting_get_member(g, "template"),
                   "\"%s\": must hold \"{}\" exactly once (where the value goes)", tmpl);
    return FX_OK;
}

/* values = [1, 2.5, "x"]: any mix of numbers and strings */
static int axis_values(const sw_spec *s, sw_axis *a, const config_setting_t *m, fx_err *err)
{
    if (!config_setting_is_aggregate(m) || config_setting_is_group(m))
        return bad(err, s, m, ": must be a list such as [1, 2, 3]%s", "");
    a->n = config_setting_length(m);
    if (a->n < 1) return bad(err, s, m, "[]: empty range (no values)%s", "");
    a->val = calloc((size_t)a->n, sizeof *a->val);
    a->num = calloc((size_t)a->n, sizeof *a->num);
    if (!a->val || !a->num) return FX_ENOMEM;
    for (int i = 0; i < a->n; i++) {
        const config_setting_t *e = config_setting_get_elem(m, (unsigned)i);
        const char *str = config_setting_get_string(e);
        double v;
        if (str) {
            if (snprintf(a->val[i], SW_VAL_MAX, "%s", str) >= SW_VAL_MAX)
                return bad(err, s, e, "\"%s\": too long", str);
            char *end;
            v = strtod(str, &end);
            a->num[i] = (end != str && *end == '\0') ? v : NAN;
        } else if (get_num(e, &v) == 0) {
            sw_fmt_double(a->val[i], SW_VAL_MAX, v);
            a->num[i] = v;
        } else {
            char txt[200];
            return bad(err, s, e, "%s: must be a number or a string", fx_config_value_text(e, txt, sizeof txt));
        }
    }
    return FX_OK;
}

/* scale = "linear" | "log"; from, to, n */
static int axis_range(const sw_spec *s, sw_axis *a, const config_setting_t *g, fx_err *err)
{
    char scale[32] = "";
    double from, to, n;
    int rc = member_str(s, g, "scale", scale, sizeof scale, err);
    if (!rc) rc = member_num(s, g, "from", 1, &from, err);
    if (!rc) rc = member_num(s, g, "to", 1, &to, err);
    if (!rc) rc = member_num(s, g, "n", 1, &n, err);
    if (rc) return rc;
    const config_setting_t *ms = config_setting_get_member(g, "scale");
    const config_setting_t *mn = config_setting_get_member(g, "n");
    if (!ms) return bad(err, s, g, ": from, to and n need scale = \"linear\" or \"log\"%s", "");
    if (strcmp(scale, "linear") == 0) a->range = SW_LINEAR;
    else if (strcmp(scale, "log") == 0) a->range = SW_LOG;
    else return bad(err, s, ms, "\"%s\": unknown scale (linear or log)", scale);
    char nv[32];
    sw_fmt_double(nv, sizeof nv, n);
    if (n < 1 || n != floor(n)) return bad(err, s, mn, "%s: empty range (n must be an integer >= 1)", nv);
    if (n > 1e6) return bad(err, s, mn, "%s: too many points (at most 1e6)", nv);
    if (n == 1 && from != to) return bad(err, s, mn, "%s: one point but from != to", nv);
    if (a->range == SW_LOG && (from <= 0 || to <= 0)) {
        sw_fmt_double(nv, sizeof nv, from <= 0 ? from : to);
        return bad(err, s, config_setting_get_member(g, from <= 0 ? "from" : "to"),
                   "%s: a log range needs from > 0 and to > 0", nv);
    }
    a->n = (int)n;
    a->val = calloc((size_t)a->n, sizeof *a->val);
    a->num = calloc((size_t)a->n, sizeof *a->num);
    if (!a->val || !a->num) return FX_ENOMEM;
    for (int i = 0; i < a->n; i++) {
        double f = a->n == 1 ? 0.0 : (double)i / (a->n - 1);
        double v = a->range == SW_LOG ? from * pow(to / from, f) : from + (to - from) * f;
        if (i == a->n - 1) v = to; /* exact end point, no rounding drift */
        a->num[i] = v;
        sw_fmt_double(a->val[i], SW_VAL_MAX, v);
    }
    return FX_OK;
}

static int load_axis(const sw_spec *s, sw_axis *a, const config_setting_t *g, fx_err *err)
{
    if (!config_setting_is_group(g))
        return bad(err, s, g, ": must be a group { key = \"...\"; ... }%s", "");
    int rc = check_keys(s, g, AXIS_KEYS, err);
    if (!rc) rc = member_str(s, g, "key", a->key, sizeof a->key, err);
    if (!rc) rc = check_key_name(s, g, a->key, err);
    if (!rc) rc = member_str(s, g, "template", a->tmpl, sizeof a->tmpl, err);
    if (!rc) rc = check_tmpl(s, g, a->tmpl, err);
    if (rc) return rc;
    const config_setting_t *vals = config_setting_get_member(g, "values");
    int has_range = config_setting_get_member(g, "scale") || config_setting_get_member(g, "from");
    if (vals && has_range) return bad(err, s, vals, ": give either values or scale/from/to/n, not both%s", "");
    if (vals) return axis_values(s, a, vals, err);
    if (!has_range) return bad(err, s, g, ": needs values = [...] or scale/from/to/n%s", "");
    return axis_range(s, a, g, err);
}

static int load_dist(const sw_spec *s, sw_mc_key *k, const config_setting_t *g, fx_err *err)
{
    static const char *const names[] = {"uniform", "normal", "lognormal"};
    static const char *const pa[] = {"min", "mean", "median"}, *const pb[] = {"max", "sd", "sigma"};
    char dist[32] = "";
    if (!config_setting_is_group(g)) return bad(err, s, g, ": must be a group { key = ...; dist = ...; }%s", "");
    int rc = check_keys(s, g, DIST_KEYS, err);
    if (!rc) rc = member_str(s, g, "key", k->key, sizeof k->key, err);
    if (!rc) rc = check_key_name(s, g, k->key, err);
    if (!rc) rc = member_str(s, g, "template", k->tmpl, sizeof k->tmpl, err);
    if (!rc) rc = check_tmpl(s, g, k->tmpl, err);
    if (!rc) rc = member_str(s, g, "dist", dist, sizeof dist, err);
    if (rc) return rc;
    int d = 0;
    while (d < 3 && strcmp(dist, names[d]) != 0) d++;
    if (d == 3) return bad(err, s, config_setting_get_member(g, "dist") ? config_setting_get_member(g, "dist") : g,
                           "\"%s\": bad distribution (uniform, normal or lognormal)", dist);
    k->dist = (sw_dist)d;
    for (int i = 0; i < 3; i++) /* parameters of another distribution are a mistake */
        if (i != d && ((config_setting_get_member(g, pa[i]) && strcmp(pa[i], pa[d]))
                       || (config_setting_get_member(g, pb[i]) && strcmp(pb[i], pb[d]))))
            return bad(err, s, g, ": %s takes only its own parameters", names[d]);
    if ((rc = member_num(s, g, pa[d], 1, &k->a, err)) || (rc = member_num(s, g, pb[d], 1, &k->b, err))) return rc;
    char v[32];
    sw_fmt_double(v, sizeof v, k->b);
    const config_setting_t *mb = config_setting_get_member(g, pb[d]);
    if (d == SW_UNIFORM && !(k->b > k->a)) return bad(err, s, mb, "%s: bad distribution (needs max > min)", v);
    if (d != SW_UNIFORM && !(k->b >= 0)) return bad(err, s, mb, "%s: bad distribution (must be >= 0)", v);
    sw_fmt_double(v, sizeof v, k->a);
    if (d == SW_LOGNORMAL && !(k->a > 0))
        return bad(err, s, config_setting_get_member(g, "median"), "%s: bad distribution (median must be > 0)", v);
    return FX_OK;
}

static int load_mc(sw_spec *s, const config_setting_t *g, fx_err *err)
{
    double seed, draws;
    if (!config_setting_is_group(g)) return bad(err, s, g, ": must be a group { seed; draws; keys }%s", "");
    int rc = check_keys(s, g, MC_KEYS, err);
    if (!rc) rc = member_num(s, g, "seed", 1, &seed, err);
    if (!rc) rc = member_num(s, g, "draws", 1, &draws, err);
    if (rc) return rc;
    char v[32];
    sw_fmt_double(v, sizeof v, draws);
    if (draws < 1 || draws != floor(draws) || draws > 1e7)
        return bad(err, s, config_setting_get_member(g, "draws"), "%s: must be an integer >= 1", v);
    sw_fmt_double(v, sizeof v, seed);
    if (seed < 0 || seed != floor(seed) || seed > 4294967295.0)
        return bad(err, s, config_setting_get_member(g, "seed"), "%s: must be an integer in [0, 2^32)", v);
    s->draws = (int)draws;
    s->seed = (unsigned long)seed;
    const config_setting_t *keys = config_setting_get_member(g, "keys");
    if (!keys || !config_setting_is_list(keys) || config_setting_length(keys) < 1)
        return bad(err, s, keys ? keys : g, ": needs keys = ( { key = ...; dist = ...; }, ... )%s", "");
    s->nmc = config_setting_length(keys);
    if (!(s->mc = calloc((size_t)s->nmc, sizeof *s->mc))) return FX_ENOMEM;
    for (int i = 0; i < s->nmc && !rc; i++) rc = load_dist(s, &s->mc[i], config_setting_get_elem(keys, (unsigned)i), err);
    return rc;
}

static int load_grid(sw_spec *s, const config_setting_t *g, fx_err *err)
{
    if (!config_setting_is_list(g) || config_setting_length(g) < 1)
        return bad(err, s, g, ": must be a non-empty list ( { key = ...; ... }, ... )%s", "");
    s->naxes = config_setting_length(g);
    if (!(s->axes = calloc((size_t)s->naxes, sizeof *s->axes))) return FX_ENOMEM;
    int rc = FX_OK;
    for (int i = 0; i < s->naxes && !rc; i++) rc = load_axis(s, &s->axes[i], config_setting_get_elem(g, (unsigned)i), err);
    return rc;
}

/* Bare name: beside this executable (build/bin), then $PATH; with a '/':
 * relative to the spec's directory. */
static int find_exe(char *out, size_t n, const char *name, const char *spec_path)
{
    char cand[SW_PATH_MAX];
    if (name[0] == '/') snprintf(cand, sizeof cand, "%s", name);
    else if (strchr(name, '/')) {
        const char *slash = strrchr(spec_path, '/');
        int dl = slash ? (int)(slash - spec_path) : 1;
        snprintf(cand, sizeof cand, "%.*s/%s", dl, slash ? spec_path : ".", name);
    } else {
        char self[SW_PATH_MAX];
        ssize_t l = readlink("/proc/self/exe", self, sizeof self - 1);
        if (l > 0) {
            self[l] = '\0';
            *strrchr(self, '/') = '\0';
            if (sw_join(cand, sizeof cand, self, name) != 0) cand[0] = '\0';
        }
        if (l <= 0 || access(cand, X_OK) != 0) {
            const char *path = getenv("PATH");
            for (const char *p = path; p && *p;) {
                size_t dl = strcspn(p, ":");
                snprintf(cand, sizeof cand, "%.*s/%s", (int)dl, p, name);
                if (access(cand, X_OK) == 0) break;
                p += dl + (p[dl] == ':');
            }
        }
    }
    char *r = realpath(cand, NULL);
    snprintf(out, n, "%s", r ? r : cand);
    free(r);
    return access(out, X_OK) == 0 ? 0 : -1;
}

static int load_scenario(sw_spec *s, const config_t *cf, const char *override, int check_exe, fx_err *err)
{
    const char *name = override;
    config_setting_t *m = config_lookup(cf, "scenario");
    if (!name) {
        if (!m) return fx_errf(err, FX_EINPUT, "%s: scenario: missing (the scenario executable)", s->path);
        if (!(name = config_setting_get_string(m))) return bad(err, s, m, ": must be a string%s", "");
    }
    if (override && override[0] != '/') { /* relative to the working directory */
        char *r = realpath(override, NULL);
        snprintf(s->scenario, sizeof s->scenario, "%s", r ? r : override);
        free(r);
        if (!check_exe || access(s->scenario, X_OK) == 0) return FX_OK;
    } else if (find_exe(s->scenario, sizeof s->scenario, name, s->path) == 0 || !check_exe) {
        return FX_OK;
    }
    return fx_errf(err, FX_EINPUT, "%s: scenario = \"%s\": not an executable (looked for %s)",
                   override ? "--scenario" : s->path, name, s->scenario);
}

static int load_outputs(sw_spec *s, const config_t *cf, fx_err *err)
{
    config_setting_t *m = config_lookup(cf, "collect");
    int rc = str_list(s, m, &s->collect, &s->ncollect, err);
    if (rc) return rc;
    if (s->ncollect < 1)
        return fx_errf(err, FX_EINPUT, "%s: collect: missing or empty (summary.json outputs, e.g. [\"max_abs_q\"])", s->path);
    for (int i = 0; i < s->ncollect; i++) {
        fx_err e2;
        if (sw_ref_check(s->collect[i], &e2))
            return fx_errf(err, FX_EINPUT, "%s: collect[%d] = \"%s\": %s", s->path, i, s->collect[i], e2.msg);
    }
    const config_setting_t *root = config_root_setting(cf);
    if ((rc = member_str(s, root, "outcome", s->outcome, sizeof s->outcome, err))) return rc;
    if (!s->outcome[0]) snprintf(s->outcome, sizeof s->outcome, "%s", s->collect[0]);
    int found = 0;
    for (int i = 0; i < s->ncollect; i++) found |= strcmp(s->collect[i], s->outcome) == 0;
    if (!found) return bad(err, s, config_lookup(cf, "outcome"), "\"%s\": not one of the collect entries", s->outcome);
    if ((m = config_lookup(cf, "outcome_log"))) {
        if (config_setting_type(m) != CONFIG_TYPE_BOOL) return bad(err, s, m, ": must be true or false%s", "");
        s->outcome_log = config_setting_get_bool(m);
    }
    if ((rc = member_str(s, root, "fail_if", s->fail_if, sizeof s->fail_if, err))) return rc;
    if (s->fail_if[0]) {
        sw_expr *e = NULL;
        fx_err e2;
        rc = sw_expr_parse(&e, s->fail_if, &e2);
        sw_expr_free(e);
        if (rc) return fx_errf(err, FX_EINPUT, "%s: fail_if = \"%s\": %s", s->path, s->fail_if, e2.msg);
    }
    return FX_OK;
}

/* The same key twice would make the later --set silently win. */
static int check_unique(const sw_spec *s, fx_err *err)
{
    int n = s->naxes + s->nmc;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            const char *a = i < s->naxes ? s->axes[i].key : s->mc[i - s->naxes].key;
            const char *b = j < s->naxes ? s->axes[j].key : s->mc[j - s->naxes].key;
            if (strcmp(a, b) == 0)
                return fx_errf(err, FX_EINPUT, "%s: key \"%s\" is swept twice (grid and montecarlo keys must differ)", s->path, a);
        }
    double total = s->draws > 0 ? s->draws : 1;
    for (int i = 0; i < s->naxes; i++) total *= s->axes[i].n;
    if (total > 1e7) return fx_errf(err, FX_EINPUT, "%s: %.3g points: too many (at most 1e7)", s->path, total);
    return FX_OK;
}

static int load_top(sw_spec *s, const config_t *cf, fx_err *err)
{
    const config_setting_t *root = config_root_setting(cf);
    int rc = check_keys(s, root, TOP_KEYS, err);
    if (!rc) rc = member_num(s, root, "duration", 0, &s->duration, err);
    if (!rc && config_lookup(cf, "duration") && !(s->duration > 0))
    {
        char txt[200];
        rc = bad(err, s, config_lookup(cf, "duration"), "%s: must be > 0 (s)", fx_config_value_text(config_lookup(cf, "duration"), txt, sizeof txt));
    }
    if (!rc) rc = str_list(s, config_lookup(cf, "args"), &s->args, &s->nargs, err);
    if (!rc) rc = str_list(s, config_lookup(cf, "set"), &s->set, &s->nset, err);
    for (int i = 0; !rc && i < s->nset; i++)
        if (!strchr(s->set[i], '=') || s->set[i][0] == '=')
            rc = bad(err, s, config_setting_get_elem(config_lookup(cf, "set"), (unsigned)i),
                     "\"%s\": must read key=value", s->set[i]);
    config_setting_t *g = config_lookup(cf, "grid");
    if (!rc && g) rc = load_grid(s, g, err);
    if (!rc && (g = config_lookup(cf, "montecarlo"))) rc = load_mc(s, g, err);
    if (!rc && s->naxes == 0 && s->nmc == 0)
        rc = fx_errf(err, FX_EINPUT, "%s: nothing to sweep: give grid = (...) or montecarlo = {...}", s->path);
    return rc;
}

int sw_spec_load(sw_spec *s, const char *path, const char *scenario_override, int check_exe, fx_err *err)
{
    config_t cf;
    memset(s, 0, sizeof *s);
    s->duration = NAN;
    snprintf(s->path, sizeof s->path, "%s", path);
    config_init(&cf);
    int rc;
    if (!fx_config_read_file(&cf, path)) {
        if (config_error_type(&cf) == CONFIG_ERR_FILE_IO)
            rc = fx_errf(err, FX_EINPUT, "%s: cannot read: %s", path, strerror(errno));
        else
            rc = fx_errf(err, FX_EINPUT, "%s:%d: %s", path, config_error_line(&cf), config_error_text(&cf));
        goto out_config;
    }
    rc = load_top(s, &cf, err);
    if (!rc) rc = load_outputs(s, &cf, err);
    if (!rc) rc = check_unique(s, err);
    if (!rc) rc = load_scenario(s, &cf, scenario_override, check_exe, err);
out_config:
    config_destroy(&cf);
    if (rc) sw_spec_free(s);
    return rc;
}

static void free_strv(char **v, int n)
{
    for (int i = 0; v && i < n; i++) free(v[i]);
    free(v);
}

void sw_spec_free(sw_spec *s)
{
    for (int i = 0; s->axes && i < s->naxes; i++) {
        free(s->axes[i].val);
        free(s->axes[i].num);
    }
    free(s->axes);
    free(s->mc);
    free_strv(s->args, s->nargs);
    free_strv(s->set, s->nset);
    free_strv(s->collect, s->ncollect);
    s->axes = NULL;
    s->mc = NULL;
    s->args = s->set = s->collect = NULL;
    s->naxes = s->nmc = s->nargs = s->nset = s->ncollect = 0;
}
