/* tests/tow/test_conservation.c — momentum and energy of the coupled
 * host + panels + tether system (docs/model.md §2 oracles). */
#include "util.h"

/* A spinning, drifting debris with two deflected, vibrating panels and no
 * external force: total linear momentum constant to 1e-9 relative. */
static void momentum_free(void)
{
    fx_world *w = fx_world_create(0.002);
    fx_body *host;
    fx_panel_params pp[2] = {test_panel(0.8, 1, 3), test_panel(0.8, -1, 3)};
    fx_elem *e = test_host(w, &host, 3000, 5000, pp, 2);
    dBodySetLinearVel(host->id, 0.3, 0.1, -0.05);
    dBodySetAngularVel(host->id, 0.05, 0.02, 0.01);
    for (int j = 0; j < 3; j++) {
        fx_modal_set_state(e, 0, j, 0.004 / (j + 1), 0.01);
        fx_modal_set_state(e, 1, j, -0.003 / (j + 1), 0.0);
    }
    double P0[3], P[3], dmax = 0;
    int rc = 0;
    fx_world_momentum(w, P0);
    for (int i = 0; i < 50000 && !rc; i++) { /* 100 s */
        rc = fx_world_step(w);
        fx_world_momentum(w, P);
        double d[3];
        fx_v3_sub(d, P, P0);
        if (!(fx_v3_norm(d) <= dmax)) dmax = fx_v3_norm(d); /* NaN sticks */
    }
    CHECK(rc == 0, "free: 100 s without a numerical error (%s)", rc ? w->err.msg : "");
    /* docs/model.md §2 oracle: constant to 1e-9 relative */
    CHECK_NEAR(dmax / fx_v3_norm(P0), 0, 1e-9, "free: max |P - P0| / |P0| over 100 s");
    fx_world_destroy(w);
}

/* The tow of case 2 (thrust 20 N, panels break): dP/dt = F, so P(t) = P0 + F t,
 * to 1e-9 relative, also across both breaks (docs/model.md §2 oracle). */
static void momentum_thrust(void)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    test_tow_config(&cfg, 2, NULL);
    CHECK(fx_tow_build(&tow, &cfg, &err) == FX_OK, "%s", err.msg);
    double P0[3], P[3], F[3], dmax = 0;
    fx_cfg_v3(&cfg, "tug.thrust", F);
    fx_world_momentum(tow.w, P0);
    int breaks = 0, rc = 0;
    while (tow.w->t < 100.0 - 1e-9 && !rc) {
        rc = fx_world_step(tow.w);
        fx_world_momentum(tow.w, P);
        double d[3];
        for (int k = 0; k < 3; k++) d[k] = P[k] - P0[k] - F[k] * tow.w->t;
        double rel = fx_v3_norm(d) / (fx_v3_norm(F) * tow.w->t);
        if (tow.w->t > 1 && !(rel <= dmax)) dmax = rel; /* NaN sticks */
    }
    CHECK(rc == 0, "thrust: 100 s without a numerical error (%s)", rc ? tow.w->err.msg : "");
    for (int i = 0; i < tow.npanels; i++) breaks += !isnan(fx_modal_break_time(tow.panels, i));
    CHECK(breaks == 2, "both panels break in case 2 within 100 s (got %d)", breaks);
    CHECK_NEAR(dmax, 0, 1e-9, "thrust: max |P - P0 - F t| / |F t|, t in [1, 100] s");
    fx_tow_free(&tow);
    fx_config_free(&cfg);
}

/* Energy of a spinning debris with deflected panels and a stretched tether to a
 * free tug, no damping, no thrust, over 100 s at step h. Returns the secular
 * drift (slope of a least-squares line times 100 s, relative to E0) and the
 * RMS of the oscillation about that line, relative to E0. */
