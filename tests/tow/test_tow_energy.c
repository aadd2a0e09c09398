/* tests/tow/test_tow_energy.c — the energy audit of the tow with the tether
 * stretched (docs/model.md §1-2): case 1 with the tug thrusting (the tether
 * carries 0-34 N all run long), a three-axis spin (0.05, 0.02, 0.03) rad/s,
 * panel 1 deflected (5, 2.5, 1.7 mm in modes 1-3), unbreakable, 100 s, no
 * damping. The audit r(t) = E(t) - E0 - W(t) + h F . (v_tug(t) - v_tug(0)) / 2:
 * W is the thrust work ODE's step does (sum h F . v_k+1, engine/world.c), and
 * the last term is the closed-form energy error of symplectic Euler under a
 * constant force (KE_k+1 - KE_k = h F . v_k+1 - h F . (v_k+1 - v_k) / 2), which
 * would otherwise be the largest item (0.0114 J at 2 ms).
 * What is left is first order in h: ODE's own rigid-body drift (its explicit
 * gyroscopic term: a free twin body with the debris's mass and inertia and the
 * same spin drifts by -9.2e-4 J per 100 s at 2 ms, -4.6e-4 J at 1 ms) and the
 * coupling's O(h). So the oracle subtracts every first-order drift by
 * extrapolating to h = 0, 2 trend(h/2) - trend(h), and requires that to be
 * below 1e-3 of the elastic energy E_el the tether and panels hold (mean
 * 0.043 J; measured 3e-6 J = 7e-5 E_el): a coupling term of the wrong sign or
 * size leaves a drift that does not vanish with h. Also: the trend at 2 ms
 * below 3 % of E_el (measured 1.1 %), and the oscillation about the trend halving
 * with h (ratio 2 +- 0.3, measured 2.00). */
#include "util.h"

typedef struct eres { double trend, osc, trend_rigid, Eel; int rc; } eres;

static double fit(const double *t, const double *e, int n, double *rms)
{
    double st = 0, se = 0, stt = 0, ste = 0;
    for (int i = 0; i < n; i++) { st += t[i]; se += e[i]; stt += t[i] * t[i]; ste += t[i] * e[i]; }
    double b = (n * ste - st * se) / (n * stt - st * st), a = (se - b * st) / n, ss = 0;
    for (int i = 0; i < n; i++) ss += (e[i] - a - b * t[i]) * (e[i] - a - b * t[i]);
    *rms = sqrt(ss / n);
    return b;
}

static eres run(double h, int correct)
{
    const char *const sets[] = {"tether.model=spring", "debris.spin=0.05,0.02,0.03", "panel.break_q=inf", NULL};
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    char hs[32];
    eres r = {0, 0, 0, 0, 0};
    test_tow_config(&cfg, 1, sets);
    snprintf(hs, sizeof hs, "%.17g", h);
    fx_config_set(&cfg, "run.dt", hs, "test", &err);
    if (fx_tow_build(&tow, &cfg, &err)) { printf("build: %s\n", err.msg); exit(1); }
    for (int j = 0; j < 3; j++) fx_modal_set_state(tow.panels, 0, j, 0.005 / (j + 1), 0);
    /* the rigid twin: one free ODE body with the debris's mass and inertia, same spin */
    fx_world *tw = fx_world_create(h);
    dMass dm;
    dBodyGetMass(tow.debris->id, &dm);
    fx_body_def d = fx_body_def_default();
    d.name = "twin";
    d.mass = dm.mass;
    double I9[9] = {dm.I[0], dm.I[1], dm.I[2], dm.I[4], dm.I[5], dm.I[6], dm.I[8], dm.I[9], dm.I[10]};
    memcpy(d.inertia, I9, sizeof I9);
    fx_cfg_v3(&cfg, "debris.spin", d.omega_b);
    fx_body *twin = fx_world_add_body(tw, &d, &err);
    (void)twin;
    int n = (int)(100.0 / h + 0.5), m = 0, every = (int)(0.02 / h + 0.5);
    double *t = calloc((size_t)(n / every + 2), sizeof *t), *e = calloc((size_t)(n / every + 2), sizeof *e),
           *er = calloc((size_t)(n / every + 2), sizeof *er);
    const dReal *v = dBodyGetLinearVel(tow.tug->id);
    double F[3], v0[3] = {v[0], v[1], v[2]}, E0 = fx_world_energy(tow.w), Er0 = fx_world_energy(tw), eel = 0;
    fx_cfg_v3(&cfg, "tug.thrust", F);
    for (int i = 0; i <= n && !r.rc; i++) {
        if (i % every == 0) {
            v = dBodyGetLinearVel(tow.tug->id);
            double dv[3] = {v[0] - v0[0], v[1] - v0[1], v[2] - v0[2]};
            t[m] = tow.w->t;
            e[m] = fx_world_energy(tow.w) - E0 - tow.thrust->work + (correct ? 0.5 * h * fx_v3_dot(F, dv) : 0);
            er[m] = fx_world_energy(tw) - Er0;
            eel += tow.tether->ops->energy(tow.tether) + tow.panels->ops->energy(tow.panels);
            m++;
        }
        if (i < n) { r.rc = fx_world_step(tow.w); fx_world_step(tw); }
    }
    double rms, rmsr;
    r.trend = fit(t, e, m, &rms) * 100;
    r.osc = rms;
    r.trend_rigid = fit(t, er, m, &rmsr) * 100;
    r.Eel = eel / m;
    CHECK(r.rc == 0, "h = %g: 100 s without a numerical error (%s)", h, r.rc ? tow.w->err.msg : "");
    printf("info: h %g: audit trend %.4g J per 100 s, oscillation RMS %.4g J, rigid twin's trend %.4g J, mean elastic "
           "energy %.4g J, E0 %.4g J\n", h, r.trend, r.osc, r.trend_rigid, r.Eel, E0);
    free(t); free(e); free(er);
    fx_world_destroy(tw);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return r;
}

int main(void)
{
    dInitODE2(0);
    eres a = run(0.002, 1), b = run(0.001, 1);
    CHECK_NEAR((2 * b.trend - a.trend) / a.Eel, 0, 1e-3, "energy trend extrapolated to h = 0 / E_el");
    CHECK_NEAR(a.trend / a.Eel, 0, 0.03, "energy trend over 100 s at h = 2 ms / E_el");
    CHECK_NEAR(a.osc / b.osc, 2.0, 0.3, "energy oscillation RMS ratio h = 2 ms / 1 ms");
    dCloseODE();
    return fx_check_report();
}
