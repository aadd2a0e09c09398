/* flex/membrane.c — lumped-mass membrane / string on a rigid frame, with
 * compliant node contact (docs/model.md §4–5).
 *
 * Design note. Node (i, j) sits at origin + (i dx - lx/2) u + (j dy - ly/2) v
 * in the frame's geometric frame. Each grid edge is a tension-only spring
 * representing a strip of the membrane: along u, stiffness et dy/dx and
 * tension N dy at its flat length dx (free length dx (1 - N/et)), so the
 * transverse wave speed is c = sqrt(N/sigma) and the lumped first frequency is
 * 2 sqrt(N/sigma) sqrt(sin^2(pi/2Nx)/dx^2 + sin^2(pi/2Ny)/dy^2) (docs/model.md §3's
 * chain formula in two directions). Shear stiffness comes from the
 * pretension alone (a woven mesh). Each edge also carries a dashpot on the
 * full relative velocity, c = beta (N dy/dx) with beta = 2 zeta/omega1: the
 * transverse damping matrix is then beta times the geometric stiffness, a
 * stiffness-proportional damping with ratio zeta on the first mode.
 *
 * Boundary nodes ride on the frame. Interior nodes take symplectic-Euler
 * sub-steps (like ODE) through the world step, while the rigid bodies move
 * as ODE just moved them (x0 + tau v, R0 + tau [w]x R0: exactly the ODE step's
 * translation). What the nodes exchange with each body (frame springs,
 * contact, friction) is summed as an impulse and given to the body in the next
 * apply as a constant force over the next step: a one-step lag that keeps
 * total momentum exact (fx_elem momentum counts the impulse not yet applied).
 *
 * Contact planes are found once per world step by dCollide of a probe sphere
 * (node radius + margin) against each body's geom at the step's start pose;
 * within the sub-steps the plane moves with the body. */
#include "membrane.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

typedef struct cbody {
    fx_body *b;
    fx_contact_model m;   /* unused for the frame */
    double rbound;        /* m, bound on the shape's distance from the CoM */
    double x0[3], R0[9];  /* CoM and rotation at the start of the step */
    double v[3], w[3];    /* the step's velocity (read after ODE moved the body) */
    double J[3], L[3];    /* impulse and angular impulse about the CoM, this step */
    double Jp[3], Lp[3];  /* last step's, applied in apply */
    double Jc[3];         /* cumulative contact impulse */
} cbody;

typedef struct fx_membrane {
    fx_elem base;
    fx_membrane_params p;
    cbody fr;                      /* the frame */
    cbody cb[FX_MEMBRANE_MAX_BODIES];
    int ncb;
    int n, nl, nb, nsub;
    double dx, dy, mnode, mboundary, omega1;
    double *x, *v, *f, *a, *p0;   /* 3n each: position, velocity, force, relative-gravity acceleration (this step; 0 on the boundary), flat point (geometric frame) */
    double *br0;                   /* 3nb: boundary offsets from the frame CoM at step start, world */
    double *brr;                   /* 3nb: the same offsets at the current sub-step */
    double *bw0, *bww;             /* 3nb: w x br0 and w x (w x br0), per step */
    int *bidx;                     /* nb boundary node indices */
    unsigned char *fixed;
    int *li, *lj;                  /* links (energy, sub-step count; the sub-step uses the grid below) */
    double *lk, *ll0, *lc;
    double ku, lu0, cu, kv, lv0, cv; /* N/m, m, N s/m: every u edge alike, every v edge alike */
    int ju0, ju1;                  /* rows [ju0, ju1) carry u edges (a string: row 0) */
    double *fu, *fv;               /* 3n each, 3nx of zeros before: force of the u / v edge starting at
                                    * a node on that node; zero where there is no edge (scratch) */
    double *fuv_mem;               /* the allocation behind fu, fv */
    int *cidx, ncon;               /* nodes with a contact plane this step, ascending */
    double *vold;                  /* 3 per contact node: its velocity before the sub-step (scratch) */
    double *esc;                   /* 4n: edge_run's scratch */
    signed char *plane;            /* contact body per node, -1: none */
    unsigned char *touch;
    double *sb, *nb_, *chi, *depth;/* plane point and normal in body axes (from CoM), chi, last depth */
    dGeomID probe;
    double margin;
    fx_membrane_accel_fn accel;
    void *accel_data;
    double vsum;                   /* sum of the interior velocities (finiteness check) */
    fx_membrane_stats st;
} fx_membrane;

static const fx_elem_ops membrane_ops;

/* ---- rigid pose over the step ---- */

static void snapshot(cbody *c)
{
    const dReal *x = dBodyGetPosition(c->b->id);
    fx_v3_set(c->x0, x[0], x[1], x[2]);
    fx_body_rot(c->b, c->R0);
}

static void read_vel(cbody *c)
{
    const dReal *v = dBodyGetLinearVel(c->b->id), *w = dBodyGetAngularVel(c->b->id);
    fx_v3_set(c->v, v[0], v[1], v[2]);
    fx_v3_set(c->w, w[0], w[1], w[2]);
}

/* r0: offset from the CoM at the step's start (world); out: that point at tau,
 * its arm r from the CoM at tau, and its velocity. */
