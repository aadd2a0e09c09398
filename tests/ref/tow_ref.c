/* tests/ref/tow_ref.c — an independent reference model of the tow
 * (docs/verification.md, "The independent reference"; docs/model.md §1-2).
 *
 * Shares no code with flex/ or engine/: only libm and GSL. It reads the same
 * parameter values (the paper's, as numbers below) but derives everything
 * else itself:
 *   - the cantilever roots of 1 + cosh k cos k = 0 by GSL's Newton-type
 *     (steffenson) solver from the asymptotic guesses (2j - 1) pi / 2,
 *   - the textbook mode shape cosh - cos - a (sinh - sin), evaluated in long
 *     double, tip-normalized, its curvature analytically,
 *   - the modal stiffness EJ int phi_j'' phi_k'' by GSL's adaptive QAG,
 *   - the equations of motion by Kane's method over point masses at
 *     Gauss-Legendre nodes of each panel: the full, deformation-dependent
 *     12 x 12 mass matrix of the debris (bus translation, rotation, 6 modes)
 *     assembled from sum m_e J_e^T J_e at every right-hand-side call, nothing
 *     lagged, the bus centre (not the composite CoM) as the reference point,
 *   - the attitude as a unit quaternion, integrated with GSL's rk8pd at
 *     tight tolerance (the quaternion renormalized only in the outputs).
 *
 * Self-checks (exit 1 when one fails): root residuals; modal mass and
 * stiffness orthogonality; omega_j = sqrt(K_jj / M_jj) against
 * k_j^2 sqrt(EJ / (mu l^4)); two eigen-analyses of the assembled mass matrix
 * with closed forms (fixed base, translating free host); over the run, linear
 * momentum P - P0 - F t, angular momentum about the world origin
 * H - H0 - int r_tug x F dt, and energy E - E0 - W (W = thrust work).
 *
 * Usage: tow_ref --case N [--duration S] [--out FILE] [--tol EPS]
 *                [--compare FLEX_H.csv FLEX_H2.csv]
 * --compare reads two flexode-tow timeseries.csv (step h and h/2), prints per
 * signal max |flexode - reference| / amplitude, and fails unless every
 * signal of the h run is within its bound (see compare()). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sort_vector.h>

#define NM 3  /* modes per panel (flexode's default panel.modes) */
#define NP 2  /* panels */
#define NG 24 /* Gauss-Legendre mass points per panel */
#define ND (6 + NP * NM) /* debris unknowns: A (3), alpha (3), q'' */

/* ---- parameters (docs/model.md's numbers, repeated here on purpose) ---- */
typedef struct par {
    double m1, F[3];        /* tug kg, thrust N (world) */
    double m2, J2[3];       /* bus kg, principal inertia kg m^2 about its centre */
    double spin[3];         /* rad/s, initial, bus axes */
    double l0, ct, att[3];  /* tether m, N/m, attachment (bus axes, from the bus centre) */
    double pl, ej, mu;      /* panel length m, N m^2, kg/m */
    double root[NP][3], span[NP][3], bend[NP][3];
} par;

static void par_case(par *p, int c)
{
    memset(p, 0, sizeof *p);
    p->m1 = 500; p->F[0] = 20;
    p->m2 = 3000; p->J2[0] = 2000; p->J2[1] = 8000; p->J2[2] = 8000;
    p->spin[0] = 0.05;
    p->l0 = 50; p->ct = c == 1 ? 15586 : 1558;
    p->att[0] = 1; p->att[1] = 0; p->att[2] = 0.3;
    p->pl = 5; p->ej = 1840; p->mu = 10;
    double xp = c == 3 ? -0.8 : 0.8;
    for (int i = 0; i < NP; i++) {
        double side = i == 0 ? 1 : -1;
        p->root[i][0] = xp; p->root[i][1] = side * 1.0;
        p->span[i][1] = side;
        p->bend[i][2] = 1;
    }
}

/* ---- the beam, derived here ---- */
static double kroot[NM], ashape[NM], cnorm[NM], omega[NM], Mjj[NM], Kjk[NM][NM];
static double xg[NG], wg[NG], phig[NM][NG]; /* mass points xi (m), weights (m), shapes there */

static double cf(double k, void *u) { (void)u; return 1 + cosh(k) * cos(k); }
static double cdf(double k, void *u) { (void)u; return sinh(k) * cos(k) - cosh(k) * sin(k); }
static void cfdf(double k, void *u, double *f, double *d) { *f = cf(k, u); *d = cdf(k, u); }

