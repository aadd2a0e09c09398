/* scenarios/tow_out.c — flexode-tow's plots (the paper's figures); the
 * recording itself is the generic recorder's (app/scene_out.c). */
#include "tow_out.h"

#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "cli.h"
#include "plot.h"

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
            fx_series_plot(p, i, o->ts, name, label, j + 1, FX_PLOT_SOLID);
        }
        snprintf(name, sizeof name, "tip%d", i + 1);
        fx_series_plot(p, i, o->ts, name, "total", 0, FX_PLOT_SOLID);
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
    fx_series_plot(p, 0, o->ts, col, NULL, 0, FX_PLOT_SOLID);
    return fx_plot_save_in(p, o->dir, file, err);
}

static int plot_energy(const fx_tow_out *o, double e0, fx_err *err)
{
    const fx_series *s = o->ts;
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
    fx_series_plot(p, 0, o->ts, "tip1", "q1 (panel 1)", 0, FX_PLOT_SOLID);
    fx_series_plot(p, 0, o->ts, "tip2", "q2 (panel 2)", 1, FX_PLOT_SOLID);
    double qb = fx_cfg_d(o->cfg, "panel.break_q");
    if (isfinite(qb)) { fx_plot_hline(p, 0, qb, "|q_b|"); fx_plot_hline(p, 0, -qb, NULL); }
    fx_plot_panel(p, 1, "tether tension T", "t, s", "T, N");
    fx_series_plot(p, 1, o->ts, "tension", NULL, 2, FX_PLOT_SOLID);
    fx_plot_panel(p, 2, "angle phi between tether and debris x axis", "t, s", "phi, deg");
    fx_series_plot(p, 2, o->ts, "phi_deg", NULL, 3, FX_PLOT_SOLID);
    fx_plot_panel(p, 3, "tug - debris distance", "t, s", "m");
    fx_series_plot(p, 3, o->ts, "distance", NULL, 4, FX_PLOT_SOLID);
    if (shaped) {
        const fx_shaper *sh = &o->tow->shaper;
        double t0 = fx_cfg_d(o->cfg, "tug.burn_start"), t1 = fx_cfg_d(o->cfg, "tug.burn_end");
        double end = t0 + 4 * (sh->duration > 0 ? sh->duration : 1) + 5;
        if (sh->kind == FX_SHAPER_ZV || sh->kind == FX_SHAPER_ZVD || sh->kind == FX_SHAPER_EI)
            snprintf(title, sizeof title, "thrust |F| (%s shaper, w = %.4g rad/s, zeta = %.3g, costs %.3g s)",
                     fx_shaper_name(sh->kind), sh->w, sh->zeta, sh->duration);
        else snprintf(title, sizeof title, "thrust |F| (%s, rise %.3g s)", fx_shaper_name(sh->kind), sh->duration);
        fx_plot_panel(p, 4, title, "t, s", "N");
        fx_series_plot(p, 4, o->ts, "thrust", NULL, 5, FX_PLOT_SOLID);
        fx_plot_xrange(p, 4, t0 > 1 ? t0 - 1 : 0, end);
        if (isfinite(t1)) fx_plot_vline(p, 4, t1, "burn_end");
        fx_plot_panel(p, 5, "tension at the burn's start", "t, s", "T, N");
        fx_series_plot(p, 5, o->ts, "tension", NULL, 2, FX_PLOT_SOLID);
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
    cJSON_AddNumberToObject(j, "delay", fx_shaper_delay(sh)); /* s: the tow runs this much behind the unshaped one */
    /* closed-form residual vibration (docs/shaping.md §1) on the model's axial mode, with tether.dt's damping */
    double zm = fx_tow_axial_zeta(o->cfg);
    fx_json_num(j, "residual_at_model_w", zm < 1 ? fx_shaper_residual(sh, o->tow->shaper_w_model, zm) : NAN);
    /* tension after the shaper has finished (and 20 s later, to skip nothing slow) */
    double ta = fx_cfg_d(o->cfg, "tug.burn_start") + sh->duration, tb = fx_cfg_d(o->cfg, "tug.burn_end");
    int c = fx_series_col(o->ts, "tension");
    double lo = INFINITY, hi = -INFINITY;
    for (int r = 0; c >= 0 && r < o->ts->nrows; r++) {
        double t = o->ts->data[(size_t)r * o->ts->ncols];
        if (t <= ta || t >= tb) continue;
        double v = o->ts->data[(size_t)r * o->ts->ncols + c];
        if (v < lo) lo = v;
        if (v > hi) hi = v;
    }
    fx_json_num(j, "tension_min_after", isfinite(lo) ? lo : NAN);
    fx_json_num(j, "tension_max_after", isfinite(hi) ? hi : NAN);
}


/* The tow's paper figures from the generic recorder's series (its columns
 * keep the tow's names: tip1, tension, phi_deg, distance, energy, work). */
int fx_tow_plots(const fx_scene_out *so, double e0, void *app_data, fx_err *err)
{
    const fx_app *a = app_data;
    fx_tow_out o = {.tow = a->user, .cfg = &a->cfg, .dir = so->dir, .ts = &so->ts};
    return plots(&o, e0, err);
}

/* The shaper's block follows max_abs_q in summary.json, where flexode-tow
 * has written it since input shaping (docs/shaping.md §3). */
void fx_tow_summary_hook(const fx_scene_out *so, cJSON *s, const char *alias, void *app_data)
{
    const fx_app *a = app_data;
    const fx_tow *tow = a->user;
    if (strcmp(alias, "max_abs_q") || tow->shaper.kind == FX_SHAPER_NONE) return;
    fx_tow_out o = {.tow = tow, .cfg = &a->cfg, .dir = so->dir, .ts = &so->ts};
    shaper_json(s, &o);
}
