/* tests/fidelity/test_tether_conservation.c — the lumped tether's mass in the
 * momentum and energy audit (docs/model.md §3, with §2's conservation oracles):
 * total linear momentum including the nodes obeys dP/dt = F to 1e-9
 * relative and the implicit schemes' rounding fix-up stays below 1e-12 of the
 * end impulses; without damping or thrust the energy trend over 100 s is
 * bounded by a fraction of the tether's own strain energy. */
#include "util.h"

/* A spinning 3000 kg debris (tether at (1, 0, 0.3) off its centre) and a
 * 500 kg tug with 20 N along x: docs/model.md §1's tow without panels, the chain
 * bowed by 0.05 sin(pi x / l) m in z so its nodes carry momentum of their own. */
static rig tow_rig(int N, int scheme, double F)
{
    fx_tether_params p = rig_params(N, 1);
    p.scheme = scheme;
    rig r;
    fx_err err;
    double pa[3] = {1, 0, 0.3}, pb[3] = {0, 0, 0};
    r.w = fx_world_create(0.002);
    r.a = rig_body(r.w, "debris", 3000, 0);
    r.b = rig_body(r.w, "tug", 500, 51);
    dBodySetPosition(r.b->id, 51, 0, 0.3);
    dBodySetAngularVel(r.a->id, 0.05, 0, 0);
    r.e = fx_tether_create("lumped", &p, r.a, pa, r.b, pb, &err);
    fx_world_add_elem(r.w, r.e, &err);
    r.t = (fx_tether *)r.e;
    for (int i = 1; i < N; i++) {
        double pos[3], v[3];
        fx_lumped_node(r.e, i, pos, v);
        pos[2] += 0.05 * sin(M_PI * i / N);
        fx_lumped_set_node(r.e, i, pos, v);
    }
    fx_thruster th = {.body = r.b, .frame = FX_FRAME_WORLD, .force = {F, 0, 0}, .t_off = INFINITY};
    fx_world_add_thruster(r.w, &th);
    return r;
}

static void momentum(int N, int scheme)
{
    rig r = tow_rig(N, scheme, 20.0);
    double P0[3], P[3], dmax = 0;
    int rc = 0;
    fx_world_momentum(r.w, P0);
    while (r.w->t < 100.0 - 1e-9 && !rc) {
        rc = fx_world_step(r.w);
        fx_world_momentum(r.w, P);
        double d[3] = {P[0] - P0[0] - 20.0 * r.w->t, P[1] - P0[1], P[2] - P0[2]};
        double rel = fx_v3_norm(d) / (20.0 * r.w->t);
        if (r.w->t > 1 && !(rel <= dmax)) dmax = rel; /* NaN sticks */
    }
    char what[96];
    static const char *const names[4] = {"auto", "explicit", "implicit", "genalpha"};
    CHECK(rc == 0, "%s N=%d: 100 s without a numerical error (%s)", names[scheme], N, rc ? r.w->err.msg : "");
    snprintf(what, sizeof what, "%s N=%d: max |P - P0 - F t| / |F t|", names[scheme], N);
    /* docs/model.md §2-3: dP/dt = F to 1e-9 relative, nodes included */
    CHECK_NEAR(dmax, 0, 1e-9, what);
    if (scheme != FX_LUMPED_EXPLICIT) {
        /* the implicit schemes compute the end impulses from the step's own
         * equations, then hand the rounding left against the nodes' momentum
         * change to the ends: that fix-up must be rounding (<= 1e-12 of the
         * impulses), not a term the end impulse dropped */
        snprintf(what, sizeof what, "%s N=%d: max rounding fix-up / impulse", names[scheme], N);
        CHECK_NEAR(fx_lumped_fixup_max(r.e), 0, 1e-12, what);
    }
    rig_free(&r);
}

/* Least-squares slope of E(t). */
static double slope(const double *t, const double *e, int n)
{
    double st = 0, se = 0, stt = 0, ste = 0;
    for (int i = 0; i < n; i++) { st += t[i]; se += e[i]; stt += t[i] * t[i]; ste += t[i] * e[i]; }
    return (n * ste - st * se) / (n * stt - st * st);
}

