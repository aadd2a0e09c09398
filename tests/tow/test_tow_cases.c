/* tests/tow/test_tow_cases.c — the paper's behaviour (docs/model.md §1) with
 * the default geometry and threshold, pinned: mean tension against the
 * closed form and the independent reference, break times to one step, the
 * resonance. Every run names its tether model and step (tether.model=spring,
 * run.dt=0.002) so that a change of a default does not move the pins. */
#include "util.h"

typedef struct result {
    double t_break[2]; /* s, NAN if it did not break */
    double max_tip;    /* m, over both panels while attached */
    double t_mean;     /* N, tension mean over 20-100 s */
    int rc;            /* the last fx_world_step's return code */
} result;

static result run_case(int n, int breakable, double T)
{
    const char *const sets[] = {"tether.model=spring", "run.dt=0.002", breakable ? "panel.break_q=0.01" : "panel.break_q=inf",
                                NULL};
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    result r = {{NAN, NAN}, 0, 0, 0};
    test_tow_config(&cfg, n, sets);
    if (fx_tow_build(&tow, &cfg, &err)) { printf("build: %s\n", err.msg); exit(1); }
    double sum = 0;
    long cnt = 0;
    while (tow.w->t < T - 1e-9 && !r.rc) {
        r.rc = fx_world_step(tow.w);
        for (int i = 0; i < tow.npanels; i++) {
            double tip = fabs(fx_modal_tip(tow.panels, i));
            if (isnan(fx_modal_break_time(tow.panels, i)) && !(tip <= r.max_tip)) r.max_tip = tip; /* NaN sticks */
        }
        if (tow.w->t >= 20 && tow.w->t <= 100) {
            sum += ((fx_tether *)tow.tether)->tension_b;
            cnt++;
        }
    }
    CHECK(r.rc == 0, "case %d: %g s without a numerical error (%s)", n, T, r.rc ? tow.w->err.msg : "");
    for (int i = 0; i < tow.npanels; i++) r.t_break[i] = fx_modal_break_time(tow.panels, i);
    r.t_mean = cnt ? sum / cnt : NAN;
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return r;
}

static double first_break(result r)
{
    double a = r.t_break[0], b = r.t_break[1];
    return isnan(a) ? b : isnan(b) ? a : fmin(a, b);
}

int main(void)
{
    dInitODE2(0);
    const double h = 0.002;
    result c1 = run_case(1, 1, 200), c2 = run_case(2, 1, 60), c3 = run_case(3, 1, 60);
    result n1 = run_case(1, 0, 100), n2 = run_case(2, 0, 100), n3 = run_case(3, 0, 100);
    /* closed form (docs/model.md §1): the steady tow pulls F (m2 + 100) / (m1 + m2 + 100) =
     * 17.2222 N, the panels' 100 kg counted with the debris; without them it would be
     * F m2 / (m1 + m2) = 17.1429 N (-0.46 %). Case 1's mean over 20-100 s is within 0.2 %. */
    CHECK_NEAR(n1.t_mean, 20.0 * 3100 / 3600, 0.002 * 17.2222, "case 1 mean tension 20-100 s vs closed form (N)");
    /* the independent reference tests/ref/tow_ref.c (rk8pd, tol 1e-11; its 0.02 s samples):
     * mean tension 20-100 s of cases 1-3 with unbreakable panels, 0.2 % */
    const double ref_mean[3] = {17.248050, 17.219975, 17.210935};
    const result *nb[3] = {&n1, &n2, &n3};
    for (int c = 0; c < 3; c++) {
        char what[80];
        snprintf(what, sizeof what, "case %d mean tension 20-100 s vs reference (N)", c + 1);
        CHECK_NEAR(nb[c]->t_mean, ref_mean[c], 0.002 * ref_mean[c], what);
    }
    /* paper §3.2: case 1 stays well below the threshold */
    CHECK(isnan(c1.t_break[0]) && isnan(c1.t_break[1]), "case 1 never breaks in 200 s");
    /* paper §3.3: resonance; issue 2 asks >= 3x case 1's maximum deflection (100 s, unbreakable) */
    CHECK(n2.max_tip >= 3 * n1.max_tip, "case 2 max tip %.4g m >= 3 x case 1's %.4g m", n2.max_tip, n1.max_tip);
    printf("info: max tip without breaking, 0-100 s: case 1 %.4g m, case 2 %.4g m (ratio %.1f)\n", n1.max_tip, n2.max_tip,
           n2.max_tip / n1.max_tip);
    /* break times, pinned to one step (h = 2 ms): the convergence study of docs/verification.md
     * gives the same instants at h = 2, 1 and 0.5 ms to the step (case 2: 48.264 / 57.952 s,
     * 0.5 ms: 48.2645 / 57.9525 s; case 3: 28.566 / 38.432 s at all three) */
    CHECK_NEAR(c2.t_break[1], 48.264, h, "case 2 panel 2 break time (s)");
    CHECK_NEAR(c2.t_break[0], 57.952, h, "case 2 panel 1 break time (s)");
    CHECK_NEAR(c3.t_break[1], 28.566, h, "case 3 panel 2 break time (s)");
    CHECK_NEAR(c3.t_break[0], 38.432, h, "case 3 panel 1 break time (s)");
    /* paper §3.4: case 3 fails earlier than case 2 */
    CHECK(first_break(c3) < first_break(c2), "case 3 first break %.3f s before case 2's %.3f s", first_break(c3),
          first_break(c2));
    dCloseODE();
    return fx_check_report();
}
