/* scenarios/campaign/campaign_out.c — campaign.csv, campaign.json (and the
 * same object as summary.json, for flexode-sweep), plots. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign_run.h"
#include "numfmt.h"
#include "orbit.h"
#include "plot.h"
#include "record.h"
#include "run.h"
#include "series.h"

static double alt_km(double r)
{
    return (r - FX_R_EARTH) / 1e3;
}

/* ---- campaign.csv ---- */

static const char *const cols[] = {
    "n", "target", "attempted", "dv_i", "dv_h1", "dv_h2", "dv_node", "dv_argp", "dv_ph", "dv_transfer",
    "fuel_before", "fuel_transfer", "fuel_after_transfer", "dv_deorbit_analytic", "fuel_deorbit_predicted", "fuel_need",
    "verdict", "captured", "removed", "debris_mass", "dv_target", "dv_delivered", "fuel_capture", "fuel_after_capture",
    "debris_perigee_before_km", "debris_perigee_after_km", "debris_apogee_after_km", "sweeper_perigee_after_km",
    "sweeper_apogee_after_km", "dv_recovery", "fuel_recovery", "recovered", "fuel_after"};

/* The shortest decimal that parses back to v (engine/numfmt.h), as the
 * time series have it; empty when not finite (a leg not attempted). */
static void num(FILE *f, double v)
{
    char b[FX_NUMFMT_MAX + 1];
    b[0] = ',';
    int n = isfinite(v) ? fx_fmt_double(b + 1, v) : 0;
    fwrite(b, 1, (size_t)n + 1, f);
}

static int write_csv(const fx_campaign *c, const char *path, fx_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    for (size_t k = 0; k < sizeof cols / sizeof *cols; k++) fprintf(f, "%s%s", k ? "," : "", cols[k]);
    fprintf(f, "\n");
    for (int j = 0; j < c->nlegs; j++) {
        const fx_camp_leg *L = &c->legs[j];
        const fx_leg *t = &L->tr;
        int a = L->attempted;
        fprintf(f, "%d,%s,%d", j + 1, L->name, a);
        const double tv[] = {t->dv_i, t->dv_h1, t->dv_h2, t->dv_node, t->dv_argp, t->dv_ph, t->dv_leg, L->fuel_before,
                             L->fuel_transfer, a ? L->fuel_after_transfer : NAN, L->dv_deorbit, L->fuel_deorbit_pred, L->fuel_need};
        for (size_t k = 0; k < sizeof tv / sizeof *tv; k++) num(f, tv[k]);
        fprintf(f, ",%s,%d,%d", L->verdict, L->captured, L->removed);
        num(f, fx_cfg_d(&c->in->tcfg[L->target], "mass"));
        const double cv[] = {L->dv_target, L->dv_delivered, L->fuel_capture, L->fuel_after_capture, L->debris_perigee0 / 1e3,
                             alt_km(L->debris_after.rp), alt_km(L->debris_after.ra), alt_km(L->sweeper_after.rp),
                             alt_km(L->sweeper_after.ra), L->dv_recovery, L->fuel_recovery};
        for (size_t k = 0; k < sizeof cv / sizeof *cv; k++) num(f, a ? cv[k] : NAN);
        fprintf(f, ",%d", L->recovered);
        num(f, a ? L->fuel_after : NAN);
        fprintf(f, "\n");
    }
    if (fclose(f)) return fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno));
    return FX_OK;
}

/* ---- campaign.json ---- */

static void vec(cJSON *o, const char *key, const double v[3])
{
    cJSON_AddItemToObject(o, key, cJSON_CreateDoubleArray(v, 3));
}

static cJSON *orbit_json(const fx_elements *e)
{
    cJSON *o = cJSON_CreateObject();
    fx_json_num(o, "perigee_km", alt_km(e->rp));
    fx_json_num(o, "apogee_km", alt_km(e->ra));
    fx_json_num(o, "inclination_deg", e->i * 180 / M_PI);
    fx_json_num(o, "raan_deg", e->raan * 180 / M_PI);
    fx_json_num(o, "argp_deg", e->argp * 180 / M_PI);
    return o;
}

