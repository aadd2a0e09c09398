/* tests/fidelity/test_tether_genalpha.c — the generalized-alpha chain
 * (flex/tether_lumped.c) where segments go slack and snap taut: 200 s of the
 * tows of cases 1 and 2 (physics.md §1) with N = 200 segments, chosen by the
 * tow's own key (tether.integrator = genalpha). The run must end without a
 * numerical error and the tension stay finite and physical (momentum:
 * test_tether_conservation). */
#include "tow.h"
#include "util.h"

#define DUR 200.0 /* s, the brief's robustness window */

static void tow_case(int c)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    fx_config_init(&cfg, fx_tow_keys, &err);
    for (const char *const *r = fx_tow_case_rows(c); *r; r++) fx_config_assign(&cfg, *r, "test", &err);
    static const char *const set[] = {"tether.model=lumped", "tether.segments=200", "tether.integrator=genalpha"};
    for (int i = 0; i < 3; i++) fx_config_assign(&cfg, set[i], "test", &err);
    if (fx_tow_build(&tow, &cfg, &err)) { printf("tow: %s\n", err.msg); exit(1); }
    int rc = 0, ns = (int)(DUR / tow.w->h + 0.5), nslack = 0;
    double Tmax = 0;
    for (int k = 0; k < ns && !rc; k++) {
        rc = fx_world_step(tow.w);
        const fx_tether *t = (const fx_tether *)tow.tether;
        if (!(t->tension_b <= Tmax)) Tmax = t->tension_b; /* NaN sticks */
        nslack += t->slack;
    }
    CHECK(rc == 0, "case %d: 200 s without a numerical error (%s)", c, rc ? tow.w->err.msg : "");
    CHECK(fx_lumped_scheme(tow.tether) == FX_LUMPED_GENALPHA, "case %d: tether.integrator=genalpha is used", c);
    /* physics.md §1: the steady tow pulls 17.2 N; the start from l = l0 and
     * the panel resonance swing it between 0 and ~2x that (docs/fidelity.md);
     * 10x is a blow-up, not a snap */
    CHECK(Tmax < 172.0, "case %d: peak tension %g N < 172 N", c, Tmax);
    printf("     case %d: peak tension %.3f N, %d steps slack\n", c, Tmax, nslack);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
}

int main(void)
{
    dInitODE2(0);
    tow_case(1);
    tow_case(2);
    dCloseODE();
    return fx_check_report();
}
