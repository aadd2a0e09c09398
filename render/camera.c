/* render/camera.c — scene bounds, the three camera modes, the inset close-up,
 * and the view/projection matrices (built here in double precision rather
 * than with GLU so the CPU overlay projects points exactly as GL does). */
#include <string.h>

#include "render_int.h"

void rd_bounds_reset(rd_bounds *b)
{
    for (int k = 0; k < 3; k++) { b->lo[k] = INFINITY; b->hi[k] = -INFINITY; }
    b->n = 0;
}

void rd_bounds_add(rd_bounds *b, const double p[3], double r)
{
    if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) return;
    for (int k = 0; k < 3; k++) {
        if (p[k] - r < b->lo[k]) b->lo[k] = p[k] - r;
        if (p[k] + r > b->hi[k]) b->hi[k] = p[k] + r;
    }
    b->n++;
}

double rd_body_extent(const fx_body *b)
{
    double c[FX_FRAME_MAX_BARS][3], d[FX_FRAME_MAX_BARS][3], far = 0;
    int nb = fx_membrane_body_bars(b, c, d);
    for (int k = 0; k < nb; k++) { /* the bars are along the body axes: their farthest corner */
        double q[3] = {fabs(c[k][0]) + 0.5 * d[k][0], fabs(c[k][1]) + 0.5 * d[k][1], fabs(c[k][2]) + 0.5 * d[k][2]};
        far = fmax(far, fx_v3_norm(q));
    }
    if (nb) return far;
    switch (b->shape) {
    case FX_SHAPE_BOX: return 0.5 * sqrt(b->dims[0] * b->dims[0] + b->dims[1] * b->dims[1] + b->dims[2] * b->dims[2]);
    case FX_SHAPE_SPHERE: return b->dims[0];
    case FX_SHAPE_CYLINDER: return sqrt(b->dims[0] * b->dims[0] + 0.25 * b->dims[1] * b->dims[1]);
    case FX_SHAPE_CAPSULE: return b->dims[0] + 0.5 * b->dims[1];
    default: return 0.5;
    }
}

static void bounds_pts(void *ctx, const double *p, int n)
{
    for (int i = 0; i < n; i++) rd_bounds_add(ctx, p + 3 * i, 0);
}
static void bounds_polyline(void *ctx, const double *p, int n, double v) { (void)v; bounds_pts(ctx, p, n); }
static void bounds_strip(void *ctx, const double *a, const double *b, int n) { bounds_pts(ctx, a, n); bounds_pts(ctx, b, n); }
static void bounds_mesh(void *ctx, const double *p, int nx, int ny) { bounds_pts(ctx, p, nx * ny); }

void rd_world_bounds(const fx_world *w, rd_bounds *b)
{
    static const double o[3] = {0, 0, 0};
    rd_bounds_reset(b);
    for (int i = 0; i < w->nbodies; i++) {
        double c[3], bc[FX_FRAME_MAX_BARS][3], bd[FX_FRAME_MAX_BARS][3];
        int nb = fx_membrane_body_bars(w->bodies[i], bc, bd);
        for (int k = 0; k < nb; k++) /* a frame is flat: its bars' corners, not a sphere */
            for (int j = 0; j < 8; j++) {
                double q[3];
                for (int a = 0; a < 3; a++) q[a] = bc[k][a] + (j >> a & 1 ? 0.5 : -0.5) * bd[k][a];
                fx_body_point_w(w->bodies[i], q, c);
                rd_bounds_add(b, c, 0);
            }
        if (nb) continue;
        fx_body_point_w(w->bodies[i], o, c);
        rd_bounds_add(b, c, rd_body_extent(w->bodies[i]));
    }
    int ng = w->space ? dSpaceGetNumGeoms(w->space) : 0;
    for (int k = 0; k < ng; k++) { /* planes have infinite boxes: rd_bounds_add skips them */
        dReal a[6];
        dGeomGetAABB(dSpaceGetGeom(w->space, k), a);
        double lo[3] = {a[0], a[2], a[4]}, hi[3] = {a[1], a[3], a[5]};
        rd_bounds_add(b, lo, 0);
        rd_bounds_add(b, hi, 0);
    }
    fx_draw d = {.ctx = b, .polyline = bounds_polyline, .strip = bounds_strip, .mesh = bounds_mesh};
    fx_world_draw(w, &d);
    if (b->n == 0) { /* an empty world: look at the origin */
        rd_bounds_add(b, o, 1.0);
    }
}

