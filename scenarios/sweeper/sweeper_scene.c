/* scenarios/sweeper/sweeper_scene.c — the sweeper as a scene (docs/scenes.md,
 * "The sweeper"), and the scene controller `sweeper`.
 *
 * A sweeper scene has: a body with shape frame (the stack: its mass is the
 * frame's, its inertia 0,0,0 = from its bars and modules), thruster modules on
 * it (dry_mass, fuel, isp, thrust_max, size), a membrane spanning it, a
 * compliant contact pair between the membrane and the debris body, the LVLH
 * frame, the rigid contact settings, and controllers.NAME with type
 * "sweeper" and the phase machine's keys.
 *
 * Every flat key of flexode-sweeper (fx_sw_keys) has exactly one home in the
 * scene: the table below pairs them. flexode-sweeper turns its flat keys into
 * a scene (fx_sw_scene_from_config); the controller turns a scene back into
 * the flat keys (fx_sw_config_from_scene) and builds the world with
 * fx_sw_build, so both executables run the same world through the same code,
 * step for step, and the outputs are flexode-sweeper's (sweeper_out.c).
 * fx_sw_scene_check_table runs at start-up: a row naming a key that either
 * table lacks aborts in every build type. */
#include "sweeper_scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweeper_out.h"

/* Where a flat key lives: C the controller, S the stack body, D the debris
 * body, M the membrane, P the compliant pair, T every thruster module (all
 * equal), F the frame group, K the contact group, R the run group.
 * comp >= 0: one component of a vector key. */
typedef struct sw_row {
    const char *flat;
    char where;
    const char *key;
    int comp;
} sw_row;

static const sw_row rows[] = {
    {"orbit.altitude", 'F', "altitude", -1},
    {"orbit.gravity", 'F', "gravity", -1},
    {"orbit.perigee_target", 'C', "perigee_target", -1},
    {"frame.side", 'S', "dims", 0},
    {"frame.mass", 'S', "mass", -1},
    {"frame.bar", 'S', "dims", 1},
    {"module.dry_mass", 'T', "dry_mass", -1},
    {"module.fuel", 'T', "fuel", -1},
    {"module.thrust_max", 'T', "thrust_max", -1},
    {"module.isp", 'T', "isp", -1},
    {"module.size", 'T', "size", -1},
    {"membrane.nodes", 'M', "nodes", -1},
    {"membrane.density", 'M', "density", -1},
    {"membrane.tension", 'M', "tension", -1},
    {"membrane.et", 'M', "et", -1},
    {"membrane.zeta", 'M', "zeta", -1},
    {"membrane.node_radius", 'M', "node_radius", -1},
    {"membrane.substeps", 'M', "substeps", -1},
    {"membrane.max_deflection", 'M', "max_deflection", -1},
    {"contact.damping", 'P', "damping", -1},
    {"contact.e", 'P', "e", -1},
    {"contact.e_node", 'P', "e_a", -1},
    {"contact.nu_node", 'P', "nu_a", -1},
    {"contact.e_debris", 'P', "e_b", -1},
    {"contact.nu_debris", 'P', "nu_b", -1},
    {"contact.mu_s", 'P', "mu_s", -1},
    {"contact.mu_k", 'P', "mu_k", -1},
    {"contact.v_stick", 'P', "v_stick", -1},
    {"contact.v_min", 'P', "v_min", -1},
    {"contact.max_depth", 'P', "max_depth", -1},
    {"rigid.k", 'K', "k", -1},
    {"rigid.c", 'K', "c", -1},
    {"debris.mass", 'D', "mass", -1},
    {"debris.shape", 'D', "shape", -1},
    {"debris.dims", 'D', "dims", -1},
    {"debris.inertia", 'D', "inertia", -1},
    {"debris.offset", 'C', "debris_offset", -1},
    {"debris.gap", 'C', "debris_gap", -1},
    {"debris.speed", 'C', "debris_speed", -1},
    {"debris.spin", 'C', "debris_spin", -1},
    {"control.kd_n", 'C', "kd_n", -1},
    {"control.kp_l", 'C', "kp_l", -1},
    {"control.kd_l", 'C', "kd_l", -1},
    {"control.kp_l_burn", 'C', "kp_l_burn", -1},
    {"control.att_omega", 'C', "att_omega", -1},
    {"control.att_zeta", 'C', "att_zeta", -1},
    {"capture.push", 'C', "capture_push", -1},
    {"capture.settle", 'C', "capture_settle", -1},
    {"capture.v_tol", 'C', "capture_v_tol", -1},
    {"capture.r_tol", 'C', "capture_r_tol", -1},
    {"capture.lost", 'C', "capture_lost", -1},
    {"capture.timeout", 'C', "capture_timeout", -1},
    {"approach.timeout", 'C', "approach_timeout", -1},
    {"burn.dv", 'C', "burn_dv", -1},
    {"burn.accel", 'C', "burn_accel", -1},
    {"burn.thrust_fraction", 'C', "burn_thrust_fraction", -1},
    {"burn.ramp", 'C', "burn_ramp", -1},
    {"burn.shaper", 'C', "burn_shaper", -1},
    {"burn.shaper_freq", 'C', "burn_shaper_freq", -1},
    {"burn.shaper_zeta", 'C', "burn_shaper_zeta", -1},
    {"burn.timeout", 'C', "burn_timeout", -1},
    {"departure.clearance", 'C', "departure_clearance", -1},
    {"departure.timeout", 'C', "departure_timeout", -1},
    {"run.duration", 'R', "duration", -1},
    {"run.dt", 'R', "dt", -1},
    {"run.sample_dt", 'R', "sample_dt", -1},
    {0},
};