static long double shape_raw(int j, long double s, int deriv)
{
    long double k = kroot[j], x = k * s, a = ashape[j];
    if (deriv == 0) return coshl(x) - cosl(x) - a * (sinhl(x) - sinl(x));
    return k * k * (coshl(x) + cosl(x) - a * (sinhl(x) + sinl(x))); /* d^2/ds^2 */
}
/* tip-normalized shape at xi (m) and its second derivative in 1/m^2 */
static double plen; /* m, panel length (set by beam_setup) */
static double phi(int j, double xi) { return (double)(cnorm[j] * shape_raw(j, (long double)xi / plen, 0)); }

typedef struct kk { int j, k; double l; } kk;
static double curv_prod(double xi, void *v)
{
    const kk *c = v;
    long double s = xi / c->l, il2 = 1.0L / (c->l * c->l);
    return (double)(cnorm[c->j] * shape_raw(c->j, s, 2) * il2 * cnorm[c->k] * shape_raw(c->k, s, 2) * il2);
}

static int fails;
#define SELF(cond, ...) do { if (!(cond)) { fails++; printf("SELF-CHECK FAIL: "); printf(__VA_ARGS__); printf("\n"); } \
                             else { printf("self-check ok: "); printf(__VA_ARGS__); printf("\n"); } } while (0)

static void beam_setup(const par *p)
{
    plen = p->pl;
    gsl_root_fdfsolver *s = gsl_root_fdfsolver_alloc(gsl_root_fdfsolver_steffenson);
    gsl_function_fdf F = {cf, cdf, cfdf, NULL};
    for (int j = 0; j < NM; j++) {
        double x = (2 * j + 1) * M_PI / 2, x0;
        gsl_root_fdfsolver_set(s, &F, x + (j == 0 ? 0.3 : 0.0));
        int it = 0;
        do {
            gsl_root_fdfsolver_iterate(s);
            x0 = x; x = gsl_root_fdfsolver_root(s);
        } while (gsl_root_test_delta(x, x0, 0, 1e-15) == GSL_CONTINUE && ++it < 100);
        kroot[j] = x;
        ashape[j] = (double)((coshl(x) + cosl(x)) / (sinhl(x) + sinl(x)));
        cnorm[j] = (double)(1.0L / shape_raw(j, 1.0L, 0));
        SELF(fabs(cf(x, NULL)) < 1e-9 * cosh(x), "root k%d = %.9f, 1 + cosh k cos k = %.2g", j + 1, x, cf(x, NULL));
    }
    gsl_root_fdfsolver_free(s);
    /* mass points */
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(NG);
    for (int g = 0; g < NG; g++) gsl_integration_glfixed_point(0, p->pl, g, &xg[g], &wg[g], t);
    gsl_integration_glfixed_table_free(t);
    for (int j = 0; j < NM; j++)
        for (int g = 0; g < NG; g++) phig[j][g] = phi(j, xg[g]);
    /* modal mass by the points, stiffness by adaptive quadrature of EJ phi'' phi'' */
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
    for (int j = 0; j < NM; j++)
        for (int k = 0; k < NM; k++) {
            double m = 0;
            for (int g = 0; g < NG; g++) m += p->mu * wg[g] * phig[j][g] * phig[k][g];
            kk c = {j, k, p->pl};
            gsl_function G = {curv_prod, &c};
            double r, err;
            gsl_integration_qag(&G, 0, p->pl, 1e-13, 1e-12, 1000, GSL_INTEG_GAUSS61, ws, &r, &err);
            Kjk[j][k] = p->ej * r;
            if (j == k) Mjj[j] = m;
            else {
                SELF(fabs(m) < 1e-10 * p->mu * p->pl, "modes %d,%d mass-orthogonal (%.2g kg)", j + 1, k + 1, m);
                SELF(fabs(Kjk[j][k]) < 1e-9 * Kjk[k][k] + 1e-9, "modes %d,%d stiffness-orthogonal (%.2g N/m)", j + 1,
                     k + 1, Kjk[j][k]);
            }
        }
    gsl_integration_workspace_free(ws);
    for (int j = 0; j < NM; j++) {
        omega[j] = sqrt(Kjk[j][j] / Mjj[j]);
        double want = kroot[j] * kroot[j] * sqrt(p->ej / (p->mu * pow(p->pl, 4)));
        /* tip normalization: int phi^2 = l/4 exactly (a property of the clamped-free shapes) */
        SELF(fabs(Mjj[j] - p->mu * p->pl / 4) < 1e-10 * Mjj[j], "M_%d = %.12g kg = mu l / 4", j + 1, Mjj[j]);
        SELF(fabs(omega[j] - want) < 1e-9 * want, "omega_%d = sqrt(K/M) = %.9f rad/s = k^2 sqrt(EJ/(mu l^4))", j + 1,
             omega[j]);
    }
}

