/* examples/ode_plugin/main.c — a plain ODE program that owns its world, its
 * bodies and its loop, and adds flexode elements to them: two cantilever
 * solar panels (modal appendage) on a bus, and a 20-segment lumped-mass
 * tether from the bus to a tug that it thrusts along x itself. Prints, every
 * 0.1 s, t, the panels' tip deflections (m) and the tether tension at the
 * tug (N), with 17 digits.
 *
 *   cc main.c $(pkg-config --cflags --libs flexode) -o ode_plugin && ./ode_plugin [seconds]
 *
 * What flexode needs from the loop: fx_world_step_forces() after the
 * program's own forces and before its dWorldStep, fx_world_step_state()
 * after it (docs/api.md). */
#include <stdio.h>
#include <stdlib.h>

#include <ode/ode.h>
#include <flexode/flexode.h>

static dBodyID make_body(dWorldID world, double m, double Ixx, double Iyy, double Izz, double x, double y, double z)
{
    dBodyID b = dBodyCreate(world);
    dMass mass;
    dMassSetZero(&mass);
    dMassSetParameters(&mass, m, 0, 0, 0, Ixx, Iyy, Izz, 0, 0, 0);
    dBodySetMass(b, &mass);
    dBodySetPosition(b, x, y, z);
    return b;
}

static int fail(const char *what, const fx_err *err)
{
    fprintf(stderr, "ode_plugin: %s: %s\n", what, err->msg);
    return 1;
}

int main(int argc, char **argv)
{
    const double h = 0.002, duration = argc > 1 ? atof(argv[1]) : 20.0;
    dInitODE2(0);
    /* the program's own world and bodies */
    dWorldID world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, 0);
    dBodyID bus = make_body(world, 3000, 2000, 8000, 8000, 0, 0, 0);
    dBodySetAngularVel(bus, 0.05, 0, 0); /* spinning about x */
    dBodyID tug = make_body(world, 500, 50, 50, 50, 51, 0, 0.3);

    /* flexode on top: a world that borrows the ODE world, the two bodies */
    fx_err err;
    fx_world *fx = fx_world_create_on(world, h);
    fx_body *fbus = fx_world_attach_body(fx, bus, "bus", &err);
    fx_body *ftug = fx_world_attach_body(fx, tug, "tug", &err);
    if (!fx || !fbus || !ftug) return fail("attach", &err);

    /* two 5 m panels at (0.8, +-1, 0) spanning +-y, bending along z; the
     * bus's ODE mass becomes bus + undeformed panels (their CoM, 0.026 m fore) */
    fx_panel_params pp[2];
    for (int i = 0; i < 2; i++) {
        double s = i == 0 ? 1.0 : -1.0;
        pp[i] = (fx_panel_params){.length = 5, .ej = 1840, .mu = 10, .zeta = 0, .width = 1, .modes = 3,
                                  .root_g = {0.8, s, 0}, .span_b = {0, s, 0}, .bend_b = {0, 0, 1}, .break_q = INFINITY};
    }
    const double I_bus[9] = {2000, 0, 0, 0, 8000, 0, 0, 0, 8000}, com_bus[3] = {0, 0, 0};
    fx_elem *panels = fx_modal_create(fbus, 3000, I_bus, com_bus, pp, 2, &err);
    if (!panels || fx_world_add_elem(fx, panels, &err)) return fail("panels", &err);

    /* the tether: 50 m, 1558 N/m, 0.01123 kg/m in 20 segments, from (1, 0, 0.3) on the bus to the tug's centre */
    fx_tether_params tp = {.l0 = 50, .ct = 1558, .dt = 0, .density = 0.01123, .segments = 20, .modes = 1};
    const double attach[3] = {1, 0, 0.3}, centre[3] = {0, 0, 0};
    fx_elem *tether = fx_tether_create("lumped", &tp, fbus, attach, ftug, centre, &err);
    if (!tether || fx_world_add_elem(fx, tether, &err)) return fail("tether", &err);

    /* the program's loop */
    long n = (long)(duration / h + 0.5);
    for (long k = 0; k <= n; k++) {
        if (k % 50 == 0)
            printf("%.17g %.17g %.17g %.17g\n", k * h, fx_modal_tip(panels, 0), fx_modal_tip(panels, 1),
                   ((const fx_tether *)tether)->tension_b);
        if (k == n) break;
        dBodyAddForce(tug, 20, 0, 0);                           /* its own forces first */
        if (fx_world_step_forces(fx)) return fail("forces", &fx->err);
        dWorldStep(world, h);                                   /* its own step */
        if (fx_world_step_state(fx)) return fail("state", &fx->err);
    }
    for (int i = 0; i < fx->nevents; i++)
        fprintf(stderr, "event t = %g %s %s\n", fx->events[i].t, fx->events[i].kind, fx->events[i].detail);

    fx_world_destroy(fx);      /* flexode's part; the ODE world and bodies stay the program's */
    dWorldDestroy(world);
    dCloseODE();
    return 0;
}
