/* app/scene_build.c — scene -> world with the flex/ constructors. */
#include "scene_build.h"

#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "membrane.h"
#include "orbit.h"
#include "shaper.h"

int fx_scene_body_index(const fx_scene *sc, const char *name)
{
    for (int i = 0; i < sc->nbodies; i++)
        if (!strcmp(sc->bodies[i].name, name)) return i;
    return -1;
}

static int shape_code(const char *s)
{
    if (!strcmp(s, "box")) return FX_SHAPE_BOX;
    if (!strcmp(s, "sphere")) return FX_SHAPE_SPHERE;
    if (!strcmp(s, "cylinder")) return FX_SHAPE_CYLINDER;
    if (!strcmp(s, "capsule")) return FX_SHAPE_CAPSULE;
    return FX_SHAPE_NONE;
}

void fx_scene_solid_inertia(const char *shape, double m, const double d[3], double J[3])
{
    if (!strcmp(shape, "cylinder")) { /* axis along body z */
        J[0] = J[1] = m * (3 * d[0] * d[0] + d[1] * d[1]) / 12;
        J[2] = 0.5 * m * d[0] * d[0];
    } else if (!strcmp(shape, "sphere")) {
        J[0] = J[1] = J[2] = 0.4 * m * d[0] * d[0];
    } else if (!strcmp(shape, "capsule")) {
        /* axis along body z: a cylinder of radius r, length L and two
         * hemispheres of mass ms in all (tests/scenes/test_capsule.c derives it;
         * ODE's dMassSetCapsuleTotal up to rounding) */
        double r = d[0], L = d[1], mc = m * L / (L + 4.0 / 3.0 * r), ms = m - mc;
        J[0] = J[1] = mc * (r * r / 4 + L * L / 12) + ms * (0.4 * r * r + L * L / 4 + 0.375 * L * r);
        J[2] = (0.5 * mc + 0.4 * ms) * r * r;
    } else {
        J[0] = m * (d[1] * d[1] + d[2] * d[2]) / 12;
        J[1] = m * (d[0] * d[0] + d[2] * d[2]) / 12;
        J[2] = m * (d[0] * d[0] + d[1] * d[1]) / 12;
    }
}

/* Full inertia matrix (row-major) from principal moments and products
 * (a zero moment: the solid shape's; fx_scene_validate has checked there is one). */
static void inertia9(const fx_scene_body *sb, double I[9])
{
    memset(I, 0, 9 * sizeof *I);
    double J[3] = {sb->inertia[0], sb->inertia[1], sb->inertia[2]};
    if (J[0] == 0 || J[1] == 0 || J[2] == 0) fx_scene_solid_inertia(sb->shape, sb->mass, sb->dims, J);
    I[0] = J[0]; I[4] = J[1]; I[8] = J[2];
    I[1] = I[3] = sb->inertia_off[0];
    I[2] = I[6] = sb->inertia_off[1];
    I[5] = I[7] = sb->inertia_off[2];
}

/* Unit quaternion (w, x, y, z) of a rotation vector. */
static void rotvec_quat(const double r[3], double q[4])
{
    double a = fx_v3_norm(r);
    q[0] = 1; q[1] = q[2] = q[3] = 0;
    if (!(a > 0)) return;
    double s = sin(0.5 * a) / a;
    q[0] = cos(0.5 * a); q[1] = s * r[0]; q[2] = s * r[1]; q[3] = s * r[2];
}

/* ---- a frame body (flex/membrane.h): its bars as boxes ---- */

static int is_frame(const fx_scene_body *sb) { return !strcmp(sb->shape, "frame"); }

/* The string shape of the first membrane spanning frame body i (0: square). */
static int frame_is_string(const fx_scene *sc, int i)
{
    for (int k = 0; k < sc->nmembranes; k++)
        if (!strcmp(sc->membranes[k].frame, sc->bodies[i].name)) return !strcmp(sc->membranes[k].shape, "string");
    return 0;
}

/* Mass and inertia of frame body i with m_boundary kg of boundary nodes on
 * its bars: the given inertia, or (a zero moment) the bars' about com. */
static double frame_mass(const fx_scene *sc, int i, double m_boundary, double I[9])
{
    const fx_scene_body *sb = &sc->bodies[i];
    double m[FX_FRAME_MAX_BARS], c[FX_FRAME_MAX_BARS][3], dm[FX_FRAME_MAX_BARS][3];
    int nb = fx_membrane_frame_bars(frame_is_string(sc, i), sb->dims[0], sb->dims[1], sb->mass, m_boundary, m, c, dm);
    inertia9(sb, I);
    if (sb->inertia[0] == 0 || sb->inertia[1] == 0 || sb->inertia[2] == 0) {
        I[0] = I[4] = I[8] = 0;
        for (int k = 0; k < nb; k++) {
            double d[3];
            fx_v3_sub(d, c[k], sb->com);
            fx_inertia_add_box(I, m[k], dm[k], d);
        }
    }
    return sb->mass + m_boundary;
}

