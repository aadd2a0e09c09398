/* engine/scene.c — the scene's key tables, defaults, --set and validation.
 *
 * Every key of every element kind is one row below, bound to its field with
 * offsetof; nothing else in the program names a scene key as a string. The
 * values are checked by the same code as the flat scenario keys
 * (fx_param_parse), so a message reads "tethers.main.ct = -5: must be > 0 (N/m)". */
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"
#include "shaper.h"

const fx_param_def fx_scene_render_defs[] = {FX_RENDER_KEYS, {0}};

#define KEY(type, k, field, def, flags, lo, hi, choices, unit, help) \
    {{k, type, def, flags, lo, hi, choices, unit, help}, offsetof(ST, field), FX_SK_SCALAR, 0, 0}
#define KD(k, field, def, flags, unit, help) KEY(FX_T_DOUBLE, k, field, def, flags, 0, 0, NULL, unit, help)
#define KV(k, field, def, flags, unit, help) KEY(FX_T_VEC3, k, field, def, flags, 0, 0, NULL, unit, help)
#define KI(k, field, def, lo, hi, help) KEY(FX_T_INT, k, field, def, 0, lo, hi, NULL, "", help)
#define KS(k, field, def, choices, help) KEY(FX_T_STRING, k, field, def, 0, 0, 0, choices, "", help)
#define KL(k, field, count, max, help) \
    {{k, FX_T_STRING, "", 0, 0, 0, NULL, "", help}, offsetof(ST, field), FX_SK_LIST, offsetof(ST, count), max}
#define KEND {{0}, 0, 0, 0, 0}
/* an element's `channels` (app/scene_out.c checks the names), written only when set */
#define KCH(help) \
    {{"channels", FX_T_STRING, "", FX_SK_OPTIONAL, 0, 0, NULL, "", help}, offsetof(ST, channels), FX_SK_LIST, \
     offsetof(ST, nchannels), FX_SCENE_MAX_CHANNELS}

#define ST fx_scene_body
static const fx_scene_key body_keys[] = {
    KD("mass", mass, "1", FX_P_POS, "kg", "mass"),
    KV("inertia", inertia, "1,1,1", FX_P_NONNEG, "kg m^2", "principal moments about the centre of mass, body axes; a 0 (0,0,0): the solid shape's"),
    KV("inertia_off", inertia_off, "0,0,0", 0, "kg m^2", "products of inertia Ixy, Ixz, Iyz"),
    KV("com", com, "0,0,0", 0, "m", "centre of mass in the geometric frame"),
    KS("at", at, "", NULL, "place relative to a point of this body (listed before); empty: pos is absolute"),
    KV("at_point", at_point, "0,0,0", 0, "m", "that point, in the geometric frame of `at`"),
    KV("pos", pos, "0,0,0", 0, "m", "world position of the geometric origin (offset from the `at` point)"),
    KV("rot", rot, "0,0,0", 0, "rad", "initial attitude: rotation vector (axis x angle), world"),
    KV("vel", vel, "0,0,0", 0, "m/s", "initial velocity of the centre of mass, world"),
    KV("omega", omega, "0,0,0", 0, "rad/s", "initial angular velocity, body axes"),
    KS("shape", shape, "none", "none|box|sphere|cylinder|capsule|frame", "drawing and (collide = 1) collision shape; frame: a square frame of four bars in the x-z plane that membranes span (flex/membrane.h)"),
    KV("dims", dims, "1,1,1", FX_P_NONNEG, "m",
       "box: sides; sphere: radius, -, -; cylinder: radius, length (z), -; capsule: radius, length of its cylinder part (z; the whole capsule is length + 2 radius long), -; frame: side, bar section, -"),
    KI("collide", collide, "0", 0, 1, "1: give it an ODE geom (contacts)"),
    KCH("timeseries.csv channels it records (x y z vx vy vz wx wy wz tilt_deg; \"none\": none); empty: x y z wx wy wz tilt_deg"),
    KEND,
};
#undef ST

/* Defaults: the tow's panel (docs/model.md §1-2). */
#define ST fx_scene_panel
static const fx_scene_key panel_keys[] = {
    KS("host", host, "", NULL, "body the panel is clamped to"),
    KV("root", root, "0,0,0", 0, "m", "root in the host's geometric frame"),
    KV("span", span, "0,1,0", 0, "", "unit vector along the panel, host axes"),
    KV("bend", bend, "0,0,1", 0, "", "unit deflection direction (normal to span), host axes"),
    KD("length", length, "5", FX_P_POS, "m", "panel length"),
    KD("ej", ej, "1840", FX_P_POS, "N m^2", "bending stiffness"),
    KD("mu", mu, "10", FX_P_POS, "kg/m", "mass per length"),
    KI("modes", modes, "3", 1, 12, "bending modes (cantilever, docs/model.md §2)"),
    KD("zeta", zeta, "0", FX_P_NONNEG, "", "structural damping ratio of every mode"),
    KD("width", width, "1", FX_P_POS, "m", "panel width (drawing; the free body after a break)"),
    KD("break_q", break_q, "inf", FX_P_POS | FX_P_INF, "m", "tip deflection that breaks it off; inf: never"),
    KCH("timeseries.csv channels it records (q1 .. q<modes>, tip; \"none\": none); empty: every q and tip"),
    KEND,
};
#undef ST