/* Names of the elements flexode-sweeper's scene has. */
#define N_STACK "sweeper"
#define N_DEBRIS "debris"
#define N_MEMBRANE "membrane"
#define N_PAIR "pads"
#define N_CTRL "control"

static const char *section_of(char where)
{
    switch (where) {
    case 'C': return "controllers";
    case 'S': case 'D': return "bodies";
    case 'M': return "membranes";
    case 'P': return "compliant";
    case 'T': return "thrusters";
    case 'F': return "frame";
    case 'K': return "contact";
    default: return "run";
    }
}

/* The flat keys the table does not hold: model (the membrane's shape) and
 * the render.* keys (the scene's render group). */
static int handled_apart(const char *flat)
{
    return !strcmp(flat, "model") || !strncmp(flat, "render.", 7);
}

void fx_sw_scene_check_table(void)
{
    for (const sw_row *r = rows; r->flat; r++) {
        const fx_param_def *d = NULL;
        for (const fx_param_def *k = fx_sw_keys; k->key && !d; k++)
            if (!strcmp(k->key, r->flat)) d = k;
        const fx_scene_kind *k = fx_scene_kind_find(section_of(r->where));
        const fx_scene_key *sk = k ? fx_scene_key_find(k, r->key) : NULL;
        if (!d || !sk || (r->comp >= 0) != (sk->d.type == FX_T_VEC3 && d->type != FX_T_VEC3)) {
            fprintf(stderr, "flexode: internal error: sweeper scene row %s -> %s.%s\n", r->flat, section_of(r->where), r->key);
            abort();
        }
    }
    for (const fx_param_def *k = fx_sw_keys; k->key; k++) {
        int found = handled_apart(k->key);
        for (const sw_row *r = rows; r->flat && !found; r++) found = !strcmp(r->flat, k->key);
        if (!found) {
            fprintf(stderr, "flexode: internal error: sweeper key %s has no place in the scene\n", k->key);
            abort();
        }
    }
}

/* The value as --set text: numbers with 17 significant digits (exact). */
static void value_text(int type, const fx_value *v, char *buf, size_t n)
{
    switch (type) {
    case FX_T_STRING: snprintf(buf, n, "%s", v->s); break;
    case FX_T_INT: snprintf(buf, n, "%d", (int)v->v[0]); break;
    case FX_T_DOUBLE: snprintf(buf, n, "%.17g", v->v[0]); break;
    default: snprintf(buf, n, "%.17g,%.17g,%.17g", v->v[0], v->v[1], v->v[2]); break;
    }
}

typedef struct sw_names {
    const char *stack, *debris, *membrane, *pair, *ctrl;
} sw_names;

/* Element of row r (thruster module i for 'T') and its path prefix. */
static void *row_elem(fx_scene *sc, const sw_names *nm, const sw_row *r, int i, char *path, size_t n)
{
    const char *sec = section_of(r->where), *name = NULL;
    switch (r->where) {
    case 'C': name = nm->ctrl; break;
    case 'S': name = nm->stack; break;
    case 'D': name = nm->debris; break;
    case 'M': name = nm->membrane; break;
    case 'P': name = nm->pair; break;
    case 'T': name = sc->thrusters[i].name; break;
    default: break;
    }
    const fx_scene_kind *k = fx_scene_kind_find(sec);
    if (!name) {
        snprintf(path, n, "%s.%s", sec, r->key);
        return fx_scene_elem(sc, k, 0);
    }
    snprintf(path, n, "%s.%s.%s", sec, name, r->key);
    int idx = -1;
    if (fx_scene_find(sc, name, &idx) != k) return NULL;
    return fx_scene_elem(sc, k, idx);
}

