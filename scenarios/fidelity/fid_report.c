/* scenarios/fidelity/fid_report.c — the comparison: verdict per model (panel
 * breaks, peak tip deflections), convergence (transverse frequencies from the
 * probe point's spectrum, tension RMS difference from the finest lumped
 * chain), cost; report.md, CSV tables, plots, summary.json, run.cfg. Only the
 * cost columns (wall time) differ between two runs of the same input. */
#include <errno.h>
#include "fid.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"
#include "record.h"
#include "series.h"
#include "spectrum.h"

#define NSTRING 5 /* analytic string frequencies marked */

typedef struct analysis {
    int ref;                  /* index of the reference model (finest lumped, else spring) */
    double t_cmp;             /* s, comparisons run over [0, t_cmp]: up to the reference's first break */
    double T_mean;            /* N, reference tension mean over [0, t_cmp] */
    double f_string[NSTRING]; /* Hz, n/(2 l0) sqrt(T_mean / rho) */
    double f_axial;           /* Hz, sqrt(ct / m_red) / 2 pi: the tether's axial mode with rigid ends */
    double f_pluck[3];        /* Hz, the string's f_1..f_3 in the pluck test (stretched density) */
    double freq[FID_MAX_MODELS][3];  /* Hz, first three transverse peaks at the probe point */
    double rms[FID_MAX_MODELS];      /* RMS(T - T_ref) / RMS(T_ref) over [0, t_cmp] */
    double rms_ma[FID_MAX_MODELS];   /* the same with 1 s moving averages */
    int same[FID_MAX_MODELS];        /* verdict as the reference's */
    int nsame, nok;
} analysis;

static int rows_before(const fid_series *s, double t)
{
    int n = 0;
    while (n < s->nrows && s->col[FC_T][n] <= t + 1e-9) n++;
    return n;
}

static double first_break(const fid_result *r)
{
    double t = INFINITY;
    for (int i = 0; i < 2; i++) if (isfinite(r->break_t[i]) && r->break_t[i] < t) t = r->break_t[i];
    return t;
}

static void pick_reference(const fid_study *st, analysis *a)
{
    a->ref = 0;
    for (int i = 0; i < st->n; i++)
        if (st->r[i].ok && !strcmp(st->m[i].model, "lumped") &&
            (strcmp(st->m[a->ref].model, "lumped") || st->m[i].size > st->m[a->ref].size)) a->ref = i;
    const fid_series *s = &st->s[a->ref];
    double tb = first_break(&st->r[a->ref]), tend = s->nrows ? s->col[FC_T][s->nrows - 1] : 0;
    a->t_cmp = tb < tend ? tb : tend;
}

static int same_verdict(const fid_result *r, const fid_result *ref)
{
    for (int i = 0; i < 2; i++) {
        int b = isfinite(r->break_t[i]), br = isfinite(ref->break_t[i]);
        if (b != br) return 0;
        if (b && fabs(r->break_t[i] - ref->break_t[i]) > fmax(1.0, 0.02 * ref->break_t[i])) return 0;
    }
    return r->ok;
}

