/* scenarios/sweeper/sweeper_out.h — what flexode-sweeper records:
 * timeseries.csv, events.csv, summary.json, run.cfg and the plots of issue 5
 * (debris offset, contact force, deflection, thrust, fuel, perigee). */
#ifndef FX_SWEEPER_OUT_H
#define FX_SWEEPER_OUT_H

#include "render.h"
#include "run.h"
#include "series.h"
#include "sweeper.h"

typedef struct fx_sw_out {
    const fx_sweeper *s;
    const char *dir;
    fx_series ts;
    fx_events_file ev;
    char names[2 * FX_SW_MAX_MODULES][24]; /* thrustI, fuelI */
} fx_sw_out;

#define FX_SW_RUN_CFG_HEADER                                        \
    "# flexode-sweeper: the complete effective configuration.\n" \
    "# Rerun with: flexode-sweeper --config run.cfg\n"
/* run.cfg (the flat keys), then the series below. */
int fx_sw_out_open(fx_sw_out *o, const fx_sweeper *s, const char *dir, fx_err *err);
/* timeseries.csv and events.csv only (run.cfg is the caller's). */
int fx_sw_out_open_series(fx_sw_out *o, const fx_sweeper *s, const char *dir, fx_err *err);
int fx_sw_out_sample(fx_sw_out *o, fx_run *r);
/* The CSVs closed and the plots drawn, then summary.json with the results and
 * the status: the run's, or the first output that failed (as fx_tow_out_close). */
int fx_sw_out_close(fx_sw_out *o, fx_run *r, int run_rc, fx_err *err);
/* One frame with the sweeper's text (time, model, phase; contact, deflection,
 * dv; perigee): flexode-sweeper and flexode-campaign's captures draw the same. */
int fx_sw_out_frame(fx_frames *f, const fx_sweeper *s, fx_run *r);
/* The results as a JSON object (also used by the tests). */
cJSON *fx_sw_summary(const fx_sweeper *s, const fx_run *r, int run_rc);

#endif
