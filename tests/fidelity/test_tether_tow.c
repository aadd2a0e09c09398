/* tests/fidelity/test_tether_tow.c — the implicit chain integrators against
 * the explicit one in a real tow (docs/model.md §1, §3): the tows of cases 1
 * and 2 with a lumped tether of N = 20 segments, 100 s. The reference is the
 * explicit velocity-Verlet chain at h = 1 ms (it resolves the axial modes with
 * sub-steps; its own h = 2 ms run differs from it by < 0.02 % in peak and
 * mean tension and by one step in the break times, docs/verification.md).
 * Backward Euler and generalized-alpha at their world steps must give the
 * same peak tension, mean tension and break times. Dropping a term of an end
 * impulse (the momentum fix-up then hides it) changes the peak by tens of
 * per cent, which the momentum tests cannot see. */
#include "tow.h"
#include "util.h"

typedef struct tow_res { double Tmax, Tmean, tb[2]; int rc; } tow_res;

static tow_res tow(int c, const char *integ, double h)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    char ih[64], hh[64];
    tow_res r = {0, 0, {NAN, NAN}, 0};
    fx_config_init(&cfg, fx_tow_keys, &err);
    for (const char *const *row = fx_tow_case_rows(c); *row; row++) fx_config_assign(&cfg, *row, "test", &err);
    snprintf(ih, sizeof ih, "tether.integrator=%s", integ);
    snprintf(hh, sizeof hh, "run.dt=%.17g", h);
    const char *set[] = {"tether.model=lumped", "tether.segments=20", ih, hh};
    for (int i = 0; i < 4; i++)
        if (fx_config_assign(&cfg, set[i], "test", &err)) { printf("config: %s\n", err.msg); exit(1); }
    if (fx_tow_build(&tow, &cfg, &err)) { printf("tow: %s\n", err.msg); exit(1); }
    int ns = (int)(100.0 / h + 0.5);
    double sum = 0;
    long cnt = 0;
    for (int k = 0; k < ns && !r.rc; k++) {
        r.rc = fx_world_step(tow.w);
        double T = ((const fx_tether *)tow.tether)->tension_b;
        if (!(T <= r.Tmax)) r.Tmax = T; /* NaN sticks */
        if (tow.w->t >= 20 && tow.w->t <= 100) { sum += T; cnt++; }
    }
    CHECK(r.rc == 0, "case %d %s h=%g: 100 s without a numerical error (%s)", c, integ, h, r.rc ? tow.w->err.msg : "");
    for (int i = 0; i < 2; i++) r.tb[i] = fx_modal_break_time(tow.panels, i);
    r.Tmean = sum / cnt;
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return r;
}

/* tolerances (measured, docs/verification.md): generalized-alpha is within
 * 0.06 % of the explicit chain in peak and mean tension and on its break
 * times to a step; backward Euler damps what it does not resolve: 0.4 % in
 * the mean (case 1), 0.05 s in the break times (case 2) */
static void compare(int c, const tow_res *ref, const char *integ, double h, double tol_T, double tol_tb)
{
    tow_res r = tow(c, integ, h);
    char what[96];
    snprintf(what, sizeof what, "case %d %s h=%g vs explicit: peak tension (N)", c, integ, h);
    CHECK_NEAR(r.Tmax, ref->Tmax, tol_T * ref->Tmax, what);
    snprintf(what, sizeof what, "case %d %s h=%g vs explicit: mean tension 20-100 s (N)", c, integ, h);
    CHECK_NEAR(r.Tmean, ref->Tmean, tol_T * ref->Tmean, what);
    for (int i = 0; i < 2; i++) {
        snprintf(what, sizeof what, "case %d %s h=%g vs explicit: panel %d break (s)", c, integ, h, i + 1);
        if (isnan(ref->tb[i])) CHECK(isnan(r.tb[i]), "%s: no break (got %g s)", what, r.tb[i]);
        else CHECK_NEAR(r.tb[i], ref->tb[i], tol_tb, what);
    }
}

int main(void)
{
    dInitODE2(0);
    for (int c = 1; c <= 2; c++) {
        tow_res ref = tow(c, "explicit", 0.001);
        printf("     case %d explicit 1 ms: peak %.4f N, mean %.4f N, breaks %.3f / %.3f s\n", c, ref.Tmax, ref.Tmean,
               ref.tb[0], ref.tb[1]);
        compare(c, &ref, "genalpha", 0.002, 0.002, 0.0041);
        compare(c, &ref, "implicit", 0.002, 0.006, 0.1);
        if (c == 2) compare(c, &ref, "genalpha", 0.005, 0.002, 0.0101);
    }
    dCloseODE();
    return fx_check_report();
}