static void analyse(const fid_study *st, analysis *a)
{
    const fx_config *c = st->cfg;
    memset(a, 0, sizeof *a);
    pick_reference(st, a);
    const fid_series *rs = &st->s[a->ref];
    int nr = rows_before(rs, a->t_cmp), w = (int)(1.0 / fx_cfg_d(c, "run.sample_dt") + 0.5);
    for (int k = 0; k < nr; k++) a->T_mean += rs->col[FC_TENSION][k] / nr;
    double rho = fx_cfg_d(c, "tether.density"), l0 = fx_cfg_d(c, "tether.l0"), Tp = fid_pluck_tension(c);
    for (int n = 1; n <= NSTRING; n++) a->f_string[n - 1] = n / (2 * l0) * sqrt(a->T_mean / rho);
    for (int n = 1; n <= 3; n++) a->f_pluck[n - 1] = n / (2 * l0) * sqrt(Tp * (l0 + Tp / fx_cfg_d(c, "tether.ct")) / (rho * l0));
    double m1 = fx_cfg_d(c, "tug.mass"), m2 = fx_cfg_d(c, "debris.mass");
    a->f_axial = sqrt(fx_cfg_d(c, "tether.ct") * (m1 + m2) / (m1 * m2)) / (2 * M_PI);
    for (int i = 0; i < st->n; i++) {
        const fid_series *s = &st->s[i];
        int n = rows_before(s, a->t_cmp);
        if (n > nr) n = nr;
        a->rms[i] = st->r[i].ok ? fx_rms_rel(s->col[FC_TENSION], rs->col[FC_TENSION], n, 1) : NAN;
        a->rms_ma[i] = st->r[i].ok ? fx_rms_rel(s->col[FC_TENSION], rs->col[FC_TENSION], n, w) : NAN;
        for (int j = 0; j < 3; j++) a->freq[i][j] = st->r[i].pluck_f[j];
        a->same[i] = same_verdict(&st->r[i], &st->r[a->ref]);
        a->nsame += a->same[i];
        a->nok += st->r[i].ok;
    }
}

/* ---- plots ---- */

static int finest(const fid_study *st, const char *model)
{
    int b = -1;
    for (int i = 0; i < st->n; i++)
        if (st->r[i].ok && !strcmp(st->m[i].model, model) && (b < 0 || st->m[i].size > st->m[b].size)) b = i;
    return b;
}

static void line(fx_plot *p, int idx, const fid_study *st, int i, int col, double t0, double t1, int color)
{
    const fid_series *s = &st->s[i];
    int a = 0, b = 0;
    while (a < s->nrows && s->col[FC_T][a] < t0) a++;
    b = a;
    while (b < s->nrows && s->col[FC_T][b] <= t1) b++;
    if (b - a > 1) fx_plot_series(p, idx, s->col[FC_T] + a, s->col[col] + a, b - a, st->m[i].label, color, FX_PLOT_SOLID);
}

static int plot_tension(const fid_study *st, const analysis *a, fx_err *err)
{
    fx_plot *p = fx_plot_new(1400, 900, 2, 1);
    double tend = st->s[a->ref].nrows ? st->s[a->ref].col[FC_T][st->s[a->ref].nrows - 1] : 0;
    double z0 = 0.5 * a->t_cmp, z1 = z0 + 5.0;
    char title[128];
    fx_plot_panel(p, 0, "tension at the tug end: spring, finest lumped, finest modal", "t, s", "T, N");
    int sel[3] = {0, finest(st, "lumped"), finest(st, "modal")};
    for (int k = 0; k < 3; k++) if (sel[k] >= 0) line(p, 0, st, sel[k], FC_TENSION, 0, tend, k);
    snprintf(title, sizeof title, "zoom %.1f - %.1f s, every model", z0, z1);
    fx_plot_panel(p, 1, title, "t, s", "T, N");
    for (int i = 0; i < st->n; i++) if (st->r[i].ok) line(p, 1, st, i, FC_TENSION, z0, z1, -1);
    return fx_plot_save_in(p, st->dir, "tension.png", err);
}

static int plot_midspan(const fid_study *st, const analysis *a, fx_err *err)
{
    fx_plot *p = fx_plot_new(1400, 900, 2, 1);
    double tend = a->t_cmp;
    fx_plot_panel(p, 0, "mid-span transverse displacement (z) from the chord: lumped", "t, s", "m");
    fx_plot_panel(p, 1, "mid-span transverse displacement (z) from the chord: modal", "t, s", "m");
    for (int i = 0; i < st->n; i++) {
        if (!st->r[i].ok || !strcmp(st->m[i].model, "spring")) continue;
        line(p, strcmp(st->m[i].model, "lumped") ? 1 : 0, st, i, FC_MID_Z, 0, tend, -1);
    }
    return fx_plot_save_in(p, st->dir, "midspan.png", err);
}

