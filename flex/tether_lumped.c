/* flex/tether_lumped.c — the lumped-mass tether (docs/model.md §3): N segments of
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
 * docs/fidelity.md), generalized-alpha otherwise. */
#include <stdlib.h>
#include <string.h>

#include "flex.h"

/* w_max hs. Velocity Verlet is linearly stable below 2, but snapping (slack
 * segments re-tightening) pumps energy in at 1.6 and 1.0 (the free-tether
 * workload with N = 50 and 200 blew up within 70 s); 0.5 held for 200 s. */
#define SAFETY 0.5
/* AUTO: explicit up to this many sub-steps per world step, generalized-alpha
 * beyond. Measured (bench-tether --auto, the tow at 2 ms, cases 1 and 2,
 * N = 5..200, docs/fidelity.md): both meet the accuracy (tension within 1 %
 * of a 4x finer explicit chain on the 1 s moving average, break times to the
 * step); explicit is the cheaper at 5-9 sub-steps, they tie at 14, and
 * generalized-alpha is 1.6-10x cheaper from 22 on. (At 100, the old limit,
 * explicit cost 3-10x more.) */
#define EXPLICIT_MAX_SUB 12

typedef struct lumped {
    fx_tether t;
    int n;             /* segments; nodes 0..n */
    int scheme;        /* FX_LUMPED_EXPLICIT or _IMPLICIT */
    double m;          /* kg, interior node mass rho l0 / n */
    double k, c, ls;   /* N/m, N s/m, m: segment stiffness, damping, free length */
    /* nodes 0..n (0 and n: the ends), world frame; segment forces 0..n-1
     * (force of segment i on node i, minus that on node i+1) */
    double *px, *py, *pz, *vx, *vy, *vz, *fx, *fy, *fz;
    double *work;      /* implicit solver scratch (Kr, Kd: 12 n; X: 9 (n + 1); dv at 27 n: 3 (n + 1);
                        * genalpha's y~, v_n, x_n after dv: 3 (n + 1) each), dv reused by draw */
    int nsub;          /* explicit sub-steps for h_sub */
    double h_sub;      /* s, world step nsub was chosen for */
    int primed;        /* a window has been integrated (pending is valid) */
    double ja[3], jb[3]; /* N s, impulse of the end segments on the chain, not yet given to the bodies */
    double h_pend;     /* s, the window the pending impulse belongs to */
    unsigned char *act; /* implicit, genalpha: segment active (taut at the step's end) */
    /* genalpha state (with px..vz it resumes a run): the Newmark accelerations
     * of the nodes and each end segment's share of sum m a (so the end
     * impulses stay exact) */
    double *ax, *ay, *az;
    double Aa[3], Ab[3]; /* N */
    long newton;         /* genalpha: Newton iterations so far (cost diagnostics) */
    double fixup_max;    /* largest |dp - ja - jb| / (|ja| + |jb|) so far (the rounding fix-up, tests bound it) */
    int avx;             /* genalpha: run the step's AVX copy (the CPU has AVX; same bits as the baseline's) */
} lumped;

/* The generalized-alpha step is compiled twice on x86-64: for the baseline
 * (SSE2) and for AVX, whose copy the element runs when the CPU has AVX
 * (L->avx). The VEX encoding's three-operand arithmetic saves the register
 * copies of the two-operand SSE2 code (about a sixth of the step's
 * instructions); the operations and their order are the same (AVX has no
 * FMA, and -std=c11 does not contract), and so are the results, bit for bit
 * (tests/fidelity/test_tether_genalpha.c, two_copies: both stepped side by side).
 * FX_INLINE puts the step's helpers into each copy. */
#define FX_INLINE static inline __attribute__((always_inline))
#if defined(__x86_64__) && defined(__GNUC__)
#define GA_AVX 1
#endif

/* Records the size of the rounding fix-up r = dp - ja - jb against the impulses. */
static void note_fixup(lumped *L, const double dp[3])
{
    double r[3], s = fx_v3_norm(L->ja) + fx_v3_norm(L->jb);
    for (int k = 0; k < 3; k++) r[k] = dp[k] - L->ja[k] - L->jb[k];
    double f = s > 0 ? fx_v3_norm(r) / s : fx_v3_norm(r) > 0 ? INFINITY : 0.0;
    if (!(f <= L->fixup_max)) L->fixup_max = f; /* NaN sticks */
}

/* ---- geometry and forces ---- */

/* Segment forces from the current node arrays (the hot loop: restrict
 * locals, one sqrt and one division per segment). With damping, the rate of
 * stretch uses the node velocities (ends: their path velocity). */
FX_INLINE void seg_forces(lumped *L)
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
    double wmax = 2.0 * sqrt(L->k / L->m), hs = (L->t.p.wh > 0 ? L->t.p.wh : SAFETY) / wmax;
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

/* Symmetric 3x3 as 6 numbers: xx, yy, zz, xy, xz, yz. */
typedef struct sym3 { double xx, yy, zz, xy, xz, yz; } sym3;

FX_INLINE void sym_mv(const sym3 *A, const double v[3], double o[3])
{
    double x = A->xx * v[0] + A->xy * v[1] + A->xz * v[2];
    double y = A->xy * v[0] + A->yy * v[1] + A->yz * v[2];
    double z = A->xz * v[0] + A->yz * v[1] + A->zz * v[2];
    o[0] = x; o[1] = y; o[2] = z;
}

FX_INLINE int sym_inv(const sym3 *A, sym3 *R)
{
    double c0 = A->yy * A->zz - A->yz * A->yz, c1 = A->xz * A->yz - A->xy * A->zz, c2 = A->xy * A->yz - A->yy * A->xz;
    double det = A->xx * c0 + A->xy * c1 + A->xz * c2;
    if (!(fabs(det) > 0)) return -1;
    double id = 1.0 / det;
    R->xx = c0 * id; R->xy = c1 * id; R->xz = c2 * id;
    R->yy = (A->xx * A->zz - A->xz * A->xz) * id;
    R->yz = (A->xy * A->xz - A->xx * A->yz) * id;
    R->zz = (A->xx * A->yy - A->xy * A->xy) * id;
    return 0;
}