/* Defaults: the tow's tether, paper case 1 (docs/model.md §1, §3). */
#define ST fx_scene_tether
static const fx_scene_key tether_keys[] = {
    KS("model", model, "spring", "spring|lumped|modal", "massless spring, lumped-mass chain or string modes (docs/model.md §3)"),
    KS("a", a, "", NULL, "body at end a"),
    KV("a_point", a_point, "0,0,0", 0, "m", "attachment on a, its geometric frame"),
    KS("b", b, "", NULL, "body at end b"),
    KV("b_point", b_point, "0,0,0", 0, "m", "attachment on b, its geometric frame"),
    KD("l0", l0, "50", FX_P_POS, "m", "free length"),
    KD("ct", ct, "15586", FX_P_POS, "N/m", "axial stiffness of the whole tether"),
    KD("dt", dt, "0", FX_P_NONNEG, "N s/m", "axial damping of the whole tether"),
    KD("density", density, "0.01123", FX_P_POS, "kg/m", "linear density (lumped, modal)"),
    KI("segments", segments, "20", 1, 2000, "lumped: number of segments"),
    KI("modes", modes, "5", 1, 50, "modal: string modes per plane"),
    KS("integrator", integrator, "auto", "auto|explicit|implicit|genalpha", "lumped: chain integrator (flex/tether_lumped.c)"),
    KD("zeta", zeta, "0", FX_P_NONNEG, "", "modal: string mode damping ratio"),
    KCH("timeseries.csv channels it records (tension tension_a length phi_deg distance midspan slack; \"none\": none); "
        "empty: tension length phi_deg distance midspan"),
    KEND,
};
#undef ST

#define ST fx_scene_thruster
static const fx_scene_key thruster_keys[] = {
    KS("body", body, "", NULL, "body it pushes"),
    KV("point", point, "0,0,0", 0, "m", "where the force acts, geometric frame"),
    KV("force", force, "0,0,0", 0, "N", "force, in `frame`"),
    KS("frame", frame, "world", "world|body", "frame of `force`"),
    KD("t_on", t_on, "0", FX_P_NONNEG, "s", "on from"),
    KD("t_off", t_off, "inf", FX_P_POS | FX_P_INF, "s", "off at"),
    KS("shaper", shaper, "none", "none|ramp|zv|zvd|ei|profile", "magnitude profile of the burn's start and end (docs/shaping.md)"),
    KD("shaper_freq", shaper_freq, "0", FX_P_NONNEG, "rad/s", "zv/zvd/ei design frequency (> 0 for them); ramp: one period when ramp_time = 0"),
    KEY(FX_T_DOUBLE, "shaper_zeta", shaper_zeta, "0", FX_P_NONNEG, 0, 0.99, NULL, "", "design damping ratio"),
    KEY(FX_T_DOUBLE, "shaper_vtol", shaper_vtol, "0.05", FX_P_NONNEG, 0, 0.5, NULL, "", "ei: residual vibration tolerated at the design frequency"),
    KD("ramp_time", ramp_time, "0", FX_P_NONNEG, "s", "ramp: rise (and fall) time; 0: one period 2 pi / shaper_freq"),
    KS("profile", profile, "", NULL, "profile: magnitude points \"t,s t,s ...\" from t_on (s in [0, 1])"),
    KD("thrust_max", thrust_max, "inf", FX_P_POS | FX_P_INF, "N", "module: force magnitude limit (a controller's allocation)"),
    KD("isp", isp, "inf", FX_P_POS | FX_P_INF, "s", "module: specific impulse; fuel drops by |F| dt / (isp g0); inf: no fuel use"),
    KD("fuel", fuel, "0", FX_P_NONNEG, "kg", "module: fuel at the start (part of the body's mass)"),
    KD("dry_mass", dry_mass, "0", FX_P_NONNEG, "kg", "module: mass without fuel (part of the body's mass)"),
    KD("size", size, "0", FX_P_NONNEG, "m", "module: cube side, centred at `point`; 0: a point force, no mass"),
    KEND,
};
#undef ST

/* Defaults: the sweeper's membrane (docs/sweeper.md, docs/model.md §5). */
#define ST fx_scene_membrane
static const fx_scene_key membrane_keys[] = {
    KS("frame", frame, "", NULL, "body it spans (shape frame: the membrane fills the frame's side)"),
    KS("shape", shape, "square", "square|string", "square: nodes x nodes in the frame's x-z plane, normal +y; string: its 2-d section along x"),
    KI("nodes", nodes, "21", 3, 401, "nodes per side including the frame edge (string: along it)"),
    KD("density", density, "0.2", FX_P_POS, "kg/m^2", "areal density"),
    KD("tension", tension, "100", FX_P_POS, "N/m", "isotropic pretension"),
    KD("et", et, "5e4", FX_P_POS, "N/m", "in-plane stiffness E t (must exceed tension)"),
    KD("zeta", zeta, "0.1", FX_P_NONNEG, "", "damping ratio of the first transverse mode"),
    KD("node_radius", node_radius, "0.05", FX_P_POS, "m", "contact sphere radius of a node"),
    KI("substeps", substeps, "0", 0, 1000, "sub-steps per step (0: from the stiffest frequency)"),
    KD("max_deflection", max_deflection, "2.0", FX_P_POS, "m", "deflection bound (the controller fails beyond)"),
    KEND,
};
#undef ST

/* Defaults: the sweeper's node pads on an aluminium debris (docs/model.md §4). */
#define ST fx_scene_compliant
static const fx_scene_key compliant_keys[] = {
    KS("a", a, "", NULL, "membrane whose nodes touch (spheres of its node_radius)"),
    KS("b", b, "", NULL, "body they touch (its collision shape)"),
    KS("damping", damping, "exact", "exact|flores|hunt-crossley|lankarani-nikravesh", "Hunt-Crossley damping chi from e"),
    KEY(FX_T_DOUBLE, "e", e, "0.5", FX_P_POS, 0, 1, NULL, "", "restitution coefficient"),
    KD("e_a", e_a, "5e6", FX_P_POS, "Pa", "Young's modulus of a's node pads"),
    KEY(FX_T_DOUBLE, "nu_a", nu_a, "0.45", FX_P_NONNEG, 0, 0.5, NULL, "", "Poisson ratio of the pads"),
    KD("e_b", e_b, "70e9", FX_P_POS, "Pa", "Young's modulus of b's skin"),
    KEY(FX_T_DOUBLE, "nu_b", nu_b, "0.33", FX_P_NONNEG, 0, 0.5, NULL, "", "Poisson ratio of b's skin"),
    KD("mu_s", mu_s, "0.4", FX_P_NONNEG, "", "static friction"),
    KD("mu_k", mu_k, "0.3", FX_P_NONNEG, "", "kinetic friction"),
    KD("v_stick", v_stick, "1e-3", FX_P_POS, "m/s", "stick below this tangential speed"),
    KD("v_min", v_min, "1e-3", FX_P_POS, "m/s", "floor on the onset speed in chi = c / v0"),
    KD("max_depth", max_depth, "0.01", FX_P_POS, "m", "stated bound on node penetration (sizes the membrane's sub-steps)"),
    KEND,
};
#undef ST

