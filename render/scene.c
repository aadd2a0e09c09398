/* render/scene.c — drawing a world with fixed-function OpenGL: bodies from
 * their shape and dims at the geometric frame's pose, panels as deformed
 * strips (deflection exaggerated, with the undeformed line as a reference),
 * tethers coloured by tension, membranes as shaded meshes, thrust plumes and
 * trajectory trails.
 *
 * Design note: the exaggeration is done here, from the strip's own points,
 * because fx_draw hands the renderer world points only. A strip is a panel
 * clamped at row 0 (fx_draw's contract: "a panel as a deformed strip"), so
 * w(0) = w'(0) = 0 and the root tangent is the undeformed span direction. The
 * one-sided second-order difference (-3 c0 + 4 c1 - c2) / 2ds is exact for the
 * s^2 term that dominates near a clamped root, so the tangent it gives is off
 * by O(ds^2) q / l: 0.1 % of the deflection with 24 rows. */
#include <stdlib.h>
#include <string.h>

#include "render_int.h"

typedef struct dctx {
    fx_renderer *r;
    int aa; /* line widths scale with supersampling so frames look alike at any aa */
} dctx;

void rd_scene_init(fx_renderer *r)
{
    for (int i = 0; i < RD_SPH_LAT; i++)
        for (int j = 0; j <= RD_SPH_LON; j++)
            for (int k = 0; k < 2; k++) {
                double th = M_PI * (i + k) / RD_SPH_LAT, ph = 2 * M_PI * j / RD_SPH_LON;
                float *v = r->sphere[i][j][k];
                v[0] = (float)(sin(th) * cos(ph));
                v[1] = (float)(sin(th) * sin(ph));
                v[2] = (float)cos(th);
            }
}

void rd_tension_rgb(double u, float rgb[3])
{
    /* blue (slack) -> cyan -> yellow -> red (at tension_scale and beyond) */
    static const float stops[4][3] = {{0.25f, 0.45f, 1.0f}, {0.2f, 0.95f, 0.95f}, {1.0f, 0.95f, 0.2f}, {1.0f, 0.2f, 0.1f}};
    if (!(u > 0)) u = 0;
    if (u > 1) u = 1;
    double x = u * 3;
    int i = x >= 3 ? 2 : (int)x;
    double f = x - i;
    for (int k = 0; k < 3; k++) rgb[k] = (float)((1 - f) * stops[i][k] + f * stops[i + 1][k]);
}

void rd_lights(void)
{
    /* a key light a little above and left of the viewer, a fill from the
     * right: both fixed to the camera, so every frame is lit alike and a face
     * turned toward the viewer is never in the dark */
    static const GLfloat key_pos[4] = {-0.35f, 0.45f, 1.0f, 0}, key_col[4] = {0.8f, 0.8f, 0.76f, 1};
    static const GLfloat fill_pos[4] = {0.8f, -0.2f, 0.4f, 0}, fill_col[4] = {0.3f, 0.32f, 0.4f, 1};
    static const GLfloat amb[4] = {0.18f, 0.18f, 0.2f, 1}, spec[4] = {0.4f, 0.4f, 0.4f, 1};
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, key_col);
    glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
    glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_col);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glEnable(GL_NORMALIZE);
    glShadeModel(GL_SMOOTH);
}

void rd_material(const float front[3], const float back[3], float shininess)
{
    GLfloat f[4] = {front[0], front[1], front[2], 1}, b[4] = {back[0], back[1], back[2], 1};
    GLfloat s[4] = {0.35f, 0.35f, 0.35f, 1};
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, f);
    glMaterialfv(GL_BACK, GL_AMBIENT_AND_DIFFUSE, b);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, s);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, shininess);
}

/* ---- rigid bodies ---- */

