/* scenarios/tow_out.c — flexode-tow's recorders, summary and plots. */
#include "tow_out.h"

#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

static const char *const fixed_cols[] = {"t", "x", "y", "z", "tug_x", "tug_y", "tug_z", "tension", "length", "phi_deg",
                                         "distance", "wx", "wy", "wz"};
static const char *const tail_cols[] = {"energy", "work", "px", "py", "pz"};
#define NFIXED ((int)(sizeof fixed_cols / sizeof *fixed_cols))
#define NTAIL ((int)(sizeof tail_cols / sizeof *tail_cols))

int fx_tow_out_open(fx_tow_out *o, const fx_tow *tow, const fx_config *cfg, const char *dir, fx_err *err)
{
    memset(o, 0, sizeof *o);
    o->tow = tow;
    o->cfg = cfg;
    o->dir = dir;
    char path[1200];
    int rc = fx_config_write(cfg, fx_path(path, sizeof path, dir, "run.cfg"),
                             "# flexode-tow: the complete effective configuration.\n"
                             "# Rerun with: flexode-tow --config run.cfg\n", err);
    if (rc) return rc;
    const char *names[FX_SERIES_MAX_COLS];
    int n = 0, k = 0;
    for (int i = 0; i < NFIXED; i++) names[n++] = fixed_cols[i];
    for (int i = 0; i < tow->npanels; i++) {
        for (int j = 0; j < tow->nmodes; j++) {
            snprintf(o->names[k], sizeof o->names[k], "q%d_%d", i + 1, j + 1);
            names[n++] = o->names[k++];
        }
        snprintf(o->names[k], sizeof o->names[k], "tip%d", i + 1);
        names[n++] = o->names[k++];
    }
    names[n++] = "midspan";
    for (int i = 0; i < NTAIL; i++) names[n++] = tail_cols[i];
    if (tow->shaper.kind != FX_SHAPER_NONE) names[n++] = "thrust"; /* N, |force| over the last step */
    if ((rc = fx_series_open(&o->ts, fx_path(path, sizeof path, dir, "timeseries.csv"), names, n, err))) return rc;
    for (int c = NFIXED; c < NFIXED + k; c++) fx_series_allow_nan(&o->ts, c); /* a broken panel's q and tip */
    return fx_events_open(&o->ev, fx_path(path, sizeof path, dir, "events.csv"), err);
}

int fx_tow_out_sample(fx_tow_out *o, fx_run *r)
{
    const fx_tow *tow = o->tow;
    const fx_tether *th = (const fx_tether *)tow->tether;
    double row[FX_SERIES_MAX_COLS], c[3], tg[3], p[3], zero[3] = {0, 0, 0};
    int n = 0;
    fx_body_point_w(tow->debris, zero, c);
    fx_body_point_w(tow->tug, zero, tg);
    const dReal *om = dBodyGetAngularVel(tow->debris->id);
    double d[3];
    fx_v3_sub(d, tg, c);
    row[n++] = r->w->t;
    for (int k = 0; k < 3; k++) row[n++] = c[k];
    for (int k = 0; k < 3; k++) row[n++] = tg[k];
    row[n++] = th->tension_b;
    row[n++] = th->length;
    row[n++] = fx_tow_phi(tow) * 180.0 / M_PI;
    row[n++] = fx_v3_norm(d);
    for (int k = 0; k < 3; k++) row[n++] = om[k];
    for (int i = 0; i < tow->npanels; i++) {
        int on = isnan(fx_modal_break_time(tow->panels, i));
        for (int j = 0; j < tow->nmodes; j++) row[n++] = on ? fx_modal_q(tow->panels, i, j) : NAN;
        double tip = fx_modal_tip(tow->panels, i);
        row[n++] = on ? tip : NAN;
        if (on && fabs(tip) > o->max_abs_tip[i]) o->max_abs_tip[i] = fabs(tip);
    }
    row[n++] = th->midspan;
    row[n++] = r->energy;
    row[n++] = r->work;
    fx_world_momentum(r->w, p);
    for (int k = 0; k < 3; k++) row[n++] = p[k];
    if (tow->shaper.kind != FX_SHAPER_NONE) row[n++] = fx_v3_norm(tow->thrust->f_w);
    if (th->tension_b > o->tension_max) o->tension_max = th->tension_b;
    fx_err err;
    int rc = fx_series_add(&o->ts, row, &err);
    if (!rc) rc = fx_events_flush(&o->ev, r->w, &err);
    if (rc) r->err = err;
    return rc;
}

