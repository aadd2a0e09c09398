/* scenarios/tow_model.c — the tow's keys, cases and world (docs/model.md §1). */
#include "tow.h"

#include <stdlib.h>
#include <string.h>

#include "render.h"
#include "scene_build.h"

/* Defaults are the paper's Table 1 (case 1); docs/model.md §1 gives each number. */
const fx_param_def fx_tow_keys[] = {
    {"case", FX_T_INT, "1", 0, 1, 3, NULL, "", "paper case 1, 2 or 3 (sets tether.ct and panel.mount)"},
    {"tug.mass", FX_T_DOUBLE, "500", FX_P_POS, 0, 0, NULL, "kg", "tug mass"},
    {"tug.thrust", FX_T_VEC3, "20,0,0", 0, 0, 0, NULL, "N", "tug thrust, world frame"},
    {"tug.burn_start", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "s", "thrust on from"},
    {"tug.burn_end", FX_T_DOUBLE, "inf", FX_P_POS | FX_P_INF, 0, 0, NULL, "s", "thrust off at"},
    /* thrust shaping (docs/shaping.md): none keeps the plain on/off burn */
    {"tug.shaper", FX_T_STRING, "none", 0, 0, 0, "none|ramp|zv|zvd|ei|profile", "", "thrust profile of the burn's start and end"},
    {"tug.shaper_freq", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "rad/s", "zv/zvd/ei design frequency; 0: the axial mode sqrt(ct (m1 + m2')/(m1 m2')), m2' debris + panels"},
    {"tug.shaper_freq_error", FX_T_DOUBLE, "0", 0, -0.9, 9, NULL, "", "relative error put into the design frequency: w (1 + error)"},
    {"tug.shaper_zeta", FX_T_DOUBLE, "-1", 0, -1, 0.99, NULL, "", "design damping ratio; -1: from tether.dt, dt / (2 sqrt(ct m_red))"},
    {"tug.shaper_vtol", FX_T_DOUBLE, "0.05", 0, 0, 0.5, NULL, "", "ei: residual vibration tolerated at the design frequency"},
    {"tug.ramp_time", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "s", "ramp: rise (and fall) time; 0: one period 2 pi/w of the design frequency"},
    {"tug.profile", FX_T_STRING, "", 0, 0, 0, NULL, "", "profile: magnitude points \"t,s t,s ...\" from burn_start (t in s, s in [0,1])"},
    {"debris.mass", FX_T_DOUBLE, "3000", FX_P_POS, 0, 0, NULL, "kg", "bus mass without panels"},
    {"debris.inertia", FX_T_VEC3, "2000,8000,8000", FX_P_POS, 0, 0, NULL, "kg m^2", "bus principal inertia"},
    {"debris.spin", FX_T_VEC3, "0.05,0,0", 0, 0, 0, NULL, "rad/s", "initial angular velocity, debris axes"},
    {"tether.model", FX_T_STRING, "spring", 0, 0, 0, "spring|lumped|modal", "", "tether model"},
    {"tether.l0", FX_T_DOUBLE, "50", FX_P_POS, 0, 0, NULL, "m", "free length"},
    {"tether.ct", FX_T_DOUBLE, "15586", FX_P_POS, 0, 0, NULL, "N/m", "axial stiffness"},
    {"tether.dt", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "N s/m", "axial damping"},
    {"tether.attach", FX_T_VEC3, "1,0,0.3", 0, 0, 0, NULL, "m", "attachment point A, debris frame"},
    {"tether.density", FX_T_DOUBLE, "0.01123", FX_P_POS, 0, 0, NULL, "kg/m", "linear density (lumped, modal)"},
    {"tether.segments", FX_T_INT, "20", 0, 1, 2000, NULL, "", "lumped: number of segments"},
    {"tether.modes", FX_T_INT, "5", 0, 1, 50, NULL, "", "modal: string modes per plane"},
    {"tether.integrator", FX_T_STRING, "auto", 0, 0, 0, "auto|explicit|implicit|genalpha", "", "lumped: chain integrator (flex/tether_lumped.c)"},
    {"tether.zeta", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "", "modal: string mode damping ratio"},
    {"panel.count", FX_T_INT, "2", 0, 0, 2, NULL, "", "number of panels (1: +y only)"},
    {"panel.length", FX_T_DOUBLE, "5", FX_P_POS, 0, 0, NULL, "m", "panel length"},
    {"panel.ej", FX_T_DOUBLE, "1840", FX_P_POS, 0, 0, NULL, "N m^2", "bending stiffness"},
    {"panel.mu", FX_T_DOUBLE, "10", FX_P_POS, 0, 0, NULL, "kg/m", "mass per length"},
    {"panel.modes", FX_T_INT, "3", 0, 1, FX_MAX_MODES, NULL, "", "bending modes per panel"},
    {"panel.zeta", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "", "structural damping ratio"},
    {"panel.mount", FX_T_STRING, "fore", 0, 0, 0, "fore|aft", "", "roots at x = +root_x (fore) or -root_x (aft)"},
    {"panel.root_x", FX_T_DOUBLE, "0.8", FX_P_NONNEG, 0, 0, NULL, "m", "root distance from the bus centre along x"},
    {"panel.root_y", FX_T_DOUBLE, "1.0", FX_P_NONNEG, 0, 0, NULL, "m", "root offset along +-y"},
    {"panel.bend", FX_T_STRING, "z", 0, 0, 0, "x|z", "", "bending direction, debris axes"},
    {"panel.width", FX_T_DOUBLE, "1.0", FX_P_POS, 0, 0, NULL, "m", "panel width (drawing; the free body after a break)"},
    {"panel.break_q", FX_T_DOUBLE, "0.01", FX_P_POS | FX_P_INF, 0, 0, NULL, "m", "tip deflection that breaks a panel; inf: never"},
    {"run.duration", FX_T_DOUBLE, "200", FX_P_POS, 0, 0, NULL, "s", "simulated time"},
    {"run.dt", FX_T_DOUBLE, "0.002", FX_P_POS, 0, 0.1, NULL, "s", "fixed step (h = 2 ms: see the convergence study in README)"},
    {"run.sample_dt", FX_T_DOUBLE, "0.02", FX_P_POS, 0, 0, NULL, "s", "timeseries.csv sample interval"},
    FX_RENDER_KEYS,
    {0},
};

