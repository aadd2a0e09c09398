/* tests/fidelity/test_tether_limits.c — where the models must agree
 * (docs/model.md §3): the lumped tether tends to the spring as rho -> 0 (tension
 * histories, 1 s moving average, within 1 % RMS on case 1), and the modal
 * (n = 5) and lumped (N = 100) tethers ring at the same first three
 * transverse frequencies (within 2 %) after the same pluck. */
#include "spectrum.h"
#include "tow.h"
#include "util.h"

/* ---- lumped -> spring on the tow of case 1 ---- */

static double *tow_tension(const char *model, double density, double dur, int *n)
{
    fx_config cfg;
    fx_tow tow;
    fx_err err;
    char d[64], m[64];
    fx_config_init(&cfg, fx_tow_keys, &err);
    for (const char *const *r = fx_tow_case_rows(1); *r; r++) fx_config_assign(&cfg, *r, "test", &err);
    snprintf(m, sizeof m, "tether.model=%s", model);
    snprintf(d, sizeof d, "tether.density=%.17g", density);
    fx_config_assign(&cfg, m, "test", &err);
    fx_config_assign(&cfg, d, "test", &err);
    if (fx_tow_build(&tow, &cfg, &err)) { printf("tow: %s\n", err.msg); exit(1); }
    *n = (int)(dur / tow.w->h + 0.5);
    double *T = malloc((size_t)*n * sizeof *T);
    for (int k = 0; k < *n; k++) {
        fx_world_step(tow.w);
        T[k] = ((fx_tether *)tow.tether)->tension_b;
    }
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return T;
}

/* RMS of the difference of the 1 s moving averages, over the RMS of the reference's. */
static double ma_rms_rel(const double *a, const double *ref, int n, int win)
{
    double sa = 0, sr = 0, num = 0, den = 0;
    for (int k = 0; k < n; k++) {
        sa += a[k]; sr += ref[k];
        if (k >= win) { sa -= a[k - win]; sr -= ref[k - win]; }
        if (k < win - 1) continue;
        num += (sa - sr) * (sa - sr) / ((double)win * win);
        den += sr * sr / ((double)win * win);
    }
    return sqrt(num / den);
}

static void to_spring(void)
{
    const double rho0 = 0.01123, dur = 60.0;
    int n, ns;
    double *Ts = tow_tension("spring", rho0, dur, &ns), prev = INFINITY;
    int win = (int)(1.0 / (dur / ns) + 0.5);
    double f[3] = {1.0, 0.1, 0.001};
    for (int i = 0; i < 3; i++) {
        double *Tl = tow_tension("lumped", rho0 * f[i], dur, &n);
        double e = ma_rms_rel(Tl, Ts, n, win);
        printf("     lumped N=20 rho = %g rho0: tension MA RMS difference %.4g\n", f[i], e);
        CHECK(e <= prev * 1.0001, "the difference shrinks with rho (%g after %g)", e, prev);
        prev = e;
        free(Tl);
    }
    /* docs/model.md §3: lumped -> spring as rho -> 0; issue 3 allows 1 % RMS (1 s moving average) */
    CHECK_NEAR(prev, 0, 0.01, "case 1, rho = 1e-3 rho0: RMS(MA(T_lumped) - MA(T_spring)) / RMS(MA(T_spring))");
    free(Ts);
}

/* ---- modal n = 5 vs lumped N = 100: pluck under a fixed tension ---- */

#define T_FIX 17.14 /* N, docs/model.md §1 mean tow tension */

/* A pluck: a triangle of height 2 cm peaking at s = 0.2, in z. */
static void pluck(double s, double out[3], void *ctx)
{
    (void)ctx;
    fx_v3_set(out, 0, 0, 0.02 * (s < 0.2 ? s / 0.2 : (1 - s) / 0.8));
}

/* The first three peaks of the z displacement at s = 0.3 over 120 s. */
static int ring_peaks(const char *model, double f_hz[3])
{
    fx_tether_params p = rig_params(100, 5);
    p.ct = 1558; /* case 2's tether: the explicit chain is cheap */
    p.scheme = FX_LUMPED_EXPLICIT;
    double l = p.l0 + T_FIX / p.ct, dt = 0.01;
    rig r = rig_make(model, &p, 1e12, 1e12, l, 0.002);
    if (!strcmp(model, "modal")) fx_modal_tether_project(r.e, pluck, NULL);
    else
        for (int i = 1; i < 100; i++) {
            double pos[3], v[3] = {0, 0, 0}, eta[3];
            pluck(i / 100.0, eta, NULL);
            fx_v3_set(pos, l * i / 100.0, 0, eta[2]);
            fx_lumped_set_node(r.e, i, pos, v);
        }
    int n = (int)(120.0 / dt), every = (int)(dt / r.w->h + 0.5);
    double *z = malloc((size_t)n * sizeof *z);
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < every; j++) fx_world_step(r.w);
        double q[3];
        if (!strcmp(model, "modal")) fx_modal_tether_eta(r.e, 0.3, q);
        else fx_lumped_node(r.e, 30, q, NULL);
        z[k] = q[2];
    }
    fx_spectrum s;
    fx_err err;
    int np = 0;
    if (fx_spectrum_compute(&s, z, n, dt, &err) == FX_OK) {
        np = fx_spectrum_peaks(&s, 0.1, 0.01, 4.0 / s.t_rec, f_hz, 3);
        fx_spectrum_free(&s);
    }
    free(z);
    rig_free(&r);
    return np;
}

static void modal_vs_lumped(void)
{
    double fm[3] = {0}, fl[3] = {0};
    int nm = ring_peaks("modal", fm), nl = ring_peaks("lumped", fl);
    CHECK(nm == 3 && nl == 3, "three peaks each (modal %d, lumped %d)", nm, nl);
    for (int i = 0; i < 3; i++) {
        char what[80];
        snprintf(what, sizeof what, "f%d: lumped N=100 vs modal n=5 (Hz)", i + 1);
        /* docs/model.md §3: the modal and lumped tethers agree on the first modes; issue 3 allows 2 % */
        CHECK_NEAR(fl[i], fm[i], 0.02 * fm[i], what);
    }
}

int main(void)
{
    dInitODE2(0);
    to_spring();
    modal_vs_lumped();
    dCloseODE();
    return fx_check_report();
}
