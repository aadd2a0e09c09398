/* scenarios/sweeper/sweeper_model.c — the sweeper's keys and world.
 *
 * Geometry (the stack's geometric frame = LVLH at t = 0): the membrane spans
 * the frame in the x-z plane at y = 0, its normal +y; modules sit at the
 * frame's corners behind it (+y). The debris starts on the -y side and
 * closes at debris.speed along +y; the burn pushes it towards -y, against
 * the orbital velocity. */
#include "sweeper.h"

#include <stdlib.h>
#include <string.h>

#include "render.h"

/* docs/model.md §5 gives frame side 10 m, modules 250 kg, membrane 0.2 kg/m^2 at
 * 100 N/m, a 1000 kg debris at 0.1 m/s; every other number is our choice,
 * documented in docs/sweeper.md. */
const fx_param_def fx_sw_keys[] = {
    {"model", FX_T_STRING, "3d", 0, 0, 0, "3d|2d", "", "3d: four modules and a membrane; 2d: two modules and a string (seed's reduction)"},
    {"orbit.altitude", FX_T_DOUBLE, "800e3", FX_P_POS, 0, 0, NULL, "m", "reference circular orbit altitude"},
    {"orbit.gravity", FX_T_STRING, "hcw", 0, 0, 0, "hcw|nonlinear|none", "", "relative gravity in the LVLH frame"},
    {"orbit.perigee_target", FX_T_DOUBLE, "200e3", FX_P_POS, 0, 0, NULL, "m", "debris perigee altitude to reach (sets burn.dv when 0)"},
    {"frame.side", FX_T_DOUBLE, "10", FX_P_POS, 0, 0, NULL, "m", "square frame side (membrane span)"},
    {"frame.mass", FX_T_DOUBLE, "100", FX_P_POS, 0, 0, NULL, "kg", "frame mass (four bars; 2d: two posts of a quarter each)"},
    {"frame.bar", FX_T_DOUBLE, "0.2", FX_P_POS, 0, 0, NULL, "m", "bar cross-section side"},
    {"module.dry_mass", FX_T_DOUBLE, "200", FX_P_POS, 0, 0, NULL, "kg", "module mass without fuel"},
    {"module.fuel", FX_T_DOUBLE, "50", FX_P_NONNEG, 0, 0, NULL, "kg", "fuel per module"},
    {"module.thrust_max", FX_T_DOUBLE, "400", FX_P_POS, 0, 0, NULL, "N", "thrust vector magnitude limit per module"},
    {"module.isp", FX_T_DOUBLE, "300", FX_P_POS | FX_P_INF, 0, 0, NULL, "s", "specific impulse (inf: no fuel use)"},
    {"module.size", FX_T_DOUBLE, "1.0", FX_P_POS, 0, 0, NULL, "m", "module cube side"},
    {"membrane.nodes", FX_T_INT, "21", 0, 3, 401, NULL, "", "nodes per side including the frame edge (2d: along the string)"},
    {"membrane.density", FX_T_DOUBLE, "0.2", FX_P_POS, 0, 0, NULL, "kg/m^2", "areal density"},
    {"membrane.tension", FX_T_DOUBLE, "100", FX_P_POS, 0, 0, NULL, "N/m", "isotropic pretension"},
    {"membrane.et", FX_T_DOUBLE, "5e4", FX_P_POS, 0, 0, NULL, "N/m", "in-plane stiffness E t (1 GPa x 50 um)"},
    {"membrane.zeta", FX_T_DOUBLE, "0.1", FX_P_NONNEG, 0, 0, NULL, "", "damping ratio of the first transverse mode"},
    {"membrane.node_radius", FX_T_DOUBLE, "0.05", FX_P_POS, 0, 0, NULL, "m", "contact sphere radius of a node"},
    {"membrane.substeps", FX_T_INT, "0", 0, 0, 1000, NULL, "", "sub-steps per step (0: from the stiffest frequency)"},
    {"membrane.max_deflection", FX_T_DOUBLE, "2.0", FX_P_POS, 0, 0, NULL, "m", "deflection bound (failure beyond)"},
    {"contact.damping", FX_T_STRING, "exact", 0, 0, 0, "exact|flores|hunt-crossley|lankarani-nikravesh", "", "chi from e"},
    {"contact.e", FX_T_DOUBLE, "0.5", FX_P_POS, 0, 1, NULL, "", "restitution coefficient node-debris"},
    {"contact.e_node", FX_T_DOUBLE, "5e6", FX_P_POS, 0, 0, NULL, "Pa", "Young's modulus of a node's elastomer pad"},
    {"contact.nu_node", FX_T_DOUBLE, "0.45", FX_P_NONNEG, 0, 0.5, NULL, "", "Poisson ratio of the pad"},
    {"contact.e_debris", FX_T_DOUBLE, "70e9", FX_P_POS, 0, 0, NULL, "Pa", "Young's modulus of the debris skin (aluminium)"},
    {"contact.nu_debris", FX_T_DOUBLE, "0.33", FX_P_NONNEG, 0, 0.5, NULL, "", "Poisson ratio of the debris skin"},
    {"contact.mu_s", FX_T_DOUBLE, "0.4", FX_P_NONNEG, 0, 0, NULL, "", "static friction (node and rigid contacts)"},
    {"contact.mu_k", FX_T_DOUBLE, "0.3", FX_P_NONNEG, 0, 0, NULL, "", "kinetic friction"},
    {"contact.v_stick", FX_T_DOUBLE, "1e-3", FX_P_POS, 0, 0, NULL, "m/s", "stick below this tangential speed"},
    {"contact.v_min", FX_T_DOUBLE, "1e-3", FX_P_POS, 0, 0, NULL, "m/s", "floor on the onset speed in chi = c/v0"},
    {"contact.max_depth", FX_T_DOUBLE, "0.01", FX_P_POS, 0, 0, NULL, "m", "stated bound on node penetration (sizes the sub-steps)"},
    {"rigid.k", FX_T_DOUBLE, "1e6", FX_P_POS, 0, 0, NULL, "N/m", "debris-frame/module contact stiffness (ODE soft ERP/CFM)"},
    {"rigid.c", FX_T_DOUBLE, "2e4", FX_P_NONNEG, 0, 0, NULL, "N s/m", "debris-frame/module contact damping"},
    {"debris.mass", FX_T_DOUBLE, "1000", FX_P_POS, 0, 0, NULL, "kg", "debris mass"},
    {"debris.shape", FX_T_STRING, "cylinder", 0, 0, 0, "cylinder|box", "", "upper-stage cylinder (axis along y) or box"},
    {"debris.dims", FX_T_VEC3, "0.6,1.8,0", FX_P_NONNEG, 0, 0, NULL, "m", "cylinder: radius, length, -; box: sides x, y, z"},
    {"debris.inertia", FX_T_VEC3, "0,0,0", FX_P_NONNEG, 0, 0, NULL, "kg m^2", "principal inertia, body axes (0,0,0: solid shape)"},
    {"debris.offset", FX_T_VEC3, "0.3,0,0.2", 0, 0, 0, NULL, "m", "lateral offset from the membrane centre (x, -, z)"},
    {"debris.gap", FX_T_DOUBLE, "0.5", FX_P_POS, 0, 0, NULL, "m", "initial gap between debris and membrane"},
    {"debris.speed", FX_T_DOUBLE, "0.1", FX_P_POS, 0, 0, NULL, "m/s", "closing speed towards the membrane"},
    {"debris.spin", FX_T_VEC3, "0,0.02,0", 0, 0, 0, NULL, "rad/s", "initial angular velocity, world axes"},
    {"control.kd_n", FX_T_DOUBLE, "1.0", FX_P_NONNEG, 0, 0, NULL, "1/s", "normal relative-velocity gain"},
    {"control.kp_l", FX_T_DOUBLE, "0.09", FX_P_NONNEG, 0, 0, NULL, "1/s^2", "lateral centring stiffness gain"},
    {"control.kd_l", FX_T_DOUBLE, "0.42", FX_P_NONNEG, 0, 0, NULL, "1/s", "lateral centring damping gain"},
    {"control.kp_l_burn", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "1/s^2", "lateral stiffness gain in the burn (0: damping only)"},
    {"control.att_omega", FX_T_DOUBLE, "0.5", FX_P_POS, 0, 0, NULL, "rad/s", "attitude loop bandwidth"},
    {"control.att_zeta", FX_T_DOUBLE, "1.0", FX_P_POS, 0, 0, NULL, "", "attitude loop damping ratio"},
    {"capture.push", FX_T_DOUBLE, "0.02", FX_P_NONNEG, 0, 0, NULL, "m/s^2", "stack acceleration holding the debris during capture"},
    {"capture.settle", FX_T_DOUBLE, "5", FX_P_NONNEG, 0, 0, NULL, "s", "calm this long = captured"},
    {"capture.v_tol", FX_T_DOUBLE, "0.01", FX_P_POS, 0, 0, NULL, "m/s", "calm: relative speed below"},
    {"capture.r_tol", FX_T_DOUBLE, "0.1", FX_P_POS, 0, 0, NULL, "m", "calm: lateral offset below"},
    {"capture.lost", FX_T_DOUBLE, "2", FX_P_POS, 0, 0, NULL, "s", "contact lost this long after contact = slipped off"},
    {"capture.timeout", FX_T_DOUBLE, "120", FX_P_POS, 0, 0, NULL, "s", "capture phase timeout"},
    {"approach.timeout", FX_T_DOUBLE, "60", FX_P_POS, 0, 0, NULL, "s", "approach phase timeout"},
    {"burn.dv", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "m/s", "de-orbit dv (0: from orbit.perigee_target, docs/model.md §5)"},
    {"burn.accel", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "m/s^2", "stack acceleration in the burn (0: burn.thrust_fraction of full thrust)"},
    {"burn.thrust_fraction", FX_T_DOUBLE, "0.8", FX_P_POS, 0, 1, NULL, "", "share of the total thrust the burn may use"},
    {"burn.ramp", FX_T_DOUBLE, "10", FX_P_NONNEG, 0, 0, NULL, "s", "burn ramp-up time"},
    {"burn.shaper", FX_T_STRING, "ramp", 0, 0, 0, "ramp|zv|zvd|ei", "", "burn start: the cosine ramp alone, or convolved with an input shaper (docs/shaping.md)"},
    {"burn.shaper_freq", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "rad/s", "zv/zvd/ei: the design frequency (> 0 with them)"},
    {"burn.shaper_zeta", FX_T_DOUBLE, "0", 0, 0, 0.99, NULL, "", "zv/zvd/ei: the design damping ratio"},
    {"burn.timeout", FX_T_DOUBLE, "900", FX_P_POS, 0, 0, NULL, "s", "burn phase timeout"},
    {"departure.clearance", FX_T_DOUBLE, "2", FX_P_POS, 0, 0, NULL, "m", "gap at which the departure is done"},
    {"departure.timeout", FX_T_DOUBLE, "60", FX_P_POS, 0, 0, NULL, "s", "departure phase timeout"},
    {"run.duration", FX_T_DOUBLE, "1500", FX_P_POS, 0, 0, NULL, "s", "simulated time limit (the run ends when departure is done)"},
    {"run.dt", FX_T_DOUBLE, "0.001", FX_P_POS, 0, 0.05, NULL, "s", "fixed step (the membrane sub-steps inside it)"},
    {"run.sample_dt", FX_T_DOUBLE, "0.1", FX_P_POS, 0, 0, NULL, "s", "timeseries.csv sample interval"},
    /* oblique side view (auto camera direction): the membrane edge-on enough that its bulge and the debris in it show */
    FX_RENDER_KEYS_VIEW("-40,-10,12", "0,0,0"),
    {0},
};