/* docs/model.md §1, cases table */
static const char *const case1[] = {"tether.ct=15586", "panel.mount=fore", NULL};
static const char *const case2[] = {"tether.ct=1558", "panel.mount=fore", NULL};
static const char *const case3[] = {"tether.ct=1558", "panel.mount=aft", NULL};

const char *const *fx_tow_case_rows(int n)
{
    static const char *const *rows[] = {case1, case2, case3};
    return n >= 1 && n <= 3 ? rows[n - 1] : NULL;
}

double fx_tow_axial_freq(const fx_config *cfg)
{
    double m1 = fx_cfg_d(cfg, "tug.mass");
    double m2 = fx_cfg_d(cfg, "debris.mass") + fx_cfg_i(cfg, "panel.count") * fx_cfg_d(cfg, "panel.mu") * fx_cfg_d(cfg, "panel.length");
    return sqrt(fx_cfg_d(cfg, "tether.ct") * (m1 + m2) / (m1 * m2));
}

double fx_tow_axial_zeta(const fx_config *cfg)
{
    double m1 = fx_cfg_d(cfg, "tug.mass");
    double m2 = fx_cfg_d(cfg, "debris.mass") + fx_cfg_i(cfg, "panel.count") * fx_cfg_d(cfg, "panel.mu") * fx_cfg_d(cfg, "panel.length");
    return fx_cfg_d(cfg, "tether.dt") / (2 * sqrt(fx_cfg_d(cfg, "tether.ct") * m1 * m2 / (m1 + m2)));
}

