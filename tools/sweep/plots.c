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

/* Drawn from the last value to the first: numbers that decrease. */
static int axis_reversed(const sw_axis *a)
{
    int up = 1, down = 1;
    for (int i = 0; i < a->n; i++) {
        up &= isfinite(a->num[i]) && (i == 0 || a->num[i] > a->num[i - 1]);
        down &= isfinite(a->num[i]) && (i == 0 || a->num[i] < a->num[i - 1]);
    }
    return down && !up;
}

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

static double shown_log(int logy, double v) { return logy ? (v > 0 ? log10(v) : NAN) : v; }
static double shown(const sw_spec *s, double v) { return shown_log(s->outcome_log, v); }

/* ---- the accumulator ----
 * A map cell (block) or a line's axis value: the sums of the shown and the
 * raw outcome over the points where they are numbers, and the fail_if counts.
 * A block of one point holds that point's values exactly (v / 1 == v), so a
 * map of at most SW_MAP_CELLS values per axis is drawn as before. */
typedef struct cell {
    double zo, raw;
    int nzo, nraw, nf, nk;
} cell;

enum { ACC_NONE, ACC_LINE, ACC_MAP, ACC_MC };

struct sw_plotacc {
    int kind, nd, npoints, logy; /* logy: the spec's outcome_log */
    int nx, ny, bx, by, revx, revy; /* map: axis lengths, cells per axis, drawn reversed */
    cell *cells;                    /* map: bx * by (x-major); line: one per value of the axis */
    int stride, nkeep, nkeys, nf, nk; /* Monte Carlo: every stride-th draw kept */
    double *out, *col;
    signed char *fail;
};

/* position pos of n drawn in block pos * b / n; block k starts at ceil(k n / b) */
static int block_of(int pos, int n, int b) { return (int)((long long)pos * b / n); }
static int block_start(int k, int n, int b) { return (int)(((long long)k * n + b - 1) / b); }

int sw_plotacc_new(sw_plotacc **ap, const sw_spec *s, const sw_plan *p)
{
    sw_plotacc *a = calloc(1, sizeof *a);
    *ap = a;
    if (!a) return FX_ENOMEM;
    a->nd = s->nmc ? s->draws : 1;
    a->npoints = p->npoints;
    a->logy = s->outcome_log;
    size_t ncell = 0;
    if (s->naxes == 2) {
        a->kind = ACC_MAP;
        a->nx = s->axes[0].n;
        a->ny = s->axes[1].n;
        a->bx = a->nx < SW_MAP_CELLS ? a->nx : SW_MAP_CELLS;
        a->by = a->ny < SW_MAP_CELLS ? a->ny : SW_MAP_CELLS;
        a->revx = axis_reversed(&s->axes[0]);
        a->revy = axis_reversed(&s->axes[1]);
        ncell = (size_t)a->bx * (size_t)a->by;
    } else if (s->naxes == 1) {
        a->kind = ACC_LINE;
        ncell = (size_t)s->axes[0].n;
    } else if (s->naxes == 0 && s->nmc > 0) {
        a->kind = ACC_MC;
        a->stride = p->npoints <= SW_MC_KEEP ? 1 : (p->npoints + SW_MC_KEEP - 1) / SW_MC_KEEP;
        a->nkeep = (p->npoints + a->stride - 1) / a->stride;
        a->nkeys = s->nmc < 3 ? s->nmc : 3;
        a->out = calloc((size_t)a->nkeep, sizeof *a->out);
        a->fail = calloc((size_t)a->nkeep, sizeof *a->fail);
        a->col = calloc((size_t)a->nkeep * (size_t)a->nkeys, sizeof *a->col);
        if (!a->out || !a->fail || !a->col) return FX_ENOMEM;
        for (int j = 0; j < a->nkeep; j++) { a->out[j] = NAN; a->fail[j] = -1; }
    }
    if (ncell && !(a->cells = calloc(ncell, sizeof *a->cells))) return FX_ENOMEM;
    return FX_OK;
}

static void cell_add(cell *c, double zo, double raw, int fail)
{
    if (!isnan(zo)) { c->zo += zo; c->nzo++; }
    if (!isnan(raw)) { c->raw += raw; c->nraw++; }
    c->nk += fail >= 0;
    c->nf += fail == 1;
}