/* X = A B (A, B symmetric; X general, row-major) */
FX_INLINE void sym_mm(const sym3 *A, const sym3 *B, double X[9])
{
    /* row r of A times column c of B, written out (the same sums, in the same order, as the loop it replaces) */
    const double a0 = A->xx, a1 = A->xy, a2 = A->xz, a4 = A->yy, a5 = A->yz, a8 = A->zz;
    const double b0 = B->xx, b1 = B->xy, b2 = B->xz, b4 = B->yy, b5 = B->yz, b8 = B->zz;
    X[0] = a0 * b0 + a1 * b1 + a2 * b2; X[1] = a0 * b1 + a1 * b4 + a2 * b5; X[2] = a0 * b2 + a1 * b5 + a2 * b8;
    X[3] = a1 * b0 + a4 * b1 + a5 * b2; X[4] = a1 * b1 + a4 * b4 + a5 * b5; X[5] = a1 * b2 + a4 * b5 + a5 * b8;
    X[6] = a2 * b0 + a5 * b1 + a8 * b2; X[7] = a2 * b1 + a5 * b4 + a8 * b5; X[8] = a2 * b2 + a5 * b5 + a8 * b8;
}

/* S += w B X where B X is symmetric by construction (B D^-1 B) */
FX_INLINE void sym_add_bx(sym3 *S, double w, const sym3 *B, const double X[9])
{
    S->xx += w * (B->xx * X[0] + B->xy * X[3] + B->xz * X[6]);
    S->yy += w * (B->xy * X[1] + B->yy * X[4] + B->yz * X[7]);
    S->zz += w * (B->xz * X[2] + B->yz * X[5] + B->zz * X[8]);
    S->xy += w * (B->xx * X[1] + B->xy * X[4] + B->xz * X[7]);
    S->xz += w * (B->xx * X[2] + B->xy * X[5] + B->xz * X[8]);
    S->yz += w * (B->xy * X[2] + B->yy * X[5] + B->yz * X[8]);
}

static inline void node_v(const lumped *L, int i, double v[3])
{
    if (i < 1 || i >= L->n) fx_v3_set(v, 0, 0, 0); /* the ends: prescribed */
    else fx_v3_set(v, L->vx[i], L->vy[i], L->vz[i]);
}

/* The implicit rule as the coefficients of its block-tridiagonal step
 * (M + a Lap(Kd)) dv = h F + b Lap(Kr) v, x' = x + h (v + w dv): backward
 * Euler is a = b = h^2, w = 1. (The trapezoidal rule, a = h^2/4, b = h^2/2,
 * w = 1/2, keeps the axial waves but is not L-stable: with snapping segments
 * it blew up on the free-tether workload at h = 1..10 ms, see
 * docs/fidelity.md.) */
typedef struct rule { double h, a, b, w; } rule;

/* |p_{i+1} - p_i + h (v_{i+1} - v_i + w (dv_{i+1} - dv_i))|^2 > ls^2 (dv
 * NULL: the current velocities): is segment i taut at the step's end? */
static inline int taut_after(const lumped *L, int i, const rule *q, const double *dv)
{
    double d[3] = {L->px[i + 1] - L->px[i], L->py[i + 1] - L->py[i], L->pz[i + 1] - L->pz[i]}, v[3], h = q->h;
    for (int side = 0; side < 2; side++) {
        int j = i + side;
        node_v(L, j, v);
        if (dv && j >= 1 && j < L->n) fx_v3_axpy(v, q->w, dv + 3 * j);
        fx_v3_axpy(d, side ? h : -h, v);
    }
    return fx_v3_dot(d, d) > L->ls * L->ls;
}

/* Bilateral force of an active segment and its Jacobians Kr = df/dd (axial
 * k, geometric T+/l across: no negative stiffness) and Kd = Kr + (c/h) dd^T
 * (the damping folded in for backward Euler). Backward Euler with a one-sided
 * spring decided at the step's start injects energy each time a slack
 * segment ends the step stretched (it was treated explicitly), so the active
 * set is that of the step's end (implicit_step iterates on it). */
static inline void seg_linearize(lumped *L, int i, int active, double h, sym3 *Kr, sym3 *Kd)
{
    double d[3] = {L->px[i + 1] - L->px[i], L->py[i + 1] - L->py[i], L->pz[i + 1] - L->pz[i]};
    double l2 = fx_v3_dot(d, d);
    memset(Kr, 0, sizeof *Kr);
    memset(Kd, 0, sizeof *Kd);
    L->fx[i] = L->fy[i] = L->fz[i] = 0;
    if (!active || !(l2 > 0)) return;
    double l = sqrt(l2), il = 1.0 / l, T = L->k * (l - L->ls);
    if (L->c > 0)
        T += L->c * ((L->vx[i + 1] - L->vx[i]) * d[0] + (L->vy[i + 1] - L->vy[i]) * d[1] + (L->vz[i + 1] - L->vz[i]) * d[2]) * il;
    L->fx[i] = T * il * d[0]; L->fy[i] = T * il * d[1]; L->fz[i] = T * il * d[2];
    double kt = T > 0 ? T * il : 0.0, ka = (L->k - kt) * il * il, kc = L->c / h * il * il;
    Kr->xx = ka * d[0] * d[0] + kt; Kr->yy = ka * d[1] * d[1] + kt; Kr->zz = ka * d[2] * d[2] + kt;
    Kr->xy = ka * d[0] * d[1]; Kr->xz = ka * d[0] * d[2]; Kr->yz = ka * d[1] * d[2];
    *Kd = *Kr;
    Kd->xx += kc * d[0] * d[0]; Kd->yy += kc * d[1] * d[1]; Kd->zz += kc * d[2] * d[2];
    Kd->xy += kc * d[0] * d[1]; Kd->xz += kc * d[0] * d[2]; Kd->yz += kc * d[1] * d[2];
}

