/* scenarios/sweeper/control.c — fuel, the phase machine and thrust allocation.
 *
 * Design note. With a massless membrane between debris (m_d) and stack (M_s)
 * and the contact force F along the membrane normal, the thrust
 *   T = -(M_s + m_d) a s + M_s kd_n v_n n + M_s (kp_l r_lat + kd_l v_lat)
 * (s = push direction, n = membrane normal = -s) turns the relative motion
 * into r'' = -(F - m_d a)/m_red - kd_n r': a spring-damper about the contact
 * force that gives the debris the stack's acceleration a. The membrane is
 * the spring; kd_n damps the capture bounce; the lateral PD moves the
 * membrane centre under the debris. Capture holds with a small a
 * (capture.push), the burn ramps a up, departure cuts thrust and the
 * membrane's stored energy throws the debris off. Attitude: PD on the
 * rotation from the desired frame (membrane normal along the burn's
 * opposite). Allocation: the minimum-norm module forces for the body-frame
 * force and torque (SVD pseudo-inverse), scaled down together when a module
 * would exceed its limit. */
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "sweeper.h"

typedef struct sense {
    double r_b[3], v_b[3];   /* debris relative to the membrane centre, stack axes (1: normal) */
    double n_w[3];           /* membrane normal, world */
    double R[9];             /* stack rotation */
    fx_membrane_stats st;
    double defl, fc, lat, vrel;
    int touching;
    double Ms;               /* kg, stack + membrane interior */
} sense;

double fx_sw_tank_burn(fx_thruster *t, double isp, double h, double *fuel, double p_prop[3])
{
    double f = fx_v3_norm(t->f_w);
    if (!(f > 0) || !isfinite(isp)) return 0;
    double dm = f * h / (isp * FX_G0); /* m' = -|F| / (Isp g0) */
    if (dm > *fuel) dm = *fuel;
    *fuel -= dm;
    double v[3];
    fx_body_point_vel_w(t->body, t->point_g, v);
    fx_v3_axpy(p_prop, dm, v); /* the propellant leaves with the module's velocity */
    return dm;
}

static void burn_fuel(fx_sweeper *s)
{
    int changed = 0;
    for (int i = 0; i < s->nmod; i++) {
        double f = fx_v3_norm(s->thr[i]->f_w);
        if (isfinite(s->isp)) s->fuel_int[i] += f * s->w->h / (s->isp * FX_G0);
        changed |= fx_sw_tank_burn(s->thr[i], s->isp, s->w->h, &s->fuel[i], s->p_prop) > 0;
    }
    if (changed) fx_sw_update_mass(s);
}

static void measure(fx_sweeper *s, sense *m)
{
    fx_sw_relative(s, m->r_b, m->v_b);
    fx_body_rot(s->stack, m->R);
    fx_membrane_normal_w(s->membrane, m->n_w);
    fx_membrane_stats_get(s->membrane, &m->st);
    m->defl = fx_membrane_max_deflection(s->membrane);
    m->fc = fx_v3_norm(m->st.f_contact);
    m->lat = s->dim == 3 ? hypot(m->r_b[0], m->r_b[2]) : fabs(m->r_b[0]);
    m->vrel = fx_v3_norm(m->v_b);
    m->touching = m->st.ncontact > 0;
    double mi = fx_membrane_mass(s->membrane) - fx_membrane_boundary_mass(s->membrane);
    m->Ms = fx_body_mass(s->stack) + mi;
}

static void track(fx_sweeper *s, const sense *m)
{
    fx_sw_ctrl *c = &s->c;
    if (m->fc > c->f_peak) c->f_peak = m->fc;
    if (m->defl > c->defl_peak) c->defl_peak = m->defl;
    if (m->st.depth_max > c->depth_peak) c->depth_peak = m->st.depth_max;
    if (m->touching) c->t_nocontact = -1;
    else if (c->t_nocontact < 0) c->t_nocontact = s->w->t;
}

/* ---- phases ---- */

static void enter(fx_sweeper *s, int phase)
{
    s->c.phase = phase;
    s->c.t_phase = s->w->t;
    s->c.t_phase_start[phase] = s->w->t;
}

static void fail(fx_sweeper *s, const char *why, const sense *m)
{
    fx_world_event(s->w, "failure", "%s phase=%s lateral=%.4g deflection=%.4g", why, fx_sw_phase_name(s->c.phase), m->lat, m->defl);
    snprintf(s->c.verdict, sizeof s->c.verdict, "%s", why);
    enter(s, FX_PH_FAILED);
}