/* ---- small vector helpers (own) ---- */
static void cross(const double a[3], const double b[3], double o[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}
static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
/* R (body -> world) of the quaternion (w, x, y, z), normalized here */
static void quat_R(const double *q0, double R[9])
{
    double n = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    double w = q0[0] / n, x = q0[1] / n, y = q0[2] / n, z = q0[3] / n;
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z); R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z); R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y); R[7] = 2 * (y * z + w * x); R[8] = 1 - 2 * (x * x + y * y);
}
static void mv(const double R[9], const double v[3], double o[3])
{
    for (int r = 0; r < 3; r++) o[r] = R[3 * r] * v[0] + R[3 * r + 1] * v[1] + R[3 * r + 2] * v[2];
}
static void mtv(const double R[9], const double v[3], double o[3])
{
    for (int r = 0; r < 3; r++) o[r] = R[r] * v[0] + R[3 + r] * v[1] + R[6 + r] * v[2];
}

/* ---- state layout ----
 * y[0..2] tug position, [3..5] tug velocity (world)
 * y[6..8] bus centre position, [9..11] its velocity (world)
 * y[12..15] quaternion (w, x, y, z), [16..18] omega (bus axes)
 * y[19..24] q (panel i mode j at 19 + NM i + j), [25..30] q'
 * y[31..33] int r_tug x F dt (for the angular momentum check)
 * y[34] thrust work int F . v_tug dt */
#define NY 35
#define IQ 19
#define IQD (IQ + NP * NM)

/* Tether: world force on the tug (the bus gets minus it at A), tension, l. */
static double tether(const par *p, const double *y, const double R[9], double f_tug[3], double *l_out)
{
    double aw[3], d[3];
    mv(R, p->att, aw);
    for (int k = 0; k < 3; k++) d[k] = y[k] - (y[6 + k] + aw[k]);
    double l = sqrt(dot(d, d)), T = l > p->l0 ? p->ct * (l - p->l0) : 0.0;
    for (int k = 0; k < 3; k++) f_tug[k] = -T * d[k] / l;
    if (l_out) *l_out = l;
    return T;
}

/* The debris's mass matrix M (ND x ND, row-major) and bias b (generalized
 * inertia forces not proportional to the accelerations), Kane's method over
 * the bus (rigid: m2, J2 at its centre) and the panels' mass points. Unknowns
 * x = (A = R^T a_centre, alpha = omega', q''). A mass point at s (bus axes)
 * has a = R [A + alpha x s + n phi.q'' + omega x (omega x s) + 2 omega x n phi.q'],
 * partial velocities (bus axes) [I, -[s]x, n phi]. */
static void debris_system(const par *p, const double *y, double *M, double *b)
{
    const double *w = y + 16, *q = y + IQ, *qd = y + IQD;
    memset(M, 0, sizeof(double) * ND * ND);
    memset(b, 0, sizeof(double) * ND);
    for (int k = 0; k < 3; k++) {
        M[ND * k + k] = p->m2;
        M[ND * (3 + k) + 3 + k] = p->J2[k];
    }
    double Jw[3] = {p->J2[0] * w[0], p->J2[1] * w[1], p->J2[2] * w[2]}, g[3];
    cross(w, Jw, g);
    for (int k = 0; k < 3; k++) b[3 + k] = g[k];
    for (int i = 0; i < NP; i++) {
        const double *n = p->bend[i];
        int c0 = 6 + NM * i;
        for (int e = 0; e < NG; e++) {
            double m = p->mu * wg[e], wd = 0, wv = 0, s[3], J[3][ND], beta[3], t1[3], t2[3];
            for (int j = 0; j < NM; j++) { wd += phig[j][e] * q[NM * i + j]; wv += phig[j][e] * qd[NM * i + j]; }
            for (int k = 0; k < 3; k++) s[k] = p->root[i][k] + p->span[i][k] * xg[e] + n[k] * wd;
            /* J = [I, -[s]x, n phi] (only this panel's mode columns are nonzero) */
            int cols[6 + NM];
            for (int c = 0; c < 6; c++) cols[c] = c;
            for (int j = 0; j < NM; j++) cols[6 + j] = c0 + j;
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < ND; c++) J[r][c] = 0;
            for (int r = 0; r < 3; r++) J[r][r] = 1;
            /* -[s]x alpha = alpha x s: column c is e_c x s */
            J[0][3] = 0;     J[0][4] = s[2];  J[0][5] = -s[1];
            J[1][3] = -s[2]; J[1][4] = 0;     J[1][5] = s[0];
            J[2][3] = s[1];  J[2][4] = -s[0]; J[2][5] = 0;
            for (int j = 0; j < NM; j++)
                for (int r = 0; r < 3; r++) J[r][c0 + j] = n[r] * phig[j][e];
            cross(w, s, t1); cross(w, t1, beta);
            cross(w, n, t2);
            for (int k = 0; k < 3; k++) beta[k] += 2 * wv * t2[k];
            for (int a = 0; a < 6 + NM; a++) {
                int ca = cols[a];
                b[ca] += m * (J[0][ca] * beta[0] + J[1][ca] * beta[1] + J[2][ca] * beta[2]);
                for (int c = 0; c < 6 + NM; c++) {
                    int cc = cols[c];
                    M[ND * ca + cc] += m * (J[0][ca] * J[0][cc] + J[1][ca] * J[1][cc] + J[2][ca] * J[2][cc]);
                }
            }
        }
    }
}

