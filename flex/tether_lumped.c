/* flex/tether_lumped.c — the lumped-mass tether (physics.md §3): N segments of
 * free length l0/N, N-1 interior nodes of rho l0/N, each segment tension-only
 * with stiffness N ct and damping N dt. The nodes are this element's own
 * contiguous arrays (structure of arrays, so the loops vectorize), not ODE
 * bodies; the end "nodes" 0 and N are the attachment points.
 *
 * Design note. The axial node frequencies reach w_max = 2 sqrt(N ct / m_node)
 * (66 600 rad/s for N = 200 with case-1 stiffness), far above what the world
 * step resolves, so the chain has its own integrators:
 *
 * explicit: velocity Verlet sub-steps of hs <= 0.5 / w_max. The chain lives
 *   half a world step ahead of the bodies: advance() (bodies at t_k+1 after
 *   ODE's step) integrates it over the window [t_k+1/2, t_k+3/2], the ends
 *   moving linearly from where the last window left them to x + (h/2) v, the
 *   bodies' current attachment points extrapolated half a step. The window is
 *   centred on t_k+1, so its mean end force is the force at x_k+1 (up to an
 *   O(h^2 a) shift that acts like a mass, not a damper) — what ODE's
 *   symplectic Euler wants. A window ending at t_k+1 would lag by h/2 and pump
 *   energy in at w^2 h / 2 per second (0.018 /s for the case-1 tether mode);
 *   one starting at t_k would drain it at the same rate. The end path is
 *   continuous, so no force spikes excite the axial modes.
 * implicit: one linearized backward-Euler step per world step (Baraff &
 *   Witkin 1998), the ends at the bodies' current attachment points, the
 *   segment Jacobians (axial N ct, geometric T/l across) assembled into a
 *   block-tridiagonal system solved by the block Thomas algorithm, O(N).
 *   Unconditionally stable, but it damps what the step does not resolve.
 *
 * Either way the element keeps the impulse its end segments gave the chain
 * over the window (trapezoidal sums of the sub-step forces) and the next
 * apply() hands exactly minus that to the bodies (ODE's v += h F / m is exact),
 * so the chain plus the bodies exchange momentum to rounding: the impulse not
 * yet delivered is counted in momentum(). FX_LUMPED_AUTO picks explicit when it
 * needs at most EXPLICIT_MAX_SUB sub-steps per world step (measurements in
 * docs/fidelity.md), implicit otherwise. */
#include <stdlib.h>
#include <string.h>

#include "flex.h"

/* w_max hs. Velocity Verlet is linearly stable below 2, but snapping (slack
 * segments re-tightening) pumps energy in at 1.6 and 1.0 (the free-tether
 * workload with N = 50 and 200 blew up within 70 s); 0.5 held for 200 s. */
#define SAFETY 0.5
#define EXPLICIT_MAX_SUB 100 /* AUTO: explicit up to this many sub-steps per world step */

typedef struct lumped {
    fx_tether t;
    int n;             /* segments; nodes 0..n */
    int scheme;        /* FX_LUMPED_EXPLICIT or _IMPLICIT */
    double m;          /* kg, interior node mass rho l0 / n */
    double k, c, ls;   /* N/m, N s/m, m: segment stiffness, damping, free length */
    /* nodes 0..n (0 and n: the ends), world frame; segment forces 0..n-1
     * (force of segment i on node i, minus that on node i+1) */
    double *px, *py, *pz, *vx, *vy, *vz, *fx, *fy, *fz;
    double *work;      /* implicit solver scratch (Kd, Kr, C': 27 n; dv: 3 (n + 1)), reused by draw */
    int nsub;          /* explicit sub-steps for h_sub */
    double h_sub;      /* s, world step nsub was chosen for */
    int primed;        /* a window has been integrated (pending is valid) */
    double ja[3], jb[3]; /* N s, impulse of the end segments on the chain, not yet given to the bodies */
    double h_pend;     /* s, the window the pending impulse belongs to */
    unsigned char *act; /* implicit: segment active (taut at the step's end) */
} lumped;

/* ---- geometry and forces ---- */