const char *fx_sw_phase_name(int ph)
{
    static const char *const names[] = {"approach", "capture", "burn", "departure", "done", "failed"};
    return ph >= 0 && ph <= FX_PH_FAILED ? names[ph] : "?";
}

/* ---- mass properties of the stack ---- */

double fx_sw_stack_mass(const fx_sweeper *s)
{
    double M = 0;
    for (int i = 0; i < s->nparts; i++) M += s->parts[i].m;
    return M;
}

void fx_sw_update_mass(fx_sweeper *s)
{
    double M = 0, c[3] = {0, 0, 0}, I[9] = {0};
    for (int i = 0; i < s->nmod; i++) s->parts[s->nbars + i].m = s->dry + s->fuel[i];
    for (int i = 0; i < s->nparts; i++) {
        M += s->parts[i].m;
        fx_v3_axpy(c, s->parts[i].m, s->parts[i].c_g);
    }
    fx_v3_scale(c, c, 1.0 / M);
    for (int i = 0; i < s->nparts; i++) {
        double d[3];
        fx_v3_sub(d, s->parts[i].c_g, c);
        fx_inertia_add_box(I, s->parts[i].m, s->parts[i].dims, d);
    }
    fx_body_set_mass(s->stack, M, I, c);
    for (int i = 0; i < s->nparts; i++)
        dGeomSetOffsetPosition(s->geoms[i], s->parts[i].c_g[0] - c[0], s->parts[i].c_g[1] - c[1], s->parts[i].c_g[2] - c[2]);
}