static cJSON *leg_json(const fx_campaign *c, const fx_camp_leg *L, const char *out_rel)
{
    cJSON *o = cJSON_CreateObject();
    const fx_leg *t = &L->tr;
    cJSON_AddStringToObject(o, "target", L->name);
    cJSON_AddNumberToObject(o, "target_index", L->target + 1);
    cJSON_AddBoolToObject(o, "attempted", L->attempted);
    cJSON *tr = cJSON_AddObjectToObject(o, "transfer");
    const char *tn[] = {"dv_i", "dv_h1", "dv_h2", "dv_node", "dv_argp", "dv_ph", "dv"};
    const double tv[] = {t->dv_i, t->dv_h1, t->dv_h2, t->dv_node, t->dv_argp, t->dv_ph, t->dv_leg};
    for (int k = 0; k < 7; k++) fx_json_num(tr, tn[k], tv[k]);
    fx_json_num(tr, "fuel", L->fuel_transfer);
    fx_json_num(tr, "mass_before", c->dry + L->fuel_before);
    fx_json_num(o, "fuel_before", L->fuel_before);
    fx_json_num(o, "dv_deorbit_analytic", L->dv_deorbit);
    fx_json_num(o, "fuel_deorbit_predicted", L->fuel_deorbit_pred);
    fx_json_num(o, "fuel_need", L->fuel_need);
    cJSON_AddStringToObject(o, "verdict", L->verdict);
    if (!L->attempted) return o;
    fx_json_num(o, "fuel_after_transfer", L->fuel_after_transfer);
    cJSON *cp = cJSON_AddObjectToObject(o, "capture");
    cJSON_AddStringToObject(cp, "dir", out_rel);
    cJSON_AddBoolToObject(cp, "captured", L->captured);
    cJSON_AddBoolToObject(cp, "ok", L->capture_ok);
    if (*L->error) cJSON_AddStringToObject(cp, "error", L->error);
    fx_json_num(cp, "fuel_start", L->fuel_cap0);
    fx_json_num(cp, "fuel_end", L->fuel_cap1);
    fx_json_num(cp, "fuel", L->fuel_capture);
    fx_json_num(cp, "dv_target", L->dv_target);
    fx_json_num(cp, "dv_delivered", L->dv_delivered);
    fx_json_num(cp, "debris_mass", L->m_debris);
    fx_json_num(cp, "sweeper_mass_start", L->m_sweeper0);
    fx_json_num(cp, "sweeper_mass_end", L->m_sweeper1);
    vec(cp, "debris_dv", L->dv_debris);
    vec(cp, "debris_dp", L->dp_debris);
    vec(cp, "sweeper_dp", L->dp_sweeper);
    vec(cp, "thrust_impulse", L->thrust_impulse);
    vec(cp, "propellant_momentum", L->p_prop);
    /* (dp_debris + dp_sweeper) - (J - p_prop): the relative-gravity impulse (0 with orbit.gravity = none) */
    double r[3], ref[3];
    for (int k = 0; k < 3; k++) {
        r[k] = L->dp_debris[k] + L->dp_sweeper[k] - (L->thrust_impulse[k] - L->p_prop[k]);
        ref[k] = L->thrust_impulse[k] - L->p_prop[k];
    }
    fx_json_num(cp, "momentum_residual_rel", fx_v3_norm(ref) > 0 ? fx_v3_norm(r) / fx_v3_norm(ref) : NAN);
    fx_json_num(cp, "t_end", L->t_end);
    fx_json_num(cp, "wall_s", L->wall_s);
    fx_json_num(o, "fuel_after_capture", L->fuel_after_capture);
    cJSON_AddBoolToObject(o, "removed", L->removed);
    fx_json_num(o, "debris_perigee_before_km", L->debris_perigee0 / 1e3);
    cJSON_AddItemToObject(o, "debris_orbit_after", orbit_json(&L->debris_after));
    cJSON_AddItemToObject(o, "sweeper_orbit_after", orbit_json(&L->sweeper_after));
    cJSON *rv = cJSON_AddObjectToObject(o, "recovery");
    cJSON_AddBoolToObject(rv, "flown", L->recovered);
    fx_json_num(rv, "dv", L->dv_recovery);
    fx_json_num(rv, "fuel", L->fuel_recovery);
    fx_json_num(o, "fuel_after", L->fuel_after);
    return o;
}