static void spectrum_line(fx_plot *p, int idx, const fid_study *st, int i, int col, double tmax, double fmax, int color)
{
    const fid_series *s = &st->s[i];
    int n = rows_before(s, tmax);
    fx_spectrum sp;
    fx_err err;
    if (n < 64) return;
    double dt = (s->col[FC_T][n - 1] - s->col[FC_T][0]) / (n - 1);
    if (fx_spectrum_compute(&sp, s->col[col], n, dt, &err)) return;
    int nb = (int)(fmax / sp.df);
    if (nb > sp.n) nb = sp.n;
    double *f = malloc((size_t)nb * sizeof *f);
    if (f) {
        for (int k = 0; k < nb; k++) f[k] = k * sp.df;
        fx_plot_series(p, idx, f + 1, sp.amp + 1, nb - 1, st->m[i].label, color, FX_PLOT_SOLID);
        free(f);
    }
    fx_spectrum_free(&sp);
}

static int plot_spectra(const fid_study *st, const analysis *a, fx_err *err)
{
    fx_plot *p = fx_plot_new(1400, 900, 2, 1);
    double fmax = 1.5 * a->f_string[NSTRING - 1];
    char lab[64];
    fx_plot_panel(p, 0, "spectrum of the tension at the tug end (before the first break)", "f, Hz", "amplitude, N");
    fx_plot_panel(p, 1, "spectrum of the transverse displacement at s = 0.3 (before the first break)", "f, Hz", "amplitude, m");
    for (int k = 0; k < 2; k++) fx_plot_logy(p, k, 1);
    int sel[4] = {0, finest(st, "lumped"), finest(st, "modal"), -1};
    for (int i = 0; i < st->n; i++) /* a coarse chain too */
        if (st->r[i].ok && !strcmp(st->m[i].model, "lumped") && sel[3] < 0) sel[3] = i;
    for (int k = 0; k < 3; k++) if (sel[k] >= 0) spectrum_line(p, 0, st, sel[k], FC_TENSION, a->t_cmp, fmax, k);
    for (int k = 1; k < 4; k++) if (sel[k] >= 0 && (k < 3 || sel[3] != sel[1])) spectrum_line(p, 1, st, sel[k], FC_PROBE_Z, a->t_cmp, fmax, k);
    for (int n = 0; n < NSTRING; n++) {
        snprintf(lab, sizeof lab, "string f_n = n c / 2 l0 at mean T = %.2f N", a->T_mean);
        fx_plot_vline(p, 1, a->f_string[n], n == 0 ? lab : NULL);
        fx_plot_vline(p, 0, a->f_string[n], NULL);
    }
    fx_plot_vline(p, 0, a->f_axial, "tether axial mode sqrt(ct/m_red)");
    return fx_plot_save_in(p, st->dir, "spectra.png", err);
}

/* x: N or n of the models of one kind; y from a per-model value */
static void kind_series(fx_plot *p, int idx, const fid_study *st, const char *model, const double *y, const char *label, int color)
{
    double xs[FID_MAX_MODELS], ys[FID_MAX_MODELS];
    int k = 0;
    for (int i = 0; i < st->n; i++)
        if (!strcmp(st->m[i].model, model) && st->r[i].ok) { xs[k] = st->m[i].size; ys[k] = y[i]; k++; }
    if (k) fx_plot_series(p, idx, xs, ys, k, label, color, FX_PLOT_SOLID);
    if (k) fx_plot_series(p, idx, xs, ys, k, NULL, color, FX_PLOT_DOTS);
}

