/* scenarios/campaign/campaign.h — the sweeper's campaign (issue 13): one
 * sweeper de-orbits an ordered list of debris in succession until its fuel
 * runs out. Per target: the transfer from the sweeper's current orbit (the
 * burns of flexode-mission, fuel by the rocket equation with the current
 * mass); the full simulated capture, burn and departure (flexode-sweeper's
 * model, in process, with the fuel and mass left); the osculating orbits of
 * debris and sweeper after departure; the sweeper's recovery burn back to a
 * working orbit. Stopping rule and model: docs/campaign.md.
 *
 * The campaign file (libconfig):
 *   sweeper = { model = "2d"; membrane = { nodes = 11; }; };  any flexode-sweeper key
 *   sweeper_set = ["membrane.nodes=11"];                       the same, --set style
 *   fuel = 200.0;                                              kg per module at launch
 *   parking = { altitude = 600e3; inclination = 98.0; raan = 0.0; };
 *   campaign = { on_failure = "skip"; reentry_altitude = 200e3; ... };
 *   targets = ( { name = "a"; mass = 1000.0; altitude = 800e3; inclination = 98.2;
 *                 raan = 1.0; phase = 30.0; dims = [0.6, 1.8, 0.0]; ... }, ... );
 * Angles in degrees, altitudes in m. --set KEY=VALUE reaches every key:
 * "campaign.reserve=20", "sweeper.membrane.nodes=11", "targets.2.mass=1500". */
#ifndef FX_CAMPAIGN_H
#define FX_CAMPAIGN_H

#include "config.h"
#include "mission.h"

#define FX_CAMP_MAX_TARGETS 32
#define FX_CAMP_MAX_SETS 256

extern const fx_param_def fx_camp_keys[];        /* fuel, parking.*, campaign.* */
extern const fx_param_def fx_camp_target_keys[]; /* one target */

typedef struct fx_camp_input {
    fx_config cfg;                       /* campaign keys */
    fx_config tcfg[FX_CAMP_MAX_TARGETS]; /* each target's keys, as listed */
    int ntargets;
    int order[FX_CAMP_MAX_TARGETS];      /* visiting order: indices into tcfg */
    int norder;
    char *sweeper_sets[FX_CAMP_MAX_SETS]; /* flexode-sweeper "key=value", in order */
    int nsweeper_sets;
    double duration;                     /* s, --duration for every capture (0: the sweeper's) */
    int frames;                          /* --frames: each capture writes its frames */
} fx_camp_input;

/* Reads the campaign file, then applies the --set list ("key=value");
 * checks everything that needs no simulation. FX_EINPUT with one line
 * naming the key, the value and the reason. */
int fx_camp_load(fx_camp_input *in, const char *path, const char *const *sets, int nsets, fx_err *err);
void fx_camp_free(fx_camp_input *in);

/* The flexode-sweeper configuration of the capture of target t (index into
 * tcfg) with fuel_per_module in each tank: the sweeper's keys, the target's
 * debris, its orbit, the re-entry perigee. cfg must be uninitialized. */
int fx_camp_capture_config(const fx_camp_input *in, int t, double fuel_per_module, fx_config *cfg, fx_err *err);

/* ---- the model (docs/campaign.md), pure functions ---- */

/* The circular orbit of target t. */
void fx_camp_target_orbit(const fx_config *tcfg, fx_elements *e);
/* Fuel a burn dv takes from a vehicle of mass m (rocket equation):
 * m (1 - exp(-dv / (isp g0))); 0 for an infinite isp. */
double fx_camp_burn_fuel(double m, double dv, double isp);
/* Osculating elements (rp, ra, i, raan, argp) of an inertial state. */
void fx_camp_elements(double mu, const double r[3], const double v[3], fx_elements *e);
/* State in the Earth-centred frame from the LVLH frame of a circular
 * reference orbit of radius r0, inclination i, node raan, whose reference
 * point is at the ascending node at t = 0 (mean motion n). */
void fx_camp_inertial(double r0, double n, double i, double raan, double t, const double x[3], const double v[3],
                      double r[3], double va[3]);
/* Recovery from the orbit (rp, ra) to a circular orbit of radius rw (rw <= 0:
 * circularize at ra): first burn at apoapsis onto the ellipse (rw, ra), then
 * circularize at rw. Returns the total dv, m/s. */
double fx_camp_recovery_dv(double mu, double rp, double ra, double rw);

#endif