static void draw_box(void)
{
    static const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    glBegin(GL_QUADS);
    for (int f = 0; f < 6; f++) {
        int a = f / 2, b = (a + 1) % 3, c = (a + 2) % 3;
        float s = n[f][a];
        glNormal3fv(n[f]);
        for (int k = 0; k < 4; k++) {
            /* corners counter-clockwise seen from outside */
            float u = (k == 1 || k == 2) ? 1.f : -1.f, v = (k >= 2) ? 1.f : -1.f, p[3];
            p[a] = s;
            p[b] = u * s;
            p[c] = v;
            glVertex3fv(p);
        }
    }
    glEnd();
}

static void draw_sphere(const fx_renderer *r)
{
    for (int i = 0; i < RD_SPH_LAT; i++) {
        glBegin(GL_TRIANGLE_STRIP);
        for (int j = 0; j <= RD_SPH_LON; j++)
            for (int k = 0; k < 2; k++) {
                glNormal3fv(r->sphere[i][j][k]);
                glVertex3fv(r->sphere[i][j][k]);
            }
        glEnd();
    }
}

/* Unit cylinder: radius 1, z from -1 to 1 (scaled to radius, half length). */
static void draw_cylinder(void)
{
    enum { N = 32 };
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= N; j++) {
        float c = (float)cos(2 * M_PI * j / N), s = (float)sin(2 * M_PI * j / N);
        glNormal3f(c, s, 0);
        glVertex3f(c, s, 1);
        glVertex3f(c, s, -1);
    }
    glEnd();
    for (int e = -1; e <= 1; e += 2) {
        glBegin(GL_TRIANGLE_FAN);
        glNormal3f(0, 0, (float)e);
        glVertex3f(0, 0, (float)e);
        for (int j = 0; j <= N; j++) {
            double a = 2 * M_PI * j / N * e;
            glVertex3f((float)cos(a), (float)sin(a), (float)e);
        }
        glEnd();
    }
}

/* A box thin in one direction only is a plate (here, a panel that broke
 * off); thin in two it is a rod (a frame bar). */
static int is_plate(int shape, const double dims[3])
{
    if (shape != FX_SHAPE_BOX) return 0;
    double d[3] = {dims[0], dims[1], dims[2]};
    for (int i = 0; i < 2; i++) /* sort the three sides */
        for (int j = 0; j < 2 - i; j++)
            if (d[j] > d[j + 1]) { double t = d[j]; d[j] = d[j + 1]; d[j + 1] = t; }
    return d[0] < 0.05 * d[2] && d[1] > 0.1 * d[2];
}

/* Colours by what a shape usually is here: plates in the panel's colours,
 * other boxes a bus in gold foil, spheres, cylinders and rods bare metal. */
static void shape_material(int shape, const double dims[3])
{
    static const float foil[3] = {0.85f, 0.66f, 0.28f}, metal[3] = {0.72f, 0.74f, 0.78f};
    static const float cell[3] = {0.16f, 0.26f, 0.62f};
    double lo = fmin(dims[0], fmin(dims[1], dims[2])), hi = fmax(dims[0], fmax(dims[1], dims[2]));
    if (is_plate(shape, dims)) rd_material(cell, cell, 40);
    else if (shape == FX_SHAPE_BOX && lo > 0.2 * hi) rd_material(foil, foil, 20);
    else rd_material(metal, metal, 60);
}

/* The twelve edges of the unit box, light: a plate seen edge-on stays visible. */
static void draw_box_edges(int aa)
{
    glDisable(GL_LIGHTING);
    glLineWidth(1.0f * aa);
    glColor3f(0.75f, 0.8f, 0.95f);
    glBegin(GL_LINES);
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < 4; k++) {
            float p[3], q[3];
            int b = (a + 1) % 3, c = (a + 2) % 3;
            p[a] = -1; q[a] = 1;
            p[b] = q[b] = (k & 1) ? 1.f : -1.f;
            p[c] = q[c] = (k & 2) ? 1.f : -1.f;
            glVertex3fv(p);
            glVertex3fv(q);
        }
    glEnd();
    glEnable(GL_LIGHTING);
}

