/* flex/contact.c — compliant contact, friction and rigid contact joints.
 *
 * Design note. With d scaled by (m* v0^2/k)^(2/5) and t by that length over
 * v0, the Hunt–Crossley impact becomes x'' = -x^1.5 (1 + c x') with c = chi v0
 * (docs/model.md §4), so the restitution is e = g(c) for every mass, stiffness
 * and speed. g is monotone (more damping, less rebound), so the exact damping
 * c = g^-1(e) is a bracketed root, solved once per model. The force never
 * pulls: max(0, 1 + c x') in the dimensionless form, max(0, F) in the node.
 *
 * A light membrane node against a heavy body makes the damping term stiff
 * (chi k d^1.5 h / m >> 1 in a millisecond), and so does a regularized stick
 * law; both are linear in the node's velocity at fixed penetration, so they
 * are taken implicitly (backward Euler in velocity) in closed form. Only the
 * elastic k d^1.5 stays explicit, with a frequency the membrane sub-steps for. */
#include "contact.h"

#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

int fx_damping_model(const char *s)
{
    if (!strcmp(s, "exact")) return FX_DAMP_EXACT;
    if (!strcmp(s, "flores")) return FX_DAMP_FLORES;
    if (!strcmp(s, "hunt-crossley")) return FX_DAMP_HC;
    if (!strcmp(s, "lankarani-nikravesh")) return FX_DAMP_LN;
    return -1;
}

double fx_hertz_k(double E1, double nu1, double E2, double nu2, double R1, double R2)
{
    double Es = 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
    double Rs = 1.0 / (1.0 / R1 + (isinf(R2) ? 0.0 : 1.0 / R2));
    return 4.0 / 3.0 * Es * sqrt(Rs);
}

double fx_hertz_duration(double mstar, double k, double v0)
{
    return FX_TAU_HERTZ * pow(mstar / k, 0.4) * pow(v0, -0.2);
}

/* ---- the dimensionless impact ---- */

static int impact_rhs(double t, const double y[], double dy[], void *params)
{
    (void)t;
    double c = *(const double *)params;
    double x = y[0] > 0 ? y[0] : 0.0, s = 1.0 + c * y[1];
    dy[0] = y[1];
    dy[1] = -x * sqrt(x) * (s > 0 ? s : 0.0);
    return GSL_SUCCESS;
}

int fx_impact_dimless(double c, double *e, double *tau)
{
    gsl_odeiv2_system sys = {impact_rhs, NULL, 2, &c};
    gsl_odeiv2_step *st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
    gsl_odeiv2_control *ct = gsl_odeiv2_control_y_new(1e-13, 1e-12);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(2);
    double y[2] = {0.0, 1.0}, t = 0, h = 1e-3;
    int rc = FX_ENUMERIC;
    /* Contact ends when x < 0; from x = 0 on the motion is force-free, so the
     * exit speed is x' there and the crossing time is t - x / x'. */
    for (int k = 0; k < 1000000; k++) {
        if (gsl_odeiv2_evolve_apply(ev, ct, st, &sys, &t, 1e3, &h, y) != GSL_SUCCESS) break;
        if (h > 0.01) h = 0.01;
        if (t > 0 && y[0] < 0) {
            *e = -y[1];
            *tau = t - y[0] / y[1];
            rc = FX_OK;
            break;
        }
    }
    gsl_odeiv2_evolve_free(ev);
    gsl_odeiv2_control_free(ct);
    gsl_odeiv2_step_free(st);
    return rc;
}

static double g_minus(double c, void *params)
{
    double e, tau;
    if (fx_impact_dimless(c, &e, &tau)) return NAN;
    return e - *(const double *)params;
}

int fx_restitution_inverse(double e, double *c, fx_err *err)
{
    if (!(e > 0 && e <= 1)) return fx_errf(err, FX_EINPUT, "contact.e = %g: must be in (0, 1]", e);
    if (e == 1) { *c = 0; return FX_OK; }
    double hi = 1.0;
    while (g_minus(hi, &e) > 0 && hi < 1e6) hi *= 2;
    gsl_function F = {g_minus, &e};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &F, 0.0, hi);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
        gsl_root_fsolver_iterate(s);
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-13, 1e-11);
    }
    *c = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    if (status != GSL_SUCCESS) return fx_errf(err, FX_ENUMERIC, "contact.e = %g: restitution root did not converge", e);
    return FX_OK;
}

double fx_damping_c(int model, double e, double c_exact)
{
    switch (model) {
    case FX_DAMP_FLORES: return 8.0 * (1 - e) / (5.0 * e);   /* docs/model.md §4 */
    case FX_DAMP_HC: return 1.5 * (1 - e);                   /* 3(1-e)/2 */
    case FX_DAMP_LN: return 0.75 * (1 - e * e);              /* 3(1-e^2)/4 */
    default: return c_exact;
    }
}

