/* tools/sweep/plan.c — the points of a sweep and DIR/plan.tsv.
 *
 * The plan is frozen on disk before anything runs: a Slurm array task or a
 * resumed sweep runs exactly what plan.tsv says, and a rerun whose spec gives
 * a different plan is refused rather than mixed with the old points.
 * plan.tsv, one record a line, tab-separated:
 *   flexode-sweep-plan 1
 *   scenario <abs path>          arg <word>   (the fixed argument vector, in order)
 *   col <key> <template>         point <i> <value of col 0> <value of col 1> ... */
#include "sweep.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <string.h>

#define PLAN_MAGIC "flexode-sweep-plan\t1\n"

static int plan_alloc(sw_plan *p, int npoints, int ncols)
{
    p->npoints = npoints;
    p->ncols = ncols;
    p->colkey = calloc((size_t)ncols, sizeof *p->colkey);
    p->coltmpl = calloc((size_t)ncols, sizeof *p->coltmpl);
    p->val = calloc((size_t)npoints * (size_t)ncols, sizeof *p->val);
    return p->colkey && p->coltmpl && p->val ? FX_OK : FX_ENOMEM;
}

static int push_arg(sw_plan *p, const char *a)
{
    char **t = realloc(p->args, (size_t)(p->nargs + 2) * sizeof *t);
    if (!t) return FX_ENOMEM;
    p->args = t;
    if (!(t[p->nargs] = sw_strdup(a))) return FX_ENOMEM;
    t[++p->nargs] = NULL;
    return FX_OK;
}

/* --duration D, the spec's args, then --set for each fixed override */
static int fixed_args(sw_plan *p, const sw_spec *s)
{
    int rc = FX_OK;
    if (s->duration == s->duration) {
        char d[32];
        sw_fmt_double(d, sizeof d, s->duration);
        if (!(rc = push_arg(p, "--duration"))) rc = push_arg(p, d);
    }
    for (int i = 0; !rc && i < s->nargs; i++) rc = push_arg(p, s->args[i]);
    for (int i = 0; !rc && i < s->nset; i++)
        if (!(rc = push_arg(p, "--set"))) rc = push_arg(p, s->set[i]);
    return rc;
}

static double draw(gsl_rng *r, const sw_mc_key *k)
{
    switch (k->dist) {
    case SW_UNIFORM: return k->a + (k->b - k->a) * gsl_rng_uniform(r);
    case SW_NORMAL: return k->a + gsl_ran_gaussian(r, k->b);
    default: return gsl_ran_lognormal(r, log(k->a), k->b);
    }
}

/* Fills the Monte Carlo columns of every point: draw d is shared by all grid points. */
static int fill_draws(sw_plan *p, const sw_spec *s, int ngrid)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r) return FX_ENOMEM;
    gsl_rng_set(r, s->seed);
    for (int d = 0; d < s->draws; d++)
        for (int k = 0; k < s->nmc; k++) {
            char v[SW_VAL_MAX];
            sw_fmt_double(v, sizeof v, draw(r, &s->mc[k]));
            for (int g = 0; g < ngrid; g++)
                memcpy(p->val[(size_t)(g * s->draws + d) * p->ncols + s->naxes + k], v, sizeof v);
        }
    gsl_rng_free(r);
    return FX_OK;
}