static int plot_convergence(const fid_study *st, const analysis *a, fx_err *err)
{
    fx_plot *p = fx_plot_new(1400, 1000, 2, 2);
    const char *kinds[2] = {"lumped", "modal"}, *xl[2] = {"segments N", "modes n"};
    char t[96], lab[32];
    for (int c = 0; c < 2; c++) {
        snprintf(t, sizeof t, "%s: pluck test, first three transverse frequencies", kinds[c]);
        fx_plot_panel(p, c, t, xl[c], "f, Hz");
        fx_plot_logx(p, c, 1);
        for (int j = 0; j < 3; j++) {
            double y[FID_MAX_MODELS];
            for (int i = 0; i < st->n; i++) y[i] = a->freq[i][j];
            snprintf(lab, sizeof lab, "f%d", j + 1);
            kind_series(p, c, st, kinds[c], y, lab, j);
            fx_plot_hline(p, c, a->f_pluck[j], j ? NULL : "string n c / 2l");
        }
        snprintf(t, sizeof t, "%s: tension RMS difference from %s", kinds[c], st->m[a->ref].label);
        fx_plot_panel(p, 2 + c, t, xl[c], "RMS(T - T_ref) / RMS(T_ref)");
        fx_plot_logx(p, 2 + c, 1);
        fx_plot_logy(p, 2 + c, 1);
        kind_series(p, 2 + c, st, kinds[c], a->rms, "raw", 0);
        kind_series(p, 2 + c, st, kinds[c], a->rms_ma, "1 s moving average", 1);
        if (a->rms[0] > 0) fx_plot_hline(p, 2 + c, a->rms[0], "spring");
    }
    return fx_plot_save_in(p, st->dir, "convergence.png", err);
}

static int plot_cost(const fid_study *st, fx_err *err)
{
    fx_plot *p = fx_plot_new(1400, 500, 1, 2);
    const char *kinds[2] = {"lumped", "modal"}, *xl[2] = {"segments N", "modes n"};
    double y[FID_MAX_MODELS];
    for (int i = 0; i < st->n; i++) y[i] = st->r[i].wall_s;
    for (int c = 0; c < 2; c++) {
        char t[64];
        snprintf(t, sizeof t, "%s: wall time of the run", kinds[c]);
        fx_plot_panel(p, c, t, xl[c], "wall, s");
        fx_plot_logx(p, c, 1);
        fx_plot_logy(p, c, 1);
        kind_series(p, c, st, kinds[c], y, "wall s", 0);
        if (st->r[0].ok && st->r[0].wall_s > 0) fx_plot_hline(p, c, st->r[0].wall_s, "spring");
    }
    return fx_plot_save_in(p, st->dir, "cost.png", err);
}

static int plots(const fid_study *st, const analysis *a, fx_err *err)
{
    int rc;
    if ((rc = plot_tension(st, a, err))) return rc;
    if ((rc = plot_midspan(st, a, err))) return rc;
    if ((rc = plot_spectra(st, a, err))) return rc;
    if ((rc = plot_convergence(st, a, err))) return rc;
    return plot_cost(st, err);
}

/* ---- tables ---- */

static void fmt_t(char *b, size_t n, double t) { if (isfinite(t)) snprintf(b, n, "%.3f", t); else snprintf(b, n, "-"); }

static void range_of(const fid_study *st, int panel, double *lo, double *hi, int *nb)
{
    *lo = INFINITY; *hi = -INFINITY; *nb = 0;
    for (int i = 0; i < st->n; i++) {
        double t = st->r[i].break_t[panel];
        if (!st->r[i].ok || !isfinite(t)) continue;
        (*nb)++;
        if (t < *lo) *lo = t;
        if (t > *hi) *hi = t;
    }
}

