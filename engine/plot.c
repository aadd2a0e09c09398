/* engine/plot.c — paper-style figures drawn with cairo's image surface.
 *
 * Design note. The add calls (series, heat map, bars, ...) only copy data into
 * the panel; everything is laid out and drawn in fx_plot_save, when all data
 * are known, so auto ranges see every series and saving twice gives the same
 * bytes. The add calls are void, so a bad argument or a failed allocation is
 * remembered (first one wins) and returned by fx_plot_save, which then writes
 * nothing.
 *
 * Per panel, drawing runs as a fixed list of stages:
 *   extent -> ranges -> ticks and margins (layout) -> grid -> clipped data
 *   (heat map, contour, bars, series, reference lines) -> box, ticks, labels,
 *   title -> legend -> colour bar.
 * Every data point goes through ax_map() (linear or log10) and then through a
 * "pen" that clips each segment to a guard rectangle (Liang–Barsky), so points
 * far outside a fixed range neither overflow cairo's 24.8 fixed-point
 * coordinates nor distort the visible part of the line. A long series is
 * decimated per pixel column (first, min, max, last of each run of points in
 * one column), which keeps the drawn envelope while cutting the path to ~4
 * points per column. */
#include "plot.h"
#include "png_io.h"

#include <cairo.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PLOT_PI 3.14159265358979323846
#define MAX_TICKS 128 /* log axes: 9 minor ticks per decade over <= 10 decades */

/* Layout in pixels, chosen to read well at 1200x800 with 2x2 panels. */
enum {
    FS_TITLE = 14, FS_LABEL = 12, FS_TICK = 11, FS_EXP = 8, FS_LEGEND = 11,
    PAD = 8,          /* space around a panel's content */
    TICK_LEN = 5, MINOR_LEN = 3, TICK_GAP = 4, /* tick line, then label */
    CBAR_GAP = 12, CBAR_W = 16,
    LEG_SAMPLE = 24, LEG_ROW = 17
};
/* DejaVu Sans cap height is 0.73 em: used to centre digits on a tick. */
#define CAP(size) (0.73 * (size))

/* matplotlib's tab10 without its grey (grey is for NaN cells and reference
 * lines), olive swapped for cyan: distinct on white and in greyscale print. */
static const double PALETTE[8][3] = {
    {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
    {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
    {0.890, 0.467, 0.761}, {0.090, 0.745, 0.812}};
static const double GREY_REF[3] = {0.35, 0.35, 0.35};

typedef struct series {
    double *x, *y;
    int n;
    char *label;
    int color, style;
} series;

typedef struct refline {
    double v;
    int vertical;
    char *label;
    int color; /* -1: unlabelled, drawn grey */
} refline;

typedef struct barset {
    double lo, hi, *counts;
    int nbins;
    char *label;
    int color;
} barset;

typedef struct heatmap {
    double *x, *y, *z;   /* centres (nx), (ny); z (ny x nx) row-major */
    double *ex, *ey;     /* cell edges (nx+1), (ny+1): midpoints between centres */
    int nx, ny;
    char *zlabel;
    double level;        /* contour level; not finite: no contour */
} heatmap;

typedef struct axis_cfg {
    int log, fixed;
    double lo, hi;
} axis_cfg;

typedef struct panel {
    char *title, *xlabel, *ylabel;
    axis_cfg cx, cy;
    series *s;
    int ns, cap_s;
    refline *r;
    int nr, cap_r;
    barset *b;
    int nb, cap_b;
    heatmap *hm;
    int next_color; /* palette cycles per panel, as in matplotlib's axes */
} panel;

struct fx_plot {
    int w, h, rows, cols;
    panel *pan;
    int code;   /* first deferred error, FX_OK if none */
    fx_err err;
};

/* ---- draw-time state: rebuilt on each save, never stored ---- */

typedef struct tick {
    double v;
    int major;
    char text[48]; /* UTF-8, with a true minus sign */
    char sup[24];  /* superscript after text ("10" then "-3"), or empty */
} tick;

typedef struct axis {
    int log;
    double lo, hi;   /* data range */
    double tlo, thi; /* transformed range (log10 on log axes) */
    double p0, p1;   /* pixel positions of lo and hi */
    tick t[MAX_TICKS];
    int nt;
} axis;

typedef struct frame {
    double x0, y0, x1, y1; /* plot area, integer pixels, y0 on top */
    axis ax, ay, az;       /* az: colour bar, only with a heat map */
    double zlo, zhi;
} frame;

/* ================= building the figure (no drawing) ================= */

__attribute__((format(printf, 3, 4)))
static void defer(fx_plot *p, int code, const char *fmt, ...)
{
    va_list ap;
    if (p->code != FX_OK) return; /* the first error is the one to fix */
    p->code = code;
    va_start(ap, fmt);
    vsnprintf(p->err.msg, sizeof p->err.msg, fmt, ap);
    va_end(ap);
}

static char *dup_str(fx_plot *p, const char *s)
{
    char *d;
    size_t n;
    if (!s) return NULL;
    n = strlen(s) + 1;
    d = malloc(n);
    if (!d) {
        defer(p, FX_ENOMEM, "plot: out of memory copying label \"%.40s\"", s);
        return NULL;
    }
    return memcpy(d, s, n);
}

static double *dup_doubles(fx_plot *p, const double *v, size_t n)
{
    double *d = malloc((n ? n : 1) * sizeof *d);
    if (!d) {
        defer(p, FX_ENOMEM, "plot: out of memory copying %zu values", n);
        return NULL;
    }
    if (n) memcpy(d, v, n * sizeof *d);
    return d;
}

/* Makes room for one more element in a growable array. */
static int grow(fx_plot *p, void **arr, int *cap, int n, size_t elem)
{
    void *a;
    int c;
    if (n < *cap) return 0;
    c = *cap ? 2 * *cap : 4;
    a = realloc(*arr, (size_t)c * elem);
    if (!a) {
        defer(p, FX_ENOMEM, "plot: out of memory adding an item to a panel");
        return -1;
    }
    *arr = a;
    *cap = c;
    return 0;
}

static panel *panel_at(fx_plot *p, int idx, const char *fn)
{
    int n = p->rows * p->cols;
    if (idx < 0 || idx >= n) {
        defer(p, FX_EINPUT, "%s: panel index %d out of range (figure has %d panels)", fn, idx, n);
        return NULL;
    }
    return &p->pan[idx];
}

static int next_color(panel *pn, int color)
{
    return color >= 0 ? color % 8 : pn->next_color++ % 8;
}

fx_plot *fx_plot_new(int width, int height, int rows, int cols)
{
    fx_plot *p;
    /* cairo image surfaces are limited to 32767 px a side */
    if (width < 1 || height < 1 || width > 32767 || height > 32767) return NULL;
    if (rows < 1 || cols < 1 || rows > 64 || cols > 64) return NULL;
    p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->pan = calloc((size_t)rows * (size_t)cols, sizeof *p->pan);
    if (!p->pan) {
        free(p);
        return NULL;
    }
    p->w = width;
    p->h = height;
    p->rows = rows;
    p->cols = cols;
    return p;
}

static void heatmap_free(heatmap *h)
{
    if (!h) return;
    free(h->x);
    free(h->y);
    free(h->z);
    free(h->ex);
    free(h->ey);
    free(h->zlabel);
    free(h);
}

static void panel_free(panel *pn)
{
    for (int i = 0; i < pn->ns; i++) {
        free(pn->s[i].x);
        free(pn->s[i].y);
        free(pn->s[i].label);
    }
    for (int i = 0; i < pn->nr; i++) free(pn->r[i].label);
    for (int i = 0; i < pn->nb; i++) {
        free(pn->b[i].counts);
        free(pn->b[i].label);
    }
    free(pn->s);
    free(pn->r);
    free(pn->b);
    heatmap_free(pn->hm);
    free(pn->title);
    free(pn->xlabel);
    free(pn->ylabel);
}

void fx_plot_free(fx_plot *p)
{
    if (!p) return;
    for (int i = 0; i < p->rows * p->cols; i++) panel_free(&p->pan[i]);
    free(p->pan);
    free(p);
}

void fx_plot_panel(fx_plot *p, int idx, const char *title, const char *xlabel, const char *ylabel)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_panel") : NULL;
    if (!pn) return;
    free(pn->title);
    free(pn->xlabel);
    free(pn->ylabel);
    pn->title = dup_str(p, title);
    pn->xlabel = dup_str(p, xlabel);
    pn->ylabel = dup_str(p, ylabel);
}

void fx_plot_logx(fx_plot *p, int idx, int on)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_logx") : NULL;
    if (pn) pn->cx.log = on != 0;
}