static cJSON *target_json(const fx_config *t)
{
    cJSON *o = fx_summary_new("target", t), *p = cJSON_DetachItemFromObject(o, "parameters");
    cJSON_Delete(o);
    return p;
}

cJSON *fx_camp_json(const fx_campaign *c, int run_rc)
{
    const fx_camp_input *in = c->in;
    cJSON *o = fx_summary_new("campaign", &in->cfg);
    cJSON_AddStringToObject(o, "status", fx_run_status(run_rc));
    cJSON *sw = cJSON_AddArrayToObject(o, "sweeper_set");
    for (int i = 0; i < in->nsweeper_sets; i++) cJSON_AddItemToArray(sw, cJSON_CreateString(in->sweeper_sets[i]));
    cJSON *ts = cJSON_AddArrayToObject(o, "targets");
    for (int k = 0; k < in->ntargets; k++) cJSON_AddItemToArray(ts, target_json(&in->tcfg[k]));
    cJSON_AddNumberToObject(o, "modules", c->nmod);
    fx_json_num(o, "isp", c->isp);
    fx_json_num(o, "dry_mass", c->dry);
    int attempted = 0;
    double ft = 0, fc = 0, fr = 0;
    for (int j = 0; j < c->nlegs; j++) {
        const fx_camp_leg *L = &c->legs[j];
        attempted += L->attempted;
        if (!L->attempted) continue;
        ft += L->fuel_transfer;
        fc += L->fuel_capture;
        fr += L->fuel_recovery;
    }
    cJSON_AddNumberToObject(o, "removed", c->removed);
    cJSON_AddNumberToObject(o, "attempted", attempted);
    cJSON_AddNumberToObject(o, "listed", in->norder);
    cJSON_AddStringToObject(o, "stop_reason", c->stop_reason);
    if (c->stop_at >= 0) cJSON_AddStringToObject(o, "stop_target", c->legs[c->stop_at].name);
    else cJSON_AddNullToObject(o, "stop_target");
    fx_json_num(o, "fuel_initial", c->fuel0);
    fx_json_num(o, "fuel_left", c->fuel_left);
    fx_json_num(o, "fuel_used", c->fuel0 - c->fuel_left);
    fx_json_num(o, "fuel_used_transfers", ft);
    fx_json_num(o, "fuel_used_captures", fc);
    fx_json_num(o, "fuel_used_recoveries", fr);
    cJSON_AddNumberToObject(o, "analytic_removable", c->analytic_removable);
    cJSON *an = cJSON_AddArrayToObject(o, "analytic");
    for (int j = 0; j < in->norder; j++) {
        const fx_leg *a = &c->analytic[j];
        cJSON *l = cJSON_CreateObject();
        cJSON_AddStringToObject(l, "target", c->legs[j].name[0] ? c->legs[j].name : fx_cfg_s(&in->tcfg[in->order[j]], "name"));
        fx_json_num(l, "dv_leg", a->dv_leg);
        fx_json_num(l, "dv_deorbit", a->dv_deorbit);
        fx_json_num(l, "fuel_leg", a->fuel_leg);
        fx_json_num(l, "fuel_deorbit", a->fuel_deorbit);
        fx_json_num(l, "fuel_left", a->fuel_left);
        cJSON_AddBoolToObject(l, "feasible", a->feasible);
        cJSON_AddItemToArray(an, l);
    }
    cJSON *legs = cJSON_AddArrayToObject(o, "legs");
    for (int j = 0; j < c->nlegs; j++) {
        char rel[96];
        snprintf(rel, sizeof rel, "captures/%02d-%s", j + 1, c->legs[j].name);
        cJSON_AddItemToArray(legs, leg_json(c, &c->legs[j], rel));
    }
    cJSON_AddItemToObject(o, "final_orbit", orbit_json(&c->final_orbit));
    fx_json_num(o, "wall_s", c->wall_s);
    return o;
}

/* ---- plots ---- */