/* docs/shaping.md §3: the tug's shaper from the tug.shaper* keys. */
int fx_tow_shaper(fx_shaper *sh, double *w_model, const fx_config *cfg, fx_err *err)
{
    const char *kind = fx_cfg_s(cfg, "tug.shaper"), *prof = fx_cfg_s(cfg, "tug.profile");
    int k = fx_shaper_kind(kind);
    double t0 = fx_cfg_d(cfg, "tug.burn_start"), t1 = fx_cfg_d(cfg, "tug.burn_end"), burn = t1 - t0;
    double wm = fx_tow_axial_freq(cfg), z = fx_cfg_d(cfg, "tug.shaper_zeta"), f = fx_cfg_d(cfg, "tug.shaper_freq");
    double ramp = fx_cfg_d(cfg, "tug.ramp_time");
    *w_model = wm;
    fx_shaper_none(sh);
    if (k != FX_SHAPER_PROFILE && prof[0])
        return fx_errf(err, FX_EINPUT, "tug.profile = %s: only used with tug.shaper = profile (not %s)", prof, kind);
    if (k != FX_SHAPER_RAMP && ramp > 0)
        return fx_errf(err, FX_EINPUT, "tug.ramp_time = %g: only used with tug.shaper = ramp (not %s)", ramp, kind);
    if (z != -1 && z < 0)
        return fx_errf(err, FX_EINPUT, "tug.shaper_zeta = %g: must be -1 (from tether.dt) or in [0, 0.99]", z);
    if (z == -1) z = fx_tow_axial_zeta(cfg);
    if (!(z < 0.99))
        return fx_errf(err, FX_EINPUT, "tug.shaper_zeta = %g (from tether.dt = %g): must be < 0.99", z, fx_cfg_d(cfg, "tether.dt"));
    double w = (f > 0 ? f : wm) * (1 + fx_cfg_d(cfg, "tug.shaper_freq_error"));
    int rc = FX_OK;
    switch (k) {
    case FX_SHAPER_NONE: return FX_OK;
    case FX_SHAPER_RAMP: /* 0: one period of the design frequency, where the ramp's |sinc| has its first zero */
        rc = fx_shaper_ramp(sh, ramp > 0 ? ramp : 2 * M_PI / w, err);
        if (!rc && !(ramp > 0)) { sh->w = w; sh->zeta = z; }
        break;
    case FX_SHAPER_ZV: rc = fx_shaper_zv(sh, w, z, err); break;
    case FX_SHAPER_ZVD: rc = fx_shaper_zvd(sh, w, z, err); break;
    case FX_SHAPER_EI: rc = fx_shaper_ei(sh, w, z, fx_cfg_d(cfg, "tug.shaper_vtol"), err); break;
    case FX_SHAPER_PROFILE:
        if (!prof[0]) return fx_errf(err, FX_EINPUT, "tug.profile = \"\": tug.shaper = profile needs points t,s");
        return fx_shaper_profile_parse(sh, "tug.profile", prof, err);
    default: return fx_errf(err, FX_EINPUT, "tug.shaper = %s: unknown kind", kind);
    }
    if (rc) return rc;
    if (sh->duration > burn)
        return fx_errf(err, FX_EINPUT, "tug.shaper = %s: its rise time %g s exceeds the burn (tug.burn_end - tug.burn_start = %g s)",
                       kind, sh->duration, burn);
    return FX_OK;
}

fx_tether_params fx_tow_tether_params(const fx_config *cfg)
{
    fx_tether_params tp = {
        .l0 = fx_cfg_d(cfg, "tether.l0"),
        .ct = fx_cfg_d(cfg, "tether.ct"),
        .dt = fx_cfg_d(cfg, "tether.dt"),
        .density = fx_cfg_d(cfg, "tether.density"),
        .segments = fx_cfg_i(cfg, "tether.segments"),
        .modes = fx_cfg_i(cfg, "tether.modes"),
        .zeta = fx_cfg_d(cfg, "tether.zeta"),
    };
    static const char *const integ[] = {"auto", "explicit", "implicit", "genalpha"}; /* FX_LUMPED_* order */
    for (int i = 0; i < 4; i++)
        if (!strcmp(fx_cfg_s(cfg, "tether.integrator"), integ[i])) tp.scheme = i;
    return tp;
}

/* ---- the tow as a scene (docs/scenes.md; tow_case*.cfg are its files) ---- */

static void *add(fx_scene *sc, const char *sec, const char *name, int *rc, fx_err *err)
{
    void *e = fx_scene_add(sc, sec, name, err);
    if (!e) *rc = FX_EINPUT;
    return e;
}