/* ---- flat keys -> scene (flexode-sweeper) ---- */

static void *add(fx_scene *sc, const char *sec, const char *name, fx_err *err)
{
    return fx_scene_add(sc, sec, name, err);
}

int fx_sw_scene_from_config(fx_scene *sc, const fx_config *cfg, fx_err *err)
{
    int rc;
    fx_sw_scene_check_table();
    /* the flat keys' own cross-checks first, so flexode-sweeper's messages
     * name its keys as they always did */
    if ((rc = fx_sw_check_config(cfg, err))) return rc;
    int dim3 = strcmp(fx_cfg_s(cfg, "model"), "2d") != 0, nmod = dim3 ? 4 : 2;
    snprintf(sc->title, sizeof sc->title, "momentum-exchange debris sweeper (seed 001), %s", dim3 ? "3-d" : "2-d");
    snprintf(sc->outputs.scenario, sizeof sc->outputs.scenario, "sweeper");
    snprintf(sc->frame.kind, sizeof sc->frame.kind, "lvlh");
    fx_scene_body *stack = add(sc, "bodies", N_STACK, err), *debris = stack ? add(sc, "bodies", N_DEBRIS, err) : NULL;
    if (!debris) return FX_EINPUT;
    snprintf(stack->shape, sizeof stack->shape, "frame");
    fx_v3_set(stack->inertia, 0, 0, 0);
    fx_v3_set(stack->dims, 0, 0, 0);
    debris->collide = 1;
    fx_scene_membrane *m = add(sc, "membranes", N_MEMBRANE, err);
    fx_scene_compliant *p = m ? add(sc, "compliant", N_PAIR, err) : NULL;
    fx_scene_controller *c = p ? add(sc, "controllers", N_CTRL, err) : NULL;
    if (!c) return FX_EINPUT;
    snprintf(m->frame, sizeof m->frame, N_STACK);
    snprintf(m->shape, sizeof m->shape, "%s", dim3 ? "square" : "string");
    snprintf(p->a, sizeof p->a, N_MEMBRANE);
    snprintf(p->b, sizeof p->b, N_DEBRIS);
    snprintf(c->stack, sizeof c->stack, N_STACK);
    snprintf(c->debris, sizeof c->debris, N_DEBRIS);
    snprintf(c->membrane, sizeof c->membrane, N_MEMBRANE);
    double L = fx_cfg_d(cfg, "frame.side"), ym = 0.5 * (fx_cfg_d(cfg, "module.size") + fx_cfg_d(cfg, "frame.bar"));
    for (int i = 0; i < nmod; i++) {
        char name[FX_SCENE_NAME];
        snprintf(name, sizeof name, "module%d", i + 1);
        fx_scene_thruster *t = add(sc, "thrusters", name, err);
        if (!t) return FX_EINPUT;
        snprintf(t->body, sizeof t->body, N_STACK);
        /* the corners behind the membrane (sweeper_model.c layout_parts) */
        fx_v3_set(t->point, (i & 1) ? 0.5 * L : -0.5 * L, ym, dim3 ? ((i & 2) ? 0.5 * L : -0.5 * L) : 0.0);
    }
    sw_names nm = {N_STACK, N_DEBRIS, N_MEMBRANE, N_PAIR, N_CTRL};
    for (const sw_row *r = rows; r->flat; r++) {
        const fx_param_def *d = fx_config_def(cfg, r->flat);
        const fx_value *v = &cfg->vals[d - cfg->defs];
        for (int i = 0; i < (r->where == 'T' ? nmod : 1); i++) {
            char path[160], text[200];
            void *e = row_elem(sc, &nm, r, i, path, sizeof path);
            const fx_scene_key *key = fx_scene_key_find(fx_scene_kind_find(section_of(r->where)), r->key);
            if (r->comp >= 0) { /* one component of a vector key */
                fx_value w = fx_scene_key_value(key, e);
                w.v[r->comp] = v->v[0];
                value_text(FX_T_VEC3, &w, text, sizeof text);
            } else {
                value_text(d->type, v, text, sizeof text);
            }
            if ((rc = fx_scene_key_set(key, e, path, text, err))) return rc;
        }
    }
    /* the rigid contacts (debris against bars and modules) share the pads' friction */
    sc->contact.mu_s = p->mu_s;
    sc->contact.mu_k = p->mu_k;
    sc->contact.v_stick = p->v_stick;
    sc->contact.max_contacts = 8;
    sc->run.blowup = 10.0;
    for (int i = 0; fx_scene_render_defs[i].key; i++) {
        const fx_param_def *d = fx_config_def(cfg, fx_scene_render_defs[i].key);
        if (d) sc->render[i] = cfg->vals[d - cfg->defs];
    }
    return FX_OK;
}