/* Segment forces from the current node arrays (the hot loop: restrict
 * locals, one sqrt and one division per segment). With damping, the rate of
 * stretch uses the node velocities (ends: their path velocity). */
static void seg_forces(lumped *L)
{
    const int n = L->n;
    const double k = L->k, c = L->c, ls = L->ls;
    const double *restrict px = L->px, *restrict py = L->py, *restrict pz = L->pz;
    const double *restrict vx = L->vx, *restrict vy = L->vy, *restrict vz = L->vz;
    double *restrict fx = L->fx, *restrict fy = L->fy, *restrict fz = L->fz;
    if (c > 0) {
        for (int i = 0; i < n; i++) {
            double dx = px[i + 1] - px[i], dy = py[i + 1] - py[i], dz = pz[i + 1] - pz[i];
            double l = sqrt(dx * dx + dy * dy + dz * dz), il = 1.0 / l;
            double T = k * (l - ls) + c * ((vx[i + 1] - vx[i]) * dx + (vy[i + 1] - vy[i]) * dy + (vz[i + 1] - vz[i]) * dz) * il;
            double g = l > ls ? T * il : 0.0; /* tension only */
            g = g > 0.0 ? g : 0.0;
            fx[i] = g * dx; fy[i] = g * dy; fz[i] = g * dz;
        }
        return;
    }
    for (int i = 0; i < n; i++) {
        double dx = px[i + 1] - px[i], dy = py[i + 1] - py[i], dz = pz[i + 1] - pz[i];
        double l = sqrt(dx * dx + dy * dy + dz * dz);
        double g = k - k * ls / l; /* T / l */
        g = g > 0.0 ? g : 0.0;     /* tension only (branch-free: maxsd) */
        fx[i] = g * dx; fy[i] = g * dy; fz[i] = g * dz;
    }
}

static void set_end(lumped *L, int i, const double p[3], const double v[3])
{
    L->px[i] = p[0]; L->py[i] = p[1]; L->pz[i] = p[2];
    L->vx[i] = v[0]; L->vy[i] = v[1]; L->vz[i] = v[2];
}

/* v += w * (net force) / m, then x += hs v (hs = 0: kick only), interior nodes */
static void kick_drift(lumped *L, double w, double hs)
{
    const int n = L->n;
    const double a = w / L->m;
    const double *restrict fx = L->fx, *restrict fy = L->fy, *restrict fz = L->fz;
    double *restrict vx = L->vx, *restrict vy = L->vy, *restrict vz = L->vz;
    double *restrict px = L->px, *restrict py = L->py, *restrict pz = L->pz;
    for (int i = 1; i < n; i++) {
        vx[i] += a * (fx[i] - fx[i - 1]);
        vy[i] += a * (fy[i] - fy[i - 1]);
        vz[i] += a * (fz[i] - fz[i - 1]);
        px[i] += hs * vx[i];
        py[i] += hs * vy[i];
        pz[i] += hs * vz[i];
    }
}

static void drift(lumped *L, double hs) { kick_drift(L, 0.0, hs); }

/* Impulse bookkeeping: segment 0 pulls node 0 (end a) with +f0, segment n-1
 * pulls node n (end b) with -f_{n-1}; the chain takes the opposite. */
static void add_end_impulse(lumped *L, double w)
{
    int e = L->n - 1;
    L->ja[0] -= w * L->fx[0]; L->ja[1] -= w * L->fy[0]; L->ja[2] -= w * L->fz[0];
    L->jb[0] += w * L->fx[e]; L->jb[1] += w * L->fy[e]; L->jb[2] += w * L->fz[e];
}

static void end_state(const fx_body *b, const double p_g[3], double h, double p[3], double v[3])
{
    fx_body_point_w(b, p_g, p);
    fx_body_point_vel_w(b, p_g, v);
    fx_v3_axpy(p, h, v);
}

/* ---- explicit: velocity Verlet over a window centred on the bodies' time ---- */

static int substeps_for(const lumped *L, double h)
{
    double wmax = 2.0 * sqrt(L->k / L->m), hs = SAFETY / wmax;
    if (L->c > 0) { /* explicit damping: 4 c hs / m <= 1 */
        double hc = L->m / (4.0 * L->c);
        if (hc < hs) hs = hc;
    }
    double n = ceil(h / hs);
    return n < 1 ? 1 : n > 1e7 ? 10000000 : (int)n;
}