/* Solves (M + A Lap(K)) out = r over the interior nodes (ends prescribed;
 * r, out indexed by node, 3 per node, may alias): row i has D_i = m I +
 * A (K_{i-1} + K_i) and off-diagonals -A K. Block Thomas: D'_i = D_i -
 * A^2 K_{i-1} D'^-1_{i-1} K_{i-1} (symmetric), X_i = D'^-1_i K_i, d'_i =
 * D'^-1_i (r_i + A K_{i-1} d'_{i-1}); back: out_i = d'_i + A X_i out_{i+1}. */
static int thomas_solve(const lumped *L, double A, const sym3 *K, const double *r, double *X, double *out)
{
    int ni = L->n - 1;
    for (int i = 1; i <= ni; i++) {
        double a[3], ri[3] = {r[3 * i], r[3 * i + 1], r[3 * i + 2]};
        sym3 D = {L->m + A * (K[i - 1].xx + K[i].xx), L->m + A * (K[i - 1].yy + K[i].yy),
                  L->m + A * (K[i - 1].zz + K[i].zz), A * (K[i - 1].xy + K[i].xy),
                  A * (K[i - 1].xz + K[i].xz), A * (K[i - 1].yz + K[i].yz)}, Di;
        if (i > 1) {
            sym_add_bx(&D, -A * A, &K[i - 1], X + 9 * (i - 1));
            sym_mv(&K[i - 1], out + 3 * (i - 1), a);
            fx_v3_axpy(ri, A, a);
        }
        if (sym_inv(&D, &Di)) return FX_ENUMERIC;
        sym_mm(&Di, &K[i], X + 9 * i);
        sym_mv(&Di, ri, out + 3 * i);
    }
    for (int i = ni - 1; i >= 1; i--) {
        double u[3];
        fx_m3_mul(u, X + 9 * i, out + 3 * (i + 1));
        fx_v3_axpy(out + 3 * i, A, u);
    }
    return FX_OK;
}

/* (M + a Lap(Kd)) dv = h F + b Lap(Kr) v over the interior nodes (ends
 * prescribed): r_i = h (f_i - f_{i-1}) + b [Kr_i (v_{i+1} - v_i) -
 * Kr_{i-1} (v_i - v_{i-1})], then the block Thomas solve. */
static int block_thomas(const lumped *L, const rule *q, const sym3 *Kd, const sym3 *Kr, double *X, double *dv)
{
    for (int i = 1; i < L->n; i++) {
        double vm[3], vi[3], vp[3], a[3], b[3], *r = dv + 3 * i;
        node_v(L, i - 1, vm); node_v(L, i, vi); node_v(L, i + 1, vp);
        fx_v3_sub(a, vp, vi); sym_mv(&Kr[i], a, a);
        fx_v3_sub(b, vi, vm); sym_mv(&Kr[i - 1], b, b);
        r[0] = q->h * (L->fx[i] - L->fx[i - 1]) + q->b * (a[0] - b[0]);
        r[1] = q->h * (L->fy[i] - L->fy[i - 1]) + q->b * (a[1] - b[1]);
        r[2] = q->h * (L->fz[i] - L->fz[i - 1]) + q->b * (a[2] - b[2]);
    }
    return thomas_solve(L, q->a, Kd, dv, X, dv);
}

/* Impulse of the end segments on the chain over the step, from the same
 * equations (so the chain's momentum change is exactly ja + jb): segment 0
 * gives node 1 -(h f_0 + b Kr_0 v_1 + a Kd_0 dv_1), segment e = n-1 gives
 * node n-1 h f_e - b Kr_e v_e - a Kd_e dv_e. */
static void implicit_end_impulse(lumped *L, const rule *q, const sym3 *Kd, const sym3 *Kr, const double *dv)
{
    int n = L->n, e = n - 1;
    for (int side = 0; side < 2; side++) {
        int s = side ? e : 0, j = side ? n - 1 : 1;
        double v[3], w[3] = {0, 0, 0}, a[3], b[3], f[3] = {L->fx[s], L->fy[s], L->fz[s]};
        node_v(L, j, v);
        if (n > 1) fx_v3_copy(w, dv + 3 * j);
        sym_mv(&Kr[s], v, a);
        sym_mv(&Kd[s], w, b);
        double *J = side ? L->jb : L->ja, sg = side ? 1.0 : -1.0;
        for (int k = 0; k < 3; k++) J[k] = sg * q->h * f[k] - (q->b * a[k] + q->a * b[k]);
    }
}

/* One linearized backward-Euler step, the ends at the bodies' attachment
 * points now (the step ends there; interior nodes still at the old time);
 * the active set is iterated until it matches the segments' lengths at the
 * step's end. The end impulses follow from the same equations; what the
 * solve's rounding leaves between them and the nodes' momentum change is
 * split between the two, so the bookkeeping is exact. */
