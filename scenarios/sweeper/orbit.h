/* scenarios/sweeper/orbit.h — the scene's orbital frame (docs/model.md §5).
 *
 * The world lives in the LVLH frame of a reference circular orbit of radius
 * r0: x radial (up), y along-track (the orbital velocity), z along the orbit
 * normal; the frame turns at n = sqrt(mu / r0^3) about z. Every body feels
 * the relative acceleration: Hill–Clohessy–Wiltshire by default,
 *   x'' = 3 n^2 x + 2 n y',  y'' = -2 n x',  z'' = -n^2 z,
 * or the full nonlinear relative form (gravity at R + rho minus at R, plus
 * the frame's centrifugal and Coriolis terms). Attitudes are integrated as
 * if the LVLH frame did not turn (n ~ 1e-3 rad/s over minutes).
 * Absolute states and osculating perigees come from the LVLH state. */
#ifndef FX_ORBIT_H
#define FX_ORBIT_H

#include "world.h"

#define FX_MU_EARTH 3.986004418e14 /* m^3/s^2, docs/model.md §5 */
#define FX_R_EARTH 6378137.0       /* m, docs/model.md §5 */
#define FX_G0 9.80665              /* m/s^2, standard gravity (Isp) */

enum { FX_GRAV_NONE = 0, FX_GRAV_HCW, FX_GRAV_NONLINEAR };

typedef struct fx_orbit {
    double mu;    /* m^3/s^2 */
    double r0;    /* m, reference orbit radius */
    double n;     /* rad/s, its mean motion */
    int model;    /* FX_GRAV_* */
} fx_orbit;

void fx_orbit_init(fx_orbit *o, double altitude, int model);
/* -1 when the name is none of "none|hcw|nonlinear". */
int fx_orbit_model(const char *name);

/* Relative acceleration at LVLH position x and velocity v. */
void fx_orbit_accel(const fx_orbit *o, const double x[3], const double v[3], double a[3]);
/* Potential of the position-dependent part per unit mass (J/kg): the
 * Coriolis term does no work, so KE + m U is the frame's Jacobi integral. */
double fx_orbit_potential(const fx_orbit *o, const double x[3]);
/* Batch form for the membrane nodes (fx_membrane_accel_fn). */
void fx_orbit_accel_nodes(void *orbit, int n, const double *x, const double *v, double *a);

/* Inertial (Earth-centred, orbit plane = xy, reference at angle n t) state. */
void fx_orbit_absolute(const fx_orbit *o, double t, const double x[3], const double v[3], double r_abs[3],
                       double v_abs[3]);
/* Periapsis radius of the osculating orbit of (r, v), m. */
double fx_perigee_radius(double mu, const double r[3], const double v[3]);
/* Osculating perigee altitude (m) of an LVLH state at time t. */
double fx_orbit_perigee_alt(const fx_orbit *o, double t, const double x[3], const double v[3]);
/* docs/model.md §5: retrograde dv that lowers the perigee of a circular orbit
 * of radius r to rp: v_c - sqrt(mu (2/r - 2/(r + rp))). */
double fx_deorbit_dv(double mu, double r, double rp);

/* An element that applies m a to every body of the world each step (pass 0).
 * The Coriolis term uses the velocity at the step's middle estimated as
 * 1.5 v - 0.5 v_prev: ODE's symplectic Euler keeps velocities half a step
 * behind positions, and this keeps the velocity-dependent force second order. */
fx_elem *fx_orbit_elem_create(const fx_orbit *o, fx_err *err);

#endif
