/* scenarios/series.h — an in-memory table of the sampled columns, written to
 * timeseries.csv as it grows and kept for the plots at the end. */
#ifndef FX_SERIES_H
#define FX_SERIES_H

#include <stdint.h>

#include "plot.h"
#include "record.h"

#define FX_SERIES_MAX_COLS 64

typedef struct fx_series {
    int ncols;
    const char *names[FX_SERIES_MAX_COLS];
    double *data;  /* row-major, nrows x ncols */
    int nrows, cap;
    long ahead;    /* bytes of data from its start whose pages are mapped ahead of the rows (series.c) */
    fx_csv csv;
    /* the row check's (series.c): 2^52 - 1, or 0 where NaN is a value (a broken-off panel's q) */
    uint64_t span[FX_SERIES_MAX_COLS];
} fx_series;

/* Names must outlive the series (string literals or a caller's buffer). */
int fx_series_open(fx_series *s, const char *csv_path, const char *const *names, int ncols, fx_err *err);
/* Keeps and writes a row. FX_ENUMERIC naming the column when a value is NaN
 * (unless fx_series_allow_nan) or infinite: nothing not finite is written.
 * FX_EIO naming the file and the system's reason when the write fails. */
int fx_series_add(fx_series *s, const double *row, fx_err *err);
void fx_series_allow_nan(fx_series *s, int col);
/* Column c copied into a new array (caller frees); -1 if no such name. */
int fx_series_col(const fx_series *s, const char *name);
double *fx_series_get(const fx_series *s, int col);
/* Closes the CSV (FX_EIO naming it when a write was lost) and frees the rows. */
int fx_series_close(fx_series *s, fx_err *err);

/* Plots column `name` against t (column 0) on panel idx; nothing if absent. */
void fx_series_plot(fx_plot *p, int idx, const fx_series *s, const char *name, const char *label, int color,
                    int style);
/* Relative RMS difference sqrt(sum (a - b)^2 / sum b^2) over the first n
 * samples of x against ref, of moving averages over w samples (w = 1: raw);
 * NAN when ref is all zero. The fidelity study and bench/tether share it. */
double fx_rms_rel(const double *x, const double *ref, int n, int w);

/* Saves p as dir/plots/name and frees it. */
int fx_plot_save_in(fx_plot *p, const char *dir, const char *name, fx_err *err);

#endif
