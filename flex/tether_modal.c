/* flex/tether_modal.c — the string-mode tether (docs/model.md §3): the massless
 * axial spring plus n transverse string modes in the two planes normal to the
 * chord A -> B.
 *
 * Design note. The transverse displacement from the chord is
 * eta(x) = sum_n phi_n(x) tau_n, phi_n = sqrt(2/(rho_s l)) sin(n pi x / l)
 * (mass-normalized), with each tau_n a world vector kept normal to the chord
 * (after every step its axial part is removed: the modes turn with the chord).
 * rho_s = rho l0 / l is the stretched density, so rho_s l = m_t (the tether's
 * mass) and the shapes' scale never changes. Each mode obeys
 *   tau_n'' + 2 zeta w_n tau_n' + w_n^2 tau_n = Q_n,  w_n = (n pi / l) sqrt(T / rho_s),
 * forced by the chord's motion: a chord point at s = x/l accelerates with
 * (1 - s) A'' + s B'', so Q_n = -int rho phi_n [(1 - s) A'' + s B'']_perp dx
 * = -sqrt(m_t) (alpha_n A'' + beta_n B'')_perp, with alpha_n, beta_n computed
 * by Gauss-Legendre quadrature of the shapes. A'' and B'' are the actual
 * accelerations of the attachment points over the step (finite differences of
 * their velocities before and after ODE's step), so the modes advance in
 * advance(), by symplectic Euler like ODE, sub-stepped when w_n h > 0.5.
 * The tension comes from the arc length, l_arc = l + 1/2 int eta'^2 dx
 * = l + sum (n pi)^2 |tau_n|^2 / (2 m_t l): T = ct (l_arc - l0) + dt l'
 * (tension only); then dV/dtau_n = w_n^2 tau_n, so the strain energy
 * 1/2 ct (l_arc - l0)^2 holds the string's 1/2 int T eta'^2. The string pulls
 * the ends along its tangents: F_A = T (e + eta'(0)), F_B = -T (e + eta'(l)).
 *
 * What the audit counts: energy = strain + 1/2 sum |tau_n'|^2 + the cross term
 * int rho v_chord . eta' dx (the modes' share of the string's kinetic energy);
 * momentum = sum L_n tau_n' (L_n = int rho phi_n dx). The chord's own mass is
 * not in the model (the axial spring is massless), so dP/dt = F holds up to
 * the inertial forcing sum L_n Q_n, bounded by m_t |a_perp|. */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_integration.h>

#include "flex.h"

#define MAX_STRING_MODES 64
#define MAX_WH 0.5 /* w_n h per (sub-)step */

typedef struct modal_tether {
    fx_tether t;
    int nm;                            /* modes per plane */
    double mt;                         /* kg, tether mass rho l0 */
    double alpha[MAX_STRING_MODES];    /* sqrt2 int_0^1 sin(n pi s) (1 - s) ds */
    double beta[MAX_STRING_MODES];     /* sqrt2 int_0^1 sin(n pi s) s ds */
    double tau[MAX_STRING_MODES][3];   /* kg^1/2 m, modal amplitudes (world, normal to the chord) */
    double taud[MAX_STRING_MODES][3];  /* their rates */
    double va[3], vb[3];               /* m/s, attachment point velocities at the last advance */
    double T;                          /* N, tension at the last apply */
} modal_tether;

double fx_string_phi(int n, double s, double rho, double l)
{
    return sqrt(2.0 / (rho * l)) * sin(n * M_PI * s);
}

/* ---- shapes and integrals ---- */

typedef struct shape_ctx { int n; int weight; } shape_ctx; /* weight 0: 1 - s, 1: s */

static double forcing_integrand(double s, void *p)
{
    const shape_ctx *c = p;
    return M_SQRT2 * sin(c->n * M_PI * s) * (c->weight ? s : 1.0 - s);
}

