/* tools/sweep/plots.c — the sweep's figures (engine/plot.h).
 *   two grid keys:  plots/safety_map.png — heat map of the outcome with the
 *                   failure boundary (the fail_if threshold as a contour), and
 *                   beside it the failure map (0/1, or P(fail) per cell with draws);
 *   one grid key:   plots/line.png — outcome (or P(fail)) against the key;
 *                   when the first of the two keys is a list of names (not
 *                   numbers), also plots/curves.png — the outcome against the
 *                   second key, one line per name, with the fail_if threshold;
 *   Monte Carlo:    plots/montecarlo.png — histogram of the outcome with the
 *                   threshold and P(fail) with its Wilson 95 % interval, and the
 *                   outcome against each uncertain key (the first three). */
#include "sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot.h"

#define RED 3 /* palette index used for failing points (any distinct colour) */

typedef struct axis_xy {
    double *x;   /* n increasing coordinates */
    int *perm;   /* perm[k]: the axis value index drawn at position k */
    int logx;
    char label[SW_KEY_MAX + 16];
} axis_xy;

/* Coordinates of a grid axis: its numbers when monotonic, else 0..n-1. A log
 * range on a map is drawn in log10 coordinates (linear axis): fx_plot_heatmap
 * puts cell edges at arithmetic midpoints, which on a log axis are not the
 * cells' geometric edges (and the first one can fall below zero). */
static int axis_coords(const sw_axis *a, axis_xy *o, int for_map)
{
    int n = a->n, up = 1, down = 1;
    o->x = calloc((size_t)n, sizeof *o->x);
    o->perm = calloc((size_t)n, sizeof *o->perm);
    if (!o->x || !o->perm) return FX_ENOMEM;
    for (int i = 0; i < n; i++) {
        up &= isfinite(a->num[i]) && (i == 0 || a->num[i] > a->num[i - 1]);
        down &= isfinite(a->num[i]) && (i == 0 || a->num[i] < a->num[i - 1]);
    }
    for (int k = 0; k < n; k++) {
        o->perm[k] = down && !up ? n - 1 - k : k;
        o->x[k] = up || down ? a->num[o->perm[k]] : k;
        if (for_map && a->range == SW_LOG) o->x[k] = log10(o->x[k]);
    }
    o->logx = !for_map && a->range == SW_LOG;
    snprintf(o->label, sizeof o->label, "%s%s%s", for_map && a->range == SW_LOG ? "log10 " : "", a->key,
             up || down ? "" : " (index)");
    return FX_OK;
}

static void axis_free(axis_xy *o)
{
    free(o->x);
    free(o->perm);
}

/* Failure fraction over the draws of grid cell g (NaN if none known); *n known. */
static double cell_pfail(const sw_table *t, int g, int nd, int *n)
{
    int k = 0;
    *n = 0;
    for (int d = 0; d < nd; d++) {
        int f = t->fail[g * nd + d];
        *n += f >= 0;
        k += f == 1;
    }
    return *n ? (double)k / *n : NAN;
}

static double shown(const sw_spec *s, double v) { return s->outcome_log ? (v > 0 ? log10(v) : NAN) : v; }

/* z of the outcome (one draw per cell) or of P(fail) per cell */
static void map_values(const sw_spec *s, const sw_table *t, const axis_xy *ax, const axis_xy *ay,
                       double *zo, double *zf)
{
    int nx = s->axes[0].n, ny = s->axes[1].n, nd = s->nmc ? s->draws : 1, n;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            int g = ax->perm[i] * ny + ay->perm[j]; /* axis 1 varies fastest in the plan */
            zo[j * nx + i] = nd == 1 ? shown(s, t->outcome[g]) : NAN;
            zf[j * nx + i] = cell_pfail(t, g, nd, &n);
        }
}

static void outcome_label(char *out, size_t n, const sw_spec *s)
{
    snprintf(out, n, s->outcome_log ? "log10 %s" : "%s", s->outcome);
}

static int plot_map(const sw_spec *s, const sw_table *t, const char *path, const sw_expr *fx, fx_err *err)
{
    axis_xy ax = {0}, ay = {0};
    int nx = s->axes[0].n, ny = s->axes[1].n, two = s->fail_if[0] && s->nmc == 0, rc;
    double *zo = calloc((size_t)nx * ny, sizeof *zo), *zf = calloc((size_t)nx * ny, sizeof *zf), level = NAN;
    fx_plot *pl = fx_plot_new(two ? 1400 : 800, 640, 1, two ? 2 : 1);
    if (!zo || !zf || !pl || (rc = axis_coords(&s->axes[0], &ax, 1)) || (rc = axis_coords(&s->axes[1], &ay, 1))) {
        rc = FX_ENOMEM;
        goto out;
    }
    map_values(s, t, &ax, &ay, zo, zf);
    const char *name;
    if (fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0) level = shown(s, level);
    else level = NAN;
    char zl[SW_KEY_MAX + 64], title[700];
    outcome_label(zl, sizeof zl, s);
    for (int k = 0; k < (two ? 2 : 1); k++) {
        int pfail = s->nmc || k == 1;
        if (pfail && s->nmc) snprintf(title, sizeof title, "P(fail) over %d draws: %s", s->draws, s->fail_if);
        else if (pfail) snprintf(title, sizeof title, "fail: %s", s->fail_if);
        else snprintf(title, sizeof title, "%s%s", s->outcome, isfinite(level) ? " (black: fail_if boundary)" : "");
        fx_plot_panel(pl, k, title, ax.label, ay.label);
        fx_plot_heatmap(pl, k, ax.x, nx, ay.x, ny, pfail ? zf : zo, pfail ? (s->nmc ? "P(fail)" : "fail (1) / safe (0)") : zl,
                        pfail ? 0.5 : level);
    }
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(zo);
    free(zf);
    axis_free(&ax);
    axis_free(&ay);
    return rc;
}

