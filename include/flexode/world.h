/* include/flexode/world.h — the world: ODE world and space, rigid bodies, thrusters,
 * registered elements, events, and the fixed-step loop (docs/model.md "The step").
 *
 * The world owns its ODE objects, bodies, thrusters and elements (it destroys
 * them). It knows nothing of the element kinds in flex/: an element is a table
 * of callbacks plus its own state (fx_elem_ops below, the shape of a MuJoCo
 * plugin in a C vtable).
 *
 * Bodies carry a geometric frame (where the user's points are given) and the
 * centre of mass com_g inside it; ODE's body origin is the centre of mass, so
 * points are always converted with fx_body_point_w(). */
#ifndef FX_WORLD_H
#define FX_WORLD_H

#include <ode/ode.h>

#include "fx.h"


#ifdef __cplusplus
extern "C" {
#endif

typedef struct fx_world fx_world;
typedef struct fx_elem fx_elem;
typedef struct fx_draw fx_draw;

/* ---- rigid bodies ---- */
/* FX_SHAPE_FRAME: the square frame a membrane spans (flex/membrane.h), drawn
 * as the bars of fx_membrane_frame_bars; FX_SHAPE_FRAME_2D: its 2-d section
 * (a string's two posts). Neither makes a geom: give the bars geoms of their
 * own to collide (app/scene_build.c). */
enum { FX_SHAPE_NONE = 0, FX_SHAPE_BOX, FX_SHAPE_SPHERE, FX_SHAPE_CYLINDER, FX_SHAPE_CAPSULE, FX_SHAPE_FRAME, FX_SHAPE_FRAME_2D };

typedef struct fx_body_def {
    const char *name;
    double mass;       /* kg, > 0 */
    double inertia[9]; /* kg m^2 about the centre of mass, body axes, row-major */
    double com_g[3];   /* m, centre of mass in the geometric frame */
    double pos_w[3];   /* m, world position of the geometric origin */
    double quat[4];    /* orientation (w, x, y, z); all zero means identity */
    double vel_w[3];   /* m/s, velocity of the centre of mass, world frame */
    double omega_b[3]; /* rad/s, angular velocity, body frame */
    int shape;         /* FX_SHAPE_*: for drawing and (when collide) collision */
    double dims[3];    /* box: full side lengths; sphere: radius; cylinder: radius, length (along z);
                          capsule: radius, length of its cylinder part (along z; ODE dCreateCapsule);
                          frame: side, bar section, - */
    int collide;       /* 1: give it an ODE geom in the world's space */
} fx_body_def;

typedef struct fx_body {
    char name[32];
    dBodyID id;
    dGeomID geom;      /* NULL unless collide */
    double com_g[3];   /* m, centre of mass in the geometric frame */
    int shape;
    double dims[3];
    int borrowed;      /* 1: the caller's dBodyID (fx_world_attach_body): flexode never destroys it */
    /* ODE's state of the body where its accessors find it: dBodyGetPosition,
     * GetRotation, GetQuaternion, GetLinearVel, GetAngularVel, GetForce and
     * GetTorque return the addresses of members of the dxBody, which ODE
     * never moves while the body lives. Taken once when the fx_body is made,
     * so the step reads them without a call (read only: forces still go
     * through dBodyAdd*). R is ODE's dMatrix3 (rows of 4). */
    const dReal *pos, *R, *quat, *lvel, *avel, *facc, *tacc;
} fx_body;

/* A definition with identity orientation and no shape. */
fx_body_def fx_body_def_default(void);

/* World position / velocity of a point p_g given in the body's geometric frame. */
void fx_body_point_w(const fx_body *b, const double p_g[3], double out_w[3]);
void fx_body_point_vel_w(const fx_body *b, const double p_g[3], double out_w[3]);
/* Adds a world-frame force at a geometric-frame point (force + torque about the CoM). */
void fx_body_add_force_at(fx_body *b, const double f_w[3], const double p_g[3]);
/* Row-major rotation body -> world. */
void fx_body_rot(const fx_body *b, double R[9]);
/* o = R a and o = R^T a, R the body's rotation read in place from ODE
 * (b->R, rows of 4): the products and sums of fx_m3_mul and fx_m3_tmul on
 * fx_body_rot's copy, in the same order, so the same bits. o may be a. */
static inline void fx_body_rot_mul(const fx_body *b, const double a[3], double o[3])
{
    const dReal *R = b->R;
    double x = R[0] * a[0] + R[1] * a[1] + R[2] * a[2];
    double y = R[4] * a[0] + R[5] * a[1] + R[6] * a[2];
    double z = R[8] * a[0] + R[9] * a[1] + R[10] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}
static inline void fx_body_rot_tmul(const fx_body *b, const double a[3], double o[3])
{
    const dReal *R = b->R;
    double x = R[0] * a[0] + R[4] * a[1] + R[8] * a[2];
    double y = R[1] * a[0] + R[5] * a[1] + R[9] * a[2];
    double z = R[2] * a[0] + R[6] * a[1] + R[10] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* Replaces mass, inertia (about the new CoM, body axes) and the CoM in the
 * geometric frame; the body's origin moves to the new CoM, its velocity
 * becomes that of the new CoM point (rigid motion unchanged). */
void fx_body_set_mass(fx_body *b, double mass, const double inertia[9], const double com_g[3]);
double fx_body_mass(const fx_body *b);
/* Kinetic energy (J) and linear momentum (kg m/s) of the rigid body. */
double fx_body_energy(const fx_body *b);
void fx_body_momentum(const fx_body *b, double p_w[3]);

/* ---- thrusters: a force at a point, body or world frame, with a schedule ---- */
enum { FX_FRAME_WORLD = 0, FX_FRAME_BODY = 1 };

typedef struct fx_thruster {
    char name[32];
    fx_body *body;
    double point_g[3]; /* m, where the force acts (geometric frame) */
    double force[3];   /* N, in `frame`; the controller may rewrite it each step */
    int frame;         /* FX_FRAME_WORLD or FX_FRAME_BODY */
    double t_on, t_off;/* s, active when t_on <= t < t_off (shaped: from t_on until the
                        * shaped step down at t_off has ended) */
    /* optional magnitude profile (shaper.h): NULL is the plain on/off
     * burn; otherwise each step applies force * the mean of the shaped scale
     * s(t) over the step, so impulse and work are those of the shaped force.
     * fx_world_add_thruster copies it: the world owns that copy. Leave it
     * NULL (zero-initialise the definition) for the plain burn. */
    const struct fx_shaper *shaper;
    double f_w[3];     /* N, the world force applied this step (output, for drawing) */
    double impulse[3]; /* N s, integral of f_w (output) */
    double work;       /* J, integral of f_w . v(point) (output, energy audit) */
    int at_com;        /* (the world's) whether point_g is the body's CoM, as the step's force pass
                          found it; the state pass after dWorldStep reuses it (engine/world.c) */
} fx_thruster;

fx_thruster *fx_world_add_thruster(fx_world *w, const fx_thruster *def);

/* ---- elements (flex/): slots marked (required) / (optional) ---- */
typedef struct fx_elem_ops {
    const char *kind; /* "tether_spring", "modal_appendage", ... */
    /* Pass in which apply runs: 0 = force producers, 1 = elements that read the
     * forces already accumulated on their bodies (the modal appendage solves
     * its coupling with the host from them). */
    int pass;
    /* (required) step stage 1: add forces and torques to ODE bodies from the
     * current state; never integrates. Returns 0 or FX_ENUMERIC. */
    int (*apply)(fx_elem *e, fx_world *w);
    /* (optional) step stage 4, after ODE advanced the bodies and w->t moved to
     * their new time: integrate the element's own state over h, check its
     * events (stamped with that time); never touches ODE bodies
     * except to create new ones (a panel breaking off). */
    int (*advance)(fx_elem *e, fx_world *w, double h);
    /* (required) energy the element holds beyond its bodies' rigid kinetic
     * energy (strain, elastic kinetic, node kinetic), J. */
    double (*energy)(const fx_elem *e);
    /* (optional) linear momentum the element holds beyond its bodies', world. */
    void (*momentum)(const fx_elem *e, double p_w[3]);
    /* (optional, with momentum) both at once: returns energy()'s value and
     * sets p_w to momentum()'s, bit for bit, sharing what the two compute
     * alike (fx_world_energy_momentum, the audit at a sample). */
    double (*energy_momentum)(const fx_elem *e, double p_w[3]);
    /* (optional) geometry for the renderer; see fx_draw. */
    void (*draw)(const fx_elem *e, fx_draw *out);
    /* (optional) frees the element's own memory (the world frees e itself). */
    void (*destroy)(fx_elem *e);
} fx_elem_ops;

/* Base of every element: embed it first in the element's struct. */
struct fx_elem {
    const fx_elem_ops *ops;
    char name[32];
};

/* Geometry an element hands the renderer (render/ fills the callbacks). */
struct fx_draw {
    void *ctx;
    /* a line through n world points (tethers, strings); value: tension in N,
     * or NaN when it carries none */
    void (*polyline)(void *ctx, const double *pts_w, int n, double value);
    /* a ribbon between two rows of n world points (a panel as a deformed strip) */
    void (*strip)(void *ctx, const double *a_w, const double *b_w, int n);
    /* a grid of nx*ny world points, row-major (a membrane) */
    void (*mesh)(void *ctx, const double *pts_w, int nx, int ny);
    /* (optional, for data files: engine/vtk.c) values at the points of the
     * strip, mesh or polyline the element just drew: n tuples of ncomp, in its
     * point order (a strip: one per station, for both rows); name and unit
     * say what they are ("deflection", "m"). Renderers leave it NULL. */
    void (*point_data)(void *ctx, const char *name, const char *unit, const double *v, int n, int ncomp);
};

/* Registers e (allocated with malloc by the element's constructor); the world
 * takes ownership. Elements run in the order registered within their pass. */
int fx_world_add_elem(fx_world *w, fx_elem *e, fx_err *err);

/* ---- events ---- */
typedef struct fx_event {
    double t;
    char kind[24];
    char detail[96];
} fx_event;

void fx_world_event(fx_world *w, const char *kind, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ---- the world ---- */
typedef int (*fx_control_fn)(fx_world *w, void *data); /* before stage 1 */
typedef void (*fx_collide_fn)(fx_world *w, void *data, dGeomID a, dGeomID b);

struct fx_world {
    dWorldID ode;
    dSpaceID space;
    dJointGroupID contacts; /* the near callback's contact joints (fx_rigid_contact_collide); emptied after each
                               fx_world_step that ran the collision pass, so only the callback may add to it */
    double t;          /* s */
    double h;          /* s, fixed step */
    long steps;
    int quickstep;     /* 1: dWorldQuickStep instead of dWorldStep */
    dBodyID island;    /* the body the others without a geom are linked to by null joints (engine/world.c) */

    fx_body **bodies;  int nbodies, cap_bodies;
    fx_thruster **thrusters; int nthrusters, cap_thrusters;
    fx_elem **elems;   int nelems, cap_elems;
    fx_elem **by_pass; int npass0, npass1;        /* elems again, pass 0's then pass 1's, each in the order
                                                     registered (fx_world_add_elem; capacity cap_elems) */
    fx_event *events;  int nevents, cap_events;

    fx_control_fn control; void *control_data;  /* optional controller */
    fx_collide_fn collide; void *collide_data;  /* optional near callback; NULL = no collision pass */

    fx_err err;        /* what went wrong in the last failed step */
    int borrowed;      /* 1: ode is the caller's (fx_world_create_on): flexode never steps or destroys it */
};

fx_world *fx_world_create(double h);
/* Frees everything the world owns: its elements, thrusters, the bodies it
 * made and, unless borrowed, its ODE world. */
void fx_world_destroy(fx_world *w);

/* ---- plugin mode: flexode elements in the caller's own ODE world and loop ----
 * The caller owns the dWorldID, its bodies and its loop, and steps ODE itself
 * (dWorldStep or dWorldQuickStep, with the same h). Each step:
 *     (the caller adds its own forces to its bodies)
 *     fx_world_step_forces(w);      elements add their forces (tethers, panels' coupling)
 *     dWorldStep(ode, h);           the caller's step (its collisions, joints)
 *     fx_world_step_state(w);       elements advance their own state to t + h, events
 * fx_world_step below is exactly this with flexode's own ODE step in between,
 * so a system stepped either way gives the same numbers to the bit.
 * The caller must add its forces before fx_world_step_forces: the modal
 * appendage reads the force and torque already on its host. */
/* Wraps ode (not owned: never stepped, destroyed, nor its gravity touched)
 * with step h. fx_world_destroy leaves it and the caller's bodies alive. */
fx_world *fx_world_create_on(dWorldID ode, double h);
/* Lets elements use the caller's body id (not owned). Its geometric frame is
 * the ODE body frame (origin at the centre of mass, ODE's convention), so
 * points on it are given in body axes from its centre of mass. Note that a
 * modal appendage on it replaces its mass (fx_modal_create). */
fx_body *fx_world_attach_body(fx_world *w, dBodyID id, const char *name, fx_err *err);
/* The two halves of a step; 0, or FX_ENUMERIC with w->err saying where. */
int fx_world_step_forces(fx_world *w);
int fx_world_step_state(fx_world *w);
fx_body *fx_world_add_body(fx_world *w, const fx_body_def *def, fx_err *err);
fx_body *fx_world_find_body(const fx_world *w, const char *name);

/* One step: control, apply (pass 0, pass 1), collide, ODE step, t += h,
 * advance (elements integrate to, and stamp events at, the new t).
 * Returns 0, or FX_ENUMERIC with w->err naming the step and the element or
 * body that went wrong. */
int fx_world_step(fx_world *w);

/* Energy of everything (rigid kinetic + elements), J, and total linear momentum. */
double fx_world_energy(const fx_world *w);
void fx_world_momentum(const fx_world *w, double p_w[3]);
/* Both in one pass: returns fx_world_energy's value and sets p_w to
 * fx_world_momentum's, bit for bit (the same operations in the same order;
 * a body's mass and velocity read once, an element's energy_momentum when it
 * has one). */
double fx_world_energy_momentum(const fx_world *w, double p_w[3]);

/* Lets a renderer walk the elements' geometry. */
void fx_world_draw(const fx_world *w, fx_draw *out);

#ifdef __cplusplus
}
#endif

#endif
