/* engine/config.c — parse, validate and write parameters. */
#include "config.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <libconfig.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int find(const fx_config *c, const char *key)
{
    for (int i = 0; i < c->n; i++)
        if (strcmp(c->defs[i].key, key) == 0) return i;
    return -1;
}

const fx_param_def *fx_config_def(const fx_config *c, const char *key)
{
    int i = find(c, key);
    return i < 0 ? NULL : &c->defs[i];
}

/* A number, "inf" or "+inf"; rejects trailing junk, empty text, nan. */
static int parse_num(const char *s, double *out)
{
    while (*s == ' ') s++;
    if (!*s) return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    while (*end == ' ') end++;
    if (*end || errno == ERANGE) return -1;
    *out = v;
    return 0;
}

/* Physical bounds by unit, for the keys whose table gives none (min == max):
 * a nonzero value must have lo <= |v| <= hi. They are far beyond anything the
 * scenarios model (the ISS is 4.2e5 kg, GEO is 3.6e7 m up) and keep absurd
 * finite values (1e308 kg, 1e-300 kg) from reaching ODE, whose normalisations
 * and inertia checks fail on them. Dimensionless keys have their own bounds. */
static const struct unit_bound { const char *unit; double lo, hi; } unit_bounds[] = {
    {"kg", 1e-3, 1e8},       {"kg m^2", 1e-6, 1e12}, {"m", 1e-6, 1e9},     {"s", 1e-9, 1e9},
    {"N", 1e-9, 1e8},        {"N/m", 1e-9, 1e12},    {"N s/m", 1e-9, 1e12}, {"N m^2", 1e-6, 1e12},
    {"kg/m", 1e-9, 1e6},     {"kg/m^2", 1e-9, 1e6},  {"Pa", 1e-3, 1e13},   {"m/s", 1e-9, 1e6},
    {"m/s^2", 1e-9, 1e5},    {"rad/s", 1e-12, 1e3},  {"1/s", 1e-9, 1e6},   {"1/s^2", 1e-12, 1e6},
    {"m/N", 1e-9, 1e6},
};

static const struct unit_bound *unit_bound_of(const fx_param_def *d)
{
    if (d->min < d->max || !d->unit) return NULL;
    for (size_t i = 0; i < sizeof unit_bounds / sizeof *unit_bounds; i++)
        if (!strcmp(unit_bounds[i].unit, d->unit)) return &unit_bounds[i];
    return NULL;
}

static int check_number(const fx_param_def *d, double v, const char *text, fx_err *err)
{
    const char *u = d->unit && *d->unit ? d->unit : "";
    if (isnan(v)) return fx_errf(err, FX_EINPUT, "%s = %s: not a number", d->key, text);
    if (isinf(v) && !((d->flags & FX_P_INF) && v > 0))
        return fx_errf(err, FX_EINPUT, "%s = %s: must be finite%s%s%s", d->key, text, *u ? " (" : "", u, *u ? ")" : "");
    if ((d->flags & FX_P_POS) && !(v > 0))
        return fx_errf(err, FX_EINPUT, "%s = %s: must be > 0%s%s%s", d->key, text, *u ? " (" : "", u, *u ? ")" : "");
    if ((d->flags & FX_P_NONNEG) && !(v >= 0))
        return fx_errf(err, FX_EINPUT, "%s = %s: must be >= 0%s%s%s", d->key, text, *u ? " (" : "", u, *u ? ")" : "");
    if (d->min < d->max && (v < d->min || v > d->max))
        return fx_errf(err, FX_EINPUT, "%s = %s: must be between %g and %g", d->key, text, d->min, d->max);
    if (d->type == FX_T_INT && v != floor(v))
        return fx_errf(err, FX_EINPUT, "%s = %s: must be an integer", d->key, text);
    const struct unit_bound *b = unit_bound_of(d);
    if (b && isfinite(v) && v != 0 && (fabs(v) < b->lo || fabs(v) > b->hi))
        return fx_errf(err, FX_EINPUT, "%s = %s: out of physical range (|value| %g to %g %s, or 0)", d->key, text,
                       b->lo, b->hi, u);
    return FX_OK;
}

