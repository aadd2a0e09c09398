/* flex/modal.c — cantilever panels clamped to a host ODE body (docs/model.md §2).
 *
 * Design note. The host's ODE body carries the bus plus the undeformed panels
 * (a rigid composite, origin at its centre of mass). What the panels add is
 * elastic: a mass element at s = rho + tau xi + n w(xi) (host axes, from the
 * host CoM) with w = sum_j f_j q_j. A lagged coupling (host acceleration from
 * the previous step) goes unstable when the modal effective mass is a large
 * part of the host's, so each step solves the coupled equations exactly:
 * unknowns the host's A (linear acceleration, host axes), alpha (angular) and
 * every q''; the virtual-power equations sum_e m_e J_e^T (J_e u + beta_e) = Q
 * with J_e = [I, -[s]x, n f^T] reduce to closed forms in the modal integrals
 * L = mu int f, S = mu int xi f, M = mu int f^2. The mode block is diagonal
 * (modes are mass-orthogonal), so a Schur complement leaves a 6x6 solve.
 * The external force and torque are read from the host's ODE accumulators,
 * hence this element runs in pass 1, after every force producer.
 *
 * The host is then given the torque that makes ODE's rigid Euler step produce
 * alpha, and the force that makes its momentum change equal to the thrust
 * impulse minus the change of the panels' elastic momentum from the current
 * state to the predicted next one. Using the actual (not predicted) current
 * elastic momentum each step keeps total linear momentum exact up to the last
 * step's prediction error (O(h^2 |w|^2), far below 1e-9) instead of letting
 * O(h) errors accumulate. The modes advance by symplectic Euler like ODE. */
#include <stdlib.h>
#include <string.h>

#include "flex.h"

typedef struct panel {
    fx_panel_params p;
    fx_beam_modes bm;
    double m;               /* kg */
    double L[FX_MAX_MODES]; /* kg m,   mu int f */
    double S[FX_MAX_MODES]; /* kg m^2, mu int xi f */
    double M[FX_MAX_MODES]; /* kg,     mu int f^2 (modal mass) */
    double invM[FX_MAX_MODES]; /* 1/kg, 1 / M */
    double K[FX_MAX_MODES]; /* N/m,    omega^2 M */
    double C[FX_MAX_MODES]; /* N s/m,  2 zeta omega M */
    /* the same divided by M, as the step uses them: K/M, C/M (1/s^2, 1/s), L/M (m), S/M (m^2) */
    double kM[FX_MAX_MODES], cM[FX_MAX_MODES], Lm[FX_MAX_MODES], Sm[FX_MAX_MODES];
    double q[FX_MAX_MODES], qd[FX_MAX_MODES], qdd[FX_MAX_MODES];
    double wdir[3];         /* width direction span x bend (tau x n); a mode's coupling column is [n L; nr L + wdir S] */
    /* refreshed with the host's mass (refresh_host_mass), constant while attached: */
    double rho[3];          /* m, root from the host CoM (host axes) */
    double nr[3];           /* rho x n */
    double rho_n, tau_n;    /* rho . n, tau . n */
    int attached;
    double t_break;
    fx_body *free_body;
} panel;

typedef struct fx_modal {
    fx_elem base;
    fx_body *host;
    double bus_mass, bus_I[9], bus_com_g[3];
    double I_rigid[9];      /* composite inertia the ODE body carries, host axes */
    double mass;            /* kg, composite mass the ODE body carries */
    double KinvT[36];       /* inverse Schur complement of the undeformed system, transposed:
                               KinvT[6 c + a] = Kinv[a][c] (host_solve) */
    double x_prev[6];       /* last step's (A, alpha): lags the O(q) mass terms */
    int np;
    int n_attached;         /* panels still clamped (refresh_host_mass) */
    int general_only;       /* 1: no rigid path (fx_modal_set_rigid_path) */
    int fast;               /* run the fast copy of the step (below; fx_modal_set_fast) */
    panel pn[FX_MAX_PANELS];
} fx_modal;

/* The step (modal_apply, modal_advance) is compiled twice from one body:
 * the baseline copy, and on x86-64 a fast copy for AVX with three modes a
 * panel (the papers' and every shipped scene's count) as a constant. The
 * VEX encoding's three-operand arithmetic saves the register copies of
 * SSE2's two-operand code, and the constant count unrolls the mode loops;
 * the operations and their order are the baseline's (AVX has no FMA, and
 * -std=c11 does not contract), and so are the results, bit for bit
 * (tests/tow/test_modal.c, two_copies). The element runs the fast copy when
 * the CPU has AVX and every panel has three modes (modal_fast_ok).
 * FX_INLINE puts the helpers with mode loops into each copy; nm is the mode
 * count of every panel in the copy (0: each panel's own). host_solve is
 * left to the compiler, and the momentum force is a function of its own in
 * each copy (momentum_force, momentum_force_fast: AVX as well): forced into
 * the fast copy's apply with quat_rotate and host_solve, it had 130 fewer
 * instructions a step but ran slower (bench/tow, 1.62x against 1.56x the
 * floor all in, alternating). Each copy has its own ops table (modal_ops,
 * modal_ops_fast), so the world calls it without a dispatch. */
#define FX_INLINE static inline __attribute__((always_inline))
#if defined(__x86_64__) && defined(__GNUC__)
#define MODAL_AVX 1
#endif
#define FAST_MODES 3

/* The mode count the loops of a copy use. */
FX_INLINE int nmodes(const panel *p, int nm) { return nm ? nm : p->p.modes; }

/* Deformation sums of a panel: W = sum L q, X = sum S q, Q2 = sum M q^2 and rates. */
typedef struct sums { double W, X, Q2, Wd, Xd, P2; } sums;

