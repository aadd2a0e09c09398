/* tests/shaper/test_shaper.c — input shaping (docs/shaping.md):
 *  1. the designs' closed forms (docs/shaping.md §2) and the exact step mean;
 *  2. two point masses on a spring (no panels): after a ZV-shaped step the
 *     tension's residual oscillation is < 1e-3 of the unshaped step's, whose
 *     amplitude is the closed form F m2/(m1 + m2) (docs/shaping.md §1);
 *  3. the same on the tow's bodies, panels off, at the tow's 2 ms step;
 *  4. ZV and ZVD residual vibration against the ratio r of actual to design
 *     frequency: the simulated two-mass system follows Singer & Seering's
 *     undamped curves |cos(pi r/2)| and cos^2(pi r/2) within 1 %
 *     (docs/shaping.md §2) at r = 0.7, 0.85, 1.15, 1.3;
 *  5. case 2 (docs/model.md §1) with the ZV shaper keeps both panels over
 *     200 s; the unshaped case 2 breaks both (negative control);
 *  6. the tether's own mass shifts the axial frequency by the Rayleigh
 *     quotient (docs/shaping.md §6): lumped -1.26e-4, modal 0. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "flex.h"
#include "shaper.h"
#include "tow.h"

/* ---- 1. designs ---- */
static void designs(void)
{
    fx_shaper s;
    fx_err err;
    double w = 2.0, z = 0.1, wd = w * sqrt(1 - z * z), K = exp(-z * M_PI / sqrt(1 - z * z));
    fx_shaper_zv(&s, w, z, &err);
    /* docs/shaping.md §2: ZV A = (1, K)/(1 + K) at (0, pi/w_d) */
    CHECK_NEAR(s.amp[0], 1 / (1 + K), 1e-14, "ZV A1 (zeta 0.1)");
    CHECK_NEAR(s.amp[1], K / (1 + K), 1e-14, "ZV A2 (zeta 0.1)");
    CHECK_NEAR(s.tau[1], M_PI / wd, 1e-14, "ZV t2 = pi/w_d (s)");
    CHECK_NEAR(s.duration, M_PI / wd, 1e-14, "ZV duration (s)");
    /* the design cancels its own mode exactly, damped or not */
    CHECK_NEAR(fx_shaper_residual(&s, w, z), 0, 1e-14, "ZV residual at design");
    fx_shaper_zvd(&s, w, z, &err);
    CHECK_NEAR(s.amp[1], 2 * K / ((1 + K) * (1 + K)), 1e-14, "ZVD A2 = 2K/(1+K)^2");
    CHECK_NEAR(s.tau[2], 2 * M_PI / wd, 1e-14, "ZVD t3 = 2 pi/w_d (s)");
    CHECK_NEAR(fx_shaper_residual(&s, w, z), 0, 1e-14, "ZVD residual at design");
    /* EI undamped (Singhose, Seering & Singer): ((1+V)/4, (1-V)/2, (1+V)/4), V at design */
    fx_shaper_ei(&s, w, 0, 0.05, &err);
    CHECK_NEAR(s.amp[0], 1.05 / 4, 1e-14, "EI A1 = (1+V)/4");
    CHECK_NEAR(s.amp[1], 0.95 / 2, 1e-14, "EI A2 = (1-V)/2");
    CHECK_NEAR(fx_shaper_residual(&s, w, 0), 0.05, 1e-14, "EI residual at design = V");
    /* undamped closed forms of the sensitivity curves (docs/shaping.md §2) */
    fx_shaper zv, zvd, rp;
    fx_shaper_zv(&zv, 1, 0, &err);
    fx_shaper_zvd(&zvd, 1, 0, &err);
    fx_shaper_ramp(&rp, 7, &err);
    double worst = 0;
    for (double r = 0.5; r <= 1.5; r += 0.05) {
        double c = cos(M_PI * r / 2);
        worst = fmax(worst, fabs(fx_shaper_residual(&zv, r, 0) - fabs(c)));
        worst = fmax(worst, fabs(fx_shaper_residual(&zvd, r, 0) - c * c));
        worst = fmax(worst, fabs(fx_shaper_residual(&rp, r, 0) - fabs(sin(3.5 * r) / (3.5 * r))));
    }
    CHECK_NEAR(worst, 0, 1e-14, "residual vs |cos|, cos^2, |sinc| r 0.5-1.5");
    /* a profile 0 -> 1 linearly over 7 s is the ramp: same residual */
    fx_shaper pf;
    fx_shaper_profile(&pf, (const double[]){0, 7}, (const double[]){0, 1}, 2, &err);
    CHECK_NEAR(fx_shaper_residual(&pf, 1.3, 0.02), fx_shaper_residual(&rp, 1.3, 0.02), 1e-14, "profile = ramp, residual");
    /* the step mean is the exact integral: over [0, 10] of a ZV burn on [0, 5)
     * with dT = pi: s = 1/2 on [0, pi), 1 on [pi, 5), 1/2 on [5, 5 + pi), 0 after */
    fx_shaper_zv(&s, 1, 0, &err);
    CHECK_NEAR(fx_shaper_scale_mean(&s, 0, 5, 0, 10) * 10, 0.5 * M_PI + (5 - M_PI) + 0.5 * M_PI, 1e-13,
               "ZV burn integral (N s per N)");
    /* ramp 2 s on a burn [1, 9): integral = burn length (rise and fall cancel) */
    fx_shaper_ramp(&rp, 2, &err);
    CHECK_NEAR(fx_shaper_scale_mean(&rp, 1, 9, 0, 20) * 20, 8.0, 1e-13, "ramp burn integral = 8 s");
    /* delay = integral of 1 - g: ZV dT/2 (docs/shaping.md §3) */
    CHECK_NEAR(fx_shaper_delay(&s), 0.5 * M_PI, 1e-15, "ZV delay dT/2 (s)");
    CHECK(fx_shaper_scale_mean(&s, 0, INFINITY, 100, 100.002) == 1.0, "steady burn scale exactly 1");
    CHECK(fx_shaper_profile_parse(&pf, "k", "0,0 1,1.5", &err) == FX_EINPUT, "profile value 1.5 rejected: %s", err.msg);
    CHECK(fx_shaper_profile_parse(&pf, "k", "0,0 2,0.5 4,1", &err) == FX_OK && pf.n == 3, "profile parses 3 points");
    CHECK_NEAR(fx_shaper_scale(&pf, 10, INFINITY, 13), 0.75, 1e-15, "profile interpolates 0.75 at 3 s");
    /* the sweeper's shaped cosine ramp (docs/shaping.md §7): ZV at w = 1 (dT = pi)
     * on a 10 s ramp, c(x) = (1 - cos pi x)/2: at tau = 3 < pi only the first
     * half has acted, c(0.3)/2; at 5 both, (c(0.5) + c((5 - pi)/10))/2; 1 from 10 + pi on */
    fx_shaper_zv(&s, 1, 0, &err);
#define COSR(x) (0.5 * (1 - cos(M_PI * (x))))
    CHECK_NEAR(fx_shaper_cosine_ramp(&s, 10, 3), 0.5 * COSR(0.3), 1e-15, "ZV cosine ramp at 3 s");
    CHECK_NEAR(fx_shaper_cosine_ramp(&s, 10, 5), 0.5 * (COSR(0.5) + COSR((5 - M_PI) / 10)), 1e-15, "ZV cosine ramp at 5 s");
    CHECK(fx_shaper_cosine_ramp(&s, 10, 10 + M_PI) == 1.0, "ZV cosine ramp is 1 from T + dT on");
    fx_shaper_none(&s);
    CHECK_NEAR(fx_shaper_cosine_ramp(&s, 10, 5), 0.5, 1e-15, "plain cosine ramp at T/2");
}