static void add_part(fx_sweeper *s, double m, double x, double y, double z, double a, double b, double c)
{
    fx_sw_part *p = &s->parts[s->nparts++];
    p->m = m;
    fx_v3_set(p->c_g, x, y, z);
    fx_v3_set(p->dims, a, b, c);
}

/* Frame bars (carrying the membrane's boundary strip; flex/membrane.h) and modules. */
static void layout_parts(fx_sweeper *s, double m_boundary)
{
    const fx_config *cfg = s->cfg;
    double L = fx_cfg_d(cfg, "frame.side"), bar = fx_cfg_d(cfg, "frame.bar"), ms = fx_cfg_d(cfg, "module.size");
    double mf = fx_cfg_d(cfg, "frame.mass"), ym = 0.5 * (ms + bar);
    double m[FX_FRAME_MAX_BARS], c[FX_FRAME_MAX_BARS][3], dm[FX_FRAME_MAX_BARS][3];
    int nb = fx_membrane_frame_bars(s->dim != 3, L, bar, mf, m_boundary, m, c, dm);
    s->nparts = 0;
    for (int i = 0; i < nb; i++) add_part(s, m[i], c[i][0], c[i][1], c[i][2], dm[i][0], dm[i][1], dm[i][2]);
    s->nbars = s->nparts;
    for (int i = 0; i < s->nmod; i++) {
        double sx = (i & 1) ? 0.5 * L : -0.5 * L, sz = s->dim == 3 ? ((i & 2) ? 0.5 * L : -0.5 * L) : 0.0;
        add_part(s, s->dry + s->fuel[i], sx, ym, sz, ms, ms, ms);
    }
}

