/* include/flexode/flex.h — flexible elements that ODE lacks, each an fx_elem (world.h):
 * the modal appendage (cantilever panels on a host body), tethers (massless
 * spring, lumped-mass chain, string modes). flex/ depends on engine/ only;
 * it adds forces to ODE bodies in apply() and integrates its own state in
 * advance(), never the other way round. */
#ifndef FX_FLEX_H
#define FX_FLEX_H

#include "world.h"


#ifdef __cplusplus
extern "C" {
#endif

#define FX_MAX_MODES 12
#define FX_MAX_PANELS 8

/* ---- cantilever (clamped-free) beam: docs/model.md §2 ---- */

/* j-th root (j >= 1) of cosh k cos k = -1 (k1 = 1.875104...). */
double fx_cantilever_root(int j);
/* Tip-normalized mode shape of root k at s = xi/l in [0, 1] (f(1) = 1), evaluated
 * in a form free of the cosh - sinh cancellation. d2 (if not NULL) gets
 * d^2 f / d s^2 (curvature times l^2). */
double fx_cantilever_shape(double k, double s, double *d2);

/* Modal integrals of a uniform beam (length l, mass per length mu), computed by
 * Gauss-Legendre quadrature of the shapes above. */
typedef struct fx_beam_modes {
    int n;
    double k[FX_MAX_MODES];     /* roots */
    double omega[FX_MAX_MODES]; /* rad/s, k^2 sqrt(EJ/(mu l^4)) */
    double I_f[FX_MAX_MODES];   /* m,   int f dxi */
    double I_ff[FX_MAX_MODES];  /* m,   int f^2 dxi (l/4 for every mode) */
    double I_xf[FX_MAX_MODES];  /* m^2, int xi f dxi */
} fx_beam_modes;

int fx_beam_modes_compute(fx_beam_modes *bm, int n, double l, double ej, double mu, fx_err *err);

/* ---- modal appendages: cantilever panels clamped to a host body ---- */

typedef struct fx_panel_params {
    double length;     /* m */
    double ej;         /* N m^2, bending stiffness */
    double mu;         /* kg/m, mass per length */
    double zeta;       /* structural damping ratio of every mode */
    double width;      /* m, plate width (drawing, and the free body after a break) */
    int modes;         /* 1..FX_MAX_MODES */
    double root_g[3];  /* m, root in the host's geometric frame */
    double span_b[3];  /* unit vector along the beam, host axes */
    double bend_b[3];  /* unit deflection direction (q > 0 along it), normal to span */
    double break_q;    /* m, |tip deflection| at which it breaks off; inf: never */
} fx_panel_params;

/* The element holds every panel of one host, so their coupling through the
 * host is solved together. bus_mass, bus_inertia (about the bus centre of
 * mass, host axes) and bus_com_g describe the host without panels; the host's
 * ODE mass becomes bus + undeformed panels. Run its apply after every other
 * force (it is a pass-1 element). */
fx_elem *fx_modal_create(fx_body *host, double bus_mass, const double bus_inertia[9], const double bus_com_g[3],
                         const fx_panel_params *panels, int npanels, fx_err *err);

/* Sets mode j of panel i (initial conditions, tests). */
void fx_modal_set_state(fx_elem *e, int panel, int mode, double q, double qd);
/* Modal coordinate j of panel i (tip deflection of that mode, m); after a
 * break, the value at the break. */
double fx_modal_q(const fx_elem *e, int panel, int mode);
double fx_modal_tip(const fx_elem *e, int panel);          /* m, sum of the q */
/* Panel i's FX_MAX_MODES modal coordinates at once (fx_modal_q of each
 * mode; 0 past its modes), m: the recorder's sample copies them. */
const double *fx_modal_qs(const fx_elem *e, int panel);
double fx_modal_break_time(const fx_elem *e, int panel);   /* s, or NAN */
/* With every panel broken off the host is rigid, and the element solves it
 * by a shorter path (on by default) that gives the general coupled solve's
 * accelerations bit for bit; off runs the general solve (tests compare them). */
void fx_modal_set_rigid_path(fx_elem *e, int on);
/* The step has two compiled copies on x86-64: the baseline's and a fast one
 * (AVX, three modes a panel), the default where the CPU has AVX and every
 * panel has three modes, with the same operations in the same order: the
 * same bits (tests compare them). on = 0 selects the baseline copy. Returns
 * 1 if the fast copy is in use. */
int fx_modal_set_fast(fx_elem *e, int on);

/* ---- tethers: one interface, three models ---- */

typedef struct fx_tether_params {
    double l0;       /* m, free length */
    double ct;       /* N/m, axial stiffness of the whole tether */
    double dt;       /* N s/m, axial damping of the whole tether */
    double density;  /* kg/m, linear density (lumped, modal) */
    int segments;    /* lumped: number of segments */
    int modes;       /* modal: transverse string modes per plane */
    double zeta;     /* modal: damping ratio of the string modes */
    int scheme;      /* lumped: FX_LUMPED_AUTO (0), _EXPLICIT, _IMPLICIT or _GENALPHA */
    double wh;       /* lumped, explicit: w_max h_s of the sub-steps (0: the default, flex/tether_lumped.c) */
} fx_tether_params;

/* Lumped-chain integrators (flex/tether_lumped.c opens with the design note). */
enum {
    FX_LUMPED_AUTO = 0,     /* explicit while it is cheap, generalized-alpha beyond */
    FX_LUMPED_EXPLICIT = 1, /* velocity Verlet sub-steps */
    FX_LUMPED_IMPLICIT = 2, /* backward Euler, one block-tridiagonal solve per step */
    FX_LUMPED_GENALPHA = 3, /* generalized-alpha, Newton on block-tridiagonal solves */
};

/* Every tether model starts with this struct (after its fx_elem). Ends a and b
 * are points given in the bodies' geometric frames. */
typedef struct fx_tether {
    fx_elem base;
    fx_tether_params p;
    fx_body *a, *b;
    double pa_g[3], pb_g[3];
    double tension_a, tension_b; /* N, magnitude of the pull on a and on b */
    double length;               /* m, current chord length |B - A| */
    int slack;                   /* 1 while it carries no tension */
    int nslack;                  /* segments slack (lumped) */
    double midspan;              /* m, transverse offset of the mid-span point from the chord (0: spring) */
    double midspan_w[3];         /* m, that offset as a world vector (normal to the chord) */
} fx_tether;

/* model: "spring", "lumped" or "modal". */
fx_elem *fx_tether_create(const char *model, const fx_tether_params *p, fx_body *a, const double pa_g[3],
                          fx_body *b, const double pb_g[3], fx_err *err);
fx_elem *fx_tether_spring_create(const fx_tether_params *p, fx_body *a, const double pa_g[3], fx_body *b,
                                 const double pb_g[3], fx_err *err);
/* The lumped-mass chain (docs/model.md §3): p->segments segments, interior
 * nodes of density * l0 / segments each, tension-only segments of stiffness
 * segments * ct and damping segments * dt. */
fx_elem *fx_tether_lumped_create(const fx_tether_params *p, fx_body *a, const double pa_g[3], fx_body *b,
                                 const double pb_g[3], fx_err *err);
/* Nodes 0..segments (0 and segments are the attachment points), world frame. */
int fx_lumped_nnodes(const fx_elem *e);
void fx_lumped_node(const fx_elem *e, int i, double pos_w[3], double vel_w[3]);
/* Moves interior node i (1..segments-1); for initial conditions. */
void fx_lumped_set_node(fx_elem *e, int i, const double pos_w[3], const double vel_w[3]);
int fx_lumped_substeps(const fx_elem *e);  /* explicit sub-steps per world step (0: implicit) */
int fx_lumped_scheme(const fx_elem *e);    /* the FX_LUMPED_* in use (AUTO before the first step) */
/* Largest rounding fix-up of the end impulses so far (implicit, genalpha):
 * max over steps of |dp - ja - jb| / (|ja| + |jb|), dp the nodes' momentum change. */
double fx_lumped_fixup_max(const fx_elem *e);
/* The generalized-alpha step has two compiled copies on x86-64, the
 * baseline's and an AVX one (the default where the CPU has AVX), with the
 * same operations in the same order: the same bits (tests compare them).
 * on = 0 selects the baseline copy. Returns 1 if the AVX copy is in use. */
int fx_lumped_set_avx(fx_elem *e, int on);

/* The string-mode tether (docs/model.md §3): massless axial spring plus p->modes
 * transverse modes per plane normal to the chord. */
fx_elem *fx_tether_modal_create(const fx_tether_params *p, fx_body *a, const double pa_g[3], fx_body *b,
                                const double pb_g[3], fx_err *err);
/* Mass-normalized string mode n (>= 1) at s = x / l: sqrt(2/(rho l)) sin(n pi s). */
double fx_string_phi(int n, double s, double rho, double l);
/* Sets the modal amplitude (world vector, made normal to the chord) and rate of mode n (1..modes). */
void fx_modal_tether_set(fx_elem *e, int n, const double tau_w[3], const double taudot_w[3]);
/* Projects a transverse displacement eta(s) (world vector at s = x / l, s in [0, 1])
 * onto the modes (tau_n = int rho phi_n eta dx, Gauss-Legendre) and sets it, rates zero. */
void fx_modal_tether_project(fx_elem *e, void (*eta)(double s, double out_w[3], void *ctx), void *ctx);
/* Transverse displacement from the chord at s = x / l, world vector. */
void fx_modal_tether_eta(const fx_elem *e, double s, double out_w[3]);
/* Current angular frequency of mode n, rad/s: (n pi / l) sqrt(T / rho_s). */
double fx_modal_tether_omega(const fx_elem *e, int n);

/* Initializes the shared part of a tether; used by the model constructors. */
void fx_tether_init(fx_tether *t, const fx_elem_ops *ops, const fx_tether_params *p, fx_body *a,
                    const double pa_g[3], fx_body *b, const double pb_g[3]);
/* Logs slack/taut transitions of the whole tether (events "slack" / "taut"). */
void fx_tether_update_slack(fx_tether *t, fx_world *w, int slack_now);

#ifdef __cplusplus
}
#endif

#endif