/* The bus: a box drawn 2 x 1.6 x 1.6 m; its mass and inertia are the bus's
 * without panels (the modal element adds the undeformed panels). */
static fx_scene_body *tow_debris(fx_scene *sc, const fx_config *cfg, int *rc, fx_err *err)
{
    fx_scene_body *d = add(sc, "bodies", "debris", rc, err);
    if (!d) return NULL;
    d->mass = fx_cfg_d(cfg, "debris.mass");
    fx_cfg_v3(cfg, "debris.inertia", d->inertia);
    fx_cfg_v3(cfg, "debris.spin", d->omega);
    snprintf(d->shape, sizeof d->shape, "box");
    fx_v3_set(d->dims, 2.0, 1.6, 1.6);
    return d;
}

/* docs/model.md §1 geometry: panel 1 at (x_p, +root_y, 0) spanning +y, panel 2
 * at (x_p, -root_y, 0) spanning -y, bending along z (or x). */
static int tow_panels(fx_scene *sc, const fx_config *cfg, fx_err *err)
{
    int n = fx_cfg_i(cfg, "panel.count"), rc = FX_OK;
    double xp = fx_cfg_d(cfg, "panel.root_x") * (strcmp(fx_cfg_s(cfg, "panel.mount"), "aft") ? 1 : -1);
    for (int i = 0; i < n; i++) {
        double side = i == 0 ? 1.0 : -1.0;
        char name[16];
        snprintf(name, sizeof name, "panel%d", i + 1);
        fx_scene_panel *p = add(sc, "appendages", name, &rc, err);
        if (!p) return rc;
        snprintf(p->host, sizeof p->host, "debris");
        p->length = fx_cfg_d(cfg, "panel.length");
        p->ej = fx_cfg_d(cfg, "panel.ej");
        p->mu = fx_cfg_d(cfg, "panel.mu");
        p->zeta = fx_cfg_d(cfg, "panel.zeta");
        p->width = fx_cfg_d(cfg, "panel.width");
        p->modes = fx_cfg_i(cfg, "panel.modes");
        p->break_q = fx_cfg_d(cfg, "panel.break_q");
        fx_v3_set(p->root, xp, side * fx_cfg_d(cfg, "panel.root_y"), 0);
        fx_v3_set(p->span, 0, side, 0);
        if (strcmp(fx_cfg_s(cfg, "panel.bend"), "x") == 0) fx_v3_set(p->bend, 1, 0, 0);
        else fx_v3_set(p->bend, 0, 0, 1);
    }
    return FX_OK;
}

/* The tug: a 0.5 m sphere; docs/model.md §1: l(0) = l0 along x0, so it starts
 * at A + (l0, 0, 0), thrusting tug.thrust (world frame). */
static int tow_tug(fx_scene *sc, const fx_config *cfg, fx_err *err)
{
    int rc = FX_OK;
    double m = fx_cfg_d(cfg, "tug.mass"), r = 0.5;
    fx_scene_body *t = add(sc, "bodies", "tug", &rc, err);
    if (!t) return rc;
    t->mass = m;
    fx_v3_set(t->inertia, 0.4 * m * r * r, 0.4 * m * r * r, 0.4 * m * r * r);
    snprintf(t->at, sizeof t->at, "debris");
    fx_cfg_v3(cfg, "tether.attach", t->at_point);
    fx_v3_set(t->pos, fx_cfg_d(cfg, "tether.l0"), 0, 0);
    snprintf(t->shape, sizeof t->shape, "sphere");
    fx_v3_set(t->dims, r, 0, 0);
    return fx_tow_scene_thrust(sc, cfg, err);
}