static int add_stack(fx_sweeper *s, fx_err *err)
{
    fx_body_def d = fx_body_def_default();
    d.name = "sweeper";
    d.mass = 1; /* replaced by fx_sw_update_mass */
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 1;
    if (!(s->stack = fx_world_add_body(s->w, &d, err))) return FX_EINPUT;
    for (int i = 0; i < s->nparts; i++) {
        const double *dm = s->parts[i].dims;
        s->geoms[i] = dCreateBox(s->w->space, dm[0], dm[1], dm[2]);
        dGeomSetBody(s->geoms[i], s->stack->id);
        dGeomSetData(s->geoms[i], s->stack);
    }
    return FX_OK;
}

/* ---- membrane, debris, contact, modules ---- */

static int add_membrane(fx_sweeper *s, fx_err *err)
{
    const fx_config *cfg = s->cfg;
    double L = fx_cfg_d(cfg, "frame.side");
    fx_membrane_params p = {
        .nx = fx_cfg_i(cfg, "membrane.nodes"),
        .ny = s->dim == 3 ? fx_cfg_i(cfg, "membrane.nodes") : 1,
        .sigma = fx_cfg_d(cfg, "membrane.density"),
        .tension = fx_cfg_d(cfg, "membrane.tension"),
        .et = fx_cfg_d(cfg, "membrane.et"),
        .zeta = fx_cfg_d(cfg, "membrane.zeta"),
        .node_radius = fx_cfg_d(cfg, "membrane.node_radius"),
        .depth_design = fx_cfg_d(cfg, "contact.max_depth"),
        .substeps = fx_cfg_i(cfg, "membrane.substeps"),
    };
    fx_membrane_frame_layout(&p, s->dim != 3, L);
    if (!(s->membrane = fx_membrane_create(&p, s->stack, err))) return FX_EINPUT;
    fx_membrane_set_accel(s->membrane, fx_orbit_accel_nodes, &s->orbit);
    return FX_OK;
}