void sw_plotacc_add(sw_plotacc *a, int i, const double *colnum, double outcome, int fail)
{
    double zo = shown_log(a->logy, outcome);
    if (a->kind == ACC_MAP) {
        int g = i / a->nd, i0 = g / a->ny, i1 = g % a->ny; /* axis 1 varies fastest in the plan */
        int p0 = a->revx ? a->nx - 1 - i0 : i0, p1 = a->revy ? a->ny - 1 - i1 : i1;
        cell_add(&a->cells[(size_t)block_of(p0, a->nx, a->bx) * a->by + block_of(p1, a->ny, a->by)], zo, outcome, fail);
    } else if (a->kind == ACC_LINE) {
        cell_add(&a->cells[i / a->nd], zo, outcome, fail);
    } else if (a->kind == ACC_MC) {
        a->nk += fail >= 0;
        a->nf += fail == 1;
        if (i % a->stride) return;
        int j = i / a->stride;
        a->out[j] = outcome;
        a->fail[j] = (signed char)fail;
        for (int k = 0; k < a->nkeys; k++) a->col[(size_t)j * a->nkeys + k] = colnum[k]; /* no grid axes: key k is column k */
    }
}

void sw_plotacc_free(sw_plotacc *a)
{
    if (!a) return;
    free(a->cells);
    free(a->out);
    free(a->col);
    free(a->fail);
    free(a);
}

static double mean_or_nan(double sum, int n) { return n ? sum / n : NAN; }
static double cell_pfail(const cell *c) { return c->nk ? (double)c->nf / c->nk : NAN; }

/* the drawn coordinate of block k of an axis: its middle value's */
static double block_x(const axis_xy *o, int k, int n, int b)
{
    int lo = block_start(k, n, b), hi = block_start(k + 1, n, b) - 1;
    return o->x[(lo + hi) / 2];
}

/* z of the outcome (one draw per cell) or of P(fail) per cell, cells bx x by */
static void map_values(const sw_plotacc *a, double *zo, double *zf)
{
    for (int j = 0; j < a->by; j++)
        for (int i = 0; i < a->bx; i++) {
            const cell *c = &a->cells[(size_t)i * a->by + j];
            zo[(size_t)j * a->bx + i] = a->nd == 1 ? mean_or_nan(c->zo, c->nzo) : NAN;
            zf[(size_t)j * a->bx + i] = cell_pfail(c);
        }
}

int sw_plotacc_map(const sw_plotacc *a, int *bx, int *by, double *zo, double *zf)
{
    if (a->kind != ACC_MAP) return -1;
    *bx = a->bx;
    *by = a->by;
    if (zo && zf) map_values(a, zo, zf);
    return 0;
}

static void outcome_label(char *out, size_t n, const sw_spec *s)
{
    snprintf(out, n, s->outcome_log ? "log10 %s" : "%s", s->outcome);
}

static int plot_map(const sw_spec *s, const sw_plotacc *a, const char *path, const sw_expr *fx, fx_err *err)
{
    axis_xy ax = {0}, ay = {0};
    int nx = a->bx, ny = a->by, two = s->fail_if[0] && s->nmc == 0, rc;
    double *zo = calloc((size_t)nx * ny, sizeof *zo), *zf = calloc((size_t)nx * ny, sizeof *zf), level = NAN;
    double *xb = calloc((size_t)nx, sizeof *xb), *yb = calloc((size_t)ny, sizeof *yb);
    fx_plot *pl = fx_plot_new(two ? 1400 : 800, 640, 1, two ? 2 : 1);
    if (!zo || !zf || !xb || !yb || !pl || (rc = axis_coords(&s->axes[0], &ax, 1)) ||
        (rc = axis_coords(&s->axes[1], &ay, 1))) {
        rc = FX_ENOMEM;
        goto out;
    }
    for (int k = 0; k < nx; k++) xb[k] = block_x(&ax, k, a->nx, nx);
    for (int k = 0; k < ny; k++) yb[k] = block_x(&ay, k, a->ny, ny);
    map_values(a, zo, zf);
    const char *name;
    if (fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0) level = shown(s, level);
    else level = NAN;
    char zl[SW_KEY_MAX + 64], title[800], blocks[96] = "";
    if (nx < a->nx || ny < a->ny) /* more values than cells: each cell the mean over a block of points */
        snprintf(blocks, sizeof blocks, ", means over blocks of the %d x %d grid", a->nx, a->ny);
    outcome_label(zl, sizeof zl, s);
    for (int k = 0; k < (two ? 2 : 1); k++) {
        int pfail = s->nmc || k == 1;
        if (pfail && s->nmc) snprintf(title, sizeof title, "P(fail) over %d draws: %s%s", s->draws, s->fail_if, blocks);
        else if (pfail) snprintf(title, sizeof title, "fail: %s%s", s->fail_if, blocks[0] ? " (fraction per cell)" : "");
        else snprintf(title, sizeof title, "%s%s%s", s->outcome, isfinite(level) ? " (black: fail_if boundary)" : "", blocks);
        fx_plot_panel(pl, k, title, ax.label, ay.label);
        fx_plot_heatmap(pl, k, xb, nx, yb, ny, pfail ? zf : zo, pfail ? (s->nmc ? "P(fail)" : "fail (1) / safe (0)") : zl,
                        pfail ? 0.5 : level);
    }
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(zo);
    free(zf);
    free(xb);
    free(yb);
    axis_free(&ax);
    axis_free(&ay);
    return rc;
}