int fx_tow_scene_thrust(fx_scene *sc, const fx_config *cfg, fx_err *err)
{
    int rc = FX_OK;
    fx_scene_thruster *th = add(sc, "thrusters", "thrust", &rc, err);
    if (!th) return rc;
    snprintf(th->body, sizeof th->body, "tug");
    fx_cfg_v3(cfg, "tug.thrust", th->force);
    snprintf(th->frame, sizeof th->frame, "world");
    th->t_on = fx_cfg_d(cfg, "tug.burn_start");
    th->t_off = fx_cfg_d(cfg, "tug.burn_end");
    /* the tow's shaper keys resolved (design frequency from the axial mode,
     * damping from tether.dt) into the thruster's own: the builder designs
     * the same shaper from them (docs/shaping.md §3) */
    fx_shaper sh;
    double wm;
    if ((rc = fx_tow_shaper(&sh, &wm, cfg, err))) return rc;
    snprintf(th->shaper, sizeof th->shaper, "%s", fx_shaper_name(sh.kind));
    th->shaper_freq = sh.w;
    th->shaper_zeta = sh.zeta;
    if (sh.kind == FX_SHAPER_EI) th->shaper_vtol = sh.vtol;
    if (sh.kind == FX_SHAPER_RAMP) th->ramp_time = fx_cfg_d(cfg, "tug.ramp_time");
    snprintf(th->profile, sizeof th->profile, "%s", fx_cfg_s(cfg, "tug.profile"));
    return FX_OK;
}

int fx_tow_scene_tether(fx_scene *sc, const fx_config *cfg, fx_err *err)
{
    int rc = FX_OK;
    fx_scene_tether *t = add(sc, "tethers", "main", &rc, err);
    if (!t) return rc;
    fx_tether_params tp = fx_tow_tether_params(cfg);
    static const char *const integ[] = {"auto", "explicit", "implicit", "genalpha"};
    snprintf(t->model, sizeof t->model, "%s", fx_cfg_s(cfg, "tether.model"));
    snprintf(t->a, sizeof t->a, "debris");
    fx_cfg_v3(cfg, "tether.attach", t->a_point);
    snprintf(t->b, sizeof t->b, "tug");
    t->l0 = tp.l0; t->ct = tp.ct; t->dt = tp.dt; t->density = tp.density;
    t->segments = tp.segments; t->modes = tp.modes; t->zeta = tp.zeta;
    snprintf(t->integrator, sizeof t->integrator, "%s", integ[tp.scheme]);
    return FX_OK;
}

/* timeseries.csv and summary.json exactly as flexode-tow wrote them before scenes. */
static void tow_outputs(fx_scene *sc, const fx_config *cfg)
{
    fx_scene_outputs *o = &sc->outputs;
    static const char *const head[] = {"t", "x=debris.x", "y=debris.y", "z=debris.z", "tug_x=tug.x", "tug_y=tug.y",
                                       "tug_z=tug.z", "tension=main.tension", "length=main.length",
                                       "phi_deg=main.phi_deg", "distance=main.distance", "wx=debris.wx",
                                       "wy=debris.wy", "wz=debris.wz"};
    static const char *const tail[] = {"midspan=main.midspan", "energy", "work", "px", "py", "pz"};
    snprintf(o->scenario, sizeof o->scenario, "tow");
    o->mean_t0 = 20;
    o->mean_t1 = 100;
    int n = 0, np = sc->npanels, nm = fx_cfg_i(cfg, "panel.modes");
    for (size_t i = 0; i < sizeof head / sizeof *head; i++) snprintf(o->columns[n++], FX_SCENE_STR, "%s", head[i]);
    for (int i = 0; i < np; i++) {
        for (int j = 0; j < nm; j++) snprintf(o->columns[n++], FX_SCENE_STR, "q%d_%d=panel%d.q%d", i + 1, j + 1, i + 1, j + 1);
        snprintf(o->columns[n++], FX_SCENE_STR, "tip%d=panel%d.tip", i + 1, i + 1);
    }
    for (size_t i = 0; i < sizeof tail / sizeof *tail; i++) snprintf(o->columns[n++], FX_SCENE_STR, "%s", tail[i]);
    if (strcmp(sc->thrusters[0].shaper, "none")) snprintf(o->columns[n++], FX_SCENE_STR, "thrust=thrust.thrust");
    o->ncolumns = n;
    static const char *const res[] = {"panel_break_t=[%s]", "max_abs_tip=[%s]", "max_abs_q=max(%s)"};
    static const char *const what[] = {"break_t", "max_abs_tip", "max_abs_tip"};
    for (int k = 0; k < 3; k++) {
        char list[FX_SCENE_STR] = "";
        for (int i = 0; i < np; i++) {
            size_t l = strlen(list);
            snprintf(list + l, sizeof list - l, "%spanel%d.%s", i ? "," : "", i + 1, what[k]);
        }
        snprintf(o->results[k], FX_SCENE_STR, res[k], list);
    }
    snprintf(o->results[3], FX_SCENE_STR, "tension_max=main.tension_max");
    snprintf(o->results[4], FX_SCENE_STR, "tension_mean_20_100=main.tension_mean");
    o->nresults = 5;
}

