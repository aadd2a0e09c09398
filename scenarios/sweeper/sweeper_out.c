/* scenarios/sweeper/sweeper_out.c — flexode-sweeper's recorders, summary, plots. */
#include "sweeper_out.h"

#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

static const char *const head_cols[] = {"t", "phase", "rx", "ry", "rz", "vn", "f_contact", "ncontact", "depth_max",
                                        "defl_centre", "defl_max", "tilt_deg"};
static const char *const tail_cols[] = {"dv", "perigee_km", "sweeper_x", "sweeper_y", "sweeper_z", "x", "y", "z",
                                        "energy", "work", "px", "py", "pz"};
#define NHEAD ((int)(sizeof head_cols / sizeof *head_cols))
#define NTAIL ((int)(sizeof tail_cols / sizeof *tail_cols))

int fx_sw_out_open(fx_sw_out *o, const fx_sweeper *s, const char *dir, fx_err *err)
{
    char path[1200];
    int rc = fx_config_write(s->cfg, fx_path(path, sizeof path, dir, "run.cfg"), FX_SW_RUN_CFG_HEADER, err);
    return rc ? rc : fx_sw_out_open_series(o, s, dir, err);
}

int fx_sw_out_open_series(fx_sw_out *o, const fx_sweeper *s, const char *dir, fx_err *err)
{
    memset(o, 0, sizeof *o);
    o->s = s;
    o->dir = dir;
    char path[1200];
    int rc;
    const char *names[FX_SERIES_MAX_COLS];
    int n = 0;
    for (int i = 0; i < NHEAD; i++) names[n++] = head_cols[i];
    for (int i = 0; i < s->nmod; i++) {
        snprintf(o->names[2 * i], sizeof o->names[0], "thrust%d", i + 1);
        snprintf(o->names[2 * i + 1], sizeof o->names[0], "fuel%d", i + 1);
    }
    for (int i = 0; i < s->nmod; i++) names[n++] = o->names[2 * i];
    for (int i = 0; i < s->nmod; i++) names[n++] = o->names[2 * i + 1];
    for (int i = 0; i < NTAIL; i++) names[n++] = tail_cols[i];
    if ((rc = fx_series_open(&o->ts, fx_path(path, sizeof path, dir, "timeseries.csv"), names, n, err))) return rc;
    return fx_events_open(&o->ev, fx_path(path, sizeof path, dir, "events.csv"), err);
}

int fx_sw_out_sample(fx_sw_out *o, fx_run *r)
{
    const fx_sweeper *s = o->s;
    double row[FX_SERIES_MAX_COLS], rb[3], vb[3], p[3];
    int n = 0;
    fx_membrane_stats st;
    fx_membrane_stats_get(s->membrane, &st);
    fx_sw_relative(s, rb, vb);
    row[n++] = r->w->t;
    row[n++] = s->c.phase;
    for (int k = 0; k < 3; k++) row[n++] = rb[k];
    row[n++] = vb[1];
    row[n++] = fx_v3_norm(st.f_contact);
    row[n++] = st.ncontact;
    row[n++] = st.depth_max;
    row[n++] = fx_membrane_deflection(s->membrane, fx_membrane_centre_node(s->membrane));
    row[n++] = fx_membrane_max_deflection(s->membrane);
    row[n++] = fx_sw_debris_tilt(s) * 180 / M_PI;
    for (int i = 0; i < s->nmod; i++) row[n++] = fx_v3_norm(s->thr[i]->f_w);
    for (int i = 0; i < s->nmod; i++) row[n++] = s->fuel[i];
    row[n++] = s->c.dv_sensed;
    row[n++] = fx_sw_perigee(s) / 1e3;
    double og[3] = {0, 0, 0}, c[3];
    fx_body_point_w(s->stack, og, c);
    for (int k = 0; k < 3; k++) row[n++] = c[k];
    const dReal *x = dBodyGetPosition(s->debris->id);
    for (int k = 0; k < 3; k++) row[n++] = x[k];
    row[n++] = r->energy;
    row[n++] = r->work;
    fx_sw_momentum(s, p);
    for (int k = 0; k < 3; k++) row[n++] = p[k];
    fx_err err;
    int rc = fx_series_add(&o->ts, row, &err);
    if (!rc) rc = fx_events_flush(&o->ev, r->w, &err);
    if (rc) r->err = err;
    return rc;
}

/* ---- summary ---- */

/* Perigee altitude after an impulsive dv against the initial orbital
 * velocity of the debris (the reference a finite burn should approach). */
