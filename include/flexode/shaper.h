/* include/flexode/shaper.h — thrust-magnitude profiles: input shapers (Singer &
 * Seering 1990), a ramp, and a general piecewise-linear profile
 * (docs/shaping.md gives the equations and the sources).
 *
 * A profile is an immutable value: design it once (fx_shaper_zv(), ...), then
 * evaluate it. Everything here is a pure function of its arguments.
 *
 * The shapers (ZV, ZVD, EI) are trains of n impulses A_i at times tau_i
 * (tau_0 = 0, sum A_i = 1, all A_i > 0). Convolved with the unit step they
 * give the shaped step g(tau) = sum_i A_i H(tau - tau_i) (H(x) = 1 for x >= 0),
 * which rises from 0 to 1 over the shaper's duration tau_{n-1}. The ramp's
 * shaped step is g(tau) = min(tau / T, 1) for tau >= 0.
 *
 * A burn on [t_on, t_off) is a step up at t_on and a step down at t_off;
 * shaped, its magnitude scale is
 *     s(t) = g(t - t_on) - g(t - t_off),   in [0, 1],
 * (the step down is shaped too, so the burn's end excites nothing either).
 * With FX_SHAPER_NONE s(t) is the plain on/off 1 or 0.
 *
 * FX_SHAPER_PROFILE is a magnitude schedule instead: s(t) = P(t - t_on) for
 * t_on <= t < t_off, 0 otherwise, where P interpolates the points (tau_k, s_k)
 * linearly (tau_0 = 0, increasing; s_k in [0, 1]) and holds its last value. */
#ifndef FX_SHAPER_H
#define FX_SHAPER_H

#include "fx.h"


#ifdef __cplusplus
extern "C" {
#endif

enum { FX_SHAPER_NONE = 0, FX_SHAPER_RAMP, FX_SHAPER_ZV, FX_SHAPER_ZVD, FX_SHAPER_EI, FX_SHAPER_PROFILE };

#define FX_SHAPER_MAX 16 /* impulses, or profile points */

typedef struct fx_shaper {
    int kind;                 /* FX_SHAPER_* */
    double w, zeta;           /* design frequency (rad/s) and damping ratio (ZV, ZVD, EI; a ramp designed as one period) */
    double vtol;              /* EI: residual vibration allowed at the design frequency */
    int n;                    /* impulses (ZV 2, ZVD 3, EI 3) or profile points */
    double tau[FX_SHAPER_MAX];/* s, impulse times or profile times, from the start of the step */
    double amp[FX_SHAPER_MAX];/* impulse amplitudes (sum 1), or profile values s_k */
    double ramp;              /* s, ramp time (FX_SHAPER_RAMP) */
    double duration;          /* s, what the shaping costs: the shaped step reaches 1 after it */
} fx_shaper;

/* Name of a kind: "none", "ramp", "zv", "zvd", "ei", "profile"; and back
 * (-1 for an unknown name). */
const char *fx_shaper_name(int kind);
int fx_shaper_kind(const char *name);

/* Damped natural frequency w sqrt(1 - zeta^2) (rad/s) and the half damped
 * period pi / w_d (s): the spacing of the ZV/ZVD/EI impulses. */
double fx_shaper_wd(double w, double zeta);
double fx_shaper_half_period(double w, double zeta);

/* Designs. w > 0 rad/s, 0 <= zeta < 1 (FX_EINPUT otherwise, naming the value).
 * With K = exp(-zeta pi / sqrt(1 - zeta^2)) and dT = pi / w_d:
 *   ZV : A = (1, K) / (1 + K),             tau = (0, dT)
 *   ZVD: A = (1, 2K, K^2) / (1 + K)^2,     tau = (0, dT, 2 dT)
 *   EI : A = ((1+V)/4, (1-V)/2 K, (1+V)/4 K^2) / sum, tau = (0, dT, 2 dT),
 *        0 <= V < 1 the vibration tolerated at w (the undamped EI of
 *        Singhose, Seering & Singer is exact at zeta = 0; for zeta > 0 this
 *        is the same damping correction as ZVD's: docs/shaping.md §2). */
int fx_shaper_zv(fx_shaper *s, double w, double zeta, fx_err *err);
int fx_shaper_zvd(fx_shaper *s, double w, double zeta, fx_err *err);
int fx_shaper_ei(fx_shaper *s, double w, double zeta, double vtol, fx_err *err);
/* A linear ramp over T > 0 s. */
int fx_shaper_ramp(fx_shaper *s, double T, fx_err *err);
/* A piecewise-linear profile through n points (2 <= n <= FX_SHAPER_MAX). */
int fx_shaper_profile(fx_shaper *s, const double *tau, const double *val, int n, fx_err *err);
/* Parses "t,s t,s ..." (pairs separated by spaces or ';') into a profile;
 * err names `key` and the text. */
int fx_shaper_profile_parse(fx_shaper *s, const char *key, const char *text, fx_err *err);
/* The plain on/off burn. */
void fx_shaper_none(fx_shaper *s);

/* The shaped unit step g(tau) (0 before tau = 0). For a profile, P(tau). */
double fx_shaper_step(const fx_shaper *s, double tau);
/* A smooth reference shaped: the cosine ramp c(x) = (1 - cos(pi x))/2 over
 * T s (c = 0 before, 1 after; T = 0: a step) convolved with the impulses,
 * sum_i A_i c((tau - tau_i)/T); FX_SHAPER_NONE gives c(tau/T) itself. Reaches
 * 1 at tau = T + duration. (The sweeper's burn, docs/shaping.md §7.) */
double fx_shaper_cosine_ramp(const fx_shaper *s, double T, double tau);
/* The burn's magnitude scale s(t) (see the top of this file); t_off may be inf. */
double fx_shaper_scale(const fx_shaper *s, double t_on, double t_off, double t);
/* The mean of s over [t0, t1] (t1 > t0), integrated exactly (s is piecewise
 * linear): a thruster holding this for a step delivers the shaped impulse. */
double fx_shaper_scale_mean(const fx_shaper *s, double t_on, double t_off, double t0, double t1);

/* What the shaping costs in motion: the integral of 1 - g(tau) over the rise,
 * s. After the rise the shaped tow moves exactly as the unshaped one would
 * have this much later (impulse F x delay short): ramp T/2, ZV dT/2, ZVD and
 * EI dT (their impulse centroid sum A_i tau_i). For a profile the integral of
 * 1 - P over [0, its last point]. */
double fx_shaper_delay(const fx_shaper *s);

/* Residual vibration of the impulse train on an oscillator of frequency w
 * (rad/s) and damping ratio zeta, relative to the unshaped step's (Singer &
 * Seering's V):  V = e^{-zeta w tau_last} sqrt(C^2 + S^2),
 * C = sum A_i e^{zeta w tau_i} cos(w_d tau_i), S = the same with sin.
 * A ramp and a profile are treated through their derivative g' (a continuous
 * impulse density): V = |integral g'(tau) e^{zeta w (tau - tau_end)} e^{i w_d tau} dtau|.
 * Undamped closed forms with r = w / w_design: ZV |cos(pi r / 2)|,
 * ZVD cos^2(pi r / 2); a ramp of T: |sinc(w T / 2)| = |sin(w T/2) / (w T/2)|. */
double fx_shaper_residual(const fx_shaper *s, double w, double zeta);

#ifdef __cplusplus
}
#endif

#endif