int fx_tow_scene(fx_scene *sc, const fx_config *cfg, fx_err *err)
{
    fx_scene_init(sc);
    if (fx_cfg_d(cfg, "tug.burn_end") <= fx_cfg_d(cfg, "tug.burn_start"))
        return fx_errf(err, FX_EINPUT, "tug.burn_end = %g: must be after tug.burn_start = %g",
                       fx_cfg_d(cfg, "tug.burn_end"), fx_cfg_d(cfg, "tug.burn_start"));
    int rc = FX_OK;
    snprintf(sc->title, sizeof sc->title, "tow, paper case %d (docs/model.md §1)", fx_cfg_i(cfg, "case"));
    if (!tow_debris(sc, cfg, &rc, err)) return rc;
    if ((rc = tow_panels(sc, cfg, err))) return rc;
    if ((rc = tow_tug(sc, cfg, err))) return rc;
    if ((rc = fx_tow_scene_tether(sc, cfg, err))) return rc;
    sc->run.duration = fx_cfg_d(cfg, "run.duration");
    sc->run.dt = fx_cfg_d(cfg, "run.dt");
    sc->run.sample_dt = fx_cfg_d(cfg, "run.sample_dt");
    tow_outputs(sc, cfg);
    for (int i = 0; fx_scene_render_defs[i].key; i++) {
        const fx_param_def *d = fx_config_def(cfg, fx_scene_render_defs[i].key);
        if (d) sc->render[i] = cfg->vals[d - cfg->defs];
    }
    return FX_OK;
}

int fx_tow_from_built(fx_tow *tow, const fx_scene *sc, const fx_built *b, const fx_config *cfg)
{
    memset(tow, 0, sizeof *tow);
    tow->w = b->w;
    tow->debris = b->bodies[0];
    tow->tug = b->bodies[1];
    tow->tether = b->tethers[0];
    tow->panels = b->modal[0];
    tow->thrust = b->thrusters[0];
    fx_v3_copy(tow->attach_g, sc->tethers[0].a_point);
    tow->npanels = sc->npanels;
    tow->nmodes = sc->npanels ? sc->panels[0].modes : 0;
    tow->shaper_w_model = fx_tow_axial_freq(cfg);
    return fx_scene_thruster_shaper(&sc->thrusters[0], &tow->shaper, NULL);
}

/* The tow's world through the scene builder (app/scene_build.c): the same
 * code flexode-run runs on scenarios/scenes/tow_case*.cfg. */
int fx_tow_build(fx_tow *tow, const fx_config *cfg, fx_err *err)
{
    fx_built b;
    memset(tow, 0, sizeof *tow);
    fx_scene *sc = malloc(sizeof *sc); /* some 20 kB: off the stack */
    if (!sc) return fx_errf(err, FX_ENOMEM, "out of memory");
    int rc = fx_tow_scene(sc, cfg, err);
    if (!rc) rc = fx_scene_validate(sc, err);
    if (!rc) {
        rc = fx_scene_build(sc, &b, err);
        if (rc) tow->w = b.w;
        else rc = fx_tow_from_built(tow, sc, &b, cfg);
    }
    free(sc);
    return rc;
}

void fx_tow_free(fx_tow *tow)
{
    fx_world_destroy(tow->w);
    tow->w = NULL;
}

double fx_tow_phi(const fx_tow *tow)
{
    double A[3], B[3], d[3], R[9], xb[3];
    fx_body_point_w(tow->debris, tow->attach_g, A);
    fx_body_point_w(tow->tug, (double[3]){0, 0, 0}, B);
    fx_v3_sub(d, B, A);
    fx_body_rot(tow->debris, R);
    fx_v3_set(xb, R[0], R[3], R[6]);
    double c = fx_v3_dot(d, xb) / fx_v3_norm(d);
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}
