/* flex/tether.c — what every tether model shares (ends, slack events, the
 * model dispatch) and the massless spring (docs/model.md §1, paper eq. 6):
 * T = ct (l - l0) + dt l' when l > l0, else 0, along the line A -> B. */
#include <stdlib.h>
#include <string.h>

#include "flex.h"

void fx_tether_init(fx_tether *t, const fx_elem_ops *ops, const fx_tether_params *p, fx_body *a,
                    const double pa_g[3], fx_body *b, const double pb_g[3])
{
    t->base.ops = ops;
    snprintf(t->base.name, sizeof t->base.name, "%s", ops->kind);
    t->p = *p;
    t->a = a;
    t->b = b;
    fx_v3_copy(t->pa_g, pa_g);
    fx_v3_copy(t->pb_g, pb_g);
    double A[3], B[3], d[3];
    fx_body_point_w(a, pa_g, A);
    fx_body_point_w(b, pb_g, B);
    fx_v3_sub(d, B, A);
    t->length = fx_v3_norm(d);
    t->slack = t->length < p->l0; /* exactly l0 (the tow's start) counts as taut */
}

void fx_tether_update_slack(fx_tether *t, fx_world *w, int slack_now)
{
    if (slack_now == t->slack) return;
    t->slack = slack_now;
    fx_world_event(w, slack_now ? "slack" : "taut", "tether=%s length=%.6g", t->base.name, t->length);
}

/* ---- the massless spring ---- */

static int spring_apply(fx_elem *e, fx_world *w)
{
    fx_tether *t = (fx_tether *)e;
    double A[3], B[3];
    /* the ends in world axes: R (p_g - com_g) + pos, the bits of ODE's
     * dBodyGetRelPointPos (fx_body_point_w: the same operations in its order) */
    fx_body_point_w(t->a, t->pa_g, A);
    fx_body_point_w(t->b, t->pb_g, B);
    double d[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
    double l = fx_v3_norm(d), T = 0;
    t->length = l;
    if (l > t->p.l0) {
        T = t->p.ct * (l - t->p.l0);
        /* Without damping (tether.dt = 0, the default) the rate is not needed:
         * ct (l - l0) > 0 here, and adding the +-0 that 0 * ldot gives leaves
         * it as it is, so skipping the two point-velocity queries changes no
         * bit (the world has checked every velocity finite after each step). */
        if (t->p.dt != 0) {
            const double *ca = t->a->com_g, *cb = t->b->com_g, *pa = t->pa_g, *pb = t->pb_g;
            dVector3 vA, vB;
            dBodyGetRelPointVel(t->a->id, pa[0] - ca[0], pa[1] - ca[1], pa[2] - ca[2], vA);
            dBodyGetRelPointVel(t->b->id, pb[0] - cb[0], pb[1] - cb[1], pb[2] - cb[2], vB);
            double dv[3] = {vB[0] - vA[0], vB[1] - vA[1], vB[2] - vA[2]};
            double ldot = fx_v3_dot(d, dv) / l;
            T += t->p.dt * ldot;
            if (T < 0) T = 0; /* a damper cannot push a string */
        }
    }
    t->tension_a = t->tension_b = T;
    /* slack is geometric: shorter than the free length. At exactly l0 the line is
     * straight with zero tension (the tow's start), which is not a slack event. */
    fx_tether_update_slack(t, w, l < t->p.l0);
    if (T > 0) {
        double s = T / l;
        dBodyAddForceAtPos(t->a->id, s * d[0], s * d[1], s * d[2], A[0], A[1], A[2]);
        dBodyAddForceAtPos(t->b->id, -s * d[0], -s * d[1], -s * d[2], B[0], B[1], B[2]);
    }
    return FX_OK;
}

static double spring_energy(const fx_elem *e)
{
    const fx_tether *t = (const fx_tether *)e;
    double A[3], B[3], d[3];
    fx_body_point_w(t->a, t->pa_g, A);
    fx_body_point_w(t->b, t->pb_g, B);
    fx_v3_sub(d, B, A);
    double x = fx_v3_norm(d) - t->p.l0;
    return x > 0 ? 0.5 * t->p.ct * x * x : 0.0;
}

static void spring_draw(const fx_elem *e, fx_draw *out)
{
    const fx_tether *t = (const fx_tether *)e;
    if (!out->polyline) return;
    double pts[6];
    fx_body_point_w(t->a, t->pa_g, pts);
    fx_body_point_w(t->b, t->pb_g, pts + 3);
    out->polyline(out->ctx, pts, 2, t->tension_b);
}

static const fx_elem_ops spring_ops = {
    .kind = "tether_spring",
    .pass = 0,
    .apply = spring_apply,
    .energy = spring_energy,
    .draw = spring_draw,
};

static int check_params(const fx_tether_params *p, fx_err *err)
{
    if (!(p->l0 > 0) || !isfinite(p->l0)) return fx_errf(err, FX_EINPUT, "tether.l0 = %g: must be > 0 (m)", p->l0);
    if (!(p->ct > 0) || !isfinite(p->ct)) return fx_errf(err, FX_EINPUT, "tether.ct = %g: must be > 0 (N/m)", p->ct);
    if (!(p->dt >= 0) || !isfinite(p->dt)) return fx_errf(err, FX_EINPUT, "tether.dt = %g: must be >= 0 (N s/m)", p->dt);
    return FX_OK;
}

fx_elem *fx_tether_spring_create(const fx_tether_params *p, fx_body *a, const double pa_g[3], fx_body *b,
                                 const double pb_g[3], fx_err *err)
{
    if (check_params(p, err)) return NULL;
    fx_tether *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    fx_tether_init(t, &spring_ops, p, a, pa_g, b, pb_g);
    return &t->base;
}

fx_elem *fx_tether_create(const char *model, const fx_tether_params *p, fx_body *a, const double pa_g[3],
                          fx_body *b, const double pb_g[3], fx_err *err)
{
    if (!strcmp(model, "spring")) return fx_tether_spring_create(p, a, pa_g, b, pb_g, err);
    if (check_params(p, err)) return NULL;
    if (!strcmp(model, "lumped")) return fx_tether_lumped_create(p, a, pa_g, b, pb_g, err);
    if (!strcmp(model, "modal")) return fx_tether_modal_create(p, a, pa_g, b, pb_g, err);
    fx_errf(err, FX_EINPUT, "tether.model = %s: not available in this build", model);
    return NULL;
}

