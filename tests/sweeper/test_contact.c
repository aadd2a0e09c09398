/* tests/sweeper/test_contact.c — compliant contact and friction oracles
 * (docs/model.md §4): Hertz duration, restitution with the exact damping and
 * with each closed form, a point mass and a rigid block on a tilted plane. */
#include <string.h>

#include "check.h"
#include "contact.h"

/* A node of mass m dropped on the plane z = 0 (normal +z) at v0 with the
 * implicit node update the membrane uses; returns e and the duration. */
static double impulse_err; /* |int f dt - m dv| / (m v0), worst over the drops */

static void drop(const fx_contact_model *cm, double m, double v0, double h, double *e, double *tc)
{
    const double n[3] = {0, 0, 1}, vs[3] = {0, 0, 0};
    double z = 0, v[3] = {0, 0, -v0}, f[3], chi = 0, t = 0, t_on = -1, J = 0;
    int touch = 0;
    for (long k = 0; k < 100000000; k++) {
        double d = -z; /* node radius 0: the node's centre is the contact point */
        if (d > 0) {
            if (!touch) { chi = fx_contact_chi(cm, -v[2]); touch = 1; t_on = t - h * (d / (h * v0)); }
            fx_contact_node_update(cm, m, h, d, chi, n, vs, v, f);
            J += h * f[2];
        } else if (touch) {
            /* left the plane during the last step: interpolate the crossing */
            *tc = t - z / v[2] - t_on;
            *e = v[2] / v0;
            double err = fabs(J - m * (v[2] + v0)) / (m * v0);
            if (err > impulse_err) impulse_err = err;
            return;
        }
        z += h * v[2];
        t += h;
    }
    *e = *tc = NAN;
}

static fx_contact_model model(double k, double e, int damping, double mu_s, double mu_k)
{
    fx_contact_params p = {.k = k, .e = e, .damping = damping, .v_min = 1e-6, .mu_s = mu_s, .mu_k = mu_k, .v_stick = 1e-3};
    fx_contact_model m;
    fx_err err;
    if (fx_contact_model_init(&m, &p, &err)) printf("model: %s\n", err.msg);
    return m;
}

static void test_hertz(void)
{
    /* docs/model.md §4: m = 1 kg, k = 1e6 N/m^1.5, v0 = 0.5 m/s lasts 14.716 ms */
    CHECK_NEAR(fx_hertz_duration(1, 1e6, 0.5), 14.716e-3, 1e-6, "t_c closed form (docs/model.md §4)");
    double e, tau;
    CHECK(fx_impact_dimless(0, &e, &tau) == 0, "dimensionless impact");
    /* docs/model.md §4 quotes 3.2182 (its t_c formula 3.218); RK4 at h = 1e-5 gives 3.218065 */
    CHECK_NEAR(tau, 3.218, 1e-4, "dimensionless Hertz duration");
    CHECK_NEAR(e, 1.0, 1e-9, "undamped restitution");
    fx_contact_model m = model(1e6, 1.0, FX_DAMP_EXACT, 0, 0);
    double tc;
    drop(&m, 1.0, 0.5, 1e-6, &e, &tc);
    /* the oracle allows 1 % */
    CHECK_NEAR(tc, 14.716e-3, 0.01 * 14.716e-3, "simulated Hertz impact duration, s (1 %)");
    CHECK_NEAR(e, 1.0, 1e-3, "simulated undamped restitution");
    /* k from materials: steel sphere R = 1 cm on a steel plane, E* = E/(2(1-nu^2)) */
    double k = fx_hertz_k(210e9, 0.3, 210e9, 0.3, 0.01, INFINITY);
    CHECK_NEAR(k, 4.0 / 3.0 * 210e9 / (2 * (1 - 0.09)) * sqrt(0.01), 1e-6 * k, "Hertz k from (E, nu, R)");
}

static void test_restitution(void)
{
    const double es[] = {0.1, 0.3, 0.5, 0.7, 0.9, 0.95};
    /* docs/model.md §4 table: restitution each closed form actually delivers */
    const double tab[3][6] = {{0.069, 0.256, 0.470, 0.683, 0.894, 0.947},
                              {0.516, 0.581, 0.663, 0.768, 0.909, 0.952},
                              {0.665, 0.684, 0.725, 0.796, 0.913, 0.954}};
    const int models[3] = {FX_DAMP_FLORES, FX_DAMP_HC, FX_DAMP_LN};
    const char *names[3] = {"Flores", "Hunt-Crossley", "Lankarani-Nikravesh"};
    char what[96];
    for (int i = 0; i < 6; i++) {
        fx_contact_model m = model(1e6, es[i], FX_DAMP_EXACT, 0, 0);
        const double v0s[2] = {0.5, 0.02};
        for (int s = 0; s < 2; s++) {
            double e, tc;
            drop(&m, 1.0, v0s[s], 2e-7 * pow(0.5 / v0s[s], 0.2), &e, &tc);
            snprintf(what, sizeof what, "exact damping e = %.2f at v0 = %.2f m/s", es[i], v0s[s]);
            /* docs/model.md §4 oracle: within 0.5 % of the target */
            CHECK_NEAR(e, es[i], 0.005 * es[i], what);
            printf("     duration %.6g s\n", tc);
        }
        for (int j = 0; j < 3; j++) {
            double e, tau;
            fx_impact_dimless(fx_damping_c(models[j], es[i], m.c_exact), &e, &tau);
            snprintf(what, sizeof what, "%s at target e = %.2f", names[j], es[i]);
            /* docs/model.md §4 table, within 1 % */
            CHECK_NEAR(e, tab[j][i], 0.01 * tab[j][i], what);
        }
    }
    /* the force the node reports (what the other body receives) is its own
     * momentum change: the debris's dv = int F dt / m rests on this */
    CHECK_NEAR(impulse_err, 0, 1e-9, "node impulse vs momentum change, relative");
}