/* Failure tests shared by capture and burn; 1 when the run failed. */
static int held(fx_sweeper *s, const sense *m)
{
    double t = s->w->t;
    if (m->lat > s->cp.slip_r || (s->c.t_nocontact >= 0 && t - s->c.t_nocontact > s->cp.lost_t)) {
        fail(s, "slipped_off", m);
        return 0;
    }
    if (m->defl > s->cp.max_defl) {
        fail(s, "deflection_exceeded", m);
        return 0;
    }
    for (int i = 0; i < s->nmod; i++)
        if (s->fuel0[i] > 0 && s->fuel[i] <= 0 && isfinite(s->isp)) {
            fail(s, "fuel_out", m);
            return 0;
        }
    return 1;
}

/* Unit vector against the debris's orbital (inertial) velocity, LVLH axes. */
static void retrograde(const fx_sweeper *s, double d[3])
{
    const dReal *x = dBodyGetPosition(s->debris->id), *v = dBodyGetLinearVel(s->debris->id);
    double n = s->orbit.n;
    fx_v3_set(d, -(v[0] - n * x[1]), -(v[1] + n * (s->orbit.r0 + x[0])), -v[2]);
    fx_v3_scale(d, d, 1.0 / fx_v3_norm(d));
}

static void phase_approach(fx_sweeper *s, const sense *m)
{
    if (m->touching) {
        s->c.t_contact0 = s->w->t;
        fx_world_event(s->w, "contact", "nodes=%d speed=%.4g", m->st.ncontact, m->vrel);
        enter(s, FX_PH_CAPTURE);
    } else if (s->w->t - s->c.t_phase > s->cp.t_approach) {
        fail(s, "no_contact", m);
    }
}

/* Sensed dv along the push direction (what an accelerometer on the debris
 * integrates): the capture's share counts towards the de-orbit too. */
static void sense_dv(fx_sweeper *s, const sense *m, const double dir[3])
{
    s->c.dv_sensed += fx_v3_dot(m->st.f_contact, dir) * s->w->h / s->debris_mass;
}

static void phase_capture(fx_sweeper *s, const sense *m)
{
    double t = s->w->t, push[3];
    fx_v3_scale(push, m->n_w, -1);
    sense_dv(s, m, push);
    if (!held(s, m)) return;
    int calm = m->touching && m->vrel < s->cp.v_tol && m->lat < s->cp.r_tol;
    if (!calm) s->c.t_settle = -1;
    else if (s->c.t_settle < 0) s->c.t_settle = t;
    if (calm && t - s->c.t_settle >= s->cp.settle_t) {
        s->c.captured = 1;
        fx_world_event(s->w, "captured", "lateral=%.4g speed=%.4g deflection=%.4g", m->lat, m->vrel, m->defl);
        retrograde(s, s->c.s_dir);
        enter(s, FX_PH_BURN);
    } else if (t - s->c.t_phase > s->cp.t_capture) {
        fail(s, "capture_timeout", m);
    }
}

/* Extra dv the release will add: the stored energy ~ F w / 2 shared as
 * m_red v_rel^2 / 2, of which the debris keeps v_rel M_s / (M_s + m_d). */
static double kick_estimate(const fx_sweeper *s, const sense *m)
{
    double md = s->debris_mass, mred = md * m->Ms / (md + m->Ms);
    double vrel = sqrt(m->fc * m->defl / mred);
    return vrel * m->Ms / (m->Ms + md);
}

static void phase_burn(fx_sweeper *s, const sense *m)
{
    if (!held(s, m)) return;
    retrograde(s, s->c.s_dir);
    sense_dv(s, m, s->c.s_dir);
    if (s->c.dv_sensed + kick_estimate(s, m) >= s->cp.dv_target) {
        fx_world_event(s->w, "burn_end", "dv=%.6g kick_estimate=%.4g", s->c.dv_sensed, kick_estimate(s, m));
        enter(s, FX_PH_DEPARTURE);
    } else if (s->w->t - s->c.t_phase > s->cp.t_burn) {
        fail(s, "burn_timeout", m);
    }
}

/* Distance from the debris's surface to the membrane plane (its support
 * along the normal is taken from its shape and attitude). */
static double gap(const fx_sweeper *s, const sense *m)
{
    double R[9], nb[3], sup;
    fx_body_rot(s->debris, R);
    fx_m3_tmul(nb, R, m->n_w);
    const double *d = s->debris_dims;
    if (s->debris_shape == FX_SHAPE_CYLINDER)
        sup = fabs(nb[2]) * 0.5 * d[1] + d[0] * sqrt(fmax(0.0, 1 - nb[2] * nb[2]));
    else
        sup = 0.5 * (fabs(nb[0]) * d[0] + fabs(nb[1]) * d[1] + fabs(nb[2]) * d[2]);
    return -m->r_b[1] - sup;
}

