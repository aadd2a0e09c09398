/* tests/fidelity/test_tether_genalpha.c — the generalized-alpha chain
 * (flex/tether_lumped.c) where segments go slack and snap taut: the tows of
 * cases 1 and 2 (docs/model.md §1) with N = 200 segments (tether.integrator =
 * genalpha), 200 s, must end without a numerical error, and what they pull
 * must be right:
 *  - over the first 30 s (the start from l = l0, the first slack phases),
 *    step by step against the explicit chain of the same N at the same step
 *    (velocity Verlet sub-steps resolving the axial modes, the reference of
 *    test_tether_tow): RMS of T_ga - T_ex within 2 % of T_ex's RMS, peaks within
 *    0.3 % (measured: 0.87 % and 0.06 % in case 1, 0.01 % and 0.02 % in case 2; the
 *    largest pointwise difference, 3 % of the peak in case 1, is the explicit
 *    chain's resolved axial waves, which generalized-alpha damps by design);
 *  - the mean tension over 20-100 s within 0.5 % of the closed form
 *    F (m2 + 100) / (m1 + m2 + 100) = 17.222 N (case 1; the tether's 0.56 kg
 *    moves it by 2e-5) — measured 17.244 N (+0.13 %).
 * And the step's two compiled copies (baseline, AVX) agree to the bit
 * (two_copies). */
#include "same_state.h"
#include "tow.h"
#include "util.h"

#define DUR 200.0 /* s, the brief's robustness window */
#define CMP 30.0  /* s, compared with the explicit chain */

static void build_n(fx_tow *tow, fx_config *cfg, int c, const char *integ, int n, double dt)
{
    fx_err err;
    char ih[64], nh[64], dh[64];
    fx_config_init(cfg, fx_tow_keys, &err);
    for (const char *const *r = fx_tow_case_rows(c); *r; r++) fx_config_assign(cfg, *r, "test", &err);
    snprintf(ih, sizeof ih, "tether.integrator=%s", integ);
    snprintf(nh, sizeof nh, "tether.segments=%d", n);
    snprintf(dh, sizeof dh, "tether.dt=%.17g", dt);
    const char *const set[] = {"tether.model=lumped", nh, ih, "run.dt=0.002", dh};
    for (int i = 0; i < 5; i++) fx_config_assign(cfg, set[i], "test", &err);
    if (fx_tow_build(tow, cfg, &err)) { printf("tow: %s\n", err.msg); exit(1); }
}

static void build(fx_tow *tow, fx_config *cfg, int c, const char *integ) { build_n(tow, cfg, c, integ, 200, 0.0); }

/* Every node and body of two tows in the same state to the bit. */
static int same_tow(const fx_tow *a, const fx_tow *b)
{
    int n = fx_lumped_nnodes(a->tether);
    if (n != fx_lumped_nnodes(b->tether) || a->w->nbodies != b->w->nbodies) return 0;
    for (int i = 0; i < n; i++) {
        double pa[3], va[3], pb[3], vb[3];
        fx_lumped_node(a->tether, i, pa, va);
        fx_lumped_node(b->tether, i, pb, vb);
        if (memcmp(pa, pb, sizeof pa) || memcmp(va, vb, sizeof va)) return 0;
    }
    for (int i = 0; i < a->w->nbodies; i++)
        if (!fx_test_same_body(a->w->bodies[i]->id, b->w->bodies[i]->id)) return 0;
    return 1;
}

/* The step's two compiled copies (flex/tether_lumped.c: baseline and AVX)
 * run the same operations in the same order, so they must give the same
 * bits: case 2 (slack phases, both panels break) with N = 50, 60 s,
 * undamped and damped (tether.dt, the damping's branches), stepped with
 * each copy, every node and body compared with memcmp at every step.
 * Negative control: a third tow whose debris starts with one ulp more spin
 * differs at the end (a node moved by one ulp does not: the chain's
 * dissipation forgets it). Without AVX both tows run the baseline copy and the
 * comparison says nothing: reported, not counted. */