static int implicit_step(lumped *L, double h)
{
    enum { MAX_ITER = 8 };
    fx_tether *t = &L->t;
    int n = L->n, changed = 1;
    rule q = {h, h * h, h * h, 1.0};
    sym3 *Kr = (sym3 *)L->work, *Kd = Kr + n;
    double *X = L->work + 12 * (size_t)n, *dv = L->work + 27 * (size_t)n, pa[3], pb[3], va[3], vb[3], dp[3] = {0, 0, 0};
    end_state(t->a, t->pa_g, 0.0, pa, va);
    end_state(t->b, t->pb_g, 0.0, pb, vb);
    set_end(L, 0, pa, va);
    set_end(L, n, pb, vb);
    for (int i = 0; i < n; i++) L->act[i] = (unsigned char)taut_after(L, i, &q, NULL);
    for (int it = 0; it < MAX_ITER && changed; it++) {
        for (int i = 0; i < n; i++) seg_linearize(L, i, L->act[i], h, &Kr[i], &Kd[i]);
        if (block_thomas(L, &q, Kd, Kr, X, dv)) return FX_ENUMERIC;
        changed = 0;
        for (int i = 0; i < n; i++) {
            unsigned char a = (unsigned char)taut_after(L, i, &q, dv);
            changed |= a != L->act[i];
            L->act[i] = a;
        }
    }
    implicit_end_impulse(L, &q, Kd, Kr, dv);
    for (int i = 1; i < n; i++) {
        L->px[i] += h * (L->vx[i] + q.w * dv[3 * i]);
        L->py[i] += h * (L->vy[i] + q.w * dv[3 * i + 1]);
        L->pz[i] += h * (L->vz[i] + q.w * dv[3 * i + 2]);
        L->vx[i] += dv[3 * i]; L->vy[i] += dv[3 * i + 1]; L->vz[i] += dv[3 * i + 2];
        fx_v3_axpy(dp, L->m, dv + 3 * i);
    }
    note_fixup(L, dp);
    for (int k = 0; k < 3; k++) { /* rounding residual, half to each end */
        double r = 0.5 * (dp[k] - L->ja[k] - L->jb[k]);
        L->ja[k] += r;
        L->jb[k] += r;
    }
    return FX_OK;
}

/* ---- generalized-alpha: Newton on the block-tridiagonal solve ---- */

/* Chung & Hulbert (1993), J. Appl. Mech. 60:371, eqs. 25 and 17: the
 * spectral radius at w h -> inf is rho_inf; am, af from it, then gamma =
 * 1/2 - am + af (second order) and beta = (1 - am + af)^2 / 4 (the best
 * high-frequency dissipation for that rho_inf, unconditionally stable). The
 * damping of a mode at w h << 1 is O((w h)^3): at h = 5 ms the tether-body
 * mode (6 rad/s) and the string modes keep their amplitude over minutes
 * while the axial chain modes above 1/h are cut by rho_inf per step.
 * GA_RHO_INF: measured on the free-tether workload (docs/fidelity.md). */
#define GA_RHO_INF 0.6
#define GA_MAX_NEWTON 3 /* Newton iterations per step at most: 1 or 2 let the N = 200 free tether blow up; 3 used 1.003 on average */
#define GA_MAX_ACTIVE 8 /* active-set passes per Newton iteration at most (as implicit_step) */

typedef struct galpha { double h, am, af, beta, gamma, ck; } galpha;

static galpha galpha_for(double h, double rho)
{
    /* am = 0 (HHT-alpha, Hilber, Hughes & Taylor 1977, in Chung-Hulbert's
     * form: af = (1 - rho)/(1 + rho)): with am != 0 (Chung-Hulbert's optimum
     * am = (2 rho - 1)/(rho + 1)) the end impulse keeps a tail decaying by
     * -am/(1-am) per step after a segment goes slack, never exactly zero,
     * where docs/model.md §1 eq. 6 wants T = 0 */
    galpha g = {.h = h, .am = 0.0, .af = (1 - rho) / (1 + rho)};
    g.gamma = 0.5 - g.am + g.af;
    g.beta = 0.25 * (1 - g.am + g.af) * (1 - g.am + g.af);
    g.ck = (1 - g.af) * g.beta * h * h / (1 - g.am); /* the Newton system in y: M + ck Lap(K) */
    return g;
}

/* The generalized-alpha step's passes over the chain are fused: the
 * prediction with the active set of the predicted y (ga_predict); each
 * segment's linearization, the residual and the forward sweep of the block
 * Thomas solve (ga_pass, one node at a time, the tangents kept in locals);
 * the back substitution with the active set after the solve; the final rates,
 * sums, x' and active set (ga_finish). Every value is computed by the same
 * operations in the same order as by the separate loops they replaced (the
 * implicit step's seg_linearize and thomas_solve still show them), so the
 * results are the same to the bit (docs/performance.md, the lumped tether). */

FX_INLINE int taut_d(double dx, double dy, double dz, double ls2) { return dx * dx + dy * dy + dz * dz > ls2; }

/* Save x, v; y~ = af x + (1-af) x~ with x~ = x + h v + h^2 (1/2 - beta) a,
 * the Newmark part known at the step's start (then x' - x~ = (y - y~)/(1-af)
 * and a' = (y - y~) / ((1-af) beta h^2)); the iterate y starts at a' = a.
 * The ends must be at y already: the active set of the predicted y too. */
FX_INLINE void ga_predict(lumped *L, const galpha *g, double *restrict yt, double *restrict xo, double *restrict vo)
{
    const int n = L->n;
    const double h = g->h, c = h * h * (0.5 - g->beta), b = (1 - g->af) * g->beta * h * h, w = 1 - g->af;
    const double ls2 = L->ls * L->ls;
    double *restrict px = L->px, *restrict py = L->py, *restrict pz = L->pz;
    const double *restrict vx = L->vx, *restrict vy = L->vy, *restrict vz = L->vz;
    const double *restrict ax = L->ax, *restrict ay = L->ay, *restrict az = L->az;
    unsigned char *restrict act = L->act;
    for (int i = 1; i < n; i++) {
        double *restrict y = yt + 3 * i;
        xo[3 * i] = px[i]; xo[3 * i + 1] = py[i]; xo[3 * i + 2] = pz[i];
        vo[3 * i] = vx[i]; vo[3 * i + 1] = vy[i]; vo[3 * i + 2] = vz[i];
        y[0] = px[i] + w * (h * vx[i] + c * ax[i]);
        y[1] = py[i] + w * (h * vy[i] + c * ay[i]);
        y[2] = pz[i] + w * (h * vz[i] + c * az[i]);
        px[i] = y[0] + b * ax[i];
        py[i] = y[1] + b * ay[i];
        pz[i] = y[2] + b * az[i];
        act[i - 1] = (unsigned char)taut_d(px[i] - px[i - 1], py[i] - py[i - 1], pz[i] - pz[i - 1], ls2);
    }
    act[n - 1] = (unsigned char)taut_d(px[n] - px[n - 1], py[n] - py[n - 1], pz[n] - pz[n - 1], ls2);
}

