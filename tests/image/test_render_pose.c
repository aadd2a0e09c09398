/* tests/image/test_render_pose.c — the renderer puts a body where the world
 * says: its shape centred on the geometric origin (not on the centre of mass,
 * ODE's body origin) and turned by its rotation. Oracle: the pinhole camera
 * of render/camera.c (gluLookAt/gluPerspective): a point at the target lands
 * on the image centre, and looking straight down -z with "up" = +y, a point
 * (x, y) on the target plane lands at (W/2 + x k, H/2 - y k) pixels with
 * k = (H/2) / (d tan(fov/2)). */
#include "check.h"
#include "render_probe.h"

enum { W = PROBE_W, H = PROBE_H };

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
    CHECK(!probe_render(w, (double[3]){0, -20, 0}, (double[3]){0, 0, 0}, img), "render");
    CHECK(probe_drawn(img, W / 2, H / 2), "the ball is at its geometric origin");
    CHECK(!probe_render(w, (double[3]){3, -20, 0}, (double[3]){3, 0, 0}, img), "render");
    CHECK(!probe_drawn(img, W / 2, H / 2), "nothing is drawn at the centre of mass");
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
    double dist = 30, k = probe_k(dist); /* px per m on the target plane */
    CHECK(!probe_render(w, (double[3]){0, 0, dist}, (double[3]){0, 0, 0}, img), "render");
    CHECK(probe_drawn(img, W / 2, (int)(H / 2 - 4 * k)), "(0, 4, 0) is on the rod");
    CHECK(probe_drawn(img, W / 2, (int)(H / 2 + 4 * k)), "(0, -4, 0) is on the rod");
    CHECK(!probe_drawn(img, (int)(W / 2 + 4 * k), H / 2), "(4, 0, 0) is not");
    CHECK(!probe_drawn(img, W / 2, (int)(H / 2 - 5.6 * k)), "(0, 5.6, 0) is past its end");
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
