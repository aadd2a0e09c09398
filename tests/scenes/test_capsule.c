/* tests/scenes/test_capsule.c — bodies with inertia 0,0,0 get the inertia
 * of their shape as a uniform solid (docs/scenes.md "Shapes"), and a capsule
 * that collides gets an ODE capsule geom of its dims. Oracles, the closed
 * forms of a uniform solid of mass m about its centre:
 *   sphere radius r:          I = 2/5 m r^2
 *   box a x b x c:            Ixx = m (b^2 + c^2) / 12 (and cyclic)
 *   cylinder r, length L (z): Izz = m r^2 / 2, Ixx = Iyy = m (3 r^2 + L^2) / 12
 *   capsule r, cylinder part L (z), density rho = m / (pi r^2 L + 4/3 pi r^3):
 *     m_c = rho pi r^2 L (cylinder), m_s = rho 4/3 pi r^3 (both hemispheres);
 *     Izz = m_c r^2 / 2 + m_s 2/5 r^2 (each hemisphere about its own axis: 2/5 m_h r^2);
 *     Ixx = m_c (r^2 / 4 + L^2 / 12) + m_s (2/5 r^2 + L^2 / 4 + 3/8 L r):
 *       a hemisphere of mass m_h has 2/5 m_h r^2 about a diameter of its flat
 *       face and its centre of mass at 3r/8 from that face; moved by the
 *       parallel-axis theorem from its CoM (2/5 - 9/64) m_h r^2 to the
 *       capsule's centre at L/2 + 3r/8: 2/5 m_h r^2 + m_h (L^2/4 + 3/8 L r).
 * Products of inertia are zero for all four. Tolerance 1e-12 relative (the
 * same formulas up to rounding). The capsule's is also ODE's own
 * (dMassSetCapsuleTotal, the mass its geom would get) to 1e-12. Negative
 * control: a capsule given an inertia keeps it. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "scene_build.h"

static void body(fx_scene *sc, const char *name, const char *shape, double m, double d0, double d1, double d2, double x,
                 int solid, int collide)
{
    fx_err err = {{0}};
    fx_scene_body *b = fx_scene_add(sc, "bodies", name, &err);
    CHECK(b != NULL, "%s", err.msg);
    if (!b) return;
    snprintf(b->shape, sizeof b->shape, "%s", shape);
    b->mass = m;
    fx_v3_set(b->dims, d0, d1, d2);
    fx_v3_set(b->pos, x, 0, 0);
    b->collide = collide;
    if (solid) fx_v3_set(b->inertia, 0, 0, 0);
    else fx_v3_set(b->inertia, 5, 6, 7);
}

static void inertia_of(const fx_built *bt, int i, double I[9])
{
    dMass m;
    dBodyGetMass(bt->bodies[i]->id, &m);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) I[3 * r + c] = m.I[4 * r + c];
}

static void check_diag(const double I[9], double xx, double yy, double zz, const char *what)
{
    char l[96];
    const double want[3] = {xx, yy, zz};
    for (int k = 0; k < 3; k++) {
        snprintf(l, sizeof l, "%s I%c%c", what, "xyz"[k], "xyz"[k]);
        CHECK_NEAR(I[4 * k], want[k], 1e-12 * want[k], l);
    }
    double off = fabs(I[1]) + fabs(I[2]) + fabs(I[5]) + fabs(I[3]) + fabs(I[6]) + fabs(I[7]);
    CHECK(off <= 1e-15 * (xx + yy + zz), "%s: products of inertia %g, want 0", what, off);
}

int main(void)
{
    static fx_scene sc;
    fx_err err = {{0}};
    fx_built bt;
    dInitODE2(0);
    fx_scene_init(&sc);
    const double r = 0.4, L = 1.2, m = 100;
    body(&sc, "caps", "capsule", m, r, L, 0, 0, 1, 1);
    body(&sc, "ball", "sphere", 30, 0.5, 0, 0, 5, 1, 0);
    body(&sc, "crate", "box", 12, 1.0, 2.0, 3.0, 10, 1, 0);
    body(&sc, "drum", "cylinder", 8, 0.3, 2.0, 0, 15, 1, 0);
    body(&sc, "given", "capsule", m, r, L, 0, 20, 0, 0);
    CHECK(fx_scene_validate(&sc, &err) == FX_OK, "%s", err.msg);
    CHECK(fx_scene_build(&sc, &bt, &err) == FX_OK, "%s", err.msg);
    double I[9];

    double rho = m / (M_PI * r * r * L + 4.0 / 3.0 * M_PI * r * r * r);
    double mc = rho * M_PI * r * r * L, ms = rho * 4.0 / 3.0 * M_PI * r * r * r;
    double izz = mc * r * r / 2 + ms * 0.4 * r * r;
    double ixx = mc * (r * r / 4 + L * L / 12) + ms * (0.4 * r * r + L * L / 4 + 0.375 * L * r);
    inertia_of(&bt, 0, I);
    check_diag(I, ixx, ixx, izz, "capsule r 0.4, L 1.2, 100 kg");
    dMass om;
    dMassSetCapsuleTotal(&om, m, 3, r, L);
    check_diag(I, om.I[0], om.I[5], om.I[10], "capsule vs ODE dMassSetCapsuleTotal");
    inertia_of(&bt, 1, I);
    check_diag(I, 0.4 * 30 * 0.25, 0.4 * 30 * 0.25, 0.4 * 30 * 0.25, "sphere r 0.5, 30 kg");
    inertia_of(&bt, 2, I);
    check_diag(I, 12 * (4 + 9) / 12.0, 12 * (1 + 9) / 12.0, 12 * (1 + 4) / 12.0, "box 1 x 2 x 3, 12 kg");
    inertia_of(&bt, 3, I);
    check_diag(I, 8 * (3 * 0.09 + 4) / 12, 8 * (3 * 0.09 + 4) / 12, 8 * 0.09 / 2, "cylinder r 0.3, L 2, 8 kg");
    inertia_of(&bt, 4, I); /* negative control: the given inertia stays */
    check_diag(I, 5, 6, 7, "capsule given inertia 5,6,7");

    /* the collision geom is an ODE capsule of the scene's dims */
    dGeomID g = bt.bodies[0]->geom;
    CHECK(g && dGeomGetClass(g) == dCapsuleClass, "collide = 1 capsule: a dCapsuleClass geom");
    if (g && dGeomGetClass(g) == dCapsuleClass) {
        dReal gr, gl;
        dGeomCapsuleGetParams(g, &gr, &gl);
        CHECK(gr == r && gl == L, "capsule geom radius %g length %g, want %g %g", gr, gl, r, L);
    }
    fx_built_free(&bt);
    dCloseODE();
    return fx_check_report();
}