static int parse_value(const fx_param_def *d, const char *text, fx_value *out, fx_err *err)
{
    fx_value v;
    memset(&v, 0, sizeof v);
    if (d->type == FX_T_STRING) {
        if (strlen(text) >= sizeof v.s)
            return fx_errf(err, FX_EINPUT, "%s = %s: too long (at most %zu characters)", d->key, text, sizeof v.s - 1);
        if (d->choices) {
            const char *p = d->choices;
            size_t len = strlen(text);
            int ok = 0;
            while (*p && !ok) {
                const char *bar = strchr(p, '|');
                size_t n = bar ? (size_t)(bar - p) : strlen(p);
                ok = len > 0 && n == len && strncmp(p, text, n) == 0;
                p = bar ? bar + 1 : p + n;
            }
            if (!ok) return fx_errf(err, FX_EINPUT, "%s = %s: must be one of %s", d->key, text, d->choices);
        }
        snprintf(v.s, sizeof v.s, "%s", text);
        *out = v;
        return FX_OK;
    }
    int ncomp = d->type == FX_T_VEC3 ? 3 : 1;
    char buf[128];
    if (strlen(text) >= sizeof buf)
        return fx_errf(err, FX_EINPUT, "%s = %.40s...: too long for %s (%zu characters)", d->key, text,
                       ncomp == 3 ? "three numbers x,y,z" : d->type == FX_T_INT ? "an integer" : "a number", strlen(text));
    snprintf(buf, sizeof buf, "%s", text);
    char *save = NULL, *tok = strtok_r(buf, ",", &save);
    int k = 0;
    for (; tok; tok = strtok_r(NULL, ",", &save), k++) {
        if (k >= ncomp || parse_num(tok, &v.v[k]) != 0)
            return fx_errf(err, FX_EINPUT, "%s = %s: expected %s", d->key, text,
                           ncomp == 3 ? "three numbers x,y,z" : d->type == FX_T_INT ? "an integer" : "a number");
        int rc = check_number(d, v.v[k], text, err);
        if (rc) return rc;
    }
    if (k != ncomp)
        return fx_errf(err, FX_EINPUT, "%s = %s: expected %s", d->key, text,
                       ncomp == 3 ? "three numbers x,y,z" : d->type == FX_T_INT ? "an integer" : "a number");
    *out = v;
    return FX_OK;
}

int fx_param_parse(const fx_param_def *d, const char *text, fx_value *out, fx_err *err)
{
    return parse_value(d, text, out, err);
}

int fx_config_init(fx_config *c, const fx_param_def *defs, fx_err *err)
{
    c->defs = defs;
    c->foreign = NULL;
    for (c->n = 0; defs[c->n].key; c->n++) {}
    c->vals = calloc((size_t)c->n, sizeof *c->vals);
    if (!c->vals) return fx_errf(err, FX_ENOMEM, "out of memory");
    for (int i = 0; i < c->n; i++) {
        int rc = fx_config_set(c, defs[i].key, defs[i].def, "default", err);
        assert(rc == FX_OK && "a default violates its own definition");
        if (rc) return rc;
    }
    return FX_OK;
}

void fx_config_free(fx_config *c)
{
    free(c->vals);
    c->vals = NULL;
}

int fx_config_set(fx_config *c, const char *key, const char *text, const char *origin, fx_err *err)
{
    int i = find(c, key);
    if (i < 0) return fx_errf(err, FX_EINPUT, "%s: unknown key (see --help-keys)", key);
    fx_value v;
    int rc = parse_value(&c->defs[i], text, &v, err);
    if (rc) return rc;
    snprintf(v.origin, sizeof v.origin, "%s", origin);
    c->vals[i] = v;
    return FX_OK;
}

