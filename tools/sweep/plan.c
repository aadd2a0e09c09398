/* tools/sweep/plan.c — the points of a sweep and DIR/plan.tsv.
 *
 * The plan is frozen on disk before anything runs: a Slurm array task or a
 * resumed sweep runs exactly what plan.tsv says, and a rerun whose spec gives
 * a different plan is refused rather than mixed with the old points.
 * The points are never listed: plan.tsv holds the axes and the draws, and
 * point i's values follow from i (sw_plan_value), so the plan of a 10^7-point
 * grid is as small as its axes. plan.tsv, one record a line, tab-separated:
 *   flexode-sweep-plan 2
 *   scenario <abs path>          arg <word>   (the fixed argument vector, in order)
 *   col <key> <template>         (the axes' keys, then the Monte Carlo keys)
 *   points <npoints> <naxes> <ndraws>
 *   axis <a> <value 0> <value 1> ...      draw <d> <key 0's number> <key 1's> ... */
#include "sweep.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#define PLAN_MAGIC "flexode-sweep-plan\t2\n"

/* ncols columns, axes of n[a] values (naxes), ndraws x nmc draws */
static int plan_alloc(sw_plan *p, int naxes, const int *n, int nmc, int ndraws)
{
    p->naxes = naxes;
    p->nmc = nmc;
    p->ndraws = ndraws;
    p->ncols = naxes + nmc;
    size_t total = 0;
    p->axn = calloc((size_t)naxes + 1, sizeof *p->axn);
    p->axoff = calloc((size_t)naxes + 1, sizeof *p->axoff);
    if (!p->axn || !p->axoff) return FX_ENOMEM;
    for (int a = 0; a < naxes; a++) {
        p->axn[a] = n[a];
        p->axoff[a] = (int)total;
        total += (size_t)n[a];
    }
    p->colkey = calloc((size_t)p->ncols + 1, sizeof *p->colkey);
    p->coltmpl = calloc((size_t)p->ncols + 1, sizeof *p->coltmpl);
    p->axval = calloc(total + 1, sizeof *p->axval);
    p->draw = calloc((size_t)ndraws * (size_t)nmc + 1, sizeof *p->draw);
    return p->colkey && p->coltmpl && p->axval && p->draw ? FX_OK : FX_ENOMEM;
}

void sw_plan_value(const sw_plan *p, int i, int c, char *out, size_t n)
{
    int g = i / p->ndraws, d = i % p->ndraws;
    if (c >= p->naxes) { /* a drawn number, as the plan wrote it */
        sw_fmt_double(out, n, p->draw[(size_t)d * p->nmc + (c - p->naxes)]);
        return;
    }
    for (int a = p->naxes - 1; a > c; a--) g /= p->axn[a]; /* row-major: the last axis varies fastest */
    snprintf(out, n, "%s", p->axval[p->axoff[c] + g % p->axn[c]]);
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

/* The draws: draw d is shared by all grid points. */
static int fill_draws(sw_plan *p, const sw_spec *s)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r) return FX_ENOMEM;
    gsl_rng_set(r, s->seed);
    for (int d = 0; d < p->ndraws; d++)
        for (int k = 0; k < s->nmc; k++) {
            /* through the text plan.tsv holds, so a plan read back gives the same numbers */
            char v[SW_VAL_MAX];
            sw_fmt_double(v, sizeof v, draw(r, &s->mc[k]));
            p->draw[(size_t)d * s->nmc + k] = strtod(v, NULL);
        }
    gsl_rng_free(r);
    return FX_OK;
}