int fx_contact_model_init(fx_contact_model *m, const fx_contact_params *p, fx_err *err)
{
    memset(m, 0, sizeof *m);
    if (!(p->k > 0) || !isfinite(p->k)) return fx_errf(err, FX_EINPUT, "contact stiffness k = %g: must be > 0 (N/m^1.5)", p->k);
    if (p->damping < FX_DAMP_EXACT || p->damping > FX_DAMP_LN)
        return fx_errf(err, FX_EINPUT, "contact.damping = %d: unknown model", p->damping);
    if (!(p->v_min > 0)) return fx_errf(err, FX_EINPUT, "contact.v_min = %g: must be > 0 (m/s)", p->v_min);
    if (!(p->mu_k >= 0)) return fx_errf(err, FX_EINPUT, "contact.mu_k = %g: must be >= 0", p->mu_k);
    if (!(p->mu_s >= p->mu_k))
        return fx_errf(err, FX_EINPUT, "contact.mu_s = %g: must be >= contact.mu_k = %g", p->mu_s, p->mu_k);
    if (!(p->v_stick > 0)) return fx_errf(err, FX_EINPUT, "contact.v_stick = %g: must be > 0 (m/s)", p->v_stick);
    if (p->damping == FX_DAMP_FLORES && !(p->e > 0))
        return fx_errf(err, FX_EINPUT, "contact.e = %g: Flores damping needs e > 0", p->e);
    int rc = fx_restitution_inverse(p->e, &m->c_exact, err);
    if (rc) return rc;
    m->p = *p;
    m->c = fx_damping_c(p->damping, p->e, m->c_exact);
    return FX_OK;
}

double fx_contact_chi(const fx_contact_model *m, double v0)
{
    return m->c / (v0 > m->p.v_min ? v0 : m->p.v_min);
}

double fx_contact_energy(const fx_contact_model *m, double d)
{
    return d > 0 ? 0.4 * m->p.k * d * d * sqrt(d) : 0.0;
}

double fx_friction_update(const fx_contact_model *m, double mass, double h, double fn, double w[3], double f_t[3])
{
    double ws = fx_v3_norm(w), hm = h / mass;
    fx_v3_set(f_t, 0, 0, 0);
    if (!(fn > 0) || ws == 0) return 0.0;
    double cst = m->p.mu_s * fn / m->p.v_stick; /* N s/m, the stick regime's viscosity */
    double ws_stick = ws / (1.0 + hm * cst);
    double fmag;
    if (ws_stick <= m->p.v_stick) {
        fmag = cst * ws_stick;
    } else if (ws - hm * m->p.mu_k * fn > m->p.v_stick) {
        fmag = m->p.mu_k * fn;
    } else {
        /* between the two branches of the jump mu_s -> mu_k: end at v_stick */
        fmag = (ws - m->p.v_stick) / hm;
    }
    fx_v3_scale(f_t, w, -fmag / ws);
    fx_v3_axpy(w, hm, f_t);
    return fmag;
}

double fx_contact_node_update(const fx_contact_model *m, double mass, double h, double d, double chi,
                              const double n[3], const double v_s[3], double v[3], double f[3])
{
    double rel[3], w[3], ft[3], hm = h / mass;
    fx_v3_set(f, 0, 0, 0);
    if (!(d > 0)) return 0.0;
    fx_v3_sub(rel, v, v_s);
    double u = fx_v3_dot(rel, n);          /* normal relative speed, < 0 approaching */
    double fel = m->p.k * d * sqrt(d);     /* k d^1.5 */
    double damp = chi * fel;               /* N s/m: F = fel + chi fel d', d' = -u */
    if (fel - damp * u <= 0) return 0.0;   /* separating faster than the damper allows: no pull */
    double un = (u + hm * fel) / (1.0 + hm * damp);
    double fn = fel - damp * un;
    fx_v3_copy(w, rel);
    fx_v3_axpy(w, -u, n);                  /* tangential relative velocity */
    fx_friction_update(m, mass, h, fn, w, ft);
    /* new relative velocity = un n + w; back to the node's frame */
    for (int k = 0; k < 3; k++) {
        v[k] = v_s[k] + un * n[k] + w[k];
        f[k] = fn * n[k] + ft[k];
    }
    return fn;
}

/* ---- rigid contact joints ---- */

int fx_rigid_contact_collide(fx_world *w, fx_rigid_contact *rc, dGeomID a, dGeomID b)
{
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (ba && ba == bb) return 0;
    if (!ba && !bb) return 0;
    dContactGeom cg[16];
    int max = rc->max_contacts > 0 && rc->max_contacts <= 16 ? rc->max_contacts : 4;
    int n = dCollide(a, b, max, cg, sizeof cg[0]);
    double kh = w->h * rc->k;
    for (int i = 0; i < n; i++) {
        dContact c;
        memset(&c, 0, sizeof c);
        c.geom = cg[i];
        dVector3 va = {0, 0, 0}, vb = {0, 0, 0};
        if (ba) dBodyGetPointVel(ba, cg[i].pos[0], cg[i].pos[1], cg[i].pos[2], va);
        if (bb) dBodyGetPointVel(bb, cg[i].pos[0], cg[i].pos[1], cg[i].pos[2], vb);
        double rel[3] = {va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]}, nrm[3] = {cg[i].normal[0], cg[i].normal[1], cg[i].normal[2]};
        fx_v3_axpy(rel, -fx_v3_dot(rel, nrm), nrm);
        double slip = fx_v3_norm(rel);
        c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
        c.surface.mu = slip < rc->v_stick ? rc->mu_s : rc->mu_k;
        if (slip >= rc->v_stick) {
            /* friction direction 1 along the slip: the pyramid then bounds the
             * sliding force by exactly mu_k N (no sqrt(2) corner) */
            c.surface.mode |= dContactFDir1;
            for (int k = 0; k < 3; k++) c.fdir1[k] = rel[k] / slip;
        }
        c.surface.soft_erp = kh / (kh + rc->c);
        c.surface.soft_cfm = 1.0 / (kh + rc->c);
        dJointID j = dJointCreateContact(w->ode, w->contacts, &c);
        dJointAttach(j, ba, bb);
        rc->ncontacts++;
    }
    return n;
}
