/* scenarios/campaign/campaign_run.c — the campaign loop (docs/campaign.md):
 * per target the transfer, the stopping rule, the simulated capture (the
 * sweeper in process, writing its own run directory exactly as
 * flexode-sweeper does), the orbits after departure and the recovery. */
#include "campaign_run.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "orbit.h"
#include "render.h"
#include "run.h"
#include "sweeper.h"
#include "sweeper_out.h"

typedef struct cap {
    fx_sweeper sw;
    fx_sw_out out;
    fx_frames *frames;
    fx_config cfg;
} cap;

static int sample_cb(fx_run *r, void *data)
{
    return fx_sw_out_sample(&((cap *)data)->out, r);
}

static int stop_cb(fx_run *r, void *data)
{
    (void)r;
    return fx_sw_finished(&((cap *)data)->sw);
}

static int frame_cb(fx_run *r, void *data)
{
    cap *a = data;
    return fx_sw_out_frame(a->frames, &a->sw, r);
}

/* Dry mass of the sweeper (stack without fuel + membrane interior). */
static double dry_mass(const fx_sweeper *s)
{
    double f = 0;
    for (int i = 0; i < s->nmod; i++) f += s->fuel[i];
    return fx_sw_stack_mass(s) + fx_membrane_mass(s->membrane) - fx_membrane_boundary_mass(s->membrane) - f;
}

int fx_camp_prepare(fx_campaign *c, const fx_camp_input *in, const fx_cli *cli, fx_err *err)
{
    memset(c, 0, sizeof *c);
    c->in = in;
    c->cli = cli;
    double fuel = fx_cfg_d(&in->cfg, "fuel");
    for (int j = 0; j < in->norder; j++) {
        int t = in->order[j];
        cap a;
        memset(&a, 0, sizeof a);
        int rc = fx_camp_capture_config(in, t, fuel, &a.cfg, err);
        if (!rc && (rc = fx_sw_build(&a.sw, &a.cfg, err))) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            rc = fx_errf(err, rc, "targets.%d (%s): %s", t + 1, fx_cfg_s(&in->tcfg[t], "name"), inner);
        }
        if (!rc && in->frames) rc = fx_frames_check(&a.cfg, cli, a.sw.w, err);
        if (!rc && j == 0) {
            c->nmod = a.sw.nmod;
            c->isp = a.sw.isp;
            c->dry = dry_mass(&a.sw);
        }
        if (a.sw.w) fx_sw_free(&a.sw);
        fx_config_free(&a.cfg);
        if (rc) return rc;
    }
    c->fuel0 = fuel * c->nmod;
    return FX_OK;
}

/* ---- one capture ---- */

static void world_momentum_split(const fx_sweeper *s, double p_deb[3], double p_sw[3])
{
    double p[3];
    fx_world_momentum(s->w, p);
    fx_body_momentum(s->debris, p_deb);
    fx_v3_sub(p_sw, p, p_deb);
}

static void osculating(const fx_sweeper *s, const fx_body *b, const fx_elements *tgt, fx_elements *e)
{
    const dReal *x = dBodyGetPosition(b->id), *v = dBodyGetLinearVel(b->id);
    double xp[3] = {x[0], x[1], x[2]}, vp[3] = {v[0], v[1], v[2]}, r[3], va[3];
    fx_camp_inertial(s->orbit.r0, s->orbit.n, tgt->i, tgt->raan, s->w->t, xp, vp, r, va);
    fx_camp_elements(s->orbit.mu, r, va, e);
}