void fx_plot_logy(fx_plot *p, int idx, int on)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_logy") : NULL;
    if (pn) pn->cy.log = on != 0;
}

static void set_range(fx_plot *p, axis_cfg *c, double lo, double hi, const char *fn, int idx)
{
    if (!isfinite(hi - lo) || !(lo < hi)) { /* also catches NaN and +-inf */
        defer(p, FX_EINPUT, "%s: panel %d range [%g, %g]: must be finite with lo < hi and a finite span", fn, idx, lo, hi);
        return;
    }
    c->fixed = 1;
    c->lo = lo;
    c->hi = hi;
}

void fx_plot_xrange(fx_plot *p, int idx, double lo, double hi)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_xrange") : NULL;
    if (pn) set_range(p, &pn->cx, lo, hi, "fx_plot_xrange", idx);
}

void fx_plot_yrange(fx_plot *p, int idx, double lo, double hi)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_yrange") : NULL;
    if (pn) set_range(p, &pn->cy, lo, hi, "fx_plot_yrange", idx);
}

void fx_plot_series(fx_plot *p, int idx, const double *x, const double *y, int n,
                    const char *label, int color, int style)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_series") : NULL;
    series *s;
    if (!pn) return;
    if (n < 0 || (n > 0 && (!x || !y))) {
        defer(p, FX_EINPUT, "fx_plot_series: panel %d n = %d: needs n >= 0 and x, y not NULL", idx, n);
        return;
    }
    if (style < FX_PLOT_SOLID || style > FX_PLOT_DOTS) {
        defer(p, FX_EINPUT, "fx_plot_series: panel %d style = %d: must be FX_PLOT_SOLID, _DASHED or _DOTS", idx, style);
        return;
    }
    if (grow(p, (void **)&pn->s, &pn->cap_s, pn->ns, sizeof *pn->s)) return;
    s = &pn->s[pn->ns];
    s->x = dup_doubles(p, x, (size_t)n);
    s->y = dup_doubles(p, y, (size_t)n);
    s->label = dup_str(p, label);
    s->n = n;
    s->color = next_color(pn, color);
    s->style = style;
    pn->ns++; /* even on a failed copy, so panel_free frees what was got */
    if (!s->x || !s->y) s->n = 0;
}

static void add_refline(fx_plot *p, int idx, double v, const char *label, int vertical)
{
    const char *fn = vertical ? "fx_plot_vline" : "fx_plot_hline";
    panel *pn = p ? panel_at(p, idx, fn) : NULL;
    refline *r;
    if (!pn) return;
    if (!isfinite(v)) {
        defer(p, FX_EINPUT, "%s: panel %d value = %g: must be finite", fn, idx, v);
        return;
    }
    if (grow(p, (void **)&pn->r, &pn->cap_r, pn->nr, sizeof *pn->r)) return;
    r = &pn->r[pn->nr++];
    r->v = v;
    r->vertical = vertical;
    r->label = dup_str(p, label);
    /* an unlabelled line is a plain reference (grey); a labelled one must be
     * told apart in the legend, so it takes a palette colour */
    r->color = label ? next_color(pn, -1) : -1;
}

void fx_plot_hline(fx_plot *p, int idx, double y, const char *label) { add_refline(p, idx, y, label, 0); }
void fx_plot_vline(fx_plot *p, int idx, double x, const char *label) { add_refline(p, idx, x, label, 1); }

/* Checks that c[0..n) is finite and strictly increasing; names the first bad one. */
static int check_centres(fx_plot *p, const double *c, int n, const char *name, int idx)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(c[i]) || (i > 0 && !(c[i] > c[i - 1]))) {
            defer(p, FX_EINPUT, "fx_plot_heatmap: panel %d %s[%d] = %g: cell centres must be finite and strictly increasing",
                  idx, name, i, c[i]);
            return -1;
        }
    }
    return 0;
}

/* Cell edges: midpoints between centres, the outer ones mirrored; a single
 * cell is 1 wide (there is no spacing to copy). */
static double *cell_edges(fx_plot *p, const double *c, int n)
{
    double *e = malloc(((size_t)n + 1) * sizeof *e);
    if (!e) {
        defer(p, FX_ENOMEM, "fx_plot_heatmap: out of memory");
        return NULL;
    }
    for (int i = 1; i < n; i++) e[i] = 0.5 * (c[i - 1] + c[i]);
    e[0] = n > 1 ? c[0] - 0.5 * (c[1] - c[0]) : c[0] - 0.5;
    e[n] = n > 1 ? c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]) : c[0] + 0.5;
    return e;
}

void fx_plot_heatmap(fx_plot *p, int idx, const double *x, int nx, const double *y, int ny,
                     const double *z, const char *zlabel, double level)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_heatmap") : NULL;
    heatmap *h;
    if (!pn) return;
    if (nx < 1 || ny < 1 || !x || !y || !z) {
        defer(p, FX_EINPUT, "fx_plot_heatmap: panel %d nx = %d, ny = %d: needs nx, ny >= 1 and x, y, z not NULL", idx, nx, ny);
        return;
    }
    if (check_centres(p, x, nx, "x", idx) || check_centres(p, y, ny, "y", idx)) return;
    h = calloc(1, sizeof *h);
    if (!h) {
        defer(p, FX_ENOMEM, "fx_plot_heatmap: out of memory");
        return;
    }
    heatmap_free(pn->hm); /* one heat map per panel: the last call wins */
    pn->hm = h;
    h->nx = nx;
    h->ny = ny;
    h->level = level;
    h->x = dup_doubles(p, x, (size_t)nx);
    h->y = dup_doubles(p, y, (size_t)ny);
    h->z = dup_doubles(p, z, (size_t)nx * (size_t)ny);
    h->ex = cell_edges(p, x, nx);
    h->ey = cell_edges(p, y, ny);
    h->zlabel = dup_str(p, zlabel);
}

void fx_plot_bars(fx_plot *p, int idx, double lo, double hi, const double *counts, int nbins,
                  const char *label)
{
    panel *pn = p ? panel_at(p, idx, "fx_plot_bars") : NULL;
    barset *b;
    if (!pn) return;
    if (nbins < 1 || !counts || !isfinite(lo) || !isfinite(hi) || !(lo < hi)) {
        defer(p, FX_EINPUT, "fx_plot_bars: panel %d nbins = %d, [%g, %g]: needs nbins >= 1, counts, finite lo < hi",
              idx, nbins, lo, hi);
        return;
    }
    if (grow(p, (void **)&pn->b, &pn->cap_b, pn->nb, sizeof *pn->b)) return;
    b = &pn->b[pn->nb];
    b->lo = lo;
    b->hi = hi;
    b->counts = dup_doubles(p, counts, (size_t)nbins);
    b->nbins = b->counts ? nbins : 0;
    b->label = dup_str(p, label);
    b->color = next_color(pn, -1);
    pn->nb++;
}