static void unit_dir(double d[3], const double eye[3], const double target[3])
{
    fx_v3_sub(d, eye, target);
    double n = fx_v3_norm(d);
    if (!(n > 0)) fx_v3_set(d, 0.08, -0.92, 0.38); /* eye on target: the default view direction */
    else fx_v3_scale(d, d, 1.0 / n);
}

/* Eye on the view direction at the distance where a sphere (c, rad) fills the
 * narrower field of view; near and far planes hug the sphere. */
static void frame_sphere(rd_camera *c, const double dir[3], const double ctr[3], double rad, double aspect)
{
    double half = 0.5 * c->fov_deg * M_PI / 180;
    if (aspect < 1) half = atan(tan(half) * aspect);
    double dist = rad / sin(half);
    fx_v3_copy(c->target, ctr);
    fx_v3_copy(c->eye, ctr);
    fx_v3_axpy(c->eye, dist, dir);
    c->znear = fmax(dist - 4 * rad, 0.01 * dist);
    c->zfar = dist + 4 * rad;
}

static void near_far(rd_camera *c, const fx_world *w)
{
    rd_bounds b;
    rd_world_bounds(w, &b);
    double ctr[3], d[3], rad;
    for (int k = 0; k < 3; k++) ctr[k] = 0.5 * (b.lo[k] + b.hi[k]);
    fx_v3_sub(d, b.hi, b.lo);
    rad = 0.5 * fx_v3_norm(d) + 1.0;
    fx_v3_sub(d, ctr, c->eye);
    double dist = fx_v3_norm(d);
    c->zfar = dist + 2 * rad + 100;
    c->znear = fmax(dist - 2 * rad, 0.001 * c->zfar);
    if (c->znear < 0.05) c->znear = 0.05;
}

/* Eye on the view direction dir (unit, target -> eye) from the box centre,
 * at the nearest distance where all eight corners are inside the band of
 * rows [band[0], band[1]) (fractions of the height): corner q (relative to
 * the centre) with screen offsets qs, qu and depth qz toward the eye needs
 * (dist - qz) tan(half angle) >= |q_screen|. The band's centre is reached by
 * shifting the image (an off-centre frustum), not by turning the camera. */
static void frame_box(rd_camera *c, const double dir[3], const rd_bounds *b, double aspect, const double band[2])
{
    double f[3], s[3], u[3], ctr[3];
    double tv0 = tan(0.5 * c->fov_deg * M_PI / 180), th = tv0 * aspect, dist = 0;
    double tv = tv0 * (band[1] - band[0]);
    c->shift_y = 1 - (band[0] + band[1]);
    fx_v3_scale(f, dir, -1);
    fx_v3_cross(s, f, c->up);
    if (!(fx_v3_norm(s) > 1e-9)) fx_v3_set(s, 1, 0, 0);
    fx_v3_scale(s, s, 1.0 / fx_v3_norm(s));
    fx_v3_cross(u, s, f);
    for (int k = 0; k < 3; k++) ctr[k] = 0.5 * (b->lo[k] + b->hi[k]);
    for (int i = 0; i < 8; i++) {
        double q[3] = {(i & 1 ? b->hi[0] : b->lo[0]) - ctr[0], (i & 2 ? b->hi[1] : b->lo[1]) - ctr[1],
                       (i & 4 ? b->hi[2] : b->lo[2]) - ctr[2]};
        double qz = fx_v3_dot(q, dir);
        dist = fmax(dist, fabs(fx_v3_dot(q, s)) / th + qz);
        dist = fmax(dist, fabs(fx_v3_dot(q, u)) / tv + qz);
    }
    double d[3];
    fx_v3_sub(d, b->hi, b->lo);
    double rad = 0.5 * fx_v3_norm(d) + 0.5;
    dist = 1.08 * dist + 1.0; /* a margin, and never inside a point-like scene */
    fx_v3_copy(c->target, ctr);
    fx_v3_copy(c->eye, ctr);
    fx_v3_axpy(c->eye, dist, dir);
    c->znear = fmax(dist - 2 * rad, 0.01 * dist);
    c->zfar = dist + 2 * rad;
}