static void frame_geoms(const fx_scene *sc, fx_built *b, int i)
{
    const fx_scene_body *sb = &sc->bodies[i];
    double m[FX_FRAME_MAX_BARS], c[FX_FRAME_MAX_BARS][3], dm[FX_FRAME_MAX_BARS][3];
    int nb = fx_membrane_frame_bars(frame_is_string(sc, i), sb->dims[0], sb->dims[1], sb->mass, 0, m, c, dm);
    fx_body *bd = b->bodies[i];
    for (int k = 0; k < nb; k++) {
        dGeomID g = dCreateBox(b->w->space, dm[k][0], dm[k][1], dm[k][2]);
        dGeomSetBody(g, bd->id);
        dGeomSetData(g, bd);
        dGeomSetOffsetPosition(g, c[k][0] - sb->com[0], c[k][1] - sb->com[1], c[k][2] - sb->com[2]);
    }
}

static int add_body(const fx_scene *sc, fx_built *b, int i, fx_err *err)
{
    const fx_scene_body *sb = &sc->bodies[i];
    fx_body_def d = fx_body_def_default();
    d.name = sb->name;
    d.mass = sb->mass;
    if (is_frame(sb)) frame_mass(sc, i, 0, d.inertia); /* the boundary nodes join it in add_membrane */
    else inertia9(sb, d.inertia);
    fx_v3_copy(d.com_g, sb->com);
    fx_v3_copy(d.pos_w, sb->pos);
    if (*sb->at) {
        /* relative placement: the at point's current world position plus pos
         * (a zero offset component leaves the coordinate untouched, bit for bit) */
        double A_w[3];
        fx_body_point_w(b->bodies[fx_scene_body_index(sc, sb->at)], sb->at_point, A_w);
        for (int k = 0; k < 3; k++) d.pos_w[k] = sb->pos[k] != 0 ? A_w[k] + sb->pos[k] : A_w[k];
    }
    rotvec_quat(sb->rot, d.quat);
    fx_v3_copy(d.vel_w, sb->vel);
    fx_v3_copy(d.omega_b, sb->omega);
    d.shape = !is_frame(sb) ? shape_code(sb->shape) : frame_is_string(sc, i) ? FX_SHAPE_FRAME_2D : FX_SHAPE_FRAME;
    fx_v3_copy(d.dims, sb->dims);
    d.collide = is_frame(sb) ? 0 : sb->collide; /* a frame's geoms are its bars */
    b->bodies[i] = fx_world_add_body(b->w, &d, err);
    if (!b->bodies[i]) return FX_EINPUT;
    if (is_frame(sb) && sb->collide) frame_geoms(sc, b, i);
    return FX_OK;
}

/* Every panel hosted by body i, in one modal element (docs/model.md §2). */
static int add_panels(const fx_scene *sc, fx_built *b, int i, fx_err *err)
{
    fx_panel_params pp[FX_SCENE_MAX_PANELS];
    int idx[FX_SCENE_MAX_PANELS], n = 0;
    for (int k = 0; k < sc->npanels; k++) {
        const fx_scene_panel *p = &sc->panels[k];
        if (strcmp(p->host, sc->bodies[i].name)) continue;
        fx_panel_params *q = &pp[n];
        memset(q, 0, sizeof *q);
        q->length = p->length;
        q->ej = p->ej;
        q->mu = p->mu;
        q->zeta = p->zeta;
        q->width = p->width;
        q->modes = p->modes;
        q->break_q = p->break_q;
        fx_v3_copy(q->root_g, p->root);
        fx_v3_copy(q->span_b, p->span);
        fx_v3_copy(q->bend_b, p->bend);
        idx[n++] = k;
    }
    if (n == 0) return FX_OK;
    double I[9];
    inertia9(&sc->bodies[i], I);
    fx_elem *e = fx_modal_create(b->bodies[i], sc->bodies[i].mass, I, sc->bodies[i].com, pp, n, err);
    if (!e) return FX_EINPUT;
    int rc = fx_world_add_elem(b->w, e, err);
    if (rc) return rc;
    b->modal[i] = e;
    for (int j = 0; j < n; j++) {
        b->panel_elem[idx[j]] = e;
        b->panel_idx[idx[j]] = j;
    }
    return FX_OK;
}

