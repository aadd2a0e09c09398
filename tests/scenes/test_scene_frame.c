/* tests/scenes/test_scene_frame.c — a frame body built by the generic
 * builder (scenarios/scenes/net_catch.cfg, no controller; docs/scenes.md
 * "Frames, membranes and compliant pairs"). Oracles:
 *   - mass: the frame's mass key (50 kg) plus the membrane's boundary nodes
 *     (fx_membrane_boundary_mass), and the frame with all nodes weighs
 *     50 kg + sigma L^2 (the lumped node masses sum to the membrane's), 1e-12;
 *   - inertia 0,0,0: four bars of mass m_b = M / 4 and square section b, side
 *     L, in the x-z plane (two along z at x = -+L/2, two along x at
 *     z = -+L/2); each a box about its centre plus the parallel-axis term:
 *       Ixx = Izz = 2 m_b [(b^2 + L^2)/12 + b^2/6 + L^2/4]
 *       Iyy = 4 m_b [(b^2 + L^2)/12 + L^2/4], products 0; 1e-12 relative;
 *   - collide = 1: four box geoms on the frame body (bars b x b x L and
 *     L x b x b) and the cylinder's, five in the space.
 * Negative control: a frame given inertia 5,6,7 keeps it. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "membrane.h"
#include "scene_build.h"

static void inertia_of(const fx_body *b, double I[9], double *mass)
{
    dMass m;
    dBodyGetMass(b->id, &m);
    *mass = m.mass;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) I[3 * r + c] = m.I[4 * r + c];
}

static void build(const char *path, int given, fx_built *bt, fx_scene *sc)
{
    fx_err err = {{0}};
    fx_scene_init(sc);
    CHECK(fx_scene_load(sc, path, &err) == FX_OK, "%s", err.msg);
    CHECK(fx_scene_set(sc, "bodies.net_frame.collide", "1", "test", &err) == FX_OK, "%s", err.msg);
    if (given) CHECK(fx_scene_set(sc, "bodies.net_frame.inertia", "5,6,7", "test", &err) == FX_OK, "%s", err.msg);
    CHECK(fx_scene_validate(sc, &err) == FX_OK, "%s", err.msg);
    CHECK(fx_scene_build(sc, bt, &err) == FX_OK, "%s", err.msg);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "net_catch.cfg";
    static fx_scene sc;
    fx_built bt;
    dInitODE2(0);
    build(path, 0, &bt, &sc);
    CHECK(sc.nmembranes == 1 && bt.membranes[0], "one membrane built");
    if (!bt.membranes[0]) return fx_check_report();
    const fx_scene_body *fb = &sc.bodies[0];
    const double L = fb->dims[0], b = fb->dims[1], sigma = sc.membranes[0].density;
    double I[9], M;
    inertia_of(bt.bodies[0], I, &M);
    double mbound = fx_membrane_boundary_mass(bt.membranes[0]);
    CHECK(mbound > 0, "boundary nodes have mass (%g kg)", mbound);
    CHECK_NEAR(M, fb->mass + mbound, 1e-12 * M, "frame mass = mass key + boundary nodes");
    double interior = fx_membrane_mass(bt.membranes[0]) - mbound;
    CHECK_NEAR(M + interior, fb->mass + sigma * L * L, 1e-12 * M, "frame + interior nodes = 50 kg + sigma L^2");
    double mb = M / 4;
    double ixx = 2 * mb * ((b * b + L * L) / 12 + b * b / 6 + L * L / 4), iyy = 4 * mb * ((b * b + L * L) / 12 + L * L / 4);
    CHECK_NEAR(I[0], ixx, 1e-12 * ixx, "frame Ixx");
    CHECK_NEAR(I[4], iyy, 1e-12 * iyy, "frame Iyy");
    CHECK_NEAR(I[8], ixx, 1e-12 * ixx, "frame Izz");
    double off = fabs(I[1]) + fabs(I[2]) + fabs(I[5]);
    CHECK(off <= 1e-12 * iyy, "frame products of inertia %g, want 0", off);
    printf("frame: M = %.6f kg (boundary nodes %.6f kg), I = %.6f, %.6f, %.6f kg m^2\n", M, mbound, I[0], I[4], I[8]);

    /* collide = 1: the bars are box geoms on the frame body */
    int n = dSpaceGetNumGeoms(bt.w->space), boxes = 0;
    CHECK(n == 5, "geoms in the space: %d, want 4 bars + the cylinder", n);
    for (int i = 0; i < n; i++) {
        dGeomID g = dSpaceGetGeom(bt.w->space, i);
        if (dGeomGetClass(g) != dBoxClass || dGeomGetBody(g) != bt.bodies[0]->id) continue;
        dVector3 s;
        dGeomBoxGetLengths(g, s);
        double lo = fmin(s[0], fmin(s[1], s[2])), hi = fmax(s[0], fmax(s[1], s[2]));
        CHECK(lo == b && hi == L && s[1] == b, "bar %g x %g x %g: want b x b x L or L x b x b", s[0], s[1], s[2]);
        boxes++;
    }
    CHECK(boxes == 4, "%d box geoms on the frame, want 4", boxes);
    fx_built_free(&bt);

    /* negative control: a given inertia stays, the mass still takes the boundary nodes */
    build(path, 1, &bt, &sc);
    inertia_of(bt.bodies[0], I, &M);
    CHECK(I[0] == 5 && I[4] == 6 && I[8] == 7, "given inertia 5,6,7 kept: %g %g %g", I[0], I[4], I[8]);
    CHECK_NEAR(M, sc.bodies[0].mass + fx_membrane_boundary_mass(bt.membranes[0]), 1e-12 * M, "given inertia: mass");
    fx_built_free(&bt);
    dCloseODE();
    return fx_check_report();
}