static void ride(const cbody *c, const double r0[3], double tau, double x[3], double r[3], double vp[3])
{
    double wr[3];
    fx_v3_cross(wr, c->w, r0);
    for (int k = 0; k < 3; k++) r[k] = r0[k] + tau * wr[k];
    fx_v3_cross(wr, c->w, r);
    for (int k = 0; k < 3; k++) {
        x[k] = c->x0[k] + tau * c->v[k] + r[k];
        vp[k] = c->v[k] + wr[k];
    }
}

static void add_impulse(cbody *c, const double r[3], const double J[3])
{
    double t[3];
    fx_v3_add(c->J, c->J, J);
    fx_v3_cross(t, r, J);
    fx_v3_add(c->L, c->L, t);
}

/* ---- construction ---- */

static int check_params(const fx_membrane_params *p, fx_err *err)
{
    if (p->nx < 3) return fx_errf(err, FX_EINPUT, "membrane.nodes = %d along u: must be >= 3", p->nx);
    if (p->ny != 1 && p->ny < 3) return fx_errf(err, FX_EINPUT, "membrane.nodes = %d along v: must be 1 (string) or >= 3", p->ny);
    if (!(p->lx > 0) || (p->ny > 1 && !(p->ly > 0)))
        return fx_errf(err, FX_EINPUT, "membrane span %g x %g: must be > 0 (m)", p->lx, p->ly);
    if (!(p->sigma > 0)) return fx_errf(err, FX_EINPUT, "membrane.density = %g: must be > 0", p->sigma);
    if (!(p->tension > 0)) return fx_errf(err, FX_EINPUT, "membrane.tension = %g: must be > 0", p->tension);
    if (!(p->et > p->tension))
        return fx_errf(err, FX_EINPUT, "membrane.et = %g: must exceed membrane.tension = %g (free length > 0)", p->et, p->tension);
    if (!(p->zeta >= 0)) return fx_errf(err, FX_EINPUT, "membrane.zeta = %g: must be >= 0", p->zeta);
    if (!(p->node_radius > 0)) return fx_errf(err, FX_EINPUT, "membrane.node_radius = %g: must be > 0 (m)", p->node_radius);
    if (fabs(fx_v3_norm(p->u_b) - 1) > 1e-9 || fabs(fx_v3_norm(p->v_b) - 1) > 1e-9 || fabs(fx_v3_dot(p->u_b, p->v_b)) > 1e-9)
        return fx_errf(err, FX_EINPUT, "membrane axes: u and v must be orthonormal");
    return FX_OK;
}

static int alloc_arrays(fx_membrane *m, size_t nl)
{
    size_t n = (size_t)m->n;
    m->x = calloc(3 * n, sizeof *m->x); m->v = calloc(3 * n, sizeof *m->v);
    m->f = calloc(3 * n, sizeof *m->f); m->a = calloc(3 * n, sizeof *m->a);
    m->p0 = calloc(3 * n, sizeof *m->p0); m->sb = calloc(3 * n, sizeof *m->sb);
    m->nb_ = calloc(3 * n, sizeof *m->nb_); m->chi = calloc(n, sizeof *m->chi);
    m->depth = calloc(n, sizeof *m->depth); m->fixed = calloc(n, 1);
    m->plane = malloc(n); m->touch = calloc(n, 1);
    m->bidx = calloc(n, sizeof *m->bidx); m->br0 = calloc(3 * n, sizeof *m->br0); m->brr = calloc(3 * n, sizeof *m->brr);
    m->bw0 = calloc(3 * n, sizeof *m->bw0); m->bww = calloc(3 * n, sizeof *m->bww);
    m->li = calloc(nl, sizeof *m->li); m->lj = calloc(nl, sizeof *m->lj);
    m->lk = calloc(nl, sizeof *m->lk); m->ll0 = calloc(nl, sizeof *m->ll0); m->lc = calloc(nl, sizeof *m->lc);
    size_t pad = 3 * (size_t)m->p.nx;
    m->fuv_mem = calloc(2 * (pad + 3 * n), sizeof *m->fuv_mem);
    m->cidx = calloc(n, sizeof *m->cidx); m->vold = calloc(3 * n, sizeof *m->vold);
    m->esc = calloc(4 * n, sizeof *m->esc);
    if (!m->x || !m->v || !m->f || !m->a || !m->p0 || !m->sb || !m->nb_ || !m->chi || !m->depth || !m->fixed ||
        !m->plane || !m->touch || !m->bidx || !m->br0 || !m->brr || !m->bw0 || !m->bww || !m->li || !m->lj || !m->lk || !m->ll0 || !m->lc ||
        !m->fuv_mem || !m->cidx || !m->vold || !m->esc)
        return FX_ENOMEM;
    m->fu = m->fuv_mem + pad;
    m->fv = m->fu + 3 * n + pad;
    memset(m->plane, -1, n);
    return FX_OK;
}

static void add_link(fx_membrane *m, int i, int j, double tension, double k, double l, double c)
{
    int q = m->nl++;
    m->li[q] = i;
    m->lj[q] = j;
    m->lk[q] = k;
    m->ll0[q] = l - tension / k;
    m->lc[q] = c;
}