/* ---- 2-4. shaped steps on two masses joined by a spring ---- */
typedef struct twomass {
    fx_world *w;
    fx_tether *th;
} twomass;

/* debris m2 at 0, tug m1 at l0 along x pulled along +x by F from t = 0, l = l0 */
static twomass twomass_model(const char *model, double m1, double m2, double ct, double F, double h, const fx_shaper *sh)
{
    twomass s;
    fx_err err;
    s.w = fx_world_create(h);
    fx_body_def d = fx_body_def_default();
    d.name = "debris"; d.mass = m2; d.inertia[0] = d.inertia[4] = d.inertia[8] = 1;
    fx_body *a = fx_world_add_body(s.w, &d, &err);
    d.name = "tug"; d.mass = m1; d.pos_w[0] = 50;
    fx_body *b = fx_world_add_body(s.w, &d, &err);
    /* docs/model.md §1: the tether's 0.01123 kg/m; 20 segments for the lumped chain */
    fx_tether_params tp = {.l0 = 50, .ct = ct, .density = 0.01123, .segments = 20, .modes = 5};
    double o[3] = {0, 0, 0};
    fx_elem *e = fx_tether_create(model, &tp, a, o, b, o, &err);
    if (!e) { printf("tether: %s\n", err.msg); exit(1); }
    fx_world_add_elem(s.w, e, &err);
    s.th = (fx_tether *)e;
    fx_thruster t = {.body = b, .frame = FX_FRAME_WORLD, .force = {F, 0, 0}, .t_on = 0, .t_off = INFINITY};
    snprintf(t.name, sizeof t.name, "tug");
    t.shaper = sh && sh->kind != FX_SHAPER_NONE ? sh : NULL;
    fx_world_add_thruster(s.w, &t);
    return s;
}

