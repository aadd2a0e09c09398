/* tests/campaign/test_campaign_unit.c — the campaign model's closed forms
 * (docs/campaign.md, "Transfer legs" and "Recovery burn") against textbook
 * forms built independently here. */
#include "campaign.h"
#include "check.h"
#include "orbit.h"

/* perifocal -> inertial: Rz(raan) Rx(i) Rz(argp), state at true anomaly nu */
static void state(double mu, double rp, double ra, double i, double raan, double argp, double nu, double r[3], double v[3])
{
    double e = (ra - rp) / (ra + rp), p = 2 * ra * rp / (ra + rp), rn = p / (1 + e * cos(nu));
    double rpf[3] = {rn * cos(nu), rn * sin(nu), 0}, vpf[3] = {-sqrt(mu / p) * sin(nu), sqrt(mu / p) * (e + cos(nu)), 0};
    double cO = cos(raan), sO = sin(raan), ci = cos(i), si = sin(i), cw = cos(argp), sw = sin(argp);
    double R[9] = {cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si,
                   sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si,
                   sw * si, cw * si, ci};
    fx_m3_mul(r, R, rpf);
    fx_m3_mul(v, R, vpf);
}

int main(void)
{
    const double mu = FX_MU_EARTH, R = FX_R_EARTH, d = M_PI / 180;
    /* osculating elements of a known ellipse, from a state away from perigee */
    double r[3], v[3];
    fx_elements e;
    state(mu, R + 200e3, R + 800e3, 74 * d, 33 * d, 120 * d, 2.0, r, v);
    fx_camp_elements(mu, r, v, &e);
    CHECK_NEAR(e.rp, R + 200e3, 1e-6, "perigee radius of a 200 x 800 km ellipse, m");
    CHECK_NEAR(e.ra, R + 800e3, 1e-6, "apogee radius, m");
    CHECK_NEAR(e.i, 74 * d, 1e-12, "inclination, rad");
    CHECK_NEAR(e.raan, 33 * d, 1e-12, "node, rad");
    CHECK_NEAR(e.argp, 120 * d, 1e-9, "argument of perigee, rad");
    /* the LVLH origin of a circular orbit at the node at t = 0: r along the
     * node line, v = v_c (-sin O cos i, cos O cos i, sin i) */
    double r0 = R + 750e3, n = sqrt(mu / (r0 * r0 * r0)), x[3] = {0, 0, 0}, xv[3] = {0, 0, 0};
    fx_camp_inertial(r0, n, 74 * d, 33 * d, 0, x, xv, r, v);
    double vc = sqrt(mu / r0);
    CHECK_NEAR(r[0], r0 * cos(33 * d), 1e-6, "reference point on the node line, x (m)");
    CHECK_NEAR(r[1], r0 * sin(33 * d), 1e-6, "reference point on the node line, y (m)");
    CHECK_NEAR(v[0], -vc * sin(33 * d) * cos(74 * d), 1e-9, "circular velocity, x (m/s)");
    CHECK_NEAR(v[2], vc * sin(74 * d), 1e-9, "circular velocity, z (m/s)");
    fx_camp_elements(mu, r, v, &e);
    CHECK_NEAR(e.rp, r0, 1e-6, "circular orbit: perigee radius = r0");
    CHECK_NEAR(e.ra, r0, 1e-6, "circular orbit: apogee radius = r0");
    /* recovery: circularize at apoapsis, sqrt(mu/ra) - sqrt(2 mu rp / (ra (ra + rp))) */
    double rp = R + 203e3, ra = R + 798e3;
    CHECK_NEAR(fx_camp_recovery_dv(mu, rp, ra, 0), sqrt(mu / ra) - sqrt(2 * mu * rp / (ra * (ra + rp))), 1e-9,
               "recovery: circularize at the apoapsis, m/s");
    /* recovery from a circular orbit to another = the Hohmann transfer */
    double r1 = R + 600e3, r2 = R + 700e3;
    double h = sqrt(mu / r1) * (sqrt(2 * r2 / (r1 + r2)) - 1) + sqrt(mu / r2) * (1 - sqrt(2 * r1 / (r1 + r2)));
    CHECK_NEAR(fx_camp_recovery_dv(mu, r1, r1, r2), h, 1e-9, "recovery between circular orbits = Hohmann 600 -> 700 km, m/s");
    /* rocket equation: fuel = m (1 - exp(-dv / (Isp g0))) */
    CHECK_NEAR(fx_camp_burn_fuel(1720, 164.32, 300), 1720 * (1 - exp(-164.32 / (300 * FX_G0))), 1e-10, "rocket equation, kg");
    CHECK(fx_camp_burn_fuel(1720, 164.32, INFINITY) == 0, "infinite isp burns nothing");
    /* a transfer to the orbit the sweeper is on costs exactly nothing (the
     * one-target byte comparison relies on it) */
    fx_elements a = {.rp = r2, .ra = r2, .i = 98 * d, .raan = 0.3, .phase = 0}, b = a;
    fx_leg L;
    fx_mission_transfer(15, &a, &b, &L);
    CHECK(L.dv_leg == 0, "no transfer to the same orbit: dv = %g", L.dv_leg);
    b.phase = 1e-3;
    fx_mission_transfer(15, &a, &b, &L);
    CHECK(L.dv_leg > 0, "negative control: a phase of 1 mrad costs dv = %g", L.dv_leg);
    return fx_check_report();
}