/* The one sentence: does fidelity change the verdict? */
static void verdict_sentence(const fid_study *st, const analysis *a, char *b, size_t n)
{
    size_t k = 0;
    if (st->workload == FID_FREE) {
        snprintf(b, n, "The free-tether workload has no panels, so there is no verdict to change; "
                       "the massless spring's tension differs from the %s chain's by %.1f %% RMS (%.2f %% as 1 s averages).",
                 st->m[a->ref].label, 100 * a->rms[0], 100 * a->rms_ma[0]);
        return;
    }
    double tip_lo = INFINITY, tip_hi = 0;
    for (int i = 0; i < st->n; i++)
        for (int p = 0; p < 2 && st->r[i].ok; p++) {
            double q = st->r[i].max_tip[p];
            if (q < tip_lo) tip_lo = q;
            if (q > tip_hi) tip_hi = q;
        }
    if (a->nsame == st->n) k += snprintf(b + k, n - k, "No: all %d models give the verdict of the %s chain", st->n, st->m[a->ref].label);
    else k += snprintf(b + k, n - k, "Yes: %d of %d models differ from the %s chain", st->n - a->nsame, st->n, st->m[a->ref].label);
    for (int p = 1; p >= 0 && k < n; p--) {
        double lo, hi;
        int nb;
        range_of(st, p, &lo, &hi, &nb);
        if (nb) k += snprintf(b + k, n - k, "; panel %d breaks in %d of them at %.2f-%.2f s (spread %.2f s)", p + 1, nb, lo, hi, hi - lo);
        else if (k < n) k += snprintf(b + k, n - k, "; panel %d breaks in none", p + 1);
    }
    if (k < n) k += snprintf(b + k, n - k, ", peak tip deflections %.2f-%.2f mm", 1e3 * tip_lo, 1e3 * tip_hi);
    if (k < n && a->nsame == st->n) k += snprintf(b + k, n - k, ", so the massless spring is good enough for this case.");
    else if (k < n) {
        k += snprintf(b + k, n - k, " (differing:");
        for (int i = 0; i < st->n && k < n; i++) if (!a->same[i]) k += snprintf(b + k, n - k, " %s", st->m[i].label);
        if (k < n) snprintf(b + k, n - k, ").");
    }
}

static const char *scheme_name(const fid_result *r, const fid_model *m)
{
    if (strcmp(m->model, "lumped")) return "-";
    return r->scheme == FX_LUMPED_IMPLICIT ? "implicit BE" : r->scheme == FX_LUMPED_GENALPHA ? "generalized-alpha" : "explicit VV";
}