static twomass twomass_new(double m1, double m2, double ct, double F, double h, const fx_shaper *sh)
{
    return twomass_model("spring", m1, m2, ct, F, h, sh);
}

/* Axial frequency (rad/s) from the upward crossings of the bodies' separation
 * through its mean, unshaped step, over [5, t1] s (the separation, not the
 * tension at the tug: the chain's own fast modes ripple the end tension and
 * jitter its crossings by ~5e-6 of w). */
static double axial_freq(const char *model, double m1, double m2, double ct, double t1, double h)
{
    twomass s = twomass_model(model, m1, m2, ct, 20, h, NULL);
    int n = (int)(t1 / h) + 2, k = 0;
    double *T = malloc((size_t)n * sizeof *T), *t = malloc((size_t)n * sizeof *t), mean = 0;
    while (s.w->t < t1 - 1e-12 && k < n) {
        fx_world_step(s.w);
        t[k] = s.w->t;
        T[k] = dBodyGetPosition(s.th->b->id)[0] - dBodyGetPosition(s.th->a->id)[0];
        mean += T[k++];
    }
    mean /= k;
    double first = NAN, last = NAN;
    int cross = 0;
    for (int i = 1; i < k; i++)
        if (t[i] > 5 && T[i - 1] < mean && T[i] >= mean) {
            double tc = t[i - 1] + (t[i] - t[i - 1]) * (mean - T[i - 1]) / (T[i] - T[i - 1]);
            if (isnan(first)) first = tc;
            last = tc;
            cross++;
        }
    free(T);
    free(t);
    fx_world_destroy(s.w);
    return 2 * M_PI * (cross - 1) / (last - first);
}

/* 6. docs/shaping.md §6: the tether's own mass m_t lowers the axial frequency
 * by the Rayleigh quotient of the two-mass mode (u1 = m2 at the tug, u2 = -m1
 * at the debris, linear along the tether): dw/w = -(1/2) KE_t / KE_bodies with
 * the chain's nodes (m_t/N each at i/N, i = 1..N-1) for the lumped model; the
 * modal model's axial spring is massless: no shift. */
static void tether_mass_shift(void)
{
    double m1 = 500, m2 = 3000, ct = 1558, mt = 0.01123 * 50, u1 = m2, u2 = -m1, ke = 0;
    int N = 20;
    for (int i = 1; i < N; i++) {
        double u = u1 + (u2 - u1) * i / N;
        ke += mt / N * u * u;
    }
    double want = -0.5 * ke / (m1 * u1 * u1 + m2 * u2 * u2); /* -1.2605e-4 */
    double ws = axial_freq("spring", m1, m2, ct, 65, 1e-3), wl = axial_freq("lumped", m1, m2, ct, 65, 1e-3),
           wm = axial_freq("modal", m1, m2, ct, 65, 1e-3);
    /* the spring itself: the closed form of §1 (to the step's (w h)^2/24 = 1.5e-7) */
    CHECK_NEAR(ws, sqrt(ct * (m1 + m2) / (m1 * m2)), 1e-6 * ws, "spring axial frequency (rad/s)");
    /* 3 % of the shift: the step's own frequency error cancels in the ratio;
     * the quotient bounds w from above, and h = 2, 1, 0.5, 0.25 ms measure
     * -1.268, -1.276, -1.284, -1.282e-4 (1-2 % beyond it) */
    CHECK_NEAR(wl / ws - 1, want, 0.03 * fabs(want), "lumped/spring - 1 (Rayleigh, 20 nodes)");
    CHECK_NEAR(wm / ws - 1, 0, 0.03 * fabs(want), "modal/spring - 1 (massless axial)");
}

