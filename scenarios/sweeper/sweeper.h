/* scenarios/sweeper/sweeper.h — the momentum-exchange debris sweeper of seed
 * 001 (docs/model.md §5): four thruster modules on a rigid square frame hold a
 * membrane that captures a debris, pushes it through the de-orbit burn and
 * throws it off. --model 2d is the seed's reduction: two modules on the
 * frame's section and a string, in the orbital plane.
 *
 * Frame + modules are one composite ODE body ("stack"): the seed's frame is
 * rigid, a composite is exactly rigid (no joint drift, no ERP to tune, no
 * solver rows), and fuel burn simply recomputes its mass, centre of mass and
 * inertia from the parts each step (fx_body_set_mass keeps the motion). The
 * membrane's boundary strip is part of that rigid mass. */
#ifndef FX_SWEEPER_H
#define FX_SWEEPER_H

#include "config.h"
#include "contact.h"
#include "membrane.h"
#include "orbit.h"
#include "shaper.h"
#include "world.h"

#define FX_SW_MAX_MODULES 4
#define FX_SW_MAX_GEOMS 8

extern const fx_param_def fx_sw_keys[];

enum { FX_PH_APPROACH = 0, FX_PH_CAPTURE, FX_PH_BURN, FX_PH_DEPARTURE, FX_PH_DONE, FX_PH_FAILED };
const char *fx_sw_phase_name(int phase);

/* Controller settings, read once from the config (control.* keys). */
typedef struct fx_sw_ctrl_params {
    double kd_n;          /* 1/s, normal relative-velocity gain */
    double kp_l, kd_l;    /* 1/s^2, 1/s: lateral centring PD */
    double kp_l_burn;     /* 1/s^2, lateral stiffness in the burn: the loaded membrane
                           * drags the debris along, so stiffness there only buys a
                           * steady sideways push (cross-track dv); default 0 */
    double att_w, att_z;  /* rad/s, -: attitude loop frequency and damping */
    double a_hold;        /* m/s^2, capture push (contact force m_d a_hold) */
    double a_burn;        /* m/s^2, burn acceleration of the stack + debris */
    double ramp;          /* s, burn ramp-up */
    fx_shaper burn_shaper; /* burn.shaper (docs/shaping.md §7): kind NONE = the plain
                           * cosine ramp; otherwise the ramp convolved with ZV/ZVD/EI */
    double dv_target;     /* m/s, de-orbit dv to deliver */
    double settle_t, v_tol, r_tol; /* capture: hold this long with |v_rel| < v_tol, |r_lat| < r_tol */
    double lost_t;        /* s, contact lost this long after capture = slipped off */
    double slip_r;        /* m, lateral offset that counts as slipped off */
    double max_defl;      /* m, membrane deflection bound */
    double clearance;     /* m, departure done at this gap */
    double t_approach, t_capture, t_burn, t_depart; /* s, phase timeouts */
} fx_sw_ctrl_params;

/* What the controller saw and decided: results for the summary. */
typedef struct fx_sw_ctrl {
    int phase;
    double t_phase;       /* s, when the current phase began */
    double t_phase_start[FX_PH_FAILED + 1];
    char verdict[32];     /* "ok" or the failure */
    double t_settle;      /* s, start of the current calm stretch (capture), -1 if none */
    double t_nocontact;   /* s, start of the current contact gap, -1 if touching */
    int captured, released;
    double dv_sensed;     /* m/s, sensed dv along the push direction since first contact */
    double s_dir[3];      /* burn direction (unit, LVLH) */
    double t_contact0, t_contact1; /* s, first contact and release */
    double v_sep;         /* m/s, separation speed at release */
    double f_peak, defl_peak, depth_peak; /* N, m, m */
    double a_cmd;         /* m/s^2, current commanded stack acceleration */
    double Aplus[3 * FX_SW_MAX_MODULES * 6]; /* allocation pseudo-inverse, body axes */
    double com_alloc[3];  /* CoM for which Aplus was built */
    int alloc_ok;
} fx_sw_ctrl;

typedef struct fx_sw_part {
    double m, c_g[3], dims[3]; /* kg; centre in the stack's geometric frame; box sides */
} fx_sw_part;

typedef struct fx_sweeper {
    fx_world *w;
    const fx_config *cfg;
    fx_orbit orbit;
    int dim;                       /* 3, or 2 for --model 2d */
    fx_body *stack, *debris;
    fx_elem *membrane, *gravity;
    int nmod;
    fx_thruster *thr[FX_SW_MAX_MODULES];
    double dry, isp, fmax;         /* kg, s, N per module */
    double fuel[FX_SW_MAX_MODULES], fuel0[FX_SW_MAX_MODULES]; /* kg */
    double fuel_int[FX_SW_MAX_MODULES]; /* kg, integral of |F| / (Isp g0) dt */
    double p_prop[3];              /* kg m/s, momentum carried off by the spent propellant */
    fx_sw_part parts[FX_SW_MAX_GEOMS + 1]; /* frame bars, then modules */
    int nparts, nbars;
    dGeomID geoms[FX_SW_MAX_GEOMS];
    fx_contact_model cm;
    fx_rigid_contact rigid;
    double debris_mass;
    int debris_shape;              /* FX_SHAPE_BOX or FX_SHAPE_CYLINDER */
    double debris_dims[3];
    fx_sw_ctrl_params cp;
    fx_sw_ctrl c;
    double perigee0;               /* m, debris perigee altitude at t = 0 */
} fx_sweeper;

int fx_sw_build(fx_sweeper *s, const fx_config *cfg, fx_err *err);
/* The cross-checks fx_sw_build makes before it builds anything (FX_EINPUT). */
int fx_sw_check_config(const fx_config *cfg, fx_err *err);
void fx_sw_free(fx_sweeper *s);

/* Recomputes the stack's mass properties from its parts and fuel. */
void fx_sw_update_mass(fx_sweeper *s);
double fx_sw_stack_mass(const fx_sweeper *s);
/* Debris centre relative to the membrane centre, in the stack's axes (m) and
 * its rate (m/s); component 1 is along the membrane normal. */
void fx_sw_relative(const fx_sweeper *s, double r_b[3], double v_b[3]);
/* Angle between the debris's long axis at start (cylinder axis; box: body
 * y) and the membrane normal, rad: 0 end-on, pi/2 broadside. */
double fx_sw_debris_tilt(const fx_sweeper *s);
/* Debris osculating perigee altitude now, m. */
double fx_sw_perigee(const fx_sweeper *s);
/* Total linear momentum including the spent propellant, kg m/s. */
void fx_sw_momentum(const fx_sweeper *s, double p[3]);

/* Burns the fuel for thruster t's last step: dm = |F| h / (Isp g0) (capped
 * at *fuel); p_prop gains dm times the module's velocity. Returns dm. The
 * caller updates the body's mass. */
double fx_sw_tank_burn(fx_thruster *t, double isp, double h, double *fuel, double p_prop[3]);

/* The world's control hook: fuel, phases, thrust allocation. */
int fx_sw_control(fx_world *w, void *sweeper);
/* Run-loop stop test: the phase machine finished or failed. */
int fx_sw_finished(const fx_sweeper *s);

#endif