int rd_main_camera(fx_renderer *r, const fx_world *w, const double band[2], rd_camera *c, fx_err *err)
{
    const fx_render_opts *o = &r->o;
    static const double org[3] = {0, 0, 0};
    memset(c, 0, sizeof *c);
    c->fov_deg = o->fov_deg;
    fx_v3_set(c->up, 0, 0, 1);
    if (o->camera == FX_CAM_AUTO) {
        double dir[3];
        rd_bounds b;
        unit_dir(dir, o->eye, o->target);
        if (r->auto_init) b = r->auto_box; /* smoothed by fx_renderer_track */
        else rd_world_bounds(w, &b);
        frame_box(c, dir, &b, (double)o->width / o->height, band);
        return FX_OK;
    }
    if (o->camera == FX_CAM_FIXED) {
        fx_v3_copy(c->eye, o->eye);
        fx_v3_copy(c->target, o->target);
    } else {
        const fx_body *b = fx_world_find_body(w, r->follow);
        if (!b) return fx_errf(err, FX_EINPUT, "render.follow = %s: no body of that name", r->follow);
        fx_body_point_w(b, org, c->target);
        fx_v3_add(c->eye, c->target, o->eye);
    }
    near_far(c, w);
    return FX_OK;
}

/* Strip points within reach of the body: how far its attached appendages extend. */
typedef struct reach_ctx { double c[3], r, cap; } reach_ctx;
static void reach_pts(reach_ctx *q, const double *p, int n)
{
    for (int i = 0; i < n; i++) {
        double d[3];
        fx_v3_sub(d, p + 3 * i, q->c);
        double l = fx_v3_norm(d);
        if (l < q->cap && l > q->r) q->r = l;
    }
}
static void reach_strip(void *ctx, const double *a, const double *b, int n) { reach_pts(ctx, a, n); reach_pts(ctx, b, n); }
static void reach_mesh(void *ctx, const double *p, int nx, int ny) { reach_pts(ctx, p, nx * ny); }

double rd_inset_reach(const fx_world *w, const fx_body *b, double c[3])
{
    static const double org[3] = {0, 0, 0};
    reach_ctx q = {.r = rd_body_extent(b), .cap = 20.0}; /* m: appendages, not the far end of a tether */
    fx_body_point_w(b, org, q.c);
    fx_draw d = {.ctx = &q, .strip = reach_strip, .mesh = reach_mesh};
    fx_world_draw(w, &d);
    fx_v3_copy(c, q.c);
    return q.r;
}

/* Width direction of the first strip (a panel), from its root row. */
static void first_width(void *ctx, const double *a, const double *b, int n)
{
    double *wv = ctx;
    if (n < 1 || wv[3] != 0) return;
    fx_v3_sub(wv, a, b);
    double l = fx_v3_norm(wv);
    if (l > 0) { fx_v3_scale(wv, wv, 1.0 / l); wv[3] = 1; }
}

/* The close-up looks along the panels' width, tilted 39 deg toward the main
 * view: bending is in the plane normal to the width (span and deflection), so
 * the panels show as curves beside their straight references at any spin
 * angle. The sign of the width keeps the eye on the side it was (prev, when
 * set) or on the main camera's side. Without panels: prev, or the main view. */