/* Solid-shape inertia unless given; cylinder axis along its body z. */
static void debris_inertia(const fx_sweeper *s, double J[3])
{
    fx_cfg_v3(s->cfg, "debris.inertia", J);
    if (J[0] > 0 && J[1] > 0 && J[2] > 0) return;
    double m = s->debris_mass, *d = (double *)s->debris_dims;
    if (s->debris_shape == FX_SHAPE_CYLINDER) {
        J[0] = J[1] = m * (3 * d[0] * d[0] + d[1] * d[1]) / 12;
        J[2] = 0.5 * m * d[0] * d[0];
    } else {
        J[0] = m * (d[1] * d[1] + d[2] * d[2]) / 12;
        J[1] = m * (d[0] * d[0] + d[2] * d[2]) / 12;
        J[2] = m * (d[0] * d[0] + d[1] * d[1]) / 12;
    }
}

static int check_debris(fx_sweeper *s, fx_err *err)
{
    double *d = s->debris_dims, L = fx_cfg_d(s->cfg, "frame.side");
    s->debris_shape = strcmp(fx_cfg_s(s->cfg, "debris.shape"), "box") ? FX_SHAPE_CYLINDER : FX_SHAPE_BOX;
    fx_cfg_v3(s->cfg, "debris.dims", d);
    int need = s->debris_shape == FX_SHAPE_BOX ? 3 : 2;
    for (int k = 0; k < need; k++)
        if (!(d[k] > 0)) return fx_errf(err, FX_EINPUT, "debris.dims = %g,%g,%g: component %d must be > 0 (m) for a %s", d[0], d[1], d[2], k + 1, fx_cfg_s(s->cfg, "debris.shape"));
    double width = s->debris_shape == FX_SHAPE_BOX ? fmax(d[0], d[2]) : 2 * d[0];
    if (width >= 0.8 * L)
        return fx_errf(err, FX_EINPUT, "debris.dims = %g,%g,%g: the debris must be narrower than 0.8 frame.side = %g m", d[0], d[1], d[2], 0.8 * L);
    return FX_OK;
}

static int add_debris(fx_sweeper *s, fx_err *err)
{
    const fx_config *cfg = s->cfg;
    double J[3], off[3], half;
    s->debris_mass = fx_cfg_d(cfg, "debris.mass");
    debris_inertia(s, J);
    fx_cfg_v3(cfg, "debris.offset", off);
    fx_body_def d = fx_body_def_default();
    d.name = "debris";
    d.mass = s->debris_mass;
    d.inertia[0] = J[0]; d.inertia[4] = J[1]; d.inertia[8] = J[2];
    d.shape = s->debris_shape;
    d.collide = 1;
    if (s->debris_shape == FX_SHAPE_CYLINDER) {
        fx_v3_set(d.dims, s->debris_dims[0], s->debris_dims[1], 0);
        /* body z (the cylinder's axis) along world y: -90 degrees about x */
        d.quat[0] = sqrt(0.5); d.quat[1] = -sqrt(0.5);
        half = 0.5 * s->debris_dims[1];
    } else {
        fx_v3_copy(d.dims, s->debris_dims);
        half = 0.5 * s->debris_dims[1];
    }
    double r = fx_cfg_d(cfg, "membrane.node_radius");
    fx_v3_set(d.pos_w, off[0], -(half + r + fx_cfg_d(cfg, "debris.gap")), s->dim == 3 ? off[2] : 0.0);
    fx_v3_set(d.vel_w, 0, fx_cfg_d(cfg, "debris.speed"), 0);
    double spin[3];
    fx_cfg_v3(cfg, "debris.spin", spin);
    if (s->dim == 2) spin[0] = spin[1] = 0; /* in-plane rotation only */
    if (!(s->debris = fx_world_add_body(s->w, &d, err))) return FX_EINPUT;
    dBodySetAngularVel(s->debris->id, spin[0], spin[1], spin[2]);
    return FX_OK;
}

