/* tests/sweeper/test_mission.c — flexode-mission's closed forms against
 * independent textbook forms and docs/model.md §5. */
#include "check.h"
#include "mission.h"
#include "orbit.h"

int main(void)
{
    const double mu = FX_MU_EARTH, R = FX_R_EARTH;
    /* docs/model.md §5: lowering a circular orbit's perigee to 200 km */
    const double alt[3] = {700e3, 800e3, 900e3}, want[3] = {138.66, 164.32, 189.35};
    for (int k = 0; k < 3; k++) {
        double r = R + alt[k];
        CHECK_NEAR(fx_dv_lower(mu, r, r, r, R + 200e3), want[k], 0.1, "de-orbit dv from a circular orbit (docs/model.md §5)");
    }
    /* Hohmann 600 -> 700 km: sqrt(mu/r1)(sqrt(2 r2/(r1+r2)) - 1) + sqrt(mu/r2)(1 - sqrt(2 r1/(r1+r2))) */
    double r1 = R + 600e3, r2 = R + 700e3;
    double h = sqrt(mu / r1) * (sqrt(2 * r2 / (r1 + r2)) - 1) + sqrt(mu / r2) * (1 - sqrt(2 * r1 / (r1 + r2)));
    static fx_mission_params p;
    static fx_leg L[1];
    p.parking.rp = p.parking.ra = r1;
    p.parking.i = 1.0;
    p.targets[0].rp = p.targets[0].ra = r2;
    p.targets[0].i = 1.0 + M_PI / 180;
    p.targets[0].mass = 1000;
    p.ntargets = 1;
    p.rp_deorbit = R + 200e3;
    p.dry = 920; p.fuel = 800; p.isp = 300; p.phasing_revs = 10;
    fx_err err;
    CHECK(fx_mission_run(&p, L, &err) == 0, "mission runs");
    CHECK_NEAR(L[0].dv_h1 + L[0].dv_h2, h, 1e-9 * h, "Hohmann 600 -> 700 km, m/s");
    /* 1 degree plane change at the parking speed: 2 v sin(0.5 deg) */
    CHECK_NEAR(L[0].dv_i, 2 * sqrt(mu / r1) * sin(0.5 * M_PI / 180), 1e-9, "plane change, m/s");
    CHECK_NEAR(L[0].dv_ph, 0, 1e-9, "no phasing for zero phase");
    /* rocket equation: the leg's fuel from the full sweeper, the de-orbit with the debris */
    double m1 = 1720 * exp(-L[0].dv_leg / (300 * FX_G0)), fuel = 1720 - m1;
    fuel += (m1 + 1000) * (1 - exp(-L[0].dv_deorbit / (300 * FX_G0)));
    CHECK_NEAR(L[0].fuel_leg + L[0].fuel_deorbit, fuel, 1e-9 * fuel, "fuel by the rocket equation, kg");
    /* apsis rotation of an elliptic orbit: 2 sqrt(mu/p) e sin(dw/2) */
    double rp = R + 500e3, ra = R + 1500e3, e = (ra - rp) / (ra + rp), pp = 2 * ra * rp / (ra + rp);
    CHECK_NEAR(fx_dv_argp(mu, rp, ra, M_PI / 3), 2 * sqrt(mu / pp) * e * 0.5, 1e-9, "apsis rotation by 60 deg, m/s");
    /* a node change at i = 90 deg rotates the plane by the node difference */
    CHECK_NEAR(fx_node_angle(M_PI / 2, 0.1), 0.1, 1e-12, "node change angle at i = 90 deg");
    p.targets[0].mass = -1;
    CHECK(fx_mission_run(&p, L, &err) == FX_EINPUT, "negative target mass refused: %s", err.msg);
    return fx_check_report();
}