/* a' of the iterate y into an (NULL: not kept); node velocities: v' if
 * final, else v_alpha = (1-af) v' + af v (the damping's). */
static void ga_rates(lumped *L, const galpha *g, const double *yt, const double *vo, double *an, int final)
{
    double ib = 1.0 / ((1 - g->af) * g->beta * g->h * g->h), w0 = g->h * (1 - g->gamma), w1 = g->h * g->gamma;
    double wv = final ? 1.0 : 1 - g->af;
    double *p[3] = {L->px, L->py, L->pz}, *v[3] = {L->vx, L->vy, L->vz}, *a[3] = {L->ax, L->ay, L->az};
    for (int i = 1; i < L->n; i++)
        for (int k = 0; k < 3; k++) {
            double a1 = (p[k][i] - yt[3 * i + k]) * ib;
            v[k][i] = vo[3 * i + k] + wv * (w0 * a[k][i] + w1 * a1);
            if (an) an[3 * i + k] = a1;
        }
}

static inline int seg_taut(const lumped *L, int i)
{
    double dx = L->px[i + 1] - L->px[i], dy = L->py[i + 1] - L->py[i], dz = L->pz[i + 1] - L->pz[i];
    return dx * dx + dy * dy + dz * dz > L->ls * L->ls;
}

/* Segment i for the Newton system: its bilateral force into f (zero if
 * inactive) and the tangent K, seg_linearize's Kd (with h = hd), the same
 * operations. Without damping (c = +0) Kd is Kr plus zeros: kc = +0, so each
 * kc term is a zero with the sign of the matching ka term when ka >= +0, and
 * x + z = x for such a zero z (the diagonal's kt >= +0 keeps it from -0);
 * then Kr is K, bit for bit, and the kc terms are skipped (nokc: c is +0). */
FX_INLINE void ga_lin(const double *restrict px, const double *restrict py, const double *restrict pz,
                          const double *restrict vx, const double *restrict vy, const double *restrict vz, double k,
                          double c, double ls, double hd, int nokc, int i, int active, sym3 *K, double f[3])
{
    double d0 = px[i + 1] - px[i], d1 = py[i + 1] - py[i], d2 = pz[i + 1] - pz[i];
    double l2 = d0 * d0 + d1 * d1 + d2 * d2;
    *K = (sym3){0, 0, 0, 0, 0, 0};
    f[0] = f[1] = f[2] = 0;
    if (!active || !(l2 > 0)) return;
    double l = sqrt(l2), il = 1.0 / l, T = k * (l - ls);
    if (c > 0) T += c * ((vx[i + 1] - vx[i]) * d0 + (vy[i + 1] - vy[i]) * d1 + (vz[i + 1] - vz[i]) * d2) * il;
    f[0] = T * il * d0; f[1] = T * il * d1; f[2] = T * il * d2;
    double kt = T > 0 ? T * il : 0.0, ka = (k - kt) * il * il;
    K->xx = ka * d0 * d0 + kt; K->yy = ka * d1 * d1 + kt; K->zz = ka * d2 * d2 + kt;
    K->xy = ka * d0 * d1; K->xz = ka * d0 * d2; K->yz = ka * d1 * d2;
    if (!nokc || signbit(ka)) {
        double kc = c / hd * il * il;
        K->xx += kc * d0 * d0; K->yy += kc * d1 * d1; K->zz += kc * d2 * d2;
        K->xy += kc * d0 * d1; K->xz += kc * d0 * d2; K->yz += kc * d1 * d2;
    }
}

/* One active-set pass of a Newton iteration from the base y: linearize the
 * segments (act), r = ck times the residual of M a'_(1-am) = F(y) (r_i = ck
 * (f_i - f_{i-1}) - m (y_i - y~_i) - ck am m a_i), solve (M + ck Lap K) dx =
 * r by the block Thomas algorithm of thomas_solve, then the active set of y
 * + dx (ends fixed). Returns 1 if that set differs from act (act updated), 0
 * if not, -1 on a singular pivot. */