int fx_config_assign(fx_config *c, const char *a, const char *origin, fx_err *err)
{
    const char *eq = strchr(a, '=');
    if (!eq || eq == a) return fx_errf(err, FX_EINPUT, "--set %s: expected key=value", a);
    char key[96];
    size_t n = (size_t)(eq - a);
    if (n >= sizeof key) return fx_errf(err, FX_EINPUT, "--set %.60s...: key too long (%zu characters; no key has more than %zu)", a, n, sizeof key - 1);
    memcpy(key, a, n);
    key[n] = 0;
    return fx_config_set(c, key, eq + 1, origin, err);
}

/* A number setting as --set text (the same digits for every reader, so a
 * run.cfg reproduces the values): %d, %lld, %.17g. */
static int num_text(const config_setting_t *s, char *buf, size_t n)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT: snprintf(buf, n, "%d", config_setting_get_int(s)); return 0;
    case CONFIG_TYPE_INT64: snprintf(buf, n, "%lld", config_setting_get_int64(s)); return 0;
    case CONFIG_TYPE_FLOAT: snprintf(buf, n, "%.17g", config_setting_get_float(s)); return 0;
    default: return -1;
    }
}

static const char *kind_name(int t)
{
    return t == CONFIG_TYPE_BOOL ? "a boolean" : t == CONFIG_TYPE_STRING ? "a string"
         : t == CONFIG_TYPE_GROUP ? "a group" : t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST ? "a list" : "a number";
}

const char *fx_config_value_text(const struct config_setting_t *s, char *buf, size_t n)
{
    int t = config_setting_type(s);
    if (!num_text(s, buf, n)) return buf;
    if (t == CONFIG_TYPE_BOOL) snprintf(buf, n, "%s", config_setting_get_bool(s) ? "true" : "false");
    else if (t == CONFIG_TYPE_STRING) snprintf(buf, n, "\"%s\"", config_setting_get_string(s));
    else snprintf(buf, n, "%s", t == CONFIG_TYPE_GROUP ? "{...}" : "[...]");
    return buf;
}

int fx_config_leaf_text(const struct config_setting_t *s, const fx_param_def *d, const char *key, char *buf,
                        size_t n, fx_err *err)
{
    int t = config_setting_type(s);
    const char *want = !d ? "a number, a string or a list of numbers"
                     : d->type == FX_T_STRING ? "a string" : d->type == FX_T_VEC3 ? "a list of three numbers"
                     : d->type == FX_T_INT ? "an integer" : "a number";
    int is_num = t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 || t == CONFIG_TYPE_FLOAT;
    int is_list = t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST;
    /* a string where a number belongs: only "inf" (how run.cfg writes it) */
    int ok = !d ? is_num || is_list || t == CONFIG_TYPE_STRING
           : d->type == FX_T_STRING ? t == CONFIG_TYPE_STRING
           : d->type == FX_T_VEC3   ? is_list
           : is_num || (t == CONFIG_TYPE_STRING && (d->flags & FX_P_INF) && !strcmp(config_setting_get_string(s), "inf"));
    if (ok && is_list) {
        size_t off = 0;
        buf[0] = 0;
        for (int k = 0; k < config_setting_length(s); k++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)k);
            char one[40];
            if (num_text(e, one, sizeof one)) {
                char v[300];
                const char *u = d && d->unit && *d->unit ? d->unit : "";
                fx_config_value_text(e, v, sizeof v);
                return fx_errf(err, FX_EINPUT, "%s[%d] = %s: must be a number%s%s%s", key, k, v, *u ? " (" : "", u,
                               *u ? ")" : "");
            }
            off += (size_t)snprintf(buf + off, off < n ? n - off : 0, "%s%s", k ? "," : "", one);
        }
        if (off >= n) return fx_errf(err, FX_EINPUT, "%s = [...]: too long (%zu characters)", key, off);
        return FX_OK;
    }
    if (ok && is_num) return num_text(s, buf, n) ? FX_EINPUT : FX_OK;
    if (ok) {
        const char *v = config_setting_get_string(s);
        size_t len = strlen(v);
        if (len >= n) return fx_errf(err, FX_EINPUT, "%s = \"%s\": too long (%zu characters)", key, v, len);
        memcpy(buf, v, len + 1);
        return FX_OK;
    }
    char num[64] = "a number";
    if (is_num) num_text(s, num, sizeof num);
    const char *got = t == CONFIG_TYPE_BOOL ? (config_setting_get_bool(s) ? "true" : "false")
                    : t == CONFIG_TYPE_STRING ? config_setting_get_string(s)
                    : t == CONFIG_TYPE_GROUP ? "{...}" : is_list ? "[...]" : num;
    const char *q = t == CONFIG_TYPE_STRING ? "\"" : "";
    return fx_errf(err, FX_EINPUT, "%s = %s%s%s: %s where %s belongs", key, q, got, q, kind_name(t), want);
}