/* A shape (FX_SHAPE_*, dims as in fx_body_def) at pose (R row-major, c). */
static void draw_shape(const fx_renderer *r, int shape, const double dims[3], const double R[9], const double c[3], int aa)
{
    GLdouble M[16] = {R[0], R[3], R[6], 0, R[1], R[4], R[7], 0, R[2], R[5], R[8], 0, c[0], c[1], c[2], 1};
    glPushMatrix();
    glMultMatrixd(M);
    shape_material(shape, dims);
    switch (shape) {
    case FX_SHAPE_BOX:
        glScaled(0.5 * dims[0], 0.5 * dims[1], 0.5 * dims[2]);
        draw_box();
        if (is_plate(shape, dims)) draw_box_edges(aa);
        break;
    case FX_SHAPE_SPHERE: glScaled(dims[0], dims[0], dims[0]); draw_sphere(r); break;
    case FX_SHAPE_CYLINDER: glScaled(dims[0], dims[0], 0.5 * dims[1]); draw_cylinder(); break;
    case FX_SHAPE_CAPSULE: /* the cylinder part and a sphere of the same radius at each end */
        for (int e = -1; e <= 1; e += 2) {
            glPushMatrix();
            glTranslated(0, 0, 0.5 * e * dims[1]);
            glScaled(dims[0], dims[0], dims[0]);
            draw_sphere(r);
            glPopMatrix();
        }
        glScaled(dims[0], dims[0], 0.5 * dims[1]);
        draw_cylinder();
        break;
    default: glScaled(0.3, 0.3, 0.3); draw_sphere(r); break; /* a point mass: a small ball */
    }
    glPopMatrix();
}

static void draw_body(const fx_renderer *r, const fx_body *b, int aa)
{
    static const double org[3] = {0, 0, 0};
    double c[3], R[9], bc[FX_FRAME_MAX_BARS][3], bd[FX_FRAME_MAX_BARS][3];
    fx_body_point_w(b, org, c); /* shapes are centred on the geometric origin, not the CoM */
    fx_body_rot(b, R);
    int nb = fx_membrane_body_bars(b, bc, bd);
    for (int k = 0; k < nb; k++) { /* a frame: its bars as boxes, as when they are geoms (draw_geom) */
        double p[3];
        fx_body_point_w(b, bc[k], p);
        draw_shape(r, FX_SHAPE_BOX, bd[k], R, p, aa);
    }
    if (!nb) draw_shape(r, b->shape, b->dims, R, c, aa);
}

/* An ODE geom as its shape; planes, rays, meshes and height fields are not drawn. */
static void draw_geom(const fx_renderer *r, dGeomID g, int aa)
{
    double dims[3] = {0, 0, 0}, R[9], c[3];
    int shape;
    switch (dGeomGetClass(g)) {
    case dBoxClass: { dVector3 l; dGeomBoxGetLengths(g, l); dims[0] = l[0]; dims[1] = l[1]; dims[2] = l[2]; shape = FX_SHAPE_BOX; break; }
    case dSphereClass: dims[0] = dGeomSphereGetRadius(g); shape = FX_SHAPE_SPHERE; break;
    case dCylinderClass: case dCapsuleClass: {
        dReal rad, len;
        if (dGeomGetClass(g) == dCylinderClass) dGeomCylinderGetParams(g, &rad, &len);
        else dGeomCapsuleGetParams(g, &rad, &len);
        dims[0] = rad; dims[1] = len; shape = dGeomGetClass(g) == dCylinderClass ? FX_SHAPE_CYLINDER : FX_SHAPE_CAPSULE; break;
    }
    default: return;
    }
    const dReal *p = dGeomGetPosition(g), *Q = dGeomGetRotation(g); /* dMatrix3: rows of 4 */
    for (int i = 0; i < 3; i++) { c[i] = p[i]; for (int j = 0; j < 3; j++) R[3 * i + j] = Q[4 * i + j]; }
    draw_shape(r, shape, dims, R, c, aa);
}

