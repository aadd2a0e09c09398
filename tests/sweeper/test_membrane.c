/* tests/sweeper/test_membrane.c — the lumped membrane's first transverse
 * frequency against the continuum membrane and the 2-d string against the
 * string (docs/model.md §3, §5). The frame is welded to the world, damping off,
 * and the grid starts in its first mode shape at 1 mm amplitude. */
#include "check.h"
#include "membrane.h"

/* Period from the upward zero crossings of the centre node's deflection. */
static double measure_omega(int nx, int ny, double lx, double ly, double sigma, double tension, double *w_lumped,
                            double *w_cont)
{
    fx_world *w = fx_world_create(1e-3);
    fx_body_def d = fx_body_def_default();
    d.name = "frame";
    d.mass = 1e3;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 1e3;
    fx_err err;
    fx_body *fr = fx_world_add_body(w, &d, &err);
    dJointAttach(dJointCreateFixed(w->ode, 0), fr->id, 0);
    fx_membrane_params p = {.nx = nx, .ny = ny, .lx = lx, .ly = ly, .sigma = sigma, .tension = tension,
                            .et = 1e4 * tension, .zeta = 0, .node_radius = 0.05, .depth_design = 0.01,
                            .u_b = {1, 0, 0}, .v_b = {0, 0, 1}};
    fx_elem *m = fx_membrane_create(&p, fr, &err);
    if (!m) { printf("%s\n", err.msg); return NAN; }
    fx_world_add_elem(w, m, &err);
    double *x = fx_membrane_x_mut(m);
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            double s = sin(M_PI * i / (nx - 1)) * (ny > 1 ? sin(M_PI * j / (ny - 1)) : 1.0);
            x[3 * (j * nx + i) + 1] -= 1e-3 * s; /* normal u x v = -y */
        }
    *w_lumped = fx_membrane_omega1(m, 0);
    *w_cont = fx_membrane_omega1(m, 1);
    int c = fx_membrane_centre_node(m), ncross = 0;
    double prev = fx_membrane_deflection(m, c), t_first = NAN, t_last = NAN;
    for (int k = 0; k < 20000 && ncross < 6; k++) {
        fx_world_step(w);
        double q = fx_membrane_deflection(m, c);
        if (prev < 0 && q >= 0) {
            double tc = w->t - w->h * q / (q - prev);
            if (ncross == 0) t_first = tc;
            t_last = tc;
            ncross++;
        }
        prev = q;
    }
    fx_world_destroy(w);
    return 2 * M_PI * (ncross - 1) / (t_last - t_first);
}

int main(void)
{
    dInitODE2(0);
    double wl, wc;
    /* docs/model.md §5: 10 m square, 0.2 kg/m^2, 100 N/m: c = sqrt(N/sigma) = 22.36 m/s */
    double w = measure_omega(21, 21, 10, 10, 0.2, 100, &wl, &wc);
    CHECK_NEAR(wc, 2 * M_PI * 0.5 * sqrt(100 / 0.2) * sqrt(2.0) / 10, 1e-9, "continuum omega1 = pi c sqrt(2)/a, rad/s");
    /* the oracle: (c/2) sqrt(1/a^2 + 1/b^2) within 2 % */
    CHECK_NEAR(w, wc, 0.02 * wc, "21x21 membrane omega1 vs continuum, rad/s");
    /* and the lumped grid's own value (chain formula per direction) within 0.1 % */
    CHECK_NEAR(w, wl, 1e-3 * wl, "21x21 membrane omega1 vs lumped formula");
    w = measure_omega(21, 11, 10, 5, 0.2, 100, &wl, &wc);
    CHECK_NEAR(w, wc, 0.02 * wc, "rectangular 10 x 5 m membrane omega1 vs continuum");
    /* 2-d string: l = 10 m, T = 1000 N, rho = 2 kg/m (the membrane's section);
     * docs/model.md §3: the 40-segment chain is 0.077 % below (pi/l) sqrt(T/rho); 0.5 % */
    w = measure_omega(41, 1, 10, 0, 2.0, 1000, &wl, &wc);
    CHECK_NEAR(wc, M_PI / 10 * sqrt(1000 / 2.0), 1e-9, "string omega1 = (pi/l) sqrt(T/rho)");
    CHECK_NEAR(w, wc, 0.005 * wc, "40-segment string omega1 vs string, rad/s");
    dCloseODE();
    return fx_check_report();
}
