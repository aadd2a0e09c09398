/* scenarios/series.c — sampled columns, streamed and kept. */
#define _DEFAULT_SOURCE /* madvise */
#include "series.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

int fx_series_open(fx_series *s, const char *path, const char *const *names, int ncols, fx_err *err)
{
    memset(s, 0, sizeof *s);
    if (ncols > FX_SERIES_MAX_COLS) return fx_errf(err, FX_EINPUT, "too many columns (%d)", ncols);
    s->ncols = ncols;
    for (int i = 0; i < ncols; i++) {
        s->names[i] = names[i];
        s->span[i] = (1ull << 52) - 1; /* NaN and inf refused */
    }
    return fx_csv_open(&s->csv, path, names, ncols, err);
}

void fx_series_allow_nan(fx_series *s, int col)
{
    if (col >= 0 && col < s->ncols) s->span[col] = 0;
}

/* A value is refused when d = |bits| - EXP (its magnitude bits less an
 * inf's, as a 64-bit difference) lies in [0, span[c]]: d < 0 for every
 * finite value, 0 for an inf, 1 .. 2^52 - 1 for a NaN; span is 2^52 - 1, or
 * 0 where NaN is a value. So a value passes iff d or span - d is negative:
 * the sign bit of d | (span - d). 1 when every value of row[0..n) passes;
 * two values a vector (GCC's vector extension: SSE2 on x86-64), for the
 * rows that find the CSV buffer full (fx_series_add). */
typedef uint64_t u64x2 __attribute__((vector_size(16)));
static int row_passes(const double *row, const uint64_t *span, int n)
{
    const uint64_t EXP = 0x7ffull << 52, MAG = ~(1ull << 63);
    const u64x2 ev = {EXP, EXP}, mv = {MAG, MAG};
    u64x2 acc = {~0ull, ~0ull};
    int c = 0;
    for (; c + 2 <= n; c += 2) {
        u64x2 b, sp;
        memcpy(&b, row + c, sizeof b);
        memcpy(&sp, span + c, sizeof sp);
        u64x2 d = (b & mv) - ev;
        acc &= d | (sp - d);
    }
    uint64_t a = acc[0] & acc[1];
    for (; c < n; c++) {
        uint64_t b;
        memcpy(&b, row + c, sizeof b);
        uint64_t d = (b & MAG) - EXP;
        a &= d | (span[c] - d);
    }
    return (int)(a >> 63);
}

/* The kept rows' pages, mapped 64 kB at a time ahead of the rows: one
 * madvise (MADV_POPULATE_WRITE, Linux 5.14) maps a dozen pages instead of a
 * page fault at each (on the VM of docs/performance.md a fresh page cost
 * about 2.6 us by its fault, 1.8 us this way; a tow row is 224 bytes). Only
 * within the allocation (cap rows); the pages' contents are not changed
 * (mapping a page already written is nothing), so this is memory only, no
 * byte of any output. Where the call is unknown or fails, nothing more is
 * tried and the pages fault in as before. */
static void map_ahead(fx_series *s)
{
#ifdef MADV_POPULATE_WRITE
    enum { AHEAD = 1 << 16 };
    long used = (long)((size_t)s->nrows * s->ncols * sizeof *s->data), end = (long)((size_t)s->cap * s->ncols * sizeof *s->data);
    if (s->ahead < 0 || used + AHEAD / 4 < s->ahead) return; /* failed before, or enough ahead */
    long page = sysconf(_SC_PAGESIZE);
    if (page <= 0) return;
    char *base = (char *)s->data;
    uintptr_t from = ((uintptr_t)(base + (used > s->ahead ? used : s->ahead)) + (uintptr_t)page - 1) & ~((uintptr_t)page - 1);
    long to = used + AHEAD < end ? used + AHEAD : end;
    if ((char *)from < base + to && madvise((void *)from, (size_t)(base + to - (char *)from), MADV_POPULATE_WRITE) != 0) {
        s->ahead = -1; /* not here: faults, as before */
        return;
    }
    s->ahead = to;
#else
    (void)s;
#endif
}

/* The row is formatted into the CSV's buffer first (fx_csv_stage), which
 * says whether a value is not finite on the way (the formatter sorts them
 * out anyway): only then are the columns looked at, and the row is kept
 * after the checks, in the order they had with row_passes first. When the
 * buffer is full (once in some hundreds of rows), row_passes checks the row
 * and fx_csv_row writes the buffer out and formats it: a failed write is
 * still never reported for a row that is refused. */
int fx_series_add(fx_series *s, const double *row, fx_err *err)
{
    int odd = 0;
    size_t staged = fx_csv_stage(&s->csv, row, &odd);
    if (staged ? odd : !row_passes(row, s->span, s->ncols)) /* which column, and what it is */
        for (int c = 0; c < s->ncols; c++)
            if (!isfinite(row[c]) && !(isnan(row[c]) && s->span[c] == 0))
                return fx_errf(err, FX_ENUMERIC, "t = %.6g s: timeseries.csv column %s is %s", row[0], s->names[c],
                               isnan(row[c]) ? "NaN" : row[c] > 0 ? "inf" : "-inf");
    if (s->nrows == s->cap) {
        int nc = s->cap ? 2 * s->cap : 1024;
        double *p = realloc(s->data, (size_t)nc * s->ncols * sizeof *p);
        if (!p) return fx_errf(err, FX_ENOMEM, "out of memory for the time series");
        if (p != s->data && s->ahead > 0) s->ahead = 0; /* moved: what was mapped moved with it, the rest is new */
        s->data = p;
        s->cap = nc;
    }
    map_ahead(s);
    memcpy(s->data + (size_t)s->nrows * s->ncols, row, (size_t)s->ncols * sizeof *row);
    s->nrows++;
    if (staged) {
        fx_csv_keep(&s->csv, staged);
        return FX_OK;
    }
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