/* No thrust, no damping: debris and tug circle their common centre at
 * W = 0.05 rad/s on the bowed tether (T = m_red W^2 l = 53.6 N), the tug
 * 2 mm beyond that 3.4 mm stretch (it stays taut), the debris spinning: tension, orbit, spin and
 * the chain's own waves exchange energy for 100 s. */
static rig orbit_rig(int N, int scheme)
{
    fx_tether_params p = rig_params(N, 1);
    p.scheme = scheme;
    double W = 0.05, mr = 3000.0 * 500.0 / 3500.0, l = p.l0 + mr * W * W * p.l0 / p.ct + 0.002;
    rig r = rig_make("lumped", &p, 3000, 500, l, 0.002);
    dBodySetLinearVel(r.a->id, 0, -W * l * 500.0 / 3500.0, 0);
    dBodySetLinearVel(r.b->id, 0, W * l * 3000.0 / 3500.0, 0);
    dBodySetAngularVel(r.a->id, 0.05, 0, 0);
    for (int i = 1; i < N; i++) {
        double s = (double)i / N, pos[3] = {s * l, 0, 0.05 * sin(M_PI * s)};
        double v[3] = {0, W * l * (s - 500.0 / 3500.0), 0}; /* the rigid rotation's velocity */
        fx_lumped_set_node(r.e, i, pos, v);
    }
    return r;
}

/* The bounds are sized to the tether's own strain energy E_s = 1/2 ct x^2 (x
 * = the rig's stretch, 5.4 mm: 0.23 J), not to E0 (1340 J of orbit): a 1e-3
 * E0 bound is 1.3 J, six times E_s, and passes a chain whose window is not
 * extrapolated half a step (measured trend 1.0 J). Measured (docs/verification.md):
 * explicit N = 20 / 50: trend 0.028 / 0.023 J (0.12 / 0.10 E_s: the explicit
 * chain still gains a little), generalized-alpha 1e-5 J, |E - E0| 1.6e-3 J. */
static void energy(int N, int scheme)
{
    rig r = orbit_rig(N, scheme);
    const double W = 0.05, mr = 3000.0 * 500.0 / 3500.0, x = mr * W * W * 50.0 / 15586 + 0.002;
    const double Es = 0.5 * 15586 * x * x;
    int n = 5000, every = (int)(100.0 / r.w->h / n + 0.5), rc = 0;
    double *t = malloc(n * sizeof *t), *e = malloc(n * sizeof *e), E0 = fx_world_energy(r.w), emax = 0;
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < every && !rc; j++) rc = fx_world_step(r.w);
        t[k] = r.w->t;
        e[k] = fx_world_energy(r.w);
        if (!(fabs(e[k] - E0) <= emax)) emax = fabs(e[k] - E0); /* NaN sticks */
    }
    const char *nm = scheme == FX_LUMPED_EXPLICIT ? "explicit" : "genalpha";
    CHECK(rc == 0, "%s N=%d: 100 s without a numerical error (%s)", nm, N, rc ? r.w->err.msg : "");
    CHECK(r.t->slack == 0, "the orbiting tether stays taut (nslack %d)", r.t->nslack);
    char what[96];
    double tb = scheme == FX_LUMPED_EXPLICIT ? 0.2 : 1e-3, eb = scheme == FX_LUMPED_EXPLICIT ? 0.2 : 0.02;
    snprintf(what, sizeof what, "%s N=%d: energy trend over 100 s / E_s", nm, N);
    CHECK_NEAR(slope(t, e, n) * 100.0 / Es, 0, tb, what);
    snprintf(what, sizeof what, "%s N=%d: max |E - E0| / E_s", nm, N);
    /* and no excursion beyond that bound either: nothing pumps energy in */
    CHECK_NEAR(emax / Es, 0, eb, what);
    free(t); free(e);
    rig_free(&r);
}