static int add_contact(fx_sweeper *s, fx_err *err)
{
    const fx_config *cfg = s->cfg;
    int damping = fx_damping_model(fx_cfg_s(cfg, "contact.damping"));
    fx_contact_params p = {
        /* docs/model.md §4: node sphere (pad) on the debris's flat skin, R2 = inf */
        .k = fx_hertz_k(fx_cfg_d(cfg, "contact.e_node"), fx_cfg_d(cfg, "contact.nu_node"), fx_cfg_d(cfg, "contact.e_debris"),
                        fx_cfg_d(cfg, "contact.nu_debris"), fx_cfg_d(cfg, "membrane.node_radius"), INFINITY),
        .e = fx_cfg_d(cfg, "contact.e"),
        .damping = damping,
        .v_min = fx_cfg_d(cfg, "contact.v_min"),
        .mu_s = fx_cfg_d(cfg, "contact.mu_s"),
        .mu_k = fx_cfg_d(cfg, "contact.mu_k"),
        .v_stick = fx_cfg_d(cfg, "contact.v_stick"),
    };
    int rc = fx_contact_model_init(&s->cm, &p, err);
    if (rc) return rc;
    s->rigid = (fx_rigid_contact){
        .mu_s = p.mu_s, .mu_k = p.mu_k, .v_stick = p.v_stick,
        .k = fx_cfg_d(cfg, "rigid.k"), .c = fx_cfg_d(cfg, "rigid.c"), .max_contacts = 8,
    };
    return fx_membrane_add_contact(s->membrane, s->debris, &s->cm, err);
}

static void near_cb(fx_world *w, void *data, dGeomID a, dGeomID b)
{
    fx_sweeper *s = data;
    /* only the debris against the stack's bars and modules */
    if (a != s->debris->geom && b != s->debris->geom) return;
    fx_rigid_contact_collide(w, &s->rigid, a, b);
}

static int add_modules(fx_sweeper *s, fx_err *err)
{
    for (int i = 0; i < s->nmod; i++) {
        fx_thruster t = {.body = s->stack, .frame = FX_FRAME_WORLD, .t_on = 0, .t_off = INFINITY};
        snprintf(t.name, sizeof t.name, "module%d", i + 1);
        fx_v3_copy(t.point_g, s->parts[s->nbars + i].c_g);
        if (!(s->thr[i] = fx_world_add_thruster(s->w, &t))) return fx_errf(err, FX_ENOMEM, "out of memory");
    }
    return FX_OK;
}

