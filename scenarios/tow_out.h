/* scenarios/tow_out.h — flexode-tow's plots: tow.png (the paper's Figs. 4-6),
 * deflection.png, tension.png, phi.png, distance.png, energy.png. The time
 * series, events and summary are the generic recorder's (app/scene_out.h),
 * with the tow's columns and results named in its scene's outputs. */
#ifndef FX_TOW_OUT_H
#define FX_TOW_OUT_H

#include "scene_out.h"
#include "series.h"
#include "tow.h"

typedef struct fx_tow_out {
    const fx_tow *tow;
    const fx_config *cfg;
    const char *dir;
    const fx_series *ts;
} fx_tow_out;

/* fx_scene_plots_fn: app_data is the fx_app whose user is the fx_tow. */
int fx_tow_plots(const fx_scene_out *so, double e0, void *app_data, fx_err *err);

/* fx_scene_result_hook: the shaper's block after max_abs_q. */
void fx_tow_summary_hook(const fx_scene_out *so, cJSON *s, const char *alias, void *app_data);

#endif