static int add_thruster(const fx_scene *sc, fx_built *b, int i, fx_err *err)
{
    const fx_scene_thruster *st = &sc->thrusters[i];
    fx_thruster th = {.body = b->bodies[fx_scene_body_index(sc, st->body)],
                      .frame = strcmp(st->frame, "body") ? FX_FRAME_WORLD : FX_FRAME_BODY};
    snprintf(th.name, sizeof th.name, "%s", st->name);
    fx_v3_copy(th.point_g, st->point);
    fx_v3_copy(th.force, st->force);
    th.t_on = st->t_on;
    th.t_off = st->t_off;
    fx_shaper sh;
    int rc = fx_scene_thruster_shaper(st, &sh, err);
    if (rc) return rc;
    if (sh.kind != FX_SHAPER_NONE) th.shaper = &sh; /* the world keeps a copy */
    if (!(b->thrusters[i] = fx_world_add_thruster(b->w, &th))) return fx_errf(err, FX_ENOMEM, "out of memory");
    return FX_OK;
}

static int add_tether(const fx_scene *sc, fx_built *b, int i, fx_err *err)
{
    const fx_scene_tether *t = &sc->tethers[i];
    fx_tether_params tp = {
        .l0 = t->l0, .ct = t->ct, .dt = t->dt, .density = t->density,
        .segments = t->segments, .modes = t->modes, .zeta = t->zeta,
    };
    static const char *const integ[] = {"auto", "explicit", "implicit", "genalpha"}; /* FX_LUMPED_* order */
    for (int k = 0; k < 4; k++)
        if (!strcmp(t->integrator, integ[k])) tp.scheme = k;
    fx_body *a = b->bodies[fx_scene_body_index(sc, t->a)], *bb = b->bodies[fx_scene_body_index(sc, t->b)];
    fx_elem *e = fx_tether_create(t->model, &tp, a, t->a_point, bb, t->b_point, err);
    if (!e) {
        char inner[sizeof err->msg];
        snprintf(inner, sizeof inner, "%s", err->msg);
        return fx_errf(err, FX_EINPUT, "tethers.%s: %s", t->name, inner);
    }
    /* events say tether=<name>: the model kind while the scene has one tether
     * (the bytes the tow wrote before scenes), the scene's name when there are several */
    if (sc->ntethers > 1) snprintf(e->name, sizeof e->name, "%s", t->name);
    b->tethers[i] = e;
    return fx_world_add_elem(b->w, e, err);
}

/* ---- membranes and their compliant pairs (as scenarios/sweeper/sweeper_model.c) ---- */

static int add_membrane(const fx_scene *sc, fx_built *b, int i, fx_err *err)
{
    const fx_scene_membrane *sm = &sc->membranes[i];
    int fi = fx_scene_body_index(sc, sm->frame), string = !strcmp(sm->shape, "string");
    const fx_scene_body *fb = &sc->bodies[fi];
    fx_membrane_params p = {
        .nx = sm->nodes, .ny = sm->nodes,
        .sigma = sm->density, .tension = sm->tension, .et = sm->et, .zeta = sm->zeta,
        .node_radius = sm->node_radius, .depth_design = INFINITY, .substeps = sm->substeps,
    };
    /* the sub-steps resolve the shallowest stated bound of its pairs */
    for (int k = 0; k < sc->ncompliant; k++)
        if (!strcmp(sc->compliant[k].a, sm->name) && sc->compliant[k].max_depth < p.depth_design)
            p.depth_design = sc->compliant[k].max_depth;
    if (isinf(p.depth_design)) p.depth_design = 0.01; /* compliant.max_depth's default */
    fx_membrane_frame_layout(&p, string, fb->dims[0]);
    fx_elem *e = fx_membrane_create(&p, b->bodies[fi], err);
    if (!e) {
        char inner[sizeof err->msg];
        snprintf(inner, sizeof inner, "%s", err->msg);
        return fx_errf(err, FX_EINPUT, "membranes.%s: %s", sm->name, inner);
    }
    snprintf(e->name, sizeof e->name, "%s", sm->name);
    int rc = fx_world_add_elem(b->w, e, err); /* the world owns it from here */
    if (rc) { e->ops->destroy(e); free(e); return rc; }
    b->membranes[i] = e;
    /* the boundary nodes ride on the frame: their mass joins its rigid mass */
    double mbound = 0, I[9];
    for (int k = 0; k <= i; k++)
        if (!strcmp(sc->membranes[k].frame, sm->frame)) mbound += fx_membrane_boundary_mass(b->membranes[k]);
    double M = frame_mass(sc, fi, mbound, I);
    fx_body_set_mass(b->bodies[fi], M, I, fb->com);
    for (int k = 0; k < sc->ncompliant; k++) {
        const fx_scene_compliant *c = &sc->compliant[k];
        if (strcmp(c->a, sm->name)) continue;
        fx_contact_params cp = {
            /* docs/model.md §4: a node's sphere (pad) on the body's flat skin, R2 = inf */
            .k = fx_hertz_k(c->e_a, c->nu_a, c->e_b, c->nu_b, sm->node_radius, INFINITY),
            .e = c->e, .damping = fx_damping_model(c->damping), .v_min = c->v_min,
            .mu_s = c->mu_s, .mu_k = c->mu_k, .v_stick = c->v_stick,
        };
        fx_contact_model cm; /* the membrane keeps a copy */
        rc = fx_contact_model_init(&cm, &cp, err);
        if (!rc) rc = fx_membrane_add_contact(e, b->bodies[fx_scene_body_index(sc, c->b)], &cm, err);
        if (rc) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            return fx_errf(err, FX_EINPUT, "compliant.%s: %s", c->name, inner);
        }
    }
    return FX_OK;
}