/* ================= ranges and ticks ================= */

typedef struct ext {
    double lo, hi; /* lo > hi: empty */
} ext;

static int usable(double v, int log) { return isfinite(v) && (!log || v > 0); }

static void ext_add(ext *e, double v, int log)
{
    if (!usable(v, log)) return;
    if (v < e->lo) e->lo = v;
    if (v > e->hi) e->hi = v;
}

/* Outside a fixed range a point is not seen, so it must not stretch the
 * other, automatic axis either. */
static int shown(double v, const axis_cfg *c)
{
    return usable(v, c->log) && (!c->fixed || (v >= c->lo && v <= c->hi));
}

/* Data extent of a panel on both axes: drawn points, reference lines, bars
 * (with their zero base) and heat-map cells. */
static void panel_extent(const panel *pn, ext *ex, ext *ey)
{
    int lx = pn->cx.log, ly = pn->cy.log;
    ex->lo = ey->lo = INFINITY;
    ex->hi = ey->hi = -INFINITY;
    for (int i = 0; i < pn->ns; i++) {
        const series *s = &pn->s[i];
        for (int k = 0; k < s->n; k++) {
            if (!shown(s->x[k], &pn->cx) || !shown(s->y[k], &pn->cy)) continue;
            ext_add(ex, s->x[k], lx);
            ext_add(ey, s->y[k], ly);
        }
    }
    for (int i = 0; i < pn->nr; i++) {
        int v = pn->r[i].vertical;
        ext_add(v ? ex : ey, pn->r[i].v, v ? lx : ly);
    }
    for (int i = 0; i < pn->nb; i++) {
        ext_add(ex, pn->b[i].lo, lx);
        ext_add(ex, pn->b[i].hi, lx);
        ext_add(ey, 0.0, ly);
        for (int k = 0; k < pn->b[i].nbins; k++) ext_add(ey, pn->b[i].counts[k], ly);
    }
    if (pn->hm) {
        const heatmap *h = pn->hm;
        ext_add(ex, h->x[0], lx); /* a log axis may cut the outer edge */
        ext_add(ex, h->ex[0], lx);
        ext_add(ex, h->ex[h->nx], lx);
        ext_add(ey, h->y[0], ly);
        ext_add(ey, h->ey[0], ly);
        ext_add(ey, h->ey[h->ny], ly);
    }
}

static double tf(const axis *a, double v) { return a->log ? log10(v) : v; }
static double itf(const axis *a, double t) { return a->log ? pow(10.0, t) : t; }

/* Data value -> pixel; not finite when v cannot be drawn (NaN, <= 0 on log). */
static double ax_map(const axis *a, double v)
{
    double t = a->log ? (v > 0 ? log10(v) : NAN) : v;
    return a->p0 + (t - a->tlo) / (a->thi - a->tlo) * (a->p1 - a->p0);
}

/* A zero-width range gets a visible one: +-10 % around a value (+-1 around 0). */
static void widen_const(double *lo, double *hi)
{
    double d;
    if (*lo < *hi) return;
    d = *lo != 0 ? 0.1 * fabs(*lo) : 1.0;
    *lo -= d;
    *hi += d;
}

/* Resolves an axis range. exact: no padding (heat maps fill their frame).
 * sticky0: bars stand on y = 0, so no padding below a zero minimum. */
static void axis_resolve(axis *a, const axis_cfg *c, ext e, int exact, int sticky0)
{
    a->log = c->log;
    if (c->fixed) {
        a->lo = c->lo;
        a->hi = c->hi;
    } else if (e.lo > e.hi) {
        a->lo = a->log ? 1.0 : 0.0; /* nothing to show */
        a->hi = a->log ? 10.0 : 1.0;
    } else {
        double tlo = tf(a, e.lo), thi = tf(a, e.hi), span;
        if (a->log && !(tlo < thi)) {
            tlo -= 0.5; /* half a decade each side of a constant */
            thi += 0.5;
        }
        widen_const(&tlo, &thi);
        span = thi - tlo;
        if (!exact) {
            tlo -= 0.05 * span; /* matplotlib's default 5 % margin */
            thi += 0.05 * span;
        }
        if (sticky0 && !a->log && e.lo == 0) tlo = 0;
        a->lo = itf(a, tlo);
        a->hi = itf(a, thi);
    }
    a->tlo = tf(a, a->lo);
    a->thi = tf(a, a->hi);
    if (!isfinite(a->thi - a->tlo)) { /* padding data near DBL_MAX overflowed */
        a->lo = a->log ? 1.0 : 0.0;
        a->hi = a->log ? 10.0 : 1.0;
        a->tlo = tf(a, a->lo);
        a->thi = tf(a, a->hi);
    }
}

/* The 1, 2, 5 x 10^k nearest raw (on a log scale, roughly): rounding up
 * always would leave as few as target/2.5 labels. */
static double nice_step(double raw)
{
    double e = pow(10.0, floor(log10(raw)));
    double m = raw / e;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * e;
}

/* The hyphen of printf becomes U+2212, the typeset minus (as matplotlib). */
static void true_minus(char *s, size_t n)
{
    char tmp[48];
    size_t k = 0;
    for (const char *c = s; *c && k + 4 < sizeof tmp; c++) {
        if (*c == '-') {
            memcpy(tmp + k, "\xe2\x88\x92", 3);
            k += 3;
        } else {
            tmp[k++] = *c;
        }
    }
    tmp[k] = '\0';
    snprintf(s, n, "%s", tmp);
}

/* "-0", "-0.0": a tick at zero must not carry a sign. */
static void drop_neg_zero(char *s)
{
    if (s[0] == '-' && strtod(s, NULL) == 0.0) memmove(s, s + 1, strlen(s));
}

/* "2.50e+06" -> "2.5e6": compact exponent, no trailing mantissa zeros. */
static void tidy_exp(char *s, size_t n)
{
    char *e = strchr(s, 'e');
    char *m;
    int ex;
    if (!e) return;
    ex = atoi(e + 1);
    *e = '\0';
    m = e - 1;
    if (strchr(s, '.')) {
        while (m > s && *m == '0') *m-- = '\0';
        if (*m == '.') *m = '\0';
    }
    snprintf(s + strlen(s), n - strlen(s), "e%d", ex);
}

/* Label of a linear tick: as many decimals as the step needs, scientific
 * outside [1e-3, 1e5) where fixed notation gets long. */
static void fmt_lin(char *buf, size_t n, double v, double step, double mag)
{
    int e = (int)floor(log10(step) + 1e-9);
    if (mag >= 1e5 || mag < 1e-3) {
        int sig = v != 0 ? (int)floor(log10(fabs(v)) + 1e-9) - e + 1 : 1;
        sig = sig < 1 ? 1 : sig > 15 ? 15 : sig;
        snprintf(buf, n, "%.*e", sig - 1, v);
        tidy_exp(buf, n);
        if (v == 0) snprintf(buf, n, "0"); /* not "0e0" */
    } else {
        snprintf(buf, n, "%.*f", e < 0 ? -e : 0, v);
    }
    drop_neg_zero(buf);
    true_minus(buf, n);
}

static void fmt_g(char *buf, size_t n, double v)
{
    snprintf(buf, n, "%g", v);
    tidy_exp(buf, n);
    drop_neg_zero(buf);
    true_minus(buf, n);
}