static void phase_departure(fx_sweeper *s, const sense *m)
{
    double t = s->w->t;
    if (!s->c.released && s->c.t_nocontact >= 0 && t - s->c.t_nocontact > 0.5) {
        s->c.released = 1;
        s->c.t_contact1 = s->c.t_nocontact;
        s->c.v_sep = -m->v_b[1];
        fx_world_event(s->w, "release", "separation_speed=%.6g", s->c.v_sep);
    }
    if (s->c.released && gap(s, m) > s->cp.clearance) {
        fx_world_event(s->w, "clear", "gap=%.4g", gap(s, m));
        snprintf(s->c.verdict, sizeof s->c.verdict, "ok");
        enter(s, FX_PH_DONE);
    } else if (t - s->c.t_phase > s->cp.t_depart) {
        fail(s, s->c.released ? "departure_timeout" : "no_release", m);
    }
}

static double ramp(double x)
{
    return x >= 1 ? 1.0 : x <= 0 ? 0.0 : 0.5 * (1 - cos(M_PI * x));
}

/* ---- commands ---- */

static void force_command(fx_sweeper *s, const sense *m, double F[3])
{
    fx_sw_ctrl *c = &s->c;
    const fx_sw_ctrl_params *p = &s->cp;
    fx_v3_set(F, 0, 0, 0);
    if (c->phase != FX_PH_CAPTURE && c->phase != FX_PH_BURN) { c->a_cmd = 0; return; }
    double sdir[3];
    if (c->phase == FX_PH_BURN) {
        double tau = s->w->t - c->t_phase, g;
        if (p->burn_shaper.kind == FX_SHAPER_NONE) {
            double x = p->ramp > 0 ? tau / p->ramp : 1.0;
            g = ramp(x);
        } else { /* the ramp convolved with the shaper's impulses (docs/shaping.md §7) */
            g = fx_shaper_cosine_ramp(&p->burn_shaper, p->ramp, tau);
        }
        c->a_cmd = p->a_hold + (p->a_burn - p->a_hold) * g;
        fx_v3_copy(sdir, c->s_dir);
    } else {
        c->a_cmd = p->a_hold;
        fx_v3_scale(sdir, m->n_w, -1);
    }
    double vn = m->v_b[1], lat_b[3] = {m->r_b[0], 0, m->r_b[2]}, vlat_b[3] = {m->v_b[0], 0, m->v_b[2]}, lat[3], vlat[3];
    fx_m3_mul(lat, m->R, lat_b);
    fx_m3_mul(vlat, m->R, vlat_b);
    fx_v3_axpy(F, (m->Ms + s->debris_mass) * c->a_cmd, sdir);
    fx_v3_axpy(F, m->Ms * p->kd_n * vn, m->n_w);
    fx_v3_axpy(F, m->Ms * (c->phase == FX_PH_BURN ? p->kp_l_burn : p->kp_l), lat);
    fx_v3_axpy(F, m->Ms * p->kd_l, vlat);
}

/* Body-frame torque of the attitude PD. */
static void torque_command(fx_sweeper *s, const sense *m, double tau_b[3])
{
    double y[3], z[3] = {0, 0, 1}, x[3], Rd[9], E[9];
    if (s->c.phase >= FX_PH_BURN && s->c.captured) fx_v3_scale(y, s->c.s_dir, -1);
    else fx_v3_set(y, 0, 1, 0);
    fx_v3_axpy(z, -fx_v3_dot(z, y), y);
    fx_v3_scale(z, z, 1.0 / fx_v3_norm(z));
    fx_v3_cross(x, y, z);
    for (int r = 0; r < 3; r++) { Rd[3 * r] = x[r]; Rd[3 * r + 1] = y[r]; Rd[3 * r + 2] = z[r]; }
    /* E = Rd^T R; the error rotation vector is vee(E - E^T) / 2 */
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) E[3 * r + c] = Rd[r] * m->R[c] + Rd[3 + r] * m->R[3 + c] + Rd[6 + r] * m->R[6 + c];
    double th[3] = {0.5 * (E[7] - E[5]), 0.5 * (E[2] - E[6]), 0.5 * (E[3] - E[1])};
    const dReal *om = dBodyGetAngularVel(s->stack->id);
    double w_b[3], o[3] = {om[0], om[1], om[2]};
    fx_m3_tmul(w_b, m->R, o);
    dMass dm;
    dBodyGetMass(s->stack->id, &dm);
    double wn = s->cp.att_w, a[3];
    for (int k = 0; k < 3; k++) a[k] = -wn * wn * th[k] - 2 * s->cp.att_z * wn * w_b[k];
    for (int r = 0; r < 3; r++) tau_b[r] = dm.I[4 * r] * a[0] + dm.I[4 * r + 1] * a[1] + dm.I[4 * r + 2] * a[2];
}