FX_INLINE sums panel_sums(const panel *p, const double *q, const double *qd, int nm)
{
    sums s = {0, 0, 0, 0, 0, 0};
    for (int j = 0; j < nmodes(p, nm); j++) {
        s.W += p->L[j] * q[j];
        s.X += p->S[j] * q[j];
        s.Q2 += p->M[j] * q[j] * q[j];
        s.Wd += p->L[j] * qd[j];
        s.Xd += p->S[j] * qd[j];
        s.P2 += p->M[j] * q[j] * qd[j];
    }
    return s;
}

/* o += s * (|a|^2 I - a a^T) */
static void add_point_inertia(double o[9], double s, const double a[3])
{
    double a2 = fx_v3_dot(a, a);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) o[3 * r + c] += s * ((r == c ? a2 : 0) - a[r] * a[c]);
}

/* Rigid composite (bus + attached, undeformed panels): mass, CoM, inertia. */
static double composite(const fx_modal *md, double com_g[3], double I[9])
{
    double m = md->bus_mass, mc[3];
    fx_v3_scale(mc, md->bus_com_g, md->bus_mass);
    for (int i = 0; i < md->np; i++) {
        const panel *p = &md->pn[i];
        if (!p->attached) continue;
        double c[3];
        fx_v3_copy(c, p->p.root_g);
        fx_v3_axpy(c, 0.5 * p->p.length, p->p.span_b);
        fx_v3_axpy(mc, p->m, c);
        m += p->m;
    }
    fx_v3_scale(com_g, mc, 1.0 / m);
    memcpy(I, md->bus_I, sizeof md->bus_I);
    double d[3];
    fx_v3_sub(d, md->bus_com_g, com_g);
    add_point_inertia(I, md->bus_mass, d);
    for (int i = 0; i < md->np; i++) {
        const panel *p = &md->pn[i];
        if (!p->attached) continue;
        double l = p->p.length, c[3];
        /* a line mass: m l^2/12 about axes normal to the span, at its centre */
        add_point_inertia(I, p->m * l * l / 12.0, p->p.span_b);
        fx_v3_copy(c, p->p.root_g);
        fx_v3_axpy(c, 0.5 * l, p->p.span_b);
        fx_v3_sub(d, c, com_g);
        add_point_inertia(I, p->m, d);
    }
    return m;
}

static int invert6(const double A[36], double inv[36]);
static void mode_column(const panel *p, int j, double B[6]);

/* After any change of the attached set: the host's ODE mass, every panel's
 * root offset and coupling columns, and the inverse of the undeformed Schur
 * complement M6 - sum B B^T / M (constant between breaks). */
static void refresh_host_mass(fx_modal *md)
{
    double com[3], I[9], A[36] = {0};
    md->n_attached = 0;
    for (int i = 0; i < md->np; i++) md->n_attached += md->pn[i].attached;
    md->mass = composite(md, com, I);
    memcpy(md->I_rigid, I, sizeof I);
    fx_body_set_mass(md->host, md->mass, I, com);
    for (int r = 0; r < 3; r++) {
        A[6 * r + r] = md->mass;
        for (int k = 0; k < 3; k++) A[6 * (3 + r) + 3 + k] = I[3 * r + k];
    }
    for (int i = 0; i < md->np; i++) {
        panel *p = &md->pn[i];
        if (!p->attached) continue;
        fx_v3_sub(p->rho, p->p.root_g, com);
        p->rho_n = fx_v3_dot(p->p.bend_b, p->rho);
        p->tau_n = fx_v3_dot(p->p.bend_b, p->p.span_b);
        fx_v3_cross(p->nr, p->rho, p->p.bend_b);
        for (int j = 0; j < p->p.modes; j++) {
            double B[6];
            mode_column(p, j, B);
            for (int a = 0; a < 6; a++)
                for (int c = 0; c < 6; c++) A[6 * a + c] -= B[a] * B[c] / p->M[j];
        }
    }
    double Kinv[36];
    invert6(A, Kinv);
    for (int a = 0; a < 6; a++)
        for (int c = 0; c < 6; c++) md->KinvT[6 * c + a] = Kinv[6 * a + c];
}

/* Host state in host axes. */
typedef struct host_state {
    double R[9], v_w[3], w_b[3], w_w[3];
} host_state;

/* R, w_w and w_b, read from the body's ODE state in place (fx_body's
 * pointers: engine/world.c); v_w is left unset (the step does not need it). */
static void read_host_rot(const fx_body *b, host_state *hs)
{
    const dReal *w = b->avel;
    fx_body_rot(b, hs->R);
    fx_v3_set(hs->w_w, w[0], w[1], w[2]);
    fx_m3_tmul(hs->w_b, hs->R, hs->w_w);
}

static void read_host(const fx_body *b, host_state *hs)
{
    read_host_rot(b, hs);
    const dReal *v = b->lvel;
    fx_v3_set(hs->v_w, v[0], v[1], v[2]);
}

/* Elastic momentum of the attached panels in host axes: w x c + sum n W',
 * with c = sum n W the first moment of the deformation. */
static void elastic_momentum_b(const fx_modal *md, const double w_b[3], double out[3])
{
    double c[3] = {0, 0, 0}, nd[3] = {0, 0, 0};
    for (int i = 0; i < md->np; i++) {
        const panel *p = &md->pn[i];
        if (!p->attached) continue;
        sums s = panel_sums(p, p->q, p->qd, 0);
        fx_v3_axpy(c, s.W, p->p.bend_b);
        fx_v3_axpy(nd, s.Wd, p->p.bend_b);
    }
    fx_v3_cross(out, w_b, c);
    fx_v3_add(out, out, nd);
}

/* Deformation part of the inertia about the host CoM, added to I (inlined
 * into each copy of the audit, below, and into free_panel_body). */
