/* scenarios/tow.h — the tethered tow of seed 000 (docs/model.md §1): a tug pulls
 * a debris bus with two cantilever panels through a tether. fx_tow_build()
 * makes the world from a configuration; flexode-tow and flexode-fidelity both
 * use it, so every tether model runs in the same scene. */
#ifndef FX_TOW_H
#define FX_TOW_H

#include "config.h"
#include "flex.h"
#include "scene.h"
#include "scene_build.h"
#include "shaper.h"
#include "world.h"

extern const fx_param_def fx_tow_keys[];
/* Paper cases 1..3 as key=value rows (docs/model.md §1 table). */
const char *const *fx_tow_case_rows(int n);

typedef struct fx_tow {
    fx_world *w;
    fx_body *tug, *debris;
    fx_elem *tether;     /* an fx_tether of the chosen model */
    fx_elem *panels;     /* the modal appendage element, or NULL without panels */
    fx_thruster *thrust;
    double attach_g[3];  /* m, tether point on the debris (geometric frame = bus centre) */
    int npanels, nmodes;
    fx_shaper shaper;    /* the tug's thrust profile (the world holds a copy); kind NONE: plain on/off */
    double shaper_w_model; /* rad/s, the model's axial frequency (fx_tow_axial_freq) */
} fx_tow;

/* The tow's flat keys as a scene (bodies debris and tug, panels panel1/2,
 * tether main, thruster thrust; the tow's columns and results as outputs). */
int fx_tow_scene(fx_scene *sc, const fx_config *cfg, fx_err *err);
/* Parts of that scene for a scene of one's own (flexode-fidelity's free
 * tether): the thruster "thrust" on body "tug" from the tug.* keys (its
 * shaper resolved into the thruster's keys), and the tether "main" from body
 * "debris" at tether.attach to "tug" from the tether.* keys. */
int fx_tow_scene_thrust(fx_scene *sc, const fx_config *cfg, fx_err *err);
int fx_tow_scene_tether(fx_scene *sc, const fx_config *cfg, fx_err *err);
/* Picks the tow's bodies and elements out of a world built from that scene. */
int fx_tow_from_built(fx_tow *tow, const fx_scene *sc, const fx_built *b, const fx_config *cfg);

/* Builds the world through the scene (FX_EINPUT naming the key on a bad combination). */
int fx_tow_build(fx_tow *tow, const fx_config *cfg, fx_err *err);
void fx_tow_free(fx_tow *tow);

/* The tether.* keys as tether parameters (tether.integrator included). */
fx_tether_params fx_tow_tether_params(const fx_config *cfg);

/* The tug's thrust shaper from the tug.shaper* keys (docs/shaping.md §3);
 * FX_EINPUT naming the key on bad input. *w_model: fx_tow_axial_freq(). */
int fx_tow_shaper(fx_shaper *sh, double *w_model, const fx_config *cfg, fx_err *err);
/* The tether-debris axial mode of the rigid tow: sqrt(ct (m1 + m2')/(m1 m2'))
 * rad/s with m2' = debris + panels (docs/model.md §1), and the damping ratio
 * tether.dt gives it, dt / (2 sqrt(ct m_red)). */
double fx_tow_axial_freq(const fx_config *cfg);
double fx_tow_axial_zeta(const fx_config *cfg);

/* Angle between the tether chord (A -> tug) and the debris x axis, rad. */
double fx_tow_phi(const fx_tow *tow);

#endif