/* A+ of A = [I ... I; [r1]x ... [rN]x] (6 x 3N), body axes, via the SVD of A^T. */
static void build_alloc(fx_sweeper *s)
{
    int n = 3 * s->nmod;
    gsl_matrix *At = gsl_matrix_calloc(n, 6), *V = gsl_matrix_alloc(6, 6);
    gsl_vector *S = gsl_vector_alloc(6), *work = gsl_vector_alloc(6);
    for (int i = 0; i < s->nmod; i++) {
        double r[3];
        fx_v3_sub(r, s->parts[s->nbars + i].c_g, s->stack->com_g);
        const double X[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
        for (int a = 0; a < 3; a++) {
            gsl_matrix_set(At, 3 * i + a, a, 1.0);
            for (int b = 0; b < 3; b++) gsl_matrix_set(At, 3 * i + b, 3 + a, X[a][b]);
        }
    }
    gsl_linalg_SV_decomp(At, V, S, work); /* At = U S V^T, U in At */
    double smax = gsl_vector_get(S, 0);
    for (int r = 0; r < n; r++)
        for (int c = 0; c < 6; c++) {
            double sum = 0;
            for (int k = 0; k < 6; k++) {
                double sk = gsl_vector_get(S, k);
                if (sk > 1e-9 * smax) sum += gsl_matrix_get(At, r, k) * gsl_matrix_get(V, c, k) / sk;
            }
            s->c.Aplus[6 * r + c] = sum; /* A+ = U S+ V^T */
        }
    gsl_matrix_free(At); gsl_matrix_free(V); gsl_vector_free(S); gsl_vector_free(work);
    fx_v3_copy(s->c.com_alloc, s->stack->com_g);
    s->c.alloc_ok = 1;
}

static void allocate(fx_sweeper *s, const sense *m, const double F_w[3], const double tau_b[3])
{
    double d[3], b[6], f[3 * FX_SW_MAX_MODULES], fmax = 0;
    fx_v3_sub(d, s->stack->com_g, s->c.com_alloc);
    if (!s->c.alloc_ok || fx_v3_norm(d) > 1e-4) build_alloc(s);
    fx_m3_tmul(b, m->R, F_w);
    fx_v3_copy(b + 3, tau_b);
    for (int r = 0; r < 3 * s->nmod; r++) {
        f[r] = 0;
        for (int c = 0; c < 6; c++) f[r] += s->c.Aplus[6 * r + c] * b[c];
    }
    for (int i = 0; i < s->nmod; i++) fmax = fmax > fx_v3_norm(f + 3 * i) ? fmax : fx_v3_norm(f + 3 * i);
    double k = fmax > s->fmax ? s->fmax / fmax : 1.0;
    for (int i = 0; i < s->nmod; i++) {
        double fw[3];
        fx_v3_scale(f + 3 * i, f + 3 * i, k);
        fx_m3_mul(fw, m->R, f + 3 * i);
        int dry = s->fuel[i] <= 0 && isfinite(s->isp);
        fx_v3_copy(s->thr[i]->force, dry ? (double[3]){0, 0, 0} : fw);
    }
}

int fx_sw_control(fx_world *w, void *data)
{
    fx_sweeper *s = data;
    sense m;
    (void)w;
    burn_fuel(s);
    measure(s, &m);
    track(s, &m);
    switch (s->c.phase) {
    case FX_PH_APPROACH: phase_approach(s, &m); break;
    case FX_PH_CAPTURE: phase_capture(s, &m); break;
    case FX_PH_BURN: phase_burn(s, &m); break;
    case FX_PH_DEPARTURE: phase_departure(s, &m); break;
    default: break;
    }
    double F[3], tau[3] = {0, 0, 0};
    force_command(s, &m, F);
    if (s->c.phase != FX_PH_FAILED && s->c.phase != FX_PH_DONE) torque_command(s, &m, tau);
    allocate(s, &m, F, tau);
    return FX_OK;
}

int fx_sw_finished(const fx_sweeper *s)
{
    return s->c.phase == FX_PH_DONE || s->c.phase == FX_PH_FAILED;
}