FX_INLINE void add_delta_inertia(double I[9], const double rho[3], const panel *p, const sums *s)
{
    const double *n = p->p.bend_b, *tau = p->p.span_b;
    double v[3];
    fx_v3_scale(v, rho, s->W);
    fx_v3_axpy(v, s->X, tau);
    double tr = 2 * fx_v3_dot(n, v) + s->Q2;
    /* I[3r + c] += ((r == c ? tr : 0) - (n[r] v[c] + v[r] n[c])) - (Q2 n[r]) n[c],
     * each entry with these operations: the middle term is symmetric (its
     * products and its sum commute, exactly), Q2 n[r] is one product per row */
    double a00 = n[0] * v[0] + v[0] * n[0], a11 = n[1] * v[1] + v[1] * n[1], a22 = n[2] * v[2] + v[2] * n[2];
    double a01 = n[0] * v[1] + v[0] * n[1], a02 = n[0] * v[2] + v[0] * n[2], a12 = n[1] * v[2] + v[1] * n[2];
    double q0 = s->Q2 * n[0], q1 = s->Q2 * n[1], q2 = s->Q2 * n[2];
    I[0] += (tr - a00) - q0 * n[0];
    I[1] += (0.0 - a01) - q0 * n[1];
    I[2] += (0.0 - a02) - q0 * n[2];
    I[3] += (0.0 - a01) - q1 * n[0];
    I[4] += (tr - a11) - q1 * n[1];
    I[5] += (0.0 - a12) - q1 * n[2];
    I[6] += (0.0 - a02) - q2 * n[0];
    I[7] += (0.0 - a12) - q2 * n[1];
    I[8] += (tr - a22) - q2 * n[2];
}

/* inv = A^-1 by Gauss-Jordan with partial pivoting; -1 if singular. */
static int invert6(const double A0[36], double inv[36])
{
    double A[36];
    memcpy(A, A0, sizeof A);
    for (int i = 0; i < 36; i++) inv[i] = (i % 7 == 0);
    for (int k = 0; k < 6; k++) {
        int piv = k;
        for (int r = k + 1; r < 6; r++)
            if (fabs(A[6 * r + k]) > fabs(A[6 * piv + k])) piv = r;
        if (!(fabs(A[6 * piv + k]) > 0)) return -1;
        for (int c = 0; c < 6; c++) {
            double t = A[6 * k + c]; A[6 * k + c] = A[6 * piv + c]; A[6 * piv + c] = t;
            t = inv[6 * k + c]; inv[6 * k + c] = inv[6 * piv + c]; inv[6 * piv + c] = t;
        }
        double d = 1.0 / A[6 * k + k];
        for (int c = 0; c < 6; c++) { A[6 * k + c] *= d; inv[6 * k + c] *= d; }
        for (int r = 0; r < 6; r++) {
            if (r == k) continue;
            double f = A[6 * r + k];
            for (int c = 0; c < 6; c++) { A[6 * r + c] -= f * A[6 * k + c]; inv[6 * r + c] -= f * inv[6 * k + c]; }
        }
    }
    return 0;
}

/* B_j = [n L_j ; (rho x n) L_j + (tau x n) S_j]: the mode's coupling with the
 * host's (A, alpha), constant in host axes while the panel is attached. */
static void mode_column(const panel *p, int j, double B[6])
{
    fx_v3_scale(B, p->p.bend_b, p->L[j]);
    fx_v3_scale(B + 3, p->nr, p->L[j]);
    fx_v3_axpy(B + 3, p->S[j], p->wdir);
}

/* x = (A, alpha) = Kinv rhs, kept as the next step's x_prev. Each x[a] is
 * the sum over c = 0..5 in that order, started at +0; taken a column of
 * Kinv at a time (KinvT's rows), the six sums are independent lanes: GCC's
 * vector types (4 + 2 lanes) do them with the same operations, elementwise
 * IEEE products and sums, in one AVX or two SSE2 registers each. */
typedef double v4d __attribute__((vector_size(32)));
typedef double v2d __attribute__((vector_size(16)));

static void host_solve(fx_modal *md, const double rhs[6], double x[6])
{
    v4d s0 = {0, 0, 0, 0}, k0;
    v2d s1 = {0, 0}, k1;
    for (int c = 0; c < 6; c++) {
        memcpy(&k0, md->KinvT + 6 * c, sizeof k0);
        memcpy(&k1, md->KinvT + 6 * c + 4, sizeof k1);
        s0 += k0 * rhs[c];
        s1 += k1 * rhs[c];
    }
    memcpy(x, &s0, sizeof s0);
    memcpy(x + 4, &s1, sizeof s1);
    memcpy(md->x_prev, x, sizeof md->x_prev);
}

/* The coupled solve of one step (host axes). With c = sum n W and d = sum n W'
 * (the deformation's first moment and its rate), v = rho W + tau X, and
 * dI y = tr y - (v.y + Q2 n.y) n - (n.y) v (tr = 2 n.v + Q2) the deformation
 * part of the inertia, the six host equations' right-hand side is
 *   A rows:     F - w x (w x c + 2 d) + c x alpha_prev
 *   alpha rows: T - w x (I + dI) w - sum [2 (W' rho.n + P2) w
 *               - 2 (W' rho.w + X' tau.w + P2 n.w) n] - c x A_prev - dI alpha_prev
 * (the velocity bias, and the O(q) mass terms riding on the previous step's
 * accelerations: they are ~1e-4 of the rigid ones). w x (tr w) = 0, so
 * w x dI w = -w x u with u = sum (v.w + Q2 n.w) n + (n.w) v. Each mode's own
 * equation, divided by its modal mass M:
 *   f_j = -(K/M + s) q - (C/M) q' - a_L L/M - a_S S/M,
 *   a_L = (n.w)(rho.w) - |w|^2 rho.n, a_S = (n.w)(tau.w) - |w|^2 tau.n,
 *   s = (n.w)^2 - |w|^2 (the rotation bias n . (w x (w x s)) integrated with
 * f_j; s is the centrifugal softening). The mode block is diagonal, and a
 * mode's coupling column is [n L; nr L + wdir S] (nr = rho x n, wdir =
 * tau x n), so the Schur complement's right-hand side takes two sums per
 * panel, FL = sum L f and FS = sum S f:
 *   rhs -= [n FL; nr FL + wdir FS],  (A, alpha) = Kinv rhs,
 *   q''_j = f_j - (L/M)(n.A + nr.alpha) - (S/M)(wdir.alpha).
 * g = w x I w (rigid inertia) is the caller's: the torque needs it too. The
 * first moments for momentum_force come out as well: c and d now, and cn, dn
 * as modal_advance will step them (W'+ = W' + h sum L q'', W+ = W + h W'+). */