double fx_tow_out_mean(const fx_series *s, const char *name, double t0, double t1)
{
    int c = fx_series_col(s, name);
    double sum = 0;
    int n = 0;
    for (int r = 0; c >= 0 && r < s->nrows; r++) {
        double t = s->data[(size_t)r * s->ncols];
        if (t < t0 || t > t1) continue;
        sum += s->data[(size_t)r * s->ncols + c];
        n++;
    }
    return n ? sum / n : NAN;
}

/* ---- plots ---- */

static int plot_deflection(const fx_tow_out *o, fx_err *err)
{
    const fx_tow *tow = o->tow;
    int np = tow->npanels > 0 ? tow->npanels : 1;
    fx_plot *p = fx_plot_new(1200, 420 * np, np, 1);
    double qb = fx_cfg_d(o->cfg, "panel.break_q");
    for (int i = 0; i < tow->npanels; i++) {
        char title[96], name[24], label[32];
        double tb = fx_modal_break_time(tow->panels, i);
        if (isnan(tb)) snprintf(title, sizeof title, "panel %d: tip deflection", i + 1);
        else snprintf(title, sizeof title, "panel %d: tip deflection (breaks at t = %.2f s)", i + 1, tb);
        fx_plot_panel(p, i, title, "t, s", "q, m");
        for (int j = 0; j < tow->nmodes; j++) {
            snprintf(name, sizeof name, "q%d_%d", i + 1, j + 1);
            snprintf(label, sizeof label, "mode %d", j + 1);
            fx_series_plot(p, i, &o->ts, name, label, j + 1, FX_PLOT_SOLID);
        }
        snprintf(name, sizeof name, "tip%d", i + 1);
        fx_series_plot(p, i, &o->ts, name, "total", 0, FX_PLOT_SOLID);
        if (isfinite(qb)) {
            fx_plot_hline(p, i, qb, "break_q");
            fx_plot_hline(p, i, -qb, NULL);
        }
    }
    return fx_plot_save_in(p, o->dir, "deflection.png", err);
}

static int plot_one(const fx_tow_out *o, const char *file, const char *title, const char *col, const char *ylabel,
                    fx_err *err)
{
    fx_plot *p = fx_plot_new(1200, 500, 1, 1);
    fx_plot_panel(p, 0, title, "t, s", ylabel);
    fx_series_plot(p, 0, &o->ts, col, NULL, 0, FX_PLOT_SOLID);
    return fx_plot_save_in(p, o->dir, file, err);
}

static int plot_energy(const fx_tow_out *o, double e0, fx_err *err)
{
    const fx_series *s = &o->ts;
    int ce = fx_series_col(s, "energy"), cw = fx_series_col(s, "work");
    double *t = fx_series_get(s, 0), *e = fx_series_get(s, ce), *wk = fx_series_get(s, cw);
    double *res = malloc((size_t)(s->nrows ? s->nrows : 1) * sizeof *res);
    fx_plot *p = fx_plot_new(1200, 800, 2, 1);
    fx_plot_panel(p, 0, "energy audit: total energy E and thrust work W", "t, s", "J");
    fx_plot_panel(p, 1, "residual E - W - E0 (zero for an exact integration without damping)", "t, s", "J");
    if (t && e && wk && res) {
        for (int r = 0; r < s->nrows; r++) res[r] = e[r] - wk[r] - e0;
        fx_plot_series(p, 0, t, e, s->nrows, "E (rigid + elastic + tether)", 0, FX_PLOT_SOLID);
        fx_plot_series(p, 0, t, wk, s->nrows, "W (thrust work)", 1, FX_PLOT_DASHED);
        fx_plot_series(p, 1, t, res, s->nrows, NULL, 3, FX_PLOT_SOLID);
    }
    free(t); free(e); free(wk); free(res);
    return fx_plot_save_in(p, o->dir, "energy.png", err);
}

