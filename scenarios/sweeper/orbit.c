/* scenarios/sweeper/orbit.c — LVLH relative gravity, absolute states, perigee. */
#include "orbit.h"

#include <stdlib.h>
#include <string.h>

void fx_orbit_init(fx_orbit *o, double altitude, int model)
{
    o->mu = FX_MU_EARTH;
    o->r0 = FX_R_EARTH + altitude;
    o->n = sqrt(o->mu / (o->r0 * o->r0 * o->r0));
    o->model = model;
}

int fx_orbit_model(const char *s)
{
    if (!strcmp(s, "none")) return FX_GRAV_NONE;
    if (!strcmp(s, "hcw")) return FX_GRAV_HCW;
    if (!strcmp(s, "nonlinear")) return FX_GRAV_NONLINEAR;
    return -1;
}

void fx_orbit_accel(const fx_orbit *o, const double x[3], const double v[3], double a[3])
{
    double n = o->n, n2 = n * n;
    switch (o->model) {
    case FX_GRAV_HCW:
        a[0] = 3 * n2 * x[0] + 2 * n * v[1];
        a[1] = -2 * n * v[0];
        a[2] = -n2 * x[2];
        return;
    case FX_GRAV_NONLINEAR: {
        /* -mu (R + rho)/|R + rho|^3 + mu/r0^2 x^ + n^2 (x, y, 0) - 2 w x rho' */
        double R[3] = {o->r0 + x[0], x[1], x[2]};
        double r = fx_v3_norm(R), g = o->mu / (r * r * r);
        a[0] = -g * R[0] + o->mu / (o->r0 * o->r0) + n2 * x[0] + 2 * n * v[1];
        a[1] = -g * R[1] + n2 * x[1] - 2 * n * v[0];
        a[2] = -g * R[2];
        return;
    }
    default:
        fx_v3_set(a, 0, 0, 0);
    }
}

double fx_orbit_potential(const fx_orbit *o, const double x[3])
{
    double n2 = o->n * o->n;
    switch (o->model) {
    case FX_GRAV_HCW: return -1.5 * n2 * x[0] * x[0] + 0.5 * n2 * x[2] * x[2];
    case FX_GRAV_NONLINEAR: {
        double R[3] = {o->r0 + x[0], x[1], x[2]};
        return -o->mu / fx_v3_norm(R) + o->mu / o->r0 - o->mu / (o->r0 * o->r0) * x[0] - 0.5 * n2 * (x[0] * x[0] + x[1] * x[1]);
    }
    default: return 0;
    }
}

void fx_orbit_accel_nodes(void *orbit, int n, const double *x, const double *v, double *a)
{
    const fx_orbit *o = orbit;
    for (int i = 0; i < n; i++) fx_orbit_accel(o, x + 3 * i, v + 3 * i, a + 3 * i);
}

void fx_orbit_absolute(const fx_orbit *o, double t, const double x[3], const double v[3], double r[3], double va[3])
{
    double th = o->n * t, c = cos(th), s = sin(th);
    double ex[3] = {c, s, 0}, ey[3] = {-s, c, 0}, ez[3] = {0, 0, 1};
    /* v_abs = V0 + w x rho + rho' with V0 = n r0 y^, w = n z^ */
    double vx = v[0] - o->n * x[1], vy = v[1] + o->n * (o->r0 + x[0]);
    for (int k = 0; k < 3; k++) {
        r[k] = (o->r0 + x[0]) * ex[k] + x[1] * ey[k] + x[2] * ez[k];
        va[k] = vx * ex[k] + vy * ey[k] + v[2] * ez[k];
    }
}

double fx_perigee_radius(double mu, const double r[3], const double v[3])
{
    double h[3], rn = fx_v3_norm(r), v2 = fx_v3_dot(v, v);
    fx_v3_cross(h, r, v);
    double eps = 0.5 * v2 - mu / rn, a = -mu / (2 * eps), h2 = fx_v3_dot(h, h);
    double e2 = 1 - h2 / (mu * a);
    double e = e2 > 0 ? sqrt(e2) : 0.0;
    /* p / (1 + e) holds for every conic and avoids a(1 - e) cancelling near e = 0 */
    return h2 / mu / (1 + e);
}

double fx_orbit_perigee_alt(const fx_orbit *o, double t, const double x[3], const double v[3])
{
    double r[3], va[3];
    fx_orbit_absolute(o, t, x, v, r, va);
    return fx_perigee_radius(o->mu, r, va) - FX_R_EARTH;
}

double fx_deorbit_dv(double mu, double r, double rp)
{
    return sqrt(mu / r) - sqrt(mu * (2 / r - 2 / (r + rp)));
}

/* ---- the element ---- */

typedef struct orbit_elem {
    fx_elem base;
    fx_orbit o;
    double *vprev; /* 3 per body: velocity at the previous step */
    int nb, cap;
    const fx_world *w; /* for the energy audit */
} orbit_elem;

static int ensure(orbit_elem *g, const fx_world *w)
{
    if (w->nbodies <= g->cap) return FX_OK;
    double *p = realloc(g->vprev, 3 * (size_t)w->nbodies * sizeof *p);
    if (!p) return FX_ENOMEM;
    g->vprev = p;
    g->cap = w->nbodies;
    return FX_OK;
}

static int orbit_apply(fx_elem *e, fx_world *w)
{
    orbit_elem *g = (orbit_elem *)e;
    g->w = w;
    if (g->o.model == FX_GRAV_NONE) return FX_OK;
    if (ensure(g, w)) return fx_errf(&w->err, FX_ENOMEM, "orbit: out of memory");
    for (int i = 0; i < w->nbodies; i++) {
        fx_body *b = w->bodies[i];
        const dReal *x = dBodyGetPosition(b->id), *v = dBodyGetLinearVel(b->id);
        double xp[3] = {x[0], x[1], x[2]}, vm[3], a[3], *vp = g->vprev + 3 * i;
        for (int k = 0; k < 3; k++) vm[k] = i < g->nb ? 1.5 * v[k] - 0.5 * vp[k] : v[k];
        for (int k = 0; k < 3; k++) vp[k] = v[k];
        fx_orbit_accel(&g->o, xp, vm, a);
        double m = fx_body_mass(b);
        dBodyAddForce(b->id, m * a[0], m * a[1], m * a[2]);
    }
    g->nb = w->nbodies;
    return FX_OK;
}

/* Potential of the bodies in the frame (the nodes' is below 1e-6 of it). */
static double orbit_energy(const fx_elem *e)
{
    const orbit_elem *g = (const orbit_elem *)e;
    double E = 0;
    for (int i = 0; g->w && i < g->w->nbodies; i++) {
        const dReal *x = dBodyGetPosition(g->w->bodies[i]->id);
        double xp[3] = {x[0], x[1], x[2]};
        E += fx_body_mass(g->w->bodies[i]) * fx_orbit_potential(&g->o, xp);
    }
    return E;
}

static void orbit_destroy(fx_elem *e)
{
    free(((orbit_elem *)e)->vprev);
}

static const fx_elem_ops orbit_ops = {
    .kind = "orbit_gravity",
    .pass = 0,
    .apply = orbit_apply,
    .energy = orbit_energy,
    .destroy = orbit_destroy,
};

fx_elem *fx_orbit_elem_create(const fx_orbit *o, fx_err *err)
{
    orbit_elem *g = calloc(1, sizeof *g);
    if (!g) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    g->base.ops = &orbit_ops;
    snprintf(g->base.name, sizeof g->base.name, "orbit");
    g->o = *o;
    return &g->base;
}