FX_INLINE int ga_pass(lumped *L, const galpha *g, double hd, const double *restrict yt, double *restrict X,
                   double *restrict dx)
{
    const int n = L->n;
    const double k = L->k, c = L->c, ls = L->ls, m = L->m, A = g->ck, AA = -A * A, wa = g->ck * g->am * L->m;
    const double ls2 = ls * ls;
    const int nokc = c == 0 && !signbit(c);
    const double *restrict px = L->px, *restrict py = L->py, *restrict pz = L->pz;
    const double *restrict vx = L->vx, *restrict vy = L->vy, *restrict vz = L->vz;
    const double *restrict ax = L->ax, *restrict ay = L->ay, *restrict az = L->az;
    unsigned char *restrict act = L->act;
    /* the tangents and forces of segments i - 1, i and i + 1: segment i + 1 is
     * linearized while node i is eliminated (its square root and division
     * overlap the elimination's chain of dependent operations); the forces are
     * not stored (ga_finish computes the forces at the final y) */
    sym3 Kp, Kc, Kn = {0, 0, 0, 0, 0, 0};
    double fp[3], fc[3], fn[3] = {0, 0, 0}, Xp[9], op[3] = {0, 0, 0};
    ga_lin(px, py, pz, vx, vy, vz, k, c, ls, hd, nokc, 0, act[0], &Kp, fp);
    if (n > 1) ga_lin(px, py, pz, vx, vy, vz, k, c, ls, hd, nokc, 1, act[1], &Kc, fc);
    /* forward: D'_i = D_i - A^2 K_{i-1} D'^-1_{i-1} K_{i-1}, X_i = D'^-1_i K_i,
     * d'_i = D'^-1_i (r_i + A K_{i-1} d'_{i-1}) into dx */
    for (int i = 1; i < n; i++) {
        if (i + 1 < n) ga_lin(px, py, pz, vx, vy, vz, k, c, ls, hd, nokc, i + 1, act[i + 1], &Kn, fn);
        double ri[3] = {A * (fc[0] - fp[0]) - m * (px[i] - yt[3 * i]) - wa * ax[i],
                        A * (fc[1] - fp[1]) - m * (py[i] - yt[3 * i + 1]) - wa * ay[i],
                        A * (fc[2] - fp[2]) - m * (pz[i] - yt[3 * i + 2]) - wa * az[i]};
        sym3 D = {m + A * (Kp.xx + Kc.xx), m + A * (Kp.yy + Kc.yy), m + A * (Kp.zz + Kc.zz),
                  A * (Kp.xy + Kc.xy), A * (Kp.xz + Kc.xz), A * (Kp.yz + Kc.yz)}, Di;
        if (i > 1) {
            double a[3];
            sym_add_bx(&D, AA, &Kp, Xp);
            sym_mv(&Kp, op, a);
            fx_v3_axpy(ri, A, a);
        }
        if (sym_inv(&D, &Di)) return -1;
        sym_mm(&Di, &Kc, Xp);
        sym_mv(&Di, ri, op);
        memcpy(X + 9 * i, Xp, sizeof Xp);
        fx_v3_copy(dx + 3 * i, op);
        Kp = Kc;
        Kc = Kn;
        fx_v3_copy(fp, fc);
        fx_v3_copy(fc, fn);
    }
    /* back: dx_i = d'_i + A X_i dx_{i+1}; segment i's state as soon as dx_i is final */
    int changed = 0;
#define GA_ACT(i, ex, ey, ez)                                                                             \
    do {                                                                                                  \
        unsigned char a_ = (unsigned char)taut_d(ex, ey, ez, ls2);                                        \
        changed |= a_ != act[i];                                                                          \
        act[i] = a_;                                                                                      \
    } while (0)
    if (n == 1) {
        GA_ACT(0, px[1] - px[0], py[1] - py[0], pz[1] - pz[0]);
        return changed;
    }
    double o1[3] = {dx[3 * (n - 1)], dx[3 * (n - 1) + 1], dx[3 * (n - 1) + 2]}; /* dx_{i+1}, carried in locals */
    GA_ACT(n - 1, px[n] - px[n - 1] - o1[0], py[n] - py[n - 1] - o1[1], pz[n] - pz[n - 1] - o1[2]);
    for (int i = n - 2; i >= 1; i--) {
        double u[3], *o = dx + 3 * i;
        fx_m3_mul(u, X + 9 * i, o1);
        fx_v3_axpy(o, A, u);
        GA_ACT(i, px[i + 1] - px[i] + o1[0] - o[0], py[i + 1] - py[i] + o1[1] - o[1], pz[i + 1] - pz[i] + o1[2] - o[2]);
        fx_v3_copy(o1, o);
    }
    GA_ACT(0, px[1] - px[0] + o1[0], py[1] - py[0] + o1[1], pz[1] - pz[0] + o1[2]);
#undef GA_ACT
    return changed;
}

/* One Newton iteration from the base y: linearize (bilateral k (l - ls) for
 * the active segments, tangent K), solve (M + ck Lap K) dx = r, and iterate
 * the active set on that linear model until it is the set of segments the
 * solution leaves taut (as implicit_step does): deciding it from the base
 * alone let segments that snap taut inside the step end it deeply stretched
 * (80 J injected in the first 5 ms step of the free tether, N = 50, at 4
 * iterations), and a global line search on the (convex) incremental
 * potential stalled when many segments toggle at once. Then y += dx.
 * act_ok: L->act already holds the base's set (ga_predict's).
 * Returns 1 if the base's active set had to change (iterate again). */
FX_INLINE int ga_newton(lumped *L, const galpha *g, double *X, double *dx, const double *yt, int act_ok)
{
    int n = L->n, changed = 1, moved = 0;
    double hd = g->beta * g->h / g->gamma; /* dv'/dy = gamma / (beta h): damping's tangent */
    if (!act_ok)
        for (int i = 0; i < n; i++) L->act[i] = (unsigned char)seg_taut(L, i);
    for (int j = 0; j < GA_MAX_ACTIVE && changed; j++) {
        if ((changed = ga_pass(L, g, hd, yt, X, dx)) < 0) return -1;
        moved |= changed;
    }
    double *restrict px = L->px, *restrict py = L->py, *restrict pz = L->pz;
    const double *restrict d = dx;
    for (int i = 1; i < n; i++) {
        px[i] += d[3 * i]; py[i] += d[3 * i + 1]; pz[i] += d[3 * i + 2];
    }
    return moved;
}

/* The end segments' shares of the step's impulse. The chain's forces from
 * the ends at y (exact; f) are filtered as sum m a is (A' = (G - am A) /
 * (1 - am)); what the Newton residual leaves of sum m a' (S) beyond Aa' +
 * Ab' is split between the two, so ja + jb = h ((1-gamma) S + gamma S') is
 * the nodes' momentum change. */