static long nrhs;
static long nrhs; /* right-hand-side evaluations (cost diagnostics) */
static int rhs(double t, const double *y, double *dy, void *vp)
{
    (void)t;
    nrhs++;
    const par *p = vp;
    double R[9], ft[3], Fb[3], tq[3], M[ND * ND], b[ND], x[ND];
    quat_R(y + 12, R);
    tether(p, y, R, ft, NULL);
    for (int k = 0; k < 3; k++) {
        dy[k] = y[3 + k];
        dy[3 + k] = (p->F[k] + ft[k]) / p->m1;
        dy[6 + k] = y[9 + k];
    }
    /* generalized active forces on the debris: -ft at A */
    double fb_w[3] = {-ft[0], -ft[1], -ft[2]};
    mtv(R, fb_w, Fb);
    cross(p->att, Fb, tq);
    debris_system(p, y, M, b);
    for (int k = 0; k < 3; k++) { x[k] = Fb[k] - b[k]; x[3 + k] = tq[k] - b[3 + k]; }
    for (int i = 0; i < NP; i++)
        for (int j = 0; j < NM; j++) {
            double f = 0;
            for (int k = 0; k < NM; k++) f -= Kjk[j][k] * y[IQ + NM * i + k];
            x[6 + NM * i + j] = f - b[6 + NM * i + j];
        }
    gsl_matrix_view Mv = gsl_matrix_view_array(M, ND, ND);
    gsl_vector_view xv = gsl_vector_view_array(x, ND);
    if (gsl_linalg_cholesky_decomp1(&Mv.matrix)) return GSL_EBADFUNC;
    gsl_linalg_cholesky_svx(&Mv.matrix, &xv.vector);
    /* a_centre = R A */
    mv(R, x, dy + 9);
    /* quaternion: q' = 1/2 q (0, omega) */
    const double *qq = y + 12, *w = y + 16;
    dy[12] = 0.5 * (-qq[1] * w[0] - qq[2] * w[1] - qq[3] * w[2]);
    dy[13] = 0.5 * (qq[0] * w[0] + qq[2] * w[2] - qq[3] * w[1]);
    dy[14] = 0.5 * (qq[0] * w[1] + qq[3] * w[0] - qq[1] * w[2]);
    dy[15] = 0.5 * (qq[0] * w[2] + qq[1] * w[1] - qq[2] * w[0]);
    for (int k = 0; k < 3; k++) dy[16 + k] = x[3 + k];
    for (int k = 0; k < NP * NM; k++) { dy[IQ + k] = y[IQD + k]; dy[IQD + k] = x[6 + k]; }
    cross(y, p->F, dy + 31);
    dy[34] = dot(p->F, y + 3);
    return GSL_SUCCESS;
}