static int load_group(fx_config *c, const config_setting_t *g, const char *prefix,
                      const char *path, const char *only, fx_err *err)
{
    for (int k = 0; k < config_setting_length(g); k++) {
        config_setting_t *s = config_setting_get_elem(g, (unsigned)k);
        char key[200];
        snprintf(key, sizeof key, "%s%s%s", prefix, *prefix ? "." : "", config_setting_name(s));
        if (c->foreign && !*prefix && !strcmp(key, c->foreign)) continue;
        if (config_setting_is_group(s)) {
            int rc = load_group(c, s, key, path, only, err);
            if (rc) return rc;
            continue;
        }
        if (only && strcmp(key, only) != 0) continue;
        char text[256];
        const fx_param_def *d = fx_config_def(c, key);
        int line = config_setting_source_line(s);
        if (!d) return fx_errf(err, FX_EINPUT, "%s (line %d): %s: unknown key (see --help-keys)", path, line, key);
        int rc = fx_config_leaf_text(s, d, key, text, sizeof text, err);
        if (rc) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            return fx_errf(err, rc, "%s (line %d): %s", path, line, inner);
        }
        if (!only && strcmp(key, "case") == 0) continue; /* applied first by the caller */
        rc = fx_config_set(c, key, text, "config", err);
        if (rc) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            return fx_errf(err, rc, "%s (line %d): %s", path, config_setting_source_line(s), inner);
        }
    }
    return FX_OK;
}

/* libconfig says "duplicate setting name" without the name: find it on the
 * line (the name given twice there, else the line's first name). */
void fx_config_duplicate_name(const char *path, int line, char *out, size_t n)
{
    FILE *f = fopen(path, "r");
    char buf[4096], names[32][96];
    int nn = 0;
    out[0] = 0;
    for (int k = 1; f && fgets(buf, sizeof buf, f); k++) {
        if (k != line) continue;
        for (char *p = buf; *p && nn < 32;) {
            if (!(isalpha((unsigned char)*p) || *p == '_') || (p > buf && (isalnum((unsigned char)p[-1]) || p[-1] == '"'))) { p++; continue; }
            size_t len = strspn(p, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-*");
            char *q = p + len;
            while (*q == ' ' || *q == '\t') q++;
            if (*q == '=' || *q == ':') {
                size_t m = len < sizeof names[0] - 1 ? len : sizeof names[0] - 1;
                memcpy(names[nn], p, m);
                names[nn++][m] = 0;
            }
            p += len;
        }
        break;
    }
    if (f) fclose(f);
    for (int i = 0; i < nn && !out[0]; i++)
        for (int j = i + 1; j < nn; j++)
            if (!strcmp(names[i], names[j])) { snprintf(out, n, "%.90s", names[i]); break; }
    if (!out[0] && nn) snprintf(out, n, "%.90s", names[0]);
}

/* Every [ and ] outside strings and comments as ( and ): libconfig's arrays
 * become lists, which hold any mix of values. Same length, same lines. */
void fx_config_arrays_as_lists(char *t)
{
    for (; *t; t++) {
        if (*t == '"') {
            for (t++; *t && *t != '"'; t++)
                if (*t == '\\' && t[1]) t++;
            if (!*t) return;
        } else if (*t == '#' || (*t == '/' && t[1] == '/')) {
            while (t[1] && t[1] != '\n') t++;
        } else if (*t == '/' && t[1] == '*') {
            for (t += 2; *t && !(*t == '*' && t[1] == '/'); t++) {}
            if (!*t) return;
            t++;
        } else if (*t == '[') {
            *t = '(';
        } else if (*t == ']') {
            *t = ')';
        }
    }
}

int fx_config_read_file(config_t *cf, const char *path)
{
    if (config_read_file(cf, path)) return CONFIG_TRUE;
    const char *why = config_error_text(cf);
    if (config_error_type(cf) != CONFIG_ERR_PARSE || !why || strcmp(why, "mismatched element type in array"))
        return CONFIG_FALSE;
    int saved = errno, ok = CONFIG_FALSE;
    FILE *f = fopen(path, "rb");
    char *text = NULL;
    size_t len = 0;
    if (f && fseek(f, 0, SEEK_END) == 0) {
        long n = ftell(f);
        if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (text = malloc((size_t)n + 1))) {
            len = fread(text, 1, (size_t)n, f);
            text[len] = 0;
        }
    }
    if (f) fclose(f);
    if (text && strlen(text) == len) { /* a NUL byte would end the text early */
        fx_config_arrays_as_lists(text);
        config_destroy(cf);
        config_init(cf);
        ok = config_read_string(cf, text);
    }
    free(text); /* on failure cf holds the first error of the file besides the mixed array */
    errno = saved;
    return ok;
}