static int plot_line(const sw_spec *s, const sw_table *t, const char *path, const sw_expr *fx, fx_err *err)
{
    axis_xy ax = {0};
    int n = s->axes[0].n, nd = s->nmc ? s->draws : 1, rc, k;
    double *y = calloc((size_t)n * 3, sizeof *y), level;
    fx_plot *pl = fx_plot_new(900, 560, 1, 1);
    if (!y || !pl || (rc = axis_coords(&s->axes[0], &ax, 0))) { rc = FX_ENOMEM; goto out; }
    char yl[SW_KEY_MAX + 64];
    outcome_label(yl, sizeof yl, s);
    for (int i = 0; i < n; i++) {
        int g = ax.perm[i];
        double p = cell_pfail(t, g, nd, &k), lo, hi;
        sw_wilson((int)lround(p * k), k, 1.959964, &lo, &hi);
        y[i] = nd > 1 ? p : shown(s, t->outcome[g]);
        y[n + i] = nd > 1 ? lo : (t->fail[g] == 1 ? y[i] : NAN);
        y[2 * n + i] = nd > 1 ? hi : NAN;
    }
    fx_plot_panel(pl, 0, nd > 1 ? s->fail_if : s->outcome, ax.label, nd > 1 ? "P(fail), Wilson 95 % CI" : yl);
    fx_plot_logx(pl, 0, ax.logx);
    fx_plot_series(pl, 0, ax.x, y, n, nd > 1 ? "P(fail)" : s->outcome, 0, FX_PLOT_SOLID);
    fx_plot_series(pl, 0, ax.x, y + n, n, nd > 1 ? "95 % CI" : "fail_if true", nd > 1 ? 1 : RED,
                   nd > 1 ? FX_PLOT_DASHED : FX_PLOT_DOTS);
    if (nd > 1) fx_plot_series(pl, 0, ax.x, y + 2 * n, n, NULL, 1, FX_PLOT_DASHED);
    const char *name;
    if (nd == 1 && fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0 && isfinite(shown(s, level)))
        fx_plot_hline(pl, 0, shown(s, level), "fail_if threshold");
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(y);
    axis_free(&ax);
    return rc;
}

/* Two grid keys, the first categorical: the outcome against the second key,
 * one line per value of the first (a log y axis when outcome_log). */
static int plot_curves(const sw_spec *s, const sw_table *t, const char *path, const sw_expr *fx, fx_err *err)
{
    axis_xy ay = {0};
    const sw_axis *a0 = &s->axes[0];
    int nc = a0->n, n = s->axes[1].n, rc;
    double *y = calloc((size_t)n, sizeof *y), level;
    fx_plot *pl = fx_plot_new(1000, 620, 1, 1);
    if (!y || !pl || (rc = axis_coords(&s->axes[1], &ay, 0))) { rc = FX_ENOMEM; goto out; }
    char title[SW_KEY_MAX * 3 + 64];
    snprintf(title, sizeof title, "%s against %s, one line per %s", s->outcome, s->axes[1].key, a0->key);
    fx_plot_panel(pl, 0, title, ay.label, s->outcome);
    fx_plot_logx(pl, 0, ay.logx);
    fx_plot_logy(pl, 0, s->outcome_log);
    for (int c = 0; c < nc; c++) {
        for (int i = 0; i < n; i++) y[i] = t->outcome[c * n + ay.perm[i]]; /* axis 1 varies fastest */
        fx_plot_series(pl, 0, ay.x, y, n, a0->val[c], c, FX_PLOT_SOLID);
        fx_plot_series(pl, 0, ay.x, y, n, NULL, c, FX_PLOT_DOTS);
    }
    const char *name;
    if (fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0 && isfinite(level)) {
        /* a dashed series in a colour of its own (a labelled hline would reuse the first line's) */
        double lx[2] = {ay.x[0], ay.x[n - 1]}, ly[2] = {level, level};
        fx_plot_series(pl, 0, lx, ly, 2, "fail_if threshold", nc < 7 ? 7 : nc, FX_PLOT_DASHED);
    }
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(y);
    axis_free(&ay);
    return rc;
}

static int categorical(const sw_axis *a)
{
    for (int i = 0; i < a->n; i++)
        if (isfinite(a->num[i])) return 0;
    return 1;
}

