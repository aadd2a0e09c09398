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

/* The smallest multiple of n (> 0) that is >= k (>= 0: w->steps). */
static long next_multiple(long k, long n) { return (k + n - 1) / n * n; }

static void progress(fx_run *r, double t0, int final)
{
    double el = fx_wall_now() - t0;
    double frac = r->w->t / r->duration;
    fprintf(stderr, "%s: t = %7.2f / %.0f s (%3.0f %%), %.0f steps/s, %.1f s elapsed%s", r->label, r->w->t,
            r->duration, 100 * frac, el > 0 ? r->w->steps / el : 0.0, el, final ? "\n" : "");
    if (!final) fputc(isatty(2) ? '\r' : '\n', stderr);
    fflush(stderr);
}

const char *fx_run_status(int rc)
{
    return rc == FX_OK ? "ok" : rc == FX_EINTR ? "interrupted" : "failed";
}

static int finite3(const dReal *v) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

int fx_run_check_finite(const fx_world *w, fx_err *err)
{
    for (int i = 0; i < w->nbodies; i++) {
        const fx_body *b = w->bodies[i];
        const char *ch = !finite3(dBodyGetPosition(b->id)) ? "position" : !finite3(dBodyGetLinearVel(b->id)) ? "velocity"
                       : !finite3(dBodyGetAngularVel(b->id)) ? "angular velocity" : !isfinite(fx_body_energy(b)) ? "kinetic energy"
                       : NULL;
        if (ch) return fx_errf(err, FX_ENUMERIC, "step %ld (t = %.6g s): body %s: %s is not finite", w->steps, w->t, b->name, ch);
    }
    for (int i = 0; i < w->nelems; i++) {
        const fx_elem *e = w->elems[i];
        if (!isfinite(e->ops->energy(e)))
            return fx_errf(err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: energy is not finite", w->steps, w->t, e->name);
        if (e->ops->momentum) {
            double p[3];
            e->ops->momentum(e, p);
            if (!(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2])))
                return fx_errf(err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: momentum is not finite", w->steps, w->t, e->name);
        }
    }
    for (int i = 0; i < w->nthrusters; i++)
        if (!isfinite(w->thrusters[i]->work))
            return fx_errf(err, FX_ENUMERIC, "step %ld (t = %.6g s): thruster %s: work is not finite", w->steps, w->t,
                           w->thrusters[i]->name);
    return FX_OK;
}

/* The energy audit at a sample: E and W for the watchdog and the recorders.
 * Anything not finite stops the run, naming the body or element, before a
 * recorder writes it. */
static int audit(fx_run *r)
{
    r->energy = r->want_p ? fx_world_energy_momentum(r->w, r->p) : fx_world_energy(r->w);
    r->work = fx_run_thrust_work(r->w);
    double E = r->energy, W = r->work;
    if (!isfinite(E) || !isfinite(W)) {
        int rc = fx_run_check_finite(r->w, &r->err);
        return rc ? rc : fx_errf(&r->err, FX_ENUMERIC, "step %ld (t = %.6g s): energy is not finite", r->w->steps, r->w->t);
    }
    if (!(r->blowup > 0)) return FX_OK;
    if (E - W - r->e0 > r->blowup * (fabs(r->e0) + fabs(W) + 1.0))
        return fx_errf(&r->err, FX_ENUMERIC,
                       "step %ld (t = %.6g s): energy blow-up, E - W = %.6g J from E0 = %.6g J (step too large?)",
                       r->w->steps, r->w->t, E - W, r->e0);
    return FX_OK;
}

int fx_run_loop(fx_run *r)
{
    fx_world *w = r->w;
    double nd = r->duration / w->h + 0.5;
    if (!(nd < 9e18)) return fx_errf(&r->err, FX_EINPUT, "run.duration = %g: too many steps of %g s", r->duration, w->h);
    long nsteps = (long)nd;
    long ns = every(r->sample_dt, w->h), nf = every(r->frame_dt, w->h);
    double t0 = fx_wall_now(), next_progress = t0 + 1.0;
    int rc = FX_OK;
    r->e0 = fx_world_energy(w);
    memset(&r->err, 0, sizeof r->err);
    fx_vtk *vtk = NULL;
    if (r->vtk_dir && !(vtk = fx_vtk_open(r->vtk_dir, &r->err))) return FX_EIO;
    /* A sample at every step k with k % ns == 0, a frame where k % nf == 0:
     * the division once per sample or frame, not at every step (a 64-bit
     * division is tens of cycles). next_s and next_f are the first such k
     * not reached yet; k (w->steps) grows by one a step (fx_world_step). */
    long next_s = ns ? next_multiple(w->steps, ns) : 0, next_f = nf ? next_multiple(w->steps, nf) : 0;
    for (;;) {
        long k = w->steps;
        if (ns && k >= next_s) {
            next_s = next_multiple(k + 1, ns);
            if (k % ns == 0) {
                if ((rc = audit(r))) break;
                if (r->sample && (rc = r->sample(r, r->data))) break;
                if (vtk && (rc = fx_vtk_write(vtk, w, &r->err))) break;
            }
        }
        if (nf && k >= next_f) {
            next_f = next_multiple(k + 1, nf);
            if (k % nf == 0 && r->frame && (rc = r->frame(r, r->data))) break;
        }
        if (k >= nsteps || (r->stop && r->stop(r, r->data))) break;
        if (fx_signal_caught()) { /* SIGINT/SIGTERM: stop here, the caller writes everything */
            /* the time series ends at the time reached, as the summary's t_end does */
            if (ns && k % ns != 0 && !(rc = audit(r)) && r->sample) rc = r->sample(r, r->data);
            if (rc) break;
            rc = fx_errf(&r->err, FX_EINTR, "interrupted by signal %d at t = %.6g s (step %ld)", fx_signal_caught(),
                         w->t, w->steps);
            break;
        }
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