/* Window of length h ending with the ends at x + (h/2) v of the bodies now. */
static void explicit_window(lumped *L, double h)
{
    fx_tether *t = &L->t;
    double a1[3], b1[3], va[3], vb[3], a0[3], b0[3];
    if (L->h_sub != h) { L->nsub = substeps_for(L, h); L->h_sub = h; }
    int ns = L->nsub, n = L->n;
    double hs = h / ns;
    end_state(t->a, t->pa_g, 0.5 * h, a1, va);
    end_state(t->b, t->pb_g, 0.5 * h, b1, vb);
    fx_v3_set(a0, L->px[0], L->py[0], L->pz[0]);
    fx_v3_set(b0, L->px[n], L->py[n], L->pz[n]);
    /* the ends' path velocity over the window (damping only) */
    for (int k = 0; k < 3; k++) { va[k] = (a1[k] - a0[k]) / h; vb[k] = (b1[k] - b0[k]) / h; }
    set_end(L, 0, a0, va);
    set_end(L, n, b0, vb);
    seg_forces(L); /* forces at the window start (same state as the last window's end) */
    memset(L->ja, 0, sizeof L->ja);
    memset(L->jb, 0, sizeof L->jb);
    /* velocity Verlet with the kicks merged: 1/2 kick, (drift, force, kick) x ns, the last kick 1/2 */
    for (int j = 1; j <= ns; j++) {
        double w = j == 1 ? 0.5 * hs : hs, f = (double)j / ns, pa[3], pb[3];
        add_end_impulse(L, w);
        kick_drift(L, w, hs);
        for (int k = 0; k < 3; k++) { pa[k] = a0[k] + f * (a1[k] - a0[k]); pb[k] = b0[k] + f * (b1[k] - b0[k]); }
        set_end(L, 0, pa, va);
        set_end(L, n, pb, vb);
        seg_forces(L);
    }
    add_end_impulse(L, 0.5 * hs);
    kick_drift(L, 0.5 * hs, 0.0);
}

/* ---- implicit: linearized backward Euler, block-tridiagonal solve ---- */

/* 3x3 helpers, row-major */
static void m3_inv(const double A[9], double R[9])
{
    double c0 = A[4] * A[8] - A[5] * A[7], c1 = A[5] * A[6] - A[3] * A[8], c2 = A[3] * A[7] - A[4] * A[6];
    double id = 1.0 / (A[0] * c0 + A[1] * c1 + A[2] * c2);
    R[0] = c0 * id; R[1] = (A[2] * A[7] - A[1] * A[8]) * id; R[2] = (A[1] * A[5] - A[2] * A[4]) * id;
    R[3] = c1 * id; R[4] = (A[0] * A[8] - A[2] * A[6]) * id; R[5] = (A[2] * A[3] - A[0] * A[5]) * id;
    R[6] = c2 * id; R[7] = (A[1] * A[6] - A[0] * A[7]) * id; R[8] = (A[0] * A[4] - A[1] * A[3]) * id;
}

static void m3_mm(const double A[9], const double B[9], double R[9])
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) R[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
}

/* Bilateral force of the active segments (slack ones: 0). Backward Euler
 * with a one-sided spring decided at the step's start injects energy each
 * time a slack segment ends the step stretched (it was treated explicitly),
 * so the active set is that of the step's end (implicit_step iterates on it)
 * and an active segment acts as a linear spring over the whole step. */
static void seg_forces_active(lumped *L, const unsigned char *act)
{
    for (int i = 0; i < L->n; i++) {
        double d[3] = {L->px[i + 1] - L->px[i], L->py[i + 1] - L->py[i], L->pz[i + 1] - L->pz[i]};
        double l = fx_v3_norm(d), g = 0;
        if (act[i] && l > 0) {
            double T = L->k * (l - L->ls);
            if (L->c > 0)
                T += L->c * ((L->vx[i + 1] - L->vx[i]) * d[0] + (L->vy[i + 1] - L->vy[i]) * d[1] + (L->vz[i + 1] - L->vz[i]) * d[2]) / l;
            g = T / l;
        }
        L->fx[i] = g * d[0]; L->fy[i] = g * d[1]; L->fz[i] = g * d[2];
    }
}