/* docs/model.md §3 lumped chain, in each direction of the grid */
static double lumped_omega1(const fx_membrane_params *p, double dx, double dy)
{
    double sx = sin(M_PI / (2.0 * (p->nx - 1))) / dx;
    if (p->ny == 1) return 2.0 * sqrt(p->tension / p->sigma) * sx;
    double sy = sin(M_PI / (2.0 * (p->ny - 1))) / dy;
    return 2.0 * sqrt(p->tension / p->sigma) * sqrt(sx * sx + sy * sy);
}

static void build_links(fx_membrane *m)
{
    const fx_membrane_params *p = &m->p;
    int ny = p->ny;
    double beta = m->omega1 > 0 ? 2.0 * p->zeta / m->omega1 : 0.0;
    if (ny == 1) {
        double k = p->et / m->dx;
        for (int i = 0; i + 1 < p->nx; i++) add_link(m, i, i + 1, p->tension, k, m->dx, beta * p->tension / m->dx);
        m->ju0 = 0, m->ju1 = 1;
        m->ku = m->lk[0], m->lu0 = m->ll0[0], m->cu = m->lc[0];
        return;
    }
    m->ju0 = 1, m->ju1 = ny - 1;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < p->nx; i++) {
            int a = j * p->nx + i;
            int bu = i + 1 < p->nx && j > 0 && j < ny - 1;  /* edges along the frame carry nothing */
            int bv = j + 1 < ny && i > 0 && i < p->nx - 1;
            if (bu) add_link(m, a, a + 1, p->tension * m->dy, p->et * m->dy / m->dx, m->dx, beta * p->tension * m->dy / m->dx);
            if (bv) add_link(m, a, a + p->nx, p->tension * m->dx, p->et * m->dx / m->dy, m->dy, beta * p->tension * m->dx / m->dy);
        }
    /* the first link is a v edge of row 0, the u edges start in row 1 */
    int qu = p->nx - 2;
    assert(m->lj[0] - m->li[0] == p->nx && m->lj[qu] - m->li[qu] == 1);
    m->kv = m->lk[0], m->lv0 = m->ll0[0], m->cv = m->lc[0];
    m->ku = m->lk[qu], m->lu0 = m->ll0[qu], m->cu = m->lc[qu];
}

static void place_nodes(fx_membrane *m, fx_body *frame)
{
    const fx_membrane_params *p = &m->p;
    for (int j = 0; j < p->ny; j++)
        for (int i = 0; i < p->nx; i++) {
            int q = j * p->nx + i;
            double a = i * m->dx - 0.5 * p->lx, b = p->ny == 1 ? 0.0 : j * m->dy - 0.5 * p->ly;
            double *g = m->p0 + 3 * q;
            for (int k = 0; k < 3; k++) g[k] = p->origin_g[k] + a * p->u_b[k] + b * p->v_b[k];
            fx_body_point_w(frame, g, m->x + 3 * q);
            fx_body_point_vel_w(frame, g, m->v + 3 * q);
            int edge = i == 0 || i == p->nx - 1 || (p->ny > 1 && (j == 0 || j == p->ny - 1));
            m->fixed[q] = (unsigned char)edge;
            if (edge) m->bidx[m->nb++] = q;
        }
}

static void membrane_destroy(fx_elem *e)
{
    fx_membrane *m = (fx_membrane *)e;
    free(m->x); free(m->v); free(m->f); free(m->a); free(m->p0); free(m->sb); free(m->nb_);
    free(m->chi); free(m->depth); free(m->fixed); free(m->plane); free(m->touch); free(m->bidx);
    free(m->br0); free(m->brr); free(m->bw0); free(m->bww); free(m->li); free(m->lj); free(m->lk); free(m->ll0); free(m->lc);
    free(m->fuv_mem); free(m->cidx); free(m->vold); free(m->esc);
    if (m->probe) dGeomDestroy(m->probe);
}

fx_elem *fx_membrane_create(const fx_membrane_params *p, fx_body *frame, fx_err *err)
{
    if (check_params(p, err)) return NULL;
    fx_membrane *m = calloc(1, sizeof *m);
    if (!m) { fx_errf(err, FX_ENOMEM, "out of memory for the membrane"); return NULL; }
    m->base.ops = &membrane_ops;
    snprintf(m->base.name, sizeof m->base.name, "%s", p->ny == 1 ? "string" : "membrane");
    m->p = *p;
    m->fr.b = frame;
    m->n = p->nx * p->ny;
    m->nl = 0;
    m->dx = p->lx / (p->nx - 1);
    m->dy = p->ny == 1 ? 1.0 : p->ly / (p->ny - 1);
    m->mnode = p->sigma * m->dx * (p->ny == 1 ? 1.0 : m->dy);
    m->omega1 = lumped_omega1(p, m->dx, m->dy);
    if (alloc_arrays(m, 2 * (size_t)m->n)) { /* at most two links start at a node */
        membrane_destroy(&m->base);
        free(m);
        fx_errf(err, FX_ENOMEM, "out of memory for the membrane");
        return NULL;
    }
    place_nodes(m, frame);
    build_links(m);
    /* boundary mass: the tributary area of the edge nodes (half / quarter cells) */
    m->mboundary = p->ny == 1 ? m->mnode : p->sigma * (p->lx * p->ly) - (p->nx - 2) * (p->ny - 2) * m->mnode;
    m->margin = p->node_radius;
    m->probe = dCreateSphere(0, p->node_radius + m->margin);
    return &m->base;
}

