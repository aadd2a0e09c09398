/* tests/tow/test_modal.c — the modal appendage against docs/model.md §2:
 * constants, fixed-base vibration, the coupled frequency on a free host, and
 * the rigid path (every panel off) against the general solve, bit for bit. */
#include "same_state.h"
#include "util.h"

/* docs/model.md §2 tables; the oracle asks 1e-5 relative */
static void constants(void)
{
    const double k[3] = {1.875104, 4.694091, 7.854757};
    const double w[3] = {1.90774, 11.9556, 33.4761};
    const double If[3] = {1.95748, -1.08484, 0.63606}, Ixf[3] = {7.11032, -1.13458, 0.40520};
    const double meff[3] = {30.654, 9.415, 3.237}, Kmod[3] = {45.494, 1786.71, 14008.1}; /* kg; N/m */
    /* tolerance: 1e-5 relative, or half a unit of the table's last digit where
     * docs/model.md rounds coarser than that (e.g. 45.494, 3.237) */
#define TOL(v, ulp) fmax(1e-5 * fabs(v), 0.5 * (ulp))
    const double If_u = 1e-5, Ixf_u = 1e-5, meff_u = 1e-3;
    fx_beam_modes bm;
    fx_err err;
    CHECK(fx_beam_modes_compute(&bm, 3, 5, 1840, 10, &err) == FX_OK, "%s", err.msg);
    for (int j = 0; j < 3; j++) {
        char what[64];
        /* the table gives 7 digits for k: 1e-5 relative is above its rounding */
        snprintf(what, sizeof what, "k%d (cosh k cos k = -1)", j + 1);
        CHECK_NEAR(bm.k[j], k[j], 1e-5 * k[j], what);
        snprintf(what, sizeof what, "omega%d rad/s", j + 1);
        CHECK_NEAR(bm.omega[j], w[j], 1e-5 * w[j], what);
        snprintf(what, sizeof what, "int f%d", j + 1);
        CHECK_NEAR(bm.I_f[j], If[j], TOL(If[j], If_u), what);
        snprintf(what, sizeof what, "int f%d^2 = l/4", j + 1);
        CHECK_NEAR(bm.I_ff[j], 1.25, 1e-5 * 1.25, what);
        snprintf(what, sizeof what, "int xi f%d", j + 1);
        CHECK_NEAR(bm.I_xf[j], Ixf[j], TOL(Ixf[j], Ixf_u), what);
        double me = 10 * bm.I_f[j] * bm.I_f[j] / bm.I_ff[j];
        snprintf(what, sizeof what, "effective mass %d kg", j + 1);
        CHECK_NEAR(me, meff[j], TOL(meff[j], meff_u), what);
        snprintf(what, sizeof what, "modal stiffness %d N/m", j + 1);
        /* docs/model.md's K column is omega^2 M from its rounded omega (45.494 for
         * 1.90774^2 x 12.5 = 45.4935): compare with that product at 1e-5 */
        CHECK_NEAR(bm.omega[j] * bm.omega[j] * 10 * bm.I_ff[j], w[j] * w[j] * 12.5, 1e-5 * Kmod[j], what);
    }
    /* the stable shape: f(1) = 1 and f''(1) = 0 at the free tip, even for mode 12 */
    double d2;
    double f = fx_cantilever_shape(fx_cantilever_root(12), 1.0, &d2);
    CHECK_NEAR(f, 1.0, 1e-9, "mode 12 tip value");
    CHECK_NEAR(d2, 0.0, 1e-6, "mode 12 tip curvature (free end)");
}

/* Runs a host + one panel, mode j displaced by q0, and returns the measured
 * frequency; amp_ratio gets max|q| over the last tenth / q0. */
static double run_mode(double m_bus, double J, int modes, int j, double T, double h, double *amp_ratio)
{
    fx_world *w = fx_world_create(h);
    fx_body *host;
    fx_panel_params pp = test_panel(0.5, 1, modes);
    fx_elem *e = test_host(w, &host, m_bus, J, &pp, 1);
    double q0 = 0.01;
    fx_modal_set_state(e, 0, j, q0, 0);
    int n = (int)(T / h + 0.5);
    double *q = malloc((size_t)n * sizeof *q), amax = 0;
    for (int i = 0; i < n; i++) {
        q[i] = fx_modal_q(e, 0, j);
        if (i > n - n / 10 && fabs(q[i]) > amax) amax = fabs(q[i]);
        fx_world_step(w);
    }
    double om = test_freq(q, n, h);
    *amp_ratio = amax / q0;
    free(q);
    fx_world_destroy(w);
    return om;
}