/* Bodies with collision geoms are drawn as their geoms (a body may carry
 * several: the sweeper's frame bars and modules, a colliding frame's bars);
 * the others from their shape and dims (a frame's bars from its side and
 * bar section). */
static void draw_bodies(const fx_renderer *r, const fx_world *w, int aa)
{
    int ng = w->space ? dSpaceGetNumGeoms(w->space) : 0;
    for (int i = 0; i < w->nbodies; i++) {
        int has_geom = 0;
        for (int k = 0; k < ng && !has_geom; k++) has_geom = dGeomGetBody(dSpaceGetGeom(w->space, k)) == w->bodies[i]->id;
        if (!has_geom) draw_body(r, w->bodies[i], aa);
    }
    for (int k = 0; k < ng; k++) {
        dGeomID g = dSpaceGetGeom(w->space, k);
        if (!dGeomIsSpace(g)) draw_geom(r, g, aa);
    }
}

/* ---- panels ---- */

/* Static tip-load shape, tip-normalized: the test hook's extra bending. */
static double tip_load_shape(double s) { return 0.5 * s * s * (3 - s); }

/* Root tangent (unit) of a clamped strip's centre line; see the design note. */
static void root_tangent(const double *c, int n, double t[3])
{
    if (n >= 3) {
        for (int k = 0; k < 3; k++) t[k] = -3 * c[k] + 4 * c[3 + k] - c[6 + k];
    } else {
        fx_v3_sub(t, c + 3, c);
    }
    double l = fx_v3_norm(t);
    if (l > 0) fx_v3_scale(t, t, 1.0 / l);
}

/* Exaggerated rows A, B (n points each) and centre line C from the strip. */
static void exaggerate(const fx_render_opts *o, const double *a, const double *b, int n, double *A, double *B, double *C)
{
    double t[3], wv[3], nv[3];
    for (int i = 0; i < 3 * n; i++) C[i] = 0.5 * (a[i] + b[i]);
    root_tangent(C, n, t);
    fx_v3_sub(wv, a, b);
    fx_v3_cross(nv, t, wv);
    double nn = fx_v3_norm(nv), len = 0, d0[3];
    if (nn > 0) fx_v3_scale(nv, nv, 1.0 / nn);
    fx_v3_sub(d0, C + 3 * (n - 1), C);
    len = fx_v3_dot(d0, t);
    for (int k = 0; k < n; k++) {
        double r[3], along, d[3];
        fx_v3_sub(r, C + 3 * k, C);
        along = fx_v3_dot(r, t);
        fx_v3_copy(d, r);
        fx_v3_axpy(d, -along, t); /* the deflection: what is not along the root tangent */
        fx_v3_scale(d, d, o->deflection_scale - 1);
        if (o->test_tip_extra != 0 && len > 0) fx_v3_axpy(d, o->test_tip_extra * tip_load_shape(along / len), nv);
        for (int j = 0; j < 3; j++) {
            A[3 * k + j] = a[3 * k + j] + d[j];
            B[3 * k + j] = b[3 * k + j] + d[j];
            C[3 * k + j] += d[j];
        }
    }
}

static void strip_normal(const double *A, const double *B, const double *C, int n, int k, double nv[3])
{
    double tv[3], wv[3];
    int k0 = k > 0 ? k - 1 : 0, k1 = k < n - 1 ? k + 1 : n - 1;
    fx_v3_sub(tv, C + 3 * k1, C + 3 * k0);
    fx_v3_sub(wv, A + 3 * k, B + 3 * k);
    fx_v3_cross(nv, tv, wv); /* front face: the winding of A0, B0, A1 */
}