/* ---- scene -> flat keys (the controller) ---- */

static int zero3(const double v[3])
{
    return v[0] == 0 && v[1] == 0 && v[2] == 0;
}

static int must_zero(const char *body, const char *key, const double v[3], const char *why, fx_err *err)
{
    if (zero3(v)) return FX_OK;
    return fx_errf(err, FX_EINPUT, "bodies.%s.%s = %g,%g,%g: must be 0,0,0 in a sweeper scene (%s)", body, key, v[0], v[1],
                   v[2], why);
}

/* The structure the sweeper's builder makes, checked element by element. */
static int check_structure(const fx_scene *sc, const fx_scene_controller *c, sw_names *nm, int *nmod, fx_err *err)
{
    const fx_scene_body *S = &sc->bodies[fx_scene_body_index(sc, c->stack)];
    const fx_scene_body *D = &sc->bodies[fx_scene_body_index(sc, c->debris)];
    const fx_scene_membrane *M = NULL;
    for (int i = 0; i < sc->nmembranes; i++)
        if (!strcmp(sc->membranes[i].name, c->membrane)) M = &sc->membranes[i];
    int rc;
    if (strcmp(sc->frame.kind, "lvlh"))
        return fx_errf(err, FX_EINPUT, "frame.kind = %s: the sweeper controller works in the LVLH frame (lvlh)", sc->frame.kind);
    if (strcmp(S->shape, "frame"))
        return fx_errf(err, FX_EINPUT, "bodies.%s.shape = %s: the sweeper's stack must be a frame", S->name, S->shape);
    if (!zero3(S->inertia))
        return fx_errf(err, FX_EINPUT, "bodies.%s.inertia = %g,%g,%g: must be 0,0,0 (the stack's inertia comes from its bars and modules)",
                       S->name, S->inertia[0], S->inertia[1], S->inertia[2]);
    const char *at_start = "the sweeper starts at the LVLH origin, at rest";
    if ((rc = must_zero(S->name, "pos", S->pos, at_start, err)) || (rc = must_zero(S->name, "rot", S->rot, at_start, err)) ||
        (rc = must_zero(S->name, "vel", S->vel, at_start, err)) || (rc = must_zero(S->name, "omega", S->omega, at_start, err)) ||
        (rc = must_zero(S->name, "com", S->com, "the stack's centre of mass comes from its parts", err)))
        return rc;
    if (*S->at) return fx_errf(err, FX_EINPUT, "bodies.%s.at = \"%s\": must be empty in a sweeper scene", S->name, S->at);
    const char *placed = "the controller places the debris: debris_offset, debris_gap, debris_speed, debris_spin";
    if ((rc = must_zero(D->name, "pos", D->pos, placed, err)) || (rc = must_zero(D->name, "rot", D->rot, placed, err)) ||
        (rc = must_zero(D->name, "vel", D->vel, placed, err)) || (rc = must_zero(D->name, "omega", D->omega, placed, err)) ||
        (rc = must_zero(D->name, "com", D->com, "its centre of mass is its geometric centre", err)) ||
        (rc = must_zero(D->name, "inertia_off", D->inertia_off, "principal axes", err)))
        return rc;
    if (*D->at) return fx_errf(err, FX_EINPUT, "bodies.%s.at = \"%s\": must be empty in a sweeper scene", D->name, D->at);
    if (!D->collide) return fx_errf(err, FX_EINPUT, "bodies.%s.collide = 0: the debris must collide (1)", D->name);
    for (int i = 0; i < sc->nbodies; i++)
        if (&sc->bodies[i] != S && &sc->bodies[i] != D)
            return fx_errf(err, FX_EINPUT, "bodies.%s: a sweeper scene has two bodies, the stack %s and the debris %s",
                           sc->bodies[i].name, S->name, D->name);
    if (strcmp(M->frame, S->name))
        return fx_errf(err, FX_EINPUT, "membranes.%s.frame = \"%s\": must be the controller's stack %s", M->name, M->frame, S->name);
    if (sc->nmembranes != 1) return fx_errf(err, FX_EINPUT, "membranes: a sweeper scene has one membrane");
    if (sc->ncompliant != 1 || strcmp(sc->compliant[0].a, M->name) || strcmp(sc->compliant[0].b, D->name))
        return fx_errf(err, FX_EINPUT, "compliant: a sweeper scene has one pair, a = \"%s\", b = \"%s\"", M->name, D->name);
    const fx_scene_compliant *P = &sc->compliant[0];
    if (sc->contact.mu_s != P->mu_s || sc->contact.mu_k != P->mu_k || sc->contact.v_stick != P->v_stick)
        return fx_errf(err, FX_EINPUT, "contact.mu_s = %g: the sweeper's rigid contacts take the pads' friction: mu_s, mu_k, "
                       "v_stick as compliant.%s (%g, %g, %g)", sc->contact.mu_s, P->name, P->mu_s, P->mu_k, P->v_stick);
    if (sc->contact.max_contacts != 8)
        return fx_errf(err, FX_EINPUT, "contact.max_contacts = %d: the sweeper uses 8", sc->contact.max_contacts);
    int dim3 = !strcmp(M->shape, "square");
    *nmod = dim3 ? 4 : 2;
    if (sc->nthrusters != *nmod)
        return fx_errf(err, FX_EINPUT, "thrusters: a %s membrane needs %d thruster modules on %s (the scene has %d)", M->shape,
                       *nmod, S->name, sc->nthrusters);
    double L = S->dims[0], ym = 0.5 * (sc->thrusters[0].size + S->dims[1]);
    for (int i = 0; i < *nmod; i++) {
        const fx_scene_thruster *t = &sc->thrusters[i];
        double want[3] = {(i & 1) ? 0.5 * L : -0.5 * L, ym, dim3 ? ((i & 2) ? 0.5 * L : -0.5 * L) : 0.0};
        if (strcmp(t->body, S->name))
            return fx_errf(err, FX_EINPUT, "thrusters.%s.body = \"%s\": must be the stack %s", t->name, t->body, S->name);
        double dd[3];
        fx_v3_sub(dd, t->point, want);
        if (fx_v3_norm(dd) > 1e-9 * (1 + L))
            return fx_errf(err, FX_EINPUT, "thrusters.%s.point = %g,%g,%g: module %d sits at the frame corner %g,%g,%g", t->name,
                           t->point[0], t->point[1], t->point[2], i + 1, want[0], want[1], want[2]);
        if (!zero3(t->force))
            return fx_errf(err, FX_EINPUT, "thrusters.%s.force = %g,%g,%g: must be 0,0,0 (the controller commands it)", t->name,
                           t->force[0], t->force[1], t->force[2]);
        if (strcmp(t->frame, "world") || t->t_on != 0 || isfinite(t->t_off) || strcmp(t->shaper, "none"))
            return fx_errf(err, FX_EINPUT, "thrusters.%s: the controller commands it: frame world, t_on 0, t_off inf, shaper none", t->name);
    }
    nm->stack = S->name;
    nm->debris = D->name;
    nm->membrane = M->name;
    nm->pair = P->name;
    nm->ctrl = c->name;
    return FX_OK;
}

