/* tests/sweeper/test_sweeper.c — conservation and fuel oracles on the sweeper
 * (issue 5): debris dv = int F_contact dt / m_d; the whole system's momentum
 * changes by the thrust impulse alone (no gravity); fuel = int |F|/(Isp g0) dt
 * and the rocket equation on one module; and the default scenario captures,
 * burns and releases. Argument "default" runs only the last (label long for
 * the 2-d model). */
#include <string.h>

#include "check.h"
#include "run.h"
#include "sweeper.h"
#include "sweeper_out.h"

static int build(fx_sweeper *s, fx_config *cfg, const char *const *sets)
{
    fx_err err;
    if (fx_config_init(cfg, fx_sw_keys, &err)) return printf("%s\n", err.msg), 1;
    for (; sets && *sets; sets++)
        if (fx_config_assign(cfg, *sets, "set", &err)) return printf("%s\n", err.msg), 1;
    if (fx_sw_build(s, cfg, &err)) return printf("build: %s\n", err.msg), 1;
    return 0;
}

static int stop_cb(fx_run *r, void *data)
{
    (void)r;
    return fx_sw_finished(data);
}

static int run(fx_sweeper *s, double duration)
{
    fx_run r = {.w = s->w, .label = "test", .duration = duration, .quiet = 1, .stop = stop_cb, .data = s};
    int rc = fx_run_loop(&r);
    if (rc) printf("run: %s\n", r.err.msg);
    return rc;
}

/* No gravity: through approach, capture and the burn's ramp. */
static void test_momentum(void)
{
    static fx_sweeper s;
    fx_config cfg;
    const char *sets[] = {"orbit.gravity=none", NULL};
    if (build(&s, &cfg, sets)) { CHECK(0, "build"); return; }
    double p0[3], vd0[3], p1[3], J[3], imp[3] = {0, 0, 0};
    fx_sw_momentum(&s, p0);
    const dReal *v = dBodyGetLinearVel(s.debris->id);
    fx_v3_set(vd0, v[0], v[1], v[2]);
    CHECK(run(&s, 40.0) == 0, "run");
    CHECK(s.c.phase == FX_PH_BURN, "in the burn at 40 s (phase %s)", fx_sw_phase_name(s.c.phase));
    fx_membrane_contact_impulse(s.membrane, s.debris, J);
    v = dBodyGetLinearVel(s.debris->id);
    double dv[3] = {v[0] - vd0[0], v[1] - vd0[1], v[2] - vd0[2]}, e[3];
    for (int k = 0; k < 3; k++) e[k] = dv[k] - J[k] / s.debris_mass;
    /* issue 5: debris dv = int F_contact dt / m_d to 1e-6 relative */
    CHECK_NEAR(fx_v3_norm(e) / fx_v3_norm(dv), 0, 1e-6, "|dv - J/m| / |dv| (debris)");
    CHECK(s.rigid.ncontacts == 0, "no rigid contact took part (%ld)", s.rigid.ncontacts);
    fx_sw_momentum(&s, p1);
    for (int i = 0; i < s.w->nthrusters; i++) fx_v3_add(imp, imp, s.w->thrusters[i]->impulse);
    for (int k = 0; k < 3; k++) e[k] = p1[k] - p0[k] - imp[k];
    /* issue 5: the whole system's momentum changes by the thrust impulse alone */
    CHECK_NEAR(fx_v3_norm(e) / fx_v3_norm(imp), 0, 1e-6, "|dP - sum F dt| / |sum F dt| (system)");
    printf("     thrust impulse %.6g N s, debris dv %.6g m/s\n", fx_v3_norm(imp), fx_v3_norm(dv));
    double used = 0, integral = 0;
    for (int i = 0; i < s.nmod; i++) { used += s.fuel0[i] - s.fuel[i]; integral += s.fuel_int[i]; }
    /* fuel bookkeeping: mass removed equals int |F| / (Isp g0) dt */
    CHECK_NEAR(used, integral, 1e-6 * integral, "fuel used vs int |F|/(Isp g0) dt, kg");
    fx_sw_free(&s);
    fx_config_free(&cfg);
}

