/* tests/image/render_probe.h — what the renderer's geometry tests share: one
 * frame of a world from a fixed camera, without text, close-up or trails, and
 * whether a pixel is something other than the flat background.
 *
 * The camera oracle (render/camera.c builds gluLookAt/gluPerspective, world
 * "up" +z): a point at the target lands on the image centre, and a point on
 * the plane through the target facing the eye, offset (a, b) along the
 * screen's right and up axes, lands at (W/2 + a k, H/2 - b k) pixels with
 * k = (H/2) / (d tan(fov/2)), d the eye's distance and fov the default 35 deg. */
#ifndef FX_RENDER_PROBE_H
#define FX_RENDER_PROBE_H

#include <stdlib.h>
#include <string.h>

#include "render.h"

enum { PROBE_W = 320, PROBE_H = 240 };

/* px per m on the target plane at eye distance d */
static inline double probe_k(double d) { return 0.5 * PROBE_H / (d * tan(0.5 * 35 * M_PI / 180)); }

/* Is pixel (x, y) (top-left origin) something other than the flat background? */
static inline int probe_drawn(const unsigned char *img, int x, int y)
{
    if (x < 0 || y < 0 || x >= PROBE_W || y >= PROBE_H) return 0;
    const unsigned char *p = img + 4 * (y * PROBE_W + x);
    return abs(p[0] - 9) + abs(p[1] - 11) + abs(p[2] - 23) > 30; /* the clear colour 0.035, 0.045, 0.09 of 255 */
}

/* Renders w seen from eye looking at target into img (PROBE_W x PROBE_H RGBA); 0 on success. */
static inline int probe_render(fx_world *w, const double eye[3], const double target[3], unsigned char *img)
{
    fx_render_opts o = fx_render_opts_default();
    o.width = PROBE_W; o.height = PROBE_H; o.camera = FX_CAM_FIXED; o.text = 0; o.inset = 0; o.trail_s = 0;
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

#endif