int sw_plan_build(sw_plan *p, const sw_spec *s, fx_err *err)
{
    memset(p, 0, sizeof *p);
    int ngrid = 1, nd = s->nmc ? s->draws : 1;
    for (int a = 0; a < s->naxes; a++) ngrid *= s->axes[a].n;
    int rc = plan_alloc(p, ngrid * nd, s->naxes + s->nmc);
    if (!rc) rc = fixed_args(p, s);
    if (rc) goto fail;
    snprintf(p->scenario, sizeof p->scenario, "%s", s->scenario);
    for (int c = 0; c < p->ncols; c++) {
        const char *k = c < s->naxes ? s->axes[c].key : s->mc[c - s->naxes].key;
        const char *t = c < s->naxes ? s->axes[c].tmpl : s->mc[c - s->naxes].tmpl;
        snprintf(p->colkey[c], SW_KEY_MAX, "%s", k);
        snprintf(p->coltmpl[c], SW_VAL_MAX, "%s", t);
    }
    for (int g = 0; g < ngrid; g++) /* row-major: the last axis varies fastest */
        for (int a = s->naxes - 1, rest = g; a >= 0; rest /= s->axes[a].n, a--) {
            const char *v = s->axes[a].val[rest % s->axes[a].n];
            if (strpbrk(v, "\t\n")) {
                rc = fx_errf(err, FX_EINPUT, "%s: %s = \"%s\": a value may not hold tabs or newlines", s->path, s->axes[a].key, v);
                goto fail;
            }
            for (int d = 0; d < nd; d++) snprintf(p->val[(size_t)(g * nd + d) * p->ncols + a], SW_VAL_MAX, "%s", v);
        }
    if (s->nmc && (rc = fill_draws(p, s, ngrid))) goto fail;
    return FX_OK;
fail:
    sw_plan_free(p);
    return rc ? rc : FX_ENOMEM;
}

static int plan_text(const sw_plan *p, sw_buf *b)
{
    int rc = sw_buf_printf(b, PLAN_MAGIC "scenario\t%s\n", p->scenario);
    for (int i = 0; !rc && i < p->nargs; i++) rc = sw_buf_printf(b, "arg\t%s\n", p->args[i]);
    for (int c = 0; !rc && c < p->ncols; c++) rc = sw_buf_printf(b, "col\t%s\t%s\n", p->colkey[c], p->coltmpl[c]);
    for (int i = 0; !rc && i < p->npoints; i++) {
        rc = sw_buf_printf(b, "point\t%d", i);
        for (int c = 0; !rc && c < p->ncols; c++) rc = sw_buf_printf(b, "\t%s", p->val[(size_t)i * p->ncols + c]);
        if (!rc) rc = sw_buf_printf(b, "\n");
    }
    return rc;
}

int sw_plan_write(const sw_plan *p, const char *dir, fx_err *err)
{
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/plan.tsv", dir);
    sw_buf b = {0};
    int rc = plan_text(p, &b);
    if (rc) goto out_buf;
    size_t n;
    char *old = sw_read_file(path, &n);
    if (old) {
        if (n != b.n || memcmp(old, b.s, n) != 0)
            rc = fx_errf(err, FX_EINPUT, "--out %s: holds a different sweep (plan.tsv differs: spec, scenario or "
                         "values changed); use another --out or remove it", dir);
        free(old);
    } else {
        rc = sw_write_atomic(path, b.s, b.n, err);
    }
out_buf:
    sw_buf_free(&b);
    return rc;
}

/* Splits line at tabs in place; returns the number of fields (at most max). */
static int split_tabs(char *line, char **f, int max)
{
    int n = 0;
    for (char *t = line; n < max; t++) {
        f[n++] = t;
        if (!(t = strchr(t, '\t'))) break;
        *t = '\0';
    }
    return n;
}

static int plan_line(sw_plan *p, char *line, int *col, int *pt)
{
    char *f[3];
    if (strncmp(line, "point\t", 6) == 0) {
        char *end, *t = line + 6;
        long i = strtol(t, &end, 10);
        if (i != *pt || *end != '\t' || *pt >= p->npoints) return -1;
        for (int c = 0; c < p->ncols; c++) {
            t = end + 1;
            end = c + 1 < p->ncols ? strchr(t, '\t') : t + strlen(t);
            if (!end) return -1;
            snprintf(p->val[(size_t)i * p->ncols + c], SW_VAL_MAX, "%.*s", (int)(end - t), t);
        }
        (*pt)++;
        return 0;
    }
    int n = split_tabs(line, f, 3);
    if (n == 2 && strcmp(f[0], "scenario") == 0) snprintf(p->scenario, sizeof p->scenario, "%s", f[1]);
    else if (n == 2 && strcmp(f[0], "arg") == 0) return push_arg(p, f[1]) ? -1 : 0;
    else if (n == 3 && strcmp(f[0], "col") == 0 && *col < p->ncols) {
        snprintf(p->colkey[*col], SW_KEY_MAX, "%s", f[1]);
        snprintf(p->coltmpl[(*col)++], SW_VAL_MAX, "%s", f[2]);
    } else if (n > 1 || line[0]) return -1;
    return 0;
}

