/* scenarios/sweeper/mission.h — the seed's dv budget for a sweeper visiting a
 * list of debris (seed 001, docs/model.md §5): per target, plane change dv_i,
 * two Hohmann burns dv_H1 and dv_H2, node dv_O, argument of perigee dv_w and
 * phasing dv_ph, then the de-orbit dv given to the debris (delivered by the
 * sweeper pushing it, so its own orbit is lowered too). Fuel by the rocket
 * equation burn by burn. Pure functions; mission_main.c does the I/O. */
#ifndef FX_MISSION_H
#define FX_MISSION_H

#include "fx.h"

#define FX_MISSION_MAX_TARGETS 64

typedef struct fx_elements {
    char name[48];
    double rp, ra;      /* m, periapsis and apoapsis radii */
    double i, raan, argp; /* rad */
    double phase;       /* rad, how far the debris leads the sweeper once on its orbit */
    double mass;        /* kg (targets) */
} fx_elements;

typedef struct fx_mission_params {
    fx_elements parking;
    fx_elements targets[FX_MISSION_MAX_TARGETS];
    int ntargets;
    double rp_deorbit;  /* m, perigee radius the de-orbit aims at */
    int deorbit_at_apogee; /* 0: burn at the debris's perigee (the seed), 1: at apogee */
    double dry, fuel, isp; /* kg, kg, s: the sweeper */
    int phasing_revs;   /* revolutions of the phasing orbit */
} fx_mission_params;

typedef struct fx_leg {
    double dv_i, dv_h1, dv_h2, dv_node, dv_argp, dv_ph, dv_leg; /* m/s, the sweeper's */
    double dv_deorbit;  /* m/s, given to the debris (and the sweeper with it) */
    double rp_after;    /* m, debris perigee radius after */
    double fuel_leg, fuel_deorbit, fuel_left; /* kg */
    int feasible;       /* fuel_left >= 0 */
} fx_leg;

/* Checks the parameters (messages name the field) and computes every leg. */
int fx_mission_run(const fx_mission_params *p, fx_leg *legs, fx_err *err);

/* The sweeper's burns from orbit cur to target t (dv_i ... dv_ph, dv_leg;
 * the fuel fields are left alone): plane and node changes at cur's apoapsis,
 * Hohmann from it to t's perigee, apsis rotation, phasing over phasing_revs
 * revolutions. Exactly zero for a burn with nothing to change. */
void fx_mission_transfer(int phasing_revs, const fx_elements *cur, const fx_elements *t, fx_leg *L);

/* Closed forms (mu in m^3/s^2), each also used by the tests. */
double fx_vis_viva(double mu, double r, double a);
double fx_dv_plane(double v, double di);                       /* 2 v sin(di/2) */
double fx_node_angle(double i, double draan);                  /* plane rotation for a node change at constant i */
double fx_dv_argp(double mu, double rp, double ra, double dw); /* 2 sqrt(mu/p) e sin(dw/2) */
/* Retrograde burn at radius rb on an orbit (rp, ra) that lowers the other
 * apsis to r_new: v_b - sqrt(2 mu r_new / (rb (rb + r_new))). */
double fx_dv_lower(double mu, double rp, double ra, double rb, double r_new);

#endif
