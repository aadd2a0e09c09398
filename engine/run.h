/* engine/run.h — the run loop every scenario shares: fixed steps to the
 * duration, a sample callback at its own rate, an optional frame callback at
 * the frame rate, progress on stderr, and the numerical watchdog (NaN in any
 * body, or the energy audit E - W_thrust growing past a bound: exit 1). */
#ifndef FX_RUN_H
#define FX_RUN_H

#include "world.h"

typedef struct fx_run {
    fx_world *w;
    const char *label;  /* progress prefix: "flexode-tow" */
    double duration;    /* s */
    double sample_dt;   /* s, output rate (rounded to whole steps) */
    double frame_dt;    /* s, frames (0: none) */
    int quiet;
    /* Checks E - W stays below blowup * (|E0| + |W| + 1 J); 0 disables. Elements
     * that dissipate only lower E, so a growth means the integration diverged. */
    double blowup;
    int (*sample)(struct fx_run *r, void *data);  /* called at t = 0 and every sample_dt; r->energy, r->work are current */
    int (*frame)(struct fx_run *r, void *data);   /* called at t = 0 and every frame_dt */
    int (*stop)(struct fx_run *r, void *data);    /* optional: nonzero ends the run early (ok) */
    void *data;
    /* 1: the audit at a sample also sums the world's momentum into p, in the
     * same pass as the energy (fx_world_energy_momentum: the values of
     * fx_world_momentum); for a sample callback that records it */
    int want_p;
    const char *vtk_dir; /* --vtk: ParaView files in vtk_dir/vtk/ at every sample (engine/vtk.h); NULL: none */
    /* outputs */
    double e0;          /* J, energy at t = 0 */
    double energy, work;/* J, fx_world_energy and thrust work at the current sample (set before sample()) */
    double p[3];        /* kg m/s, with want_p: fx_world_momentum at the current sample (set before sample()) */
    double wall_s;      /* s, wall time of the loop */
    fx_err err;
} fx_run;

/* Total work done by the world's thrusters so far, J. */
double fx_run_thrust_work(const fx_world *w);

/* Runs; returns 0, FX_ENUMERIC (r->err says where: a NaN or inf in a body's
 * state or an element's energy or momentum names that body or element),
 * FX_EINTR (SIGINT/SIGTERM caught, see fx_signals_install: the loop stopped
 * at the next step; w->t is the time reached) or the callbacks' code. */
int fx_run_loop(fx_run *r);

double fx_wall_now(void);

/* "ok", "interrupted" (FX_EINTR) or "failed": summary.json's status. */
const char *fx_run_status(int rc);
/* FX_ENUMERIC naming the first body, element or thruster whose state is not finite. */
int fx_run_check_finite(const fx_world *w, fx_err *err);

#endif
