/* tests/tow/test_tow_cases.c — the paper's behaviour (physics.md §1) with the
 * default geometry and threshold: mean tension, resonance, breaks. */
#include "util.h"

typedef struct result {
    double t_break[2]; /* s, NAN if it did not break */
    double max_tip;    /* m, over both panels while attached */
    double t_mean;     /* N, tension mean over 20-100 s */
} result;

static result run_case(int n, const char *const *sets, double T)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    result r = {{NAN, NAN}, 0, 0};
    test_tow_config(&cfg, n, sets);
    if (fx_tow_build(&tow, &cfg, &err)) { printf("build: %s\n", err.msg); exit(1); }
    double sum = 0;
    long cnt = 0;
    while (tow.w->t < T - 1e-9) {
        fx_world_step(tow.w);
        for (int i = 0; i < tow.npanels; i++)
            if (isnan(fx_modal_break_time(tow.panels, i)) && fabs(fx_modal_tip(tow.panels, i)) > r.max_tip)
                r.max_tip = fabs(fx_modal_tip(tow.panels, i));
        if (tow.w->t >= 20 && tow.w->t <= 100) {
            sum += ((fx_tether *)tow.tether)->tension_b;
            cnt++;
        }
    }
    for (int i = 0; i < tow.npanels; i++) r.t_break[i] = fx_modal_break_time(tow.panels, i);
    r.t_mean = sum / cnt;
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
    const char *const nobreak[] = {"panel.break_q=inf", NULL};
    result c1 = run_case(1, NULL, 200), c2 = run_case(2, NULL, 200), c3 = run_case(3, NULL, 200);
    result c1n = run_case(1, nobreak, 200), c2n = run_case(2, nobreak, 200);
    /* physics.md §1: steady tow tension F (m2 + 100) / (m1 + m2 + 100) = 17.22 N,
     * counting the panels' 100 kg with the debris (our bookkeeping); 1 % */
    CHECK_NEAR(c1.t_mean, 17.22, 0.01 * 17.22, "case 1 mean tension 20-100 s (N)");
    /* physics.md §1 / paper §3.2: case 1 stays well below the threshold */
    CHECK(isnan(c1.t_break[0]) && isnan(c1.t_break[1]), "case 1 never breaks in 200 s");
    /* paper §3.3: resonance; issue 2 asks >= 3x case 1's maximum deflection */
    CHECK(c2n.max_tip >= 3 * c1n.max_tip, "case 2 max tip %.4g m >= 3 x case 1's %.4g m", c2n.max_tip, c1n.max_tip);
    printf("info: max tip without breaking: case 1 %.4g m, case 2 %.4g m (ratio %.1f)\n", c1n.max_tip, c2n.max_tip,
           c2n.max_tip / c1n.max_tip);
    /* paper §3.3: both panels of case 2 break */
    CHECK(!isnan(c2.t_break[0]) && !isnan(c2.t_break[1]), "case 2 breaks both panels");
    /* paper §3.4: case 3 fails earlier than case 2 */
    CHECK(first_break(c3) < first_break(c2), "case 3 first break %.3f s before case 2's %.3f s", first_break(c3),
          first_break(c2));
    printf("info: breaks case 2: panel 1 %.3f s, panel 2 %.3f s; case 3: panel 1 %.3f s, panel 2 %.3f s\n",
           c2.t_break[0], c2.t_break[1], c3.t_break[0], c3.t_break[1]);
    dCloseODE();
    return fx_check_report();
}