int fx_membrane_add_contact(fx_elem *e, fx_body *body, const fx_contact_model *cm, fx_err *err)
{
    fx_membrane *m = (fx_membrane *)e;
    if (m->ncb == FX_MEMBRANE_MAX_BODIES) return fx_errf(err, FX_EINPUT, "membrane: more than %d contact bodies", FX_MEMBRANE_MAX_BODIES);
    if (!body->geom) return fx_errf(err, FX_EINPUT, "membrane contact with %s: the body has no collision geom", body->name);
    cbody *c = &m->cb[m->ncb++];
    memset(c, 0, sizeof *c);
    c->b = body;
    c->m = *cm;
    dReal aabb[6];
    dGeomGetAABB(body->geom, aabb);
    const dReal *x = dBodyGetPosition(body->id);
    double r2 = 0;
    for (int k = 0; k < 8; k++) {
        double d[3] = {aabb[(k & 1)] - x[0], aabb[2 + ((k >> 1) & 1)] - x[1], aabb[4 + ((k >> 2) & 1)] - x[2]};
        if (fx_v3_dot(d, d) > r2) r2 = fx_v3_dot(d, d);
    }
    c->rbound = sqrt(r2);
    m->nsub = 0; /* recomputed with the contact stiffness */
    return FX_OK;
}

void fx_membrane_set_accel(fx_elem *e, fx_membrane_accel_fn fn, void *data)
{
    fx_membrane *m = (fx_membrane *)e;
    m->accel = fn;
    m->accel_data = data;
}

/* Sub-steps so that omega h_sub <= 1.25 for the stiffest of: the in-plane
 * chain 2 sqrt(k/m), and each contact at the design depth
 * sqrt(1.5 k d^0.5 / m). Symplectic Euler is stable to omega h = 2. */
static int substeps_for(const fx_membrane *m, double h)
{
    if (m->p.substeps > 0) return m->p.substeps;
    double kmax = 0;
    for (int q = 0; q < m->nl; q++) if (m->lk[q] > kmax) kmax = m->lk[q];
    double w2 = 4.0 * kmax / m->mnode;
    for (int c = 0; c < m->ncb; c++) {
        double wc2 = 1.5 * m->cb[c].m.p.k * sqrt(m->p.depth_design) / m->mnode;
        if (wc2 > w2) w2 = wc2;
    }
    int n = (int)ceil(h * sqrt(w2) / 1.25);
    return n < 1 ? 1 : n;
}

/* ---- the step ---- */

static void apply_pending(cbody *c, double h)
{
    dBodyAddForce(c->b->id, c->Jp[0] / h, c->Jp[1] / h, c->Jp[2] / h);
    dBodyAddTorque(c->b->id, c->Lp[0] / h, c->Lp[1] / h, c->Lp[2] / h);
}

/* Deepest plane among the contact bodies for node q at the step's start. */
static void detect_node(fx_membrane *m, int q)
{
    const double *x = m->x + 3 * q;
    double best = -INFINITY;
    m->plane[q] = -1;
    for (int c = 0; c < m->ncb; c++) {
        cbody *cb = &m->cb[c];
        double d[3], lim = cb->rbound + m->p.node_radius + m->margin;
        fx_v3_sub(d, x, cb->x0);
        if (fx_v3_dot(d, d) > lim * lim) continue;
        dContactGeom g;
        dGeomSetPosition(m->probe, x[0], x[1], x[2]);
        if (dCollide(m->probe, cb->b->geom, 1, &g, sizeof g) < 1 || g.depth <= best) continue;
        best = g.depth;
        double s[3], nw[3] = {g.normal[0], g.normal[1], g.normal[2]};
        for (int k = 0; k < 3; k++) s[k] = x[k] - (m->p.node_radius + m->margin - g.depth) * nw[k] - cb->x0[k];
        fx_m3_tmul(m->sb + 3 * q, cb->R0, s);
        fx_m3_tmul(m->nb_ + 3 * q, cb->R0, nw);
        m->plane[q] = (signed char)c;
    }
    if (m->plane[q] < 0) m->touch[q] = 0;
}

static int membrane_apply(fx_elem *e, fx_world *w)
{
    fx_membrane *m = (fx_membrane *)e;
    if (!m->nsub) m->nsub = substeps_for(m, w->h);
    apply_pending(&m->fr, w->h);
    snapshot(&m->fr);
    for (int c = 0; c < m->ncb; c++) {
        apply_pending(&m->cb[c], w->h);
        snapshot(&m->cb[c]);
    }
    for (int b = 0; b < m->nb; b++) {
        double r[3];
        fx_v3_sub(r, m->p0 + 3 * m->bidx[b], m->fr.b->com_g);
        fx_m3_mul(m->br0 + 3 * b, m->fr.R0, r);
    }
    m->ncon = 0;
    for (int q = 0; q < m->n; q++) {
        if (m->fixed[q]) continue;
        detect_node(m, q);
        if (m->plane[q] >= 0) m->cidx[m->ncon++] = q;
    }
    return FX_OK;
}