/* Segment i's force Jacobian df_i/d(p_{i+1} - p_i) (symmetric): active:
 * k dd^T + (T+/l)(I - dd^T) (no negative geometric stiffness), else 0. Kd
 * adds the damping folded in for backward Euler (c/h dd^T: the rate change
 * enters as dv / h). */
static void seg_jacobian(const lumped *L, int i, int active, double h, double K[9], double Kd[9])
{
    double d[3] = {L->px[i + 1] - L->px[i], L->py[i + 1] - L->py[i], L->pz[i + 1] - L->pz[i]};
    double l = fx_v3_norm(d), g = L->fx[i] * d[0] + L->fy[i] * d[1] + L->fz[i] * d[2]; /* T l */
    memset(K, 0, 9 * sizeof *K);
    memset(Kd, 0, 9 * sizeof *Kd);
    if (!active || !(l > 0)) return;
    double kt = g > 0 ? g / (l * l) : 0.0, cd = L->c / h;
    fx_v3_scale(d, d, 1.0 / l);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            K[3 * r + c] = (L->k - kt) * d[r] * d[c] + (r == c ? kt : 0);
            Kd[3 * r + c] = K[3 * r + c] + cd * d[r] * d[c];
        }
}

/* Velocity of interior node i, zero at the ends (prescribed: their motion
 * over the step is already in the positions the forces were taken at). */
static void node_v(const lumped *L, int i, double v[3])
{
    if (i < 1 || i >= L->n) fx_v3_set(v, 0, 0, 0);
    else fx_v3_set(v, L->vx[i], L->vy[i], L->vz[i]);
}

/* Row i of (M + h^2 Lap(Kd)) dv = h F + h^2 Lap(Kr) v over the interior nodes:
 * D_i = m I + h^2 (Kd_{i-1} + Kd_i), off-diagonal -h^2 Kd, right-hand side
 * r_i = h (f_i - f_{i-1}) + h^2 [Kr_i (v_{i+1} - v_i) - Kr_{i-1} (v_i - v_{i-1})]. */
static void implicit_row(const lumped *L, int i, double h, const double *Kd, const double *Kr, double D[9], double r[3])
{
    double vm[3], vi[3], vp[3], dp[3], dm[3], kp[3], km[3], h2 = h * h;
    node_v(L, i - 1, vm); node_v(L, i, vi); node_v(L, i + 1, vp);
    fx_v3_sub(dp, vp, vi);
    fx_v3_sub(dm, vi, vm);
    fx_m3_mul(kp, Kr + 9 * i, dp);
    fx_m3_mul(km, Kr + 9 * (i - 1), dm);
    r[0] = h * (L->fx[i] - L->fx[i - 1]) + h2 * (kp[0] - km[0]);
    r[1] = h * (L->fy[i] - L->fy[i - 1]) + h2 * (kp[1] - km[1]);
    r[2] = h * (L->fz[i] - L->fz[i - 1]) + h2 * (kp[2] - km[2]);
    for (int q = 0; q < 9; q++) D[q] = h2 * (Kd[9 * (i - 1) + q] + Kd[9 * i + q]) + (q % 4 == 0 ? L->m : 0);
}

/* Block Thomas: C'_i = D'^-1_i (-h^2 Kd_i), d'_i = D'^-1_i (r_i + h^2 Kd_{i-1} d'_{i-1}),
 * D'_i = D_i + h^2 Kd_{i-1} C'_{i-1}; then dv_i = d'_i - C'_i dv_{i+1}. */