/* ---- invariants ---- */
/* Linear momentum (world), angular momentum about the world origin, energy. */
static void invariants(const par *p, const double *y, double P[3], double H[3], double *E)
{
    double R[9], ft[3], l;
    quat_R(y + 12, R);
    const double *w = y + 16, *q = y + IQ, *qd = y + IQD;
    double Hb_c[3] = {p->J2[0] * w[0], p->J2[1] * w[1], p->J2[2] * w[2]}, Hw[3], t[3];
    double ke = 0.5 * p->m1 * dot(y + 3, y + 3) + 0.5 * p->m2 * dot(y + 9, y + 9) + 0.5 * dot(w, Hb_c);
    for (int k = 0; k < 3; k++) P[k] = p->m1 * y[3 + k] + p->m2 * y[9 + k];
    mv(R, Hb_c, Hw);
    cross(y, y + 3, t);
    for (int k = 0; k < 3; k++) H[k] = Hw[k] + p->m1 * t[k];
    cross(y + 6, y + 9, t);
    for (int k = 0; k < 3; k++) H[k] += p->m2 * t[k];
    double pe = 0;
    for (int i = 0; i < NP; i++) {
        const double *n = p->bend[i];
        for (int e = 0; e < NG; e++) {
            double m = p->mu * wg[e], wd = 0, wv = 0, s[3], u[3], vw[3], rw[3], sw[3];
            for (int j = 0; j < NM; j++) { wd += phig[j][e] * q[NM * i + j]; wv += phig[j][e] * qd[NM * i + j]; }
            for (int k = 0; k < 3; k++) s[k] = p->root[i][k] + p->span[i][k] * xg[e] + n[k] * wd;
            cross(w, s, u);
            for (int k = 0; k < 3; k++) u[k] += n[k] * wv;
            mv(R, u, vw);
            mv(R, s, sw);
            for (int k = 0; k < 3; k++) { vw[k] += y[9 + k]; rw[k] = y[6 + k] + sw[k]; }
            ke += 0.5 * m * dot(vw, vw);
            for (int k = 0; k < 3; k++) P[k] += m * vw[k];
            cross(rw, vw, t);
            for (int k = 0; k < 3; k++) H[k] += m * t[k];
        }
        for (int j = 0; j < NM; j++)
            for (int k = 0; k < NM; k++) pe += 0.5 * Kjk[j][k] * q[NM * i + j] * q[NM * i + k];
    }
    double T = tether(p, y, R, ft, &l);
    (void)T;
    if (l > p->l0) pe += 0.5 * p->ct * (l - p->l0) * (l - p->l0);
    *E = ke + pe;
}

/* ---- mass-matrix eigen-checks against closed forms ---- */
/* Generalized eigenproblem K x = w^2 M x of the linearized debris (no tether,
 * no spin) with bus mass mb and inertia Jb; returns the ascending omegas. */
static void linear_omegas(const par *p0, double mb, double Jb, int np, double *om, int *nom)
{
    par p = *p0;
    p.m2 = mb; p.J2[0] = p.J2[1] = p.J2[2] = Jb;
    double y[NY] = {0}, M[ND * ND], b[ND], K[ND * ND] = {0};
    y[12] = 1;
    debris_system(&p, y, M, b);
    int nd = 6 + np * NM;
    for (int i = 0; i < np; i++)
        for (int j = 0; j < NM; j++)
            for (int k = 0; k < NM; k++) K[ND * (6 + NM * i + j) + 6 + NM * i + k] = Kjk[j][k];
    gsl_matrix *A = gsl_matrix_alloc(nd, nd), *B = gsl_matrix_alloc(nd, nd);
    for (int r = 0; r < nd; r++)
        for (int c = 0; c < nd; c++) {
            gsl_matrix_set(A, r, c, K[ND * r + c]);
            gsl_matrix_set(B, r, c, M[ND * r + c]);
        }
    gsl_vector *ev = gsl_vector_alloc(nd);
    gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc(nd);
    gsl_eigen_gensymm(A, B, ev, ws);
    gsl_sort_vector(ev);
    *nom = 0;
    for (int i = 0; i < nd; i++)
        if (gsl_vector_get(ev, i) > 1e-9) om[(*nom)++] = sqrt(gsl_vector_get(ev, i));
    gsl_eigen_gensymm_free(ws);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    gsl_matrix_free(B);
}