static int compute_integrals(modal_tether *M)
{
    gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc(4 * M->nm + 32);
    if (!tab) return FX_ENOMEM;
    for (int n = 1; n <= M->nm; n++) {
        shape_ctx c = {n, 0};
        gsl_function F = {forcing_integrand, &c};
        M->alpha[n - 1] = gsl_integration_glfixed(&F, 0, 1, tab);
        c.weight = 1;
        M->beta[n - 1] = gsl_integration_glfixed(&F, 0, 1, tab);
    }
    gsl_integration_glfixed_table_free(tab);
    return FX_OK;
}

/* ---- kinematics ---- */

typedef struct chord {
    double A[3], B[3], vA[3], vB[3];
    double e[3];   /* unit A -> B */
    double l;      /* m */
} chord;

static void read_chord(const modal_tether *M, chord *c)
{
    const fx_tether *t = &M->t;
    double d[3];
    fx_body_point_w(t->a, t->pa_g, c->A);
    fx_body_point_w(t->b, t->pb_g, c->B);
    fx_body_point_vel_w(t->a, t->pa_g, c->vA);
    fx_body_point_vel_w(t->b, t->pb_g, c->vB);
    fx_v3_sub(d, c->B, c->A);
    c->l = fx_v3_norm(d);
    if (c->l > 0) fx_v3_scale(c->e, d, 1.0 / c->l);
    else fx_v3_set(c->e, 1, 0, 0);
}

static void perp(double v[3], const double e[3])
{
    fx_v3_axpy(v, -fx_v3_dot(v, e), e);
}

/* eta(s) and, with the derivative's scale, the slopes eta'(0), eta'(l). */
static void eta_at(const modal_tether *M, double s, double out[3])
{
    double g = sqrt(2.0 / M->mt);
    fx_v3_set(out, 0, 0, 0);
    for (int n = 1; n <= M->nm; n++) fx_v3_axpy(out, g * sin(n * M_PI * s), M->tau[n - 1]);
}

static void end_slopes(const modal_tether *M, double l, double s0[3], double s1[3])
{
    double g = sqrt(2.0 / M->mt) * M_PI / l;
    fx_v3_set(s0, 0, 0, 0);
    fx_v3_set(s1, 0, 0, 0);
    for (int n = 1; n <= M->nm; n++) {
        fx_v3_axpy(s0, g * n, M->tau[n - 1]);
        fx_v3_axpy(s1, g * n * (n % 2 ? -1.0 : 1.0), M->tau[n - 1]);
    }
}

static double arc_length(const modal_tether *M, double l)
{
    double s = 0;
    for (int n = 1; n <= M->nm; n++) s += (double)n * n * fx_v3_dot(M->tau[n - 1], M->tau[n - 1]);
    return l + M_PI * M_PI * s / (2.0 * M->mt * l);
}

static double tension_of(const modal_tether *M, const chord *c)
{
    const fx_tether_params *p = &M->t.p;
    double x = arc_length(M, c->l) - p->l0;
    if (!(x > 0)) return 0.0;
    double dv[3];
    fx_v3_sub(dv, c->vB, c->vA);
    double T = p->ct * x + p->dt * fx_v3_dot(dv, c->e);
    return T > 0 ? T : 0.0;
}

/* w_n^2 = (n pi / l)^2 T l / m_t */
static double omega2(const modal_tether *M, int n, double T, double l)
{
    double k = n * M_PI / l;
    return k * k * T * l / M->mt;
}

/* ---- element callbacks ---- */

static int mt_apply(fx_elem *e, fx_world *w)
{
    modal_tether *M = (modal_tether *)e;
    fx_tether *t = &M->t;
    chord c;
    read_chord(M, &c);
    double T = tension_of(M, &c), s0[3], s1[3], fa[3], fb[3], mid[3];
    end_slopes(M, c.l, s0, s1);
    for (int k = 0; k < 3; k++) { fa[k] = T * (c.e[k] + s0[k]); fb[k] = -T * (c.e[k] + s1[k]); }
    M->T = T;
    t->length = c.l;
    t->tension_a = fx_v3_norm(fa);
    t->tension_b = fx_v3_norm(fb);
    eta_at(M, 0.5, mid);
    fx_v3_copy(t->midspan_w, mid);
    t->midspan = fx_v3_norm(mid);
    fx_tether_update_slack(t, w, T <= 0);
    if (T > 0) {
        fx_body_add_force_at(t->a, fa, t->pa_g);
        fx_body_add_force_at(t->b, fb, t->pb_g);
    }
    (void)w;
    return FX_OK;
}