/* One module, constant thrust along x, no gravity: the rocket equation. */
static void test_rocket(void)
{
    const double F = 400, isp = 300, dry = 200, fuel0 = 50, h = 1e-3;
    fx_world *w = fx_world_create(h);
    fx_body_def d = fx_body_def_default();
    d.name = "module";
    d.mass = dry + fuel0;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = (dry + fuel0) / 6.0;
    fx_err err;
    fx_body *b = fx_world_add_body(w, &d, &err);
    fx_thruster t = {.body = b, .frame = FX_FRAME_WORLD, .force = {F, 0, 0}, .t_on = 0, .t_off = INFINITY};
    fx_thruster *th = fx_world_add_thruster(w, &t);
    double fuel = fuel0, pp[3] = {0, 0, 0}, I[9] = {0};
    for (int k = 0; k < 30000; k++) { /* 30 s: 4.08 kg of fuel */
        fx_world_step(w);
        fx_sw_tank_burn(th, isp, h, &fuel, pp);
        double m = dry + fuel, c[3] = {0, 0, 0};
        I[0] = I[4] = I[8] = m / 6.0;
        fx_body_set_mass(b, m, I, c);
    }
    double used = fuel0 - fuel, c = isp * FX_G0;
    /* m' = -|F|/(Isp g0): the mass used equals the thruster's own impulse
     * record over Isp g0 (engine accounting, independent of the tank) */
    CHECK_NEAR(used, fx_v3_norm(th->impulse) / c, 1e-6 * used, "fuel used vs |impulse|/(Isp g0), kg");
    /* Tsiolkovsky: dv = Isp g0 ln(m0/m1), 1e-6 relative */
    double dv = dBodyGetLinearVel(b->id)[0], want = c * log((dry + fuel0) / (dry + fuel));
    CHECK_NEAR(dv, want, 1e-6 * want, "rocket equation dv, m/s");
    fx_world_destroy(w);
}

/* The debris's own dv (docs/model.md §5): its velocity change minus the
 * relative-gravity impulse, sum h a_grav(x_k, v_k) over the steps, recomputed
 * here from the debris's state with the scenario's field (the element
 * extrapolates v by half a step: 1e-6 of the dv). Independent of the contact
 * records that the controller stops on and the summary's dv reads. */
typedef struct dv_probe { fx_sweeper *s; double g[3], a[3]; } dv_probe;

static void probe_accel(dv_probe *p)
{
    const dReal *x = dBodyGetPosition(p->s->debris->id), *v = dBodyGetLinearVel(p->s->debris->id);
    double xp[3] = {x[0], x[1], x[2]}, vp[3] = {v[0], v[1], v[2]};
    if (p->s->orbit.model == FX_GRAV_NONE) fx_v3_set(p->a, 0, 0, 0);
    else fx_orbit_accel(&p->s->orbit, xp, vp, p->a);
}

static int probe_cb(fx_run *r, void *data)
{
    dv_probe *p = data;
    fx_v3_axpy(p->g, r->w->h, p->a); /* the field of the step just taken */
    probe_accel(p);                  /* the next step's */
    return fx_sw_finished(p->s);
}