/* "KEY = VALUE: reason" of the flat parser, renamed to the scene path. */
static int rename_err(fx_err *err, const char *path, const char *text)
{
    const char *reason = strstr(err->msg, ": ");
    char r[sizeof err->msg];
    snprintf(r, sizeof r, "%s", reason ? reason + 2 : err->msg);
    return fx_errf(err, FX_EINPUT, "%s = %s: %s (flexode-sweeper's bound)", path, text, r);
}

int fx_sw_config_from_scene(const fx_scene *sc0, const fx_scene_controller *c, fx_config *cfg, fx_err *err)
{
    fx_scene *sc = (fx_scene *)sc0; /* read only: row_elem returns element pointers */
    sw_names nm;
    int nmod = 0, rc;
    fx_sw_scene_check_table();
    if ((rc = check_structure(sc, c, &nm, &nmod, err))) return rc;
    if ((rc = fx_config_init(cfg, fx_sw_keys, err))) return rc;
    const fx_scene_membrane *M = &sc->membranes[0];
    if ((rc = fx_config_set(cfg, "model", strcmp(M->shape, "square") ? "2d" : "3d", "config", err))) return rc;
    for (const sw_row *r = rows; r->flat; r++) {
        char path[160], text[200], t0[200] = "";
        for (int i = 0; i < (r->where == 'T' ? nmod : 1); i++) {
            void *e = row_elem(sc, &nm, r, i, path, sizeof path);
            const fx_scene_key *key = fx_scene_key_find(fx_scene_kind_find(section_of(r->where)), r->key);
            fx_value v = fx_scene_key_value(key, e);
            if (r->comp >= 0) {
                v.v[0] = v.v[r->comp];
                value_text(FX_T_DOUBLE, &v, text, sizeof text);
            } else {
                value_text(key->d.type, &v, text, sizeof text);
            }
            if (i == 0) snprintf(t0, sizeof t0, "%s", text);
            else if (strcmp(text, t0))
                return fx_errf(err, FX_EINPUT, "%s = %s: the sweeper's modules are alike (%s.%s.%s = %s)", path, text,
                               "thrusters", sc->thrusters[0].name, r->key, t0);
        }
        if (r->where == 'T') row_elem(sc, &nm, r, 0, path, sizeof path);
        if ((rc = fx_config_set(cfg, r->flat, t0, "config", err))) return rename_err(err, path, t0);
    }
    for (int i = 0; fx_scene_render_defs[i].key; i++) {
        const fx_param_def *d = fx_config_def(cfg, fx_scene_render_defs[i].key);
        if (d) cfg->vals[d - cfg->defs] = sc->render[i];
    }
    return fx_sw_check_config(cfg, err);
}