/* tau'' = Q - w^2 tau - 2 zeta w tau' over one (sub-)step, symplectic Euler. */
static void mode_step(modal_tether *M, int n, const double Q[3], double w2, double h)
{
    double z = 2.0 * M->t.p.zeta * sqrt(w2);
    double *q = M->tau[n - 1], *qd = M->taud[n - 1];
    for (int k = 0; k < 3; k++) {
        qd[k] += h * (Q[k] - w2 * q[k] - z * qd[k]);
        q[k] += h * qd[k];
    }
}

static int mt_advance(fx_elem *e, fx_world *w, double h)
{
    modal_tether *M = (modal_tether *)e;
    chord c;
    read_chord(M, &c);
    double aA[3], aB[3], sq = sqrt(M->mt);
    for (int k = 0; k < 3; k++) { aA[k] = (c.vA[k] - M->va[k]) / h; aB[k] = (c.vB[k] - M->vb[k]) / h; }
    fx_v3_copy(M->va, c.vA);
    fx_v3_copy(M->vb, c.vB);
    double T = tension_of(M, &c), w2max = omega2(M, M->nm, T, c.l);
    int ns = (int)ceil(sqrt(w2max) * h / MAX_WH);
    if (ns < 1) ns = 1;
    if (ns > 100000)
        return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: tension %.6g N is too high for the string modes",
                       w->steps, w->t, e->name, T);
    for (int n = 1; n <= M->nm; n++) {
        double Q[3], w2 = omega2(M, n, T, c.l);
        for (int k = 0; k < 3; k++) Q[k] = -sq * (M->alpha[n - 1] * aA[k] + M->beta[n - 1] * aB[k]);
        perp(Q, c.e);
        for (int j = 0; j < ns; j++) mode_step(M, n, Q, w2, h / ns);
        perp(M->tau[n - 1], c.e);
        perp(M->taud[n - 1], c.e);
        if (!isfinite(M->tau[n - 1][0] + M->tau[n - 1][1] + M->tau[n - 1][2]))
            return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: mode %d is not finite",
                           w->steps, w->t, e->name, n);
    }
    return FX_OK;
}

static double mt_energy(const fx_elem *e)
{
    const modal_tether *M = (const modal_tether *)e;
    chord c;
    read_chord(M, &c);
    double x = arc_length(M, c.l) - M->t.p.l0, E = x > 0 ? 0.5 * M->t.p.ct * x * x : 0.0, sq = sqrt(M->mt);
    for (int n = 1; n <= M->nm; n++) {
        const double *qd = M->taud[n - 1];
        double vc[3];
        for (int k = 0; k < 3; k++) vc[k] = M->alpha[n - 1] * c.vA[k] + M->beta[n - 1] * c.vB[k];
        E += 0.5 * fx_v3_dot(qd, qd) + sq * fx_v3_dot(vc, qd);
    }
    return E;
}

static void mt_momentum(const fx_elem *e, double p[3])
{
    const modal_tether *M = (const modal_tether *)e;
    double sq = sqrt(M->mt);
    fx_v3_set(p, 0, 0, 0);
    for (int n = 1; n <= M->nm; n++) fx_v3_axpy(p, sq * (M->alpha[n - 1] + M->beta[n - 1]), M->taud[n - 1]);
}

static void mt_draw(const fx_elem *e, fx_draw *out)
{
    const modal_tether *M = (const modal_tether *)e;
    double pts[3 * (4 * MAX_STRING_MODES + 1)];
    if (!out->polyline) return;
    chord c;
    read_chord(M, &c);
    int np = 4 * M->nm + 1;
    if (np < 17) np = 17;
    if (np > 4 * MAX_STRING_MODES + 1) np = 4 * MAX_STRING_MODES + 1;
    for (int j = 0; j < np; j++) {
        double s = (double)j / (np - 1), eta[3], *q = pts + 3 * j;
        eta_at(M, s, eta);
        for (int k = 0; k < 3; k++) q[k] = c.A[k] + s * (c.B[k] - c.A[k]) + eta[k];
    }
    out->polyline(out->ctx, pts, np, M->t.slack ? NAN : M->t.tension_b);
}