/* type sweeper: the defaults and bounds are flexode-sweeper's control.*,
 * capture.*, approach.*, burn.*, departure.* and debris placement keys. */
#define ST fx_scene_controller
static const fx_scene_key controller_keys[] = {
    KS("type", type, "sweeper", "sweeper", "the controller: sweeper (phase machine approach, capture, burn, departure; docs/sweeper.md)"),
    KS("stack", stack, "", NULL, "sweeper: the frame body whose thruster modules it commands"),
    KS("debris", debris, "", NULL, "sweeper: the body it captures (placed by debris_offset, debris_gap, debris_speed)"),
    KS("membrane", membrane, "", NULL, "sweeper: the membrane on the stack that holds the debris"),
    KD("perigee_target", perigee_target, "200e3", FX_P_POS, "m", "debris perigee altitude to reach (sets burn_dv when 0)"),
    KV("debris_offset", debris_offset, "0.3,0,0.2", 0, "m", "debris start: lateral offset from the membrane centre (x, -, z)"),
    KD("debris_gap", debris_gap, "0.5", FX_P_POS, "m", "debris start: gap to the membrane"),
    KD("debris_speed", debris_speed, "0.1", FX_P_POS, "m/s", "debris start: closing speed along +y"),
    KV("debris_spin", debris_spin, "0,0.02,0", 0, "rad/s", "debris start: angular velocity, world axes"),
    KD("kd_n", kd_n, "1.0", FX_P_NONNEG, "1/s", "normal relative-velocity gain"),
    KD("kp_l", kp_l, "0.09", FX_P_NONNEG, "1/s^2", "lateral centring stiffness gain"),
    KD("kd_l", kd_l, "0.42", FX_P_NONNEG, "1/s", "lateral centring damping gain"),
    KD("kp_l_burn", kp_l_burn, "0", FX_P_NONNEG, "1/s^2", "lateral stiffness gain in the burn (0: damping only)"),
    KD("att_omega", att_omega, "0.5", FX_P_POS, "rad/s", "attitude loop bandwidth"),
    KD("att_zeta", att_zeta, "1.0", FX_P_POS, "", "attitude loop damping ratio"),
    KD("capture_push", capture_push, "0.02", FX_P_NONNEG, "m/s^2", "stack acceleration holding the debris during capture"),
    KD("capture_settle", capture_settle, "5", FX_P_NONNEG, "s", "calm this long = captured"),
    KD("capture_v_tol", capture_v_tol, "0.01", FX_P_POS, "m/s", "calm: relative speed below"),
    KD("capture_r_tol", capture_r_tol, "0.1", FX_P_POS, "m", "calm: lateral offset below"),
    KD("capture_lost", capture_lost, "2", FX_P_POS, "s", "contact lost this long after contact = slipped off"),
    KD("capture_timeout", capture_timeout, "120", FX_P_POS, "s", "capture phase timeout"),
    KD("approach_timeout", approach_timeout, "60", FX_P_POS, "s", "approach phase timeout"),
    KD("burn_dv", burn_dv, "0", FX_P_NONNEG, "m/s", "de-orbit dv (0: from perigee_target, docs/model.md §5)"),
    KD("burn_accel", burn_accel, "0", FX_P_NONNEG, "m/s^2", "stack acceleration in the burn (0: burn_thrust_fraction of full thrust)"),
    KEY(FX_T_DOUBLE, "burn_thrust_fraction", burn_thrust_fraction, "0.8", FX_P_POS, 0, 1, NULL, "", "share of the total thrust the burn may use"),
    KD("burn_ramp", burn_ramp, "10", FX_P_NONNEG, "s", "burn ramp-up time"),
    KS("burn_shaper", burn_shaper, "ramp", "ramp|zv|zvd|ei", "burn start: the cosine ramp alone, or convolved with an input shaper (docs/shaping.md)"),
    KD("burn_shaper_freq", burn_shaper_freq, "0", FX_P_NONNEG, "rad/s", "zv/zvd/ei: the design frequency (> 0 with them)"),
    KEY(FX_T_DOUBLE, "burn_shaper_zeta", burn_shaper_zeta, "0", 0, 0, 0.99, NULL, "", "zv/zvd/ei: the design damping ratio"),
    KD("burn_timeout", burn_timeout, "900", FX_P_POS, "s", "burn phase timeout"),
    KD("departure_clearance", departure_clearance, "2", FX_P_POS, "m", "gap at which the departure is done"),
    KD("departure_timeout", departure_timeout, "60", FX_P_POS, "s", "departure phase timeout"),
    KEND,
};
#undef ST

#define ST fx_scene_frame
static const fx_scene_key frame_keys[] = {
    KS("kind", kind, "inertial", "inertial|lvlh", "inertial, or the LVLH frame of a circular orbit (x radial, y along-track)"),
    KS("gravity", gravity, "hcw", "hcw|nonlinear|none", "lvlh: relative gravity (Hill-Clohessy-Wiltshire or the full form)"),
    KD("altitude", altitude, "800e3", FX_P_POS, "m", "lvlh: altitude of the reference circular orbit"),
    KEND,
};
#undef ST

