/* include/flexode/membrane.h — a pretensioned lumped-mass membrane (or string) spanning a
 * rigid frame body, with compliant contact against rigid bodies
 * (docs/model.md §4–5, the sweeper of seed 001).
 *
 * Owns its nodes (contiguous arrays, not ODE bodies) and their contact state.
 * Boundary nodes ride on the frame body (their mass belongs to the frame's ODE
 * mass: fx_membrane_boundary_mass tells the scenario how much); interior nodes
 * are integrated by the element in sub-steps. Forces reach ODE bodies one step
 * late, as the exact impulse the nodes exchanged with them over the previous
 * step (so momentum is exact). Never steps ODE and never moves a body. */
#ifndef FX_MEMBRANE_H
#define FX_MEMBRANE_H

#include "contact.h"
#include "world.h"


#ifdef __cplusplus
extern "C" {
#endif

#define FX_MEMBRANE_MAX_BODIES 4

typedef struct fx_membrane_params {
    int nx, ny;          /* nodes along u and v including the boundary (>= 3); ny = 1: a string along u */
    double lx, ly;       /* m, span between boundary nodes along u and v (ly unused for a string) */
    double sigma;        /* kg/m^2 areal density (string: kg/m) */
    double tension;      /* N/m isotropic pretension (string: N) */
    double et;           /* N/m in-plane stiffness E t (string: EA, N) */
    double zeta;         /* damping ratio of the first transverse mode (stiffness-proportional) */
    double node_radius;  /* m, radius of each node's contact sphere */
    double depth_design; /* m, deepest node penetration the sub-step count must resolve */
    int substeps;        /* per world step; 0: from the stiffest frequency (omega h_sub <= 1.25) */
    double origin_g[3];  /* m, membrane centre in the frame's geometric frame */
    double u_b[3], v_b[3]; /* in-plane unit axes, frame body axes; the normal is u x v */
} fx_membrane_params;

/* The square frame a membrane spans (docs/model.md §5): side L, bars of
 * square section `bar`; the membrane lies in the frame's x-z plane at y = 0
 * with its normal +y (string: its 2-d section along x). Shared by the
 * sweeper (scenarios/sweeper/sweeper_model.c) and the scene builder
 * (app/scene_build.c) so both make the same frame.
 *
 * fx_membrane_frame_layout: fills p's span and axes from L (after sigma,
 * tension and et are set as areal values; a string takes them times L, its
 * section of width L) and ny = 1 for a string.
 * fx_membrane_frame_bars: the frame's bars as boxes (centre c_g, sides
 * dims, mass m): four bars along the edges (string: two posts at x = -L/2,
 * +L/2) sharing the frame mass m_frame and the boundary nodes' mass
 * m_boundary equally. Returns the number of bars (4 or 2).
 * fx_inertia_add_box: adds a box of mass m, sides dims, centred d from the
 * reference point, to the inertia matrix I (row-major, parallel axes). */
#define FX_FRAME_MAX_BARS 4
void fx_membrane_frame_layout(fx_membrane_params *p, int string, double L);
int fx_membrane_frame_bars(int string, double L, double bar, double m_frame, double m_boundary,
                           double m[FX_FRAME_MAX_BARS], double c_g[FX_FRAME_MAX_BARS][3], double dims[FX_FRAME_MAX_BARS][3]);
/* A frame body's bars (shape FX_SHAPE_FRAME, or FX_SHAPE_FRAME_2D for a
 * string's posts; dims = side, bar section) as boxes in its geometric frame,
 * fx_membrane_frame_bars' layout, for drawing and output: returns how many,
 * 0 for any other shape. */
int fx_membrane_body_bars(const fx_body *b, double c_g[FX_FRAME_MAX_BARS][3], double dims[FX_FRAME_MAX_BARS][3]);
void fx_inertia_add_box(double I[9], double m, const double dims[3], const double d[3]);

/* A field of accelerations on the nodes (relative gravity): a[3i] from x, v. */
typedef void (*fx_membrane_accel_fn)(void *data, int n, const double *x_w, const double *v_w, double *a_w);

/* Checks p (messages name membrane.* keys) and builds the flat membrane on frame. */
fx_elem *fx_membrane_create(const fx_membrane_params *p, fx_body *frame, fx_err *err);
/* Lets the nodes touch body (through its ODE geom) with contact model m. */
int fx_membrane_add_contact(fx_elem *e, fx_body *body, const fx_contact_model *m, fx_err *err);
void fx_membrane_set_accel(fx_elem *e, fx_membrane_accel_fn fn, void *data);

/* Mass of the boundary nodes (kg) and their points in the frame's geometric
 * frame, so the scenario can add them to the frame's rigid mass. */
double fx_membrane_boundary_mass(const fx_elem *e);
int fx_membrane_nnodes(const fx_elem *e);
double fx_membrane_mass(const fx_elem *e);       /* kg, all nodes */
int fx_membrane_substeps(const fx_elem *e);
/* Lumped first transverse frequency of the grid (rad/s) and the continuum
 * value (c/2) sqrt((1/a)^2 + (1/b)^2) 2 pi (string: (pi/l) sqrt(T/rho)). */
double fx_membrane_omega1(const fx_elem *e, int continuum);
const double *fx_membrane_x(const fx_elem *e);  /* node positions, world, 3 per node */
const double *fx_membrane_v(const fx_elem *e);
double *fx_membrane_x_mut(fx_elem *e);          /* for tests: set an initial shape */
double *fx_membrane_v_mut(fx_elem *e);
int fx_membrane_is_boundary(const fx_elem *e, int node);
int fx_membrane_centre_node(const fx_elem *e);

typedef struct fx_membrane_stats {
    double f_contact[3]; /* N, mean contact force on the touched bodies over the last step (world) */
    double f_frame[3];   /* N, mean force of the membrane on the frame over the last step */
    double depth_max;    /* m, deepest penetration over the last step */
    int ncontact;        /* nodes in contact at the end of the last step */
} fx_membrane_stats;

void fx_membrane_stats_get(const fx_elem *e, fx_membrane_stats *s);
/* Contact impulse given to body so far (N s, world; the last step's share
 * reaches it in the next apply); zero if not a contact body. */
void fx_membrane_contact_impulse(const fx_elem *e, const fx_body *body, double J_w[3]);
/* Displacement of node i along the frame's membrane normal from its flat
 * position (m); max over all nodes of |that|. */
double fx_membrane_deflection(const fx_elem *e, int node);
double fx_membrane_max_deflection(const fx_elem *e);
/* Unit normal of the membrane plane in the world (u x v). */
void fx_membrane_normal_w(const fx_elem *e, double n_w[3]);
/* Centre of the flat membrane in the world (frame point origin_g). */
void fx_membrane_centre_w(const fx_elem *e, double c_w[3]);

#ifdef __cplusplus
}
#endif

#endif