static double impulsive_perigee(const fx_sweeper *s, double dv)
{
    const fx_config *cfg = s->cfg;
    double off[3], r[3], v[3];
    fx_cfg_v3(cfg, "debris.offset", off);
    double x0[3] = {off[0], 0, off[2]}, v0[3] = {0, 0, 0};
    fx_orbit_absolute(&s->orbit, 0, x0, v0, r, v);
    fx_v3_scale(v, v, 1 - dv / fx_v3_norm(v));
    return fx_perigee_radius(s->orbit.mu, r, v) - FX_R_EARTH;
}

static void add_phases(cJSON *o, const fx_sweeper *s)
{
    cJSON *ph = cJSON_AddObjectToObject(o, "phase_start_t");
    for (int p = FX_PH_CAPTURE; p <= FX_PH_FAILED; p++) {
        int reached = s->c.t_phase_start[p] > 0 || (p == s->c.phase);
        fx_json_num(ph, fx_sw_phase_name(p), reached ? s->c.t_phase_start[p] : NAN);
    }
}

cJSON *fx_sw_summary(const fx_sweeper *s, const fx_run *r, int run_rc)
{
    cJSON *o = fx_summary_new("sweeper", s->cfg);
    cJSON_AddStringToObject(o, "status", fx_run_status(run_rc));
    if (run_rc) cJSON_AddStringToObject(o, "error", r->err.msg);
    cJSON_AddStringToObject(o, "verdict", s->c.verdict);
    cJSON_AddBoolToObject(o, "capture_held", s->c.captured && s->c.phase == FX_PH_DONE);
    double J[3], sdir[3];
    fx_membrane_contact_impulse(s->membrane, s->debris, J);
    fx_v3_copy(sdir, s->c.s_dir);
    double dv = fx_v3_dot(J, sdir) / s->debris_mass;
    cJSON_AddNumberToObject(o, "dv_target", s->cp.dv_target);
    cJSON_AddNumberToObject(o, "dv_delivered", dv);
    cJSON_AddNumberToObject(o, "dv_delivered_norm", fx_v3_norm(J) / s->debris_mass);
    cJSON_AddNumberToObject(o, "dv_sensed", s->c.dv_sensed);
    fx_json_num(o, "dv_error_rel", (dv - s->cp.dv_target) / s->cp.dv_target);
    cJSON_AddNumberToObject(o, "perigee_before_km", s->perigee0 / 1e3);
    cJSON_AddNumberToObject(o, "perigee_after_km", fx_sw_perigee(s) / 1e3);
    cJSON_AddNumberToObject(o, "perigee_impulsive_km", impulsive_perigee(s, dv) / 1e3);
    cJSON_AddNumberToObject(o, "perigee_target_km", fx_cfg_d(s->cfg, "orbit.perigee_target") / 1e3);
    cJSON *fu = cJSON_AddArrayToObject(o, "fuel_used");
    double tot = 0;
    for (int i = 0; i < s->nmod; i++) {
        cJSON_AddItemToArray(fu, cJSON_CreateNumber(s->fuel0[i] - s->fuel[i]));
        tot += s->fuel0[i] - s->fuel[i];
    }
    cJSON_AddNumberToObject(o, "fuel_used_total", tot);
    cJSON_AddNumberToObject(o, "peak_contact_force", s->c.f_peak);
    cJSON_AddNumberToObject(o, "peak_deflection", s->c.defl_peak);
    cJSON_AddNumberToObject(o, "max_node_depth", s->c.depth_peak);
    cJSON_AddNumberToObject(o, "max_node_depth_bound", fx_cfg_d(s->cfg, "contact.max_depth"));
    fx_json_num(o, "contact_start_t", s->c.t_contact0);
    fx_json_num(o, "contact_duration", s->c.t_contact1 - s->c.t_contact0);
    fx_json_num(o, "departure_speed", s->c.v_sep);
    double rb[3], vb[3];
    fx_sw_relative(s, rb, vb);
    cJSON_AddNumberToObject(o, "separation_speed_end", -vb[1]);
    add_phases(o, s);
    cJSON_AddNumberToObject(o, "membrane_nodes", fx_membrane_nnodes(s->membrane));
    cJSON_AddNumberToObject(o, "membrane_substeps", fx_membrane_substeps(s->membrane));
    cJSON_AddNumberToObject(o, "contact_k", s->cm.p.k);
    cJSON_AddNumberToObject(o, "contact_c", s->cm.c);
    cJSON_AddNumberToObject(o, "rigid_contacts", (double)s->rigid.ncontacts);
    cJSON_AddNumberToObject(o, "t_end", r->w->t);
    cJSON_AddNumberToObject(o, "steps", (double)r->w->steps);
    cJSON_AddNumberToObject(o, "wall_s", r->wall_s);
    fx_json_num(o, "real_time_factor", r->wall_s > 0 ? r->w->t / r->wall_s : NAN);
    return o;
}