static int block_thomas(const lumped *L, double h, const double *Kd, const double *Kr, double *Cp, double *dv)
{
    int ni = L->n - 1;
    double h2 = h * h, D[9], Di[9], r[3], tmp[9], u[3];
    for (int i = 1; i <= ni; i++) {
        implicit_row(L, i, h, Kd, Kr, D, r);
        if (i > 1) {
            m3_mm(Kd + 9 * (i - 1), Cp + 9 * (i - 1), tmp);
            for (int q = 0; q < 9; q++) D[q] += h2 * tmp[q];
            fx_m3_mul(u, Kd + 9 * (i - 1), dv + 3 * (i - 1));
            fx_v3_axpy(r, h2, u);
        }
        m3_inv(D, Di);
        if (!isfinite(Di[0] + Di[4] + Di[8])) return FX_ENUMERIC;
        m3_mm(Di, Kd + 9 * i, Cp + 9 * i);
        for (int q = 0; q < 9; q++) Cp[9 * i + q] *= -h2;
        fx_m3_mul(dv + 3 * i, Di, r);
    }
    for (int i = ni - 1; i >= 1; i--) {
        fx_m3_mul(u, Cp + 9 * i, dv + 3 * (i + 1));
        fx_v3_axpy(dv + 3 * i, -1.0, u);
    }
    return FX_OK;
}

/* Impulse of end segment s (0 or n-1) on the chain over the step, from the
 * same linearization: h [f_s + h Kr_s dp' + (Kd_s - Kr_s) h dv_inner] with dp'
 * the inner node's new velocity (toward the segment's far node). */
static void implicit_end_impulse(lumped *L, double h, const double *Kd, const double *Kr, const double *dv)
{
    int n = L->n, e = n - 1;
    double v1[3], vn[3], w1[3] = {0, 0, 0}, wn[3] = {0, 0, 0}, a[3], b[3], Kc[9];
    node_v(L, 1, v1);
    node_v(L, n - 1, vn);
    if (n > 1) { fx_v3_copy(w1, dv + 3); fx_v3_copy(wn, dv + 3 * (n - 1)); }
    /* segment 0: d = p1 - p0, rate +v'_1; segment n-1: d = pn - p_{n-1}, rate -v'_{n-1} */
    fx_m3_mul(a, Kr, v1);
    for (int q = 0; q < 9; q++) Kc[q] = Kd[q] - Kr[q];
    fx_m3_mul(b, Kc, w1);
    fx_v3_add(a, a, b);
    L->ja[0] = -h * (L->fx[0] + h * a[0]); L->ja[1] = -h * (L->fy[0] + h * a[1]); L->ja[2] = -h * (L->fz[0] + h * a[2]);
    fx_m3_mul(a, Kr + 9 * e, vn);
    for (int q = 0; q < 9; q++) Kc[q] = Kd[9 * e + q] - Kr[9 * e + q];
    fx_m3_mul(b, Kc, wn);
    fx_v3_add(a, a, b);
    L->jb[0] = h * (L->fx[e] - h * a[0]); L->jb[1] = h * (L->fy[e] - h * a[1]); L->jb[2] = h * (L->fz[e] - h * a[2]);
}

/* Is segment i longer than its free length after a step of h with the
 * interior velocities v + dv (the ends are already at their new points)? */
static int taut_after(const lumped *L, int i, double h, const double *dv)
{
    double d[3] = {L->px[i + 1] - L->px[i], L->py[i + 1] - L->py[i], L->pz[i + 1] - L->pz[i]};
    for (int side = 0; side < 2; side++) {
        int j = i + side;
        if (j < 1 || j >= L->n) continue;
        double sg = side ? h : -h;
        d[0] += sg * (L->vx[j] + (dv ? dv[3 * j] : 0));
        d[1] += sg * (L->vy[j] + (dv ? dv[3 * j + 1] : 0));
        d[2] += sg * (L->vz[j] + (dv ? dv[3 * j + 2] : 0));
    }
    return fx_v3_norm(d) > L->ls;
}

/* One linearized backward-Euler step, the ends already at the bodies' new
 * attachment points (interior nodes still at the old time); the active set
 * is iterated until it matches the segments' lengths at the step's end. */
