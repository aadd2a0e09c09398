/* tests/fidelity/test_tether_freq.c — transverse frequencies of the lumped
 * and modal tethers under a fixed tension (docs/model.md §3 oracles). The ends
 * are bodies of 1e12 kg (fixed for all purposes) 50 m + T/ct apart, so every
 * segment carries T = 17.14 N, the tow's mean tension (docs/model.md §1). */
#include "util.h"

#define T_FIX 17.14 /* N, docs/model.md §1: F m2 / (m1 + m2) */

/* Runs the rig h = 1 ms for `dur` s recording z at node / point, returns the frequency. */
static double ring(rig *r, int node, double s_modal, double dur)
{
    int n = (int)(dur / r->w->h + 0.5);
    double *z = malloc((size_t)n * sizeof *z);
    for (int k = 0; k < n; k++) {
        fx_world_step(r->w);
        double p[3];
        if (node >= 0) fx_lumped_node(r->e, node, p, NULL);
        else fx_modal_tether_eta(r->e, s_modal, p);
        z[k] = p[2];
    }
    double w = test_freq(z, n, r->w->h);
    free(z);
    return w;
}

/* Lumped: node i starts at z = A sin(n pi i / N), at rest. */
static void lumped_mode(int N, int n, int scheme)
{
    fx_tether_params p = rig_params(N, 1);
    p.scheme = scheme;
    double l = p.l0 + T_FIX / p.ct, A = 1e-3;
    rig r = rig_make("lumped", &p, 1e12, 1e12, l, 1e-3);
    for (int i = 1; i < N; i++) {
        double pos[3] = {l * i / N, 0, A * sin(n * M_PI * i / N)}, v[3] = {0, 0, 0};
        fx_lumped_set_node(r.e, i, pos, v);
    }
    double c = sqrt(T_FIX / (p.density * p.l0 / l)); /* rho_s: the stretched density */
    double want = 2 * c * N / l * sin(n * M_PI / (2.0 * N));
    int probe = (int)(N / (2.0 * n) + 0.5);
    double got = ring(&r, probe, 0, 12 * 2 * M_PI / want);
    char what[80];
    static const char *const names[4] = {"auto", "explicit", "implicit", "genalpha"};
    snprintf(what, sizeof what, "lumped %s N=%d n=%d omega", names[scheme], N, n);
    /* docs/model.md §3: omega_n,N = 2 (c N / l) sin(n pi / 2N); the oracle allows 0.5 % */
    CHECK_NEAR(got, want, 0.005 * want, what);
    rig_free(&r);
}

/* Modal: mode n alone, tau_n = A sqrt(m_t / 2) (tip of eta = A sin(n pi s)). */
static void modal_mode(int n, int nm)
{
    fx_tether_params p = rig_params(1, nm);
    double l = p.l0 + T_FIX / p.ct, A = 1e-3, zero[3] = {0, 0, 0};
    rig r = rig_make("modal", &p, 1e12, 1e12, l, 1e-3);
    double tau[3] = {0, 0, A * sqrt(p.density * p.l0 / 2)};
    fx_modal_tether_set(r.e, n, tau, zero);
    double rho_s = p.density * p.l0 / l, want = n * M_PI / l * sqrt(T_FIX / rho_s);
    double got = ring(&r, -1, 0.5 / n, 12 * 2 * M_PI / want);
    char what[80];
    snprintf(what, sizeof what, "modal n=%d of %d omega", n, nm);
    /* docs/model.md §3: omega_n = (n pi / l) sqrt(T / rho); the oracle allows 0.5 % */
    CHECK_NEAR(got, want, 0.005 * want, what);
    rig_free(&r);
}

/* Modal, large amplitude: the string's stretch raises its tension,
 * T = T0 + ct (l_arc - l) with l_arc - l = pi^2 tau^2 / (2 m_t l) (docs/model.md §3),
 * so mode 1 obeys the Duffing (Kirchhoff-Carrier) equation
 * tau'' + w0^2 (1 + kappa tau^2) tau = 0, kappa = ct pi^2 / (2 m_t l T0), whose
 * frequency at amplitude a is w0 (1 + 3/8 e - 21/256 e^2), e = kappa a^2
 * (Lindstedt-Poincare to second order; the next term is O(e^3) = 1e-3 x 4 %).
 * A 5 cm mid-span amplitude under the tow's 17.14 N and case 1's ct gives
 * e = 0.112, a 4.1 % shift: the test checks the tension-amplitude coupling the
 * element computes, not only the small-amplitude formula it integrates; 0.1 %. */
static void modal_kirchhoff(void)
{
    fx_tether_params p = rig_params(1, 1);
    double l = p.l0 + T_FIX / p.ct, A = 0.05, mt = p.density * p.l0, zero[3] = {0, 0, 0};
    rig r = rig_make("modal", &p, 1e12, 1e12, l, 1e-3);
    double tau[3] = {0, 0, A * sqrt(mt / 2)};
    fx_modal_tether_set(r.e, 1, tau, zero);
    double w0 = M_PI / l * sqrt(T_FIX * l / mt), e = p.ct * M_PI * M_PI * A * A / (4 * l * T_FIX);
    double want = w0 * (1 + 3.0 / 8.0 * e - 21.0 / 256.0 * e * e);
    double got = ring(&r, -1, 0.5, 12 * 2 * M_PI / want);
    printf("     modal, 5 cm: e = %.4f, small-amplitude omega %.5f rad/s, Duffing %.5f rad/s\n", e, w0, want);
    CHECK_NEAR(got, want, 0.001 * want, "modal n=1 at 5 cm amplitude: Duffing omega (rad/s)");
    rig_free(&r);
}

int main(void)
{
    dInitODE2(0);
    int Ns[2] = {10, 50};
    for (int a = 0; a < 2; a++)
        for (int n = 1; n <= 3; n++) {
            lumped_mode(Ns[a], n, FX_LUMPED_EXPLICIT);
            lumped_mode(Ns[a], n, FX_LUMPED_IMPLICIT);
            lumped_mode(Ns[a], n, FX_LUMPED_GENALPHA);
        }
    for (int n = 1; n <= 3; n++) modal_mode(n, 5);
    modal_mode(10, 10);
    modal_kirchhoff();
    dCloseODE();
    return fx_check_report();
}