static void ctrl_params(fx_sweeper *s)
{
    const fx_config *cfg = s->cfg;
    fx_sw_ctrl_params *p = &s->cp;
    double L = fx_cfg_d(cfg, "frame.side");
    p->kd_n = fx_cfg_d(cfg, "control.kd_n");
    p->kp_l = fx_cfg_d(cfg, "control.kp_l");
    p->kd_l = fx_cfg_d(cfg, "control.kd_l");
    p->kp_l_burn = fx_cfg_d(cfg, "control.kp_l_burn");
    p->att_w = fx_cfg_d(cfg, "control.att_omega");
    p->att_z = fx_cfg_d(cfg, "control.att_zeta");
    p->a_hold = fx_cfg_d(cfg, "capture.push");
    double M = fx_sw_stack_mass(s) + s->debris_mass;
    p->a_burn = fx_cfg_d(cfg, "burn.accel");
    if (p->a_burn == 0) p->a_burn = fx_cfg_d(cfg, "burn.thrust_fraction") * s->nmod * s->fmax / M;
    p->ramp = fx_cfg_d(cfg, "burn.ramp");
    /* check_keys has made sure the design is valid */
    fx_err e;
    double w = fx_cfg_d(cfg, "burn.shaper_freq"), z = fx_cfg_d(cfg, "burn.shaper_zeta");
    fx_shaper_none(&p->burn_shaper);
    switch (fx_shaper_kind(fx_cfg_s(cfg, "burn.shaper"))) {
    case FX_SHAPER_ZV: fx_shaper_zv(&p->burn_shaper, w, z, &e); break;
    case FX_SHAPER_ZVD: fx_shaper_zvd(&p->burn_shaper, w, z, &e); break;
    case FX_SHAPER_EI: fx_shaper_ei(&p->burn_shaper, w, z, 0.05, &e); break;
    default: break;
    }
    p->dv_target = fx_cfg_d(cfg, "burn.dv");
    if (p->dv_target == 0)
        p->dv_target = fx_deorbit_dv(s->orbit.mu, s->orbit.r0, FX_R_EARTH + fx_cfg_d(cfg, "orbit.perigee_target"));
    p->settle_t = fx_cfg_d(cfg, "capture.settle");
    p->v_tol = fx_cfg_d(cfg, "capture.v_tol");
    p->r_tol = fx_cfg_d(cfg, "capture.r_tol");
    p->lost_t = fx_cfg_d(cfg, "capture.lost");
    double half_w = s->debris_shape == FX_SHAPE_CYLINDER ? s->debris_dims[0] : 0.5 * fmax(s->debris_dims[0], s->debris_dims[2]);
    p->slip_r = 0.5 * L - half_w;
    p->max_defl = fx_cfg_d(cfg, "membrane.max_deflection");
    p->clearance = fx_cfg_d(cfg, "departure.clearance");
    p->t_approach = fx_cfg_d(cfg, "approach.timeout");
    p->t_capture = fx_cfg_d(cfg, "capture.timeout");
    p->t_burn = fx_cfg_d(cfg, "burn.timeout");
    p->t_depart = fx_cfg_d(cfg, "departure.timeout");
}

static int check_keys(const fx_config *cfg, fx_err *err)
{
    if (fx_cfg_d(cfg, "contact.mu_s") < fx_cfg_d(cfg, "contact.mu_k"))
        return fx_errf(err, FX_EINPUT, "contact.mu_s = %g: must be >= contact.mu_k = %g", fx_cfg_d(cfg, "contact.mu_s"),
                       fx_cfg_d(cfg, "contact.mu_k"));
    if (fx_cfg_d(cfg, "orbit.perigee_target") >= fx_cfg_d(cfg, "orbit.altitude"))
        return fx_errf(err, FX_EINPUT, "orbit.perigee_target = %g: must be below orbit.altitude = %g (m)",
                       fx_cfg_d(cfg, "orbit.perigee_target"), fx_cfg_d(cfg, "orbit.altitude"));
    if (fx_cfg_d(cfg, "membrane.et") <= fx_cfg_d(cfg, "membrane.tension"))
        return fx_errf(err, FX_EINPUT, "membrane.et = %g: must exceed membrane.tension = %g (N/m)", fx_cfg_d(cfg, "membrane.et"),
                       fx_cfg_d(cfg, "membrane.tension"));
    const char *k = fx_cfg_s(cfg, "burn.shaper");
    if (strcmp(k, "ramp") && !(fx_cfg_d(cfg, "burn.shaper_freq") > 0))
        return fx_errf(err, FX_EINPUT, "burn.shaper_freq = %g: must be > 0 with burn.shaper = %s (rad/s)",
                       fx_cfg_d(cfg, "burn.shaper_freq"), k);
    return FX_OK;
}

static int add_plane_joints(fx_sweeper *s)
{
    if (s->dim != 2) return FX_OK;
    /* the seed's 2-d model moves in the orbital plane (z = 0) */
    dJointAttach(dJointCreatePlane2D(s->w->ode, 0), s->stack->id, 0);
    dJointAttach(dJointCreatePlane2D(s->w->ode, 0), s->debris->id, 0);
    return FX_OK;
}

int fx_sw_check_config(const fx_config *cfg, fx_err *err)
{
    static fx_sweeper s; /* check_debris fills the debris fields only */
    memset(&s, 0, sizeof s);
    s.cfg = cfg;
    int rc = check_keys(cfg, err);
    return rc ? rc : check_debris(&s, err);
}