#define ST fx_scene_contact
static const fx_scene_key contact_keys[] = {
    KD("k", k, "1e6", FX_P_POS, "N/m", "contact stiffness (ODE soft contact, ERP/CFM)"),
    KD("c", c, "2e4", FX_P_NONNEG, "N s/m", "contact damping"),
    KD("mu_s", mu_s, "0.4", FX_P_NONNEG, "", "static friction"),
    KD("mu_k", mu_k, "0.3", FX_P_NONNEG, "", "kinetic friction"),
    KD("v_stick", v_stick, "1e-3", FX_P_POS, "m/s", "slip speed below which mu_s applies"),
    KI("max_contacts", max_contacts, "8", 1, 16, "contact points per pair of geoms"),
    KEND,
};
#undef ST

#define ST fx_scene_run
static const fx_scene_key run_keys[] = {
    KD("duration", duration, "200", FX_P_POS, "s", "simulated time"),
    KEY(FX_T_DOUBLE, "dt", dt, "0.002", FX_P_POS, 0, 0.1, NULL, "s", "fixed step (the tow's convergence study: 2 ms)"),
    KD("sample_dt", sample_dt, "0.02", FX_P_POS, "s", "timeseries.csv sample interval"),
    KD("blowup", blowup, "10", FX_P_NONNEG, "", "energy watchdog: stop when E - W grows past this x (|E0| + |W| + 1 J); 0: off"),
    KEND,
};
#undef ST

#define ST fx_scene_outputs
static const fx_scene_key output_keys[] = {
    KS("scenario", scenario, "scene", NULL, "\"scenario\" in summary.json"),
    KD("mean_t0", mean_t0, "20", FX_P_NONNEG, "s", "start of the window of each tether's tension_mean"),
    KD("mean_t1", mean_t1, "100", FX_P_NONNEG, "s", "end of that window"),
    KL("columns", columns, ncolumns, FX_SCENE_MAX_COLS, "timeseries.csv columns: \"channel\" or \"alias=channel\"; empty: every channel"),
    KL("results", results, nresults, FX_SCENE_MAX_RESULTS,
       "summary.json results: \"alias=elem.result\", \"alias=[a, b]\" or \"alias=max(a, b)\"; empty: every element's"),
    KEND,
};
#undef ST

#define ST fx_scene
static const fx_scene_key scene_keys[] = {
    KS("title", title, "", NULL, "one line describing the scene"),
    KEND,
};
#undef ST

#define NAMED(sec, what, doc, keys, type, arr, n, max) \
    {sec, what, doc, keys, sizeof(type), offsetof(fx_scene, arr), offsetof(fx_scene, n), max}
#define SINGLE(sec, what, doc, keys, type, field) {sec, what, doc, keys, sizeof(type), offsetof(fx_scene, field), (size_t)-1, 1}

/* The "scene" group holds top-level keys (title); render is handled apart (its
 * table is render/'s). */
const fx_scene_kind fx_scene_kinds[] = {
    SINGLE("scene", "scene", "what the scene is", scene_keys, fx_scene, title),
    NAMED("bodies", "body", "rigid bodies (ODE)", body_keys, fx_scene_body, bodies, nbodies, FX_SCENE_MAX_BODIES),
    NAMED("appendages", "panel", "cantilever panels of a modal appendage on a host body (docs/model.md §2)",
          panel_keys, fx_scene_panel, panels, npanels, FX_SCENE_MAX_PANELS),
    NAMED("tethers", "tether", "tethers between two body points (docs/model.md §3)", tether_keys, fx_scene_tether,
          tethers, ntethers, FX_SCENE_MAX_TETHERS),
    NAMED("thrusters", "thruster", "forces at body points with a schedule", thruster_keys, fx_scene_thruster,
          thrusters, nthrusters, FX_SCENE_MAX_THRUSTERS),
    NAMED("membranes", "membrane", "pretensioned membranes on a frame body (flex/membrane.h, docs/model.md §5)",
          membrane_keys, fx_scene_membrane, membranes, nmembranes, FX_SCENE_MAX_MEMBRANES),
    NAMED("compliant", "compliant contact", "compliant contact pairs: a membrane's nodes against a body, Hertz + Hunt-Crossley (flex/contact.h)",
          compliant_keys, fx_scene_compliant, compliant, ncompliant, FX_SCENE_MAX_COMPLIANT),
    NAMED("controllers", "controller", "controllers chosen by type with their parameters (sweeper: docs/sweeper.md)",
          controller_keys, fx_scene_controller, controllers, ncontrollers, FX_SCENE_MAX_CONTROLLERS),
    SINGLE("frame", "frame", "the world's frame: inertial or LVLH with relative gravity (docs/model.md §5)", frame_keys,
           fx_scene_frame, frame),
    SINGLE("contact", "contact", "rigid contacts between the bodies with collide = 1 (docs/model.md §4)", contact_keys,
           fx_scene_contact, contact),
    SINGLE("run", "run", "run settings", run_keys, fx_scene_run, run),
    SINGLE("outputs", "outputs", "what is recorded (timeseries.csv columns, summary.json results)", output_keys,
           fx_scene_outputs, outputs),
    {0},
};

const fx_scene_kind *fx_scene_kind_find(const char *section)
{
    for (const fx_scene_kind *k = fx_scene_kinds; k->section; k++)
        if (!strcmp(k->section, section)) return k;
    return NULL;
}

int fx_scene_count(const fx_scene *sc, const fx_scene_kind *k)
{
    if (k->n_off == (size_t)-1) return 1;
    return *(const int *)((const char *)sc + k->n_off);
}

void *fx_scene_elem(const fx_scene *sc, const fx_scene_kind *k, int i)
{
    if (k->n_off == (size_t)-1) return (char *)sc + k->arr_off;
    return (char *)sc + k->arr_off + (size_t)i * k->size;
}

/* ---- one value in and out of a field ---- */