static tick *add_tick(axis *a, double v, int major)
{
    tick *t;
    if (a->nt >= MAX_TICKS) return NULL;
    t = &a->t[a->nt++];
    t->v = v;
    t->major = major;
    t->text[0] = t->sup[0] = '\0';
    return t;
}

static int in_range(const axis *a, double v)
{
    double tol = 1e-9 * (a->thi - a->tlo);
    double t = tf(a, v);
    return t >= a->tlo - tol && t <= a->thi + tol;
}

static int major_count(const axis *a)
{
    int n = 0;
    for (int i = 0; i < a->nt; i++) n += a->t[i].major;
    return n;
}

/* About target labelled ticks at multiples of a 1-2-5 step. */
static void lin_ticks_step(axis *a, int target)
{
    double step = nice_step((a->hi - a->lo) / target);
    double mag = fmax(fabs(a->lo), fabs(a->hi));
    double i0 = ceil(a->lo / step - 1e-9), i1 = floor(a->hi / step + 1e-9);
    a->nt = 0;
    if (!(step > 0) || !isfinite(step)) return;
    /* beyond 2^53 the multiples are no longer exact: leave the axis bare */
    if (!(fabs(i0) < 9e15 && fabs(i1) < 9e15) || i1 - i0 >= MAX_TICKS) return;
    for (double i = i0; i <= i1; i++) {
        tick *t = add_tick(a, i * step, 1);
        if (t) fmt_lin(t->text, sizeof t->text, t->v, step, mag);
    }
}


/* A short axis can fall between multiples of its step (e.g. [6.3, 7.7] with
 * step 1): a finer step until two labels show, as a reader needs two to
 * read the scale. */
static void lin_ticks(axis *a, int target)
{
    for (int t = target; t <= 4 * target + 4; t++) {
        lin_ticks_step(a, t);
        if (major_count(a) >= 2) return;
    }
}

/* Log axis spanning two decades or more: labels 10^k every k-th decade,
 * minor ticks at 2..9 x 10^k when every decade is labelled. */
static void decade_ticks(axis *a, int d0, int d1, int target)
{
    int k = 1;
    while ((d1 - d0) / k + 1 > target + 1) k++; /* decades read easily: one more */
    for (int d = d0 - 1; d <= d1; d++) {
        int major = ((d % k) + k) % k == 0;
        tick *t;
        if (d >= d0) {
            t = add_tick(a, pow(10.0, d), major);
            if (t && major) {
                snprintf(t->text, sizeof t->text, "10");
                snprintf(t->sup, sizeof t->sup, "%d", d);
                true_minus(t->sup, sizeof t->sup);
            }
        }
        for (int m = 2; k == 1 && m <= 9; m++)
            if (in_range(a, m * pow(10.0, d))) add_tick(a, m * pow(10.0, d), 0);
    }
}

/* Log axis within about a decade: label 1, 2, 5 x 10^k, minor ticks between. */
static void one_two_five_ticks(axis *a, int target)
{
    int d0 = (int)floor(a->tlo), d1 = (int)floor(a->thi);
    int no_twos = 0;
    for (int pass = 0; pass < 2; pass++) {
        a->nt = 0;
        for (int d = d0; d <= d1; d++) {
            for (int m = 1; m <= 9; m++) {
                double v = m * pow(10.0, d);
                int major = m == 1 || m == 5 || (m == 2 && !no_twos);
                tick *t = in_range(a, v) ? add_tick(a, v, major) : NULL;
                if (t && major) fmt_g(t->text, sizeof t->text, v);
            }
        }
        if (major_count(a) <= target) break;
        no_twos = 1; /* too crowded: drop the 2s */
    }
}

static void log_ticks(axis *a, int target)
{
    int d0 = (int)ceil(a->tlo - 1e-9), d1 = (int)floor(a->thi + 1e-9);
    a->nt = 0;
    if (d1 - d0 >= 1)
        decade_ticks(a, d0, d1, target);
    else
        one_two_five_ticks(a, target);
    if (major_count(a) < 2) lin_ticks(a, target); /* a narrow log range */
}

static void set_font(cairo_t *cr, double size) { cairo_set_font_size(cr, size); }

static double text_w(cairo_t *cr, double size, const char *s)
{
    cairo_text_extents_t te;
    set_font(cr, size);
    cairo_text_extents(cr, s, &te);
    return te.x_advance;
}

static double tick_w(cairo_t *cr, const tick *t)
{
    return text_w(cr, FS_TICK, t->text) + (t->sup[0] ? text_w(cr, FS_EXP, t->sup) : 0);
}

/* Do neighbouring labels keep at least 8 px apart? */
static int ticks_fit(cairo_t *cr, const axis *a, int vertical)
{
    double prev = NAN, prev_w = 0;
    for (int i = 0; i < a->nt; i++) {
        double p, w;
        if (!a->t[i].major) continue;
        p = ax_map(a, a->t[i].v);
        w = vertical ? FS_TICK : tick_w(cr, &a->t[i]);
        if (!isnan(prev) && fabs(p - prev) < 0.5 * (w + prev_w) + 8) return 0;
        prev = p;
        prev_w = w;
    }
    return 1;
}

/* About one label per 80 px across, per 55 px up; fewer if labels collide. */
static void make_ticks(cairo_t *cr, axis *a, int vertical)
{
    double len = fabs(a->p1 - a->p0);
    int target = (int)(len / (vertical ? 55 : 80));
    target = target < 2 ? 2 : target > 10 ? 10 : target;
    for (;;) {
        if (a->log)
            log_ticks(a, target);
        else
            lin_ticks(a, target);
        if (target <= 2 || ticks_fit(cr, a, vertical)) break;
        target--;
    }
}

static double max_tick_w(cairo_t *cr, const axis *a)
{
    double w = 0;
    for (int i = 0; i < a->nt; i++)
        if (a->t[i].major) w = fmax(w, tick_w(cr, &a->t[i]));
    return w;
}

/* ================= layout ================= */

/* Finite z range of a heat map, widened when constant or empty. */
static void z_range(const heatmap *h, double *lo, double *hi)
{
    size_t n = (size_t)h->nx * (size_t)h->ny;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(h->z[i])) continue;
        *lo = fmin(*lo, h->z[i]);
        *hi = fmax(*hi, h->z[i]);
    }
    if (*lo > *hi) {
        *lo = 0;
        *hi = 1;
    }
    widen_const(lo, hi);
}

/* Width right of the plot area taken by the colour bar and its labels. */
static double cbar_width(cairo_t *cr, const panel *pn, frame *f)
{
    axis *z = &f->az;
    if (!pn->hm) return 0;
    z_range(pn->hm, &f->zlo, &f->zhi);
    memset(z, 0, sizeof *z);
    z->lo = z->tlo = f->zlo;
    z->hi = z->thi = f->zhi;
    z->p0 = f->y1 + 0.5;
    z->p1 = f->y0 + 0.5;
    make_ticks(cr, z, 1);
    return CBAR_GAP + CBAR_W + TICK_LEN + TICK_GAP + max_tick_w(cr, z) +
           (pn->hm->zlabel ? PAD + FS_LABEL : 0);
}

/* How far the last x label reaches past limit (px, <= 0 when inside). */
static double x_overhang(cairo_t *cr, const frame *f, double limit)
{
    for (int i = f->ax.nt - 1; i >= 0; i--)
        if (f->ax.t[i].major) return ax_map(&f->ax, f->ax.t[i].v) + 0.5 * tick_w(cr, &f->ax.t[i]) + 2 - limit;
    return 0;
}

/* Sets the x ticks; when the last label would cross limit (the cell's edge
 * or the colour bar), narrows the plot area once to make room for it. */
