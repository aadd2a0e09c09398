/* engine/record.h — recorders: timeseries.csv, events.csv, summary.json.
 * CSV rows are formatted straight into one large buffer of the fx_csv,
 * written (one fwrite) when the next row might not fit and at fx_csv_close,
 * which every caller reaches on every path (a failed run, and one stopped by
 * a signal, close their files too), so a run that stops early keeps every
 * row it recorded. Numbers are the shortest decimals that parse
 * back to the doubles computed (engine/numfmt.h): the same run gives the
 * same bytes. */
#ifndef FX_RECORD_H
#define FX_RECORD_H

#include <stdio.h>

#include <cjson/cJSON.h>

#include "config.h"
#include "world.h"

typedef struct fx_csv {
    FILE *f;
    int ncols;
    char *buf;            /* rows not yet handed to f: len bytes of cap */
    size_t len, cap, row_max;
    char path[1100]; /* for messages */
} fx_csv;

int fx_csv_open(fx_csv *c, const char *path, const char *const *cols, int ncols, fx_err *err);
/* FX_EIO when the rows could not be written (errno says why; c->path names
 * the file): rows are written a buffer at a time, so the error shows at the
 * row that fills it or at fx_csv_close. */
int fx_csv_row(fx_csv *c, const double *vals);
/* A row that may yet be refused: formatted into the buffer but not kept,
 * its length returned, *odd as fx_fmt_row_odd sets it; fx_csv_keep(c, n)
 * then keeps it (nothing else in between), or a next row overwrites it. 0
 * when the buffer has no room for a row: then nothing was formatted (check
 * the row, then fx_csv_row, which writes the buffer first). */
size_t fx_csv_stage(fx_csv *c, const double *vals, int *odd);
static inline void fx_csv_keep(fx_csv *c, size_t n) { c->len += n; }
/* Closes; FX_EIO naming the file and the system's reason when anything written
 * since the open was lost (a full disk shows at the flush or the close). */
int fx_csv_close(fx_csv *c, fx_err *err);

/* events.csv: header t,kind,detail; fx_events_flush writes the events added
 * since the last call. */
typedef struct fx_events_file {
    FILE *f;
    int written;
    int failed;      /* a write failed: FX_EIO from here on */
    char path[1100];
} fx_events_file;

int fx_events_open(fx_events_file *ev, const char *path, fx_err *err);
/* FX_EIO naming the file and errno when the events could not be written. */
int fx_events_flush(fx_events_file *ev, const fx_world *w, fx_err *err);
int fx_events_close(fx_events_file *ev, const fx_world *w, fx_err *err);

/* A summary object with "scenario", "version" and "parameters" (every key in
 * force, typed); the scenario adds its results. */
cJSON *fx_summary_new(const char *scenario, const fx_config *cfg);
/* Adds a number, or null when v is not finite. */
void fx_json_num(cJSON *o, const char *key, double v);
/* FX_EIO naming the file and errno when it could not be written whole. */
int fx_summary_write(cJSON *s, const char *path, fx_err *err);

#endif