static int plot_fuel(const fx_campaign *c, const char *out, fx_err *err)
{
    int n = c->nlegs, k = 0;
    double *x = malloc((size_t)(3 * n + 1) * sizeof *x), *y = malloc((size_t)(3 * n + 1) * sizeof *y);
    double ax[FX_CAMP_MAX_TARGETS + 1], ay[FX_CAMP_MAX_TARGETS + 1];
    x[k] = 0; y[k++] = c->fuel0;
    ax[0] = 0; ay[0] = c->fuel0 - fmin(fx_cfg_d(&c->in->cfg, "campaign.reserve"), c->fuel0);
    int na = 1;
    for (int j = 0; j < n; j++) {
        const fx_camp_leg *L = &c->legs[j];
        if (L->attempted) {
            x[k] = j + 1.0 / 3; y[k++] = L->fuel_after_transfer;
            x[k] = j + 2.0 / 3; y[k++] = L->fuel_after_capture;
            x[k] = j + 1; y[k++] = L->fuel_after;
        }
    }
    for (int j = 0; j < c->in->norder; j++, na++) {
        ax[na] = j + 1;
        ay[na] = c->analytic[j].fuel_left;
    }
    double reserve = fx_cfg_d(&c->in->cfg, "campaign.reserve");
    int stop = -1;
    for (int j = 0; j < n; j++)
        if (!c->legs[j].attempted) stop = j;
    fx_plot *p = fx_plot_new(1200, 600, 1, 1);
    fx_plot_panel(p, 0, stop >= 0 ? "fuel through the campaign (each target: transfer, capture, recovery); grey line: "
                                    "the fuel cannot pay the next target"
                                  : "fuel through the campaign (each target: transfer, capture, recovery)",
                  "target (campaign order; x = k after target k)", "fuel, all modules (kg)");
    fx_plot_series(p, 0, x, y, k, "simulated campaign", 0, FX_PLOT_SOLID);
    fx_plot_series(p, 0, x, y, k, NULL, 0, FX_PLOT_DOTS);
    fx_plot_series(p, 0, ax, ay, na, "flexode-mission budget (fuel left after each target)", 1, FX_PLOT_DASHED);
    fx_plot_series(p, 0, ax, ay, na, NULL, 1, FX_PLOT_DOTS);
    fx_plot_hline(p, 0, 0, NULL);
    if (reserve > 0) fx_plot_hline(p, 0, reserve, "reserve");
    if (stop >= 0) fx_plot_vline(p, 0, stop, NULL);
    fx_plot_xrange(p, 0, -0.2, c->in->norder + 0.2);
    free(x);
    free(y);
    return fx_plot_save_in(p, out, "fuel.png", err);
}

static int plot_dv(const fx_campaign *c, const char *out, fx_err *err)
{
    int n = c->in->norder;
    double tot[FX_CAMP_MAX_TARGETS] = {0}, mid[FX_CAMP_MAX_TARGETS] = {0}, low[FX_CAMP_MAX_TARGETS] = {0};
    double ax[FX_CAMP_MAX_TARGETS], ay[FX_CAMP_MAX_TARGETS];
    for (int j = 0; j < n; j++) {
        ax[j] = j + 1;
        ay[j] = c->analytic[j].dv_leg + c->analytic[j].dv_deorbit;
        if (j >= c->nlegs || !c->legs[j].attempted) continue;
        const fx_camp_leg *L = &c->legs[j];
        low[j] = L->tr.dv_leg;
        mid[j] = low[j] + L->dv_delivered;
        tot[j] = mid[j] + (L->recovered ? L->dv_recovery : 0);
    }
    fx_plot *p = fx_plot_new(1200, 600, 1, 1);
    fx_plot_panel(p, 0, "dv per target, stacked: transfer, de-orbit (delivered to the debris), recovery",
                  "target (campaign order)", "dv (m/s)");
    fx_plot_bars(p, 0, 0.5, n + 0.5, tot, n, "recovery burn (sweeper)");
    fx_plot_bars(p, 0, 0.5, n + 0.5, mid, n, "de-orbit dv delivered to the debris");
    fx_plot_bars(p, 0, 0.5, n + 0.5, low, n, "transfer (plane, Hohmann, node, phasing)");
    fx_plot_series(p, 0, ax, ay, n, "flexode-mission: transfer + de-orbit", 3, FX_PLOT_DOTS);
    return fx_plot_save_in(p, out, "dv.png", err);
}