static int plot_line(const sw_spec *s, const sw_plotacc *a, const char *path, const sw_expr *fx, fx_err *err)
{
    axis_xy ax = {0};
    int n = s->axes[0].n, nd = a->nd, rc;
    double *y = calloc((size_t)n * 3, sizeof *y), level;
    fx_plot *pl = fx_plot_new(900, 560, 1, 1);
    if (!y || !pl || (rc = axis_coords(&s->axes[0], &ax, 0))) { rc = FX_ENOMEM; goto out; }
    char yl[SW_KEY_MAX + 64];
    outcome_label(yl, sizeof yl, s);
    for (int i = 0; i < n; i++) {
        const cell *c = &a->cells[ax.perm[i]];
        double p = cell_pfail(c), lo, hi;
        sw_wilson((int)lround(p * c->nk), c->nk, 1.959964, &lo, &hi);
        y[i] = nd > 1 ? p : mean_or_nan(c->zo, c->nzo);
        y[n + i] = nd > 1 ? lo : (c->nf == 1 ? y[i] : NAN);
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
 * one line per value of the first (a log y axis when outcome_log); the map's
 * cells, so at most SW_MAP_CELLS points per line (means over blocks beyond). */
static int plot_curves(const sw_spec *s, const sw_plotacc *a, const char *path, const sw_expr *fx, fx_err *err)
{
    axis_xy ay = {0};
    const sw_axis *a0 = &s->axes[0];
    int nc = a0->n, n = a->by, rc;
    double *y = calloc((size_t)n, sizeof *y), *x = calloc((size_t)n, sizeof *x), level;
    fx_plot *pl = fx_plot_new(1000, 620, 1, 1);
    if (!y || !x || !pl || (rc = axis_coords(&s->axes[1], &ay, 0))) { rc = FX_ENOMEM; goto out; }
    for (int k = 0; k < n; k++) x[k] = block_x(&ay, k, a->ny, n);
    char title[SW_KEY_MAX * 3 + 128];
    snprintf(title, sizeof title, "%s against %s, one line per %s%s", s->outcome, s->axes[1].key, a0->key,
             n < a->ny ? " (means over blocks)" : "");
    fx_plot_panel(pl, 0, title, ay.label, s->outcome);
    fx_plot_logx(pl, 0, ay.logx);
    fx_plot_logy(pl, 0, s->outcome_log);
    for (int c = 0; c < nc; c++) {
        for (int i = 0; i < n; i++) {
            const cell *e = &a->cells[(size_t)c * a->by + i];
            y[i] = mean_or_nan(e->raw, e->nraw);
        }
        fx_plot_series(pl, 0, x, y, n, a0->val[c], c, FX_PLOT_SOLID);
        fx_plot_series(pl, 0, x, y, n, NULL, c, FX_PLOT_DOTS);
    }
    const char *name;
    if (fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0 && isfinite(level)) {
        /* a dashed series in a colour of its own (a labelled hline would reuse the first line's) */
        double lx[2] = {x[0], x[n - 1]}, ly[2] = {level, level};
        fx_plot_series(pl, 0, lx, ly, 2, "fail_if threshold", nc < 7 ? 7 : nc, FX_PLOT_DASHED);
    }
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(y);
    free(x);
    axis_free(&ay);
    return rc;
}

static int categorical(const sw_axis *a)
{
    for (int i = 0; i < a->n; i++)
        if (isfinite(a->num[i])) return 0;
    return 1;
}

/* Bins of the shown outcome of the kept draws; returns the number of finite values. */
static int histogram(const sw_spec *s, const sw_plotacc *a, double *counts, int nb, double *lo, double *hi)
{
    int n = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < a->nkeep; i++) {
        double v = shown(s, a->out[i]);
        if (!isfinite(v)) continue;
        n++;
        *lo = v < *lo ? v : *lo;
        *hi = v > *hi ? v : *hi;
    }
    if (n == 0) return 0;
    if (*hi == *lo) { *lo -= 0.5; *hi += 0.5; }
    for (int i = 0; i < a->nkeep; i++) {
        double v = shown(s, a->out[i]);
        if (!isfinite(v)) continue;
        int b = (int)((v - *lo) / (*hi - *lo) * nb);
        counts[b >= nb ? nb - 1 : b]++;
    }
    return n;
}

/* Outcome against uncertain key k (panel 1 + k): safe points and failing points. */
static void scatter(fx_plot *pl, const sw_spec *s, const sw_plotacc *a, int k, double *x, double *y)
{
    int nf = 0, ns = 0, n = a->nkeep;
    for (int i = 0; i < n; i++) {
        double xv = a->col[(size_t)i * a->nkeys + k], yv = shown(s, a->out[i]);
        if (a->fail[i] == 1) { x[n + nf] = xv; y[n + nf++] = yv; }
        else { x[ns] = xv; y[ns++] = yv; }
    }
    char yl[SW_KEY_MAX + 64];
    outcome_label(yl, sizeof yl, s);
    char title[64] = "each draw";
    if (a->stride > 1) snprintf(title, sizeof title, "1 draw in %d", a->stride);
    fx_plot_panel(pl, 1 + k, title, s->mc[k].key, yl);
    fx_plot_series(pl, 1 + k, x, y, ns, "safe", 0, FX_PLOT_DOTS);
    fx_plot_series(pl, 1 + k, x + n, y + n, nf, "fail_if true", RED, FX_PLOT_DOTS);
}

static int plot_mc(const sw_spec *s, const sw_plotacc *a, const char *path, const sw_expr *fx, fx_err *err)
{
    int nb = (int)sqrt((double)a->nkeep), nk = a->nk, nf = a->nf, rc, nkeys = a->nkeys;
    nb = nb < 5 ? 5 : nb > 40 ? 40 : nb;
    double *counts = calloc((size_t)nb, sizeof *counts), lo, hi, plo, phi, level;
    double *xy = calloc((size_t)a->nkeep * 4, sizeof *xy);
    fx_plot *pl = fx_plot_new(700 * (1 + nkeys), 600, 1, 1 + nkeys);
    if (!counts || !xy || !pl) { rc = FX_ENOMEM; goto out; }
    sw_wilson(nf, nk, 1.959964, &plo, &phi);
    char title[320], xl[SW_KEY_MAX + 64], kept[96] = "";
    if (a->stride > 1) snprintf(kept, sizeof kept, "; 1 draw in %d plotted", a->stride);
    if (s->fail_if[0])
        snprintf(title, sizeof title, "P(fail) = %d/%d = %.3f, Wilson 95 %% CI [%.3f, %.3f]%s", nf, nk,
                 nk ? (double)nf / nk : 0.0, plo, phi, kept);
    else
        snprintf(title, sizeof title, "%d draws%s", a->npoints, kept);
    outcome_label(xl, sizeof xl, s);
    fx_plot_panel(pl, 0, title, xl, "draws");
    if (histogram(s, a, counts, nb, &lo, &hi) > 0) fx_plot_bars(pl, 0, lo, hi, counts, nb, s->outcome);
    const char *name;
    if (fx && sw_expr_threshold(fx, &name, &level) && strcmp(name, s->outcome) == 0 && isfinite(shown(s, level)))
        fx_plot_vline(pl, 0, shown(s, level), "fail_if threshold");
    for (int k = 0; k < nkeys; k++) scatter(pl, s, a, k, xy, xy + 2 * a->nkeep);
    rc = fx_plot_save(pl, path, err);
out:
    fx_plot_free(pl);
    free(counts);
    free(xy);
    return rc;
}

int sw_plots(const sw_spec *s, const sw_plan *p, const sw_plotacc *a, const char *dir, fx_err *err)
{
    char path[SW_PATH_MAX];
    sw_expr *fx = NULL;
    (void)p;
    snprintf(path, sizeof path, "%s/plots", dir);
    int rc = sw_mkdir_p(path, err);
    if (!rc && s->fail_if[0]) rc = sw_expr_parse(&fx, s->fail_if, err);
    if (!rc && a->kind == ACC_MAP) {
        snprintf(path, sizeof path, "%s/plots/safety_map.png", dir);
        rc = plot_map(s, a, path, fx, err);
        /* one line per name: up to SW_MAP_CELLS names (the map's cells) */
        if (!rc && s->nmc == 0 && categorical(&s->axes[0]) && a->bx == a->nx) {
            snprintf(path, sizeof path, "%s/plots/curves.png", dir);
            rc = plot_curves(s, a, path, fx, err);
        }
    } else if (!rc && a->kind == ACC_LINE) {
        snprintf(path, sizeof path, "%s/plots/line.png", dir);
        rc = plot_line(s, a, path, fx, err);
    } else if (!rc && a->kind == ACC_MC) {
        snprintf(path, sizeof path, "%s/plots/montecarlo.png", dir);
        rc = plot_mc(s, a, path, fx, err);
    }
    sw_expr_free(fx);
    return rc;
}
