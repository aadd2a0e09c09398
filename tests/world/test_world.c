/* tests/world/test_world.c — the world step's rigid-body bookkeeping against
 * closed forms (docs/model.md, "The step"): one explicit step of a free body
 * is v' = v + h F / m, w' = w + h I^-1 (r x F) (no gyroscopic term at rest), so
 * every check below is exact to rounding; tolerances 1e-12 relative. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "same_state.h"
#include "world.h"

static fx_body *body(fx_world *w, double m, double J, const double pos[3])
{
    fx_body_def d = fx_body_def_default();
    fx_err err;
    d.name = "b";
    d.mass = m;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = J;
    memcpy(d.pos_w, pos, sizeof d.pos_w);
    return fx_world_add_body(w, &d, &err);
}

/* An element that logs its apply: the pass order of fx_world_step_forces. */
typedef struct log_elem {
    fx_elem base;
    char id;
    char *log;
} log_elem;

static int log_apply(fx_elem *e, fx_world *w)
{
    (void)w;
    log_elem *l = (log_elem *)e;
    size_t n = strlen(l->log);
    l->log[n] = l->id;
    l->log[n + 1] = 0;
    return FX_OK;
}

static double log_energy(const fx_elem *e) { (void)e; return 0; }

static const fx_elem_ops log_ops[3] = {
    {.kind = "log0", .pass = 0, .apply = log_apply, .energy = log_energy},
    {.kind = "log1", .pass = 1, .apply = log_apply, .energy = log_energy},
    {.kind = "log2", .pass = 2, .apply = log_apply, .energy = log_energy},
};