static int plot_perigee(const fx_campaign *c, const char *out, fx_err *err)
{
    int n = c->nlegs, k = 0, m = 0;
    double x[FX_CAMP_MAX_TARGETS], b[FX_CAMP_MAX_TARGETS], a[FX_CAMP_MAX_TARGETS], s[FX_CAMP_MAX_TARGETS];
    double xs[FX_CAMP_MAX_TARGETS], xn[FX_CAMP_MAX_TARGETS], hn[FX_CAMP_MAX_TARGETS], xf[FX_CAMP_MAX_TARGETS], af[FX_CAMP_MAX_TARGETS];
    int nf = 0;
    fx_plot *p = fx_plot_new(1200, 600, 1, 1);
    for (int j = 0; j < c->in->norder; j++) {
        const fx_camp_leg *L = j < n ? &c->legs[j] : NULL;
        if (!L || !L->attempted) {
            xn[m] = j + 1;
            hn[m++] = fx_cfg_d(&c->in->tcfg[c->in->order[j]], "altitude") / 1e3;
            continue;
        }
        x[k] = j + 1;
        xs[k] = j + 1.12;
        b[k] = L->debris_perigee0 / 1e3;
        a[k] = alt_km(L->debris_after.rp);
        s[k] = alt_km(L->sweeper_after.rp);
        double lx[2] = {x[k], x[k]}, ly[2] = {b[k], a[k]};
        fx_plot_series(p, 0, lx, ly, 2, NULL, L->capture_ok ? 1 : 3, FX_PLOT_SOLID);
        if (!L->capture_ok) {
            xf[nf] = x[k];
            af[nf++] = a[k];
        }
        k++;
    }
    fx_plot_panel(p, 0, "perigee altitude of each debris before and after its capture, and of the sweeper after departure",
                  "target (campaign order)", "perigee altitude (km)");
    fx_plot_series(p, 0, x, b, k, "debris before", 0, FX_PLOT_DOTS);
    fx_plot_series(p, 0, x, a, k, "debris after", 1, FX_PLOT_DOTS);
    if (nf) fx_plot_series(p, 0, xf, af, nf, "debris after a failed capture", 3, FX_PLOT_DOTS);
    fx_plot_series(p, 0, xs, s, k, "sweeper after departure (before its recovery burn)", 2, FX_PLOT_DOTS);
    if (m) fx_plot_series(p, 0, xn, hn, m, "not attempted (out of fuel)", 7, FX_PLOT_DOTS);
    fx_plot_hline(p, 0, fx_cfg_d(&c->in->cfg, "campaign.reentry_altitude") / 1e3, "re-entry altitude");
    fx_plot_xrange(p, 0, 0.5, c->in->norder + 0.5);
    double top = 0; /* head room above the highest perigee for the legend */
    for (int j = 0; j < c->in->norder; j++) top = fmax(top, fx_cfg_d(&c->in->tcfg[c->in->order[j]], "altitude") / 1e3);
    fx_plot_yrange(p, 0, 0, 1.35 * top);
    return fx_plot_save_in(p, out, "perigee.png", err);
}

int fx_camp_write(const fx_campaign *c, const char *out, int run_rc, fx_err *err)
{
    char path[1200];
    int rc = write_csv(c, fx_path(path, sizeof path, out, "campaign.csv"), err);
    cJSON *js = fx_camp_json(c, run_rc);
    if (!rc) rc = fx_summary_write(js, fx_path(path, sizeof path, out, "campaign.json"), err);
    if (!rc) rc = fx_summary_write(js, fx_path(path, sizeof path, out, "summary.json"), err);
    cJSON_Delete(js);
    if (!rc) rc = plot_fuel(c, out, err);
    if (!rc) rc = plot_dv(c, out, err);
    if (!rc) rc = plot_perigee(c, out, err);
    return rc;
}
