/* engine/world.c — bodies, thrusters, elements and the fixed step.
 *
 * The step (README.md, the command-line contract): control -> apply pass 0 -> apply pass 1 -> collide ->
 * dWorldStep -> t += h -> advance (on the bodies' new time). Force accumulators are zeroed by ODE after
 * each step, so every force is applied again every step. */
#include "world.h"

#include "shaper.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GROW(arr, n, cap)                                                     \
    do {                                                                      \
        if ((n) == (cap)) {                                                   \
            int nc_ = (cap) ? 2 * (cap) : 8;                                  \
            void *p_ = realloc((arr), (size_t)nc_ * sizeof *(arr));           \
            if (!p_) return NULL;                                             \
            (arr) = p_; (cap) = nc_;                                          \
        }                                                                     \
    } while (0)

fx_body_def fx_body_def_default(void)
{
    fx_body_def d;
    memset(&d, 0, sizeof d);
    d.quat[0] = 1.0;
    return d;
}

static void to_dmass(dMass *m, double mass, const double I[9])
{
    dMassSetZero(m);
    dMassSetParameters(m, mass, 0, 0, 0, I[0], I[4], I[8], I[1], I[2], I[5]);
}

fx_world *fx_world_create(double h)
{
    dWorldID ode = dWorldCreate();
    dWorldSetGravity(ode, 0, 0, 0);
    /* No automatic disabling, no damping: space is frictionless. */
    dWorldSetAutoDisableFlag(ode, 0);
    fx_world *w = fx_world_create_on(ode, h);
    if (!w) { dWorldDestroy(ode); return NULL; }
    w->borrowed = 0;
    return w;
}

fx_world *fx_world_create_on(dWorldID ode, double h)
{
    fx_world *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->h = h;
    w->ode = ode;
    w->borrowed = 1;
    w->space = dHashSpaceCreate(0);
    w->contacts = dJointGroupCreate(0);
    return w;
}

/* The accessors' pointers into the ODE body (fx_body's note). */
static void cache_ode(fx_body *b)
{
    b->pos = dBodyGetPosition(b->id);
    b->R = dBodyGetRotation(b->id);
    b->quat = dBodyGetQuaternion(b->id);
    b->lvel = dBodyGetLinearVel(b->id);
    b->avel = dBodyGetAngularVel(b->id);
    b->facc = dBodyGetForce(b->id);
    b->tacc = dBodyGetTorque(b->id);
}

fx_body *fx_world_attach_body(fx_world *w, dBodyID id, const char *name, fx_err *err)
{
    if (!id) {
        fx_errf(err, FX_EINPUT, "%s: no ODE body", name ? name : "body");
        return NULL;
    }
    if (w->nbodies == w->cap_bodies) {
        int nc = w->cap_bodies ? 2 * w->cap_bodies : 8;
        void *p = realloc(w->bodies, (size_t)nc * sizeof *w->bodies);
        if (!p) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
        w->bodies = p;
        w->cap_bodies = nc;
    }
    fx_body *b = calloc(1, sizeof *b);
    if (!b) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    snprintf(b->name, sizeof b->name, "%s", name ? name : "body");
    b->id = id;
    cache_ode(b);
    b->borrowed = 1; /* geometric frame = the ODE body frame, com_g = 0 */
    w->bodies[w->nbodies++] = b;
    return b;
}

void fx_world_destroy(fx_world *w)
{
    if (!w) return;
    for (int i = 0; i < w->nelems; i++) {
        if (w->elems[i]->ops->destroy) w->elems[i]->ops->destroy(w->elems[i]);
        free(w->elems[i]);
    }
    for (int i = 0; i < w->nbodies; i++) {
        /* in a borrowed world, bodies flexode made (a panel broken off) go
         * with it; the caller's own bodies stay */
        if (w->borrowed && !w->bodies[i]->borrowed) {
            if (w->bodies[i]->geom) dGeomDestroy(w->bodies[i]->geom);
            dBodyDestroy(w->bodies[i]->id);
        }
        free(w->bodies[i]);
    }
    for (int i = 0; i < w->nthrusters; i++) {
        free((void *)w->thrusters[i]->shaper);
        free(w->thrusters[i]);
    }
    free(w->elems); free(w->by_pass); free(w->bodies); free(w->thrusters); free(w->events);
    dJointGroupDestroy(w->contacts);
    dSpaceDestroy(w->space); /* destroys the geoms it holds */
    if (!w->borrowed) dWorldDestroy(w->ode);
    free(w);
}