static void write_tables(const fid_study *st, const analysis *a, FILE *md)
{
    char path[1200], b1[32], b2[32];
    FILE *v, *c, *k;
    snprintf(path, sizeof path, "%s/verdict.csv", st->dir); v = fopen(path, "w");
    snprintf(path, sizeof path, "%s/convergence.csv", st->dir); c = fopen(path, "w");
    snprintf(path, sizeof path, "%s/cost.csv", st->dir); k = fopen(path, "w");
    if (v) fprintf(v, "model,ok,break1_t,break2_t,max_tip1,max_tip2,tension_max,same_verdict\n");
    if (c) fprintf(c, "model,f1_hz,f2_hz,f3_hz,tension_rms_rel,tension_rms_rel_ma1s\n");
    if (k) fprintf(k, "model,scheme,substeps,wall_s,steps,steps_per_s,real_time_factor\n");
    fprintf(md, "\n## Verdict per model\n\n| model | panel 1 breaks, s | panel 2 breaks, s | peak tip 1, mm | peak tip 2, mm | max T, N | verdict as %s |\n| --- | --- | --- | --- | --- | --- | --- |\n", st->m[a->ref].label);
    for (int i = 0; i < st->n; i++) {
        const fid_result *r = &st->r[i];
        fmt_t(b1, sizeof b1, r->break_t[0]);
        fmt_t(b2, sizeof b2, r->break_t[1]);
        if (!r->ok) fprintf(md, "| %s | failed: %s | | | | | no |\n", st->m[i].label, r->error);
        else fprintf(md, "| %s | %s | %s | %.3f | %.3f | %.2f | %s |\n", st->m[i].label, b1, b2, 1e3 * r->max_tip[0], 1e3 * r->max_tip[1], r->tension_max, a->same[i] ? "same" : "**differs**");
        if (v) fprintf(v, "%s,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n", st->m[i].label, r->ok, r->break_t[0], r->break_t[1], r->max_tip[0], r->max_tip[1], r->tension_max, a->same[i]);
    }
    fprintf(md, "\n## Convergence (over 0 - %.2f s, before the reference's first break)\n\n", a->t_cmp);
    fprintf(md, "Transverse frequencies come from a pluck test of each model (ends fixed at the steady tow tension %.3f N, "
                "a 2 cm triangular pluck at s = 0.2, the spectrum of z at s = 0.3 over 40 s): the string's f_n = n/(2 l) sqrt(T/rho_s) = "
                "%.4f, %.4f, %.4f Hz; the lumped chain's 2 (c N / l) sin(n pi / 2N) / 2 pi tends to them from below. "
                "In the tow itself the tension swings between about 0 and %.0f N, so its transverse spectrum (plots/spectra.png, "
                "marked at the mean tension %.2f N) has no sharp string lines. Tension differences are from %s.\n\n",
            fid_pluck_tension(st->cfg), a->f_pluck[0], a->f_pluck[1], a->f_pluck[2], st->r[a->ref].tension_max, a->T_mean, st->m[a->ref].label);
    fprintf(md, "| model | pluck f1, Hz | f2, Hz | f3, Hz | tension RMS diff. | same, 1 s averages |\n| --- | --- | --- | --- | --- | --- |\n");
    for (int i = 0; i < st->n; i++) {
        fprintf(md, "| %s | %.4f | %.4f | %.4f | %.3g | %.3g |\n", st->m[i].label, a->freq[i][0], a->freq[i][1], a->freq[i][2], a->rms[i], a->rms_ma[i]);
        if (c) fprintf(c, "%s,%.10g,%.10g,%.10g,%.10g,%.10g\n", st->m[i].label, a->freq[i][0], a->freq[i][1], a->freq[i][2], a->rms[i], a->rms_ma[i]);
    }
    fprintf(md, "\n## Cost (%d runs, %d at a time; wall times vary from run to run)\n\n| model | integrator | sub-steps | wall, s | steps/s | real-time factor |\n| --- | --- | --- | --- | --- | --- |\n", st->n, st->jobs);
    for (int i = 0; i < st->n; i++) {
        const fid_result *r = &st->r[i];
        double sps = r->wall_s > 0 ? r->steps / r->wall_s : NAN, rtf = r->wall_s > 0 ? r->t_end / r->wall_s : NAN;
        fprintf(md, "| %s | %s | %d | %.3f | %.0f | %.0f |\n", st->m[i].label, scheme_name(r, &st->m[i]), r->substeps, r->wall_s, sps, rtf);
        if (k) fprintf(k, "%s,%s,%d,%.6g,%.0f,%.6g,%.6g\n", st->m[i].label, scheme_name(r, &st->m[i]), r->substeps, r->wall_s, r->steps, sps, rtf);
    }
    /* a lost table shows in report.md's own check (same disk) */
    if (v) fclose(v);
    if (c) fclose(c);
    if (k) fclose(k);
}