static int run_capture(fx_campaign *c, fx_camp_leg *L, const fx_elements *tgt, double fuel_per_module, const char *dir,
                       fx_err *err)
{
    static cap a; /* large; one capture at a time */
    memset(&a, 0, sizeof a);
    const fx_camp_input *in = c->in;
    int rc = fx_camp_capture_config(in, L->target, fuel_per_module, &a.cfg, err);
    if (!rc) rc = fx_sw_build(&a.sw, &a.cfg, err);
    if (!rc) rc = fx_outdir_prepare(dir, &dir, err); /* inside the campaign's directory: created in place */
    if (!rc && in->frames && !(a.frames = fx_frames_open(dir, c->cli, &a.cfg, err))) rc = FX_EINPUT;
    if (!rc) rc = fx_sw_out_open(&a.out, &a.sw, dir, err);
    if (rc) {
        if (a.sw.w) fx_sw_free(&a.sw);
        fx_config_free(&a.cfg);
        return rc == FX_EINPUT ? FX_EIO : rc;
    }
    fx_sweeper *s = &a.sw;
    L->fuel_cap0 = 0;
    for (int i = 0; i < s->nmod; i++) L->fuel_cap0 += s->fuel0[i];
    L->m_debris = s->debris_mass;
    L->m_sweeper0 = dry_mass(s) + L->fuel_cap0;
    const dReal *v0 = dBodyGetLinearVel(s->debris->id);
    double vd0[3] = {v0[0], v0[1], v0[2]}, pd0[3], ps0[3];
    world_momentum_split(s, pd0, ps0);
    char label[96];
    snprintf(label, sizeof label, "flexode-campaign %s", L->name);
    fx_run run = {
        .w = s->w,
        .label = label,
        .vtk_dir = c->cli->vtk ? dir : NULL,
        .duration = fx_cfg_d(&a.cfg, "run.duration"),
        .sample_dt = fx_cfg_d(&a.cfg, "run.sample_dt"),
        .frame_dt = a.frames ? 1.0 / c->cli->fps : 0,
        .quiet = c->cli->quiet,
        .blowup = 10.0,
        .sample = sample_cb,
        .frame = a.frames ? frame_cb : NULL,
        .stop = stop_cb,
        .data = &a,
    };
    int run_rc = fx_run_loop(&run);
    if (run_rc) snprintf(L->error, sizeof L->error, "%s", run.err.msg);
    fx_err e2 = {{0}};
    int orc = fx_sw_out_close(&a.out, &run, run_rc, &e2);
    if (a.frames && fx_frames_close(a.frames, c->cli->video, c->cli->quiet, &e2) && !orc) orc = FX_EIO;
    if (orc == FX_EINTR) orc = FX_OK; /* the run's own status, below */
    /* results, from the bodies themselves */
    L->fuel_cap1 = 0;
    for (int i = 0; i < s->nmod; i++) L->fuel_cap1 += s->fuel[i];
    L->m_sweeper1 = dry_mass(s) + L->fuel_cap1;
    snprintf(L->verdict, sizeof L->verdict, "%s", run_rc ? "numerical_failure" : s->c.verdict);
    L->captured = s->c.captured;
    L->capture_ok = !run_rc && s->c.phase == FX_PH_DONE;
    double J[3];
    fx_membrane_contact_impulse(s->membrane, s->debris, J);
    L->dv_delivered = fx_v3_dot(J, s->c.s_dir) / s->debris_mass;
    L->dv_target = s->cp.dv_target;
    L->debris_perigee0 = s->perigee0;
    const dReal *v1 = dBodyGetLinearVel(s->debris->id);
    double pd1[3], ps1[3];
    world_momentum_split(s, pd1, ps1);
    for (int k = 0; k < 3; k++) {
        L->dv_debris[k] = v1[k] - vd0[k];
        L->dp_sweeper[k] = ps1[k] - ps0[k];
        L->dp_debris[k] = pd1[k] - pd0[k];
        L->p_prop[k] = s->p_prop[k];
        L->thrust_impulse[k] = 0;
        for (int i = 0; i < s->nmod; i++) L->thrust_impulse[k] += s->thr[i]->impulse[k];
    }
    osculating(s, s->debris, tgt, &L->debris_after);
    osculating(s, s->stack, tgt, &L->sweeper_after);
    L->t_end = s->w->t;
    L->wall_s = run.wall_s;
    fx_sw_free(s);
    fx_config_free(&a.cfg);
    if (orc) { *err = e2; return orc; }
    if (run_rc == FX_EINTR) { *err = run.err; return FX_EINTR; }
    return run_rc ? FX_ENUMERIC : FX_OK;
}

