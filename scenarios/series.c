/* scenarios/series.c — sampled columns, streamed and kept. */
#include "series.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fx_series_open(fx_series *s, const char *path, const char *const *names, int ncols, fx_err *err)
{
    memset(s, 0, sizeof *s);
    if (ncols > FX_SERIES_MAX_COLS) return fx_errf(err, FX_EINPUT, "too many columns (%d)", ncols);
    s->ncols = ncols;
    for (int i = 0; i < ncols; i++) s->names[i] = names[i];
    return fx_csv_open(&s->csv, path, names, ncols, err);
}

void fx_series_allow_nan(fx_series *s, int col)
{
    if (col >= 0 && col < s->ncols) {
        s->nan_ok[col] = 1;
        s->nan_mask[col] = ~0ull;
    }
}

/* 1 when no value of row[0..n) is infinite, nor NaN where mask[c] is 0,
 * read as bits: the exponent field of a NaN or an inf is all ones, and
 * adding one to it carries into the sign bit; an inf's magnitude bits are
 * exactly the exponent's, and their difference less one is all ones only
 * then. Two values a vector (GCC's vector extension: SSE2 on x86-64), for
 * the row of every sample. */
typedef uint64_t u64x2 __attribute__((vector_size(16)));
static int all_finite(const double *row, const uint64_t *mask, int n)
{
    const uint64_t EXP = 0x7ffull << 52, ONE = 1ull << 52, MAG = ~(1ull << 63);
    const u64x2 ev = {EXP, EXP}, ov = {ONE, ONE}, mv = {MAG, MAG}, one = {1, 1};
    u64x2 acc = {0, 0};
    int c = 0;
    for (; c + 2 <= n; c += 2) {
        u64x2 b, m;
        memcpy(&b, row + c, sizeof b);
        memcpy(&m, mask + c, sizeof m);
        u64x2 nonfinite = (b & ev) + ov, inf = ((b & mv) ^ ev) - one;
        acc |= (nonfinite & ~m) | (inf & m);
    }
    uint64_t a = acc[0] | acc[1];
    for (; c < n; c++) {
        uint64_t b;
        memcpy(&b, row + c, sizeof b);
        a |= (((b & EXP) + ONE) & ~mask[c]) | ((((b & MAG) ^ EXP) - 1) & mask[c]);
    }
    return !(a >> 63);
}

int fx_series_add(fx_series *s, const double *row, fx_err *err)
{
    if (!all_finite(row, s->nan_mask, s->ncols)) /* which column, and what it is */
        for (int c = 0; c < s->ncols; c++)
            if (!isfinite(row[c]) && !(isnan(row[c]) && s->nan_ok[c]))
                return fx_errf(err, FX_ENUMERIC, "t = %.6g s: timeseries.csv column %s is %s", row[0], s->names[c],
                               isnan(row[c]) ? "NaN" : row[c] > 0 ? "inf" : "-inf");
    if (s->nrows == s->cap) {
        int nc = s->cap ? 2 * s->cap : 1024;
        double *p = realloc(s->data, (size_t)nc * s->ncols * sizeof *p);
        if (!p) return fx_errf(err, FX_ENOMEM, "out of memory for the time series");
        s->data = p;
        s->cap = nc;
    }
    memcpy(s->data + (size_t)s->nrows * s->ncols, row, (size_t)s->ncols * sizeof *row);
    s->nrows++;
    errno = 0;
    if (fx_csv_row(&s->csv, row))
        return fx_errf(err, FX_EIO, "%s: write failed (%s)", s->csv.path, errno ? strerror(errno) : "I/O error");
    return FX_OK;
}

int fx_series_col(const fx_series *s, const char *name)
{
    for (int i = 0; i < s->ncols; i++)
        if (strcmp(s->names[i], name) == 0) return i;
    return -1;
}

double *fx_series_get(const fx_series *s, int col)
{
    double *v = malloc((size_t)(s->nrows ? s->nrows : 1) * sizeof *v);
    if (!v) return NULL;
    for (int r = 0; r < s->nrows; r++) v[r] = s->data[(size_t)r * s->ncols + col];
    return v;
}

int fx_series_close(fx_series *s, fx_err *err)
{
    int rc = fx_csv_close(&s->csv, err);
    free(s->data);
    s->data = NULL;
    return rc;
}

void fx_series_plot(fx_plot *p, int idx, const fx_series *s, const char *name, const char *label, int color,
                    int style)
{
    int c = fx_series_col(s, name);
    if (c < 0) return;
    double *t = fx_series_get(s, 0), *y = fx_series_get(s, c);
    if (t && y) fx_plot_series(p, idx, t, y, s->nrows, label, color, style);
    free(t);
    free(y);
}

int fx_plot_save_in(fx_plot *p, const char *dir, const char *name, fx_err *err)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/plots/%s", dir, name);
    int rc = fx_plot_save(p, path, err);
    fx_plot_free(p);
    return rc;
}

double fx_rms_rel(const double *x, const double *ref, int n, int w)
{
    double sx = 0, sr = 0, num = 0, den = 0;
    for (int k = 0; k < n; k++) {
        sx += x[k]; sr += ref[k];
        if (k >= w) { sx -= x[k - w]; sr -= ref[k - w]; }
        if (k < w - 1) continue;
        num += (sx - sr) * (sx - sr);
        den += sr * sr;
    }
    return den > 0 ? sqrt(num / den) : NAN;
}