typedef struct moments { double c[3], d[3], cn[3], dn[3]; } moments;

FX_INLINE void solve_coupled(fx_modal *md, const host_state *hs, const double g[3], const double F_b[3],
                             const double T_b[3], double h, double x[6], moments *mo, int nm)
{
    /* Every sum is a local whose address does not escape, written to mo at
     * the end: accumulated through mo, each store to p->qdd might alias it,
     * and the sums would go through memory, a store and a load a term. */
    const double *w = hs->w_b, *Ap = md->x_prev, *ap = md->x_prev + 3;
    double w2 = fx_v3_dot(w, w);
    double c[3] = {0, 0, 0}, d[3] = {0, 0, 0}, u[3] = {0, 0, 0}, z[3] = {0, 0, 0};
    double cn[3] = {0, 0, 0}, dn[3] = {0, 0, 0};
    sums sm[FX_MAX_PANELS];
    double eA[3] = {0, 0, 0}, ea[3] = {0, 0, 0};
    double sw = 0, str = 0; /* sum 2 (W' rho.n + P2), sum tr */
    for (int i = 0; i < md->np; i++) {
        panel *p = &md->pn[i];
        if (!p->attached) continue;
        const double *n = p->p.bend_b, *tau = p->p.span_b, *rho = p->rho;
        sums s = sm[i] = panel_sums(p, p->q, p->qd, nm);
        double nw = fx_v3_dot(n, w), rw = fx_v3_dot(rho, w), tw = fx_v3_dot(tau, w);
        double na = fx_v3_dot(n, ap), ra = fx_v3_dot(rho, ap), ta = fx_v3_dot(tau, ap);
        fx_v3_axpy(c, s.W, n);
        fx_v3_axpy(d, s.Wd, n);
        sw += 2 * (s.Wd * p->rho_n + s.P2);
        str += 2 * (s.W * p->rho_n + s.X * p->tau_n) + s.Q2;
        /* u: the n and v parts of dI w; z: the bias's n part and -dI alpha_prev's */
        fx_v3_axpy(u, s.W * rw + s.X * tw + s.Q2 * nw, n);
        fx_v3_axpy(u, nw * s.W, rho);
        fx_v3_axpy(u, nw * s.X, tau);
        fx_v3_axpy(z, 2 * (s.Wd * rw + s.Xd * tw + s.P2 * nw) + s.W * ra + s.X * ta + s.Q2 * na, n);
        fx_v3_axpy(z, na * s.W, rho);
        fx_v3_axpy(z, na * s.X, tau);
        /* the modes' own equations and their two Schur sums */
        double a_L = nw * rw - w2 * p->rho_n, a_S = nw * tw - w2 * p->tau_n, soft = nw * nw - w2;
        double FL = 0, FS = 0;
        for (int j = 0; j < nmodes(p, nm); j++) {
            double f = -(p->kM[j] + soft) * p->q[j] - p->cM[j] * p->qd[j] - a_L * p->Lm[j] - a_S * p->Sm[j];
            p->qdd[j] = f; /* f_j until the host's accelerations are known */
            FL += p->L[j] * f;
            FS += p->S[j] * f;
        }
        fx_v3_axpy(eA, FL, n);
        fx_v3_axpy(ea, FL, p->nr);
        fx_v3_axpy(ea, FS, p->wdir);
    }
    double t1[3], t2[3], rhs[6];
    fx_v3_scale(t1, d, 2);
    fx_v3_cross(t2, w, c);
    fx_v3_add(t1, t1, t2);
    fx_v3_cross(t2, w, t1); /* w x (w x c + 2 d) */
    double ca[3], cA[3], wu[3];
    fx_v3_cross(ca, c, ap);
    fx_v3_cross(cA, c, Ap);
    fx_v3_cross(wu, w, u);
    for (int k = 0; k < 3; k++) {
        rhs[k] = F_b[k] - t2[k] + ca[k] - eA[k];
        rhs[3 + k] = T_b[k] - g[k] - sw * w[k] - str * ap[k] + wu[k] - cA[k] + z[k] - ea[k];
    }
    host_solve(md, rhs, x);
    for (int i = 0; i < md->np; i++) {
        panel *p = &md->pn[i];
        if (!p->attached) continue;
        double sA = fx_v3_dot(p->p.bend_b, x) + fx_v3_dot(p->nr, x + 3), sa = fx_v3_dot(p->wdir, x + 3), QL = 0;
        for (int j = 0; j < nmodes(p, nm); j++) {
            p->qdd[j] -= p->Lm[j] * sA + p->Sm[j] * sa;
            QL += p->L[j] * p->qdd[j];
        }
        double Wdn = sm[i].Wd + h * QL, Wn = sm[i].W + h * Wdn;
        fx_v3_axpy(cn, Wn, p->p.bend_b);
        fx_v3_axpy(dn, Wdn, p->p.bend_b);
    }
    fx_v3_copy(mo->c, c);
    fx_v3_copy(mo->d, d);
    fx_v3_copy(mo->cn, cn);
    fx_v3_copy(mo->dn, dn);
}