static void store(const fx_scene_key *key, void *elem, const fx_value *v)
{
    char *p = (char *)elem + key->off;
    switch (key->d.type) {
    case FX_T_DOUBLE: *(double *)p = v->v[0]; break;
    case FX_T_INT: *(int *)p = (int)v->v[0]; break;
    case FX_T_VEC3: memcpy(p, v->v, 3 * sizeof(double)); break;
    case FX_T_STRING: snprintf(p, FX_SCENE_STR, "%s", v->s); break;
    }
}

/* The field as an fx_value (for the writer and the summary). */
fx_value fx_scene_key_value(const fx_scene_key *key, const void *elem)
{
    fx_value v;
    memset(&v, 0, sizeof v);
    const char *p = (const char *)elem + key->off;
    switch (key->d.type) {
    case FX_T_DOUBLE: v.v[0] = *(const double *)p; break;
    case FX_T_INT: v.v[0] = *(const int *)p; break;
    case FX_T_VEC3: memcpy(v.v, p, 3 * sizeof(double)); break;
    case FX_T_STRING: snprintf(v.s, sizeof v.s, "%s", p); break;
    }
    return v;
}

/* A list value: items separated by ';' in --set text (libconfig lists in files). */
static int set_list(const fx_scene_key *key, void *elem, const char *path, const char *text, fx_err *err)
{
    char (*items)[FX_SCENE_STR] = (void *)((char *)elem + key->off);
    int *n = (int *)((char *)elem + key->count_off);
    *n = 0;
    const char *p = text;
    while (*p) {
        const char *semi = strchr(p, ';');
        size_t len = semi ? (size_t)(semi - p) : strlen(p);
        while (len && *p == ' ') { p++; len--; }
        while (len && p[len - 1] == ' ') len--;
        if (len) {
            if (*n >= key->max) return fx_errf(err, FX_EINPUT, "%s: more than %d entries", path, key->max);
            if (len >= FX_SCENE_STR) return fx_errf(err, FX_EINPUT, "%s = %.*s: too long", path, (int)len, p);
            memcpy(items[*n], p, len);
            items[*n][len] = 0;
            (*n)++;
        }
        p = semi ? semi + 1 : p + strlen(p);
    }
    return FX_OK;
}

int fx_scene_key_set(const fx_scene_key *key, void *elem, const char *path, const char *text, fx_err *err)
{
    if (key->kind == FX_SK_LIST) return set_list(key, elem, path, text, err);
    fx_param_def d = key->d;
    d.key = path;
    fx_value v;
    int rc = fx_param_parse(&d, text, &v, err);
    if (rc) return rc;
    if (d.type == FX_T_STRING && strpbrk(v.s, "\"\\\n"))
        return fx_errf(err, FX_EINPUT, "%s = %s: quotes, backslashes and newlines are not allowed", path, text);
    store(key, elem, &v);
    return FX_OK;
}

int fx_scene_key_skipped(const fx_scene_key *key, const void *elem)
{
    if (!(key->d.flags & FX_SK_OPTIONAL)) return 0;
    if (key->kind == FX_SK_LIST) return *(const int *)((const char *)elem + key->count_off) == 0;
    fx_value v = fx_scene_key_value(key, elem), d;
    char a[200], b[200];
    if (fx_param_parse(&key->d, key->d.def, &d, NULL)) return 0;
    fx_param_format(&key->d, &v, a, sizeof a);
    fx_param_format(&key->d, &d, b, sizeof b);
    return !strcmp(a, b);
}

static void set_defaults(const fx_scene_kind *k, void *elem)
{
    for (const fx_scene_key *key = k->keys; key->d.key; key++) {
        int rc = fx_scene_key_set(key, elem, key->d.key, key->d.def, NULL);
        if (rc) { /* a default that violates its own row: a programming error, every build type */
            fprintf(stderr, "flexode: internal error: default of %s.%s\n", k->section, key->d.key);
            abort();
        }
    }
}

void fx_scene_init(fx_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    for (const fx_scene_kind *k = fx_scene_kinds; k->section; k++)
        if (k->n_off == (size_t)-1) set_defaults(k, fx_scene_elem(sc, k, 0));
    fx_err err;
    for (int i = 0; fx_scene_render_defs[i].key; i++) {
        if (i >= FX_SCENE_MAX_RENDER || fx_param_parse(&fx_scene_render_defs[i], fx_scene_render_defs[i].def, &sc->render[i], &err)) {
            fprintf(stderr, "flexode: internal error: render key %s\n", fx_scene_render_defs[i].key);
            abort();
        }
        snprintf(sc->render[i].origin, sizeof sc->render[i].origin, "default");
    }
}

const fx_scene_kind *fx_scene_find(const fx_scene *sc, const char *name, int *index)
{
    for (const fx_scene_kind *k = fx_scene_kinds; k->section; k++) {
        if (k->n_off == (size_t)-1) continue;
        for (int i = 0; i < fx_scene_count(sc, k); i++)
            if (!strcmp((const char *)fx_scene_elem(sc, k, i), name)) {
                if (index) *index = i;
                return k;
            }
    }
    return NULL;
}