static int implicit_step(lumped *L, double h)
{
    enum { MAX_ITER = 8 };
    fx_tether *t = &L->t;
    int n = L->n, changed = 1;
    double pa[3], pb[3], va[3], vb[3];
    end_state(t->a, t->pa_g, 0.0, pa, va);
    end_state(t->b, t->pb_g, 0.0, pb, vb);
    set_end(L, 0, pa, va);
    set_end(L, n, pb, vb);
    double *Kd = L->work, *Kr = Kd + 9 * (size_t)n, *Cp = Kr + 9 * (size_t)n, *dv = Cp + 9 * (size_t)n;
    for (int i = 0; i < n; i++) L->act[i] = (unsigned char)taut_after(L, i, h, NULL);
    for (int it = 0; it < MAX_ITER && changed; it++) {
        seg_forces_active(L, L->act);
        for (int i = 0; i < n; i++) seg_jacobian(L, i, L->act[i], h, Kr + 9 * i, Kd + 9 * i);
        if (block_thomas(L, h, Kd, Kr, Cp, dv)) return FX_ENUMERIC;
        changed = 0;
        for (int i = 0; i < n; i++) {
            unsigned char a = (unsigned char)taut_after(L, i, h, dv);
            changed |= a != L->act[i];
            L->act[i] = a;
        }
    }
    for (int i = 1; i < n; i++) {
        L->vx[i] += dv[3 * i]; L->vy[i] += dv[3 * i + 1]; L->vz[i] += dv[3 * i + 2];
    }
    implicit_end_impulse(L, h, Kd, Kr, dv);
    drift(L, h);
    return FX_OK;
}

/* ---- element callbacks ---- */

static void update_shape(lumped *L)
{
    fx_tether *t = &L->t;
    int n = L->n, h = n / 2;
    double a[3] = {L->px[0], L->py[0], L->pz[0]}, b[3] = {L->px[n], L->py[n], L->pz[n]}, d[3], mid[3], o[3];
    fx_v3_sub(d, b, a);
    double l = fx_v3_norm(d);
    if (n % 2 == 0) fx_v3_set(mid, L->px[h], L->py[h], L->pz[h]);
    else fx_v3_set(mid, 0.5 * (L->px[h] + L->px[h + 1]), 0.5 * (L->py[h] + L->py[h + 1]), 0.5 * (L->pz[h] + L->pz[h + 1]));
    for (int k = 0; k < 3; k++) o[k] = mid[k] - 0.5 * (a[k] + b[k]);
    if (l > 0) fx_v3_axpy(o, -fx_v3_dot(o, d) / (l * l), d);
    fx_v3_copy(t->midspan_w, o);
    t->midspan = fx_v3_norm(o);
    int ns = 0;
    if (L->scheme == FX_LUMPED_IMPLICIT)
        for (int i = 0; i < n; i++) ns += !L->act[i];
    else
        for (int i = 0; i < n; i++) ns += L->fx[i] == 0 && L->fy[i] == 0 && L->fz[i] == 0;
    t->nslack = ns;
    fx_body_point_w(t->a, t->pa_g, a);
    fx_body_point_w(t->b, t->pb_g, b);
    fx_v3_sub(d, b, a);
    t->length = fx_v3_norm(d);
}

/* AUTO: explicit (accurate, undamped) while it needs at most
 * EXPLICIT_MAX_SUB sub-steps of the world step h, implicit beyond. */
static int pick_scheme(const lumped *L, double h)
{
    return substeps_for(L, h) <= EXPLICIT_MAX_SUB ? FX_LUMPED_EXPLICIT : FX_LUMPED_IMPLICIT;
}

/* Before the first step: the chain starts where the scheme wants it, half a
 * step (explicit window) or a step (implicit) back along its velocities. */
static void prime(lumped *L, double h)
{
    double b = L->scheme == FX_LUMPED_EXPLICIT ? 0.5 * h : h;
    int i0 = L->scheme == FX_LUMPED_EXPLICIT ? 0 : 1, i1 = L->scheme == FX_LUMPED_EXPLICIT ? L->n : L->n - 1;
    for (int i = i0; i <= i1; i++) {
        L->px[i] -= b * L->vx[i]; L->py[i] -= b * L->vy[i]; L->pz[i] -= b * L->vz[i];
    }
}

