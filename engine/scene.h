/* engine/scene.h — a run described as data: the scene (docs/scenes.md).
 *
 * A scene lists named elements by kind — rigid bodies, modal appendage
 * panels on a host body, tethers between two body points, thrusters — plus
 * the run settings, the outputs and the render settings. It is plain data
 * (fixed arrays, no pointers): a scene file, a scenario front-end or a
 * library user fills it, app/scene_build.c makes the world from it, the way
 * MuJoCo compiles a spec into a model.
 *
 * Each key is written once: a row of a per-kind key table (fx_scene_key)
 * binds the key to its struct field with offsetof and carries its type,
 * unit, bounds, default and help. The reader, the writer, --set, --help-keys
 * and the docs generator all walk those tables, so no string lookup can miss.
 *
 * Key paths: "<section>.<element>.<key>" for the named kinds
 * (tethers.main.ct), "<section>.<key>" for the single groups (run.dt).
 * Element names are unique over the whole scene, so an output channel is
 * "<element>.<channel>" (main.tension, debris.x).
 *
 * engine/ knows nothing of flex/'s element kinds: here they are only data;
 * the builder that calls flex/ lives in app/. */
#ifndef FX_SCENE_H
#define FX_SCENE_H

#include "config.h"

#define FX_SCENE_NAME 32          /* element names, including the NUL */
#define FX_SCENE_STR 64           /* string keys (fx_value.s) */
#define FX_SCENE_MAX_BODIES 16
#define FX_SCENE_MAX_PANELS 8     /* FX_MAX_PANELS of flex/flex.h */
#define FX_SCENE_MAX_TETHERS 16
#define FX_SCENE_MAX_THRUSTERS 16
#define FX_SCENE_MAX_MEMBRANES 4
#define FX_SCENE_MAX_COMPLIANT 4
#define FX_SCENE_MAX_CONTROLLERS 4
#define FX_SCENE_MAX_COLS 64      /* FX_SERIES_MAX_COLS */
#define FX_SCENE_MAX_RESULTS 32
#define FX_SCENE_MAX_RENDER 16
#define FX_SCENE_MAX_CHANNELS 16 /* an element's `channels` list */

/* A rigid body (ODE body). Points on it are given in its geometric frame;
 * the centre of mass sits at com in that frame. */
typedef struct fx_scene_body {
    char name[FX_SCENE_NAME];
    double mass;           /* kg */
    double inertia[3];     /* kg m^2, principal moments about the CoM, body axes;
                            * a 0 (0,0,0): the solid shape's (a frame: from its bars and modules) */
    double inertia_off[3]; /* kg m^2, products Ixy, Ixz, Iyz */
    double com[3];         /* m, centre of mass in the geometric frame */
    char at[FX_SCENE_STR]; /* "" or a body listed earlier: pos is then relative to at_point on it */
    double at_point[3];    /* m, point on `at`, its geometric frame */
    double pos[3];         /* m, world position of the geometric origin (or offset from the at point) */
    double rot[3];         /* rad, initial attitude as a rotation vector (axis times angle), world */
    double vel[3];         /* m/s, velocity of the CoM, world */
    double omega[3];       /* rad/s, angular velocity, body axes */
    char shape[FX_SCENE_STR]; /* none|box|sphere|cylinder|capsule|frame */
    double dims[3];        /* m: box sides; sphere radius; cylinder radius, length; capsule radius, cylinder-part length;
                            * frame: side, bar section (a square frame of four bars in x-z) */
    int collide;           /* 1: an ODE geom in the world's space */
    int nchannels;         /* timeseries.csv channels it records (none listed: the default set) */
    char channels[FX_SCENE_MAX_CHANNELS][FX_SCENE_STR];
} fx_scene_body;

/* One cantilever panel of a modal appendage (docs/model.md §2). Every panel
 * on one host is solved in one element, so their coupling is exact; the host
 * body's mass and inertia are the bus's without panels. */
