/* app/scene_out.h — the generic recorder of a scene run (docs/scenes.md
 * "Outputs"): timeseries.csv with the channels outputs.columns lists (each
 * element's channels by default), events.csv, summary.json with each
 * element's results (or the outputs.results aliases), run.cfg, and default
 * plots per element kind. Channels and results by element kind:
 *   world:     t, energy, work, px, py, pz
 *   body:      x, y, z (geometric origin), vx, vy, vz, wx, wy, wz (world), tilt_deg
 *   panel:     q1 .. qN (mode tip deflections, m; nan after a break), tip
 *              results break_t (s or null), max_abs_tip (m)
 *   tether:    tension (at b), tension_a, length, phi_deg (chord vs a's x axis),
 *              distance (between the bodies' origins), midspan, slack
 *              results tension_max, tension_mean (over outputs.mean_t0..mean_t1)
 *   thruster:  fx, fy, fz (world), work, thrust (|F| over the last step);  results work
 *   membrane:  deflection (max |node deflection| from the flat plane, m), centre
 *              (the centre node's, signed along the normal), contacts (nodes touching)
 *              results deflection_max (m, over the samples)
 *   compliant: force (|mean contact force| of its membrane's nodes over the last
 *              step, N), depth (deepest node penetration, m), impulse (|contact
 *              impulse| given to its body so far, N s)
 *              results force_max, depth_max (over the samples), impulse (at the end) */
#ifndef FX_SCENE_OUT_H
#define FX_SCENE_OUT_H

#include "record.h"
#include "run.h"
#include "scene.h"
#include "scene_build.h"
#include "series.h"

typedef struct fx_chan {
    int kind;   /* FX_CH_* */
    int elem;   /* index in its kind's list */
    int chan;   /* channel index in its kind */
} fx_chan;

enum { FX_CH_WORLD = 0, FX_CH_BODY, FX_CH_PANEL, FX_CH_TETHER, FX_CH_THRUSTER, FX_CH_MEMBRANE, FX_CH_COMPLIANT };

/* A sample's values: a slot per channel of the world (6), of each body (10),
 * tether (7) and panel (q1 .. q12, tip), and one per column of the other kinds. */
#define FX_SCENE_OUT_SLOTS (6 + 10 * FX_SCENE_MAX_BODIES + 7 * FX_SCENE_MAX_TETHERS \
                            + (FX_MAX_MODES + 1) * FX_SCENE_MAX_PANELS + FX_SCENE_MAX_COLS)

typedef struct fx_scene_out fx_scene_out;
/* A front-end's own plots (the tow's paper figures) instead of the defaults. */
typedef int (*fx_scene_plots_fn)(const fx_scene_out *o, double e0, void *data, fx_err *err);

/* Called after each aliased result is added (a front-end's extra blocks). */
typedef void (*fx_scene_result_hook)(const fx_scene_out *o, cJSON *s, const char *alias, void *data);

struct fx_scene_out {
    const fx_scene *sc;
    const fx_built *b;
    const char *dir;
    fx_series ts;
    fx_events_file ev;
    int ncols;
    fx_chan cols[FX_SCENE_MAX_COLS];
    char names[FX_SCENE_MAX_COLS][FX_SCENE_STR];
    /* results tracked at every sample */
    double max_abs_tip[FX_SCENE_MAX_PANELS];
    double tension_max[FX_SCENE_MAX_TETHERS], tension_sum[FX_SCENE_MAX_TETHERS];
    int tension_n[FX_SCENE_MAX_TETHERS];
    double tilt_max[FX_SCENE_MAX_BODIES];
    double defl_max[FX_SCENE_MAX_MEMBRANES];
    double cforce_max[FX_SCENE_MAX_COMPLIANT], cdepth_max[FX_SCENE_MAX_COMPLIANT];
    /* resolved at open: each tether's end bodies, whether a result needs the tilt */
    int tether_ab[FX_SCENE_MAX_TETHERS][2];
    int need_tilt;
    /* the sample plan, made at open (app/scene_out.c "The sample"): what each
     * element computes per sample, into val; column i is val[slot[i]] */
    double val[FX_SCENE_OUT_SLOTS];
    short slot[FX_SCENE_MAX_COLS];
    unsigned char body_need[FX_SCENE_MAX_BODIES], tether_need[FX_SCENE_MAX_TETHERS];
    int need_p;                        /* a column of px, py, pz: the caller sets fx_run.want_p from it */
    int nother;                        /* columns of the other kinds, by chan_value */
    short other_col[FX_SCENE_MAX_COLS];
    int compliant_mb[FX_SCENE_MAX_COMPLIANT][2]; /* each pair's membrane and body */
    /* set by the caller before open */
    const fx_config *params;   /* summary "parameters": a front-end's flat keys; NULL: the scene */
    fx_scene_plots_fn plots;   /* NULL: default plots per element kind */
    fx_scene_result_hook result_hook; /* NULL: none */
    void *plots_data;          /* passed to both */
};

/* Resolves outputs.columns and outputs.results against the scene (no world
 * needed): FX_EINPUT naming the entry. Call before --out is touched. */
int fx_scene_out_check(const fx_scene *sc, fx_err *err);
/* Opens timeseries.csv and events.csv (run.cfg is the caller's). */
int fx_scene_out_open(fx_scene_out *o, const fx_scene *sc, const fx_built *b, const char *dir, fx_err *err);
int fx_scene_out_sample(fx_scene_out *o, fx_run *r);
/* Closes the CSVs, draws the plots, then writes summary.json, whose status is
 * the run's (run_rc, message in r->err) or, when the run was ok, the first
 * output that failed (then r->err becomes its message). Returns the final
 * code; err holds a message not yet in r->err, or is untouched. */
int fx_scene_out_close(fx_scene_out *o, fx_run *r, int run_rc, fx_err *err);

/* Column index of channel "<element>.<channel>" in the series, or -1. */
int fx_scene_out_col(const fx_scene_out *o, const char *channel);
/* The scene as JSON (summary "parameters" of flexode-run). */
cJSON *fx_scene_json(const fx_scene *sc);

#endif