static int integrate(lumped *L, fx_world *w, double h)
{
    if (L->scheme == FX_LUMPED_AUTO) L->scheme = pick_scheme(L, h);
    if (!L->primed) prime(L, h);
    if (L->scheme == FX_LUMPED_EXPLICIT) explicit_window(L, h);
    else if (implicit_step(L, h))
        return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: singular chain matrix",
                       w->steps, w->t, L->t.base.name);
    L->h_pend = h;
    L->primed = 1;
    fx_tether *t = &L->t;
    t->tension_a = fx_v3_norm(L->ja) / h;
    t->tension_b = fx_v3_norm(L->jb) / h;
    update_shape(L);
    for (int i = 1; i < L->n; i++)
        if (!isfinite(L->px[i] + L->py[i] + L->pz[i] + L->vx[i] + L->vy[i] + L->vz[i]))
            return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: node %d is not finite",
                           w->steps, w->t, t->base.name, i);
    fx_tether_update_slack(t, w, t->tension_a == 0 && t->tension_b == 0);
    return FX_OK;
}

/* Hands the bodies the impulse the chain's end segments took (sign flipped). */
static int lumped_apply(fx_elem *e, fx_world *w)
{
    lumped *L = (lumped *)e;
    int rc;
    if (!L->primed && (rc = integrate(L, w, w->h))) return rc;
    double fa[3], fb[3];
    fx_v3_scale(fa, L->ja, -1.0 / L->h_pend);
    fx_v3_scale(fb, L->jb, -1.0 / L->h_pend);
    fx_body_add_force_at(L->t.a, fa, L->t.pa_g);
    fx_body_add_force_at(L->t.b, fb, L->t.pb_g);
    /* delivered: the world step is h_pend, so the bodies now hold it */
    memset(L->ja, 0, sizeof L->ja);
    memset(L->jb, 0, sizeof L->jb);
    return FX_OK;
}

/* After ODE's step: the next window, centred on the bodies' new time. Events
 * carry that time (as the panels' breaks do). */
static int lumped_advance(fx_elem *e, fx_world *w, double h)
{
    double t0 = w->t;
    w->t += h;
    int rc = integrate((lumped *)e, w, h);
    w->t = t0;
    return rc;
}

static double lumped_energy(const fx_elem *e)
{
    const lumped *L = (const lumped *)e;
    double E = 0;
    for (int i = 1; i < L->n; i++)
        E += 0.5 * L->m * (L->vx[i] * L->vx[i] + L->vy[i] * L->vy[i] + L->vz[i] * L->vz[i]);
    for (int i = 0; i < L->n; i++) {
        double dx = L->px[i + 1] - L->px[i], dy = L->py[i + 1] - L->py[i], dz = L->pz[i + 1] - L->pz[i];
        double s = sqrt(dx * dx + dy * dy + dz * dz) - L->ls;
        if (s > 0) E += 0.5 * L->k * s * s;
    }
    return E;
}

/* The nodes' momentum plus the impulse taken from the bodies' side and not yet
 * handed back (between advance and the next apply). */
static void lumped_momentum(const fx_elem *e, double p[3])
{
    const lumped *L = (const lumped *)e;
    double sx = 0, sy = 0, sz = 0;
    for (int i = 1; i < L->n; i++) { sx += L->vx[i]; sy += L->vy[i]; sz += L->vz[i]; }
    fx_v3_set(p, L->m * sx, L->m * sy, L->m * sz);
    fx_v3_axpy(p, -1.0, L->ja);
    fx_v3_axpy(p, -1.0, L->jb);
}

static void lumped_draw(const fx_elem *e, fx_draw *out)
{
    const lumped *L = (const lumped *)e;
    if (!out->polyline) return;
    double *pts = L->work + 27 * (size_t)L->n; /* the solver's dv scratch, 3 (n + 1) doubles */
    for (int i = 0; i <= L->n; i++) { pts[3 * i] = L->px[i]; pts[3 * i + 1] = L->py[i]; pts[3 * i + 2] = L->pz[i]; }
    /* the end nodes are the attachment points where the bodies are now */
    fx_body_point_w(L->t.a, L->t.pa_g, pts);
    fx_body_point_w(L->t.b, L->t.pb_g, pts + 3 * L->n);
    out->polyline(out->ctx, pts, L->n + 1, L->t.slack ? NAN : L->t.tension_b);
}