/* Half the peak-to-peak tension over [t0, t1] (the residual oscillation's amplitude). */
static double tension_amp(fx_world *w, const fx_tether *th, double t0, double t1)
{
    double lo = INFINITY, hi = -INFINITY;
    while (w->t < t1 - 1e-12) {
        if (fx_world_step(w)) return NAN;
        if (w->t < t0) continue;
        lo = fmin(lo, th->tension_b);
        hi = fmax(hi, th->tension_b);
    }
    return 0.5 * (hi - lo);
}

static void two_mass(void)
{
    /* the tow's numbers (docs/model.md §1): m1 500, m2' 3100 kg, ct 1558 N/m, F 20 N */
    double m1 = 500, m2 = 3100, ct = 1558, F = 20, w = sqrt(ct * (m1 + m2) / (m1 * m2)), P = 2 * M_PI / w;
    double Tm = F * m2 / (m1 + m2); /* docs/shaping.md §1: T(t) = Tm (1 - cos w t) unshaped */
    fx_shaper zv, zvd;
    fx_err err;
    fx_shaper_zv(&zv, w, 0, &err);
    twomass u = twomass_new(m1, m2, ct, F, 1e-3, NULL);
    double a0 = tension_amp(u.w, u.th, 0, 10 * P);
    /* the unshaped step's amplitude: the closed form Tm, to the sampling of the peak */
    CHECK_NEAR(a0, Tm, 1e-4 * Tm, "unshaped step tension amplitude (N)");
    fx_world_destroy(u.w);
    twomass s = twomass_new(m1, m2, ct, F, 1e-3, &zv);
    double a1 = tension_amp(s.w, s.th, zv.duration + 1e-9, zv.duration + 10 * P);
    printf("info: ZV residual / unshaped = %.3g (h = 1 ms)\n", a1 / Tm);
    CHECK(a1 < 1e-3 * Tm, "ZV residual %.3g N < 1e-3 x unshaped %.4g N", a1, Tm);
    fx_world_destroy(s.w);

    /* bookkeeping: a ZV-shaped burn on [0, 5.3) s delivers F x 5.3 N s (the
     * shaped step up and down add up to the burn's length, docs/shaping.md §1),
     * and the bodies' momentum gains exactly the thruster's impulse */
    fx_shaper_zv(&zv, w, 0, &err);
    twomass b = twomass_new(m1, m2, ct, F, 2e-3, &zv);
    b.w->thrusters[0]->t_off = 5.3;
    while (b.w->t < 12 - 1e-9) fx_world_step(b.w);
    double p[3];
    fx_world_momentum(b.w, p);
    CHECK_NEAR(b.w->thrusters[0]->impulse[0], F * 5.3, 1e-11, "ZV burn impulse = F x burn (N s)");
    CHECK_NEAR(p[0], b.w->thrusters[0]->impulse[0], 1e-9, "momentum = thruster impulse (N s)");
    fx_world_destroy(b.w);

    /* 4. sensitivity: design for w / r, run at w. Singer & Seering, undamped:
     * V_ZV = |cos(pi r/2)|, V_ZVD = cos^2(pi r/2); 1 % of the closed form */
    const double ratios[] = {0.7, 0.85, 1.15, 1.3};
    for (int i = 0; i < 4; i++) {
        double r = ratios[i], c = cos(M_PI * r / 2);
        char what[64];
        fx_shaper_zv(&zv, w / r, 0, &err);
        fx_shaper_zvd(&zvd, w / r, 0, &err);
        twomass a = twomass_new(m1, m2, ct, F, 1e-3, &zv);
        double v = tension_amp(a.w, a.th, zv.duration + 1e-9, zv.duration + 6 * P) / Tm;
        snprintf(what, sizeof what, "ZV residual at r = %.2f", r);
        CHECK_NEAR(v, fabs(c), 0.01 * fabs(c), what);
        fx_world_destroy(a.w);
        twomass b = twomass_new(m1, m2, ct, F, 1e-3, &zvd);
        v = tension_amp(b.w, b.th, zvd.duration + 1e-9, zvd.duration + 6 * P) / Tm;
        snprintf(what, sizeof what, "ZVD residual at r = %.2f", r);
        CHECK_NEAR(v, c * c, 0.01 * c * c, what);
        fx_world_destroy(b.w);
    }
}