/* solve_coupled with every panel broken off: the host is rigid. Every
 * deformation term is then a zero (c = d = u = z = 0, no W', P2, tr), and
 * adding or subtracting a zero leaves a value as it is; only the sign of a
 * zero result can differ, and the product with Kinv, a sum started at +0,
 * forgets that. So x is the general path's bit for bit, at a fraction of its
 * cost (the tow spends 70 % of its steps here). */
FX_INLINE void solve_rigid(fx_modal *md, const double g[3], const double F_b[3], const double T_b[3], double x[6])
{
    double rhs[6];
    for (int k = 0; k < 3; k++) {
        rhs[k] = F_b[k];
        rhs[3 + k] = T_b[k] - g[k];
    }
    host_solve(md, rhs, x);
}

/* out = q v q* for a unit quaternion (w, x, y, z), of two vectors: a = q v q*,
 * b = q u q* (one call, the quaternion read once). */
FX_INLINE void quat_rotate2(const double q[4], const double v[3], const double u2[3], double a[3], double b[3])
{
    double u[3] = {q[1], q[2], q[3]}, t[3], t2[3];
    fx_v3_cross(t, u, v);
    fx_v3_scale(t, t, 2.0);
    fx_v3_cross(t2, u, t);
    for (int k = 0; k < 3; k++) a[k] = v[k] + q[0] * t[k] + t2[k];
    fx_v3_cross(t, u, u2);
    fx_v3_scale(t, t, 2.0);
    fx_v3_cross(t2, u, t);
    for (int k = 0; k < 3; k++) b[k] = u2[k] + q[0] * t[k] + t2[k];
}

/* The force that changes the host's momentum by the external impulse minus
 * the change of the panels' elastic momentum E = R (w x c + d) (c = sum n W,
 * d = sum n W', host axes) from now to the predicted next step (cn, dn:
 * solve_coupled). The next orientation is ODE's own (dxStepBody:
 * q' = normalize(q + h dq(w', q))), so the prediction error is round-off. */
FX_INLINE void momentum_force_body(const fx_modal *md, const host_state *hs, const moments *mo,
                                   const double alpha_b[3], double h, double f[3])
{
    const double *c = mo->c, *d = mo->d, *cn = mo->cn, *dn = mo->dn;
    double E[3], Eb[3], Rc[3], Rd[3], wn[3], dw[3];
    fx_v3_cross(Eb, hs->w_b, c);
    fx_v3_add(Eb, Eb, d);
    fx_m3_mul(E, hs->R, Eb);
    fx_m3_mul(dw, hs->R, alpha_b);
    fx_v3_copy(wn, hs->w_w);
    fx_v3_axpy(wn, h, dw);
    const dReal *q = md->host->quat;
    double qn[4] = {
        q[0] + h * 0.5 * (-wn[0] * q[1] - wn[1] * q[2] - wn[2] * q[3]),
        q[1] + h * 0.5 * (wn[0] * q[0] + wn[1] * q[3] - wn[2] * q[2]),
        q[2] + h * 0.5 * (-wn[0] * q[3] + wn[1] * q[0] + wn[2] * q[1]),
        q[3] + h * 0.5 * (wn[0] * q[2] - wn[1] * q[1] + wn[2] * q[0]),
    };
    double l = 1.0 / sqrt(qn[0] * qn[0] + qn[1] * qn[1] + qn[2] * qn[2] + qn[3] * qn[3]);
    for (int k = 0; k < 4; k++) qn[k] *= l;
    double En[3], ih = 1.0 / h;
    quat_rotate2(qn, cn, dn, Rc, Rd);
    fx_v3_cross(En, wn, Rc);
    fx_v3_add(En, En, Rd);
    for (int k = 0; k < 3; k++) f[k] = (E[k] - En[k]) * ih;
}

/* The momentum force of each copy: its own function (inlined into the copy's
 * apply it ran slower, modal.c's note), for the fast copy also in AVX. */
__attribute__((noinline)) static void momentum_force(const fx_modal *md, const host_state *hs, const moments *mo, const double alpha_b[3],
                           double h, double f[3])
{
    momentum_force_body(md, hs, mo, alpha_b, h, f);
}
#ifdef MODAL_AVX
__attribute__((target("avx"), noinline)) static void momentum_force_fast(const fx_modal *md, const host_state *hs,
                                                               const moments *mo, const double alpha_b[3], double h,
                                                               double f[3])
{
    momentum_force_body(md, hs, mo, alpha_b, h, f);
}
#endif

FX_INLINE int apply_body(fx_elem *e, fx_world *w, int nm)
{
    fx_modal *md = (fx_modal *)e;
    host_state hs;
    read_host_rot(md->host, &hs);
    const dReal *F = md->host->facc, *T = md->host->tacc;
    double Fw[3] = {F[0], F[1], F[2]}, Tw[3] = {T[0], T[1], T[2]}, Fb[3], Tb[3], x[6];
    moments mo;
    fx_m3_tmul(Fb, hs.R, Fw);
    fx_m3_tmul(Tb, hs.R, Tw);
    double Iw[3], g[3];
    fx_m3_mul(Iw, md->I_rigid, hs.w_b);
    fx_v3_cross(g, hs.w_b, Iw);
    if (md->n_attached || md->general_only) solve_coupled(md, &hs, g, Fb, Tb, w->h, x, &mo, nm);
    else solve_rigid(md, g, Fb, Tb, x);
    if (!isfinite(x[0] + x[1] + x[2] + x[3] + x[4] + x[5]))
        return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: coupled accelerations not finite",
                       w->steps, w->t, e->name);
    /* torque: what ODE's rigid Euler step (explicit gyroscopic term) needs for alpha */
    double tb[3], tw[3], f[3];
    fx_m3_mul(tb, md->I_rigid, x + 3);
    fx_v3_add(tb, tb, g);
    fx_m3_mul(tw, hs.R, tb);
    dBodyAddTorque(md->host->id, tw[0] - Tw[0], tw[1] - Tw[1], tw[2] - Tw[2]);
    /* with every panel broken off there is no elastic momentum: the force
     * would be -0.0, and adding it changes no accumulator (a rigid host) */
    if (!md->n_attached) return FX_OK;