static dGeomID make_geom(fx_world *w, const fx_body_def *d)
{
    switch (d->shape) {
    case FX_SHAPE_BOX: return dCreateBox(w->space, d->dims[0], d->dims[1], d->dims[2]);
    case FX_SHAPE_SPHERE: return dCreateSphere(w->space, d->dims[0]);
    case FX_SHAPE_CYLINDER: return dCreateCylinder(w->space, d->dims[0], d->dims[1]);
    case FX_SHAPE_CAPSULE: return dCreateCapsule(w->space, d->dims[0], d->dims[1]);
    default: return NULL;
    }
}

fx_body *fx_world_add_body(fx_world *w, const fx_body_def *d, fx_err *err)
{
    if (!(d->mass > 0) || !isfinite(d->mass)) {
        fx_errf(err, FX_EINPUT, "%s mass = %g: must be finite and > 0 (kg)", d->name, d->mass);
        return NULL;
    }
    GROW(w->bodies, w->nbodies, w->cap_bodies);
    fx_body *b = calloc(1, sizeof *b);
    if (!b) return NULL;
    snprintf(b->name, sizeof b->name, "%s", d->name ? d->name : "body");
    b->id = dBodyCreate(w->ode);
    cache_ode(b);
    b->shape = d->shape;
    fx_v3_copy(b->dims, d->dims);
    fx_v3_copy(b->com_g, d->com_g);
    dMass m;
    to_dmass(&m, d->mass, d->inertia);
    dBodySetMass(b->id, &m);
    double q[4] = {d->quat[0], d->quat[1], d->quat[2], d->quat[3]};
    if (q[0] == 0 && q[1] == 0 && q[2] == 0 && q[3] == 0) q[0] = 1;
    dBodySetQuaternion(b->id, q);
    /* the ODE origin is the CoM: world CoM = pos_w + R com_g */
    const dReal *R = dBodyGetRotation(b->id);
    double Rm[9] = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]}, c[3];
    fx_m3_mul(c, Rm, d->com_g);
    dBodySetPosition(b->id, d->pos_w[0] + c[0], d->pos_w[1] + c[1], d->pos_w[2] + c[2]);
    dBodySetLinearVel(b->id, d->vel_w[0], d->vel_w[1], d->vel_w[2]);
    double om[3];
    fx_m3_mul(om, Rm, d->omega_b);
    dBodySetAngularVel(b->id, om[0], om[1], om[2]);
    if (d->collide) {
        b->geom = make_geom(w, d);
        if (b->geom) {
            dGeomSetBody(b->geom, b->id);
            dGeomSetData(b->geom, b);
            /* the shape is centred on the geometric origin, not the CoM */
            dGeomSetOffsetPosition(b->geom, -d->com_g[0], -d->com_g[1], -d->com_g[2]);
        }
    }
    /* One island: ODE steps each island (bodies joined by joints) as a job of
     * its own, at about 1.5 k instructions of overhead each, and in a tow
     * every body is free (the tether is a force, not a joint), so every body
     * would be an island. A null joint (no constraint rows: ODE drops it from
     * the island's system) links each such body to the first, and ODE steps
     * them all in one job; each body's update is the same arithmetic as
     * alone, so every output keeps its bytes (docs/performance.md; test:
     * tests/world/test_world.c). Only bodies without a geom: a contact's LCP
     * is solved per island, and merging islands could reorder its rows. Not
     * in a borrowed world: there the joints are the caller's (a null joint
     * makes dAreConnected true). */
    if (!w->borrowed && !b->geom) {
        if (!w->island) w->island = b->id;
        else dJointAttach(dJointCreateNull(w->ode, 0), w->island, b->id);
    }
    w->bodies[w->nbodies++] = b;
    return b;
}

fx_body *fx_world_find_body(const fx_world *w, const char *name)
{
    for (int i = 0; i < w->nbodies; i++)
        if (strcmp(w->bodies[i]->name, name) == 0) return w->bodies[i];
    return NULL;
}

void fx_body_rot(const fx_body *b, double Rm[9])
{
    const dReal *R = b->R;
    double t[9] = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
    memcpy(Rm, t, sizeof t);
}

void fx_body_point_w(const fx_body *b, const double p_g[3], double out[3])
{
    double r[3], o[3];
    fx_v3_sub(r, p_g, b->com_g);
    fx_body_rot_mul(b, r, o);
    const dReal *x = b->pos;
    out[0] = o[0] + x[0]; out[1] = o[1] + x[1]; out[2] = o[2] + x[2];
}