/* The paper's Figs. 4-6 on one page: q1, q2, T and phi. */
static int plot_overview(const fx_tow_out *o, fx_err *err)
{
    char title[160];
    int shaped = o->tow->shaper.kind != FX_SHAPER_NONE;
    fx_plot *p = shaped ? fx_plot_new(1400, 1300, 3, 2) : fx_plot_new(1400, 900, 2, 2);
    snprintf(title, sizeof title, "case %d: panel tip deflections", fx_cfg_i(o->cfg, "case"));
    fx_plot_panel(p, 0, title, "t, s", "q, m");
    fx_series_plot(p, 0, &o->ts, "tip1", "q1 (panel 1)", 0, FX_PLOT_SOLID);
    fx_series_plot(p, 0, &o->ts, "tip2", "q2 (panel 2)", 1, FX_PLOT_SOLID);
    double qb = fx_cfg_d(o->cfg, "panel.break_q");
    if (isfinite(qb)) { fx_plot_hline(p, 0, qb, "|q_b|"); fx_plot_hline(p, 0, -qb, NULL); }
    fx_plot_panel(p, 1, "tether tension T", "t, s", "T, N");
    fx_series_plot(p, 1, &o->ts, "tension", NULL, 2, FX_PLOT_SOLID);
    fx_plot_panel(p, 2, "angle phi between tether and debris x axis", "t, s", "phi, deg");
    fx_series_plot(p, 2, &o->ts, "phi_deg", NULL, 3, FX_PLOT_SOLID);
    fx_plot_panel(p, 3, "tug - debris distance", "t, s", "m");
    fx_series_plot(p, 3, &o->ts, "distance", NULL, 4, FX_PLOT_SOLID);
    if (shaped) {
        const fx_shaper *sh = &o->tow->shaper;
        double t0 = fx_cfg_d(o->cfg, "tug.burn_start"), t1 = fx_cfg_d(o->cfg, "tug.burn_end");
        double end = t0 + 4 * (sh->duration > 0 ? sh->duration : 1) + 5;
        if (sh->kind == FX_SHAPER_ZV || sh->kind == FX_SHAPER_ZVD || sh->kind == FX_SHAPER_EI)
            snprintf(title, sizeof title, "thrust |F| (%s shaper, w = %.4g rad/s, zeta = %.3g, costs %.3g s)",
                     fx_shaper_name(sh->kind), sh->w, sh->zeta, sh->duration);
        else snprintf(title, sizeof title, "thrust |F| (%s, rise %.3g s)", fx_shaper_name(sh->kind), sh->duration);
        fx_plot_panel(p, 4, title, "t, s", "N");
        fx_series_plot(p, 4, &o->ts, "thrust", NULL, 5, FX_PLOT_SOLID);
        fx_plot_xrange(p, 4, t0 > 1 ? t0 - 1 : 0, end);
        if (isfinite(t1)) fx_plot_vline(p, 4, t1, "burn_end");
        fx_plot_panel(p, 5, "tension at the burn's start", "t, s", "T, N");
        fx_series_plot(p, 5, &o->ts, "tension", NULL, 2, FX_PLOT_SOLID);
        fx_plot_xrange(p, 5, t0 > 1 ? t0 - 1 : 0, end);
    }
    return fx_plot_save_in(p, o->dir, "tow.png", err);
}

static int plots(const fx_tow_out *o, double e0, fx_err *err)
{
    int rc;
    if ((rc = plot_overview(o, err))) return rc;
    if (o->tow->npanels && (rc = plot_deflection(o, err))) return rc;
    if ((rc = plot_one(o, "tension.png", "tether tension at the tug end", "tension", "T, N", err))) return rc;
    if ((rc = plot_one(o, "phi.png", "angle phi between the tether and the debris x axis", "phi_deg", "phi, deg", err)))
        return rc;
    if ((rc = plot_one(o, "distance.png", "tug - debris distance", "distance", "m", err))) return rc;
    return plot_energy(o, e0, err);
}

