/* tests/image/test_render_frame.c — a frame body of a generic scene (shape =
 * "frame", no controller: scenarios/scenes/net_catch.cfg, docs/scenes.md
 * "Frames, membranes and compliant pairs") is drawn as its bars: boxes along
 * the square's edges, bar x bar in section, in the body's pose.
 *
 * Oracle: the pinhole camera of tests/image/render_probe.h. The frame lies in
 * its x-z plane at y = 0 (flex/membrane.h); the camera looks along +y from
 * (cx, -d, cz) at (cx, 0, cz), so world x is the screen's right and z its up,
 * and a point (x, 0, z) lands at (W/2 + (x - cx) k, H/2 - (z - cz) k). A bar
 * of section b on the edge of the membrane covers the band 0 .. b/2 outside
 * the membrane's edge, which the membrane does not: a pixel there is drawn
 * only if the bar is. (The bar's front face is b/2 nearer the eye, so it
 * projects 1 + b/(2d) larger: 0.5 % at b = 0.3, d = 3, under a tenth of the
 * margins below.)
 *
 * Checks, at t = 0 (the scene as built):
 *   1. net_catch as shipped (side 4 m, bar 0.1 m): views on its right and
 *      top bars, 3 m away (127 px/m); 0.03 m outside the membrane's edge is
 *      drawn (the bar), 0.08 m (0.03 beyond the bar's outer face) is not,
 *      0.3 m inside is (the membrane: the view is where it should be).
 *      Negative control: the same world with the frame's shape cleared (what
 *      the renderer drew before: no bars) leaves the 0.03 m band background.
 *   2. Pose and bar key: the frame turned 0.5 rad about y, its geometric
 *      origin at (0.4, 0, -0.3), its centre of mass 0.54 m off that origin,
 *      bar 0.3 m: a view on each bar's predicted midpoint; 0.11 m outside the
 *      membrane's edge drawn, 0.2 m not, along the turned bar. Negative
 *      control: bar 0.1 m in the same pose leaves 0.11 m background.
 *   3. The bars drawn from the body's shape are the pixels of the bars drawn
 *      as collision geoms (collide = 1: draw_geom, the sweeper's path), within
 *      the golden frames' tolerance (tests/image/golden.sh: 0.05 % of pixels
 *      off by more than 16 levels); negative control: without the bars the
 *      two images differ by more than that.
 *   4. A string membrane's frame (its 2-d section) is two posts, bar^3, at
 *      x = -+L/2: a post's pixels drawn, 0.6 m above it (where a square
 *      frame's bar would be) background; the square frame draws it. */
#include <stdio.h>

#include "check.h"
#include "render_probe.h"
#include "scene_build.h"

enum { W = PROBE_W, H = PROBE_H };

typedef struct shot {
    fx_scene sc;
    fx_built b;
    unsigned char img[W * H * 4];
} shot;

static const char *cfg_path = "net_catch.cfg";

/* net_catch with the given "path=value" changes, built (t = 0). */
static int build(shot *s, const char *const *sets)
{
    fx_err err = {{0}};
    fx_scene_init(&s->sc);
    int rc = fx_scene_load(&s->sc, cfg_path, &err);
    for (int i = 0; sets && sets[i] && !rc; i++) {
        char key[128];
        const char *eq = strchr(sets[i], '=');
        snprintf(key, sizeof key, "%.*s", (int)(eq - sets[i]), sets[i]);
        rc = fx_scene_set(&s->sc, key, eq + 1, "test", &err);
    }
    if (!rc) rc = fx_scene_validate(&s->sc, &err);
    if (!rc) rc = fx_scene_build(&s->sc, &s->b, &err);
    CHECK(rc == FX_OK, "build: %s", err.msg);
    return rc;
}

/* Renders from (c[0], -d, c[2]) looking along +y at (c[0], 0, c[2]). */
static void look(shot *s, const double c[3], double d)
{
    double eye[3] = {c[0], -d, c[2]}, target[3] = {c[0], 0, c[2]};
    CHECK(!probe_render(s->b.w, eye, target, s->img), "render");
}

/* Is the world point p (y = 0 plane) drawn in the view centred on c from d? */
static int drawn_at(const shot *s, const double c[3], double d, const double p[3])
{
    double k = probe_k(d);
    return probe_drawn(s->img, (int)floor(0.5 * W + (p[0] - c[0]) * k), (int)floor(0.5 * H - (p[2] - c[2]) * k));
}

/* A bar of the square frame in the geometric frame: its centre line q(t) =
 * mid + t along, and the outward normal out (away from the membrane). */
typedef struct bar_line {
    const char *name;
    double mid[3], along[3], out[3];
} bar_line;

