/* engine/run.c — the shared run loop. */
#define _POSIX_C_SOURCE 200809L
#include "run.h"
#include "vtk.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

double fx_wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double fx_run_thrust_work(const fx_world *w)
{
    double W = 0;
    for (int i = 0; i < w->nthrusters; i++) W += w->thrusters[i]->work;
    return W;
}

static long every(double dt, double h)
{
    if (!(dt > 0)) return 0;
    long n = (long)(dt / h + 0.5);
    return n < 1 ? 1 : n;
}

static void progress(fx_run *r, double t0, int final)
{
    double el = fx_wall_now() - t0;
    double frac = r->w->t / r->duration;
    fprintf(stderr, "%s: t = %7.2f / %.0f s (%3.0f %%), %.0f steps/s, %.1f s elapsed%s", r->label, r->w->t,
            r->duration, 100 * frac, el > 0 ? r->w->steps / el : 0.0, el, final ? "\n" : "");
    if (!final) fputc(isatty(2) ? '\r' : '\n', stderr);
    fflush(stderr);
}

/* The energy audit at a sample: E and W for the watchdog and the recorders. */
static int audit(fx_run *r)
{
    r->energy = fx_world_energy(r->w);
    r->work = fx_run_thrust_work(r->w);
    if (!(r->blowup > 0)) return FX_OK;
    double E = r->energy, W = r->work;
    if (!isfinite(E))
        return fx_errf(&r->err, FX_ENUMERIC, "step %ld (t = %.6g s): energy is not finite", r->w->steps, r->w->t);
    if (E - W - r->e0 > r->blowup * (fabs(r->e0) + fabs(W) + 1.0))
        return fx_errf(&r->err, FX_ENUMERIC,
                       "step %ld (t = %.6g s): energy blow-up, E - W = %.6g J from E0 = %.6g J (step too large?)",
                       r->w->steps, r->w->t, E - W, r->e0);
    return FX_OK;
}

int fx_run_loop(fx_run *r)
{
    fx_world *w = r->w;
    long nsteps = (long)(r->duration / w->h + 0.5);
    long ns = every(r->sample_dt, w->h), nf = every(r->frame_dt, w->h);
    double t0 = fx_wall_now(), next_progress = t0 + 1.0;
    int rc = FX_OK;
    r->e0 = fx_world_energy(w);
    memset(&r->err, 0, sizeof r->err);
    fx_vtk *vtk = NULL;
    if (r->vtk_dir && !(vtk = fx_vtk_open(r->vtk_dir, &r->err))) return FX_EIO;
    for (;;) {
        long k = w->steps;
        if (ns && k % ns == 0) {
            if ((rc = audit(r))) break;
            if (r->sample && (rc = r->sample(r, r->data))) break;
            if (vtk && (rc = fx_vtk_write(vtk, w, &r->err))) break;
        }
        if (nf && k % nf == 0 && r->frame && (rc = r->frame(r, r->data))) break;
        if (k >= nsteps || (r->stop && r->stop(r, r->data))) break;
        if ((rc = fx_world_step(w))) {
            r->err = w->err;
            break;
        }
        if (!r->quiet && (k & 1023) == 0 && fx_wall_now() > next_progress) {
            progress(r, t0, 0);
            next_progress = fx_wall_now() + 1.0;
        }
    }
    fx_err verr;
    if (fx_vtk_close(vtk, &verr) && !rc) {
        r->err = verr;
        rc = FX_EIO;
    }
    r->wall_s = fx_wall_now() - t0;
    if (!r->quiet) progress(r, t0, 1);
    return rc;
}