#ifdef MODAL_AVX
    if (nm == FAST_MODES) momentum_force_fast(md, &hs, &mo, x + 3, w->h, f);
    else
#endif
        momentum_force(md, &hs, &mo, x + 3, w->h, f);
    dBodyAddForce(md->host->id, f[0], f[1], f[2]);
    return FX_OK;
}

/* Box inertia of a broken-off panel in its own axes (width, span, bend). */
static void free_panel_body(fx_modal *md, panel *p, fx_world *w, int idx)
{
    const double thick = 0.02; /* m, drawing and inertia only */
    host_state hs;
    read_host(md->host, &hs);
    const double *n = p->p.bend_b, *tau = p->p.span_b;
    double rho[3], s_cm[3], u_cm[3], t1[3], H[3];
    fx_v3_copy(rho, p->rho);
    sums s = panel_sums(p, p->q, p->qd, 0);
    double l = p->p.length, m = p->m;
    fx_v3_copy(s_cm, rho);
    fx_v3_axpy(s_cm, 0.5 * l, tau);
    fx_v3_axpy(s_cm, s.W / m, n);
    fx_v3_cross(u_cm, hs.w_b, s_cm);
    fx_v3_axpy(u_cm, s.Wd / m, n);
    /* angular momentum about the panel's CoM (host axes): sum m s x u - m s_cm x u_cm */
    double Ip[9] = {0};
    add_point_inertia(Ip, m * l * l / 12.0, tau);
    double c0[3];
    fx_v3_copy(c0, rho);
    fx_v3_axpy(c0, 0.5 * l, tau);
    add_point_inertia(Ip, m, c0);
    add_delta_inertia(Ip, rho, p, &s);
    fx_m3_mul(H, Ip, hs.w_b);
    fx_v3_cross(t1, rho, n); fx_v3_axpy(H, s.Wd, t1);
    fx_v3_cross(t1, tau, n); fx_v3_axpy(H, s.Xd, t1);
    fx_v3_cross(t1, s_cm, u_cm); fx_v3_axpy(H, -m, t1);
    /* the free body: axes (width, span, bend) as columns of Rp = R [wdir tau n] */
    double P[9] = {p->wdir[0], tau[0], n[0], p->wdir[1], tau[1], n[1], p->wdir[2], tau[2], n[2]}, Rp[9];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            Rp[3 * r + c] = hs.R[3 * r] * P[c] + hs.R[3 * r + 1] * P[3 + c] + hs.R[3 * r + 2] * P[6 + c];
    double wd = p->p.width;
    double Ib[3] = {m * (l * l + thick * thick) / 12, m * (wd * wd + thick * thick) / 12, m * (l * l + wd * wd) / 12};
    double Hp[3], Hw[3];
    fx_m3_mul(Hw, hs.R, H);
    fx_m3_tmul(Hp, Rp, Hw);
    fx_body_def d = fx_body_def_default();
    char name[32];
    snprintf(name, sizeof name, "panel%d_free", (idx + 1) % 100);
    d.name = name;
    d.mass = m;
    d.inertia[0] = Ib[0]; d.inertia[4] = Ib[1]; d.inertia[8] = Ib[2];
    double pos[3], vel[3];
    fx_m3_mul(pos, hs.R, s_cm);
    const dReal *x = dBodyGetPosition(md->host->id);
    for (int k = 0; k < 3; k++) d.pos_w[k] = x[k] + pos[k];
    fx_m3_mul(vel, hs.R, u_cm);
    for (int k = 0; k < 3; k++) d.vel_w[k] = hs.v_w[k] + vel[k];
    for (int k = 0; k < 3; k++) d.omega_b[k] = Hp[k] / Ib[k];
    dMatrix3 Rd = {Rp[0], Rp[1], Rp[2], 0, Rp[3], Rp[4], Rp[5], 0, Rp[6], Rp[7], Rp[8], 0};
    dQuaternion q;
    dRtoQ(Rd, q);
    for (int k = 0; k < 4; k++) d.quat[k] = q[k];
    d.shape = FX_SHAPE_BOX;
    fx_v3_set(d.dims, wd, l, thick);
    p->free_body = fx_world_add_body(w, &d, NULL);
}

FX_INLINE int advance_body(fx_elem *e, fx_world *w, double h, int nm)
{
    fx_modal *md = (fx_modal *)e;
    for (int i = 0; i < md->np; i++) {
        panel *p = &md->pn[i];
        if (!p->attached) continue;
        double tip = 0;
        for (int j = 0; j < nmodes(p, nm); j++) {
            p->qd[j] += h * p->qdd[j];
            p->q[j] += h * p->qd[j];
            tip += p->q[j];
        }
        if (!isfinite(tip))
            return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: panel %d deflection is not finite",
                           w->steps, w->t, e->name, i + 1);
        if (fabs(tip) > p->p.break_q) {
            fx_world_event(w, "panel_break", "panel=%d tip=%.6g", i + 1, tip);
            p->t_break = w->t;
            free_panel_body(md, p, w, i);
            p->attached = 0;
            refresh_host_mass(md);
        }
    }
    return FX_OK;
}

/* The two copies of the step and their dispatch (the note at the top). */
static int apply_base(fx_elem *e, fx_world *w) { return apply_body(e, w, 0); }
static int advance_base(fx_elem *e, fx_world *w, double h) { return advance_body(e, w, h, 0); }
#ifdef MODAL_AVX
__attribute__((target("avx"))) static int apply_fast(fx_elem *e, fx_world *w) { return apply_body(e, w, FAST_MODES); }
__attribute__((target("avx"))) static int advance_fast(fx_elem *e, fx_world *w, double h)
{
    return advance_body(e, w, h, FAST_MODES);
}
#endif


