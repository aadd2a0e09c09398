/* tests/scenes/test_scene_momentum.c — a scene with every element kind
 * (tests/scenes/all_kinds.cfg: bodies, a two-panel modal appendage, tethers,
 * a thruster) built by the scene builder conserves the total linear momentum
 * without thrust: every force is internal and ODE advances each body by F h,
 * so the sum changes only by rounding. Oracle: |p(t) - p(0)| <= 1e-9 sum m|v|
 * (issue 9): ab a spring and bc a lumped chain (both exchange momentum
 * exactly, docs/model.md §3), ac a spring. The modal tether is not exact by
 * design: docs/model.md §3, "dP/dt = F holds up to the inertial forcing,
 * bounded by m_t |a_perp|"; with ac modal the test checks that bound,
 * |dp| <= m_t sum (|dv_A| + |dv_C|) over the steps (its ends' velocity changes).
 * The host a spins slowly (0.02 rad/s): the modal appendage's momentum is
 * exact up to a per-step prediction error O(h^2 |w|^2) (flex/modal.c), which
 * at the spins of a tumbling host exceeds 1e-9 of this scene's momentum. Negative control: with
 * the thruster on from t = 0 (body frame), p changes by its impulse, which
 * the world integrates (fx_thruster.impulse): p(t) - p(0) = impulse within
 * the same 1e-9, and that change is far above the tolerance. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "scene_build.h"

static double scale_of(const fx_world *w)
{
    double s = 0;
    for (int i = 0; i < w->nbodies; i++) {
        const dReal *v = dBodyGetLinearVel(w->bodies[i]->id);
        double vv[3] = {v[0], v[1], v[2]};
        s += fx_body_mass(w->bodies[i]) * fx_v3_norm(vv);
    }
    return s;
}

static double bound; /* kg m/s, m_t sum (|dv_A| + |dv_C|) at the modal tether ac's ends */

static void run(const char *path, const char *bc_model, int thrust, double *dp, double *scale, double *imp_err)
{
    static fx_scene sc;
    fx_err err = {{0}};
    fx_built b;
    fx_scene_init(&sc);
    CHECK(fx_scene_load(&sc, path, &err) == FX_OK, "%s", err.msg);
    CHECK(fx_scene_set(&sc, "tethers.ac.model", bc_model, "test", &err) == FX_OK, "%s", err.msg);
    if (thrust) CHECK(fx_scene_set(&sc, "thrusters.kick.t_on", "0", "test", &err) == FX_OK, "%s", err.msg);
    CHECK(fx_scene_validate(&sc, &err) == FX_OK, "%s", err.msg);
    CHECK(sc.nbodies == 3 && sc.npanels == 2 && sc.ntethers == 3 && sc.nthrusters == 1, "every kind in the scene");
    CHECK(fx_scene_build(&sc, &b, &err) == FX_OK, "%s", err.msg);
    double p0[3], p[3], d[3];
    fx_world_momentum(b.w, p0);
    *scale = scale_of(b.w);
    long n = (long)(sc.run.duration / sc.run.dt + 0.5);
    const fx_scene_tether *ac = &sc.tethers[2];
    const fx_body *ba = b.bodies[fx_scene_body_index(&sc, ac->a)], *bb = b.bodies[fx_scene_body_index(&sc, ac->b)];
    double mt = ac->density * ac->l0, va[3], vb[3], d1[3], d2[3];
    bound = 0;
    for (long k = 0; k < n; k++) {
        fx_body_point_vel_w(ba, ac->a_point, va);
        fx_body_point_vel_w(bb, ac->b_point, vb);
        int src = fx_world_step(b.w);
        CHECK(src == FX_OK, "step: %s", b.w->err.msg);
        if (src) break;
        fx_body_point_vel_w(ba, ac->a_point, d1);
        fx_body_point_vel_w(bb, ac->b_point, d2);
        fx_v3_sub(d1, d1, va);
        fx_v3_sub(d2, d2, vb);
        bound += mt * (fx_v3_norm(d1) + fx_v3_norm(d2)); /* m_t |A''| h + m_t |B''| h */
    }
    fx_world_momentum(b.w, p);
    fx_v3_sub(d, p, p0);
    *dp = fx_v3_norm(d);
    double e[3];
    fx_v3_sub(e, d, b.thrusters[0]->impulse);
    *imp_err = fx_v3_norm(e);
    fx_built_free(&b);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "all_kinds.cfg";
    dInitODE2(0);
    double dp, scale, ie;
    run(path, "spring", 0, &dp, &scale, &ie);
    printf("no thrust: |dp| = %.3g kg m/s over 20 s, sum m|v| = %.4g kg m/s\n", dp, scale);
    CHECK_NEAR(dp, 0.0, 1e-9 * scale, "momentum without thrust (internal forces only)");
    run(path, "modal", 0, &dp, &scale, &ie);
    printf("modal ac: |dp| = %.3g kg m/s, documented bound m_t sum |dv| = %.3g kg m/s\n", dp, bound);
    CHECK(dp <= bound, "modal tether within docs/model.md §3's bound: |dp| = %g > %g", dp, bound);
    run(path, "spring", 1, &dp, &scale, &ie);
    printf("thrust on: |dp| = %.4g kg m/s, |dp - impulse| = %.3g\n", dp, ie);
    CHECK(dp > 1e3 * 1e-9 * scale, "negative control: the thruster changes p (|dp| = %g)", dp);
    CHECK_NEAR(ie, 0.0, 1e-9 * scale, "momentum change = thruster impulse");
    dCloseODE();
    return fx_check_report();
}