void fx_body_point_vel_w(const fx_body *b, const double p_g[3], double out[3])
{
    double r[3], rw[3], wv[3];
    fx_v3_sub(r, p_g, b->com_g);
    fx_body_rot_mul(b, r, rw);
    const dReal *v = dBodyGetLinearVel(b->id), *om = dBodyGetAngularVel(b->id);
    double o[3] = {om[0], om[1], om[2]};
    fx_v3_cross(wv, o, rw);
    out[0] = v[0] + wv[0]; out[1] = v[1] + wv[1]; out[2] = v[2] + wv[2];
}

void fx_body_add_force_at(fx_body *b, const double f[3], const double p_g[3])
{
    double r[3], rw[3], tq[3];
    fx_v3_sub(r, p_g, b->com_g);
    fx_body_rot_mul(b, r, rw);
    fx_v3_cross(tq, rw, f);
    dBodyAddForce(b->id, f[0], f[1], f[2]);
    dBodyAddTorque(b->id, tq[0], tq[1], tq[2]);
}

double fx_body_mass(const fx_body *b)
{
    dMass m;
    dBodyGetMass(b->id, &m);
    return m.mass;
}

void fx_body_set_mass(fx_body *b, double mass, const double I[9], const double com_g[3])
{
    double d[3], dw[3], Rm[9], wv[3];
    fx_v3_sub(d, com_g, b->com_g); /* CoM shift, body axes */
    fx_body_rot(b, Rm);
    fx_m3_mul(dw, Rm, d);
    const dReal *x = dBodyGetPosition(b->id), *v = dBodyGetLinearVel(b->id),
                *om = dBodyGetAngularVel(b->id);
    double o[3] = {om[0], om[1], om[2]};
    fx_v3_cross(wv, o, dw);
    dBodySetPosition(b->id, x[0] + dw[0], x[1] + dw[1], x[2] + dw[2]);
    dBodySetLinearVel(b->id, v[0] + wv[0], v[1] + wv[1], v[2] + wv[2]);
    dMass m;
    to_dmass(&m, mass, I);
    dBodySetMass(b->id, &m);
    fx_v3_copy(b->com_g, com_g);
    if (b->geom) dGeomSetOffsetPosition(b->geom, -com_g[0], -com_g[1], -com_g[2]);
}

/* The body's kinetic energy and, when p is not NULL, its linear momentum:
 * the mass and velocity read once (fx_world_energy_momentum). */
static double body_audit(const fx_body *b, double p[3])
{
    dMass m;
    dBodyGetMass(b->id, &m);
    const dReal *v = dBodyGetLinearVel(b->id), *om = dBodyGetAngularVel(b->id);
    double o[3] = {om[0], om[1], om[2]}, ob[3];
    fx_body_rot_tmul(b, o, ob);
    double Iw[3] = {
        m.I[0] * ob[0] + m.I[1] * ob[1] + m.I[2] * ob[2],
        m.I[4] * ob[0] + m.I[5] * ob[1] + m.I[6] * ob[2],
        m.I[8] * ob[0] + m.I[9] * ob[1] + m.I[10] * ob[2],
    };
    if (p) fx_v3_set(p, m.mass * v[0], m.mass * v[1], m.mass * v[2]);
    return 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * fx_v3_dot(ob, Iw);
}

double fx_body_energy(const fx_body *b) { return body_audit(b, NULL); }

void fx_body_momentum(const fx_body *b, double p[3])
{
    double m = fx_body_mass(b);
    const dReal *v = dBodyGetLinearVel(b->id);
    fx_v3_set(p, m * v[0], m * v[1], m * v[2]);
}

fx_thruster *fx_world_add_thruster(fx_world *w, const fx_thruster *def)
{
    GROW(w->thrusters, w->nthrusters, w->cap_thrusters);
    fx_thruster *t = malloc(sizeof *t);
    if (!t) return NULL;
    *t = *def;
    if (def->shaper) {
        fx_shaper *sh = malloc(sizeof *sh);
        if (!sh) { free(t); return NULL; }
        *sh = *def->shaper;
        t->shaper = sh;
    }
    memset(t->f_w, 0, sizeof t->f_w);
    memset(t->impulse, 0, sizeof t->impulse);
    t->work = 0;
    t->at_com = 0; /* apply_thrusters sets it each step, before account_thrusters reads it */
    w->thrusters[w->nthrusters++] = t;
    return t;
}