/* ---- plots ---- */

static void phase_lines(fx_plot *p, int idx, const fx_sweeper *s)
{
    for (int ph = FX_PH_CAPTURE; ph <= FX_PH_DEPARTURE; ph++)
        if (s->c.t_phase_start[ph] > 0) fx_plot_vline(p, idx, s->c.t_phase_start[ph], NULL);
}

static int plot_one(const fx_sw_out *o, const char *file, const char *title, const char *ylabel, const char *const *cols,
                    const char *const *labels, int ncols, fx_err *err)
{
    fx_plot *p = fx_plot_new(1200, 500, 1, 1);
    fx_plot_panel(p, 0, title, "t, s", ylabel);
    for (int i = 0; i < ncols; i++) fx_series_plot(p, 0, &o->ts, cols[i], labels ? labels[i] : NULL, i, FX_PLOT_SOLID);
    phase_lines(p, 0, o->s);
    return fx_plot_save_in(p, o->dir, file, err);
}

static int plots(const fx_sw_out *o, fx_err *err)
{
    const char *rel[] = {"rx", "ry", "rz"}, *rel_l[] = {"x (lateral)", "y (normal)", "z (lateral)"};
    const char *thr[FX_SW_MAX_MODULES], *fuel[FX_SW_MAX_MODULES];
    int n = o->s->nmod, rc;
    for (int i = 0; i < n; i++) { thr[i] = o->names[2 * i]; fuel[i] = o->names[2 * i + 1]; }
    const char *f[] = {"f_contact"}, *d[] = {"defl_centre", "defl_max"}, *dl[] = {"centre node", "deepest node"};
    const char *pg[] = {"perigee_km"};
    if ((rc = plot_one(o, "relative.png", "debris centre relative to the membrane centre (sweeper axes)", "m", rel, rel_l, o->s->dim == 3 ? 3 : 2, err)))
        return rc;
    if ((rc = plot_one(o, "contact_force.png", "membrane contact force on the debris", "N", f, NULL, 1, err))) return rc;
    if ((rc = plot_one(o, "deflection.png", "membrane deflection", "m", d, dl, 2, err))) return rc;
    if ((rc = plot_one(o, "thrust.png", "thrust per module", "N", thr, thr, n, err))) return rc;
    if ((rc = plot_one(o, "fuel.png", "fuel mass per module", "kg", fuel, fuel, n, err))) return rc;
    return plot_one(o, "perigee.png", "debris osculating perigee altitude", "km", pg, NULL, 1, err);
}

int fx_sw_out_close(fx_sw_out *o, fx_run *r, int run_rc, fx_err *err)
{
    /* every other output first, so the summary's status covers them all */
    fx_err e;
    int rc = fx_events_close(&o->ev, r->w, &e);
    if (!rc) rc = fx_csv_close(&o->ts.csv, &e);
    if (!rc) rc = plots(o, &e);
    int first = rc && !run_rc; /* an output failed in a run that was ok: its error is the run's */
    if (first) {
        run_rc = rc;
        r->err = e;
    }
    char path[1200];
    cJSON *js = fx_sw_summary(o->s, r, run_rc);
    int src = fx_summary_write(js, fx_path(path, sizeof path, o->dir, "summary.json"), err);
    cJSON_Delete(js);
    fx_series_close(&o->ts, NULL);
    if (src) return src;
    if (first) *err = e; /* later failures after the first are not repeated */
    return run_rc;
}

int fx_sw_out_frame(fx_frames *f, const fx_sweeper *s, fx_run *r)
{
    fx_membrane_stats st;
    fx_membrane_stats_get(s->membrane, &st);
    char l0[96], l1[96], l2[96];
    snprintf(l0, sizeof l0, "t = %7.2f s   %s   phase: %s", r->w->t, fx_cfg_s(s->cfg, "model"), fx_sw_phase_name(s->c.phase));
    snprintf(l1, sizeof l1, "contact %7.1f N   deflection %5.3f m   dv %7.2f / %.2f m/s", fx_v3_norm(st.f_contact),
             fx_membrane_max_deflection(s->membrane), s->c.dv_sensed, s->cp.dv_target);
    snprintf(l2, sizeof l2, "perigee %7.1f km", fx_sw_perigee(s) / 1e3);
    const char *lines[3] = {l0, l1, l2};
    fx_err err;
    int rc = fx_frames_write(f, r->w, lines, 3, &err);
    if (rc) r->err = err;
    return rc;
}
