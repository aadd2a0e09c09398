/* tests/lib/plugin_ref.c — the system of examples/ode_plugin/main.c built
 * and run by flexode itself: bodies made by fx_world_add_body, the tug's
 * thrust an fx_thruster, stepped by fx_world_step (flexode's own ODE step),
 * printed in the example's format. The install test compares the two to
 * 1e-12. Usage: plugin_ref [seconds] [perturb] — "perturb" scales the thrust
 * by 1 + 1e-6 (the negative control: the comparison must then fail). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexode/flexode.h"

static fx_body *body(fx_world *w, const char *name, double m, double Ixx, double Iyy, double Izz, double x, double y,
                     double z, double wx, fx_err *err)
{
    fx_body_def d = fx_body_def_default();
    d.name = name;
    d.mass = m;
    d.inertia[0] = Ixx;
    d.inertia[4] = Iyy;
    d.inertia[8] = Izz;
    fx_v3_set(d.pos_w, x, y, z);
    fx_v3_set(d.omega_b, wx, 0, 0);
    return fx_world_add_body(w, &d, err);
}

int main(int argc, char **argv)
{
    const double h = 0.002, duration = argc > 1 ? atof(argv[1]) : 20.0;
    double thrust = 20 * (argc > 2 && !strcmp(argv[2], "perturb") ? 1 + 1e-6 : 1);
    dInitODE2(0);
    fx_err err;
    fx_world *w = fx_world_create(h);
    fx_body *bus = body(w, "bus", 3000, 2000, 8000, 8000, 0, 0, 0, 0.05, &err);
    fx_body *tug = body(w, "tug", 500, 50, 50, 50, 51, 0, 0.3, 0, &err);
    fx_thruster th = {.body = tug, .force = {thrust, 0, 0}, .frame = FX_FRAME_WORLD, .t_on = 0, .t_off = INFINITY};
    snprintf(th.name, sizeof th.name, "tug");
    if (!bus || !tug || !fx_world_add_thruster(w, &th)) { fprintf(stderr, "plugin_ref: %s\n", err.msg); return 1; }
    fx_panel_params pp[2];
    for (int i = 0; i < 2; i++) {
        double s = i == 0 ? 1.0 : -1.0;
        memset(&pp[i], 0, sizeof pp[i]);
        pp[i].length = 5; pp[i].ej = 1840; pp[i].mu = 10; pp[i].width = 1; pp[i].modes = 3;
        fx_v3_set(pp[i].root_g, 0.8, s, 0);
        fx_v3_set(pp[i].span_b, 0, s, 0);
        fx_v3_set(pp[i].bend_b, 0, 0, 1);
        pp[i].break_q = INFINITY;
    }
    const double I_bus[9] = {2000, 0, 0, 0, 8000, 0, 0, 0, 8000}, com[3] = {0, 0, 0};
    fx_elem *panels = fx_modal_create(bus, 3000, I_bus, com, pp, 2, &err);
    fx_tether_params tp = {.l0 = 50, .ct = 1558, .dt = 0, .density = 0.01123, .segments = 20, .modes = 1};
    const double attach[3] = {1, 0, 0.3}, centre[3] = {0, 0, 0};
    if (!panels || fx_world_add_elem(w, panels, &err)) { fprintf(stderr, "plugin_ref: %s\n", err.msg); return 1; }
    fx_elem *tether = fx_tether_create("lumped", &tp, bus, attach, tug, centre, &err);
    if (!tether || fx_world_add_elem(w, tether, &err)) { fprintf(stderr, "plugin_ref: %s\n", err.msg); return 1; }
    long n = (long)(duration / h + 0.5);
    for (long k = 0; k <= n; k++) {
        if (k % 50 == 0)
            printf("%.17g %.17g %.17g %.17g\n", k * h, fx_modal_tip(panels, 0), fx_modal_tip(panels, 1),
                   ((const fx_tether *)tether)->tension_b);
        if (k == n) break;
        if (fx_world_step(w)) { fprintf(stderr, "plugin_ref: %s\n", w->err.msg); return 1; }
    }
    fx_world_destroy(w);
    dCloseODE();
    return 0;
}