/* A point mass resting on z = 0 under gravity tilted by theta along x. */
static double node_slope(double theta, double mu_s, double mu_k, double *v_end)
{
    const double g = 9.80665, m = 1.0, h = 1e-4, n[3] = {0, 0, 1}, vs[3] = {0, 0, 0};
    fx_contact_model cm = model(1e6, 0.5, FX_DAMP_EXACT, mu_s, mu_k);
    double d0 = pow(m * g * cos(theta) / 1e6, 2.0 / 3.0), z = -d0, x = 0, v[3] = {0, 0, 0}, f[3];
    double chi = fx_contact_chi(&cm, 0), v1 = 0;
    for (int k = 0; k < 20000; k++) {
        if (k == 10000) v1 = v[0];
        v[0] += h * g * sin(theta);
        v[2] -= h * g * cos(theta);
        if (-z > 0) fx_contact_node_update(&cm, m, h, -z, chi, n, vs, v, f);
        x += h * v[0];
        z += h * v[2];
    }
    *v_end = v[0];
    return (v[0] - v1) / 1.0; /* acceleration over the last second */
}

static void test_node_friction(void)
{
    const double g = 9.80665, mu_s = 0.5, mu_k = 0.3;
    double v, th = atan(0.7); /* tan theta > mu_s: slides */
    double a = node_slope(th, mu_s, mu_k, &v);
    /* Coulomb: a = g (sin - mu_k cos); the oracle allows 1 % */
    CHECK_NEAR(a, g * (sin(th) - mu_k * cos(th)), 0.01 * g * (sin(th) - mu_k * cos(th)), "node slides, m/s^2");
    th = atan(0.4); /* mu_k < tan theta < mu_s: static friction holds */
    a = node_slope(th, mu_s, mu_k, &v);
    CHECK(fabs(v) < 1e-3, "node sticks at tan = 0.4 < mu_s: creep %g m/s below v_stick", v);
    /* the regularized stick law creeps at v_stick tan(theta) / mu_s */
    CHECK_NEAR(v, 1e-3 * 0.4 / mu_s, 1e-3 * 1e-3, "stick creep speed, m/s");
}

typedef struct slope { fx_rigid_contact rc; } slope;

static void near(fx_world *w, void *data, dGeomID a, dGeomID b)
{
    fx_rigid_contact_collide(w, &((slope *)data)->rc, a, b);
}

/* An ODE box on the static plane z = 0 with gravity tilted by theta. */
static double block_slope(double theta, double *v_end)
{
    const double g = 9.80665;
    fx_world *w = fx_world_create(1e-3);
    slope s = {.rc = {.mu_s = 0.5, .mu_k = 0.3, .v_stick = 1e-3, .k = 1e6, .c = 2e3, .max_contacts = 8}};
    w->collide = near;
    w->collide_data = &s;
    dWorldSetGravity(w->ode, g * sin(theta), 0, -g * cos(theta));
    dCreatePlane(w->space, 0, 0, 1, 0);
    fx_body_def d = fx_body_def_default();
    d.name = "block";
    d.mass = 1;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 0.1;
    d.shape = FX_SHAPE_BOX;
    fx_v3_set(d.dims, 0.4, 0.4, 0.2);
    fx_v3_set(d.pos_w, 0, 0, 0.1);
    d.collide = 1;
    fx_err err;
    fx_body *b = fx_world_add_body(w, &d, &err);
    double v1 = 0;
    for (int k = 0; k < 3000; k++) {
        if (k == 2000) v1 = dBodyGetLinearVel(b->id)[0];
        fx_world_step(w);
    }
    *v_end = dBodyGetLinearVel(b->id)[0];
    fx_world_destroy(w);
    return *v_end - v1;
}

static void test_block_friction(void)
{
    const double g = 9.80665, mu_k = 0.3;
    double v, th = atan(0.7);
    double a = block_slope(th, &v);
    /* Coulomb on ODE contact joints: a = g (sin - mu_k cos), 1 % */
    CHECK_NEAR(a, g * (sin(th) - mu_k * cos(th)), 0.01 * g * (sin(th) - mu_k * cos(th)), "ODE block slides, m/s^2");
    th = atan(0.4);
    a = block_slope(th, &v);
    CHECK(fabs(v) < 1e-3, "ODE block sticks at tan = 0.4 < mu_s: speed %g m/s", v);
}

static void test_bad_input(void)
{
    fx_contact_params p = {.k = 1e6, .e = 0.5, .v_min = 1e-3, .mu_s = 0.2, .mu_k = 0.3, .v_stick = 1e-3};
    fx_contact_model m;
    fx_err err = {{0}};
    CHECK(fx_contact_model_init(&m, &p, &err) == FX_EINPUT && strstr(err.msg, "mu_s"), "mu_s < mu_k refused: %s", err.msg);
    p.mu_s = 0.3;
    p.e = 1.5;
    CHECK(fx_contact_model_init(&m, &p, &err) == FX_EINPUT && strstr(err.msg, "contact.e"), "e > 1 refused: %s", err.msg);
}

int main(void)
{
    dInitODE2(0);
    test_hertz();
    test_restitution();
    test_node_friction();
    test_block_friction();
    test_bad_input();
    dCloseODE();
    return fx_check_report();
}