int fx_config_read(config_t *cf, const char *path, const fx_config_kind *k, fx_err *err)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return fx_errf(err, FX_EINPUT, "%s%s: cannot read the %s (%s)", k->prefix, path, k->noun, strerror(errno));
    if (S_ISDIR(st.st_mode)) return fx_errf(err, FX_EINPUT, "%s%s: is a directory, not a %s", k->prefix, path, k->noun);
    config_init(cf);
    errno = 0;
    if (fx_config_read_file(cf, path)) return FX_OK;
    const char *why = config_error_text(cf);
    char where[1200];
    int rc;
    if (config_error_type(cf) == CONFIG_ERR_FILE_IO) {
        rc = fx_errf(err, FX_EINPUT, "%s%s: cannot read the %s (%s)", k->prefix, path, k->noun, strerror(errno ? errno : EIO));
    } else {
        int len = snprintf(where, sizeof where, "%s%s", k->prefix, path);
        if (len >= 0 && (size_t)len < sizeof where)
            snprintf(where + len, sizeof where - (size_t)len, k->line_fmt, config_error_line(cf));
        if (why && strstr(why, "duplicate")) {
            char name[96];
            fx_config_duplicate_name(path, config_error_line(cf), name, sizeof name);
            rc = fx_errf(err, FX_EINPUT, "%s: %s: %s", where, name[0] ? name : "?", k->dup);
        } else
            rc = fx_errf(err, FX_EINPUT, "%s: %s", where, why ? why : "syntax error");
    }
    config_destroy(cf);
    return rc;
}

int fx_config_load(fx_config *c, const char *path, const char *only, fx_err *err)
{
    static const fx_config_kind kind = {"--config ", "file", ": line %d", "duplicate key (each key may appear once)"};
    config_t cf;
    int rc = fx_config_read(&cf, path, &kind, err);
    if (rc) return rc;
    rc = load_group(c, config_root_setting(&cf), "", path, only, err);
    config_destroy(&cf);
    return rc;
}

/* One value in libconfig syntax; doubles with 17 digits and a decimal point so
 * they read back as the same float (libconfig 1.5 writes only 6 digits). */
static void format_value(const fx_param_def *d, const fx_value *v, char *buf, size_t n)
{
    switch (d->type) {
    case FX_T_INT: snprintf(buf, n, "%d", (int)v->v[0]); return;
    case FX_T_STRING: snprintf(buf, n, "\"%s\"", v->s); return;
    case FX_T_DOUBLE:
        if (isinf(v->v[0])) { snprintf(buf, n, "\"inf\""); return; }
        snprintf(buf, n, "%.17g", v->v[0]);
        if (!strpbrk(buf, ".en")) strncat(buf, ".0", n - strlen(buf) - 1);
        return;
    case FX_T_VEC3: {
        char c[3][40];
        for (int k = 0; k < 3; k++) {
            snprintf(c[k], sizeof c[k] - 3, "%.17g", v->v[k]);
            if (!strpbrk(c[k], ".en")) strcat(c[k], ".0");
        }
        snprintf(buf, n, "[%s, %s, %s]", c[0], c[1], c[2]);
        return;
    }
    }
}