/* Whether the fast copy can run: the CPU has AVX and every panel has FAST_MODES modes. */
static int modal_fast_ok(const fx_modal *md)
{
#ifdef MODAL_AVX
    for (int i = 0; i < md->np; i++)
        if (md->pn[i].p.modes != FAST_MODES) return 0;
    return __builtin_cpu_supports("avx");
#else
    (void)md;
    return 0;
#endif
}

/* The energy beyond the host's rigid kinetic energy and, when p_w is not
 * NULL, the elastic momentum (world axes): the momentum's w x c + sum n W'
 * (elastic_momentum_b) is a term of the energy, so the audit at a sample
 * (fx_world_energy_momentum) gets both from one pass, the same values as
 * modal_energy and modal_momentum. Compiled twice as the step is (the note
 * at the top; nm the mode count of the copy): the fast copy's sums and the
 * deformation inertia stay in registers, the same operations in the same
 * order (tests/tow/test_modal.c, two_copies, compares the two copies'
 * audits bit for bit at every step). */
FX_INLINE double audit_body(const fx_modal *md, double p_w[3], int nm)
{
    /* read_host's state, the rotation read in place */
    const dReal *v = md->host->lvel, *om = md->host->avel; /* fx_body's pointers into ODE */
    double v_w[3] = {v[0], v[1], v[2]}, w_w[3] = {om[0], om[1], om[2]}, w[3];
    fx_body_rot_tmul(md->host, w_w, w);
    double Vb[3], c[3] = {0, 0, 0}, pw[3] = {0, 0, 0}, dI[9] = {0}, Iw[3], t[3];
    fx_body_rot_tmul(md->host, v_w, Vb);
    double E = 0;
    for (int i = 0; i < md->np; i++) {
        const panel *p = &md->pn[i];
        if (!p->attached) continue;
        double rho[3];
        fx_v3_copy(rho, p->rho);
        sums s = panel_sums(p, p->q, p->qd, nm);
        add_delta_inertia(dI, rho, p, &s);
        fx_v3_axpy(c, s.W, p->p.bend_b);
        fx_v3_axpy(pw, s.Wd, p->p.bend_b);
        E += s.Wd * fx_v3_dot(w, p->nr); /* nr = rho x n (refresh_host_mass) */
        E += s.Xd * fx_v3_dot(w, p->wdir); /* wdir = span x bend (init_panel) */
        for (int j = 0; j < nmodes(p, nm); j++)
            E += 0.5 * p->M[j] * p->qd[j] * p->qd[j] + 0.5 * p->K[j] * p->q[j] * p->q[j];
    }
    fx_v3_cross(t, w, c);
    fx_v3_add(t, t, pw); /* the elastic momentum, host axes */
    E += fx_v3_dot(Vb, t);
    fx_m3_mul(Iw, dI, w);
    E += 0.5 * fx_v3_dot(w, Iw);
    if (p_w) fx_body_rot_mul(md->host, t, p_w);
    return E;
}

static double audit_base(const fx_modal *md, double p_w[3]) { return audit_body(md, p_w, 0); }
#ifdef MODAL_AVX
__attribute__((target("avx"))) static double audit_fast(const fx_modal *md, double p_w[3])
{
    return audit_body(md, p_w, FAST_MODES);
}
#endif

static double modal_audit(const fx_modal *md, double p_w[3])
{
#ifdef MODAL_AVX
    if (md->fast) return audit_fast(md, p_w);
#endif
    return audit_base(md, p_w);
}

static double modal_energy(const fx_elem *e) { return modal_audit((const fx_modal *)e, NULL); }

static double modal_energy_momentum(const fx_elem *e, double p_w[3]) { return modal_audit((const fx_modal *)e, p_w); }

static void modal_momentum(const fx_elem *e, double p_w[3])
{
    const fx_modal *md = (const fx_modal *)e;
    host_state hs;
    read_host(md->host, &hs);
    double Eb[3];
    elastic_momentum_b(md, hs.w_b, Eb);
    fx_m3_mul(p_w, hs.R, Eb);
}

static void modal_draw(const fx_elem *e, fx_draw *out)
{
    enum { NS = 24 };
    const fx_modal *md = (const fx_modal *)e;
    if (!out->strip) return;
    for (int i = 0; i < md->np; i++) {
        const panel *p = &md->pn[i];
        if (!p->attached) continue;
        double a[3 * NS], b[3 * NS], wd[NS];
        for (int k = 0; k < NS; k++) {
            double sx = (double)k / (NS - 1), wdef = 0, pg[3];
            for (int j = 0; j < p->p.modes; j++) wdef += fx_cantilever_shape(p->bm.k[j], sx, NULL) * p->q[j];
            wd[k] = wdef;
            fx_v3_copy(pg, p->p.root_g);
            fx_v3_axpy(pg, sx * p->p.length, p->p.span_b);
            fx_v3_axpy(pg, wdef, p->p.bend_b);
            double pa[3], pb[3];
            fx_v3_copy(pa, pg); fx_v3_axpy(pa, 0.5 * p->p.width, p->wdir);
            fx_v3_copy(pb, pg); fx_v3_axpy(pb, -0.5 * p->p.width, p->wdir);
            fx_body_point_w(md->host, pa, a + 3 * k);
            fx_body_point_w(md->host, pb, b + 3 * k);
        }
        out->strip(out->ctx, a, b, NS);
        if (out->point_data) out->point_data(out->ctx, "deflection", "m", wd, NS, 1);
    }
}

/* One table per copy: the element's ops point at the copy it runs
 * (fx_modal_create, fx_modal_set_fast), so the world calls that copy
 * directly, without a dispatch on md->fast in between. */