static void two_copies(double dt)
{
    fx_config cfg[3];
    fx_tow t[3];
    for (int k = 0; k < 3; k++) build_n(&t[k], &cfg[k], 2, "genalpha", 50, dt);
    int avx = fx_lumped_set_avx(t[0].tether, 1);
    fx_lumped_set_avx(t[1].tether, 0);
    const dReal *om = dBodyGetAngularVel(t[2].debris->id);
    dBodySetAngularVel(t[2].debris->id, nextafter(om[0], INFINITY), om[1], om[2]);
    int rc = 0, same = 1;
    while (t[0].w->t < 60.0 - 1e-9 && !rc) {
        for (int k = 0; k < 3; k++) rc |= fx_world_step(t[k].w);
        same &= same_tow(&t[0], &t[1]);
    }
    CHECK(rc == 0, "two copies, dt = %g: 60 s of case 2 without a numerical error", dt);
    if (avx)
        CHECK(same, "two copies, dt = %g: AVX and baseline steps give every node and body bit for bit at every step", dt);
    else
        printf("     two copies, dt = %g: no AVX on this CPU, both tows ran the baseline copy (not compared)\n", dt);
    CHECK(!same_tow(&t[0], &t[2]), "negative control, dt = %g: one ulp of debris spin at the start shows at 60 s", dt);
    for (int k = 0; k < 3; k++) {
        fx_tow_free(&t[k]);
        fx_config_free(&cfg[k]);
    }
}

static void tow_case(int c)
{
    fx_config cg, ce;
    fx_tow g, x;
    build(&g, &cg, c, "genalpha");
    build(&x, &ce, c, "explicit");
    int rc = 0, rcx = 0, ns = (int)(DUR / g.w->h + 0.5), nc = (int)(CMP / g.w->h + 0.5), nslack = 0;
    double Tmax = 0, Tmax_c = 0, Tmax_x = 0, dmax = 0, sum = 0, s2d = 0, s2x = 0;
    long cnt = 0;
    for (int k = 0; k < ns && !rc; k++) {
        rc = fx_world_step(g.w);
        const fx_tether *t = (const fx_tether *)g.tether;
        if (!(t->tension_b <= Tmax)) Tmax = t->tension_b; /* NaN sticks */
        nslack += t->slack;
        if (g.w->t >= 20 && g.w->t <= 100) { sum += t->tension_b; cnt++; }
        if (k < nc && !rcx) {
            rcx = fx_world_step(x.w);
            double Tx = ((const fx_tether *)x.tether)->tension_b, d = fabs(t->tension_b - Tx);
            if (!(d <= dmax)) dmax = d;
            s2d += d * d;
            s2x += Tx * Tx;
            if (!(t->tension_b <= Tmax_c)) Tmax_c = t->tension_b;
            if (!(Tx <= Tmax_x)) Tmax_x = Tx;
        }
    }
    CHECK(rc == 0 && rcx == 0, "case %d: %g s without a numerical error (%s%s)", c, DUR, rc ? g.w->err.msg : "",
          rcx ? x.w->err.msg : "");
    CHECK(fx_lumped_scheme(g.tether) == FX_LUMPED_GENALPHA, "case %d: tether.integrator=genalpha is used", c);
    char what[96];
    snprintf(what, sizeof what, "case %d: 0-30 s RMS(T_genalpha - T_explicit) / RMS(T_explicit)", c);
    CHECK_NEAR(sqrt(s2d / s2x), 0, 0.02, what);
    printf("     case %d: 0-30 s max |T_genalpha - T_explicit| %.4g N (%.3g of the peak: the explicit chain's axial waves)\n", c,
           dmax, dmax / Tmax_x);
    snprintf(what, sizeof what, "case %d: 0-30 s peak tension vs explicit (N)", c);
    CHECK_NEAR(Tmax_c, Tmax_x, 0.003 * Tmax_x, what);
    if (c == 1) CHECK_NEAR(sum / cnt, 20.0 * 3100 / 3600, 0.005 * 17.2222, "case 1: mean tension 20-100 s vs closed form (N)");
    /* docs/model.md §1: a snap is bounded by the start's 2x steady pull; 10x is a blow-up */
    CHECK(Tmax < 172.0, "case %d: peak tension %g N < 172 N over 200 s", c, Tmax);
    printf("     case %d: peak tension %.3f N over 200 s, %d steps slack\n", c, Tmax, nslack);
    fx_tow_free(&g);
    fx_tow_free(&x);
    fx_config_free(&cg);
    fx_config_free(&ce);
}

int main(void)
{
    dInitODE2(0);
    tow_case(1);
    tow_case(2);
    two_copies(0.0);
    two_copies(0.5);
    dCloseODE();
    return fx_check_report();
}