/* One edge family: the edge from node q to q + dq for q = q0 + i, i < len,
 * force on node q into fe[3q..3q+2]. Constant stiffness, free length and
 * dashpot, no index arrays, one call for all rows (the caller zeroes the
 * edges that wrap past a row's end). The node arrays interleave x, y, z, so
 * the passes are either flat over the 3 len components or over the edges,
 * each a straight loop GCC vectorizes; the arithmetic is the one-loop
 * version's, operation for operation (d0^2 + d1^2 + d2^2, then
 * k (1 - l0 / l), then s d + c dv). sc: 4 len doubles of scratch. */
/* ifunc resolvers run before ThreadSanitizer's runtime is up and crash a
 * -fsanitize=thread build at start (make test-tsan): one version there. */
#if defined(__SANITIZE_THREAD__)
#define FX_CLONES
#else
#define FX_CLONES __attribute__((target_clones("avx2", "default")))
#endif

/* 256-bit sqrt/div where the CPU has them; no FMA, so the same bits (ifunc) */
FX_CLONES
static void edge_run(const double *restrict x, const double *restrict v, double *restrict fe, double *restrict sc,
                     int q0, int len, int dq, double k, double l0, double c)
{
    double *restrict c3 = sc + len; /* 3 len: squared components, then s repeated per component */
    int n3 = 3 * len;
    x += 3 * q0, v += 3 * q0, fe += 3 * q0, dq *= 3;
    for (int i = 0; i < n3; i++) {
        double d = x[i + dq] - x[i];
        c3[i] = d * d;
    }
    for (int i = 0; i < len; i++) sc[i] = c3[3 * i] + c3[3 * i + 1] + c3[3 * i + 2];
    for (int i = 0; i < len; i++) {
        double s = k * (1.0 - l0 / sqrt(sc[i]));
        sc[i] = s > 0 ? s : 0.0; /* tension only: a membrane wrinkles */
    }
    for (int i = 0; i < len; i++) c3[3 * i] = c3[3 * i + 1] = c3[3 * i + 2] = sc[i];
    for (int i = 0; i < n3; i++) fe[i] = c3[i] * (x[i + dq] - x[i]) + c * (v[i + dq] - v[i]);
}

/* The flat node loops, cloned like edge_run. */
FX_CLONES
static void node_sum(double *restrict f, const double *restrict fu, const double *restrict fv, int n3, int row)
{
    for (int i = 0; i < n3; i++) f[i] = ((-fv[i - row] - fu[i - 3]) + fu[i]) + fv[i];
}

FX_CLONES
static void kick(double *restrict v, const double *restrict f, const double *restrict a, double hm, double hs, int n3)
{
    for (int i = 0; i < n3; i++) v[i] += hm * f[i] + hs * a[i];
}

FX_CLONES
static void drift(double *restrict x, const double *restrict v, double hs, int n3)
{
    for (int i = 0; i < n3; i++) x[i] += hs * v[i];
}

/* Edge forces, then each node's sum f = -fv(a - nx) - fu(a - 1) + fu(a) + fv(a):
 * the order in which the old per-link scatter added them (v edge from the
 * row below, u edge from the left, then the node's own u and v edges), so
 * the sum is the same to the bit. Missing edges (along the frame, past the
 * grid's ends) are zeros in fu, fv that are never written. */
static void link_forces(fx_membrane *m)
{
    int nx = m->p.nx, ny = m->p.ny, n3 = 3 * m->n;
    /* u: rows ju0 .. ju1 - 1, the last node of each row wraps to the next row */
    edge_run(m->x, m->v, m->fu, m->esc, m->ju0 * nx, (m->ju1 - m->ju0) * nx - 1, 1, m->ku, m->lu0, m->cu);
    for (int j = m->ju0; j < m->ju1; j++) fx_v3_set(m->fu + 3 * (j * nx + nx - 1), 0, 0, 0);
    /* v: rows 0 .. ny - 2, columns 1 .. nx - 2; the frame's sides (columns 0, nx - 1) carry nothing */
    if (ny > 1) {
        edge_run(m->x, m->v, m->fv, m->esc, 1, (ny - 2) * nx + nx - 2, nx, m->kv, m->lv0, m->cv);
        for (int j = 0; j + 1 < ny; j++) {
            fx_v3_set(m->fv + 3 * j * nx, 0, 0, 0);
            fx_v3_set(m->fv + 3 * (j * nx + nx - 1), 0, 0, 0);
        }
    }
    node_sum(m->f, m->fu, m->fv, n3, 3 * nx);
}

/* ride() for every boundary node, with the cross products done once per
 * step (read_boundary): r = r0 + tau w x r0, v = v + w x r. */
static void ride_boundary(fx_membrane *m, double tau)
{
    const cbody *c = &m->fr;
    for (int b = 0; b < m->nb; b++) {
        double *x = m->x + 3 * m->bidx[b], *v = m->v + 3 * m->bidx[b], *r = m->brr + 3 * b;
        const double *r0 = m->br0 + 3 * b, *w0 = m->bw0 + 3 * b, *ww = m->bww + 3 * b;
        for (int k = 0; k < 3; k++) {
            r[k] = r0[k] + tau * w0[k];
            x[k] = c->x0[k] + tau * c->v[k] + r[k];
            v[k] = c->v[k] + w0[k] + tau * ww[k];
        }
    }
}

static void read_boundary(fx_membrane *m)
{
    for (int b = 0; b < m->nb; b++) {
        fx_v3_cross(m->bw0 + 3 * b, m->fr.w, m->br0 + 3 * b);
        fx_v3_cross(m->bww + 3 * b, m->fr.w, m->bw0 + 3 * b);
    }
}