/* docs/model.md §2 oracle: fixed base, free vibration at omega_j within 0.2 %, no drift */
static void fixed_base(void)
{
    const double w[3] = {1.90774, 11.9556, 33.4761};
    for (int j = 0; j < 3; j++) {
        double amp, om = run_mode(1e12, 1e12, 3, j, 60.0, 0.001, &amp);
        char what[64];
        snprintf(what, sizeof what, "fixed base omega%d", j + 1);
        CHECK_NEAR(om, w[j], 0.002 * w[j], what);
        /* no drift: the amplitude after 60 s is the initial one (symplectic: 0.2 %) */
        snprintf(what, sizeof what, "fixed base amplitude ratio mode %d", j + 1);
        CHECK_NEAR(amp, 1.0, 0.002, what);
    }
}

/* docs/model.md §2 oracle: translating free host (rotation locked by a huge inertia),
 * one mode, host mass M_h carrying the undeformed panel:
 * omega = omega_1 / sqrt(1 - m_eff / M_h), within 1 %. The last ratio makes the
 * panel 30 % of its host (the stability requirement of issue 2). */
static void free_host(void)
{
    const double m_panel = 50, m_eff = 30.654, w1 = 1.90774;
    const double M_h[4] = {3100, 500, 250, m_panel / 0.3};
    for (int i = 0; i < 4; i++) {
        double amp, om = run_mode(M_h[i] - m_panel, 1e12, 1, 0, 120.0, 0.002, &amp);
        double want = w1 / sqrt(1 - m_eff / M_h[i]);
        char what[80];
        snprintf(what, sizeof what, "free host M_h = %.0f kg: coupled omega1", M_h[i]);
        CHECK_NEAR(om, want, 0.01 * want, what);
        snprintf(what, sizeof what, "free host M_h = %.0f kg: stays bounded", M_h[i]);
        CHECK(amp < 1.01 && amp > 0.9, "%s: amplitude ratio %g", what, amp);
    }
}

/* Every body of two worlds in the same state to the bit (tests/same_state.h). */
static int same_bodies(const fx_world *a, const fx_world *b)
{
    if (a->nbodies != b->nbodies) return 0;
    for (int i = 0; i < a->nbodies; i++)
        if (!fx_test_same_body(a->bodies[i]->id, b->bodies[i]->id)) return 0;
    return 1;
}

/* The rigid path (flex/modal.c solve_rigid, taken once every panel has broken
 * off) must step the host exactly as the general coupled solve does: case 2
 * through both breaks (48.3 and 58.0 s) to 70 s, the tow stepped once with the
 * rigid path and once without, every body compared bit for bit at every step.
 * Negative control: a third tow whose host gets one ulp more spin about x
 * (the tow's 0.05 rad/s) at 60 s differs at 70 s: the comparison sees a
 * last-bit change. (An ulp can also be rounded away by a later w + h alpha:
 * one ulp of the z spin, 3e-3 rad/s, is gone by 70 s with the rounding of
 * flex/modal.c's solve_coupled.) */
static void rigid_path(void)
{
    fx_config cfg;
    fx_tow t[3];
    fx_err err;
    test_tow_config(&cfg, 2, NULL);
    for (int k = 0; k < 3; k++) CHECK(fx_tow_build(&t[k], &cfg, &err) == FX_OK, "%s", err.msg);
    fx_modal_set_rigid_path(t[1].panels, 0);
    int rc = 0, same = 1, rigid_steps = 0;
    while (t[0].w->t < 70.0 - 1e-9 && !rc) {
        rigid_steps += !isnan(fx_modal_break_time(t[0].panels, 0)) && !isnan(fx_modal_break_time(t[0].panels, 1));
        for (int k = 0; k < 3; k++) rc |= fx_world_step(t[k].w);
        same &= same_bodies(t[0].w, t[1].w);
        if (t[2].w->steps == 30000) { /* 60 s */
            dBodyID h = t[2].w->bodies[0]->id;
            for (int i = 0; i < t[2].w->nbodies; i++)
                if (!strcmp(t[2].w->bodies[i]->name, "debris")) h = t[2].w->bodies[i]->id;
            const dReal *om = dBodyGetAngularVel(h);
            dBodySetAngularVel(h, nextafter(om[0], INFINITY), om[1], om[2]);
        }
    }
    CHECK(rc == 0, "rigid path: 70 s of case 2 without a numerical error");
    /* the steps from the second break (the step ending at 57.952 s) to 70 s: 12.048 s / 2 ms */
    CHECK(rigid_steps == 6024, "rigid path: steps with both panels off (got %d, want 6024)", rigid_steps);
    CHECK(same, "rigid path: every body bit for bit equal to the general solve's at every step to 70 s");
    CHECK(!same_bodies(t[0].w, t[2].w), "negative control: one ulp of spin at 60 s shows at 70 s");
    for (int k = 0; k < 3; k++) fx_tow_free(&t[k]);
    fx_config_free(&cfg);
}