static int write_md(const fid_study *st, const analysis *a, const char *sentence, fx_err *err)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/report.md", st->dir);
    FILE *md = fopen(path, "w");
    if (!md) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    const fx_config *c = st->cfg;
    if (st->workload == FID_FREE)
        fprintf(md, "# Tether fidelity: the free tether (issue 3 workload)\n\n%.0f s, h = %g s, ct = %g N/m, rho = %g kg/m, bow %g m.\n",
                fx_cfg_d(c, "run.duration"), fx_cfg_d(c, "run.dt"), fx_cfg_d(c, "tether.ct"), fx_cfg_d(c, "tether.density"), fx_cfg_d(c, "free.bow"));
    else
        fprintf(md, "# Tether fidelity: tow case %d\n\n%.0f s, h = %g s, ct = %g N/m, rho = %g kg/m, panels %s, break at |q| = %g m.\n",
                fx_cfg_i(c, "case"), fx_cfg_d(c, "run.duration"), fx_cfg_d(c, "run.dt"), fx_cfg_d(c, "tether.ct"),
                fx_cfg_d(c, "tether.density"), fx_cfg_s(c, "panel.mount"), fx_cfg_d(c, "panel.break_q"));
    fprintf(md, "\n**Does fidelity change the verdict?** %s\n", sentence);
    write_tables(st, a, md);
    fprintf(md, "\n## Figures\n\n![tension](plots/tension.png)\n![mid-span](plots/midspan.png)\n![spectra](plots/spectra.png)\n"
                "![convergence](plots/convergence.png)\n![cost](plots/cost.png)\n");
    fprintf(md, "\nReproduce: `flexode-fidelity --config run.cfg`. Time series: runs/<model>.csv; events: runs/<model>_events.csv.\n");
    int bad = fflush(md) != 0 || ferror(md);
    int e = errno;
    if (fclose(md) != 0 && !bad) { bad = 1; e = errno; }
    return bad ? fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(e)) : FX_OK;
}

static int write_summary(const fid_study *st, const analysis *a, const char *sentence, fx_err *err)
{
    char path[1200];
    cJSON *s = fx_summary_new("fidelity", st->cfg);
    int nok = 0;
    for (int i = 0; i < st->n; i++) nok += st->r[i].ok;
    cJSON_AddStringToObject(s, "status", fx_signal_caught() ? "interrupted" : nok == st->n ? "ok" : "failed");
    cJSON_AddStringToObject(s, "verdict", sentence);
    cJSON_AddStringToObject(s, "reference", st->m[a->ref].label);
    cJSON_AddBoolToObject(s, "fidelity_changes_verdict", a->nsame != st->n);
    cJSON *ms = cJSON_AddArrayToObject(s, "models");
    for (int i = 0; i < st->n; i++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "model", st->m[i].label);
        cJSON_AddBoolToObject(o, "ok", st->r[i].ok);
        cJSON *br = cJSON_AddArrayToObject(o, "panel_break_t");
        for (int p = 0; p < 2; p++)
            cJSON_AddItemToArray(br, isfinite(st->r[i].break_t[p]) ? cJSON_CreateNumber(st->r[i].break_t[p]) : cJSON_CreateNull());
        fx_json_num(o, "tension_rms_rel", a->rms[i]);
        fx_json_num(o, "wall_s", st->r[i].wall_s);
        cJSON_AddItemToArray(ms, o);
    }
    cJSON_AddNumberToObject(s, "wall_s", st->wall_total);
    int rc = fx_summary_write(s, fx_path(path, sizeof path, st->dir, "summary.json"), err);
    cJSON_Delete(s);
    if (rc) return rc;
    return fx_config_write(st->cfg, fx_path(path, sizeof path, st->dir, "run.cfg"),
                           "# flexode-fidelity: the complete effective configuration.\n"
                           "# Rerun with: flexode-fidelity --config run.cfg\n", err);
}

int fid_report(fid_study *st, fx_err *err)
{
    int rc = FX_OK;
    for (int i = 0; i < st->n && !rc; i++) {
        if (fid_read_result(st->dir, &st->m[i], &st->r[i])) snprintf(st->r[i].error, sizeof st->r[i].error, "no result");
        if (fid_read_series(st->dir, &st->m[i], &st->s[i], err)) st->r[i].ok = 0;
    }
    static analysis a;
    char sentence[1024];
    analyse(st, &a);
    verdict_sentence(st, &a, sentence, sizeof sentence);
    rc = write_md(st, &a, sentence, err);
    if (!rc) rc = write_summary(st, &a, sentence, err);
    if (!rc) rc = plots(st, &a, err);
    for (int i = 0; i < st->n; i++) fid_series_free(&st->s[i]);
    return rc;
}