/* The frame holds the boundary nodes: it takes the link forces on them. */
static void frame_reaction(fx_membrane *m, double hs)
{
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    for (int b = 0; b < m->nb; b++) {
        const double *f = m->f + 3 * m->bidx[b], *r = m->brr + 3 * b;
        F[0] += f[0]; F[1] += f[1]; F[2] += f[2];
        T[0] += r[1] * f[2] - r[2] * f[1];
        T[1] += r[2] * f[0] - r[0] * f[2];
        T[2] += r[0] * f[1] - r[1] * f[0];
    }
    fx_v3_axpy(m->fr.J, hs, F);
    fx_v3_axpy(m->fr.L, hs, T);
}

/* Node q in contact with its plane at tau: implicit contact update of v. */
static void contact_node(fx_membrane *m, int q, double tau, double hs, const double vold[3])
{
    cbody *cb = &m->cb[(int)m->plane[q]];
    double r0[3], nw[3], s[3], r[3], vs[3], fc[3], J[3];
    fx_m3_mul(r0, cb->R0, m->sb + 3 * q);
    ride(cb, r0, tau, s, r, vs);
    fx_m3_mul(r0, cb->R0, m->nb_ + 3 * q);
    double wr[3];
    fx_v3_cross(wr, cb->w, r0);
    for (int k = 0; k < 3; k++) nw[k] = r0[k] + tau * wr[k];
    double *x = m->x + 3 * q, *v = m->v + 3 * q, d[3];
    fx_v3_sub(d, x, s);
    double depth = m->p.node_radius - fx_v3_dot(d, nw);
    m->depth[q] = depth;
    if (depth <= 0) { m->touch[q] = 0; return; }
    if (!m->touch[q]) {
        double rel[3];
        fx_v3_sub(rel, vold, vs);
        m->chi[q] = fx_contact_chi(&cb->m, -fx_v3_dot(rel, nw));
        m->touch[q] = 1;
    }
    if (depth > m->st.depth_max) m->st.depth_max = depth;
    fx_contact_node_update(&cb->m, m->mnode, hs, depth, m->chi[q], nw, vs, v, fc);
    fx_v3_scale(J, fc, -hs);
    add_impulse(cb, r, J);
    fx_v3_axpy(cb->Jc, 1.0, J);
}

/* The relative-gravity field (1e-6 of the membrane's own forces) is
 * evaluated once per world step, at its first sub-step. Every node is
 * integrated in one flat loop; the boundary nodes' values are garbage until
 * the next ride_boundary puts them back on the frame (their force went to the
 * frame already). */
static void substep(fx_membrane *m, int k, double tau, double hs)
{
    int n3 = 3 * m->n;
    ride_boundary(m, tau);
    /* boundary nodes' mass is the frame's: the frame's own field moves them,
     * so only interior nodes use a */
    if (m->accel && k == 0) m->accel(m->accel_data, m->n, m->x, m->v, m->a);
    link_forces(m);
    frame_reaction(m, hs);
    for (int c = 0; c < m->ncon; c++) fx_v3_copy(m->vold + 3 * c, m->v + 3 * m->cidx[c]);
    kick(m->v, m->f, m->a, hs / m->mnode, hs, n3);
    for (int c = 0; c < m->ncon; c++) contact_node(m, m->cidx[c], tau, hs, m->vold + 3 * c);
    drift(m->x, m->v, hs, n3);
}

static void finish_body(cbody *c, double h, double f_out[3])
{
    fx_v3_copy(c->Jp, c->J);
    fx_v3_copy(c->Lp, c->L);
    if (f_out) fx_v3_axpy(f_out, 1.0 / h, c->J);
    fx_v3_set(c->J, 0, 0, 0);
    fx_v3_set(c->L, 0, 0, 0);
}

static int membrane_advance(fx_elem *e, fx_world *w, double h)
{
    fx_membrane *m = (fx_membrane *)e;
    read_vel(&m->fr);
    read_boundary(m);
    for (int c = 0; c < m->ncb; c++) read_vel(&m->cb[c]);
    double hs = h / m->nsub;
    m->st.depth_max = 0;
    for (int k = 0; k < m->nsub; k++) substep(m, k, k * hs, hs);
    ride_boundary(m, h); /* boundary nodes at the end of the step */
    double sum = 0; /* a NaN or inf anywhere shows in the sum */
    for (int q = 0; q < m->n; q++)
        if (!m->fixed[q]) sum += m->v[3 * q] + m->v[3 * q + 1] + m->v[3 * q + 2];
    m->vsum = sum;
    memset(&m->st.f_contact, 0, sizeof m->st.f_contact);
    memset(&m->st.f_frame, 0, sizeof m->st.f_frame);
    finish_body(&m->fr, h, m->st.f_frame);
    for (int c = 0; c < m->ncb; c++) finish_body(&m->cb[c], h, m->st.f_contact);
    m->st.ncontact = 0;
    for (int q = 0; q < m->n; q++) m->st.ncontact += m->touch[q];
    if (isfinite(m->vsum)) return FX_OK;
    int bad = 0;
    while (bad < m->n && isfinite(fx_v3_dot(m->v + 3 * bad, m->v + 3 * bad))) bad++;
    return fx_errf(&w->err, FX_ENUMERIC, "step %ld (t = %.6g s): element %s: node %d is not finite (sub-steps %d too few?)",
                   w->steps, w->t, e->name, bad, m->nsub);
}