/* ---- the controller ---- */

typedef struct sw_state {
    fx_config cfg;
    fx_sweeper sw;
    fx_sw_out out;
} sw_state;

static int ctl_build(fx_app *a, const fx_scene_controller *c, fx_err *err)
{
    sw_state *st = calloc(1, sizeof *st); /* freed by ctl_free */
    if (!st) return fx_errf(err, FX_ENOMEM, "sweeper controller: out of memory");
    a->ctl_data = st;
    int rc = fx_sw_config_from_scene(&a->sc, c, &st->cfg, err);
    if (!rc) rc = fx_sw_build(&st->sw, &st->cfg, err);
    a->b.w = st->sw.w; /* freed by the skeleton, also after a failed build */
    return rc;
}

static int ctl_open(fx_app *a, const char *dir, fx_err *err)
{
    sw_state *st = a->ctl_data;
    return fx_sw_out_open_series(&st->out, &st->sw, dir, err);
}

static int ctl_sample(fx_app *a, fx_run *r)
{
    return fx_sw_out_sample(&((sw_state *)a->ctl_data)->out, r);
}

static int ctl_frame(fx_app *a, fx_run *r)
{
    return fx_sw_out_frame(a->frames, &((sw_state *)a->ctl_data)->sw, r);
}

static int ctl_stop(fx_app *a, fx_run *r)
{
    (void)r;
    return fx_sw_finished(&((sw_state *)a->ctl_data)->sw);
}

static int ctl_close(fx_app *a, fx_run *r, int run_rc, fx_err *err)
{
    return fx_sw_out_close(&((sw_state *)a->ctl_data)->out, r, run_rc, err);
}

static void ctl_report(const fx_app *a)
{
    const fx_sweeper *s = &((const sw_state *)a->ctl_data)->sw;
    fprintf(stderr, "%s: %s; dv %.3f m/s of %.3f, perigee %.1f -> %.1f km; wrote %s/\n", a->def->prog, s->c.verdict,
            s->c.dv_sensed, s->cp.dv_target, s->perigee0 / 1e3, fx_sw_perigee(s) / 1e3, fx_outdir_final());
}

static void ctl_free(fx_app *a)
{
    sw_state *st = a->ctl_data;
    if (!st) return;
    fx_config_free(&st->cfg); /* the skeleton destroys the world (a->b.w) */
    free(st);
    a->ctl_data = NULL;
}

const fx_app_controller fx_sw_controller = {
    .type = "sweeper",
    .build = ctl_build,
    .open = ctl_open,
    .sample = ctl_sample,
    .frame = ctl_frame,
    .stop = ctl_stop,
    .close = ctl_close,
    .report = ctl_report,
    .free = ctl_free,
};
