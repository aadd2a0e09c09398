/* scenarios/tow_out.h — what flexode-tow records: timeseries.csv columns
 * (design.md), events.csv, summary.json, run.cfg and the paper-style plots. */
#ifndef FX_TOW_OUT_H
#define FX_TOW_OUT_H

#include "record.h"
#include "run.h"
#include "series.h"
#include "tow.h"

typedef struct fx_tow_out {
    const fx_tow *tow;
    const fx_config *cfg;
    const char *dir;
    fx_series ts;
    fx_events_file ev;
    char names[FX_SERIES_MAX_COLS][16]; /* qI_J, tipI column names */
    double max_abs_tip[2];              /* m, per panel while attached */
    double tension_max;                 /* N */
} fx_tow_out;

/* Writes run.cfg, opens timeseries.csv and events.csv. */
int fx_tow_out_open(fx_tow_out *o, const fx_tow *tow, const fx_config *cfg, const char *dir, fx_err *err);
int fx_tow_out_sample(fx_tow_out *o, fx_run *r);
/* summary.json (with the run's status) and plots; frees the recorders. */
/* Closes the CSVs, draws the plots, then writes summary.json, whose status is
 * the run's (run_rc, message in r->err) or, when the run was ok, the first
 * output that failed (then r->err becomes its message). Returns the final
 * code; err holds a message not yet in r->err (an output or the summary
 * itself failed), or is untouched. */
int fx_tow_out_close(fx_tow_out *o, fx_run *r, int run_rc, fx_err *err);

/* Mean of column `name` over t in [t0, t1] (NAN when no sample). */
double fx_tow_out_mean(const fx_series *s, const char *name, double t0, double t1);

#endif