int fx_world_add_elem(fx_world *w, fx_elem *e, fx_err *err)
{
    if (w->nelems == w->cap_elems) {
        int nc = w->cap_elems ? 2 * w->cap_elems : 8;
        void *p = realloc(w->elems, (size_t)nc * sizeof *w->elems);
        if (!p) return fx_errf(err, FX_ENOMEM, "out of memory adding element %s", e->name);
        w->elems = p;
        p = realloc(w->by_pass, (size_t)nc * sizeof *w->by_pass);
        if (!p) return fx_errf(err, FX_ENOMEM, "out of memory adding element %s", e->name);
        w->by_pass = p;
        w->cap_elems = nc;
    }
    /* by_pass: the force pass's order (fx_world_step_forces), pass 0's
     * elements before pass 1's, each pass in the order registered; an
     * element of another pass never applies (as with the two loops over
     * elems that this list replaces) */
    if (e->ops->pass == 0) {
        memmove(w->by_pass + w->npass0 + 1, w->by_pass + w->npass0, (size_t)w->npass1 * sizeof *w->by_pass);
        w->by_pass[w->npass0++] = e;
    } else if (e->ops->pass == 1) {
        w->by_pass[w->npass0 + w->npass1++] = e;
    }
    w->elems[w->nelems++] = e;
    return FX_OK;
}

void fx_world_event(fx_world *w, const char *kind, const char *fmt, ...)
{
    if (w->nevents == w->cap_events) {
        int nc = w->cap_events ? 2 * w->cap_events : 16;
        void *p = realloc(w->events, (size_t)nc * sizeof *w->events);
        if (!p) return; /* an event lost to memory exhaustion is not worth a crash */
        w->events = p;
        w->cap_events = nc;
    }
    fx_event *ev = &w->events[w->nevents++];
    ev->t = w->t;
    snprintf(ev->kind, sizeof ev->kind, "%s", kind);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ev->detail, sizeof ev->detail, fmt, ap);
    va_end(ap);
}

/* A thruster at its body's centre of mass (the tow's tug) pushes no torque and
 * moves at the body's velocity. Its torque r x f would be zeros (r = +0 exactly
 * and f finite), and ODE's accumulators, zeroed to +0 after each step, are
 * never -0, so adding those zeros changes no bit; its work h f.v at v + 0
 * neither: a zero's sign matters only to a zero sum, and work, started at +0,
 * stays +0 under zeros. */
static int at_com(const fx_thruster *t)
{
    const double *p = t->point_g, *c = t->body->com_g;
    return p[0] - c[0] == 0 && p[1] - c[1] == 0 && p[2] - c[2] == 0;
}

static void apply_thrusters(fx_world *w)
{
    for (int i = 0; i < w->nthrusters; i++) {
        fx_thruster *t = w->thrusters[i];
        t->at_com = at_com(t); /* account_thrusters' too: com_g changes only in advance, after it */
        double scale = t->shaper ? fx_shaper_scale_mean(t->shaper, t->t_on, t->t_off, w->t, w->t + w->h) : 1.0;
        int on = t->shaper ? scale > 0 : w->t >= t->t_on && w->t < t->t_off;
        if (!on) {
            memset(t->f_w, 0, sizeof t->f_w);
            continue;
        }
        if (t->frame == FX_FRAME_BODY) {
            double Rm[9];
            fx_body_rot(t->body, Rm);
            fx_m3_mul(t->f_w, Rm, t->force);
        } else {
            fx_v3_copy(t->f_w, t->force);
        }
        if (t->shaper) fx_v3_scale(t->f_w, t->f_w, scale);
        if (t->at_com) dBodyAddForce(t->body->id, t->f_w[0], t->f_w[1], t->f_w[2]);
        else fx_body_add_force_at(t->body, t->f_w, t->point_g);
    }
}

/* Thrust bookkeeping after the step: impulse and work at the new velocity
 * (the velocity ODE's semi-implicit Euler pairs with this step's force). */
static void account_thrusters(fx_world *w)
{
    for (int i = 0; i < w->nthrusters; i++) {
        fx_thruster *t = w->thrusters[i];
        double v[3];
        if (t->at_com) { /* apply_thrusters' at_com(t) of this step */
            const dReal *vb = t->body->lvel;
            fx_v3_set(v, vb[0], vb[1], vb[2]);
        } else {
            fx_body_point_vel_w(t->body, t->point_g, v);
        }
        fx_v3_axpy(t->impulse, w->h, t->f_w);
        t->work += w->h * fx_v3_dot(t->f_w, v);
    }
}

static void near_cb(void *data, dGeomID a, dGeomID b)
{
    fx_world *w = data;
    w->collide(w, w->collide_data, a, b);
}