static void eigen_checks(const par *p)
{
    double om[ND];
    int n;
    /* fixed base: a bus of 1e12 kg, 1e12 kg m^2 -> the cantilever's own omegas (each twice) */
    linear_omegas(p, 1e12, 1e12, NP, om, &n);
    SELF(n == NP * NM && fabs(om[0] - omega[0]) < 1e-7 * omega[0] && fabs(om[NP * NM - 1] - omega[NM - 1]) < 1e-7 * omega[NM - 1],
         "fixed base eigenfrequencies %.7f .. %.7f rad/s = omega_1, omega_3", om[0], om[n - 1]);
    /* translating free host, rotation locked (J = 1e12 kg m^2): the panels bend along z, so
     * their anti-phase modes leave the host still (omega_1 exactly) and the in-phase modes
     * solve the free host's frequency equation M_h = sum_j 2 L_j^2 w^2 / (M_j (w^2 - w_j^2))
     * (M_h = bus + both panels, L_j = mu int phi_j): the closed form that, with one mode,
     * is omega_1 / sqrt(1 - 2 m_eff / M_h) */
    double L[NM], mh = p->m2 + NP * p->mu * p->pl;
    for (int j = 0; j < NM; j++) {
        L[j] = 0;
        for (int g = 0; g < NG; g++) L[j] += p->mu * wg[g] * phig[j][g];
    }
    linear_omegas(p, p->m2, 1e12, NP, om, &n);
    double res[2];
    for (int i = 0; i < 2; i++) {
        double w = om[i];
        res[i] = mh;
        for (int j = 0; j < NM; j++) res[i] -= 2 * L[j] * L[j] / Mjj[j] * w * w / (w * w - omega[j] * omega[j]);
    }
    int in = fabs(res[0]) < fabs(res[1]) ? 0 : 1;
    SELF(fabs(res[in]) < 1e-6 * mh, "free host (rotation locked): in-phase omega %.7f rad/s solves the frequency equation (residual %.2g kg)",
         om[in], res[in]);
    SELF(fabs(om[1 - in] - omega[0]) < 1e-7 * omega[0], "free host: the anti-phase mode stays at omega_1 (%.7f rad/s)", om[1 - in]);
}

/* ---- the run ---- */
typedef struct sample { double t, tip[NP], T, phi, w[3], x[3], tug[3]; } sample;

static void outputs(const par *p, const double *y, double t, sample *s)
{
    double R[9], ft[3], l, aw[3], d[3], xb[3];
    quat_R(y + 12, R);
    s->t = t;
    for (int i = 0; i < NP; i++) {
        s->tip[i] = 0;
        for (int j = 0; j < NM; j++) s->tip[i] += y[IQ + NM * i + j] * phi(j, p->pl);
    }
    s->T = tether(p, y, R, ft, &l);
    mv(R, p->att, aw);
    for (int k = 0; k < 3; k++) d[k] = y[k] - y[6 + k] - aw[k];
    xb[0] = R[0]; xb[1] = R[3]; xb[2] = R[6];
    double c = dot(d, xb) / sqrt(dot(d, d));
    s->phi = acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / M_PI;
    mv(R, y + 16, s->w);
    for (int k = 0; k < 3; k++) { s->x[k] = y[6 + k]; s->tug[k] = y[k]; }
}

static sample *run(const par *p, double dur, double dts, double tol, int *ns, int verbose)
{
    double y[NY] = {0};
    for (int k = 0; k < 3; k++) y[16 + k] = p->spin[k];
    y[12] = 1;
    double aw[3];
    memcpy(aw, p->att, sizeof aw); /* R = I at t = 0 */
    y[0] = aw[0] + p->l0; y[1] = aw[1]; y[2] = aw[2]; /* l(0) = l0 along x (docs/model.md §1) */
    gsl_odeiv2_system sys = {rhs, NULL, NY, (void *)p};
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, tol, tol);
    int n = (int)(dur / dts + 0.5);
    sample *out = malloc((size_t)(n + 1) * sizeof *out);
    double P0[3], H0[3], E0, t = 0, dP = 0, dH = 0, dE = 0, Wmax = 0, qn = 0;
    invariants(p, y, P0, H0, &E0);
    outputs(p, y, 0, &out[0]);
    for (int i = 1; i <= n; i++) {
        double ti = i * dts;
        int st = gsl_odeiv2_driver_apply(drv, &t, ti, y);
        if (st != GSL_SUCCESS) { printf("rk8pd failed at t = %g: %d\n", t, st); exit(1); }
        outputs(p, y, ti, &out[i]);
        double P[3], H[3], E;
        invariants(p, y, P, H, &E);
        double a = 0, c = 0;
        for (int k = 0; k < 3; k++) {
            a += pow(P[k] - P0[k] - p->F[k] * ti, 2);
            c += pow(H[k] - H0[k] - y[31 + k], 2);
        }
        double Ft = sqrt(dot(p->F, p->F)) * ti;
        if (sqrt(a) / Ft > dP) dP = sqrt(a) / Ft;
        if (sqrt(c) > dH) dH = sqrt(c);
        if (fabs(E - E0 - y[34]) > dE) dE = fabs(E - E0 - y[34]);
        if (y[34] > Wmax) Wmax = y[34];
        double qq = sqrt(y[12] * y[12] + y[13] * y[13] + y[14] * y[14] + y[15] * y[15]);
        if (fabs(qq - 1) > qn) qn = fabs(qq - 1);
    }
    if (verbose) {
        /* invariants: tolerances far above rk8pd's error at tol and far below any
         * physics a wrong term would change (e.g. a dropped Coriolis term moves E by ~1e-3 J) */
        SELF(dP < 1e-9, "linear momentum: max |P - P0 - F t| / |F t| = %.2g", dP);
        SELF(dH < 1e-9 * sqrt(dot(p->F, p->F)) * 50 * dur, "angular momentum about O: max |H - H0 - int r x F| = %.2g N m s", dH);
        SELF(dE < 1e-9 * Wmax, "energy: max |E - E0 - W| = %.2g J (W up to %.4g J)", dE, Wmax);
        SELF(qn < 1e-9, "quaternion norm drift %.2g", qn);
        printf("info: rk8pd at tol %.0e: %ld right-hand-side evaluations\n", tol, nrhs);
    }
    gsl_odeiv2_driver_free(drv);
    *ns = n + 1;
    return out;
}