static void strip_faces(const double *A, const double *B, const double *C, int n)
{
    static const float cell[3] = {0.16f, 0.26f, 0.62f}, back[3] = {0.42f, 0.44f, 0.5f};
    rd_material(cell, back, 40);
    glEnable(GL_LIGHTING);
    glBegin(GL_TRIANGLE_STRIP);
    for (int k = 0; k < n; k++) {
        double nv[3];
        strip_normal(A, B, C, n, k, nv);
        glNormal3dv(nv);
        glVertex3dv(A + 3 * k);
        glVertex3dv(B + 3 * k);
    }
    glEnd();
}

/* Outline of the deformed panel, and the undeformed centre line dashed. */
static void strip_lines(const dctx *d, const double *A, const double *B, const double *C, const double *c0, int n)
{
    glDisable(GL_LIGHTING);
    glLineWidth(1.0f * d->aa);
    glColor3f(0.75f, 0.8f, 0.95f);
    glBegin(GL_LINE_LOOP);
    for (int k = 0; k < n; k++) glVertex3dv(A + 3 * k);
    for (int k = n - 1; k >= 0; k--) glVertex3dv(B + 3 * k);
    glEnd();
    glColor3f(0.45f, 0.55f, 0.8f); /* cell rows across the width: the curvature reads from their spacing */
    glBegin(GL_LINES);
    for (int j = 1; j < 6; j++) {
        int k = j * (n - 1) / 6;
        glVertex3dv(A + 3 * k);
        glVertex3dv(B + 3 * k);
    }
    glEnd();
    double t[3], e[3], r[3];
    root_tangent(c0, n, t);
    fx_v3_sub(r, c0 + 3 * (n - 1), c0);
    fx_v3_copy(e, c0);
    fx_v3_axpy(e, fx_v3_dot(r, t), t);
    glEnable(GL_LINE_STIPPLE);
    glLineStipple(3 * d->aa, 0x5555);
    glColor3f(0.9f, 0.9f, 0.9f);
    glBegin(GL_LINES);
    glVertex3dv(C);
    glVertex3dv(e);
    glEnd();
    glDisable(GL_LINE_STIPPLE);
    (void)B;
}

static void cb_strip(void *ctx, const double *a, const double *b, int n)
{
    const dctx *d = ctx;
    if (n < 2) return;
    d->r->nstrips++;
    double *buf = malloc(sizeof(double) * 12 * n);
    if (!buf) return; /* drawing is best effort: a missing panel is visible */
    double *A = buf, *B = buf + 3 * n, *C = buf + 6 * n, *c0 = buf + 9 * n;
    for (int i = 0; i < 3 * n; i++) c0[i] = 0.5 * (a[i] + b[i]);
    exaggerate(&d->r->o, a, b, n, A, B, C);
    strip_faces(A, B, C, n);
    strip_lines(d, A, B, C, c0, n);
    free(buf);
}

/* ---- tethers and membranes ---- */

static void cb_polyline(void *ctx, const double *p, int n, double value)
{
    const dctx *d = ctx;
    float rgb[3] = {0.7f, 0.7f, 0.7f};
    int slack = isfinite(value) && value <= 0;
    if (isfinite(value)) {
        rd_tension_rgb(value / d->r->o.tension_scale, rgb);
        if (!(value <= d->r->max_tension)) d->r->max_tension = value;
    }
    glDisable(GL_LIGHTING);
    glLineWidth(2.0f * d->aa);
    if (slack) { /* a slack tether is dashed, so it reads without the colour */
        glEnable(GL_LINE_STIPPLE);
        glLineStipple(4 * d->aa, 0x0F0F);
    }
    glColor3fv(rgb);
    glBegin(GL_LINE_STRIP);
    for (int i = 0; i < n; i++) glVertex3dv(p + 3 * i);
    glEnd();
    glDisable(GL_LINE_STIPPLE);
}

static void mesh_normal(const double *p, int nx, int ny, int i, int j, double nv[3])
{
    int i0 = i > 0 ? i - 1 : i, i1 = i < ny - 1 ? i + 1 : i;
    int j0 = j > 0 ? j - 1 : j, j1 = j < nx - 1 ? j + 1 : j;
    double u[3], v[3];
    fx_v3_sub(u, p + 3 * (i * nx + j1), p + 3 * (i * nx + j0));
    fx_v3_sub(v, p + 3 * (i1 * nx + j), p + 3 * (i0 * nx + j));
    fx_v3_cross(nv, u, v);
}