static void x_ticks_fit_right(cairo_t *cr, frame *f, double limit)
{
    double over;
    f->ax.p0 = f->x0 + 0.5;
    f->ax.p1 = f->x1 + 0.5;
    make_ticks(cr, &f->ax, 0);
    over = x_overhang(cr, f, limit);
    if (over <= 0) return;
    f->x1 -= ceil(over);
    f->ax.p1 = f->x1 + 0.5;
    make_ticks(cr, &f->ax, 0);
}

/* Plot area inside a cell: margins for title, labels and ticks measured from
 * the actual tick labels. The y ticks come first because the left margin
 * depends on their width; the x ticks then get the remaining width. */
static void layout(cairo_t *cr, const panel *pn, const double cell[4], frame *f)
{
    ext ex, ey;
    double left, right;
    panel_extent(pn, &ex, &ey);
    axis_resolve(&f->ax, &pn->cx, ex, pn->hm != NULL, 0);
    axis_resolve(&f->ay, &pn->cy, ey, pn->hm != NULL, pn->nb > 0);
    f->y0 = floor(cell[1] + (pn->title ? PAD + FS_TITLE * 1.2 + PAD : 2 * PAD));
    f->y1 = floor(cell[1] + cell[3] - (PAD + TICK_LEN + TICK_GAP + FS_TICK * 1.2 +
                                       (pn->xlabel ? PAD + FS_LABEL * 1.2 : 0)));
    if (f->y1 < f->y0 + 10) f->y1 = f->y0 + 10;
    f->ay.p0 = f->y1 + 0.5;
    f->ay.p1 = f->y0 + 0.5;
    make_ticks(cr, &f->ay, 1);
    left = PAD + (pn->ylabel ? FS_LABEL * 1.2 + PAD : 0) + max_tick_w(cr, &f->ay) + TICK_GAP + TICK_LEN;
    right = 2 * PAD + cbar_width(cr, pn, f);
    f->x0 = floor(cell[0] + left);
    f->x1 = floor(cell[0] + cell[2] - right);
    if (f->x1 < f->x0 + 10) f->x1 = f->x0 + 10;
    x_ticks_fit_right(cr, f, pn->hm ? f->x1 + CBAR_GAP : cell[0] + cell[2]);
}

/* ================= clipped paths ================= */

/* Liang–Barsky: clips segment (x0,y0)-(x1,y1) to rectangle r = {x0,y0,x1,y1};
 * returns 0 when nothing is left. */
static int clip_seg(const double r[4], double s[4])
{
    double dx = s[2] - s[0], dy = s[3] - s[1], t0 = 0, t1 = 1;
    double pq[4][2] = {{-dx, s[0] - r[0]}, {dx, r[2] - s[0]}, {-dy, s[1] - r[1]}, {dy, r[3] - s[1]}};
    for (int k = 0; k < 4; k++) {
        double pk = pq[k][0], qk = pq[k][1], t;
        if (pk == 0) {
            if (qk < 0) return 0;
            continue;
        }
        t = qk / pk;
        if (pk < 0 && t > t0) t0 = t;
        if (pk > 0 && t < t1) t1 = t;
        if (t0 > t1) return 0;
    }
    s[2] = s[0] + t1 * dx;
    s[3] = s[1] + t1 * dy;
    s[0] += t0 * dx;
    s[1] += t0 * dy;
    return 1;
}

/* Builds a polyline, clipped segment by segment, with breaks. */
typedef struct pen {
    cairo_t *cr;
    double guard[4];
    int has_prev, open;
    double px, py;   /* previous point, unclipped */
    double ex, ey;   /* end of what was emitted */
} pen;

static void pen_init(pen *pn, cairo_t *cr, const frame *f)
{
    memset(pn, 0, sizeof *pn);
    pn->cr = cr;
    /* a few pixels beyond the clip so line ends and joins are not cut short */
    pn->guard[0] = f->x0 - 4;
    pn->guard[1] = f->y0 - 4;
    pn->guard[2] = f->x1 + 5;
    pn->guard[3] = f->y1 + 5;
}

static void pen_break(pen *pn) { pn->has_prev = pn->open = 0; }

static void pen_to(pen *pn, double x, double y)
{
    double s[4] = {pn->px, pn->py, x, y};
    int had = pn->has_prev;
    pn->has_prev = 1;
    pn->px = x;
    pn->py = y;
    if (!had || !clip_seg(pn->guard, s)) return;
    if (!pn->open || s[0] != pn->ex || s[1] != pn->ey) cairo_move_to(pn->cr, s[0], s[1]);
    cairo_line_to(pn->cr, s[2], s[3]);
    pn->open = 1;
    pn->ex = s[2];
    pn->ey = s[3];
}

/* One pixel column's run of points: first, lowest, highest, last. */
typedef struct column {
    int active;
    double col;
    double first[2], last[2], mn[2], mx[2];
    long imn, imx, k; /* order in which min and max were seen */
} column;

static void col_flush(pen *pn, column *c)
{
    if (!c->active) return;
    pen_to(pn, c->first[0], c->first[1]);
    if (c->imn < c->imx) {
        pen_to(pn, c->mn[0], c->mn[1]);
        pen_to(pn, c->mx[0], c->mx[1]);
    } else {
        pen_to(pn, c->mx[0], c->mx[1]);
        pen_to(pn, c->mn[0], c->mn[1]);
    }
    pen_to(pn, c->last[0], c->last[1]);
    c->active = 0;
}

static void col_add(pen *pn, column *c, double x, double y)
{
    double col = floor(x);
    if (c->active && col != c->col) col_flush(pn, c);
    c->k++;
    c->last[0] = x;
    c->last[1] = y;
    if (!c->active) {
        c->active = 1;
        c->col = col;
        c->first[0] = c->mn[0] = c->mx[0] = x;
        c->first[1] = c->mn[1] = c->mx[1] = y;
        c->imn = c->imx = c->k;
        return;
    }
    if (y < c->mn[1]) { c->mn[0] = x; c->mn[1] = y; c->imn = c->k; }
    if (y > c->mx[1]) { c->mx[0] = x; c->mx[1] = y; c->imx = c->k; }
}

/* Decimate only when points outnumber pixel columns several times over:
 * below that the exact path is cheap and looks the same. */
static int dense(const series *s, const frame *f) { return s->n > 2 * (int)(f->x1 - f->x0); }

static void series_path(cairo_t *cr, const series *s, const frame *f)
{
    pen pn;
    column c = {0};
    int dec = dense(s, f);
    pen_init(&pn, cr, f);
    for (int i = 0; i < s->n; i++) {
        double x = ax_map(&f->ax, s->x[i]), y = ax_map(&f->ay, s->y[i]);
        if (!isfinite(x) || !isfinite(y)) { /* NaN or log of <= 0: a gap */
            col_flush(&pn, &c);
            pen_break(&pn);
        } else if (dec) {
            col_add(&pn, &c, x, y);
        } else {
            pen_to(&pn, x, y);
        }
    }
    col_flush(&pn, &c);
}

#define DOT_R 2.5
#define DOT_CELL 2 /* px: of many dots, one per 2x2 cell is drawn */