typedef struct fx_scene_panel {
    char name[FX_SCENE_NAME];
    char host[FX_SCENE_STR];
    double root[3];        /* m, root in the host's geometric frame */
    double span[3];        /* unit vector along the panel, host axes */
    double bend[3];        /* unit deflection direction, normal to span */
    double length;         /* m */
    double ej;             /* N m^2 */
    double mu;             /* kg/m */
    int modes;
    double zeta;
    double width;          /* m */
    double break_q;        /* m, tip deflection that breaks it off; inf: never */
    int nchannels;         /* timeseries.csv channels it records (none listed: the default set) */
    char channels[FX_SCENE_MAX_CHANNELS][FX_SCENE_STR];
} fx_scene_panel;

/* A tether between point a_point of body a and b_point of body b (docs/model.md §3). */
typedef struct fx_scene_tether {
    char name[FX_SCENE_NAME];
    char model[FX_SCENE_STR];      /* spring|lumped|modal */
    char a[FX_SCENE_STR], b[FX_SCENE_STR];
    double a_point[3], b_point[3]; /* m, geometric frames of a and b */
    double l0, ct, dt, density;    /* m, N/m, N s/m, kg/m */
    int segments, modes;
    char integrator[FX_SCENE_STR]; /* auto|explicit|implicit|genalpha */
    double zeta;
    int nchannels;         /* timeseries.csv channels it records (none listed: the default set) */
    char channels[FX_SCENE_MAX_CHANNELS][FX_SCENE_STR];
} fx_scene_tether;

/* A force at a point of a body, world or body frame, on in [t_on, t_off). */
typedef struct fx_scene_thruster {
    char name[FX_SCENE_NAME];
    char body[FX_SCENE_STR];
    double point[3];       /* m, geometric frame */
    double force[3];       /* N */
    char frame[FX_SCENE_STR]; /* world|body */
    double t_on, t_off;    /* s */
    /* magnitude profile of the burn (engine/shaper.h, docs/shaping.md) */
    char shaper[FX_SCENE_STR]; /* none|ramp|zv|zvd|ei|profile */
    double shaper_freq;    /* rad/s, zv/zvd/ei design frequency (ramp: one period when ramp_time is 0) */
    double shaper_zeta;    /* design damping ratio */
    double shaper_vtol;    /* ei: residual vibration tolerated */
    double ramp_time;      /* s, ramp rise time; 0: 2 pi / shaper_freq */
    char profile[FX_SCENE_STR]; /* profile: "t,s t,s ..." */
    /* a thruster module: a cube of side `size` at `point`, part of its body's
     * mass (dry_mass + fuel, which drops as |F| / (isp g0)); force limited to
     * thrust_max. Used by a controller that commands the module (sweeper). */
    double thrust_max;     /* N, inf: no limit */
    double isp;            /* s, inf: no fuel use */
    double fuel, dry_mass; /* kg */
    double size;           /* m, module cube side; 0: a massless point force */
} fx_scene_thruster;

/* A pretensioned membrane spanning a frame body (flex/membrane.h,
 * docs/model.md §5): a square net of nodes x nodes in the frame's x-z plane,
 * normal +y, or (shape string) its 2-d section along x. */
typedef struct fx_scene_membrane {
    char name[FX_SCENE_NAME];
    char frame[FX_SCENE_STR];     /* the body it spans (shape frame) */
    char shape[FX_SCENE_STR];     /* square|string */
    int nodes;
    double density, tension, et, zeta; /* kg/m^2, N/m, N/m, - */
    double node_radius;           /* m */
    int substeps;                 /* 0: from the stiffest frequency */
    double max_deflection;        /* m */
} fx_scene_membrane;

/* A compliant contact pair (flex/contact.h, docs/model.md §4): the nodes of
 * membrane a (spheres with a pad) against body b, Hertz stiffness from the
 * two materials, Hunt-Crossley-type damping from the restitution e,
 * regularized Coulomb friction. */
typedef struct fx_scene_compliant {
    char name[FX_SCENE_NAME];
    char a[FX_SCENE_STR], b[FX_SCENE_STR];
    char damping[FX_SCENE_STR];   /* exact|flores|hunt-crossley|lankarani-nikravesh */
    double e;                     /* restitution */
    double e_a, nu_a, e_b, nu_b;  /* Pa, -: Young's modulus and Poisson ratio of a's pads and b's skin */
    double mu_s, mu_k, v_stick;   /* friction */
    double v_min;                 /* m/s, floor of the onset speed */
    double max_depth;             /* m, stated penetration bound (sizes the sub-steps) */
} fx_scene_compliant;

