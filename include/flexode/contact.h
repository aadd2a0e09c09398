/* include/flexode/contact.h — compliant contact (docs/model.md §4) and the friction laws
 * shared by the membrane's node contacts and by rigid ODE contacts.
 *
 * Owns: the Hunt–Crossley family normal force F = k d^1.5 (1 + chi d'), never
 * pulling; the exact damping chi v0 = g^-1(e) from the dimensionless impact
 * x'' = -x^1.5 (1 + c x') (GSL rk8pd + Brent), and the closed forms (Flores,
 * Hunt–Crossley, Lankarani–Nikravesh); a regularized Coulomb law (mu_s >= mu_k,
 * stick below v_stick); the implicit update of one contact node; and a near
 * callback helper that turns rigid–rigid ODE collisions into contact joints
 * with friction and soft ERP/CFM. Touches no element state and no world
 * besides the contact joints it creates. */
#ifndef FX_CONTACT_H
#define FX_CONTACT_H

#include "world.h"


#ifdef __cplusplus
extern "C" {
#endif

/* docs/model.md §4: undamped Hertz impact lasts TAU_HERTZ (m_star / k)^(2/5) v0^(-1/5).
 * This is the dimensionless duration of x'' = -x^1.5, x(0)=0, x'(0)=1. */
#define FX_TAU_HERTZ 3.218065

enum { FX_DAMP_EXACT = 0, FX_DAMP_FLORES, FX_DAMP_HC, FX_DAMP_LN };

/* Parses "exact|flores|hunt-crossley|lankarani-nikravesh"; -1 if none. */
int fx_damping_model(const char *name);

/* docs/model.md §4: k = (4/3) E* sqrt(R*), 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2,
 * 1/R* = 1/R1 + 1/R2 (R2 = inf for a flat face). N/m^1.5. */
double fx_hertz_k(double E1, double nu1, double E2, double nu2, double R1, double R2);

/* Undamped impact duration t_c = TAU (m/k)^(2/5) v0^(-1/5), s. */
double fx_hertz_duration(double mstar, double k, double v0);

/* The dimensionless impact x'' = -x^1.5 max(0, 1 + c x'), x(0) = 0, x'(0) = 1,
 * integrated (GSL rk8pd, rel. tol 1e-12) until x leaves 0: e = -x'(end) and
 * tau the contact duration. Returns 0 or FX_ENUMERIC. */
int fx_impact_dimless(double c, double *e, double *tau);

/* c = g^-1(e) (exact damping) by Brent's method on fx_impact_dimless; e in
 * (0, 1]. Returns 0, FX_EINPUT for e out of range, FX_ENUMERIC. */
int fx_restitution_inverse(double e, double *c, fx_err *err);

/* Dimensionless damping c = chi v0 that a damping model assigns to e. */
double fx_damping_c(int model, double e, double c_exact);

typedef struct fx_contact_params {
    double k;        /* N/m^1.5, Hertz stiffness (fx_hertz_k) */
    double e;        /* restitution coefficient target, (0, 1] */
    int damping;     /* FX_DAMP_* */
    double v_min;    /* m/s, floor on the onset speed in chi = c / v0 */
    double mu_s;     /* static friction coefficient (>= mu_k) */
    double mu_k;     /* kinetic friction coefficient */
    double v_stick;  /* m/s, below this tangential speed the contact sticks */
} fx_contact_params;

typedef struct fx_contact_model {
    fx_contact_params p;
    double c;        /* chi v0 for the chosen damping model and e */
    double c_exact;  /* g^-1(e) */
} fx_contact_model;

/* Checks the parameters (messages name contact.* keys) and solves c once. */
int fx_contact_model_init(fx_contact_model *m, const fx_contact_params *p, fx_err *err);

/* chi (s/m) for an impact starting at normal speed v0 (floored at v_min). */
double fx_contact_chi(const fx_contact_model *m, double v0);

/* Elastic energy stored at penetration d: (2/5) k d^2.5, J. */
double fx_contact_energy(const fx_contact_model *m, double d);

/* Regularized Coulomb, backward Euler on one point mass: the tangential
 * relative velocity w (in: after every other force, out: at the end of the
 * step) under a normal force fn over h. Below v_stick the law is viscous with
 * F = mu_s fn w / v_stick (stick); above, F = mu_k fn along -w (slip).
 * Returns the friction force magnitude; f_t gets the force vector. */
double fx_friction_update(const fx_contact_model *m, double mass, double h, double fn, double w[3], double f_t[3]);

/* One contact node over a step h, implicit in velocity (the damping and the
 * friction are stiff for light nodes; the elastic part is explicit):
 * d: penetration (m, > 0), chi: from the onset speed, n: unit normal from the
 * other body towards the node, v_s: velocity of the other surface at the
 * contact. v: the node's velocity after every other force (in) and at the end
 * of the step (out). f: the contact force on the node (normal + friction).
 * Returns the normal force (N, >= 0: never pulls). */
double fx_contact_node_update(const fx_contact_model *m, double mass, double h, double d, double chi,
                              const double n[3], const double v_s[3], double v[3], double f[3]);

/* ---- rigid–rigid contact through ODE contact joints ---- */

typedef struct fx_rigid_contact {
    double mu_s, mu_k;  /* friction: mu_s while the slip speed < v_stick, else mu_k */
    double v_stick;     /* m/s */
    double k;           /* N/m, contact stiffness (soft ERP/CFM) */
    double c;           /* N s/m, contact damping */
    int max_contacts;   /* per geom pair, <= 16 */
    long ncontacts;     /* output: contact joints created so far */
} fx_rigid_contact;

/* For the world's near callback: collides a and b (skipping geoms of the same
 * body) and adds contact joints to w->contacts with mu chosen from the slip
 * speed, friction direction 1 along the slip, ERP = hk/(hk + c) and
 * CFM = 1/(hk + c) (the ODE manual's spring-damper equivalence). */
int fx_rigid_contact_collide(fx_world *w, fx_rigid_contact *rc, dGeomID a, dGeomID b);

#ifdef __cplusplus
}
#endif

#endif