static void check_default(const char *model, double dv_tol)
{
    static fx_sweeper s;
    fx_config cfg;
    char set[32];
    snprintf(set, sizeof set, "model=%s", model);
    const char *sets[] = {set, NULL};
    if (build(&s, &cfg, sets)) { CHECK(0, "build"); return; }
    dv_probe pr = {.s = &s};
    probe_accel(&pr);
    const dReal *vd = dBodyGetLinearVel(s.debris->id);
    double v0[3] = {vd[0], vd[1], vd[2]};
    fx_run r = {.w = s.w, .duration = fx_cfg_d(&cfg, "run.duration"), .quiet = 1, .stop = probe_cb, .data = &pr};
    CHECK(fx_run_loop(&r) == 0, "run: %s", r.err.msg);
    cJSON *js = fx_sw_summary(&s, &r, 0);
    char what[96];
    CHECK(strcmp(s.c.verdict, "ok") == 0, "%s: verdict %s", model, s.c.verdict);
    CHECK(cJSON_IsTrue(cJSON_GetObjectItem(js, "capture_held")), "%s: capture held", model);
    double dv = cJSON_GetObjectItem(js, "dv_delivered")->valuedouble;
    snprintf(what, sizeof what, "%s: dv delivered vs target, m/s", model);
    /* issue 5: within 1 % of the target (docs/model.md §5: 164.32 m/s from 800 km) */
    CHECK_NEAR(dv, s.cp.dv_target, dv_tol * s.cp.dv_target, what);
    vd = dBodyGetLinearVel(s.debris->id);
    double dvo[3], sdir[3];
    for (int k = 0; k < 3; k++) dvo[k] = vd[k] - v0[k] - pr.g[k];
    fx_v3_copy(sdir, s.c.s_dir);
    double dv_own = fx_v3_dot(dvo, sdir);
    snprintf(what, sizeof what, "%s: the debris's own dv (velocity - gravity) vs target, m/s", model);
    CHECK_NEAR(dv_own, s.cp.dv_target, dv_tol * s.cp.dv_target, what);
    snprintf(what, sizeof what, "%s: the debris's own dv vs the summary's (contact record), m/s", model);
    /* what the contact record says the debris got is what it got, when no rigid contact took part */
    CHECK(s.rigid.ncontacts == 0, "%s: no rigid contact took part (%ld)", model, s.rigid.ncontacts);
    CHECK_NEAR(dv_own, dv, 1e-5 * dv, what);
    CHECK(s.c.v_sep > 0, "%s: positive separation speed %g m/s", model, s.c.v_sep);
    double dvn = cJSON_GetObjectItem(js, "dv_delivered_norm")->valuedouble, off = sqrt(fmax(0, dvn * dvn - dv * dv));
    /* off-axis dv (cross-track, radial) wastes fuel and tilts the orbit: below 1 % */
    CHECK(off < 0.01 * s.cp.dv_target, "%s: off-axis dv %g m/s below 1 %% of the target", model, off);
    /* the stated depth bound contact.max_depth (1 cm = 20 % of the node radius) */
    CHECK(s.c.depth_peak < fx_cfg_d(&cfg, "contact.max_depth"), "%s: node depth %g m below the bound", model, s.c.depth_peak);
    snprintf(what, sizeof what, "%s: perigee after, km", model);
    /* a finite burn of ~5 min: within 5 km of the 200 km aimed at */
    CHECK_NEAR(fx_sw_perigee(&s) / 1e3, 200, 5, what);
    printf("     %s: dv %.4f m/s, perigee %.2f km, fuel %.3f kg, peak force %.1f N, v_sep %.4f m/s, wall %.1f s\n", model,
           dv, fx_sw_perigee(&s) / 1e3, cJSON_GetObjectItem(js, "fuel_used_total")->valuedouble, s.c.f_peak, s.c.v_sep,
           r.wall_s);
    cJSON_Delete(js);
    fx_sw_free(&s);
    fx_config_free(&cfg);
}

int main(int argc, char **argv)
{
    dInitODE2(0);
    const char *what = argc > 1 ? argv[1] : "conservation";
    if (!strcmp(what, "conservation")) {
        test_momentum();
        test_rocket();
    } else if (!strcmp(what, "default")) {
        check_default("3d", 0.01);
    } else if (!strcmp(what, "2d")) {
        check_default("2d", 0.01);
    }
    dCloseODE();
    return fx_check_report();
}