/* Two worlds' panels in the same modal state to the bit. */
static int same_modes(const fx_tow *a, const fx_tow *b)
{
    for (int i = 0; i < 2; i++)
        if (memcmp(fx_modal_qs(a->panels, i), fx_modal_qs(b->panels, i), FX_MAX_MODES * sizeof(double))) return 0;
    return 1;
}

/* The energy audit of two worlds (fx_world_energy_momentum, the sample's,
 * and fx_world_energy, the watchdog's E0 and the finiteness check's) the
 * same to the bit. */
static int same_audit(const fx_world *a, const fx_world *b)
{
    double pa[3], pb[3], ea = fx_world_energy_momentum(a, pa), eb = fx_world_energy_momentum(b, pb);
    double fa = fx_world_energy(a), fb = fx_world_energy(b);
    return !memcmp(&ea, &eb, sizeof ea) && !memcmp(pa, pb, sizeof pa) && !memcmp(&fa, &fb, sizeof fa);
}

/* The step's and the audit's two compiled copies (flex/modal.c: the
 * baseline, and the fast copy, AVX with the three modes a panel as a
 * constant) run the same operations in the same order, so they must give
 * the same bits: case 2 through both breaks (48.3 and 58.0 s) to 70 s, one
 * tow stepped with each copy, every body and every panel's modal
 * coordinates compared at every step, and the energy and momentum audit of
 * each (modal_audit's copies) at every step. Negative control: a third tow, fast too, whose debris gets one ulp
 * more x spin at 40 s (the rigid_path control's perturbation) differs at
 * 70 s. Without AVX both tows run the baseline copy and the comparison says
 * nothing: reported, not counted. */
static void two_copies(void)
{
    fx_config cfg;
    fx_tow t[3];
    fx_err err;
    test_tow_config(&cfg, 2, NULL);
    for (int k = 0; k < 3; k++) CHECK(fx_tow_build(&t[k], &cfg, &err) == FX_OK, "%s", err.msg);
    int fast = fx_modal_set_fast(t[0].panels, 1);
    fx_modal_set_fast(t[2].panels, 1);
    CHECK(fx_modal_set_fast(t[1].panels, 0) == 0, "two copies: the baseline copy can be selected");
    int rc = 0, same = 1, same_e = 1;
    while (t[0].w->t < 70.0 - 1e-9 && !rc) {
        for (int k = 0; k < 3; k++) rc |= fx_world_step(t[k].w);
        same &= same_bodies(t[0].w, t[1].w) && same_modes(&t[0], &t[1]);
        same_e &= same_audit(t[0].w, t[1].w);
        if (t[2].w->steps == 20000) { /* 40 s, both panels still on */
            const dReal *om = dBodyGetAngularVel(t[2].debris->id);
            dBodySetAngularVel(t[2].debris->id, nextafter(om[0], INFINITY), om[1], om[2]);
        }
    }
    CHECK(rc == 0, "two copies: 70 s of case 2 without a numerical error");
    CHECK(!isnan(fx_modal_break_time(t[0].panels, 0)) && !isnan(fx_modal_break_time(t[0].panels, 1)),
          "two copies: both panels broke off by 70 s (both copies' general and rigid paths ran)");
    if (fast) {
        CHECK(same, "two copies: the fast and the baseline copy give every body and mode bit for bit at every step");
        CHECK(same_e, "two copies: the fast and the baseline audit give the energy and momentum bit for bit at every step");
    }
    else
        printf("     two copies: no AVX on this CPU, both tows ran the baseline copy (not compared)\n");
    CHECK(!same_bodies(t[0].w, t[2].w), "negative control: one ulp of debris spin at 40 s shows at 70 s");
    CHECK(!same_audit(t[0].w, t[2].w), "negative control: and in the audit's energy or momentum at 70 s");
    for (int k = 0; k < 3; k++) fx_tow_free(&t[k]);
    fx_config_free(&cfg);
}

int main(void)
{
    dInitODE2(0);
    constants();
    fixed_base();
    free_host();
    rigid_path();
    two_copies();
    dCloseODE();
    return fx_check_report();
}
