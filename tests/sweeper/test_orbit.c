/* tests/sweeper/test_orbit.c — the LVLH frame (docs/model.md §5): HCW free drift
 * against its closed form over one orbit, perigee after an impulsive dv
 * against docs/model.md §5's table, the nonlinear option against HCW. */
#include "check.h"
#include "orbit.h"

/* A free body released at x0 radially with zero relative velocity. HCW:
 * x = x0 (4 - 3 cos nt), y = 6 x0 (sin nt - nt), z = 0. */
static void drift(int model, double x0, double out[3], double *n_out)
{
    const double h = 0.1;
    fx_orbit o;
    fx_orbit_init(&o, 800e3, model);
    fx_world *w = fx_world_create(h);
    fx_err err;
    fx_world_add_elem(w, fx_orbit_elem_create(&o, &err), &err);
    fx_body_def d = fx_body_def_default();
    d.name = "probe";
    d.mass = 10;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 1;
    fx_v3_set(d.pos_w, x0, 0, 0);
    /* ODE's symplectic Euler is leapfrog with velocities half a step behind:
     * start from v(-h/2) = -(h/2) a(x0) */
    double a[3], zero[3] = {0, 0, 0};
    fx_orbit_accel(&o, d.pos_w, zero, a);
    fx_v3_scale(d.vel_w, a, -0.5 * h);
    fx_body *b = fx_world_add_body(w, &d, &err);
    long n = (long)(2 * M_PI / o.n / h);
    for (long k = 0; k < n; k++) fx_world_step(w);
    /* interpolate to exactly one period */
    double T = 2 * M_PI / o.n, dt = T - w->t;
    const dReal *x = dBodyGetPosition(b->id), *v = dBodyGetLinearVel(b->id);
    for (int k = 0; k < 3; k++) out[k] = x[k] + dt * v[k];
    *n_out = o.n;
    fx_world_destroy(w);
}

static void test_hcw(void)
{
    double x[3], n, x0 = 100;
    drift(FX_GRAV_HCW, x0, x, &n);
    double T = 2 * M_PI / n;
    /* closed form at t = T: x = x0, y = -12 pi x0; the oracle allows 1e-6 m per m */
    CHECK_NEAR(x[0] / x0, 1.0, 1e-6, "HCW drift x(T)/x0");
    CHECK_NEAR(x[1] / x0, 6 * (sin(n * T) - n * T), 1e-6, "HCW drift y(T)/x0");
    CHECK_NEAR(x[2] / x0, 0, 1e-12, "HCW drift z(T)/x0");
    double xn[3];
    drift(FX_GRAV_NONLINEAR, x0, xn, &n);
    /* the nonlinear form differs from HCW by O(x0/r0) = 1.4e-5 of the drift;
     * allow ten times that */
    double eps = x0 / (FX_R_EARTH + 800e3);
    CHECK_NEAR(xn[1] / x0, x[1] / x0, 10 * eps * fabs(x[1] / x0), "nonlinear vs HCW drift y(T)/x0");
    CHECK(fabs(xn[1] - x[1]) > 0.1 * eps * fabs(x[1]), "nonlinear differs from HCW at all: %g m", xn[1] - x[1]);
}

/* dv (retrograde, at the reference point) that puts the perigee at hp. */
static double dv_for(double alt, double hp)
{
    fx_orbit o;
    fx_orbit_init(&o, alt, FX_GRAV_HCW);
    double lo = 0, hi = 1000;
    for (int it = 0; it < 200; it++) {
        double dv = 0.5 * (lo + hi), x[3] = {0, 0, 0}, v[3] = {0, -dv, 0};
        if (fx_orbit_perigee_alt(&o, 0, x, v) > hp) lo = dv;
        else hi = dv;
    }
    return 0.5 * (lo + hi);
}

static void test_perigee(void)
{
    const double alt[3] = {700e3, 800e3, 900e3}, want[3] = {138.66, 164.32, 189.35};
    char what[80];
    for (int i = 0; i < 3; i++) {
        snprintf(what, sizeof what, "dv %.0f km -> 200 km perigee (osculating), m/s", alt[i] / 1e3);
        /* docs/model.md §5 table; the oracle allows 0.1 m/s */
        CHECK_NEAR(dv_for(alt[i], 200e3), want[i], 0.1, what);
        snprintf(what, sizeof what, "dv %.0f km -> 200 km (closed form), m/s", alt[i] / 1e3);
        CHECK_NEAR(fx_deorbit_dv(FX_MU_EARTH, FX_R_EARTH + alt[i], FX_R_EARTH + 200e3), want[i], 0.1, what);
    }
    fx_orbit o;
    fx_orbit_init(&o, 800e3, FX_GRAV_HCW);
    double x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    /* the reference orbit is circular: perigee = its altitude, at any time */
    CHECK_NEAR(fx_orbit_perigee_alt(&o, 1234.5, x, v), 800e3, 1e-3, "reference perigee, m");
}

int main(void)
{
    dInitODE2(0);
    test_hcw();
    test_perigee();
    dCloseODE();
    return fx_check_report();
}
