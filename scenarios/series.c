/* scenarios/series.c — sampled columns, streamed and kept. */
#include "series.h"

#include <math.h>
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

int fx_series_add(fx_series *s, const double *row, fx_err *err)
{
    if (s->nrows == s->cap) {
        int nc = s->cap ? 2 * s->cap : 1024;
        double *p = realloc(s->data, (size_t)nc * s->ncols * sizeof *p);
        if (!p) return fx_errf(err, FX_ENOMEM, "out of memory for the time series");
        s->data = p;
        s->cap = nc;
    }
    memcpy(s->data + (size_t)s->nrows * s->ncols, row, (size_t)s->ncols * sizeof *row);
    s->nrows++;
    if (fx_csv_row(&s->csv, row)) return fx_errf(err, FX_EIO, "timeseries.csv: write failed");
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

void fx_series_close(fx_series *s)
{
    fx_csv_close(&s->csv);
    free(s->data);
    s->data = NULL;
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