static const fx_elem_ops modal_tether_ops = {
    .kind = "tether_modal",
    .pass = 0,
    .apply = mt_apply,
    .advance = mt_advance,
    .energy = mt_energy,
    .momentum = mt_momentum,
    .draw = mt_draw,
};

fx_elem *fx_tether_modal_create(const fx_tether_params *p, fx_body *a, const double pa_g[3], fx_body *b,
                                const double pb_g[3], fx_err *err)
{
    if (p->modes < 1 || p->modes > MAX_STRING_MODES) {
        fx_errf(err, FX_EINPUT, "tether.modes = %d: must be 1..%d", p->modes, MAX_STRING_MODES);
        return NULL;
    }
    if (!(p->density > 0) || !isfinite(p->density)) {
        fx_errf(err, FX_EINPUT, "tether.density = %g: must be > 0 (kg/m) for the modal tether", p->density);
        return NULL;
    }
    if (!(p->zeta >= 0) || !isfinite(p->zeta)) {
        fx_errf(err, FX_EINPUT, "tether.zeta = %g: must be >= 0", p->zeta);
        return NULL;
    }
    modal_tether *M = calloc(1, sizeof *M);
    if (!M) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    fx_tether_init(&M->t, &modal_tether_ops, p, a, pa_g, b, pb_g);
    M->nm = p->modes;
    M->mt = p->density * p->l0;
    if (compute_integrals(M)) { free(M); fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    fx_body_point_vel_w(a, pa_g, M->va);
    fx_body_point_vel_w(b, pb_g, M->vb);
    return &M->t.base;
}

/* ---- initial conditions and read-outs ---- */

void fx_modal_tether_set(fx_elem *e, int n, const double tau[3], const double taud[3])
{
    modal_tether *M = (modal_tether *)e;
    if (n < 1 || n > M->nm) return;
    chord c;
    read_chord(M, &c);
    fx_v3_copy(M->tau[n - 1], tau);
    fx_v3_copy(M->taud[n - 1], taud);
    perp(M->tau[n - 1], c.e);
    perp(M->taud[n - 1], c.e);
}

typedef struct proj_ctx {
    void (*eta)(double s, double out[3], void *ctx);
    void *ctx;
    int n, k;
} proj_ctx;

static double proj_integrand(double s, void *p)
{
    const proj_ctx *c = p;
    double v[3];
    c->eta(s, v, c->ctx);
    return sin(c->n * M_PI * s) * v[c->k];
}

/* tau_n = int rho phi_n eta dx = sqrt(2 m_t) int_0^1 sin(n pi s) eta(s) ds */
void fx_modal_tether_project(fx_elem *e, void (*eta)(double s, double out[3], void *ctx), void *ctx)
{
    modal_tether *M = (modal_tether *)e;
    gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc(512);
    if (!tab) return;
    for (int n = 1; n <= M->nm; n++) {
        double tau[3], zero[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++) {
            proj_ctx c = {eta, ctx, n, k};
            gsl_function F = {proj_integrand, &c};
            tau[k] = sqrt(2.0 * M->mt) * gsl_integration_glfixed(&F, 0, 1, tab);
        }
        fx_modal_tether_set(e, n, tau, zero);
    }
    gsl_integration_glfixed_table_free(tab);
}

double fx_modal_tether_omega(const fx_elem *e, int n)
{
    const modal_tether *M = (const modal_tether *)e;
    chord c;
    read_chord(M, &c);
    return sqrt(omega2(M, n, tension_of(M, &c), c.l));
}

void fx_modal_tether_eta(const fx_elem *e, double s, double out[3])
{
    eta_at((const modal_tether *)e, s, out);
}