/* A controller chosen by type with its parameters. type sweeper: the
 * sweeper's phase machine (approach, capture, burn, departure;
 * scenarios/sweeper/control.c, docs/sweeper.md), which commands the thruster
 * modules on `stack` and places `debris` at the start of its approach. */
typedef struct fx_scene_controller {
    char name[FX_SCENE_NAME];
    char type[FX_SCENE_STR];      /* sweeper */
    char stack[FX_SCENE_STR], debris[FX_SCENE_STR], membrane[FX_SCENE_STR];
    double perigee_target;        /* m */
    double debris_offset[3], debris_gap, debris_speed, debris_spin[3];
    double kd_n, kp_l, kd_l, kp_l_burn, att_omega, att_zeta;
    double capture_push, capture_settle, capture_v_tol, capture_r_tol, capture_lost, capture_timeout;
    double approach_timeout;
    double burn_dv, burn_accel, burn_thrust_fraction, burn_ramp;
    char burn_shaper[FX_SCENE_STR];
    double burn_shaper_freq, burn_shaper_zeta, burn_timeout;
    double departure_clearance, departure_timeout;
} fx_scene_controller;

/* The world's frame: inertial, or the LVLH frame of a circular reference
 * orbit with relative gravity on every body (scenarios/sweeper/orbit.h,
 * docs/model.md §5): x radial, y along-track, z orbit normal. */
typedef struct fx_scene_frame {
    char kind[FX_SCENE_STR];    /* inertial|lvlh */
    char gravity[FX_SCENE_STR]; /* lvlh: hcw|nonlinear|none */
    double altitude;            /* m, reference circular orbit */
} fx_scene_frame;

/* Rigid contacts between bodies with collide = 1: ODE contact joints with a
 * spring-damper equivalent (ERP/CFM) and regularized Coulomb friction
 * (flex/contact.h, docs/model.md §4). */
typedef struct fx_scene_contact {
    double k, c;           /* N/m, N s/m */
    double mu_s, mu_k;     /* friction: static below v_stick, kinetic above */
    double v_stick;        /* m/s */
    int max_contacts;      /* per geom pair */
} fx_scene_contact;

typedef struct fx_scene_run {
    double duration, dt, sample_dt; /* s */
    double blowup;         /* energy watchdog bound (run.h); 0: off */
} fx_scene_run;

/* Which channels go to timeseries.csv and which results to summary.json.
 * A column is "channel" or "alias=channel" (channel: t, energy, work, px,
 * py, pz, or <element>.<channel>); none listed = every channel. A result is
 * "alias=<element>.<result>", "alias=[a, b, ...]" (an array) or
 * "alias=max(a, b, ...)"; none listed = every element's results. */
typedef struct fx_scene_outputs {
    char scenario[FX_SCENE_STR];   /* "scenario" in summary.json */
    double mean_t0, mean_t1;       /* s, window of the tethers' tension_mean */
    int ncolumns, nresults;
    char columns[FX_SCENE_MAX_COLS][FX_SCENE_STR];
    char results[FX_SCENE_MAX_RESULTS][FX_SCENE_STR];
} fx_scene_outputs;

typedef struct fx_scene {
    char title[FX_SCENE_STR];
    int nbodies, npanels, ntethers, nthrusters, nmembranes, ncompliant, ncontrollers;
    fx_scene_body bodies[FX_SCENE_MAX_BODIES];
    fx_scene_panel panels[FX_SCENE_MAX_PANELS];
    fx_scene_tether tethers[FX_SCENE_MAX_TETHERS];
    fx_scene_thruster thrusters[FX_SCENE_MAX_THRUSTERS];
    fx_scene_membrane membranes[FX_SCENE_MAX_MEMBRANES];
    fx_scene_compliant compliant[FX_SCENE_MAX_COMPLIANT];
    fx_scene_controller controllers[FX_SCENE_MAX_CONTROLLERS];
    fx_scene_frame frame;
    fx_scene_contact contact;
    fx_scene_run run;
    fx_scene_outputs outputs;
    fx_value render[FX_SCENE_MAX_RENDER]; /* the render.* keys (render/render.h), in table order */
} fx_scene;

