/* tests/image/test_render_pose.c — the renderer puts a body where the world
 * says: its shape centred on the geometric origin (not on the centre of mass,
 * ODE's body origin) and turned by its rotation. Oracle: the pinhole camera
 * of render/camera.c (gluLookAt/gluPerspective): a point at the target lands
 * on the image centre, and looking straight down -z with "up" = +y, a point
 * (x, y) on the target plane lands at (W/2 + x k, H/2 - y k) pixels with
 * k = (H/2) / (d tan(fov/2)). */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "render.h"

enum { W = 320, H = 240 };

/* Is pixel (x, y) (top-left origin) something other than the flat background? */
static int drawn(const unsigned char *img, int x, int y)
{
    const unsigned char *p = img + 4 * (y * W + x);
    return abs(p[0] - 9) + abs(p[1] - 11) + abs(p[2] - 23) > 30; /* 0.035, 0.045, 0.09 of 255 */
}

static int render(fx_world *w, const double eye[3], const double target[3], unsigned char *img)
{
    fx_render_opts o = fx_render_opts_default();
    o.width = W; o.height = H; o.camera = FX_CAM_FIXED; o.text = 0; o.inset = 0; o.trail_s = 0;
    memcpy(o.eye, eye, sizeof o.eye);
    memcpy(o.target, target, sizeof o.target);
    fx_err err;
    fx_renderer *r = fx_renderer_create(&o, &err);
    if (!r) { printf("renderer: %s\n", err.msg); return 1; }
    int rc = fx_renderer_draw(r, w, NULL, 0, img, &err);
    if (rc) printf("draw: %s\n", err.msg);
    fx_renderer_destroy(r);
    return rc != 0;
}

/* A ball whose centre of mass sits 3 m from its geometric origin is drawn at
 * the geometric origin. */
static void test_com_offset(unsigned char *img)
{
    fx_world *w = fx_world_create(0.001);
    fx_body_def d = fx_body_def_default();
    d.name = "ball"; d.mass = 1; d.inertia[0] = d.inertia[4] = d.inertia[8] = 0.1;
    fx_v3_set(d.com_g, 3, 0, 0);
    d.shape = FX_SHAPE_SPHERE; d.dims[0] = 0.5;
    fx_err err;
    CHECK(fx_world_add_body(w, &d, &err) != NULL, "add body: %s", err.msg);
    CHECK(!render(w, (double[3]){0, -20, 0}, (double[3]){0, 0, 0}, img), "render");
    CHECK(drawn(img, W / 2, H / 2), "the ball is at its geometric origin");
    CHECK(!render(w, (double[3]){3, -20, 0}, (double[3]){3, 0, 0}, img), "render");
    CHECK(!drawn(img, W / 2, H / 2), "nothing is drawn at the centre of mass");
    fx_world_destroy(w);
}

/* A 10 m rod along body x, turned 120 deg about (1, 1, 1) (x -> y -> z -> x),
 * lies along world y; with the rotation transposed it would stand along z. */
static void test_rotation(unsigned char *img)
{
    fx_world *w = fx_world_create(0.001);
    fx_body_def d = fx_body_def_default();
    d.name = "rod"; d.mass = 1; d.inertia[0] = d.inertia[4] = d.inertia[8] = 1;
    d.quat[0] = d.quat[1] = d.quat[2] = d.quat[3] = 0.5;
    d.shape = FX_SHAPE_BOX; fx_v3_set(d.dims, 10, 0.5, 0.5);
    fx_err err;
    CHECK(fx_world_add_body(w, &d, &err) != NULL, "add body: %s", err.msg);
    double dist = 30, k = 0.5 * H / (dist * tan(0.5 * 35 * M_PI / 180)); /* px per m on the target plane */
    CHECK(!render(w, (double[3]){0, 0, dist}, (double[3]){0, 0, 0}, img), "render");
    CHECK(drawn(img, W / 2, (int)(H / 2 - 4 * k)), "(0, 4, 0) is on the rod");
    CHECK(drawn(img, W / 2, (int)(H / 2 + 4 * k)), "(0, -4, 0) is on the rod");
    CHECK(!drawn(img, (int)(W / 2 + 4 * k), H / 2), "(4, 0, 0) is not");
    CHECK(!drawn(img, W / 2, (int)(H / 2 - 5.6 * k)), "(0, 5.6, 0) is past its end");
    fx_world_destroy(w);
}

int main(void)
{
    static unsigned char img[W * H * 4];
    dInitODE2(0);
    test_com_offset(img);
    test_rotation(img);
    dCloseODE();
    return fx_check_report();
}