/* ---- energy, momentum, drawing ---- */

static double membrane_energy(const fx_elem *e)
{
    const fx_membrane *m = (const fx_membrane *)e;
    double E = 0;
    for (int q = 0; q < m->n; q++)
        if (!m->fixed[q]) E += 0.5 * m->mnode * fx_v3_dot(m->v + 3 * q, m->v + 3 * q);
    for (int q = 0; q < m->nl; q++) {
        double d[3];
        fx_v3_sub(d, m->x + 3 * m->lj[q], m->x + 3 * m->li[q]);
        double s = fx_v3_norm(d) - m->ll0[q];
        if (s > 0) E += 0.5 * m->lk[q] * s * s;
    }
    for (int q = 0; q < m->n; q++)
        if (m->touch[q]) E += fx_contact_energy(&m->cb[(int)m->plane[q]].m, m->depth[q]);
    return E;
}

static void membrane_momentum(const fx_elem *e, double p[3])
{
    const fx_membrane *m = (const fx_membrane *)e;
    fx_v3_set(p, 0, 0, 0);
    for (int q = 0; q < m->n; q++)
        if (!m->fixed[q]) fx_v3_axpy(p, m->mnode, m->v + 3 * q);
    /* impulse taken from the nodes but not yet given to the bodies */
    fx_v3_add(p, p, m->fr.Jp);
    for (int c = 0; c < m->ncb; c++) fx_v3_add(p, p, m->cb[c].Jp);
}

static void membrane_draw(const fx_elem *e, fx_draw *out)
{
    const fx_membrane *m = (const fx_membrane *)e;
    if (m->p.ny == 1) {
        if (out->polyline) out->polyline(out->ctx, m->x, m->n, m->p.tension);
    } else if (out->mesh) {
        out->mesh(out->ctx, m->x, m->p.nx, m->p.ny);
    }
    if (!out->point_data || (m->p.ny > 1 ? !out->mesh : !out->polyline)) return;
    /* displacement from the flat position (world vector) and contact
     * pressure: the elastic normal force k d^1.5 of a touching node over its
     * share of the membrane (dx dy; a string: dx), Pa (N/m for a string) */
    double *d = malloc(4 * (size_t)m->n * sizeof *d), *pr = d + 3 * m->n;
    if (!d) return;
    double area = m->dx * (m->p.ny > 1 ? m->dy : 1.0);
    for (int q = 0; q < m->n; q++) {
        double flat[3];
        fx_body_point_w(m->fr.b, m->p0 + 3 * q, flat);
        fx_v3_sub(d + 3 * q, m->x + 3 * q, flat);
        pr[q] = 0;
        if (m->touch[q] && m->plane[q] >= 0 && m->depth[q] > 0)
            pr[q] = m->cb[(int)m->plane[q]].m.p.k * pow(m->depth[q], 1.5) / area;
    }
    out->point_data(out->ctx, "displacement", "m", d, m->n, 3);
    out->point_data(out->ctx, "contact_pressure", m->p.ny > 1 ? "Pa" : "N/m", pr, m->n, 1);
    free(d);
}

static const fx_elem_ops membrane_ops = {
    .kind = "membrane",
    .pass = 0,
    .apply = membrane_apply,
    .advance = membrane_advance,
    .energy = membrane_energy,
    .momentum = membrane_momentum,
    .draw = membrane_draw,
    .destroy = membrane_destroy,
};

/* ---- accessors ---- */

#define M(e) ((const fx_membrane *)(e))
double fx_membrane_boundary_mass(const fx_elem *e) { return M(e)->mboundary; }
int fx_membrane_nnodes(const fx_elem *e) { return M(e)->n; }
int fx_membrane_substeps(const fx_elem *e) { return M(e)->nsub; }
const double *fx_membrane_x(const fx_elem *e) { return M(e)->x; }
const double *fx_membrane_v(const fx_elem *e) { return M(e)->v; }
double *fx_membrane_x_mut(fx_elem *e) { return ((fx_membrane *)e)->x; }
double *fx_membrane_v_mut(fx_elem *e) { return ((fx_membrane *)e)->v; }
int fx_membrane_is_boundary(const fx_elem *e, int q) { return M(e)->fixed[q]; }
int fx_membrane_centre_node(const fx_elem *e) { return (M(e)->p.ny / 2) * M(e)->p.nx + M(e)->p.nx / 2; }
void fx_membrane_stats_get(const fx_elem *e, fx_membrane_stats *s) { *s = M(e)->st; }

double fx_membrane_mass(const fx_elem *e)
{
    const fx_membrane *m = M(e);
    int ni = m->p.ny == 1 ? m->p.nx - 2 : (m->p.nx - 2) * (m->p.ny - 2);
    return ni * m->mnode + m->mboundary;
}

double fx_membrane_omega1(const fx_elem *e, int continuum)
{
    const fx_membrane_params *p = &M(e)->p;
    if (!continuum) return M(e)->omega1;
    double c = sqrt(p->tension / p->sigma);
    if (p->ny == 1) return M_PI / p->lx * c;
    return 2 * M_PI * 0.5 * c * sqrt(1 / (p->lx * p->lx) + 1 / (p->ly * p->ly));
}