static int valid_name(const char *s)
{
    if (!*s || strlen(s) >= FX_SCENE_NAME) return 0;
    for (; *s; s++)
        if (!(*s == '_' || (*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9'))) return 0;
    return 1;
}

void *fx_scene_add(fx_scene *sc, const char *section, const char *name, fx_err *err)
{
    const fx_scene_kind *k = fx_scene_kind_find(section);
    if (!k || k->n_off == (size_t)-1) {
        fx_errf(err, FX_EINPUT, "%s: unknown element kind", section);
        return NULL;
    }
    if (!valid_name(name)) {
        fx_errf(err, FX_EINPUT, "%s.%s: element names are 1-%d letters, digits or _", section, name, FX_SCENE_NAME - 1);
        return NULL;
    }
    if (!strcmp(name, "world") || fx_scene_find(sc, name, NULL)) {
        fx_errf(err, FX_EINPUT, "%s.%s: the name is already taken (names are unique over the scene)", section, name);
        return NULL;
    }
    int *n = (int *)((char *)sc + k->n_off);
    if (*n >= k->max) {
        fx_errf(err, FX_EINPUT, "%s.%s: more than %d %s elements", section, name, k->max, k->what);
        return NULL;
    }
    void *e = fx_scene_elem(sc, k, (*n)++);
    memset(e, 0, k->size);
    snprintf(e, FX_SCENE_NAME, "%s", name);
    set_defaults(k, e);
    return e;
}

const fx_scene_key *fx_scene_key_find(const fx_scene_kind *k, const char *name)
{
    for (const fx_scene_key *key = k->keys; key->d.key; key++)
        if (!strcmp(key->d.key, name)) return key;
    return NULL;
}

static int set_render(fx_scene *sc, const char *path, const char *text, const char *origin, fx_err *err)
{
    for (int i = 0; fx_scene_render_defs[i].key; i++)
        if (!strcmp(fx_scene_render_defs[i].key, path)) {
            int rc = fx_param_parse(&fx_scene_render_defs[i], text, &sc->render[i], err);
            if (!rc) snprintf(sc->render[i].origin, sizeof sc->render[i].origin, "%s", origin);
            return rc;
        }
    return fx_errf(err, FX_EINPUT, "%s: unknown key (see --help-keys)", path);
}

int fx_scene_set(fx_scene *sc, const char *path, const char *text, const char *origin, fx_err *err)
{
    char sec[64], rest[128];
    const char *dot = strchr(path, '.');
    if (!dot || (size_t)(dot - path) >= sizeof sec || strlen(dot + 1) >= sizeof rest)
        return fx_errf(err, FX_EINPUT, "%s: unknown key (expected section.element.key or section.key)", path);
    memcpy(sec, path, (size_t)(dot - path));
    sec[dot - path] = 0;
    snprintf(rest, sizeof rest, "%s", dot + 1);
    if (!strcmp(sec, "render")) return set_render(sc, path, text, origin, err);
    const fx_scene_kind *k = fx_scene_kind_find(sec);
    if (!k) return fx_errf(err, FX_EINPUT, "%s: unknown section %s (see --help-keys)", path, sec);
    void *elem = fx_scene_elem(sc, k, 0);
    const char *kname = rest;
    if (k->n_off != (size_t)-1) {
        char *d2 = strchr(rest, '.');
        if (!d2) return fx_errf(err, FX_EINPUT, "%s: expected %s.<name>.<key>", path, sec);
        *d2 = 0;
        kname = d2 + 1;
        int i = -1;
        const fx_scene_kind *fk = fx_scene_find(sc, rest, &i);
        if (fk != k) return fx_errf(err, FX_EINPUT, "%s: the scene has no %s named %s", path, k->what, rest);
        elem = fx_scene_elem(sc, k, i);
    }
    const fx_scene_key *key = fx_scene_key_find(k, kname);
    if (!key) return fx_errf(err, FX_EINPUT, "%s: unknown key of a %s (see --help-keys)", path, k->what);
    return fx_scene_key_set(key, elem, path, text, err);
}

int fx_scene_assign(fx_scene *sc, const char *a, fx_err *err)
{
    const char *eq = strchr(a, '=');
    if (!eq || eq == a) return fx_errf(err, FX_EINPUT, "--set %s: expected path=value", a);
    char path[160];
    size_t n = (size_t)(eq - a);
    if (n >= sizeof path) return fx_errf(err, FX_EINPUT, "--set %s: path too long", a);
    memcpy(path, a, n);
    path[n] = 0;
    return fx_scene_set(sc, path, eq + 1, "set", err);
}

fx_config fx_scene_render_config(const fx_scene *sc)
{
    fx_config c;
    c.defs = fx_scene_render_defs;
    for (c.n = 0; fx_scene_render_defs[c.n].key; c.n++) {}
    c.vals = (fx_value *)sc->render;
    return c;
}

/* ---- cross-checks ---- */

int fx_scene_thruster_shaper(const fx_scene_thruster *t, fx_shaper *sh, fx_err *err)
{
    int k = fx_shaper_kind(t->shaper), rc = FX_OK;
    double w = t->shaper_freq, z = t->shaper_zeta;
    fx_shaper_none(sh);
    if (k != FX_SHAPER_PROFILE && t->profile[0])
        return fx_errf(err, FX_EINPUT, "thrusters.%s.profile = %s: only used with shaper = profile (not %s)", t->name,
                       t->profile, t->shaper);
    if ((k == FX_SHAPER_ZV || k == FX_SHAPER_ZVD || k == FX_SHAPER_EI || (k == FX_SHAPER_RAMP && !(t->ramp_time > 0))) &&
        !(w > 0))
        return fx_errf(err, FX_EINPUT, "thrusters.%s.shaper_freq = %g: shaper = %s needs a design frequency > 0 (rad/s)",
                       t->name, w, t->shaper);
    switch (k) {
    case FX_SHAPER_NONE: return FX_OK;
    case FX_SHAPER_RAMP: /* as the tow's: without a ramp time, one period of the design frequency */
        rc = fx_shaper_ramp(sh, t->ramp_time > 0 ? t->ramp_time : 2 * M_PI / w, err);
        if (!rc && !(t->ramp_time > 0)) { sh->w = w; sh->zeta = z; }
        break;
    case FX_SHAPER_ZV: rc = fx_shaper_zv(sh, w, z, err); break;
    case FX_SHAPER_ZVD: rc = fx_shaper_zvd(sh, w, z, err); break;
    case FX_SHAPER_EI: rc = fx_shaper_ei(sh, w, z, t->shaper_vtol, err); break;
    default: {
        char key[96];
        snprintf(key, sizeof key, "thrusters.%s.profile", t->name);
        if (!t->profile[0]) return fx_errf(err, FX_EINPUT, "%s = \"\": shaper = profile needs points t,s", key);
        return fx_shaper_profile_parse(sh, key, t->profile, err);
    }
    }
    if (rc) return rc;
    if (sh->duration > t->t_off - t->t_on)
        return fx_errf(err, FX_EINPUT, "thrusters.%s.shaper = %s: its rise time %g s exceeds the burn (t_off - t_on = %g s)",
                       t->name, t->shaper, sh->duration, t->t_off - t->t_on);
    return FX_OK;
}

static int body_index(const fx_scene *sc, const char *name)
{
    for (int i = 0; i < sc->nbodies; i++)
        if (!strcmp(sc->bodies[i].name, name)) return i;
    return -1;
}

static int need_body(const fx_scene *sc, const char *sec, const char *el, const char *key, const char *name, fx_err *err)
{
    if (!*name) return fx_errf(err, FX_EINPUT, "%s.%s.%s = \"\": a body is required", sec, el, key);
    if (body_index(sc, name) < 0) return fx_errf(err, FX_EINPUT, "%s.%s.%s = \"%s\": no such body", sec, el, key, name);
    return FX_OK;
}

static int unit_vector(const char *sec, const char *el, const char *key, const double v[3], fx_err *err)
{
    if (fabs(fx_v3_norm(v) - 1.0) > 1e-9)
        return fx_errf(err, FX_EINPUT, "%s.%s.%s = %g,%g,%g: must be a unit vector", sec, el, key, v[0], v[1], v[2]);
    return FX_OK;
}

static int check_body(const fx_scene *sc, int i, fx_err *err)
{
    const fx_scene_body *b = &sc->bodies[i];
    if (*b->at) {
        int j = body_index(sc, b->at);
        if (j < 0 || j >= i)
            return fx_errf(err, FX_EINPUT, "bodies.%s.at = \"%s\": %s", b->name, b->at,
                           j < 0 ? "no such body" : "must be a body listed before this one");
    }
    int need = !strcmp(b->shape, "box") ? 3 : !strcmp(b->shape, "cylinder") || !strcmp(b->shape, "capsule") ? 2
             : !strcmp(b->shape, "sphere") ? 1 : 0;
    for (int k = 0; k < need; k++)
        if (!(b->dims[k] > 0))
            return fx_errf(err, FX_EINPUT, "bodies.%s.dims = %g,%g,%g: a %s needs %d positive dimension%s", b->name,
                           b->dims[0], b->dims[1], b->dims[2], b->shape, need, need > 1 ? "s" : "");
    if (!strcmp(b->shape, "frame")) need = 2;
    for (int k = 0; k < need; k++)
        if (!(b->dims[k] > 0))
            return fx_errf(err, FX_EINPUT, "bodies.%s.dims = %g,%g,%g: a %s needs %d positive dimensions", b->name,
                           b->dims[0], b->dims[1], b->dims[2], b->shape, need);
    if (b->collide && !need)
        return fx_errf(err, FX_EINPUT, "bodies.%s.collide = 1: needs a shape (box, sphere, cylinder or capsule)", b->name);
    /* a zero moment: the solid shape's inertia (as flexode-sweeper's debris.inertia) */
    if ((b->inertia[0] == 0 || b->inertia[1] == 0 || b->inertia[2] == 0) && !need)
        return fx_errf(err, FX_EINPUT, "bodies.%s.inertia = %g,%g,%g: a zero moment (the solid shape's inertia) needs a "
                       "shape box, sphere, cylinder, capsule or frame", b->name, b->inertia[0], b->inertia[1], b->inertia[2]);
    return FX_OK;
}

static int membrane_index(const fx_scene *sc, const char *name)
{
    for (int i = 0; i < sc->nmembranes; i++)
        if (!strcmp(sc->membranes[i].name, name)) return i;
    return -1;
}

static int check_membrane(const fx_scene *sc, const fx_scene_membrane *m, fx_err *err)
{
    int rc = need_body(sc, "membranes", m->name, "frame", m->frame, err);
    if (rc) return rc;
    if (strcmp(sc->bodies[body_index(sc, m->frame)].shape, "frame"))
        return fx_errf(err, FX_EINPUT, "membranes.%s.frame = \"%s\": must be a body with shape = \"frame\"", m->name, m->frame);
    if (!(m->et > m->tension))
        return fx_errf(err, FX_EINPUT, "membranes.%s.et = %g: must exceed tension = %g (N/m)", m->name, m->et, m->tension);
    return FX_OK;
}

static int check_compliant(const fx_scene *sc, const fx_scene_compliant *c, fx_err *err)
{
    if (membrane_index(sc, c->a) < 0)
        return fx_errf(err, FX_EINPUT, "compliant.%s.a = \"%s\": no such membrane (pairs are a membrane's nodes against a body)",
                       c->name, c->a);
    int rc = need_body(sc, "compliant", c->name, "b", c->b, err);
    if (rc) return rc;
    if (!strcmp(sc->membranes[membrane_index(sc, c->a)].frame, c->b))
        return fx_errf(err, FX_EINPUT, "compliant.%s.b = \"%s\": must differ from the frame membrane %s spans", c->name, c->b, c->a);
    if (!sc->bodies[body_index(sc, c->b)].collide)
        return fx_errf(err, FX_EINPUT, "compliant.%s.b = \"%s\": the body needs collide = 1 (its collision shape)", c->name, c->b);
    if (c->mu_s < c->mu_k)
        return fx_errf(err, FX_EINPUT, "compliant.%s.mu_s = %g: must be >= mu_k = %g", c->name, c->mu_s, c->mu_k);
    return FX_OK;
}

static int check_controller(const fx_scene *sc, const fx_scene_controller *c, fx_err *err)
{
    int rc;
    if ((rc = need_body(sc, "controllers", c->name, "stack", c->stack, err))) return rc;
    if ((rc = need_body(sc, "controllers", c->name, "debris", c->debris, err))) return rc;
    if (!strcmp(c->stack, c->debris))
        return fx_errf(err, FX_EINPUT, "controllers.%s.debris = \"%s\": must differ from stack", c->name, c->debris);
    if (membrane_index(sc, c->membrane) < 0)
        return fx_errf(err, FX_EINPUT, "controllers.%s.membrane = \"%s\": no such membrane", c->name, c->membrane);
    if (strcmp(c->burn_shaper, "ramp") && !(c->burn_shaper_freq > 0))
        return fx_errf(err, FX_EINPUT, "controllers.%s.burn_shaper_freq = %g: must be > 0 with burn_shaper = %s (rad/s)",
                       c->name, c->burn_shaper_freq, c->burn_shaper);
    return FX_OK;
}

/* Thruster modules are built by a controller's builder (the sweeper's); the
 * generic builder (app/scene_build.c) builds frames, membranes and compliant
 * pairs, in an inertial frame only (the LVLH relative gravity on the nodes
 * is the sweeper's). */
static int check_needs_controller(const fx_scene *sc, fx_err *err)
{
    if (sc->ncontrollers > 0) {
        if (sc->ncontrollers > 1)
            return fx_errf(err, FX_EINPUT, "controllers.%s: a scene has at most one controller", sc->controllers[1].name);
        if (sc->npanels)
            return fx_errf(err, FX_EINPUT, "appendages.%s: the sweeper controller's scene has no appendages", sc->panels[0].name);
        if (sc->ntethers)
            return fx_errf(err, FX_EINPUT, "tethers.%s: the sweeper controller's scene has no tethers", sc->tethers[0].name);
        if (sc->outputs.ncolumns || sc->outputs.nresults)
            return fx_errf(err, FX_EINPUT, "outputs.%s: the sweeper controller writes flexode-sweeper's columns and results "
                           "(leave it empty)", sc->outputs.ncolumns ? "columns" : "results");
        return FX_OK;
    }
    const char *why = "needs a controller that builds it (controllers.NAME.type = \"sweeper\")";
    if (sc->nmembranes && strcmp(sc->frame.kind, "inertial"))
        return fx_errf(err, FX_EINPUT, "membranes.%s: in frame.kind = %s %s", sc->membranes[0].name, sc->frame.kind, why);
    for (int i = 0; i < sc->nthrusters; i++) {
        const fx_scene_thruster *t = &sc->thrusters[i];
        if (t->fuel > 0 || t->dry_mass > 0 || t->size > 0 || isfinite(t->isp) || isfinite(t->thrust_max))
            return fx_errf(err, FX_EINPUT, "thrusters.%s: a module (fuel, dry_mass, size, isp, thrust_max) %s", t->name, why);
    }
    return FX_OK;
}

static int check_panel(const fx_scene *sc, const fx_scene_panel *p, fx_err *err)
{
    int rc;
    if ((rc = need_body(sc, "appendages", p->name, "host", p->host, err))) return rc;
    if ((rc = unit_vector("appendages", p->name, "span", p->span, err))) return rc;
    if ((rc = unit_vector("appendages", p->name, "bend", p->bend, err))) return rc;
    if (fabs(fx_v3_dot(p->span, p->bend)) > 1e-9)
        return fx_errf(err, FX_EINPUT, "appendages.%s.bend = %g,%g,%g: must be normal to span", p->name, p->bend[0],
                       p->bend[1], p->bend[2]);
    return FX_OK;
}

static int check_tether(const fx_scene *sc, const fx_scene_tether *t, fx_err *err)
{
    int rc;
    if ((rc = need_body(sc, "tethers", t->name, "a", t->a, err))) return rc;
    if ((rc = need_body(sc, "tethers", t->name, "b", t->b, err))) return rc;
    if (!strcmp(t->a, t->b))
        return fx_errf(err, FX_EINPUT, "tethers.%s.b = \"%s\": must differ from a", t->name, t->b);
    return FX_OK;
}

static int check_thruster(const fx_scene *sc, const fx_scene_thruster *t, fx_err *err)
{
    int rc = need_body(sc, "thrusters", t->name, "body", t->body, err);
    if (rc) return rc;
    if (!(t->t_off > t->t_on))
        return fx_errf(err, FX_EINPUT, "thrusters.%s.t_off = %g: must be after t_on = %g", t->name, t->t_off, t->t_on);
    fx_shaper sh;
    return fx_scene_thruster_shaper(t, &sh, err);
}

int fx_scene_validate(const fx_scene *sc, fx_err *err)
{
    int rc;
    if (sc->nbodies == 0) return fx_errf(err, FX_EINPUT, "bodies: the scene has no body");
    for (int i = 0; i < sc->nbodies; i++)
        if ((rc = check_body(sc, i, err))) return rc;
    for (int i = 0; i < sc->npanels; i++)
        if ((rc = check_panel(sc, &sc->panels[i], err))) return rc;
    for (int i = 0; i < sc->ntethers; i++)
        if ((rc = check_tether(sc, &sc->tethers[i], err))) return rc;
    for (int i = 0; i < sc->nthrusters; i++)
        if ((rc = check_thruster(sc, &sc->thrusters[i], err))) return rc;
    for (int i = 0; i < sc->nmembranes; i++)
        if ((rc = check_membrane(sc, &sc->membranes[i], err))) return rc;
    for (int i = 0; i < sc->ncompliant; i++)
        if ((rc = check_compliant(sc, &sc->compliant[i], err))) return rc;
    for (int i = 0; i < sc->ncontrollers; i++)
        if ((rc = check_controller(sc, &sc->controllers[i], err))) return rc;
    if ((rc = check_needs_controller(sc, err))) return rc;
    if (sc->contact.mu_s < sc->contact.mu_k)
        return fx_errf(err, FX_EINPUT, "contact.mu_s = %g: must be >= contact.mu_k = %g", sc->contact.mu_s, sc->contact.mu_k);
    if (!(sc->outputs.mean_t1 >= sc->outputs.mean_t0))
        return fx_errf(err, FX_EINPUT, "outputs.mean_t1 = %g: must be >= outputs.mean_t0 = %g", sc->outputs.mean_t1,
                       sc->outputs.mean_t0);
    return FX_OK;
}