/* ---- the campaign ---- */

static void log_line(const fx_campaign *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void log_line(const fx_campaign *c, const char *fmt, ...)
{
    if (c->cli->quiet) return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "flexode-campaign: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static void analytic(fx_campaign *c)
{
    const fx_camp_input *in = c->in;
    static fx_mission_params p;
    memset(&p, 0, sizeof p);
    snprintf(p.parking.name, sizeof p.parking.name, "parking");
    p.parking = c->parking;
    for (int j = 0; j < in->norder; j++) fx_camp_target_orbit(&in->tcfg[in->order[j]], &p.targets[j]);
    p.ntargets = in->norder;
    p.rp_deorbit = FX_R_EARTH + fx_cfg_d(&in->cfg, "campaign.reentry_altitude");
    double reserve = fmin(fx_cfg_d(&in->cfg, "campaign.reserve"), c->fuel0);
    p.dry = c->dry + reserve;
    p.fuel = c->fuel0 - reserve;
    p.isp = isfinite(c->isp) ? c->isp : 1e300;
    p.phasing_revs = fx_cfg_i(&in->cfg, "campaign.phasing_revs");
    fx_err err;
    c->analytic_removable = 0;
    if (fx_mission_run(&p, c->analytic, &err)) return; /* checked already; cannot happen */
    for (int j = 0; j < in->norder && c->analytic[j].feasible; j++) c->analytic_removable++;
}

static void dir_name(char *buf, size_t n, const char *out, int j, const char *name)
{
    snprintf(buf, n, "%s/captures/%02d-%s", out, j + 1, name);
}

int fx_camp_run(fx_campaign *c, const char *out, fx_err *err)
{
    const fx_camp_input *in = c->in;
    const fx_config *cf = &in->cfg;
    const double mu = FX_MU_EARTH;
    c->parking = (fx_elements){.rp = FX_R_EARTH + fx_cfg_d(cf, "parking.altitude")};
    snprintf(c->parking.name, sizeof c->parking.name, "parking");
    c->parking.ra = c->parking.rp;
    c->parking.i = fx_cfg_d(cf, "parking.inclination") * M_PI / 180;
    c->parking.raan = fx_cfg_d(cf, "parking.raan") * M_PI / 180;
    analytic(c);
    fx_elements cur = c->parking;
    double F = c->fuel0, reserve = fx_cfg_d(cf, "campaign.reserve"), margin = fx_cfg_d(cf, "campaign.deorbit_margin");
    double r_re = FX_R_EARTH + fx_cfg_d(cf, "campaign.reentry_altitude"), h_w = fx_cfg_d(cf, "campaign.working_altitude");
    double tol = fx_cfg_d(cf, "campaign.removal_tolerance");
    int abort_on_fail = !strcmp(fx_cfg_s(cf, "campaign.on_failure"), "abort"), rc = FX_OK;
    snprintf(c->stop_reason, sizeof c->stop_reason, "all_targets_visited");
    c->stop_at = -1;
    double t0 = fx_wall_now();
    for (int j = 0; j < in->norder; j++) {
        fx_camp_leg *L = &c->legs[j];
        memset(L, 0, sizeof *L);
        c->nlegs = j + 1;
        L->target = in->order[j];
        const fx_config *tc = &in->tcfg[L->target];
        if (*fx_cfg_s(tc, "name")) snprintf(L->name, sizeof L->name, "%s", fx_cfg_s(tc, "name"));
        else snprintf(L->name, sizeof L->name, "target%d", L->target + 1);
        fx_elements tgt;
        fx_camp_target_orbit(tc, &tgt);
        /* transfer and the stopping rule */
        fx_mission_transfer(fx_cfg_i(cf, "campaign.phasing_revs"), &cur, &tgt, &L->tr);
        L->fuel_before = F;
        L->fuel_transfer = fx_camp_burn_fuel(c->dry + F, L->tr.dv_leg, c->isp);
        L->dv_deorbit = fx_deorbit_dv(mu, tgt.rp, r_re);
        L->fuel_deorbit_pred = fx_camp_burn_fuel(c->dry + F - L->fuel_transfer + tgt.mass, L->dv_deorbit, c->isp);
        L->fuel_need = L->fuel_transfer + margin * L->fuel_deorbit_pred;
        if (F - reserve < L->fuel_need) {
            snprintf(L->verdict, sizeof L->verdict, "not_attempted");
            snprintf(c->stop_reason, sizeof c->stop_reason, "fuel");
            c->stop_at = j;
            log_line(c, "[%d/%d] %s: stop: %.3f kg usable < %.3f kg (transfer %.3f + %.2f x de-orbit %.3f)", j + 1,
                     in->norder, L->name, F - reserve, L->fuel_need, L->fuel_transfer, margin, L->fuel_deorbit_pred);
            break;
        }
        L->attempted = 1;
        F -= L->fuel_transfer;
        L->fuel_after_transfer = F;
        log_line(c, "[%d/%d] %s: transfer %.2f m/s, fuel %.2f -> %.2f kg; capture at %.0f km ...", j + 1, in->norder,
                 L->name, L->tr.dv_leg, L->fuel_before, F, (tgt.rp - FX_R_EARTH) / 1e3);
        dir_name(L->dir, sizeof L->dir, out, j, L->name);
        rc = run_capture(c, L, &tgt, F / c->nmod, L->dir, err);
        if (rc && rc != FX_ENUMERIC) return rc;
        L->fuel_capture = L->fuel_cap0 - L->fuel_cap1;
        F = L->fuel_cap1;
        L->fuel_after_capture = F;
        L->removed = L->capture_ok && L->debris_after.rp - r_re <= tol;
        c->removed += L->removed;
        /* recovery to the working orbit */
        double rw = h_w > 0 ? FX_R_EARTH + h_w : L->sweeper_after.ra;
        L->dv_recovery = fx_camp_recovery_dv(mu, L->sweeper_after.rp, L->sweeper_after.ra, rw);
        L->fuel_recovery = fx_camp_burn_fuel(c->dry + F, L->dv_recovery, c->isp);
        log_line(c, "[%d/%d] %s: %s, dv %.3f m/s, debris perigee %.1f km, sweeper %.1f x %.1f km, fuel %.2f kg, %.1f s wall",
                 j + 1, in->norder, L->name, L->verdict, L->dv_delivered, (L->debris_after.rp - FX_R_EARTH) / 1e3,
                 (L->sweeper_after.rp - FX_R_EARTH) / 1e3, (L->sweeper_after.ra - FX_R_EARTH) / 1e3, F, L->wall_s);
        if (rc == FX_ENUMERIC) {
            snprintf(c->stop_reason, sizeof c->stop_reason, "numerical_failure");
            c->stop_at = j;
            fx_errf(err, FX_ENUMERIC, "target %s: %s", L->name, L->error);
            break;
        }
        if (F - reserve < L->fuel_recovery) {
            L->fuel_recovery = 0;
            L->fuel_after = F;
            cur = L->sweeper_after;
            snprintf(c->stop_reason, sizeof c->stop_reason, "stranded");
            c->stop_at = j;
            log_line(c, "[%d/%d] %s: stop: recovery %.2f m/s needs more than the %.3f kg usable: the sweeper stays on %.1f x %.1f km",
                     j + 1, in->norder, L->name, L->dv_recovery, F - reserve, (cur.rp - FX_R_EARTH) / 1e3, (cur.ra - FX_R_EARTH) / 1e3);
            break;
        }
        L->recovered = 1;
        F -= L->fuel_recovery;
        L->fuel_after = F;
        cur = L->sweeper_after;
        cur.rp = cur.ra = rw;
        cur.argp = 0;
        if (!L->capture_ok && abort_on_fail) {
            snprintf(c->stop_reason, sizeof c->stop_reason, "capture_failed");
            c->stop_at = j;
            break;
        }
    }
    c->fuel_left = F;
    c->final_orbit = cur;
    c->wall_s = fx_wall_now() - t0;
    return rc;
}