static const fx_elem_ops modal_ops = {
    .kind = "modal_appendage",
    .pass = 1,
    .apply = apply_base,
    .advance = advance_base,
    .energy = modal_energy,
    .momentum = modal_momentum,
    .energy_momentum = modal_energy_momentum,
    .draw = modal_draw,
};
#ifdef MODAL_AVX
static const fx_elem_ops modal_ops_fast = {
    .kind = "modal_appendage",
    .pass = 1,
    .apply = apply_fast,
    .advance = advance_fast,
    .energy = modal_energy,
    .momentum = modal_momentum,
    .energy_momentum = modal_energy_momentum,
    .draw = modal_draw,
};
#endif

/* The ops of the copy md->fast says. */
static void modal_set_ops(fx_modal *md)
{
#ifdef MODAL_AVX
    md->base.ops = md->fast ? &modal_ops_fast : &modal_ops;
#else
    md->base.ops = &modal_ops;
#endif
}

static int check_panel(const fx_panel_params *pp, int i, fx_err *err)
{
    if (!(pp->length > 0) || !(pp->ej > 0) || !(pp->mu > 0))
        return fx_errf(err, FX_EINPUT, "panel %d: length, ej and mu must be > 0", i + 1);
    if (!(pp->zeta >= 0)) return fx_errf(err, FX_EINPUT, "panel.zeta = %g: must be >= 0", pp->zeta);
    if (!(pp->break_q > 0)) return fx_errf(err, FX_EINPUT, "panel.break_q = %g: must be > 0 (m)", pp->break_q);
    double sn = fx_v3_norm(pp->span_b), bn = fx_v3_norm(pp->bend_b);
    if (!(sn > 0) || !(bn > 0) || fabs(fx_v3_dot(pp->span_b, pp->bend_b)) > 1e-9 * sn * bn)
        return fx_errf(err, FX_EINPUT, "panel %d: the bending direction must be normal to the span", i + 1);
    return FX_OK;
}

static int init_panel(panel *p, const fx_panel_params *pp, fx_err *err)
{
    memset(p, 0, sizeof *p);
    p->p = *pp;
    fx_v3_scale(p->p.span_b, pp->span_b, 1.0 / fx_v3_norm(pp->span_b));
    fx_v3_scale(p->p.bend_b, pp->bend_b, 1.0 / fx_v3_norm(pp->bend_b));
    fx_v3_cross(p->wdir, p->p.span_b, p->p.bend_b);
    int rc = fx_beam_modes_compute(&p->bm, pp->modes, pp->length, pp->ej, pp->mu, err);
    if (rc) return rc;
    p->m = pp->mu * pp->length;
    for (int j = 0; j < pp->modes; j++) {
        p->L[j] = pp->mu * p->bm.I_f[j];
        p->S[j] = pp->mu * p->bm.I_xf[j];
        p->M[j] = pp->mu * p->bm.I_ff[j];
        p->invM[j] = 1.0 / p->M[j];
        p->K[j] = p->bm.omega[j] * p->bm.omega[j] * p->M[j];
        p->C[j] = 2 * pp->zeta * p->bm.omega[j] * p->M[j];
        p->kM[j] = p->K[j] * p->invM[j];
        p->cM[j] = p->C[j] * p->invM[j];
        p->Lm[j] = p->L[j] * p->invM[j];
        p->Sm[j] = p->S[j] * p->invM[j];
    }
    p->attached = 1;
    p->t_break = NAN;
    return FX_OK;
}

fx_elem *fx_modal_create(fx_body *host, double bus_mass, const double bus_I[9], const double bus_com_g[3],
                         const fx_panel_params *panels, int np, fx_err *err)
{
    if (np < 0 || np > FX_MAX_PANELS) {
        fx_errf(err, FX_EINPUT, "panel.count = %d: must be 0..%d", np, FX_MAX_PANELS);
        return NULL;
    }
    for (int i = 0; i < np; i++)
        if (check_panel(&panels[i], i, err)) return NULL;
    fx_modal *md = calloc(1, sizeof *md);
    if (!md) return NULL;
    md->base.ops = &modal_ops;
    snprintf(md->base.name, sizeof md->base.name, "panels@%.20s", host->name);
    md->host = host;
    md->bus_mass = bus_mass;
    memcpy(md->bus_I, bus_I, sizeof md->bus_I);
    fx_v3_copy(md->bus_com_g, bus_com_g);
    md->np = np;
    for (int i = 0; i < np; i++)
        if (init_panel(&md->pn[i], &panels[i], err)) { free(md); return NULL; }
    refresh_host_mass(md);
    md->fast = modal_fast_ok(md);
    modal_set_ops(md);
    return &md->base;
}

void fx_modal_set_state(fx_elem *e, int i, int j, double q, double qd)
{
    fx_modal *md = (fx_modal *)e;
    md->pn[i].q[j] = q;
    md->pn[i].qd[j] = qd;
}

double fx_modal_q(const fx_elem *e, int i, int j)
{
    const fx_modal *md = (const fx_modal *)e;
    return md->pn[i].q[j];
}

const double *fx_modal_qs(const fx_elem *e, int i) { return ((const fx_modal *)e)->pn[i].q; }

double fx_modal_tip(const fx_elem *e, int i)
{
    const panel *p = &((const fx_modal *)e)->pn[i];
    double t = 0;
    for (int j = 0; j < p->p.modes; j++) t += p->q[j];
    return t;
}

double fx_modal_break_time(const fx_elem *e, int i) { return ((const fx_modal *)e)->pn[i].t_break; }

void fx_modal_set_rigid_path(fx_elem *e, int on) { ((fx_modal *)e)->general_only = !on; }

int fx_modal_set_fast(fx_elem *e, int on)
{
    fx_modal *md = (fx_modal *)e;
    md->fast = on && modal_fast_ok(md);
    modal_set_ops(md);
    return md->fast;
}