/* ---- key tables ---- */
enum { FX_SK_SCALAR = 0, FX_SK_LIST = 1 };
/* In a row's d.flags: the key is written (run.cfg, summary parameters) only
 * when its value is not the default, so a scene that does not use it writes
 * the bytes it wrote before the key existed. */
#define FX_SK_OPTIONAL (1u << 16)

typedef struct fx_scene_key {
    fx_param_def d;   /* d.key is the short key: "ct" */
    size_t off;       /* offsetof the field in the element struct */
    int kind;         /* FX_SK_SCALAR (typed by d.type) or FX_SK_LIST (strings) */
    size_t count_off; /* lists: offsetof the count (int) */
    int max;          /* lists: capacity */
} fx_scene_key;

typedef struct fx_scene_kind {
    const char *section;  /* "tethers" */
    const char *what;     /* "tether" */
    const char *doc;      /* one line for --help-keys and the docs */
    const fx_scene_key *keys; /* terminated by a row with d.key NULL */
    size_t size;          /* sizeof one element */
    size_t arr_off;       /* offsetof the array (or struct) in fx_scene */
    size_t n_off;         /* offsetof the count in fx_scene; (size_t)-1 for a single group */
    int max;
} fx_scene_kind;

/* Every kind, in file order; terminated by {0}. */
extern const fx_scene_kind fx_scene_kinds[];
const fx_scene_kind *fx_scene_kind_find(const char *section);
/* The render.* keys as a fx_param_def table (render/render.h). */
extern const fx_param_def fx_scene_render_defs[];

/* Sets the single groups to their defaults and empties the lists. */
void fx_scene_init(fx_scene *sc);
/* Adds an element with its defaults; FX_EINPUT when the name is taken or the list is full. */
void *fx_scene_add(fx_scene *sc, const char *section, const char *name, fx_err *err);
/* Element i of a kind (the struct for a single group). */
void *fx_scene_elem(const fx_scene *sc, const fx_scene_kind *k, int i);
int fx_scene_count(const fx_scene *sc, const fx_scene_kind *k);

/* path=value in --set syntax (vectors x,y,z; lists a;b;c). The path names
 * an existing element: tethers.main.ct=2000, run.dt=0.001. origin tags render
 * values (render/ asks whether render.follow was set). */
int fx_scene_set(fx_scene *sc, const char *path, const char *text, const char *origin, fx_err *err);
int fx_scene_assign(fx_scene *sc, const char *assignment, fx_err *err);

/* Cross-checks that single keys cannot: references to bodies that exist
 * (listed before, for `at`), names unique, burns that end after they start,
 * output channels and results that exist. FX_EINPUT naming element and key. */
int fx_scene_validate(const fx_scene *sc, fx_err *err);

/* The scene file (libconfig): reads the sections into sc (which the caller
 * initialized), FX_EINPUT with "FILE:LINE: path = value: reason"; writes the
 * whole scene, every key, doubles with 17 significant digits. */
int fx_scene_load(fx_scene *sc, const char *path, fx_err *err);
int fx_scene_write(const fx_scene *sc, const char *path, const char *header, fx_err *err);

/* --help-keys: every kind and key with unit, default and help; markdown
 * tables when markdown != 0 (the generated section of docs/scenes.md). */
void fx_scene_print_keys(void *file, int markdown);

/* The render values as a configuration view for render/ (no allocation). */
fx_config fx_scene_render_config(const fx_scene *sc);

/* The key named name of a kind, or NULL; the field of a key as a value. */
const fx_scene_key *fx_scene_key_find(const fx_scene_kind *k, const char *name);
/* 1 when an FX_SK_OPTIONAL key holds its default (the writers skip it). */
int fx_scene_key_skipped(const fx_scene_key *key, const void *elem);
fx_value fx_scene_key_value(const fx_scene_key *key, const void *elem);
/* Sets one key of one element from --set text; errors name path. */
int fx_scene_key_set(const fx_scene_key *key, void *elem, const char *path, const char *text, fx_err *err);

/* The thruster's shaper designed from its keys (engine/shaper.h); FX_EINPUT naming the key. */
struct fx_shaper;
int fx_scene_thruster_shaper(const fx_scene_thruster *t, struct fx_shaper *sh, fx_err *err);

/* Looks an element up by name over every kind: returns its kind and index. */
const fx_scene_kind *fx_scene_find(const fx_scene *sc, const char *name, int *index);

#endif