/* The modal tether's transverse momentum (docs/model.md §3): two 1000 kg
 * bodies pulled apart by +-17.14 N (the tow's mean tension: a steady stretch,
 * no net force), the string plucked in z (mode 1, 2 cm at mid-span). Nothing
 * acts in z from outside, so the bodies' z momentum plus the modes'
 * sum L_n tau_n' stays constant: the string's end forces T (e + eta') must
 * hand the bodies exactly what the modes lose. The model's only defect is the
 * chord's inertial forcing, bounded by m_t |a_perp| ~ 1e-5 N here; bound:
 * 3e-3 of the string's own peak transverse momentum over 20 s (measured 5.4e-4
 * at h = 2 ms, 3.3e-4 at 1 ms: the lag between the modes and the end forces;
 * a wrong sign of one end slope gives 1.0). */
static void modal_momentum(void)
{
    fx_tether_params p = rig_params(1, 5);
    const double F = 17.14, m = 1000;
    rig r = rig_make("modal", &p, m, m, p.l0 + F / p.ct, 0.002);
    fx_thruster ta = {.body = r.a, .frame = FX_FRAME_WORLD, .force = {-F, 0, 0}, .t_off = INFINITY};
    fx_thruster tb = {.body = r.b, .frame = FX_FRAME_WORLD, .force = {F, 0, 0}, .t_off = INFINITY};
    fx_world_add_thruster(r.w, &ta);
    fx_world_add_thruster(r.w, &tb);
    double tau[3] = {0, 0, 0.02 * sqrt(p.density * p.l0 / 2)}, zero[3] = {0, 0, 0};
    fx_modal_tether_set(r.e, 1, tau, zero);
    double P0[3], P[3], ps[3], dmax = 0, smax = 0, E0 = fx_world_energy(r.w), emax = 0;
    double Es = 0.5 * fx_v3_dot(tau, tau) * pow(M_PI / p.l0, 2) * F / p.density; /* 1/2 w1^2 |tau|^2 */
    int rc = 0;
    fx_world_momentum(r.w, P0);
    while (r.w->t < 20.0 - 1e-9 && !rc) {
        rc = fx_world_step(r.w);
        fx_world_momentum(r.w, P);
        r.e->ops->momentum(r.e, ps);
        if (!(fabs(P[2] - P0[2]) <= dmax)) dmax = fabs(P[2] - P0[2]); /* NaN sticks */
        if (fabs(ps[2]) > smax) smax = fabs(ps[2]);
        double de = fx_world_energy(r.w) - E0 - r.w->thrusters[0]->work - r.w->thrusters[1]->work;
        if (!(fabs(de) <= emax)) emax = fabs(de);
    }
    CHECK(rc == 0 && !r.t->slack, "modal: 20 s taut, without a numerical error (%s)", rc ? r.w->err.msg : "");
    CHECK(smax > 0.01, "modal: the plucked string carries transverse momentum (%g N s)", smax);
    CHECK_NEAR(dmax / smax, 0, 3e-3, "modal: max |P_z - P_z0| / the string's peak P_z");
    /* and its energy: E - E0 - W (W: the two thrusters' work) against the mode's own
     * energy 1/2 w1^2 |tau|^2 (the string's strain energy rides in ct (l_arc - l0)^2 / 2, so
     * a wrong arc length breaks the balance: 0.99 with the 1/2 of the arc-length term
     * dropped; measured 0.0086) */
    CHECK_NEAR(emax / Es, 0, 0.05, "modal: max |E - E0 - W| / the plucked mode's energy");
    rig_free(&r);
}

int main(void)
{
    dInitODE2(0);
    momentum(20, FX_LUMPED_EXPLICIT);
    momentum(20, FX_LUMPED_IMPLICIT);
    momentum(100, FX_LUMPED_IMPLICIT);
    momentum(20, FX_LUMPED_GENALPHA);
    momentum(200, FX_LUMPED_GENALPHA);
    energy(20, FX_LUMPED_EXPLICIT);
    energy(50, FX_LUMPED_EXPLICIT);
    /* generalized-alpha damps only what the step does not resolve: the
     * orbit, spin, tether mode and string waves keep their energy */
    energy(50, FX_LUMPED_GENALPHA);
    energy(200, FX_LUMPED_GENALPHA);
    modal_momentum();
    dCloseODE();
    return fx_check_report();
}