static void ga_end_impulse(lumped *L, const galpha *g, const double S[3])
{
    int e = L->n - 1;
    double fa[3] = {L->fx[0], L->fy[0], L->fz[0]}, fb[3] = {L->fx[e], L->fy[e], L->fz[e]};
    for (int k = 0; k < 3; k++) {
        double A1 = (-fa[k] - g->am * L->Aa[k]) / (1 - g->am), B1 = (fb[k] - g->am * L->Ab[k]) / (1 - g->am);
        double r = 0.5 * (S[k] - A1 - B1);
        A1 += r;
        B1 += r;
        L->ja[k] = g->h * ((1 - g->gamma) * L->Aa[k] + g->gamma * A1);
        L->jb[k] = g->h * ((1 - g->gamma) * L->Ab[k] + g->gamma * B1);
        L->Aa[k] = A1;
        L->Ab[k] = B1;
    }
}

/* After the primed state is set: consistent start accelerations a = F / m
 * and the ends' shares of sum m a. */
static void ga_init(lumped *L)
{
    int n = L->n, e = n - 1;
    seg_forces(L);
    for (int i = 1; i < n; i++) {
        L->ax[i] = (L->fx[i] - L->fx[i - 1]) / L->m;
        L->ay[i] = (L->fy[i] - L->fy[i - 1]) / L->m;
        L->az[i] = (L->fz[i] - L->fz[i - 1]) / L->m;
    }
    fx_v3_set(L->Aa, -L->fx[0], -L->fy[0], -L->fz[0]);
    fx_v3_set(L->Ab, L->fx[e], L->fy[e], L->fz[e]);
}

/* After the iterations: the exact forces at y (end impulses), then x' =
 * x~ + beta h^2 a' (= (y - af x) / (1-af)), a', v', the active set of x';
 * rounding of ja + jb against the nodes' momentum change split between the
 * ends. e1: the ends at the step's end. */
FX_INLINE void ga_finish(lumped *L, const galpha *g, const double *restrict yt, const double *restrict xo,
                      const double *restrict vo, const double e1[2][3])
{
    const int n = L->n;
    double S[3] = {0, 0, 0}, dp[3] = {0, 0, 0};
    const double c = 1.0 / (1 - g->af), af = g->af, m = L->m, ls2 = L->ls * L->ls;
    const double ib = 1.0 / ((1 - g->af) * g->beta * g->h * g->h), w0 = g->h * (1 - g->gamma), w1 = g->h * g->gamma;
    if (L->c > 0) ga_rates(L, g, yt, vo, NULL, 0);
    seg_forces(L);
    double *restrict px = L->px, *restrict py = L->py, *restrict pz = L->pz;
    double *restrict vx = L->vx, *restrict vy = L->vy, *restrict vz = L->vz;
    double *restrict ax = L->ax, *restrict ay = L->ay, *restrict az = L->az;
    unsigned char *restrict act = L->act;
    px[0] = e1[0][0]; py[0] = e1[0][1]; pz[0] = e1[0][2];
    for (int i = 1; i < n; i++) {
        const int j = 3 * i;
        /* a' and v' (ga_rates' final: v' = v_n + (w0 a + w1 a'), its factor 1.0 dropped) */
        double a1x = (px[i] - yt[j]) * ib, a1y = (py[i] - yt[j + 1]) * ib, a1z = (pz[i] - yt[j + 2]) * ib;
        vx[i] = vo[j] + (w0 * ax[i] + w1 * a1x);
        vy[i] = vo[j + 1] + (w0 * ay[i] + w1 * a1y);
        vz[i] = vo[j + 2] + (w0 * az[i] + w1 * a1z);
        S[0] += m * a1x; S[1] += m * a1y; S[2] += m * a1z;
        dp[0] += m * (vx[i] - vo[j]); dp[1] += m * (vy[i] - vo[j + 1]); dp[2] += m * (vz[i] - vo[j + 2]);
        ax[i] = a1x; ay[i] = a1y; az[i] = a1z;
        px[i] = c * (px[i] - af * xo[j]);
        py[i] = c * (py[i] - af * xo[j + 1]);
        pz[i] = c * (pz[i] - af * xo[j + 2]);
        act[i - 1] = (unsigned char)taut_d(px[i] - px[i - 1], py[i] - py[i - 1], pz[i] - pz[i - 1], ls2);
    }
    px[n] = e1[1][0]; py[n] = e1[1][1]; pz[n] = e1[1][2];
    act[n - 1] = (unsigned char)taut_d(px[n] - px[n - 1], py[n] - py[n - 1], pz[n] - pz[n - 1], ls2);
    ga_end_impulse(L, g, S);
    note_fixup(L, dp);
    for (int k = 0; k < 3; k++) {
        double r = 0.5 * (dp[k] - L->ja[k] - L->jb[k]);
        L->ja[k] += r;
        L->jb[k] += r;
    }
}

/* One generalized-alpha step over the window [t - h/2, t + h/2] centred on
 * the bodies' time t, as the explicit window (its mean end force is the
 * force at the bodies' positions: J / h = G(t_n + h/2) for any rho_inf,
 * since A lags G by (af - am) h and J leads A by gamma h). The unknown is
 * y = x_alpha, the ends there too; Newton with a line search on the
 * geometric nonlinearity and the tension-only active set. */