static void series_dots(cairo_t *cr, const series *s, const frame *f)
{
    int w = (int)(f->x1 - f->x0) / DOT_CELL + 1, h = (int)(f->y1 - f->y0) / DOT_CELL + 1;
    unsigned char *seen = dense(s, f) ? calloc((size_t)w * (size_t)h, 1) : NULL;
    for (int i = 0; i < s->n; i++) {
        double x = ax_map(&f->ax, s->x[i]), y = ax_map(&f->ay, s->y[i]);
        if (!(x >= f->x0 - DOT_R && x <= f->x1 + DOT_R && y >= f->y0 - DOT_R && y <= f->y1 + DOT_R)) continue;
        if (seen) {
            int cx = (int)(x - f->x0) / DOT_CELL, cy = (int)(y - f->y0) / DOT_CELL;
            size_t k;
            cx = cx < 0 ? 0 : cx >= w ? w - 1 : cx;
            cy = cy < 0 ? 0 : cy >= h ? h - 1 : cy;
            k = (size_t)cy * (size_t)w + (size_t)cx;
            if (seen[k]) continue;
            seen[k] = 1;
        }
        cairo_new_sub_path(cr);
        cairo_arc(cr, x, y, DOT_R, 0, 2 * PLOT_PI);
    }
    free(seen); /* calloc failing only means every dot is drawn */
    cairo_fill(cr);
}

/* ================= data layers ================= */

static void set_rgb(cairo_t *cr, const double c[3]) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

static void set_line(cairo_t *cr, double width, int dashed)
{
    static const double dash[2] = {6, 4};
    cairo_set_line_width(cr, width);
    cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
}

static void draw_series(cairo_t *cr, const panel *pn, const frame *f)
{
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (int i = 0; i < pn->ns; i++) {
        const series *s = &pn->s[i];
        set_rgb(cr, PALETTE[s->color]);
        if (s->style == FX_PLOT_DOTS) {
            series_dots(cr, s, f);
            continue;
        }
        set_line(cr, 1.5, s->style == FX_PLOT_DASHED);
        series_path(cr, s, f);
        cairo_stroke(cr);
    }
    set_line(cr, 1, 0);
}

static void draw_reflines(cairo_t *cr, const panel *pn, const frame *f)
{
    static const double dash[2] = {5, 3};
    cairo_set_line_width(cr, 1.2);
    cairo_set_dash(cr, dash, 2, 0);
    for (int i = 0; i < pn->nr; i++) {
        const refline *r = &pn->r[i];
        double v = ax_map(r->vertical ? &f->ax : &f->ay, r->v);
        if (!isfinite(v)) continue;
        set_rgb(cr, r->color >= 0 ? PALETTE[r->color] : GREY_REF);
        if (r->vertical) {
            cairo_move_to(cr, v, f->y0);
            cairo_line_to(cr, v, f->y1 + 1);
        } else {
            cairo_move_to(cr, f->x0, v);
            cairo_line_to(cr, f->x1 + 1, v);
        }
        cairo_stroke(cr);
    }
    set_line(cr, 1, 0);
}

static void draw_bars(cairo_t *cr, const panel *pn, const frame *f)
{
    /* on a log axis there is no zero: bars start at the bottom of the frame */
    double base = f->ay.log ? f->y1 + 1 : ax_map(&f->ay, 0.0);
    cairo_set_line_width(cr, 1);
    for (int i = 0; i < pn->nb; i++) {
        const barset *b = &pn->b[i];
        const double *c = PALETTE[b->color];
        double w = (b->hi - b->lo) / b->nbins;
        for (int k = 0; k < b->nbins; k++) {
            double xa = ax_map(&f->ax, b->lo + k * w), xb = ax_map(&f->ax, b->lo + (k + 1) * w);
            double y = ax_map(&f->ay, b->counts[k]);
            if (!isfinite(xa) || !isfinite(xb) || !isfinite(y) || !isfinite(base)) continue;
            /* snap to pixel centres: crisp 1 px outlines, shared between bins */
            xa = floor(xa) + 0.5;
            xb = floor(xb) + 0.5;
            y = floor(y) + 0.5;
            cairo_rectangle(cr, xa, y, xb - xa, floor(base) + 0.5 - y);
            cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.75);
            cairo_fill_preserve(cr);
            cairo_set_source_rgb(cr, 0.6 * c[0], 0.6 * c[1], 0.6 * c[2]);
            cairo_stroke(cr);
        }
    }
}

/* Viridis (matplotlib's default map) through nine control points, read off
 * matplotlib's _cm_listed table at t = 0, 1/8, ..., 1; cairo's gradient and
 * this function interpolate them the same way (linear in sRGB). */
static const double VIRIDIS[9][3] = {
    {0.267, 0.005, 0.329}, {0.279, 0.175, 0.483}, {0.230, 0.322, 0.546},
    {0.173, 0.449, 0.558}, {0.128, 0.567, 0.551}, {0.153, 0.681, 0.504},
    {0.361, 0.785, 0.388}, {0.667, 0.862, 0.196}, {0.993, 0.906, 0.144}};
static const double NAN_GREY[3] = {0.75, 0.75, 0.75};

static void viridis(double t, double rgb[3])
{
    double s;
    int k;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    s = t * 8;
    k = s >= 8 ? 7 : (int)s;
    s -= k;
    for (int c = 0; c < 3; c++) rgb[c] = VIRIDIS[k][c] + s * (VIRIDIS[k + 1][c] - VIRIDIS[k][c]);
}

static void heat_cells(cairo_t *cr, const heatmap *h, const frame *f)
{
    double rgb[3];
    /* without antialiasing, cells on whole pixels tile with no seams */
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (int j = 0; j < h->ny; j++) {
        double ya = round(ax_map(&f->ay, h->ey[j])), yb = round(ax_map(&f->ay, h->ey[j + 1]));
        if (!isfinite(ya) || !isfinite(yb) || ya == yb) continue;
        for (int i = 0; i < h->nx; i++) {
            double xa = round(ax_map(&f->ax, h->ex[i])), xb = round(ax_map(&f->ax, h->ex[i + 1]));
            double z = h->z[(size_t)j * h->nx + i];
            if (!isfinite(xa) || !isfinite(xb) || xa == xb) continue;
            if (isfinite(z))
                viridis((z - f->zlo) / (f->zhi - f->zlo), rgb);
            set_rgb(cr, isfinite(z) ? rgb : NAN_GREY);
            cairo_rectangle(cr, xa, yb, xb - xa, ya - yb);
            cairo_fill(cr);
        }
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
}

/* Marching squares: for each corner pattern (bit 0 = (i,j), 1 = (i+1,j),
 * 2 = (i+1,j+1), 3 = (i,j+1) at or above the level), the pairs of cell edges
 * (0 bottom, 1 right, 2 top, 3 left) that the contour joins. Saddles 5 and 10
 * list the pairing for a centre below the level; a centre above swaps them. */
static const signed char MS_SEG[16][4] = {
    {-1, -1, -1, -1}, {3, 0, -1, -1}, {0, 1, -1, -1}, {3, 1, -1, -1},
    {1, 2, -1, -1},   {3, 0, 1, 2},   {0, 2, -1, -1}, {3, 2, -1, -1},
    {2, 3, -1, -1},   {0, 2, -1, -1}, {0, 1, 2, 3},   {1, 2, -1, -1},
    {1, 3, -1, -1},   {0, 1, -1, -1}, {3, 0, -1, -1}, {-1, -1, -1, -1}};

/* Point where the level crosses edge e of cell (i, j), in pixels. */
static void ms_point(const heatmap *h, const frame *f, int i, int j, const double zc[4], int e, double out[2])
{
    static const int ca[4] = {0, 1, 3, 0}, cb[4] = {1, 2, 2, 3}; /* corners of edge e */
    static const int cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1}; /* corner offsets */
    int a = ca[e], b = cb[e];
    double t = (h->level - zc[a]) / (zc[b] - zc[a]);
    double xa = h->x[i + cx[a]], xb = h->x[i + cx[b]];
    double ya = h->y[j + cy[a]], yb = h->y[j + cy[b]];
    out[0] = ax_map(&f->ax, xa + t * (xb - xa));
    out[1] = ax_map(&f->ay, ya + t * (yb - ya));
}