void fx_membrane_contact_impulse(const fx_elem *e, const fx_body *body, double J[3])
{
    const fx_membrane *m = M(e);
    fx_v3_set(J, 0, 0, 0);
    for (int c = 0; c < m->ncb; c++)
        if (m->cb[c].b == body) fx_v3_sub(J, m->cb[c].Jc, m->cb[c].Jp);
}

void fx_membrane_normal_w(const fx_elem *e, double n[3])
{
    const fx_membrane *m = M(e);
    double nb[3], R[9];
    fx_v3_cross(nb, m->p.u_b, m->p.v_b);
    fx_body_rot(m->fr.b, R);
    fx_m3_mul(n, R, nb);
}

void fx_membrane_centre_w(const fx_elem *e, double c[3])
{
    fx_body_point_w(M(e)->fr.b, M(e)->p.origin_g, c);
}

double fx_membrane_deflection(const fx_elem *e, int q)
{
    const fx_membrane *m = M(e);
    double flat[3], n[3], d[3];
    fx_body_point_w(m->fr.b, m->p0 + 3 * q, flat);
    fx_membrane_normal_w(e, n);
    fx_v3_sub(d, m->x + 3 * q, flat);
    return fx_v3_dot(d, n);
}

/* Every flat point lies in the plane through the centre, so the deflection
 * is n . (x - centre): one dot product per node. */
double fx_membrane_max_deflection(const fx_elem *e)
{
    const fx_membrane *m = M(e);
    double n[3], c[3], mx = 0;
    fx_membrane_normal_w(e, n);
    fx_membrane_centre_w(e, c);
    for (int q = 0; q < m->n; q++) {
        if (m->fixed[q]) continue;
        const double *x = m->x + 3 * q;
        double a = fabs(n[0] * (x[0] - c[0]) + n[1] * (x[1] - c[1]) + n[2] * (x[2] - c[2]));
        if (a > mx) mx = a;
    }
    return mx;
}

/* ---- the square frame (shared by the sweeper and the scene builder) ---- */

void fx_membrane_frame_layout(fx_membrane_params *p, int string, double L)
{
    p->lx = p->ly = L;
    if (!string) {
        /* u = z, v = x: the normal u x v is +y */
        fx_v3_set(p->u_b, 0, 0, 1);
        fx_v3_set(p->v_b, 1, 0, 0);
    } else {
        /* the 2-d string is the membrane's section of width L: N L, sigma L, E t L */
        p->ny = 1;
        p->sigma *= L; p->tension *= L; p->et *= L;
        fx_v3_set(p->u_b, 1, 0, 0);
        fx_v3_set(p->v_b, 0, 0, -1);
    }
}

int fx_membrane_frame_bars(int string, double L, double bar, double m_frame, double m_boundary,
                           double m[FX_FRAME_MAX_BARS], double c_g[FX_FRAME_MAX_BARS][3], double dims[FX_FRAME_MAX_BARS][3])
{
    if (!string) {
        double mb = 0.25 * (m_frame + m_boundary);
        for (int i = 0; i < 4; i++) m[i] = mb;
        fx_v3_set(c_g[0], -0.5 * L, 0, 0); fx_v3_set(dims[0], bar, bar, L);
        fx_v3_set(c_g[1], 0.5 * L, 0, 0); fx_v3_set(dims[1], bar, bar, L);
        fx_v3_set(c_g[2], 0, 0, -0.5 * L); fx_v3_set(dims[2], L, bar, bar);
        fx_v3_set(c_g[3], 0, 0, 0.5 * L); fx_v3_set(dims[3], L, bar, bar);
        return 4;
    }
    /* the section cuts the two bars along z: two posts at the string's ends */
    double mb = 0.25 * m_frame + 0.5 * m_boundary;
    m[0] = m[1] = mb;
    fx_v3_set(c_g[0], -0.5 * L, 0, 0); fx_v3_set(dims[0], bar, bar, bar);
    fx_v3_set(c_g[1], 0.5 * L, 0, 0); fx_v3_set(dims[1], bar, bar, bar);
    return 2;
}

int fx_membrane_body_bars(const fx_body *b, double c_g[FX_FRAME_MAX_BARS][3], double dims[FX_FRAME_MAX_BARS][3])
{
    double m[FX_FRAME_MAX_BARS];
    if (b->shape != FX_SHAPE_FRAME && b->shape != FX_SHAPE_FRAME_2D) return 0;
    return fx_membrane_frame_bars(b->shape == FX_SHAPE_FRAME_2D, b->dims[0], b->dims[1], 1, 0, m, c_g, dims);
}

void fx_inertia_add_box(double I[9], double m, const double dims[3], const double d[3])
{
    double a2 = dims[0] * dims[0], b2 = dims[1] * dims[1], c2 = dims[2] * dims[2], d2 = fx_v3_dot(d, d);
    I[0] += m * (b2 + c2) / 12;
    I[4] += m * (a2 + c2) / 12;
    I[8] += m * (a2 + b2) / 12;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) I[3 * r + c] += m * ((r == c ? d2 : 0.0) - d[r] * d[c]);
}