/* Counts cols and points first, so the arrays are sized once. */
static void plan_count(const char *text, int *ncols, int *npoints)
{
    *ncols = *npoints = 0;
    for (const char *l = text; l && *l; l = strchr(l, '\n'), l = l ? l + 1 : NULL) {
        *ncols += strncmp(l, "col\t", 4) == 0;
        *npoints += strncmp(l, "point\t", 6) == 0;
    }
}

int sw_plan_read(sw_plan *p, const char *dir, fx_err *err)
{
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/plan.tsv", dir);
    memset(p, 0, sizeof *p);
    char *text = sw_read_file(path, NULL);
    if (!text) return fx_errf(err, FX_EINPUT, "%s: cannot read (not a sweep directory?)", path);
    int rc = strncmp(text, PLAN_MAGIC, strlen(PLAN_MAGIC)) ? FX_EINPUT : FX_OK;
    int ncols, npoints, col = 0, pt = 0, lineno = 1;
    plan_count(text, &ncols, &npoints);
    if (!rc) rc = plan_alloc(p, npoints, ncols);
    char *line = text + strlen(PLAN_MAGIC);
    while (!rc && *line) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        lineno++;
        if (plan_line(p, line, &col, &pt) != 0) rc = FX_EINPUT;
        line = nl ? nl + 1 : line + strlen(line);
    }
    free(text);
    if (!rc && (col != ncols || pt != npoints || !p->scenario[0])) rc = FX_EINPUT;
    if (rc) {
        sw_plan_free(p);
        return fx_errf(err, rc, "%s:%d: not a flexode-sweep plan", path, lineno);
    }
    return FX_OK;
}

void sw_plan_free(sw_plan *p)
{
    free(p->colkey);
    free(p->coltmpl);
    free(p->val);
    sw_argv_free(p->args);
    memset(p, 0, sizeof *p);
}

int sw_plan_argv(const sw_plan *p, int i, const char *pdir, char ***argv, fx_err *err)
{
    int n = 1 + p->nargs + 2 * p->ncols + 3, k = 0;
    char **v = calloc((size_t)n + 1, sizeof *v);
    if (!v) return FX_ENOMEM;
    v[k++] = sw_strdup(p->scenario);
    for (int a = 0; a < p->nargs; a++) v[k++] = sw_strdup(p->args[a]);
    for (int c = 0; c < p->ncols; c++) {
        char kv[SW_KEY_MAX + SW_VAL_MAX * 2 + 2], val[SW_VAL_MAX * 2];
        if (sw_apply_tmpl(val, sizeof val, p->coltmpl[c], p->val[(size_t)i * p->ncols + c]) != 0) {
            sw_argv_free(v);
            return fx_errf(err, FX_EINPUT, "%s: value too long", p->colkey[c]);
        }
        snprintf(kv, sizeof kv, "%s=%s", p->colkey[c], val);
        v[k++] = sw_strdup("--set");
        v[k++] = sw_strdup(kv);
    }
    v[k++] = sw_strdup("--out");
    v[k++] = sw_strdup(pdir);
    v[k++] = sw_strdup("--quiet");
    for (int a = 0; a < k; a++)
        if (!v[a]) { sw_argv_free(v); return FX_ENOMEM; }
    *argv = v;
    return FX_OK;
}

void sw_argv_free(char **argv)
{
    for (char **a = argv; a && *a; a++) free(*a);
    free(argv);
}