static void ms_cell(cairo_t *cr, const heatmap *h, const frame *f, int i, int j)
{
    const double *z = h->z;
    size_t r0 = (size_t)j * h->nx, r1 = r0 + h->nx;
    double zc[4] = {z[r0 + i], z[r0 + i + 1], z[r1 + i + 1], z[r1 + i]};
    double a[2], b[2];
    int code = 0;
    const signed char *seg;
    for (int k = 0; k < 4; k++) {
        if (!isfinite(zc[k])) return; /* no contour through missing data */
        code |= (zc[k] >= h->level) << k;
    }
    if ((code == 5 || code == 10) && 0.25 * (zc[0] + zc[1] + zc[2] + zc[3]) >= h->level)
        code = 15 - code; /* same edges, other pairing: see MS_SEG */
    seg = MS_SEG[code];
    for (int k = 0; k < 4 && seg[k] >= 0; k += 2) {
        ms_point(h, f, i, j, zc, seg[k], a);
        ms_point(h, f, i, j, zc, seg[k + 1], b);
        if (!isfinite(a[0] + a[1] + b[0] + b[1])) continue;
        cairo_move_to(cr, a[0], a[1]);
        cairo_line_to(cr, b[0], b[1]);
    }
}

static void draw_contour(cairo_t *cr, const heatmap *h, const frame *f)
{
    if (!isfinite(h->level)) return;
    for (int j = 0; j + 1 < h->ny; j++)
        for (int i = 0; i + 1 < h->nx; i++) ms_cell(cr, h, f, i, j);
    /* round caps join the separate segments into one smooth-looking line */
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_source_rgb(cr, 0, 0, 0);
    set_line(cr, 2.5, 0);
    cairo_stroke(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    set_line(cr, 1, 0);
}

static void draw_data(cairo_t *cr, const panel *pn, const frame *f)
{
    cairo_save(cr);
    cairo_rectangle(cr, f->x0, f->y0, f->x1 - f->x0 + 1, f->y1 - f->y0 + 1);
    cairo_clip(cr);
    if (pn->hm) {
        heat_cells(cr, pn->hm, f);
        draw_contour(cr, pn->hm, f);
    }
    draw_bars(cr, pn, f);
    draw_series(cr, pn, f);
    draw_reflines(cr, pn, f);
    cairo_restore(cr);
}

/* ================= axes, text, legend, colour bar ================= */

/* Text with its left, centre or right (ha = 0, 0.5, 1) on x, baseline at y. */
static void text_at(cairo_t *cr, double size, const char *s, double x, double y, double ha)
{
    double w = text_w(cr, size, s);
    cairo_move_to(cr, x - ha * w, y);
    cairo_show_text(cr, s);
}

/* Text reading upwards, centred on y, glyphs to the left of baseline x. */
static void text_up(cairo_t *cr, double size, const char *s, double x, double y)
{
    double w = text_w(cr, size, s);
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_rotate(cr, -0.5 * PLOT_PI);
    cairo_move_to(cr, -0.5 * w, 0);
    cairo_show_text(cr, s);
    cairo_restore(cr);
}

static void tick_label(cairo_t *cr, const tick *t, double x, double y, double ha)
{
    double x0 = x - ha * tick_w(cr, t);
    text_at(cr, FS_TICK, t->text, x0, y, 0);
    /* a superscript: smaller, raised by half the cap height */
    if (t->sup[0]) text_at(cr, FS_EXP, t->sup, x0 + text_w(cr, FS_TICK, t->text), y - 0.5 * CAP(FS_TICK), 0);
}

static void draw_grid(cairo_t *cr, const frame *f)
{
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_set_line_width(cr, 1);
    for (int i = 0; i < f->ax.nt; i++) {
        double x = floor(ax_map(&f->ax, f->ax.t[i].v)) + 0.5;
        if (!f->ax.t[i].major || x <= f->x0 + 1 || x >= f->x1) continue;
        cairo_move_to(cr, x, f->y0);
        cairo_line_to(cr, x, f->y1);
    }
    for (int i = 0; i < f->ay.nt; i++) {
        double y = floor(ax_map(&f->ay, f->ay.t[i].v)) + 0.5;
        if (!f->ay.t[i].major || y <= f->y0 + 1 || y >= f->y1) continue;
        cairo_move_to(cr, f->x0, y);
        cairo_line_to(cr, f->x1, y);
    }
    cairo_stroke(cr);
}

/* Ticks outside the box, x along the bottom, y (or z) on the side given by
 * dir (-1 left of edge, +1 right of it). */
static void xticks(cairo_t *cr, const frame *f)
{
    double base = f->y1 + 0.5;
    double ty = base + TICK_LEN + TICK_GAP + CAP(FS_TICK);
    for (int i = 0; i < f->ax.nt; i++) {
        const tick *t = &f->ax.t[i];
        double x = floor(ax_map(&f->ax, t->v)) + 0.5;
        cairo_move_to(cr, x, base);
        cairo_line_to(cr, x, base + (t->major ? TICK_LEN : MINOR_LEN));
        cairo_stroke(cr);
        if (t->major) tick_label(cr, t, x, ty, 0.5);
    }
}

static void yticks(cairo_t *cr, const axis *a, double edge, int dir)
{
    for (int i = 0; i < a->nt; i++) {
        const tick *t = &a->t[i];
        double y = floor(ax_map(a, t->v)) + 0.5;
        cairo_move_to(cr, edge, y);
        cairo_line_to(cr, edge + dir * (t->major ? TICK_LEN : MINOR_LEN), y);
        cairo_stroke(cr);
        if (t->major)
            tick_label(cr, t, edge + dir * (TICK_LEN + TICK_GAP), y + 0.5 * CAP(FS_TICK), dir < 0 ? 1 : 0);
    }
}

static void draw_axes(cairo_t *cr, const panel *pn, const frame *f, const double cell[4])
{
    double cy = 0.5 * (f->y0 + f->y1);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, f->x0 + 0.5, f->y0 + 0.5, f->x1 - f->x0, f->y1 - f->y0);
    cairo_stroke(cr);
    xticks(cr, f);
    yticks(cr, &f->ay, f->x0 + 0.5, -1);
    if (pn->title)
        text_at(cr, FS_TITLE, pn->title, 0.5 * (f->x0 + f->x1), cell[1] + PAD + CAP(FS_TITLE) + 2, 0.5);
    if (pn->xlabel)
        text_at(cr, FS_LABEL, pn->xlabel, 0.5 * (f->x0 + f->x1), cell[1] + cell[3] - PAD - 0.2 * FS_LABEL, 0.5);
    if (pn->ylabel) text_up(cr, FS_LABEL, pn->ylabel, cell[0] + PAD + CAP(FS_LABEL), cy);
}

typedef struct legend_item {
    const char *label;
    const double *rgb;
    int kind; /* FX_PLOT_SOLID, _DASHED, _DOTS, or LEG_REF, LEG_BAR */
} legend_item;
enum { LEG_REF = 10, LEG_BAR = 11 };

/* The k-th labelled thing of a panel, in order series, lines, bars. */
static int legend_nth(const panel *pn, int k, legend_item *it)
{
    for (int i = 0; i < pn->ns; i++)
        if (pn->s[i].label && k-- == 0) {
            *it = (legend_item){pn->s[i].label, PALETTE[pn->s[i].color], pn->s[i].style};
            return 1;
        }
    for (int i = 0; i < pn->nr; i++)
        if (pn->r[i].label && k-- == 0) {
            *it = (legend_item){pn->r[i].label, PALETTE[pn->r[i].color], LEG_REF};
            return 1;
        }
    for (int i = 0; i < pn->nb; i++)
        if (pn->b[i].label && k-- == 0) {
            *it = (legend_item){pn->b[i].label, PALETTE[pn->b[i].color], LEG_BAR};
            return 1;
        }
    return 0;
}