int fx_sw_build(fx_sweeper *s, const fx_config *cfg, fx_err *err)
{
    memset(s, 0, sizeof *s);
    s->cfg = cfg;
    int rc;
    if ((rc = check_keys(cfg, err))) return rc;
    s->dim = strcmp(fx_cfg_s(cfg, "model"), "2d") ? 3 : 2;
    s->nmod = s->dim == 3 ? 4 : 2;
    fx_orbit_init(&s->orbit, fx_cfg_d(cfg, "orbit.altitude"), fx_orbit_model(fx_cfg_s(cfg, "orbit.gravity")));
    s->dry = fx_cfg_d(cfg, "module.dry_mass");
    s->isp = fx_cfg_d(cfg, "module.isp");
    s->fmax = fx_cfg_d(cfg, "module.thrust_max");
    for (int i = 0; i < s->nmod; i++) s->fuel[i] = s->fuel0[i] = fx_cfg_d(cfg, "module.fuel");
    if ((rc = check_debris(s, err))) return rc;
    if (!(s->w = fx_world_create(fx_cfg_d(cfg, "run.dt")))) return fx_errf(err, FX_ENOMEM, "out of memory");
    layout_parts(s, 0);
    if ((rc = add_stack(s, err))) return rc;
    fx_sw_update_mass(s);
    if ((rc = add_membrane(s, err))) return rc;
    layout_parts(s, fx_membrane_boundary_mass(s->membrane));
    fx_sw_update_mass(s);
    if ((rc = add_debris(s, err)) || (rc = add_contact(s, err)) || (rc = add_modules(s, err))) return rc;
    if (!(s->gravity = fx_orbit_elem_create(&s->orbit, err))) return FX_ENOMEM;
    if ((rc = fx_world_add_elem(s->w, s->gravity, err)) || (rc = fx_world_add_elem(s->w, s->membrane, err))) return rc;
    add_plane_joints(s);
    s->w->collide = near_cb;
    s->w->collide_data = s;
    s->w->control = fx_sw_control;
    s->w->control_data = s;
    ctrl_params(s);
    s->c.phase = FX_PH_APPROACH;
    s->c.t_settle = s->c.t_nocontact = -1;
    s->c.t_contact0 = s->c.t_contact1 = NAN;
    s->c.v_sep = NAN;
    snprintf(s->c.verdict, sizeof s->c.verdict, "running");
    s->perigee0 = fx_sw_perigee(s);
    return FX_OK;
}

void fx_sw_free(fx_sweeper *s)
{
    fx_world_destroy(s->w);
    s->w = NULL;
}

void fx_sw_relative(const fx_sweeper *s, double r_b[3], double v_b[3])
{
    double c[3], vc[3], R[9], d[3], dv[3];
    fx_membrane_centre_w(s->membrane, c);
    double og[3] = {0, 0, 0};
    fx_body_point_vel_w(s->stack, og, vc);
    const dReal *x = dBodyGetPosition(s->debris->id), *v = dBodyGetLinearVel(s->debris->id);
    fx_v3_set(d, x[0] - c[0], x[1] - c[1], x[2] - c[2]);
    fx_v3_set(dv, v[0] - vc[0], v[1] - vc[1], v[2] - vc[2]);
    fx_body_rot(s->stack, R);
    fx_m3_tmul(r_b, R, d);
    fx_m3_tmul(v_b, R, dv);
}

double fx_sw_debris_tilt(const fx_sweeper *s)
{
    double R[9], n[3];
    fx_body_rot(s->debris, R);
    fx_membrane_normal_w(s->membrane, n);
    int col = s->debris_shape == FX_SHAPE_CYLINDER ? 2 : 1;
    double c = fabs(R[col] * n[0] + R[3 + col] * n[1] + R[6 + col] * n[2]);
    return acos(c > 1 ? 1 : c);
}

double fx_sw_perigee(const fx_sweeper *s)
{
    const dReal *x = dBodyGetPosition(s->debris->id), *v = dBodyGetLinearVel(s->debris->id);
    double xp[3] = {x[0], x[1], x[2]}, vp[3] = {v[0], v[1], v[2]};
    return fx_orbit_perigee_alt(&s->orbit, s->w->t, xp, vp);
}

void fx_sw_momentum(const fx_sweeper *s, double p[3])
{
    fx_world_momentum(s->w, p);
    fx_v3_add(p, p, s->p_prop);
}