void rd_inset_dir(const fx_renderer *r, const fx_world *w, const double prev[3], double dir[3])
{
    double wv[4] = {0, 0, 0, 0}, m[3], p[3];
    fx_draw d = {.ctx = wv, .strip = first_width};
    fx_world_draw(w, &d);
    unit_dir(m, r->cam.eye, r->cam.target);
    if (r->o.camera == FX_CAM_AUTO || !r->cam.fov_deg) unit_dir(m, r->o.eye, r->o.target);
    if (wv[3] == 0) {
        fx_v3_copy(dir, fx_v3_norm(prev) > 0 ? prev : m);
        return;
    }
    double ref = fx_v3_norm(prev) > 0 ? fx_v3_dot(wv, prev) : fx_v3_dot(wv, m);
    if (ref < 0) fx_v3_scale(wv, wv, -1);
    fx_v3_copy(p, m);
    fx_v3_axpy(p, -fx_v3_dot(m, wv), wv); /* the main view's part across the width */
    double pn = fx_v3_norm(p);
    fx_v3_copy(dir, wv);
    if (pn > 1e-6) fx_v3_axpy(dir, 0.8 / pn, p); /* tan 39 deg: the faces show, the curves still read */
    fx_v3_scale(dir, dir, 1.0 / fx_v3_norm(dir));
}

int rd_inset_camera(const fx_renderer *r, const fx_world *w, rd_camera *c)
{
    const fx_body *b = fx_world_find_body(w, r->follow);
    if (!b) return 0;
    /* the largest reach seen so far: the close-up keeps its scale after a panel breaks off */
    double ctr[3], dir[3];
    double reach = fmax(rd_inset_reach(w, b, ctr), r->inset_reach);
    rd_inset_dir(r, w, r->inset_dir, dir);
    memset(c, 0, sizeof *c);
    c->fov_deg = r->o.fov_deg;
    fx_v3_set(c->up, 0, 0, 1);
    frame_sphere(c, dir, ctr, reach * 1.08, 1.0);
    return 1;
}

/* gluLookAt and gluPerspective, column-major. */
void rd_view_make(rd_view *v, const rd_camera *c, int x, int y, int w, int h)
{
    double f[3], s[3], u[3], up[3];
    fx_v3_sub(f, c->target, c->eye);
    fx_v3_scale(f, f, 1.0 / fx_v3_norm(f));
    fx_v3_copy(up, c->up);
    if (fabs(fx_v3_dot(f, up)) > 0.999) fx_v3_set(up, 0, 1, 0);
    fx_v3_cross(s, f, up);
    fx_v3_scale(s, s, 1.0 / fx_v3_norm(s));
    fx_v3_cross(u, s, f);
    double *V = v->V;
    memset(V, 0, sizeof v->V);
    for (int k = 0; k < 3; k++) { V[4 * k] = s[k]; V[4 * k + 1] = u[k]; V[4 * k + 2] = -f[k]; }
    V[12] = -fx_v3_dot(s, c->eye);
    V[13] = -fx_v3_dot(u, c->eye);
    V[14] = fx_v3_dot(f, c->eye);
    V[15] = 1;
    double t = 1.0 / tan(0.5 * c->fov_deg * M_PI / 180), a = (double)w / h, n = c->znear, fa = c->zfar;
    double *P = v->P;
    memset(P, 0, sizeof v->P);
    P[0] = t / a;
    P[5] = t;
    P[10] = (fa + n) / (n - fa);
    P[11] = -1;
    P[14] = 2 * fa * n / (n - fa);
    P[9] = -c->shift_y; /* y_ndc of the target: the off-centre frustum of frame_box */
    v->vx = x; v->vy = y; v->vw = w; v->vh = h;
}

int rd_project(const rd_view *v, const double p[3], double *px, double *py)
{
    double e[4], q[4];
    for (int i = 0; i < 4; i++) e[i] = v->V[i] * p[0] + v->V[4 + i] * p[1] + v->V[8 + i] * p[2] + v->V[12 + i];
    for (int i = 0; i < 4; i++) q[i] = v->P[i] * e[0] + v->P[4 + i] * e[1] + v->P[8 + i] * e[2] + v->P[12 + i] * e[3];
    if (!(q[3] > 1e-9)) return 0;
    *px = v->vx + (0.5 * q[0] / q[3] + 0.5) * v->vw;
    *py = v->vy + (0.5 - 0.5 * q[1] / q[3]) * v->vh;
    return 1;
}