int sw_plan_build(sw_plan *p, const sw_spec *s, fx_err *err)
{
    memset(p, 0, sizeof *p);
    int nd = s->nmc ? s->draws : 1, rc = FX_OK;
    long long npoints = nd;
    int *n = calloc((size_t)s->naxes + 1, sizeof *n);
    if (!n) return FX_ENOMEM;
    for (int a = 0; a < s->naxes; a++) {
        n[a] = s->axes[a].n;
        npoints *= s->axes[a].n;
        if (npoints > INT_MAX) {
            free(n);
            return fx_errf(err, FX_EINPUT, "%s: grid: more than %d points (at %s, %d values)", s->path, INT_MAX,
                           s->axes[a].key, s->axes[a].n);
        }
    }
    rc = plan_alloc(p, s->naxes, n, s->nmc, nd);
    free(n);
    p->npoints = (int)npoints;
    if (!rc) rc = fixed_args(p, s);
    if (rc) goto fail;
    /* plan.tsv is one record a line, tab-separated: no text of it may hold either
     * (a spec string may span lines), or the frozen plan would not read back */
    for (int i = 0; i < p->nargs; i++)
        if (strpbrk(p->args[i], "\t\n")) {
            rc = fx_errf(err, FX_EINPUT, "%s: \"%s\": an argument or set value may not hold tabs or newlines", s->path, p->args[i]);
            goto fail;
        }
    if (strpbrk(s->scenario, "\t\n")) {
        rc = fx_errf(err, FX_EINPUT, "%s: scenario = \"%s\": the path may not hold tabs or newlines", s->path, s->scenario);
        goto fail;
    }
    snprintf(p->scenario, sizeof p->scenario, "%s", s->scenario);
    for (int c = 0; c < p->ncols; c++) {
        const char *k = c < s->naxes ? s->axes[c].key : s->mc[c - s->naxes].key;
        const char *t = c < s->naxes ? s->axes[c].tmpl : s->mc[c - s->naxes].tmpl;
        if (strpbrk(k, "\t\n") || strpbrk(t, "\t\n")) {
            rc = fx_errf(err, FX_EINPUT, "%s: key \"%s\" (template \"%s\"): may not hold tabs or newlines", s->path, k, t);
            goto fail;
        }
        snprintf(p->colkey[c], SW_KEY_MAX, "%s", k);
        snprintf(p->coltmpl[c], SW_VAL_MAX, "%s", t);
    }
    for (int a = 0; a < s->naxes; a++)
        for (int j = 0; j < s->axes[a].n; j++) {
            const char *v = s->axes[a].val[j];
            if (strpbrk(v, "\t\n")) {
                rc = fx_errf(err, FX_EINPUT, "%s: %s = \"%s\": a value may not hold tabs or newlines", s->path, s->axes[a].key, v);
                goto fail;
            }
            snprintf(p->axval[p->axoff[a] + j], SW_VAL_MAX, "%s", v);
        }
    if (s->nmc && (rc = fill_draws(p, s))) goto fail;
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
    if (!rc) rc = sw_buf_printf(b, "points\t%d\t%d\t%d\n", p->npoints, p->naxes, p->ndraws);
    for (int a = 0; !rc && a < p->naxes; a++) {
        rc = sw_buf_printf(b, "axis\t%d", a);
        for (int j = 0; !rc && j < p->axn[a]; j++) rc = sw_buf_printf(b, "\t%s", p->axval[p->axoff[a] + j]);
        if (!rc) rc = sw_buf_printf(b, "\n");
    }
    for (int d = 0; !rc && p->nmc && d < p->ndraws; d++) {
        rc = sw_buf_printf(b, "draw\t%d", d);
        for (int k = 0; !rc && k < p->nmc; k++) {
            char v[SW_VAL_MAX];
            sw_fmt_double(v, sizeof v, p->draw[(size_t)d * p->nmc + k]);
            rc = sw_buf_printf(b, "\t%s", v);
        }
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

/* The next line of *text (NUL-terminated in place), or NULL at the end. */
static char *next_line(char **text)
{
    if (!**text) return NULL;
    char *l = *text, *nl = strchr(l, '\n');
    if (nl) { *nl = '\0'; *text = nl + 1; }
    else *text = l + strlen(l);
    return l;
}

/* "axis a v0 v1 ..." or "draw d x0 x1 ...": count values of a line. */
static int count_fields(const char *l)
{
    int n = 1;
    for (; *l; l++) n += *l == '\t';
    return n;
}

int sw_plan_read(sw_plan *p, const char *dir, fx_err *err)
{
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/plan.tsv", dir);
    memset(p, 0, sizeof *p);
    char *text = sw_read_file(path, NULL);
    if (!text) return fx_errf(err, FX_EINPUT, "%s: cannot read (not a sweep directory?)", path);
    int rc = strncmp(text, PLAN_MAGIC, strlen(PLAN_MAGIC)) ? FX_EINPUT : FX_OK, lineno = 1;
    char *t = text + (rc ? 0 : strlen(PLAN_MAGIC)), *l, *f[3];
    char *cols = NULL, *axes = NULL;
    int ncols = 0, npoints = -1, naxes = -1, ndraws = -1;
    /* the header: scenario, args, cols, then "points" */
    while (!rc && (l = next_line(&t))) {
        lineno++;
        if (!strncmp(l, "points\t", 7)) {
            if (sscanf(l + 7, "%d\t%d\t%d", &npoints, &naxes, &ndraws) != 3) rc = FX_EINPUT;
            break;
        }
        int n = split_tabs(l, f, 3);
        if (n == 2 && !strcmp(f[0], "scenario")) snprintf(p->scenario, sizeof p->scenario, "%s", f[1]);
        else if (n == 2 && !strcmp(f[0], "arg")) rc = push_arg(p, f[1]) ? FX_EINPUT : FX_OK;
        else if (n == 3 && !strcmp(f[0], "col")) {
            if (!cols) cols = l;
            f[1][-1] = f[2][-1] = '\t'; /* keep the line whole: read again below */
            ncols++;
        } else rc = FX_EINPUT;
    }
    if (!rc && (npoints < 1 || naxes < 0 || naxes > ncols || ndraws < 1 || (naxes == ncols && ndraws != 1))) rc = FX_EINPUT;
    /* the axes' lengths, then the arrays sized once */
    int *n = rc ? NULL : calloc((size_t)naxes + 1, sizeof *n);
    if (!rc && !n) rc = FX_ENOMEM;
    axes = t;
    long long total = ndraws;
    for (int a = 0; !rc && a < naxes; a++) {
        char *nl = strchr(t, '\n');
        if (strncmp(t, "axis\t", 5) != 0) { rc = FX_EINPUT; break; }
        if (nl) *nl = '\0';
        n[a] = count_fields(t) - 2;
        total *= n[a];
        if (nl) *nl = '\n';
        t = nl ? nl + 1 : t + strlen(t);
        if (n[a] < 1 || total > npoints) rc = FX_EINPUT;
    }
    if (!rc && total != npoints) rc = FX_EINPUT;
    if (!rc) rc = plan_alloc(p, naxes, n, ncols - naxes, ndraws);
    free(n);
    if (!rc) p->npoints = npoints;
    l = cols; /* the col lines, consecutive, each ended by a NUL now */
    for (int c = 0; !rc && c < ncols; c++) {
        char *next = l + strlen(l) + 1;
        if (split_tabs(l, f, 3) != 3 || strcmp(f[0], "col")) { /* the col lines must be consecutive */
            rc = FX_EINPUT;
            break;
        }
        snprintf(p->colkey[c], SW_KEY_MAX, "%s", f[1]);
        snprintf(p->coltmpl[c], SW_VAL_MAX, "%s", f[2]);
        l = next;
    }
    t = axes;
    for (int a = 0; !rc && a < naxes && (l = next_line(&t)); a++) {
        lineno++;
        char *v = strchr(l + 5, '\t');
        for (int j = 0; v && j < p->axn[a]; j++) {
            char *e = strchr(v + 1, '\t');
            snprintf(p->axval[p->axoff[a] + j], SW_VAL_MAX, "%.*s", (int)(e ? e - v - 1 : (long)strlen(v + 1)), v + 1);
            v = e;
        }
        if (atoi(l + 5) != a) rc = FX_EINPUT;
    }
    for (int d = 0; !rc && p->nmc && d < ndraws; d++) {
        lineno++;
        char *end;
        if (!(l = next_line(&t)) || strncmp(l, "draw\t", 5) || strtol(l + 5, &end, 10) != d || count_fields(l) != p->nmc + 2) {
            rc = FX_EINPUT;
            break;
        }
        for (int k = 0; k < p->nmc; k++) p->draw[(size_t)d * p->nmc + k] = strtod(end + 1, &end);
    }
    if (!rc && (next_line(&t) || !p->scenario[0])) rc = FX_EINPUT;
    free(text);
    if (rc) {
        sw_plan_free(p);
        return fx_errf(err, rc, "%s:%d: not a flexode-sweep plan (version 2; a sweep directory of an older "
                       "flexode-sweep is rerun into a new --out)", path, lineno);
    }
    return FX_OK;
}

void sw_plan_free(sw_plan *p)
{
    free(p->colkey);
    free(p->coltmpl);
    free(p->axn);
    free(p->axoff);
    free(p->axval);
    free(p->draw);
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
        char kv[SW_KEY_MAX + SW_VAL_MAX * 2 + 2], val[SW_VAL_MAX * 2], raw[SW_VAL_MAX];
        sw_plan_value(p, i, c, raw, sizeof raw);
        if (sw_apply_tmpl(val, sizeof val, p->coltmpl[c], raw) != 0) {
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