FX_INLINE int ga_step_body(lumped *L, double h)
{
    fx_tether *t = &L->t;
    int n = L->n, it = 0, changed = 1;
    galpha g = galpha_for(h, GA_RHO_INF);
    size_t nn = (size_t)n + 1;
    double *X = L->work + 12 * (size_t)n, *dx = L->work + 27 * (size_t)n, *yt = dx + 3 * nn, *vo = yt + 3 * nn,
           *xo = vo + 3 * nn, e1[2][3], va[3], vb[3], ya[3], yb[3];
    double a0[3] = {L->px[0], L->py[0], L->pz[0]}, b0[3] = {L->px[n], L->py[n], L->pz[n]};
    end_state(t->a, t->pa_g, 0.5 * h, e1[0], va);
    end_state(t->b, t->pb_g, 0.5 * h, e1[1], vb);
    for (int k = 0; k < 3; k++) { /* the ends' path velocity over the window (damping only), and at alpha */
        va[k] = (e1[0][k] - a0[k]) / h;
        vb[k] = (e1[1][k] - b0[k]) / h;
        ya[k] = g.af * a0[k] + (1 - g.af) * e1[0][k];
        yb[k] = g.af * b0[k] + (1 - g.af) * e1[1][k];
    }
    set_end(L, 0, ya, va);
    set_end(L, n, yb, vb);
    ga_predict(L, &g, yt, xo, vo);
    while (it < GA_MAX_NEWTON && changed) {
        if (L->c > 0) ga_rates(L, &g, yt, vo, NULL, 0);
        if ((changed = ga_newton(L, &g, X, dx, yt, it == 0)) < 0) return FX_ENUMERIC;
        it++;
    }
    L->newton += it;
    ga_finish(L, &g, yt, xo, vo, (const double(*)[3])e1);
    return FX_OK;
}

static int ga_step_sse2(lumped *L, double h) { return ga_step_body(L, h); }
#ifdef GA_AVX
__attribute__((target("avx"))) static int ga_step_avx(lumped *L, double h) { return ga_step_body(L, h); }
#endif

static int ga_step(lumped *L, double h)
{
#ifdef GA_AVX
    if (L->avx) return ga_step_avx(L, h);
#endif
    return ga_step_sse2(L, h);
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
    if (L->scheme != FX_LUMPED_EXPLICIT)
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
 * EXPLICIT_MAX_SUB sub-steps of the world step h, generalized-alpha beyond. */
static int pick_scheme(const lumped *L, double h)
{
    /* generalized-alpha beyond the explicit limit: as fast as backward Euler
     * but without its 3-4 % tension loss (bench/tether, docs/fidelity.md) */
    return substeps_for(L, h) <= EXPLICIT_MAX_SUB ? FX_LUMPED_EXPLICIT : FX_LUMPED_GENALPHA;
}

/* Before the first step: the chain starts where the scheme wants it, half a
 * step (explicit window) or a step (implicit) back along its velocities. */
static void prime(lumped *L, double h)
{
    int win = L->scheme != FX_LUMPED_IMPLICIT; /* a window centred on the bodies' time */
    double b = win ? 0.5 * h : h;
    int i0 = win ? 0 : 1, i1 = win ? L->n : L->n - 1;
    for (int i = i0; i <= i1; i++) {
        L->px[i] -= b * L->vx[i]; L->py[i] -= b * L->vy[i]; L->pz[i] -= b * L->vz[i];
    }
    if (L->scheme == FX_LUMPED_GENALPHA) ga_init(L);
}

static int integrate(lumped *L, fx_world *w, double h)
{
    if (L->scheme == FX_LUMPED_AUTO) L->scheme = pick_scheme(L, h);
    if (!L->primed) prime(L, h);
    if (L->scheme == FX_LUMPED_EXPLICIT) explicit_window(L, h);
    else if (L->scheme == FX_LUMPED_GENALPHA ? ga_step(L, h) : implicit_step(L, h))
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

/* After ODE's step: the next window, centred on the bodies' new time (w->t). */
static int lumped_advance(fx_elem *e, fx_world *w, double h)
{
    return integrate((lumped *)e, w, h);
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
    L->px = calloc(12 * nn, sizeof *L->px);
    L->work = calloc(27 * (size_t)n + 12 * nn + 9, sizeof *L->work);
    L->act = calloc((size_t)n, 1);
    if (!L->px || !L->work || !L->act) {
        free(L->px); free(L->work); free(L->act); free(L);
        fx_errf(err, FX_ENOMEM, "out of memory for %d tether segments", n);
        return NULL;
    }
    L->py = L->px + nn; L->pz = L->py + nn;
    L->vx = L->pz + nn; L->vy = L->vx + nn; L->vz = L->vy + nn;
    L->fx = L->vz + nn; L->fy = L->fx + nn; L->fz = L->fy + nn;
    L->ax = L->fz + nn; L->ay = L->ax + nn; L->az = L->ay + nn;
    fx_tether_init(&L->t, &lumped_ops, p, a, pa_g, b, pb_g);
    L->n = n;
    L->m = p->density * p->l0 / n;
    L->k = n * p->ct;
    L->c = n * p->dt;
    L->ls = p->l0 / n;
    L->scheme = p->scheme >= FX_LUMPED_EXPLICIT && p->scheme <= FX_LUMPED_GENALPHA ? p->scheme : FX_LUMPED_AUTO;
#ifdef GA_AVX
    L->avx = __builtin_cpu_supports("avx");
#endif
    place_nodes(L);
    return &L->t.base;
}

/* ---- accessors ---- */

int fx_lumped_nnodes(const fx_elem *e) { return ((const lumped *)e)->n + 1; }
int fx_lumped_scheme(const fx_elem *e) { return ((const lumped *)e)->scheme; }
double fx_lumped_fixup_max(const fx_elem *e) { return ((const lumped *)e)->fixup_max; }

int fx_lumped_set_avx(fx_elem *e, int on)
{
    lumped *L = (lumped *)e;
#ifdef GA_AVX
    L->avx = on && __builtin_cpu_supports("avx");
#else
    (void)on;
    L->avx = 0;
#endif
    return L->avx;
}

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