/* Every few grid lines of a mesh, so its deformation reads in perspective. */
static void mesh_lines(const dctx *d, const double *p, int nx, int ny)
{
    int sx = nx > 10 ? (nx - 1) / 10 : 1, sy = ny > 10 ? (ny - 1) / 10 : 1;
    glDisable(GL_LIGHTING);
    glLineWidth(1.0f * d->aa);
    glColor3f(0.35f, 0.4f, 0.35f);
    for (int i = 0; i < ny; i += sy) {
        glBegin(GL_LINE_STRIP);
        for (int j = 0; j < nx; j++) glVertex3dv(p + 3 * (i * nx + j));
        glEnd();
    }
    for (int j = 0; j < nx; j += sx) {
        glBegin(GL_LINE_STRIP);
        for (int i = 0; i < ny; i++) glVertex3dv(p + 3 * (i * nx + j));
        glEnd();
    }
}

static void cb_mesh(void *ctx, const double *p, int nx, int ny)
{
    static const float front[3] = {0.78f, 0.8f, 0.72f}, back[3] = {0.62f, 0.66f, 0.58f};
    if (nx < 2 || ny < 2) return;
    rd_material(front, back, 30);
    glEnable(GL_LIGHTING);
    glEnable(GL_POLYGON_OFFSET_FILL); /* the grid lines win the depth test */
    glPolygonOffset(1, 1);
    for (int i = 0; i + 1 < ny; i++) {
        glBegin(GL_TRIANGLE_STRIP);
        for (int j = 0; j < nx; j++)
            for (int k = 1; k >= 0; k--) {
                double nv[3];
                mesh_normal(p, nx, ny, i + k, j, nv);
                glNormal3dv(nv);
                glVertex3dv(p + 3 * ((i + k) * nx + j));
            }
        glEnd();
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    mesh_lines(ctx, p, nx, ny);
}

/* ---- thrust and trails ---- */

static void draw_plume(const fx_renderer *r, const fx_thruster *th)
{
    enum { N = 24 };
    double f = fx_v3_norm(th->f_w), P[3], u[3], e1[3], e2[3], tip[3];
    if (!(f > 0)) return;
    /* auto: scenarios differ 20x in thrust (tow 20 N, sweeper modules 400 N);
     * the largest thrust seen gets a plume of 4 radii of its body */
    double k = r->o.thrust_scale > 0 ? r->o.thrust_scale : 4 * rd_body_extent(th->body) / fmax(r->thrust_ref, f);
    fx_body_point_w(th->body, th->point_g, P);
    fx_v3_scale(u, th->f_w, -1.0 / f); /* the exhaust leaves against the force */
    double len = f * k, rad = 0.18 * len;
    fx_v3_set(e1, fabs(u[0]) < 0.9 ? 1 : 0, fabs(u[0]) < 0.9 ? 0 : 1, 0);
    fx_v3_cross(e2, u, e1); fx_v3_scale(e2, e2, 1.0 / fx_v3_norm(e2));
    fx_v3_cross(e1, e2, u);
    fx_v3_copy(tip, P); fx_v3_axpy(tip, len, u);
    glBegin(GL_TRIANGLE_FAN);
    glColor4f(1.0f, 0.35f, 0.05f, 0.0f);
    glVertex3dv(tip);
    for (int j = 0; j <= N; j++) {
        double a = 2 * M_PI * j / N, q[3];
        fx_v3_copy(q, P);
        fx_v3_axpy(q, rad * cos(a), e1);
        fx_v3_axpy(q, rad * sin(a), e2);
        glColor4f(1.0f, 0.85f, 0.35f, 0.85f);
        glVertex3dv(q);
    }
    glEnd();
}

void rd_trails_track(fx_renderer *r, const fx_world *w)
{
    static const double org[3] = {0, 0, 0};
    if (!(r->o.trail_s > 0)) return;
    if (w->nbodies > r->ntrails) {
        rd_trail *t = realloc(r->trails, sizeof *t * w->nbodies);
        if (!t) return;
        memset(t + r->ntrails, 0, sizeof *t * (w->nbodies - r->ntrails));
        r->trails = t;
        r->ntrails = w->nbodies;
    }
    double dt_min = r->o.trail_s / (RD_TRAIL_CAP - 1); /* evenly spread samples, at any frame rate */
    for (int i = 0; i < w->nbodies; i++) {
        rd_trail *t = &r->trails[i];
        int last = (t->head + RD_TRAIL_CAP - 1) % RD_TRAIL_CAP;
        if (t->n > 0 && w->t - t->t[last] < dt_min) continue;
        t->t[t->head] = w->t;
        fx_body_point_w(w->bodies[i], org, t->p[t->head]);
        t->head = (t->head + 1) % RD_TRAIL_CAP;
        if (t->n < RD_TRAIL_CAP) t->n++;
    }
}

static void draw_trails(const fx_renderer *r, const fx_world *w, int aa)
{
    glLineWidth(1.5f * aa);
    for (int i = 0; i < r->ntrails && i < w->nbodies; i++) {
        const rd_trail *t = &r->trails[i];
        glBegin(GL_LINE_STRIP);
        for (int k = 0; k < t->n; k++) {
            int s = (t->head + RD_TRAIL_CAP - t->n + k) % RD_TRAIL_CAP;
            double age = (w->t - t->t[s]) / r->o.trail_s;
            if (age > 1) continue;
            glColor4f(0.55f, 0.85f, 1.0f, (float)(0.7 * (1 - age)));
            glVertex3dv(t->p[s]);
        }
        glEnd();
    }
}

static void load_view(const rd_view *v)
{
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(v->P);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(v->V);
}

/* Draws the world with the current viewport and camera c. */
void rd_draw_world(fx_renderer *r, const fx_world *w, const rd_camera *c, int aa_lines)
{
    rd_view v;
    GLint vp[4];
    glGetIntegerv(GL_VIEWPORT, vp);
    rd_view_make(&v, c, vp[0], vp[1], vp[2], vp[3]);
    rd_lights();
    load_view(&v);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    draw_bodies(r, w, aa_lines);
    dctx d = {.r = r, .aa = aa_lines};
    fx_draw out = {.ctx = &d, .polyline = cb_polyline, .strip = cb_strip, .mesh = cb_mesh};
    fx_world_draw(w, &out);
    /* translucent last, without writing depth, so they never hide geometry */
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    if (r->o.trail_s > 0) draw_trails(r, w, aa_lines);
    for (int i = 0; i < w->nthrusters; i++) draw_plume(r, w->thrusters[i]);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

/* World axes seen from the camera's orientation, in a small square viewport
 * (supersampled pixels, GL origin bottom-left). */
void rd_draw_axes(const fx_renderer *r, const rd_camera *c, int px, int py, int size)
{
    static const float col[3][3] = {{1, 0.35f, 0.3f}, {0.4f, 1, 0.4f}, {0.45f, 0.6f, 1}};
    rd_view v;
    rd_view_make(&v, c, 0, 0, 1, 1);
    glViewport(px, py, size, size);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glLineWidth(2.0f * r->o.aa);
    glBegin(GL_LINES);
    for (int k = 0; k < 3; k++) { /* column k of the view rotation: where world axis k points on screen */
        glColor3fv(col[k]);
        glVertex2f(0, 0);
        glVertex2f((float)(0.8 * v.V[4 * k]), (float)(0.8 * v.V[4 * k + 1]));
    }
    glEnd();
    glEnable(GL_DEPTH_TEST);
}