static void bar_lines(double L, bar_line bl[4])
{
    double h = 0.5 * L;
    bar_line v[4] = {{"right", {h, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {"left", {-h, 0, 0}, {0, 0, 1}, {-1, 0, 0}},
                     {"top", {0, 0, h}, {1, 0, 0}, {0, 0, 1}}, {"bottom", {0, 0, -h}, {1, 0, 0}, {0, 0, -1}}};
    memcpy(bl, v, sizeof v);
}

/* Frame pose: world = pos + R p, R a turn by a about y (Rodrigues for the
 * rotation vector (0, a, 0): x -> (cos a, 0, -sin a), z -> (sin a, 0, cos a)). */
typedef struct pose {
    double pos[3], a;
} pose;

static void to_world(const pose *P, const double p[3], double w[3])
{
    double c = cos(P->a), s = sin(P->a);
    w[0] = P->pos[0] + c * p[0] + s * p[2];
    w[1] = P->pos[1] + p[1];
    w[2] = P->pos[2] - s * p[0] + c * p[2];
}

/* How many of the 5 points q(t) + off * out (t = -0.6 .. 0.6 m) are drawn,
 * in the view on the bar's predicted midpoint, 3 m away. */
static int count_along(const shot *s, const pose *P, const bar_line *bl, double off)
{
    double c[3];
    int n = 0;
    to_world(P, bl->mid, c);
    for (int i = -2; i <= 2; i++) {
        double p[3], w[3];
        for (int k = 0; k < 3; k++) p[k] = bl->mid[k] + 0.3 * i * bl->along[k] + off * bl->out[k];
        to_world(P, p, w);
        n += drawn_at(s, c, 3, w);
    }
    return n;
}

/* Check 1: the shipped scene, bar b = 0.1 m. */
static void test_shipped(shot *s)
{
    if (build(s, NULL)) return;
    double L = s->sc.bodies[0].dims[0], b = s->sc.bodies[0].dims[1];
    pose P = {{0, 0, 0}, 0};
    bar_line bl[4];
    bar_lines(L, bl);
    CHECK(b == 0.1 && L == 4, "net_catch frame: side %g, bar %g (want 4, 0.1)", L, b);
    for (int i = 0; i < 4; i += 2) { /* right and top */
        double c[3];
        to_world(&P, bl[i].mid, c);
        look(s, c, 3);
        int on = count_along(s, &P, &bl[i], 0.3 * b), past = count_along(s, &P, &bl[i], 0.5 * b + 0.03);
        int in = count_along(s, &P, &bl[i], -0.3);
        printf("net_catch %s bar: %d/5 drawn 0.03 m outside the membrane, %d/5 0.03 m past the bar, %d/5 on the membrane\n",
               bl[i].name, on, past, in);
        CHECK(on == 5, "%s bar drawn (%d/5)", bl[i].name, on);
        CHECK(past == 0, "%s bar no thicker than the bar key (%d/5 drawn past it)", bl[i].name, past);
        CHECK(in == 5, "%s view: the membrane inside (%d/5)", bl[i].name, in);
        s->b.bodies[0]->shape = FX_SHAPE_NONE; /* negative control: the frame without its bars */
        look(s, c, 3);
        on = count_along(s, &P, &bl[i], 0.3 * b);
        CHECK(on == 0, "negative control: no bars, %d/5 of the %s bar's band drawn", on, bl[i].name);
        CHECK(count_along(s, &P, &bl[i], -0.3) == 5, "negative control: the membrane still drawn");
        s->b.bodies[0]->shape = FX_SHAPE_FRAME;
    }
    fx_built_free(&s->b);
}

static const char *const posed[] = {"bodies.net_frame.rot=0,0.5,0", "bodies.net_frame.pos=0.4,0,-0.3",
                                    "bodies.net_frame.com=0.5,0,0.2", "bodies.net_frame.dims=4,0.3,0", NULL};
static const char *const posed_thin[] = {"bodies.net_frame.rot=0,0.5,0", "bodies.net_frame.pos=0.4,0,-0.3",
                                         "bodies.net_frame.com=0.5,0,0.2", NULL};

/* Check 2: pose and bar key. */
static void test_pose(shot *s)
{
    pose P = {{0.4, 0, -0.3}, 0.5};
    bar_line bl[4];
    bar_lines(4, bl);
    for (int thin = 0; thin <= 1; thin++) {
        if (build(s, thin ? posed_thin : posed)) return;
        CHECK(s->sc.bodies[0].dims[1] == (thin ? 0.1 : 0.3), "bar key %g", s->sc.bodies[0].dims[1]);
        for (int i = 0; i < 4; i++) {
            double c[3];
            to_world(&P, bl[i].mid, c);
            look(s, c, 3);
            int on = count_along(s, &P, &bl[i], 0.11), past = count_along(s, &P, &bl[i], 0.2);
            int in = count_along(s, &P, &bl[i], -0.3);
            printf("turned frame, bar %.1f m, %s bar: %d/5 drawn 0.11 m outside the membrane, %d/5 at 0.2 m, %d/5 inside\n",
                   thin ? 0.1 : 0.3, bl[i].name, on, past, in);
            if (!thin) CHECK(on == 5, "turned %s bar drawn where the pose puts it (%d/5)", bl[i].name, on);
            else CHECK(on == 0, "negative control: a 0.1 m bar does not reach 0.11 m (%d/5)", on);
            CHECK(past == 0, "turned %s bar: nothing 0.2 m outside (%d/5)", bl[i].name, past);
            CHECK(in == 5, "turned %s view: the membrane inside (%d/5)", bl[i].name, in);
        }
        fx_built_free(&s->b);
    }
}

/* Pixels of a and b with a channel differing by more than 16 levels. */
static int pixels_off(const unsigned char *a, const unsigned char *b)
{
    int n = 0;
    for (int i = 0; i < W * H; i++) {
        int off = 0;
        for (int k = 0; k < 3; k++) off |= abs(a[4 * i + k] - b[4 * i + k]) > 16;
        n += off;
    }
    return n;
}

/* Check 3: the shape's bars are the geoms' bars. */
static void test_as_geoms(shot *s, shot *g)
{
    static const char *posed_collide[] = {"bodies.net_frame.rot=0,0.5,0", "bodies.net_frame.pos=0.4,0,-0.3",
                                          "bodies.net_frame.com=0.5,0,0.2", "bodies.net_frame.dims=4,0.3,0",
                                          "bodies.net_frame.collide=1", NULL};
    const double c[3] = {0.4, 0, -0.3};
    const int tol = (int)(0.0005 * W * H); /* tests/image/golden.sh GOLDEN_TOL frac */
    if (build(s, posed) || build(g, posed_collide)) return;
    int ng = 0;
    for (int k = 0; k < dSpaceGetNumGeoms(g->b.w->space); k++) ng += dGeomGetBody(dSpaceGetGeom(g->b.w->space, k)) == g->b.bodies[0]->id;
    CHECK(ng == 4, "collide = 1: %d bar geoms on the frame, want 4", ng);
    look(s, c, 9);
    look(g, c, 9);
    int off = pixels_off(s->img, g->img);
    printf("bars from the shape vs as geoms: %d px off by > 16 levels (tolerance %d)\n", off, tol);
    CHECK(off <= tol, "shape bars = geom bars: %d px differ", off);
    s->b.bodies[0]->shape = FX_SHAPE_NONE; /* negative control */
    look(s, c, 9);
    off = pixels_off(s->img, g->img);
    printf("negative control, no bars vs geoms: %d px off\n", off);
    CHECK(off > tol, "negative control: without the bars the images differ (%d px)", off);
    fx_built_free(&s->b);
    fx_built_free(&g->b);
}

/* Check 4: a string's frame is two posts. */
static void test_string(shot *s)
{
    static const char *string_frame[] = {"membranes.net.shape=string", "bodies.net_frame.dims=4,0.3,0", NULL};
    static const char *square_frame[] = {"bodies.net_frame.dims=4,0.3,0", NULL};
    const double c[3] = {2, 0, 0}, post[3] = {2.05, 0, 0.1}, above[3] = {2.05, 0, 0.6};
    for (int sq = 0; sq <= 1; sq++) {
        if (build(s, sq ? square_frame : string_frame)) return;
        CHECK(s->b.bodies[0]->shape == (sq ? FX_SHAPE_FRAME : FX_SHAPE_FRAME_2D), "frame shape %d", s->b.bodies[0]->shape);
        look(s, c, 3);
        int p = drawn_at(s, c, 3, post), a = drawn_at(s, c, 3, above);
        printf("%s frame: post point drawn %d, 0.6 m above it drawn %d\n", sq ? "square" : "string", p, a);
        CHECK(p == 1, "the post (or bar) at x = L/2, z = 0.1 is drawn");
        CHECK(a == sq, sq ? "the square frame's bar at z = 0.6 is drawn" : "a string's frame has no bar at z = 0.6");
        fx_built_free(&s->b);
    }
}

int main(int argc, char **argv)
{
    static shot s, g;
    if (argc > 1) cfg_path = argv[1];
    dInitODE2(0);
    test_shipped(&s);
    test_pose(&s);
    test_as_geoms(&s, &g);
    test_string(&s);
    dCloseODE();
    return fx_check_report();
}