/* ---- 3. the tow's bodies, panels off, 2 ms ---- */
static double tow_residual(const char *shaper, double *Tm_out)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    fx_config_init(&cfg, fx_tow_keys, &err);
    /* attachment on the bus's x axis, through its centre of mass: the tension
     * then exerts no torque and the axial mode is the two-mass one. With the
     * default (1, 0, 0.3) m the pitch coupling leaves 0.9 % (docs/shaping.md §4). */
    const char *sets[] = {"tether.ct=1558", "panel.count=0", "run.dt=0.002", "tether.attach=1,0,0", NULL, NULL};
    char sh[40];
    snprintf(sh, sizeof sh, "tug.shaper=%s", shaper);
    sets[4] = sh;
    for (int i = 0; sets[i]; i++)
        if (fx_config_assign(&cfg, sets[i], "test", &err)) { printf("config: %s\n", err.msg); exit(1); }
    if (fx_tow_build(&tow, &cfg, &err)) { printf("build: %s\n", err.msg); exit(1); }
    double w = fx_tow_axial_freq(&cfg), P = 2 * M_PI / w, m1 = 500, m2 = 3000;
    *Tm_out = 20 * m2 / (m1 + m2);
    double a = tension_amp(tow.w, (fx_tether *)tow.tether, tow.shaper.duration + 1e-9, tow.shaper.duration + 10 * P);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return a;
}

/* ---- 5. case 2 with and without ZV ---- */
static int case2_breaks(const char *shaper, double *max_tip)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    fx_config_init(&cfg, fx_tow_keys, &err);
    char sh[40];
    snprintf(sh, sizeof sh, "tug.shaper=%s", shaper);
    const char *sets[] = {"case=2", "tether.ct=1558", "panel.mount=fore", sh, NULL};
    for (int i = 0; sets[i]; i++) fx_config_assign(&cfg, sets[i], "test", &err);
    if (fx_tow_build(&tow, &cfg, &err)) { printf("build: %s\n", err.msg); exit(1); }
    *max_tip = 0;
    while (tow.w->t < 200 - 1e-9) {
        fx_world_step(tow.w);
        for (int i = 0; i < tow.npanels; i++)
            if (isnan(fx_modal_break_time(tow.panels, i))) *max_tip = fmax(*max_tip, fabs(fx_modal_tip(tow.panels, i)));
    }
    int n = 0;
    for (int i = 0; i < tow.npanels; i++) n += !isnan(fx_modal_break_time(tow.panels, i));
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return n;
}

int main(void)
{
    dInitODE2(0);
    designs();
    two_mass();
    tether_mass_shift();
    double Tm, a0 = tow_residual("none", &Tm), a1 = tow_residual("zv", &Tm);
    /* the unshaped step on the tow's bodies: amplitude Tm = F m2/(m1 + m2) (docs/shaping.md §1), 1 % */
    CHECK_NEAR(a0, Tm, 0.01 * Tm, "tow, panels off, unshaped amplitude (N)");
    printf("info: tow (panels off, 2 ms) ZV residual / unshaped = %.3g\n", a1 / Tm);
    CHECK(a1 < 1e-3 * Tm, "tow ZV residual %.3g N < 1e-3 x %.4g N", a1, Tm);
    double tip_zv, tip_none;
    int n_zv = case2_breaks("zv", &tip_zv), n_none = case2_breaks("none", &tip_none);
    /* docs/model.md §1: a panel breaks at |tip| > 0.01 m */
    CHECK(n_zv == 0, "case 2 with ZV keeps both panels (max tip %.4g m)", tip_zv);
    CHECK(n_none == 2, "negative control: unshaped case 2 breaks both panels (%d broke)", n_none);
    printf("info: case 2 max tip with ZV %.4g m\n", tip_zv);
    dCloseODE();
    return fx_check_report();
}