static void legend_sample(cairo_t *cr, const legend_item *it, double x, double y)
{
    static const double dash_ref[2] = {5, 3};
    set_rgb(cr, it->rgb);
    if (it->kind == FX_PLOT_DOTS) {
        cairo_arc(cr, x + 0.5 * LEG_SAMPLE, y, DOT_R, 0, 2 * PLOT_PI);
        cairo_fill(cr);
    } else if (it->kind == LEG_BAR) {
        cairo_rectangle(cr, x + 4.5, y - 4.5, LEG_SAMPLE - 8, 9);
        cairo_set_source_rgba(cr, it->rgb[0], it->rgb[1], it->rgb[2], 0.75);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.6 * it->rgb[0], 0.6 * it->rgb[1], 0.6 * it->rgb[2]);
        set_line(cr, 1, 0);
        cairo_stroke(cr);
    } else {
        set_line(cr, it->kind == LEG_REF ? 1.2 : 1.5, it->kind != FX_PLOT_SOLID);
        if (it->kind == LEG_REF) cairo_set_dash(cr, dash_ref, 2, 0);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x + LEG_SAMPLE, y);
        cairo_stroke(cr);
    }
    set_line(cr, 1, 0);
}

static void draw_legend(cairo_t *cr, const panel *pn, const frame *f)
{
    legend_item it;
    double w = 0, h, x, y;
    int n = 0;
    while (legend_nth(pn, n, &it)) w = fmax(w, text_w(cr, FS_LEGEND, it.label)), n++;
    if (!n) return;
    w += 3 * PAD + LEG_SAMPLE;
    h = n * LEG_ROW + PAD;
    x = floor(f->x1 - PAD - w) + 0.5;
    y = f->y0 + PAD + 0.5;
    cairo_rectangle(cr, x, y, w, h);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85); /* data stay faintly visible */
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_stroke(cr);
    for (int k = 0; k < n; k++) {
        double ry = floor(y + 0.5 * PAD + (k + 0.5) * LEG_ROW) + 0.5; /* crisp sample line */
        legend_nth(pn, k, &it);
        legend_sample(cr, &it, x + PAD, ry);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text_at(cr, FS_LEGEND, it.label, x + 2 * PAD + LEG_SAMPLE, ry + 0.5 * CAP(FS_LEGEND), 0);
    }
}

static void draw_cbar(cairo_t *cr, const panel *pn, const frame *f)
{
    const heatmap *hm = pn->hm;
    double bx = f->x1 + CBAR_GAP + 0.5, lx;
    cairo_pattern_t *g = cairo_pattern_create_linear(0, f->y1, 0, f->y0);
    for (int k = 0; k < 9; k++)
        cairo_pattern_add_color_stop_rgb(g, k / 8.0, VIRIDIS[k][0], VIRIDIS[k][1], VIRIDIS[k][2]);
    cairo_rectangle(cr, bx, f->y0 + 0.5, CBAR_W, f->y1 - f->y0);
    cairo_set_source(cr, g);
    cairo_fill_preserve(cr);
    cairo_pattern_destroy(g);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_stroke(cr);
    if (isfinite(hm->level) && hm->level >= f->zlo && hm->level <= f->zhi) {
        double y = ax_map(&f->az, hm->level);
        set_line(cr, 2.5, 0);
        cairo_move_to(cr, bx, y);
        cairo_line_to(cr, bx + CBAR_W, y);
        cairo_stroke(cr);
        set_line(cr, 1, 0);
    }
    yticks(cr, &f->az, bx + CBAR_W, 1);
    lx = bx + CBAR_W + TICK_LEN + TICK_GAP + max_tick_w(cr, &f->az) + PAD + CAP(FS_LABEL);
    if (hm->zlabel) text_up(cr, FS_LABEL, hm->zlabel, lx, 0.5 * (f->y0 + f->y1));
}

static void draw_panel(cairo_t *cr, const panel *pn, const double cell[4])
{
    frame f;
    layout(cr, pn, cell, &f);
    if (!pn->hm) draw_grid(cr, &f);
    draw_data(cr, pn, &f);
    draw_axes(cr, pn, &f, cell);
    draw_legend(cr, pn, &f);
    if (pn->hm) draw_cbar(cr, pn, &f);
}

/* ================= saving ================= */

/* A log axis with a fixed range must stay positive; checked here because
 * fx_plot_logx may come after fx_plot_xrange. */
static int check_panels(const fx_plot *p, fx_err *err)
{
    for (int i = 0; i < p->rows * p->cols; i++) {
        const panel *pn = &p->pan[i];
        if (pn->cx.log && pn->cx.fixed && pn->cx.lo <= 0)
            return fx_errf(err, FX_EINPUT, "plot panel %d: log x range [%g, %g]: must be > 0", i, pn->cx.lo, pn->cx.hi);
        if (pn->cy.log && pn->cy.fixed && pn->cy.lo <= 0)
            return fx_errf(err, FX_EINPUT, "plot panel %d: log y range [%g, %g]: must be > 0", i, pn->cy.lo, pn->cy.hi);
    }
    return FX_OK;
}

static void draw_figure(const fx_plot *p, cairo_t *cr)
{
    cairo_font_options_t *fo = cairo_font_options_create();
    /* fixed font options, so the bytes do not depend on the desktop's defaults */
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_SLIGHT);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_ON);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    for (int r = 0; r < p->rows; r++) {
        for (int c = 0; c < p->cols; c++) {
            double cell[4] = {(double)c * p->w / p->cols, (double)r * p->h / p->rows,
                              (double)p->w / p->cols, (double)p->h / p->rows};
            draw_panel(cr, &p->pan[r * p->cols + c], cell);
        }
    }
}

/* The figure as a PNG through engine/png_io.c (written next to the target and
 * renamed, so a failed write never leaves a half PNG under the real name) at
 * zlib level 3 with the Up filter only: a plot is mostly flat colour, rows
 * repeat. cairo_surface_write_to_png (libpng's defaults: level 6, the
 * adaptive filter choice) spent 0.19 s of a 0.43 s flexode-tow --case 2 run
 * on the six plots; this takes 0.03 s for 17 % more bytes, the same pixels
 * (docs/performance.md, "The plots' PNG encoding"). */
enum { PLOT_PNG_LEVEL = 3, PLOT_PNG_FILTER = FX_PNG_FILTER_UP };

static int write_png(cairo_surface_t *s, const char *path, fx_err *err)
{
    cairo_surface_flush(s);
    return fx_png_write_xrgb(path, cairo_image_surface_get_data(s), cairo_image_surface_get_width(s),
                             cairo_image_surface_get_height(s), cairo_image_surface_get_stride(s), PLOT_PNG_LEVEL,
                             PLOT_PNG_FILTER, err);
}

int fx_plot_save(fx_plot *p, const char *png_path, fx_err *err)
{
    cairo_surface_t *s;
    cairo_t *cr;
    int rc;
    if (!p || !png_path) return fx_errf(err, FX_EINPUT, "fx_plot_save: plot and path must not be NULL");
    if (p->code != FX_OK) return fx_errf(err, p->code, "%s", p->err.msg);
    rc = check_panels(p, err);
    if (rc) return rc;
    s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, p->w, p->h);
    cr = cairo_create(s);
    draw_figure(p, cr);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        rc = fx_errf(err, FX_ENOMEM, "%s: drawing failed: %s", png_path, cairo_status_to_string(cairo_status(cr)));
    else
        rc = write_png(s, png_path, err);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return rc;
}