void fx_param_format(const fx_param_def *d, const fx_value *v, char *buf, size_t n)
{
    format_value(d, v, buf, n);
}

/* Keys have at most one dot: "case" at the top, "tether.ct" in group tether. */
int fx_config_write(const fx_config *c, const char *path, const char *header, fx_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    if (header) fprintf(f, "%s", header);
    char val[200];
    for (int i = 0; i < c->n; i++)
        if (!strchr(c->defs[i].key, '.')) {
            format_value(&c->defs[i], &c->vals[i], val, sizeof val);
            fprintf(f, "%s = %s;\n", c->defs[i].key, val);
        }
    for (int i = 0; i < c->n; i++) {
        const char *dot = strchr(c->defs[i].key, '.');
        if (!dot) continue;
        size_t glen = (size_t)(dot - c->defs[i].key);
        int first = 1;
        for (int k = 0; k < i && first; k++)
            first = !(strncmp(c->defs[k].key, c->defs[i].key, glen + 1) == 0);
        if (!first) continue; /* group already written */
        fprintf(f, "%.*s = {\n", (int)glen, c->defs[i].key);
        for (int k = i; k < c->n; k++) {
            if (strncmp(c->defs[k].key, c->defs[i].key, glen + 1) != 0) continue;
            format_value(&c->defs[k], &c->vals[k], val, sizeof val);
            fprintf(f, "  %s = %s;\n", c->defs[k].key + glen + 1, val);
        }
        fprintf(f, "};\n");
    }
    if (fclose(f) != 0) return fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno));
    return FX_OK;
}

/* A key that no table has, or read with the wrong type, is a programming
 * error: it stops the program in every build type (an assert would vanish
 * under NDEBUG and index vals[-1]). The scenario front-ends read their keys
 * once, at start-up, when they build the scene, so it shows on the first run. */
static const fx_value *get(const fx_config *c, const char *key, fx_type t)
{
    int i = find(c, key);
    if (i < 0 || c->defs[i].type != t) {
        fprintf(stderr, "flexode: internal error: key %s %s\n", key,
                i < 0 ? "is in no parameter table" : "read with the wrong type");
        abort();
    }
    return &c->vals[i];
}

double fx_cfg_d(const fx_config *c, const char *key) { return get(c, key, FX_T_DOUBLE)->v[0]; }
int fx_cfg_i(const fx_config *c, const char *key) { return (int)get(c, key, FX_T_INT)->v[0]; }
const char *fx_cfg_s(const fx_config *c, const char *key) { return get(c, key, FX_T_STRING)->s; }
void fx_cfg_v3(const fx_config *c, const char *key, double out[3])
{
    const fx_value *v = get(c, key, FX_T_VEC3);
    fx_v3_copy(out, v->v);
}

void fx_config_print_keys(const fx_config *c, void *file)
{
    FILE *f = file;
    for (int i = 0; i < c->n; i++) {
        const fx_param_def *d = &c->defs[i];
        char range[64] = "";
        const struct unit_bound *b = unit_bound_of(d);
        if (d->min < d->max) snprintf(range, sizeof range, " [%g .. %g]", d->min, d->max);
        else if (b) snprintf(range, sizeof range, " [|v| %g .. %g, or 0]", b->lo, b->hi);
        fprintf(f, "  %-22s %-10s default %-14s %s%s%s%s%s\n", d->key, d->unit && *d->unit ? d->unit : "-", d->def,
                d->help ? d->help : "", d->choices ? " [" : "", d->choices ? d->choices : "", d->choices ? "]" : "", range);
    }
}
