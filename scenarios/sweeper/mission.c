/* scenarios/sweeper/mission.c — the dv budget (seed 001's sum of burns). */
#include "mission.h"

#include <string.h>

#include "orbit.h"

double fx_vis_viva(double mu, double r, double a)
{
    return sqrt(mu * (2.0 / r - 1.0 / a));
}

double fx_dv_plane(double v, double di)
{
    return 2.0 * v * sin(0.5 * fabs(di));
}

/* cos(theta) = cos^2 i + sin^2 i cos dO = 1 - 2 sin^2 i sin^2(dO/2), taken as
 * theta = 2 asin(sin i |sin(dO/2)|): exact zero at dO = 0, where acos of a
 * cosine one ulp below 1 would give 1e-8 rad. */
double fx_node_angle(double i, double dO)
{
    double s = fabs(sin(i) * sin(0.5 * dO));
    return 2.0 * asin(s > 1 ? 1 : s);
}

double fx_dv_argp(double mu, double rp, double ra, double dw)
{
    double e = (ra - rp) / (ra + rp), p = 2.0 * ra * rp / (ra + rp);
    return 2.0 * sqrt(mu / p) * e * fabs(sin(0.5 * dw));
}

double fx_dv_lower(double mu, double rp, double ra, double rb, double rn)
{
    return fx_vis_viva(mu, rb, 0.5 * (rp + ra)) - sqrt(2.0 * mu * rn / (rb * (rb + rn)));
}

/* Mass after a burn dv (rocket equation) and the fuel it took. */
static double burn(double *m, double dv, double isp)
{
    double m1 = *m * exp(-dv / (isp * FX_G0)), used = *m - m1;
    *m = m1;
    return used;
}

static double wrap_pi(double a)
{
    a = fmod(a, 2 * M_PI);
    if (a > M_PI) a -= 2 * M_PI;
    if (a < -M_PI) a += 2 * M_PI;
    return a;
}

/* Transfer from cur to t: plane change and node change at the current
 * apoapsis (slowest point); Hohmann from the current apoapsis to the
 * target's perigee (where the seed meets the debris), matching its perigee
 * speed; apsis-line rotation; phasing over k revolutions at perigee. */
void fx_mission_transfer(int phasing_revs, const fx_elements *cur, const fx_elements *t, fx_leg *L)
{
    const double mu = FX_MU_EARTH;
    double r1 = cur->ra, r2 = t->rp, at = 0.5 * (r1 + r2);
    double v1 = fx_vis_viva(mu, r1, 0.5 * (cur->rp + cur->ra));
    L->dv_i = fx_dv_plane(v1, t->i - cur->i);
    L->dv_node = fx_dv_plane(v1, fx_node_angle(t->i, wrap_pi(t->raan - cur->raan)));
    L->dv_h1 = fabs(fx_vis_viva(mu, r1, at) - v1);
    L->dv_h2 = fabs(fx_vis_viva(mu, r2, 0.5 * (t->rp + t->ra)) - fx_vis_viva(mu, r2, at));
    L->dv_argp = t->ra > t->rp ? fx_dv_argp(mu, t->rp, t->ra, wrap_pi(t->argp - cur->argp)) : 0.0;
    /* phasing: one orbit of period T (1 + dtheta / (2 pi k)) lets the debris
     * catch up dtheta (a longer period when it trails, dtheta < 0 shorter) */
    double a2 = 0.5 * (t->rp + t->ra), T = 2 * M_PI * sqrt(a2 * a2 * a2 / mu);
    double dth = wrap_pi(t->phase), Tph = T * (1 + dth / (2 * M_PI * phasing_revs));
    double aph = cbrt(mu * pow(Tph / (2 * M_PI), 2));
    L->dv_ph = dth == 0 ? 0.0 : 2.0 * fabs(fx_vis_viva(mu, t->rp, aph) - fx_vis_viva(mu, t->rp, a2));
    L->dv_leg = L->dv_i + L->dv_h1 + L->dv_h2 + L->dv_node + L->dv_argp + L->dv_ph;
}

static int check(const fx_mission_params *p, fx_err *err)
{
    const fx_elements *all[FX_MISSION_MAX_TARGETS + 1];
    all[0] = &p->parking;
    for (int k = 0; k < p->ntargets; k++) all[k + 1] = &p->targets[k];
    for (int k = 0; k <= p->ntargets; k++) {
        const fx_elements *e = all[k];
        if (!(e->rp > FX_R_EARTH) || !(e->ra >= e->rp) || !isfinite(e->ra))
            return fx_errf(err, FX_EINPUT, "%s: alt_p = %g, alt_a = %g: need 0 < alt_p <= alt_a (m)", e->name,
                           e->rp - FX_R_EARTH, e->ra - FX_R_EARTH);
        if (k > 0 && !(e->mass > 0)) return fx_errf(err, FX_EINPUT, "%s: mass = %g: must be > 0 (kg)", e->name, e->mass);
        if (k > 0 && !(p->rp_deorbit < e->rp))
            return fx_errf(err, FX_EINPUT, "%s: deorbit perigee %g km must be below the target's perigee %g km", e->name,
                           (p->rp_deorbit - FX_R_EARTH) / 1e3, (e->rp - FX_R_EARTH) / 1e3);
    }
    if (p->ntargets < 1) return fx_errf(err, FX_EINPUT, "targets: need at least one");
    if (!(p->dry > 0) || !(p->fuel >= 0) || !(p->isp > 0))
        return fx_errf(err, FX_EINPUT, "sweeper: dry_mass = %g, fuel = %g, isp = %g: must be > 0, >= 0, > 0", p->dry, p->fuel, p->isp);
    if (p->phasing_revs < 1) return fx_errf(err, FX_EINPUT, "phasing_revs = %d: must be >= 1", p->phasing_revs);
    return FX_OK;
}

int fx_mission_run(const fx_mission_params *p, fx_leg *legs, fx_err *err)
{
    int rc = check(p, err);
    if (rc) return rc;
    fx_elements cur = p->parking;
    double m = p->dry + p->fuel;
    for (int k = 0; k < p->ntargets; k++) {
        const fx_elements *t = &p->targets[k];
        fx_leg *L = &legs[k];
        memset(L, 0, sizeof *L);
        fx_mission_transfer(p->phasing_revs, &cur, t, L);
        L->fuel_leg = burn(&m, L->dv_leg, p->isp);
        /* the de-orbit: sweeper + debris together (docs/model.md §5) */
        double rb = p->deorbit_at_apogee ? t->ra : t->rp;
        L->dv_deorbit = fx_dv_lower(FX_MU_EARTH, t->rp, t->ra, rb, p->rp_deorbit);
        double ms = m + t->mass;
        L->fuel_deorbit = burn(&ms, L->dv_deorbit, p->isp);
        m -= L->fuel_deorbit;
        L->rp_after = p->rp_deorbit;
        L->fuel_left = m - p->dry;
        L->feasible = L->fuel_left >= 0;
        /* the sweeper leaves on the lowered orbit: apoapsis at the burn point */
        cur = *t;
        cur.rp = p->rp_deorbit;
        cur.ra = rb;
        cur.argp = t->argp + (p->deorbit_at_apogee ? 0.0 : M_PI);
    }
    return FX_OK;
}