int main(void)
{
    dInitODE2(0);
    const double h = 0.01, m = 2.0, J = 0.5;
    /* a force at a point off the CoM: torque r x F (r = (0, 1, 0), F = (3, 0, 0): tau = (0, 0, -3)) */
    {
        fx_world *w = fx_world_create(h);
        fx_body *b = body(w, m, J, (double[3]){0, 0, 0});
        double f[3] = {3, 0, 0}, p[3] = {0, 1, 0};
        fx_body_add_force_at(b, f, p);
        CHECK(fx_world_step(w) == FX_OK, "step");
        const dReal *om = dBodyGetAngularVel(b->id), *v = dBodyGetLinearVel(b->id);
        CHECK_NEAR(om[2], h * (-3.0) / J, 1e-12, "force at (0,1,0): w_z = h (r x F)_z / J (rad/s)");
        CHECK_NEAR(fabs(om[0]) + fabs(om[1]), 0, 1e-15, "no other rotation");
        CHECK_NEAR(v[0], h * 3.0 / m, 1e-12, "v_x = h F / m (m/s)");
        /* the velocity of a body point: v + w x r, r = R (1, 0, 0) (the body turned by w h) */
        double pv[3], R[9], rw[3], wv[3], wo[3] = {om[0], om[1], om[2]};
        fx_body_rot(b, R);
        fx_m3_mul(rw, R, (double[3]){1, 0, 0});
        fx_v3_cross(wv, wo, rw);
        fx_body_point_vel_w(b, (double[3]){1, 0, 0}, pv);
        CHECK_NEAR(pv[1], v[1] + wv[1], 1e-15, "point (1,0,0) velocity y = (v + w x r)_y (m/s)");
        CHECK(fabs(wv[1]) > 0.05, "the check above sees the rotation (w x r)_y = %g m/s", wv[1]);
        /* a CoM shift keeps the body's points where they are: the new CoM (0, 0.5, 0) moves at v + w x R d */
        double I[9] = {J, 0, 0, 0, J, 0, 0, 0, J}, c[3] = {0, 0.5, 0}, v0[3] = {v[0], v[1], v[2]}, dw[3];
        fx_m3_mul(dw, R, c);
        fx_v3_cross(wv, wo, dw);
        fx_body_set_mass(b, m, I, c);
        v = dBodyGetLinearVel(b->id);
        CHECK_NEAR(v[0], v0[0] + wv[0], 1e-15, "re-centred CoM velocity x = (v + w x R d)_x (m/s)");
        CHECK(fabs(wv[0]) > 0.02, "the check above sees the shift (w x R d)_x = %g m/s", wv[0]);
        fx_world_destroy(w);
    }
    /* a thruster on from t = 0: after n steps its impulse is F n h, the body's momentum too,
     * and the clock reads n h */
    {
        fx_world *w = fx_world_create(h);
        fx_body *b = body(w, m, J, (double[3]){0, 0, 0});
        fx_thruster th = {.body = b, .frame = FX_FRAME_WORLD, .force = {0, 4, 0}, .t_on = 0, .t_off = INFINITY};
        fx_thruster *t = fx_world_add_thruster(w, &th);
        int rc = 0;
        for (int k = 0; k < 10 && !rc; k++) rc = fx_world_step(w);
        CHECK(rc == FX_OK, "10 steps");
        CHECK_NEAR(w->t, 10 * h, 1e-15, "clock after 10 steps (s)");
        CHECK_NEAR(t->impulse[1], 4.0 * 10 * h, 1e-12, "thruster impulse F t (N s)");
        CHECK_NEAR(m * dBodyGetLinearVel(b->id)[1], 4.0 * 10 * h, 1e-12, "body momentum F t (N s)");
        /* on at t_on = 0.05 s: fires in steps starting at t >= t_on, i.e. 5 of the next 10 */
        fx_thruster th2 = {.body = b, .frame = FX_FRAME_WORLD, .force = {1, 0, 0}, .t_on = 0.15, .t_off = INFINITY};
        fx_thruster *t2 = fx_world_add_thruster(w, &th2);
        for (int k = 0; k < 10 && !rc; k++) rc = fx_world_step(w);
        CHECK_NEAR(t2->impulse[0], 1.0 * 5 * h, 1e-12, "thruster on at t_on = 0.15 s: impulse after t = 0.2 s (N s)");
        /* an event raised in advance carries the bodies' new time */
        fx_world_event(w, "probe", "x");
        CHECK_NEAR(w->events[w->nevents - 1].t, 20 * h, 1e-15, "event time after 20 steps (s)");
        fx_world_destroy(w);
    }
    /* one island (engine/world.c): a world links its bodies without a geom by
     * null joints so ODE steps them in one job; the claim is that each body's
     * state is bit for bit what it is when stepped alone (a null joint has no
     * constraint rows). Oracle: the same three spinning, pushed bodies in a
     * linked world and each alone in a bare ODE world; memcmp of position,
     * quaternion and velocities after 500 steps. Negative control: the link
     * exists (the first body has two joints, the bare worlds' none), and a
     * body with a geom is not linked. */
    {
        fx_world *w = fx_world_create(h);
        fx_body *bs[3];
        dWorldID bare[3];
        dBodyID alone[3];
        for (int i = 0; i < 3; i++) {
            fx_body_def d = fx_body_def_default();
            fx_err err;
            d.name = "spinner";
            d.mass = 2.0 + i;
            d.inertia[0] = 0.5 + 0.1 * i; d.inertia[4] = 0.9; d.inertia[8] = 1.3 - 0.2 * i; d.inertia[1] = d.inertia[3] = 0.05;
            d.pos_w[0] = i;
            d.omega_b[0] = 0.3; d.omega_b[1] = -0.2 * i; d.omega_b[2] = 0.7;
            bs[i] = fx_world_add_body(w, &d, &err);
            bare[i] = dWorldCreate();
            dWorldSetGravity(bare[i], 0, 0, 0);
            alone[i] = dBodyCreate(bare[i]);
            dMass ms;
            dBodyGetMass(bs[i]->id, &ms);
            dBodySetMass(alone[i], &ms);
            const dReal *x = dBodyGetPosition(bs[i]->id), *q = dBodyGetQuaternion(bs[i]->id), *om = dBodyGetAngularVel(bs[i]->id);
            dBodySetPosition(alone[i], x[0], x[1], x[2]);
            dBodySetQuaternion(alone[i], q);
            dBodySetAngularVel(alone[i], om[0], om[1], om[2]);
        }
        fx_body_def g = fx_body_def_default();
        fx_err err;
        g.name = "solid";
        g.mass = 1;
        g.inertia[0] = g.inertia[4] = g.inertia[8] = 0.1;
        g.shape = FX_SHAPE_SPHERE;
        g.dims[0] = 0.2;
        g.collide = 1;
        fx_body *sb = fx_world_add_body(w, &g, &err);
        CHECK(dBodyGetNumJoints(bs[0]->id) == 2 && dBodyGetNumJoints(bs[2]->id) == 1,
              "bodies without a geom are linked to the first (joints: %d, %d)", dBodyGetNumJoints(bs[0]->id),
              dBodyGetNumJoints(bs[2]->id));
        CHECK(dBodyGetNumJoints(sb->id) == 0, "a body with a geom is not linked (%d joints)", dBodyGetNumJoints(sb->id));
        int rc = FX_OK;
        for (int k = 0; k < 500 && !rc; k++) {
            for (int i = 0; i < 3; i++) {
                dBodyAddForce(bs[i]->id, 1.0 + i, 0.5, -0.25 * i);
                dBodyAddRelTorque(bs[i]->id, 0.01, 0.02 * i, -0.01);
                dBodyAddForce(alone[i], 1.0 + i, 0.5, -0.25 * i);
                dBodyAddRelTorque(alone[i], 0.01, 0.02 * i, -0.01);
                dWorldStep(bare[i], h);
            }
            rc = fx_world_step(w);
        }
        CHECK(rc == FX_OK, "500 steps");
        for (int i = 0; i < 3; i++) {
            CHECK(fx_test_same_body(bs[i]->id, alone[i]), "body %d in the linked world is bit for bit the body stepped alone", i);
            dWorldDestroy(bare[i]);
        }
        CHECK(fabs(dBodyGetAngularVel(bs[1]->id)[1] - dBodyGetAngularVel(bs[0]->id)[1]) > 1e-3,
              "the bodies differ from each other (the comparison is not of identical states)");
        fx_world_destroy(w);
        /* a borrowed world (the plugin's) leaves the caller's joints alone */
        dWorldID own = dWorldCreate();
        fx_world *wb = fx_world_create_on(own, h);
        fx_body *b1 = body(wb, m, J, (double[3]){0, 0, 0}), *b2 = body(wb, m, J, (double[3]){1, 0, 0});
        CHECK(dBodyGetNumJoints(b1->id) == 0 && dBodyGetNumJoints(b2->id) == 0, "a borrowed world adds no joint");
        fx_world_destroy(wb);
        dWorldDestroy(own);
    }
    /* The force pass (world.h): every pass-0 element, then every pass-1
     * element, each in the order registered; an element of another pass
     * never applies. Registered a1 b0 c1 d0 e2 f0: two steps log "bdfac" twice. */
    {
        fx_world *w = fx_world_create(h);
        fx_err err;
        char log[64] = "";
        const char ids[] = "abcdef";
        const int pass[] = {1, 0, 1, 0, 2, 0};
        for (int i = 0; i < 6; i++) {
            log_elem *l = calloc(1, sizeof *l);
            l->base.ops = &log_ops[pass[i]];
            snprintf(l->base.name, sizeof l->base.name, "log%c", ids[i]);
            l->id = ids[i];
            l->log = log;
            CHECK(fx_world_add_elem(w, &l->base, &err) == FX_OK, "add element %c", ids[i]);
        }
        CHECK(fx_world_step(w) == FX_OK && fx_world_step(w) == FX_OK, "two steps");
        CHECK(strcmp(log, "bdfacbdfac") == 0, "pass 0 in order, then pass 1 in order, pass 2 never: %s", log);
        /* negative control: the registration order itself is another order */
        CHECK(strncmp(log, "abcdf", 5) != 0, "the check above tells the pass order from the registration order");
        fx_world_destroy(w);
    }
    /* fx_body's pointers into the ODE body are what the accessors return,
     * after steps and after a re-centring (fx_body_set_mass) */
    {
        fx_world *w = fx_world_create(h);
        fx_body *b = body(w, m, J, (double[3]){1, 2, 3});
        dBodySetAngularVel(b->id, 0.1, 0.2, 0.3);
        for (int k = 0; k < 5; k++) CHECK(fx_world_step(w) == FX_OK, "step");
        double I[9] = {J, 0, 0, 0, J, 0, 0, 0, J}, com[3] = {0.1, 0, 0};
        fx_body_set_mass(b, m, I, com);
        CHECK(fx_world_step(w) == FX_OK, "step");
        dBodyID id = b->id;
        CHECK(b->pos == dBodyGetPosition(id) && b->R == dBodyGetRotation(id) && b->quat == dBodyGetQuaternion(id) &&
              b->lvel == dBodyGetLinearVel(id) && b->avel == dBodyGetAngularVel(id) && b->facc == dBodyGetForce(id) &&
              b->tacc == dBodyGetTorque(id), "fx_body's ODE state pointers are the accessors'");
        fx_world_destroy(w);
    }
    dCloseODE();
    return fx_check_report();
}
