/* tests/scenes/test_scene_solid.c — a body's inertia 0,0,0 is its solid
 * shape's (docs/scenes.md, "Inertia 0,0,0"): the built ODE body carries the
 * closed forms of a solid box m (b^2 + c^2)/12 ..., a sphere 2/5 m r^2 and a
 * cylinder about its z axis m (3 r^2 + l^2)/12, m r^2/2 (any mechanics text),
 * to 1e-12 relative. Negative control: a body with its inertia given keeps
 * it, so the check sees which path the builder took. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "scene_build.h"

static void set(fx_scene *sc, const char *path, const char *v)
{
    fx_err err = {{0}};
    CHECK(fx_scene_set(sc, path, v, "test", &err) == FX_OK, "%s", err.msg);
}

static void check_body(const fx_built *b, int i, const double want[3], const char *what)
{
    dMass m;
    dBodyGetMass(b->bodies[i]->id, &m);
    for (int k = 0; k < 3; k++) {
        char label[64];
        snprintf(label, sizeof label, "%s I%c%c", what, "xyz"[k], "xyz"[k]);
        CHECK_NEAR(m.I[4 * k + k], want[k], 1e-12 * want[k], label);
    }
}

int main(void)
{
    static fx_scene sc;
    fx_err err = {{0}};
    dInitODE2(0);
    fx_scene_init(&sc);
    const char *names[] = {"box", "ball", "can", "given"};
    for (int i = 0; i < 4; i++) CHECK(fx_scene_add(&sc, "bodies", names[i], &err) != NULL, "%s", err.msg);
    set(&sc, "bodies.box.mass", "12"); set(&sc, "bodies.box.shape", "box"); set(&sc, "bodies.box.dims", "1,2,3");
    set(&sc, "bodies.box.inertia", "0,0,0");
    set(&sc, "bodies.ball.mass", "5"); set(&sc, "bodies.ball.shape", "sphere"); set(&sc, "bodies.ball.dims", "0.5,0,0");
    set(&sc, "bodies.ball.inertia", "0,0,0"); set(&sc, "bodies.ball.pos", "5,0,0");
    set(&sc, "bodies.can.mass", "1000"); set(&sc, "bodies.can.shape", "cylinder"); set(&sc, "bodies.can.dims", "0.6,1.8,0");
    set(&sc, "bodies.can.inertia", "0,0,0"); set(&sc, "bodies.can.pos", "10,0,0");
    set(&sc, "bodies.given.mass", "1000"); set(&sc, "bodies.given.shape", "cylinder"); set(&sc, "bodies.given.dims", "0.6,1.8,0");
    set(&sc, "bodies.given.inertia", "7,8,9"); set(&sc, "bodies.given.pos", "20,0,0");
    CHECK(fx_scene_validate(&sc, &err) == FX_OK, "%s", err.msg);
    fx_built b;
    CHECK(fx_scene_build(&sc, &b, &err) == FX_OK, "%s", err.msg);
    const double box[3] = {12 * (4 + 9) / 12.0, 12 * (1 + 9) / 12.0, 12 * (1 + 4) / 12.0};
    const double ball[3] = {0.4 * 5 * 0.25, 0.4 * 5 * 0.25, 0.4 * 5 * 0.25};
    const double can[3] = {1000 * (3 * 0.36 + 3.24) / 12, 1000 * (3 * 0.36 + 3.24) / 12, 0.5 * 1000 * 0.36};
    const double given[3] = {7, 8, 9};
    check_body(&b, 0, box, "solid box 1 x 2 x 3 m, 12 kg");
    check_body(&b, 1, ball, "solid sphere r 0.5 m, 5 kg");
    check_body(&b, 2, can, "solid cylinder r 0.6 m, l 1.8 m, 1 t");
    check_body(&b, 3, given, "negative control: given 7, 8, 9");
    fx_built_free(&b);
    /* a zero moment without a shape has no solid to take it from */
    set(&sc, "bodies.given.shape", "none");
    set(&sc, "bodies.given.inertia", "0,8,9");
    CHECK(fx_scene_validate(&sc, &err) == FX_EINPUT && strstr(err.msg, "bodies.given.inertia = 0,8,9"), "%s", err.msg);
    dCloseODE();
    return fx_check_report();
}