/* ---- comparison with flexode ---- */
typedef struct csv { int n, nc; char names[64][32]; double *v; } csv;

static int csv_read(const char *path, csv *c)
{
    FILE *f = fopen(path, "r");
    if (!f) { printf("cannot open %s\n", path); return -1; }
    char line[16384];
    if (!fgets(line, sizeof line, f)) { fclose(f); return -1; }
    c->nc = 0;
    for (char *tok = strtok(line, ",\n"); tok && c->nc < 64; tok = strtok(NULL, ",\n"))
        snprintf(c->names[c->nc++], 32, "%s", tok);
    int cap = 1024;
    c->v = malloc((size_t)cap * c->nc * sizeof *c->v);
    c->n = 0;
    while (fgets(line, sizeof line, f)) {
        if (c->n == cap) { cap *= 2; c->v = realloc(c->v, (size_t)cap * c->nc * sizeof *c->v); }
        char *s = line;
        for (int k = 0; k < c->nc; k++) {
            char *e;
            c->v[(size_t)c->n * c->nc + k] = strtod(s, &e);
            s = *e == ',' ? e + 1 : e;
        }
        c->n++;
    }
    fclose(f);
    return 0;
}

static int col(const csv *c, const char *name)
{
    for (int k = 0; k < c->nc; k++)
        if (!strcmp(c->names[k], name)) return k;
    printf("column %s missing\n", name);
    exit(1);
}

/* value of column k of c at time t (rows on the sample grid; linear between rows) */
static double at(const csv *c, int k, double t)
{
    int kt = col(c, "t");
    for (int i = 1; i < c->n; i++) {
        double t0 = c->v[(size_t)(i - 1) * c->nc + kt], t1 = c->v[(size_t)i * c->nc + kt];
        if (t1 >= t - 1e-9) {
            double a = (t - t0) / (t1 - t0), y0 = c->v[(size_t)(i - 1) * c->nc + k], y1 = c->v[(size_t)i * c->nc + k];
            return y0 + (a < 0 ? 0 : a > 1 ? 1 : a) * (y1 - y0);
        }
    }
    return c->v[(size_t)(c->n - 1) * c->nc + k];
}

enum { S_TIP1, S_TIP2, S_T, S_PHI, S_WX, S_WY, S_WZ, S_Z, NSIG };
static const char *const sig_col[NSIG] = {"tip1", "tip2", "tension", "phi_deg", "wx", "wy", "wz", "z"};
static double sig_ref(const sample *s, int k)
{
    switch (k) {
    case S_TIP1: return s->tip[0];
    case S_TIP2: return s->tip[1];
    case S_T: return s->T;
    case S_PHI: return s->phi;
    case S_WX: return s->w[0];
    case S_WY: return s->w[1];
    case S_WZ: return s->w[2];
    default: return s->x[2];
    }
}

/* Per signal: max over the run of |flexode - reference| / amplitude (max - min
 * of the reference signal). Returns the number of failures. Why these bounds
 * (docs/verification.md, "The independent reference"): flexode's step is
 * first order, e(h) ~ C h, so e(h) = 2 d(h, h/2) where d(h, h/2) is the
 * measured difference of flexode's own h and h/2 runs; we allow 2.5 d(h, h/2)
 * + 2e-4 (the reference's own error is ~1e-7 of the amplitude, tolerance
 * 1e-11 vs 1e-13; 2e-4 also covers linear interpolation of the h/2 run at the
 * sample times), never more than `cap` (1 % of the amplitude). And flexode must
 * converge to the reference, not elsewhere: the h/2 run's deviation must be at
 * most 0.75 of the h run's (first order: 0.5) + 2e-4. A wrong term in flexode
 * moves its limit away from the reference and fails the first bound; an O(h)
 * error that is too large fails the cap; one that converges elsewhere fails
 * the second. */