/* ---- rigid contacts: an element that owns the contact settings (the world
 * frees it), so the near callback's data lives as long as the world ---- */
typedef struct contact_elem {
    fx_elem base;
    fx_rigid_contact rc;
} contact_elem;

static int contact_apply(fx_elem *e, fx_world *w) { (void)e; (void)w; return FX_OK; }
static double contact_energy(const fx_elem *e) { (void)e; return 0; }
static const fx_elem_ops contact_ops = {.kind = "rigid_contact", .apply = contact_apply, .energy = contact_energy};

static void near_cb(fx_world *w, void *data, dGeomID a, dGeomID b)
{
    fx_rigid_contact_collide(w, &((contact_elem *)data)->rc, a, b);
}

static int add_contacts(const fx_scene *sc, fx_built *b, fx_err *err)
{
    int any = 0;
    for (int i = 0; i < sc->nbodies; i++) any |= sc->bodies[i].collide;
    if (!any) return FX_OK;
    contact_elem *c = calloc(1, sizeof *c);
    if (!c) return fx_errf(err, FX_ENOMEM, "out of memory");
    c->base.ops = &contact_ops;
    snprintf(c->base.name, sizeof c->base.name, "contact");
    const fx_scene_contact *p = &sc->contact;
    c->rc = (fx_rigid_contact){.mu_s = p->mu_s, .mu_k = p->mu_k, .v_stick = p->v_stick, .k = p->k, .c = p->c,
                               .max_contacts = p->max_contacts};
    int rc = fx_world_add_elem(b->w, &c->base, err);
    if (rc) { free(c); return rc; }
    b->w->collide = near_cb;
    b->w->collide_data = c;
    return FX_OK;
}

int fx_scene_build(const fx_scene *sc, fx_built *b, fx_err *err)
{
    memset(b, 0, sizeof *b);
    b->w = fx_world_create(sc->run.dt);
    if (!b->w) return fx_errf(err, FX_ENOMEM, "out of memory");
    int rc;
    for (int i = 0; i < sc->nbodies; i++) {
        if ((rc = add_body(sc, b, i, err))) return rc;
        if ((rc = add_panels(sc, b, i, err))) return rc;
    }
    if (!strcmp(sc->frame.kind, "lvlh")) { /* relative gravity on every body, before the tethers */
        fx_orbit o;
        fx_orbit_init(&o, sc->frame.altitude, fx_orbit_model(sc->frame.gravity));
        fx_elem *g = fx_orbit_elem_create(&o, err);
        if (!g) return FX_ENOMEM;
        if ((rc = fx_world_add_elem(b->w, g, err))) return rc;
    }
    for (int i = 0; i < sc->nthrusters; i++)
        if ((rc = add_thruster(sc, b, i, err))) return rc;
    for (int i = 0; i < sc->ntethers; i++)
        if ((rc = add_tether(sc, b, i, err))) return rc;
    for (int i = 0; i < sc->nmembranes; i++)
        if ((rc = add_membrane(sc, b, i, err))) return rc;
    return add_contacts(sc, b, err);
}

void fx_built_free(fx_built *b)
{
    if (b->w) fx_world_destroy(b->w);
    b->w = NULL;
}