/* Bins of the shown outcome; returns the number of finite values. */
static int histogram(const sw_spec *s, const sw_table *t, double *counts, int nb, double *lo, double *hi)
{
    int n = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < t->npoints; i++) {
        double v = shown(s, t->outcome[i]);
        if (!isfinite(v)) continue;
        n++;
        *lo = v < *lo ? v : *lo;
        *hi = v > *hi ? v : *hi;
    }
    if (n == 0) return 0;
    if (*hi == *lo) { *lo -= 0.5; *hi += 0.5; }
    for (int i = 0; i < t->npoints; i++) {
        double v = shown(s, t->outcome[i]);
        if (!isfinite(v)) continue;
        int b = (int)((v - *lo) / (*hi - *lo) * nb);
        counts[b >= nb ? nb - 1 : b]++;
    }
    return n;
}

/* Outcome against uncertain key k (panel 1 + k): safe points and failing points. */
static void scatter(fx_plot *pl, const sw_spec *s, const sw_table *t, int k, double *x, double *y)
{
    int nf = 0, ns = 0, n = t->npoints;
    for (int i = 0; i < n; i++) {
        double xv = t->colnum[(size_t)i * t->ncols + s->naxes + k], yv = shown(s, t->outcome[i]);
        if (t->fail[i] == 1) { x[n + nf] = xv; y[n + nf++] = yv; }
        else { x[ns] = xv; y[ns++] = yv; }
    }
    char yl[SW_KEY_MAX + 64];
    outcome_label(yl, sizeof yl, s);
    fx_plot_panel(pl, 1 + k, "each draw", s->mc[k].key, yl);
    fx_plot_series(pl, 1 + k, x, y, ns, "safe", 0, FX_PLOT_DOTS);
    fx_plot_series(pl, 1 + k, x + n, y + n, nf, "fail_if true", RED, FX_PLOT_DOTS);
}

static int plot_mc(const sw_spec *s, const sw_table *t, const char *path, const sw_expr *fx, fx_err *err)
{
    int nb = (int)sqrt((double)t->npoints), nk = 0, nf = 0, rc, nkeys = s->nmc < 3 ? s->nmc : 3;
    nb = nb < 5 ? 5 : nb > 40 ? 40 : nb;
    double *counts = calloc((size_t)nb, sizeof *counts), lo, hi, plo, phi, level;
    double *xy = calloc((size_t)t->npoints * 4, sizeof *xy);
    fx_plot *pl = fx_plot_new(700 * (1 + nkeys), 600, 1, 1 + nkeys);
    if (!counts || !xy || !pl) { rc = FX_ENOMEM; goto out; }
    for (int i = 0; i < t->npoints; i++) {
        nk += t->fail[i] >= 0;
        nf += t->fail[i] == 1;
    }
    sw_wilson(nf, nk, 1.959964, &plo, &phi);
    char title[256], xl[SW_KEY_MAX + 64];
    if (s->fail_if[0])
        snprintf(title, sizeof title, "P(fail) = %d/%d = %.3f, Wilson 95 %% CI [%.3f, %.3f]", nf, nk,
                 nk ? (double)nf / nk : 0.0, plo, phi);
    else
        snprintf(title, sizeof title, "%d draws", t->npoints);
    outcome_label(xl, sizeof xl, s);
    fx_plot_panel(pl, 0, title, xl, "draws");
    if (histogram(s, t, counts, nb, &lo, &hi) > 0) fx_plot_bars(pl, 0, lo, hi, counts, nb, s->outcome);
    const char *name;
    if (fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0 && isfinite(shown(s, level)))
        fx_plot_vline(pl, 0, shown(s, level), "fail_if threshold");
    for (int k = 0; k < nkeys; k++) scatter(pl, s, t, k, xy, xy + 2 * t->npoints);
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(counts);
    free(xy);
    return rc;
}

int sw_plots(const sw_spec *s, const sw_plan *p, const sw_table *t, const char *dir, fx_err *err)
{
    char path[SW_PATH_MAX];
    sw_expr *fx = NULL;
    (void)p;
    snprintf(path, sizeof path, "%s/plots", dir);
    int rc = sw_mkdir_p(path, err);
    if (!rc && s->fail_if[0]) rc = sw_expr_parse(&fx, s->fail_if, err);
    if (!rc && s->naxes == 2) {
        snprintf(path, sizeof path, "%s/plots/safety_map.png", dir);
        rc = plot_map(s, t, path, fx, err);
        if (!rc && s->nmc == 0 && categorical(&s->axes[0])) {
            snprintf(path, sizeof path, "%s/plots/curves.png", dir);
            rc = plot_curves(s, t, path, fx, err);
        }
    } else if (!rc && s->naxes == 1) {
        snprintf(path, sizeof path, "%s/plots/line.png", dir);
        rc = plot_line(s, t, path, fx, err);
    }
    if (!rc && s->naxes == 0 && s->nmc > 0) {
        snprintf(path, sizeof path, "%s/plots/montecarlo.png", dir);
        rc = plot_mc(s, t, path, fx, err);
    }
    sw_expr_free(fx);
    return rc;
}