static int compare(const sample *ref, int ns, const char *f1, const char *f2, double cap, int caseno)
{
    csv a, b;
    if (csv_read(f1, &a) || csv_read(f2, &b)) return 1;
    int bad = 0;
    printf("case %d: signal   amplitude  max|h-ref|/amp  max|h-h/2|/amp    bound  max|h/2-ref|/amp\n", caseno);
    for (int k = 0; k < NSIG; k++) {
        int ca = col(&a, sig_col[k]), cb = col(&b, sig_col[k]);
        double lo = INFINITY, hi = -INFINITY, d1 = 0, d12 = 0, d2 = 0;
        for (int i = 0; i < ns; i++) {
            double r = sig_ref(&ref[i], k);
            if (r < lo) lo = r;
            if (r > hi) hi = r;
        }
        double amp = hi - lo;
        for (int i = 0; i < ns; i++) {
            double t = ref[i].t, r = sig_ref(&ref[i], k), va = at(&a, ca, t), vb = at(&b, cb, t);
            if (!(fabs(va - r) <= d1)) d1 = fabs(va - r); /* NaN sticks */
            if (!(fabs(va - vb) <= d12)) d12 = fabs(va - vb);
            if (!(fabs(vb - r) <= d2)) d2 = fabs(vb - r);
        }
        d1 /= amp; d12 /= amp; d2 /= amp;
        double bound = fmin(2.5 * d12 + 2e-4, cap);
        int ok = d1 <= bound && d2 <= 0.75 * d1 + 2e-4 && amp > 0;
        bad += !ok;
        printf("%s %-8s %11.6g %15.4g %15.4g %8.4g %17.4g\n", ok ? "ok  " : "FAIL", sig_col[k], amp, d1, d12, bound, d2);
    }
    free(a.v); free(b.v);
    return bad;
}

int main(int argc, char **argv)
{
    int c = 1;
    double dur = 100, tol = 1e-11, cap = 0.01;
    const char *out = NULL, *cmp1 = NULL, *cmp2 = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--case") && i + 1 < argc) c = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc) dur = atof(argv[++i]);
        else if (!strcmp(argv[i], "--tol") && i + 1 < argc) tol = atof(argv[++i]);
        else if (!strcmp(argv[i], "--cap") && i + 1 < argc) cap = atof(argv[++i]);
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--compare") && i + 2 < argc) { cmp1 = argv[++i]; cmp2 = argv[++i]; }
        else { fprintf(stderr, "tow_ref: unknown argument %s\n", argv[i]); return 2; }
    }
    if (c < 1 || c > 3) { fprintf(stderr, "tow_ref: --case %d: must be 1, 2 or 3\n", c); return 2; }
    gsl_set_error_handler_off();
    par p;
    par_case(&p, c);
    beam_setup(&p);
    eigen_checks(&p);
    int ns;
    sample *s = run(&p, dur, 0.02, tol, &ns, 1);
    if (out) {
        FILE *f = fopen(out, "w");
        if (!f) { fprintf(stderr, "tow_ref: --out %s: cannot write\n", out); return 2; }
        fprintf(f, "t,tip1,tip2,tension,phi_deg,wx,wy,wz,x,y,z,tug_x,tug_y,tug_z\n");
        for (int i = 0; i < ns; i++)
            fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s[i].t,
                    s[i].tip[0], s[i].tip[1], s[i].T, s[i].phi, s[i].w[0], s[i].w[1], s[i].w[2], s[i].x[0], s[i].x[1],
                    s[i].x[2], s[i].tug[0], s[i].tug[1], s[i].tug[2]);
        fclose(f);
    }
    double sT = 0, mt[NP] = {0};
    int nT = 0;
    for (int i = 0; i < ns; i++) {
        if (s[i].t >= 20 - 1e-9 && s[i].t <= 100 + 1e-9) { sT += s[i].T; nT++; }
        for (int k = 0; k < NP; k++) mt[k] = fmax(mt[k], fabs(s[i].tip[k]));
    }
    printf("info: case %d: mean tension 20-100 s %.6f N (%d samples), max |tip| %.6g / %.6g m\n", c, nT ? sT / nT : NAN, nT,
           mt[0], mt[1]);
    int bad = 0;
    if (cmp1) bad = compare(s, ns, cmp1, cmp2, cap, c);
    free(s);
    printf("%d self-check failures, %d signals out of bound\n", fails, bad);
    return fails || bad ? 1 : 0;
}