static int check_bodies(fx_world *w)
{
    for (int i = 0; i < w->nbodies; i++) {
        const dReal *x = w->bodies[i]->pos, *v = w->bodies[i]->lvel;
        if (!isfinite(x[0] + x[1] + x[2] + v[0] + v[1] + v[2]))
            return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): body %s has a non-finite state",
                           w->steps, w->t, w->bodies[i]->name);
    }
    return FX_OK;
}

int fx_world_step_forces(fx_world *w)
{
    int rc;
    if (w->control && (rc = w->control(w, w->control_data)) != FX_OK) return rc;
    apply_thrusters(w);
    /* pass 0, then pass 1 (by_pass: fx_world_add_elem) */
    for (int i = 0, n = w->npass0 + w->npass1; i < n; i++) {
        fx_elem *e = w->by_pass[i];
        if ((rc = e->ops->apply(e, w)) != FX_OK) {
            if (rc == FX_ENUMERIC && !w->err.msg[0])
                fx_errf(&w->err, rc, "step %ld (t = %.6g s): element %s failed in apply", w->steps, w->t, e->name);
            return rc;
        }
    }
    return FX_OK;
}

int fx_world_step_state(fx_world *w)
{
    int rc;
    account_thrusters(w);
    /* the bodies are at t + h now: advance and its events run on that clock */
    w->steps++;
    w->t = w->steps * w->h; /* no accumulated round-off in t */
    for (int i = 0; i < w->nelems; i++) {
        fx_elem *e = w->elems[i];
        if (!e->ops->advance) continue;
        if ((rc = e->ops->advance(e, w, w->h)) != FX_OK) {
            if (!w->err.msg[0])
                fx_errf(&w->err, rc, "step %ld (t = %.6g s): element %s failed in advance", w->steps, w->t, e->name);
            return rc;
        }
    }
    return check_bodies(w);
}

int fx_world_step(fx_world *w)
{
    int rc = fx_world_step_forces(w);
    if (rc) return rc;
    int collide = w->collide != NULL;
    if (collide) dSpaceCollide(w->space, w, near_cb);
    int ok = w->quickstep ? dWorldQuickStep(w->ode, w->h) : dWorldStep(w->ode, w->h);
    /* contact joints come only from the near callback (world.h), so without
     * a collision pass the group is already empty */
    if (collide) dJointGroupEmpty(w->contacts);
    if (!ok) return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): ODE step failed (out of memory)", w->steps, w->t);
    return fx_world_step_state(w);
}

/* The world's energy and, when p is not NULL, its linear momentum from the
 * same pass (the bodies' mass and velocity read once, an element's
 * energy_momentum op where it has one): fx_world_energy and
 * fx_world_energy_momentum. */
static double world_audit(const fx_world *w, double p[3])
{
    double e = 0;
    if (p) fx_v3_set(p, 0, 0, 0);
    for (int i = 0; i < w->nbodies; i++) {
        double pb[3];
        e += body_audit(w->bodies[i], p ? pb : NULL);
        if (p) fx_v3_add(p, p, pb);
    }
    for (int i = 0; i < w->nelems; i++) {
        const fx_elem *el = w->elems[i];
        double pe[3];
        if (p && el->ops->energy_momentum) e += el->ops->energy_momentum(el, pe);
        else {
            e += el->ops->energy(el);
            if (!p || !el->ops->momentum) continue;
            el->ops->momentum(el, pe);
        }
        fx_v3_add(p, p, pe);
    }
    return e;
}

double fx_world_energy(const fx_world *w) { return world_audit(w, NULL); }

double fx_world_energy_momentum(const fx_world *w, double p[3]) { return world_audit(w, p); }

void fx_world_momentum(const fx_world *w, double p[3])
{
    fx_v3_set(p, 0, 0, 0);
    for (int i = 0; i < w->nbodies; i++) {
        double pb[3];
        fx_body_momentum(w->bodies[i], pb);
        fx_v3_add(p, p, pb);
    }
    for (int i = 0; i < w->nelems; i++) {
        if (!w->elems[i]->ops->momentum) continue;
        double pe[3];
        w->elems[i]->ops->momentum(w->elems[i], pe);
        fx_v3_add(p, p, pe);
    }
}

void fx_world_draw(const fx_world *w, fx_draw *out)
{
    for (int i = 0; i < w->nelems; i++)
        if (w->elems[i]->ops->draw) w->elems[i]->ops->draw(w->elems[i], out);
}