static void energy_run(double h, double *drift, double *osc)
{
    const char *const sets[] = {"tug.thrust=0,0,0", "debris.spin=0.05,0.02,0.03", "tether.l0=49.9", NULL};
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    char hs[32];
    test_tow_config(&cfg, 1, sets);
    snprintf(hs, sizeof hs, "%.17g", h);
    fx_config_set(&cfg, "run.dt", hs, "test", &err);
    fx_config_set(&cfg, "panel.break_q", "inf", "test", &err);
    fx_tow_build(&tow, &cfg, &err);
    for (int j = 0; j < 3; j++) fx_modal_set_state(tow.panels, 0, j, 0.005 / (j + 1), 0);
    int n = (int)(100.0 / h + 0.5), m = 0;
    double E0 = fx_world_energy(tow.w), st = 0, se = 0, stt = 0, ste = 0;
    double *E = malloc((size_t)(n / 10 + 2) * sizeof *E);
    for (int i = 0; i <= n; i++) {
        if (i % 10 == 0) {
            double t = tow.w->t, e = fx_world_energy(tow.w) - E0;
            E[m++] = e;
            st += t; se += e; stt += t * t; ste += t * e;
        }
        if (i < n) fx_world_step(tow.w);
    }
    double slope = (m * ste - st * se) / (m * stt - st * st), icpt = (se - slope * st) / m, ss = 0;
    for (int i = 0; i < m; i++) {
        double r = E[i] - (icpt + slope * 10 * i * h);
        ss += r * r;
    }
    *drift = fabs(slope * 100.0) / E0;
    *osc = sqrt(ss / m) / E0;
    free(E);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
}

static void energy(void)
{
    double d1, o1, d2, o2;
    energy_run(0.002, &d1, &o1);
    energy_run(0.001, &d2, &o2);
    /* docs/model.md §2 oracle: secular drift below 1e-4 relative over 100 s */
    CHECK_NEAR(d1, 0, 1e-4, "energy drift over 100 s, h = 2 ms");
    CHECK_NEAR(d2, 0, 1e-4, "energy drift over 100 s, h = 1 ms");
    /* docs/model.md §2: symplectic Euler's bounded oscillation ~ omega h / 2 halves with h */
    CHECK_NEAR(o1 / o2, 2.0, 0.3, "energy oscillation ratio h = 2 ms / 1 ms");
    printf("info: oscillation RMS / E0: %.3g (2 ms), %.3g (1 ms)\n", o1, o2);
}

/* fx_world_energy_momentum (the audit's one pass at a sample) against
 * fx_world_energy and fx_world_momentum called apart: the same bits
 * (world.h) at every step of the tow of case 2 with each tether model, the
 * spring's through both panel breaks (the modal element's pass with one and
 * with no panel attached). Controls: the momentum is not zero, and both
 * panels did break. */
static void audit_pass(const char *model, double T)
{
    char m[40];
    snprintf(m, sizeof m, "tether.model=%s", model);
    const char *const sets[] = {m, NULL};
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    test_tow_config(&cfg, 2, sets);
    CHECK(fx_tow_build(&tow, &cfg, &err) == FX_OK, "%s", err.msg);
    long steps = 0, differ = 0;
    double pmax = 0;
    int rc = 0;
    while (tow.w->t < T - 1e-9 && !rc) {
        rc = fx_world_step(tow.w);
        double E1 = fx_world_energy(tow.w), P1[3], P2[3];
        fx_world_momentum(tow.w, P1);
        double E2 = fx_world_energy_momentum(tow.w, P2);
        differ += memcmp(&E1, &E2, sizeof E1) != 0 || memcmp(P1, P2, sizeof P1) != 0;
        if (fx_v3_norm(P1) > pmax) pmax = fx_v3_norm(P1);
        steps++;
    }
    int breaks = 0;
    for (int i = 0; i < tow.npanels; i++) breaks += !isnan(fx_modal_break_time(tow.panels, i));
    printf("info: audit pass, %s: %ld steps, %ld differ, |P| up to %.6g kg m/s, %d panels broke\n", model, steps, differ,
           pmax, breaks);
    CHECK(rc == 0, "%s: %g s without a numerical error (%s)", model, T, rc ? tow.w->err.msg : "");
    CHECK(differ == 0, "%s: energy or momentum of the one pass differ from apart at %ld of %ld steps", model, differ,
          steps);
    CHECK(pmax > 1, "%s: the momentum reached %g kg m/s (not zero: the comparison saw values)", model, pmax);
    if (T > 58) CHECK(breaks == 2, "%s: both panels broke within %g s (got %d)", model, T, breaks);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
}

int main(void)
{
    dInitODE2(0);
    momentum_free();
    momentum_thrust();
    energy();
    audit_pass("spring", 60); /* the breaks: 48.3 s and 58.0 s (case 2) */
    audit_pass("lumped", 4);
    audit_pass("modal", 4);
    dCloseODE();
    return fx_check_report();
}