static void lumped_destroy(fx_elem *e)
{
    lumped *L = (lumped *)e;
    free(L->px);
    free(L->work);
    free(L->act);
}

static const fx_elem_ops lumped_ops = {
    .kind = "tether_lumped",
    .pass = 0,
    .apply = lumped_apply,
    .advance = lumped_advance,
    .energy = lumped_energy,
    .momentum = lumped_momentum,
    .draw = lumped_draw,
    .destroy = lumped_destroy,
};

/* Nodes evenly on the chord, moving with it (the rigid-chord velocity field). */
static void place_nodes(lumped *L)
{
    double A[3], B[3], vA[3], vB[3];
    fx_body_point_w(L->t.a, L->t.pa_g, A);
    fx_body_point_w(L->t.b, L->t.pb_g, B);
    fx_body_point_vel_w(L->t.a, L->t.pa_g, vA);
    fx_body_point_vel_w(L->t.b, L->t.pb_g, vB);
    for (int i = 0; i <= L->n; i++) {
        double s = (double)i / L->n, p[3], v[3];
        for (int k = 0; k < 3; k++) { p[k] = A[k] + s * (B[k] - A[k]); v[k] = vA[k] + s * (vB[k] - vA[k]); }
        set_end(L, i, p, v);
    }
}

fx_elem *fx_tether_lumped_create(const fx_tether_params *p, fx_body *a, const double pa_g[3], fx_body *b,
                                 const double pb_g[3], fx_err *err)
{
    if (p->segments < 1 || p->segments > 1000000) {
        fx_errf(err, FX_EINPUT, "tether.segments = %d: must be 1..1000000", p->segments);
        return NULL;
    }
    if (!(p->density > 0) || !isfinite(p->density)) {
        fx_errf(err, FX_EINPUT, "tether.density = %g: must be > 0 (kg/m) for the lumped tether", p->density);
        return NULL;
    }
    lumped *L = calloc(1, sizeof *L);
    if (!L) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    int n = p->segments;
    size_t nn = (size_t)n + 1;
    L->px = calloc(9 * nn, sizeof *L->px);
    L->work = calloc(27 * (size_t)n + 3 * nn + 9, sizeof *L->work);
    L->act = calloc((size_t)n, 1);
    if (!L->px || !L->work || !L->act) {
        free(L->px); free(L->work); free(L->act); free(L);
        fx_errf(err, FX_ENOMEM, "out of memory for %d tether segments", n);
        return NULL;
    }
    L->py = L->px + nn; L->pz = L->py + nn;
    L->vx = L->pz + nn; L->vy = L->vx + nn; L->vz = L->vy + nn;
    L->fx = L->vz + nn; L->fy = L->fx + nn; L->fz = L->fy + nn;
    fx_tether_init(&L->t, &lumped_ops, p, a, pa_g, b, pb_g);
    L->n = n;
    L->m = p->density * p->l0 / n;
    L->k = n * p->ct;
    L->c = n * p->dt;
    L->ls = p->l0 / n;
    L->scheme = p->scheme == FX_LUMPED_EXPLICIT || p->scheme == FX_LUMPED_IMPLICIT ? p->scheme : FX_LUMPED_AUTO;
    place_nodes(L);
    return &L->t.base;
}

/* ---- accessors ---- */

int fx_lumped_nnodes(const fx_elem *e) { return ((const lumped *)e)->n + 1; }
int fx_lumped_scheme(const fx_elem *e) { return ((const lumped *)e)->scheme; }

int fx_lumped_substeps(const fx_elem *e)
{
    const lumped *L = (const lumped *)e;
    return L->scheme == FX_LUMPED_EXPLICIT ? L->nsub : 0;
}

void fx_lumped_node(const fx_elem *e, int i, double p[3], double v[3])
{
    const lumped *L = (const lumped *)e;
    if (p) fx_v3_set(p, L->px[i], L->py[i], L->pz[i]);
    if (v) fx_v3_set(v, L->vx[i], L->vy[i], L->vz[i]);
}

void fx_lumped_set_node(fx_elem *e, int i, const double p[3], const double v[3])
{
    lumped *L = (lumped *)e;
    if (i < 1 || i >= L->n) return;
    set_end(L, i, p, v);
}