/* docs/shaping.md §3: the design, what it costs and how the tension behaves after it */
static void shaper_json(cJSON *s, const fx_tow_out *o)
{
    const fx_shaper *sh = &o->tow->shaper;
    cJSON *j = cJSON_AddObjectToObject(s, "shaper");
    cJSON_AddStringToObject(j, "kind", fx_shaper_name(sh->kind));
    int imp = sh->kind == FX_SHAPER_ZV || sh->kind == FX_SHAPER_ZVD || sh->kind == FX_SHAPER_EI;
    if (imp) {
        cJSON_AddItemToObject(j, "impulse_t", cJSON_CreateDoubleArray(sh->tau, sh->n));
        cJSON_AddItemToObject(j, "impulse_a", cJSON_CreateDoubleArray(sh->amp, sh->n));
        cJSON_AddNumberToObject(j, "design_w", sh->w);
        cJSON_AddNumberToObject(j, "design_zeta", sh->zeta);
        if (sh->kind == FX_SHAPER_EI) cJSON_AddNumberToObject(j, "vtol", sh->vtol);
    } else if (sh->kind == FX_SHAPER_RAMP && sh->w > 0) {
        cJSON_AddNumberToObject(j, "design_w", sh->w); /* the ramp lasts one period 2 pi/w */
    } else if (sh->kind == FX_SHAPER_PROFILE) {
        cJSON_AddItemToObject(j, "profile_t", cJSON_CreateDoubleArray(sh->tau, sh->n));
        cJSON_AddItemToObject(j, "profile_s", cJSON_CreateDoubleArray(sh->amp, sh->n));
    }
    cJSON_AddNumberToObject(j, "model_w", o->tow->shaper_w_model);
    cJSON_AddNumberToObject(j, "duration", sh->duration);
    /* closed-form residual vibration at the model's axial frequency, undamped */
    fx_json_num(j, "residual_at_model_w", fx_shaper_residual(sh, o->tow->shaper_w_model, 0));
    /* tension after the shaper has finished (and 20 s later, to skip nothing slow) */
    double ta = fx_cfg_d(o->cfg, "tug.burn_start") + sh->duration, tb = fx_cfg_d(o->cfg, "tug.burn_end");
    int c = fx_series_col(&o->ts, "tension");
    double lo = INFINITY, hi = -INFINITY;
    for (int r = 0; c >= 0 && r < o->ts.nrows; r++) {
        double t = o->ts.data[(size_t)r * o->ts.ncols];
        if (t <= ta || t >= tb) continue;
        double v = o->ts.data[(size_t)r * o->ts.ncols + c];
        if (v < lo) lo = v;
        if (v > hi) hi = v;
    }
    fx_json_num(j, "tension_min_after", isfinite(lo) ? lo : NAN);
    fx_json_num(j, "tension_max_after", isfinite(hi) ? hi : NAN);
}

static cJSON *summary(const fx_tow_out *o, const fx_run *r, int run_rc)
{
    const fx_tow *tow = o->tow;
    cJSON *s = fx_summary_new("tow", o->cfg);
    cJSON_AddStringToObject(s, "status", fx_run_status(run_rc));
    if (run_rc) cJSON_AddStringToObject(s, "error", r->err.msg);
    cJSON *br = cJSON_AddArrayToObject(s, "panel_break_t");
    cJSON *mx = cJSON_AddArrayToObject(s, "max_abs_tip");
    double maxq = 0;
    for (int i = 0; i < tow->npanels; i++) {
        double tb = fx_modal_break_time(tow->panels, i);
        cJSON_AddItemToArray(br, isnan(tb) ? cJSON_CreateNull() : cJSON_CreateNumber(tb));
        cJSON_AddItemToArray(mx, cJSON_CreateNumber(o->max_abs_tip[i]));
        if (o->max_abs_tip[i] > maxq) maxq = o->max_abs_tip[i];
    }
    cJSON_AddNumberToObject(s, "max_abs_q", maxq);
    if (tow->shaper.kind != FX_SHAPER_NONE) shaper_json(s, o);
    cJSON_AddNumberToObject(s, "tension_max", o->tension_max);
    fx_json_num(s, "tension_mean_20_100", fx_tow_out_mean(&o->ts, "tension", 20, 100));
    cJSON_AddNumberToObject(s, "t_end", r->w->t);
    cJSON_AddNumberToObject(s, "steps", (double)r->w->steps);
    double E = fx_world_energy(r->w), W = fx_run_thrust_work(r->w);
    cJSON_AddNumberToObject(s, "energy_initial", r->e0);
    cJSON_AddNumberToObject(s, "energy_residual", E - W - r->e0);
    cJSON_AddNumberToObject(s, "wall_s", r->wall_s);
    fx_json_num(s, "real_time_factor", r->wall_s > 0 ? r->w->t / r->wall_s : NAN);
    return s;
}

int fx_tow_out_close(fx_tow_out *o, fx_run *r, int run_rc, fx_err *err)
{
    /* every other output first, so the summary's status covers them all */
    fx_err e;
    int rc = fx_events_close(&o->ev, r->w, &e);
    if (!rc) rc = fx_csv_close(&o->ts.csv, &e);
    if (!rc) rc = plots(o, r->e0, &e);
    int first = rc && !run_rc; /* an output failed in a run that was ok: its error is the run's */
    if (first) {
        run_rc = rc;
        r->err = e;
    }
    char path[1200];
    cJSON *s = summary(o, r, run_rc);
    int src = fx_summary_write(s, fx_path(path, sizeof path, o->dir, "summary.json"), err);
    cJSON_Delete(s);
    fx_series_close(&o->ts, NULL);
    if (src) return src;
    if (first) *err = e; /* later failures after the first are not repeated */
    return run_rc;
}
