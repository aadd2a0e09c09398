/* render/renderer.c — the OSMesa context, the supersampled framebuffer, and
 * one frame: draw (GL) -> read back -> box downsample -> CPU overlay.
 *
 * Design note: OSMesa wants a client buffer for its window; we give it a 4x4
 * dummy and draw into a framebuffer object of width*aa x height*aa instead, so
 * the read-back is an explicit glReadPixels (measured on its own by the
 * benchmark) and the supersampled image never needs a y-flip pass of its own
 * (the downsample reads rows bottom-up). Antialiasing is supersampling with a
 * box filter: exact, deterministic, and the same on every Mesa version.
 * (fx_render_opts.msaa, for the benchmark and a test only, draws into a
 * multisampled framebuffer resolved by glBlitFramebuffer instead: on
 * llvmpipe it costs more than supersampling, docs/render.md.) */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "render_int.h"
#include "run.h"

#define RD_DEFAULT_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"

fx_render_opts fx_render_opts_default(void)
{
    fx_render_opts o = {
        .width = 640, .height = 480, .aa = 2, .camera = FX_CAM_AUTO,
        .eye = {30, -60, 25}, .target = {25, 0, 0}, .follow = "debris", .fov_deg = 35,
        .deflection_scale = 50, .tension_scale = 40, .thrust_scale = 0, .trail_s = 20,
        .inset = 1, .text = 1,
    };
    return o;
}

int fx_render_opts_from_config(fx_render_opts *o, const fx_config *cfg, const fx_cli *cli, fx_err *err)
{
    *o = fx_render_opts_default();
    if (cli) { o->width = cli->width; o->height = cli->height; }
    const char *cam = fx_cfg_s(cfg, "render.camera"), *fol = fx_cfg_s(cfg, "render.follow");
    o->camera = !strcmp(cam, "fixed") ? FX_CAM_FIXED : !strcmp(cam, "follow") ? FX_CAM_FOLLOW : FX_CAM_AUTO;
    fx_cfg_v3(cfg, "render.eye", o->eye);
    fx_cfg_v3(cfg, "render.target", o->target);
    if (strlen(fol) >= sizeof o->follow)
        return fx_errf(err, FX_EINPUT, "render.follow = %s: longer than %zu characters", fol, sizeof o->follow - 1);
    snprintf(o->follow, sizeof o->follow, "%s", fol);
    o->aa = fx_cfg_i(cfg, "render.aa");
    o->deflection_scale = fx_cfg_d(cfg, "render.deflection_scale");
    o->tension_scale = fx_cfg_d(cfg, "render.tension_scale");
    o->thrust_scale = fx_cfg_d(cfg, "render.thrust_scale");
    o->trail_s = fx_cfg_d(cfg, "render.trail");
    o->inset = fx_cfg_i(cfg, "render.inset");
    return FX_OK;
}

static int check_opts(const fx_render_opts *o, fx_err *err)
{
    if (o->width < 16 || o->height < 16 || o->width > 8192 || o->height > 8192)
        return fx_errf(err, FX_EINPUT, "--size %dx%d: expected 16..8192 pixels each", o->width, o->height);
    if (o->aa < 1 || o->aa > 4) return fx_errf(err, FX_EINPUT, "render.aa = %d: must be 1..4", o->aa);
    if (o->msaa < 0 || o->msaa > 16) return fx_errf(err, FX_EINPUT, "msaa %d: must be 0 (off) or the samples per pixel, up to 16", o->msaa);
    if (!(o->fov_deg > 1 && o->fov_deg < 170)) return fx_errf(err, FX_EINPUT, "fov %g deg: must be in (1, 170)", o->fov_deg);
    if (!(o->deflection_scale > 0)) return fx_errf(err, FX_EINPUT, "render.deflection_scale = %g: must be > 0", o->deflection_scale);
    if (!(o->tension_scale > 0)) return fx_errf(err, FX_EINPUT, "render.tension_scale = %g: must be > 0 (N)", o->tension_scale);
    return FX_OK;
}

/* msaa: does the current context give exactly n samples per pixel?
 * (Mesa rounds a count up to one it supports: llvmpipe gives 4 for 2.) */
static int msaa_samples_ok(int n, fx_err *err)
{
    GLint max = 0, got = 0;
    GLuint rb = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max);
    if (n > max) return fx_errf(err, FX_EINPUT, "msaa %d: the rasterizer (%s) offers at most %d samples", n,
                                (const char *)glGetString(GL_RENDERER), (int)max);
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_RGBA8, 16, 16);
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
    glDeleteRenderbuffers(1, &rb);
    glGetError();
    if (got != n) return fx_errf(err, FX_EINPUT, "msaa %d: the rasterizer (%s) gives %d samples for that; use 0 or %d", n,
                                 (const char *)glGetString(GL_RENDERER), (int)got, (int)got);
    return FX_OK;
}

/* A colour and depth renderbuffer pair of w x h with n samples (0: one). */
static void attach(GLuint *color, GLuint *depth, int w, int h, int n)
{
    glGenRenderbuffers(1, color);
    glBindRenderbuffer(GL_RENDERBUFFER, *color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
    if (!depth) return;
    glGenRenderbuffers(1, depth);
    glBindRenderbuffer(GL_RENDERBUFFER, *depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *depth);
}

/* Colour and depth textures of w x h attached to the bound framebuffer. */
static void attach_tex(GLuint *color, GLuint *depth, int w, int h)
{
    glGenTextures(1, color);
    glBindTexture(GL_TEXTURE_2D, *color);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, *color, 0);
    glGenTextures(1, depth);
    glBindTexture(GL_TEXTURE_2D, *depth);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, w, h, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, NULL);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, *depth, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
}

/* The framebuffer drawn into: sw x sh; with msaa multisampled renderbuffers,
 * and a single-sample buffer of the same size to resolve it into for the
 * read-back; without, textures (so the close-up's background can be filled
 * by glClearTexSubImage, draw_inset). */
static int make_fbo(fx_renderer *r, fx_err *err)
{
    GLint max = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max);
    if (r->sw > max || r->sh > max)
        return fx_errf(err, FX_EINPUT, "render.aa = %d: %dx%d supersampled exceeds the rasterizer's %d px; lower render.aa or --size",
                       r->o.aa, r->sw, r->sh, (int)max);
    if (r->o.msaa && msaa_samples_ok(r->o.msaa, err)) return FX_EINPUT;
    glGenFramebuffers(1, &r->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    if (r->o.msaa) attach(&r->rb_color, &r->rb_depth, r->sw, r->sh, r->o.msaa);
    else attach_tex(&r->tex_color, &r->tex_depth, r->sw, r->sh);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return fx_errf(err, FX_EIO, "renderer: OSMesa framebuffer %dx%d incomplete", r->sw, r->sh);
    if (!r->o.msaa) { /* the clear colours as glClear stores them, to fill with the same bytes */
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glClearColor(RD_BG);
        glClear(GL_COLOR_BUFFER_BIT);
        glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, r->bg);
        glClearColor(RD_INSET_BG);
        glClear(GL_COLOR_BUFFER_BIT);
        glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, r->inset_bg);
        return glGetError() == GL_NO_ERROR ? FX_OK : fx_errf(err, FX_EIO, "renderer: OpenGL reported an error making the framebuffer");
    }
    glGenFramebuffers(1, &r->fbo_res);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_res);
    attach(&r->rb_res, NULL, r->sw, r->sh, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return fx_errf(err, FX_EIO, "renderer: OSMesa resolve framebuffer %dx%d incomplete", r->sw, r->sh);
    return FX_OK;
}

#ifndef GL_PACK_INVERT_MESA
#define GL_PACK_INVERT_MESA 0x8758
#endif

static int make_context(fx_renderer *r, fx_err *err)
{
    /* Must precede the first context: llvmpipe reads it when its screen is
     * made. 0 = no rasterizer threads: the calling thread rasterizes at
     * glFinish (we wait for it anyway), and the other core is the writer's. */
    setenv("LP_NUM_THREADS", "0", 0);
    r->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!r->ctx) return fx_errf(err, FX_EIO, "renderer: cannot create an OSMesa context (libosmesa6)");
    if (!OSMesaMakeCurrent(r->ctx, r->dummy, GL_UNSIGNED_BYTE, 4, 4))
        return fx_errf(err, FX_EIO, "renderer: OSMesaMakeCurrent failed");
    const char *ext = (const char *)glGetString(GL_EXTENSIONS);
    r->pack_invert = ext && strstr(ext, "GL_MESA_pack_invert") != NULL;
    return make_fbo(r, err);
}

fx_renderer *fx_renderer_create(const fx_render_opts *o, fx_err *err)
{
    if (check_opts(o, err)) return NULL;
    fx_renderer *r = calloc(1, sizeof *r);
    if (!r) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    r->o = *o;
    snprintf(r->follow, sizeof r->follow, "%s", o->follow);
    snprintf(r->font_path, sizeof r->font_path, "%s", o->font ? o->font : RD_DEFAULT_FONT);
    r->o.font = r->font_path;
    r->sw = o->width * o->aa;
    r->sh = o->height * o->aa;
    if (!(r->ss = malloc((size_t)r->sw * r->sh * 4))) { fx_errf(err, FX_ENOMEM, "out of memory"); goto fail; }
    if (make_context(r, err)) goto fail;
    /* 1/36 of the height reads at 640x480 and stays legible at 320x240 */
    int px = o->height / 36 > 9 ? o->height / 36 : 9;
    if (rd_font_open(&r->font, r->font_path, px, err)) goto fail;
    rd_scene_init(r);
    return r;
fail:
    fx_renderer_destroy(r);
    return NULL;
}

void fx_renderer_destroy(fx_renderer *r)
{
    if (!r) return;
    if (r->ctx) {
        if (OSMesaMakeCurrent(r->ctx, r->dummy, GL_UNSIGNED_BYTE, 4, 4)) {
            if (r->fbo) glDeleteFramebuffers(1, &r->fbo);
            if (r->rb_color) glDeleteRenderbuffers(1, &r->rb_color);
            if (r->rb_depth) glDeleteRenderbuffers(1, &r->rb_depth);
            if (r->tex_color) glDeleteTextures(1, &r->tex_color);
            if (r->tex_depth) glDeleteTextures(1, &r->tex_depth);
            if (r->fbo_res) glDeleteFramebuffers(1, &r->fbo_res);
            if (r->rb_res) glDeleteRenderbuffers(1, &r->rb_res);
        }
        OSMesaDestroyContext(r->ctx);
    }
    rd_font_close(&r->font);
    free(r->ss);
    free(r->trails);
    free(r);
}

/* Time constant of the auto camera (s of world time): its box grows at once
 * (nothing leaves the frame) and shrinks slowly (no pumping when a tether
 * oscillates, a smooth pan as the tow moves). */
#define RD_AUTO_TAU_SHRINK 4.0

void fx_renderer_track(fx_renderer *r, const fx_world *w)
{
    rd_bounds b;
    rd_trails_track(r, w);
    rd_world_bounds(w, &b);
    for (int i = 0; i < w->nthrusters; i++) r->thrust_ref = fmax(r->thrust_ref, fx_v3_norm(w->thrusters[i]->f_w));
    const fx_body *fb = fx_world_find_body(w, r->follow);
    if (fb) {
        double c[3];
        r->inset_reach = fmax(r->inset_reach, rd_inset_reach(w, fb, c));
        rd_inset_dir(r, w, r->inset_dir, c);
        fx_v3_copy(r->inset_dir, c);
    }
    if (!r->auto_init) {
        r->auto_box = b;
        r->auto_t = w->t;
        r->auto_init = 1;
        return;
    }
    double ks = 1 - exp(-fabs(w->t - r->auto_t) / RD_AUTO_TAU_SHRINK);
    r->auto_t = w->t;
    for (int k = 0; k < 3; k++) {
        double lo = r->auto_box.lo[k] + ks * (b.lo[k] - r->auto_box.lo[k]);
        double hi = r->auto_box.hi[k] + ks * (b.hi[k] - r->auto_box.hi[k]);
        r->auto_box.lo[k] = fmin(lo, b.lo[k]);
        r->auto_box.hi[k] = fmax(hi, b.hi[k]);
    }
}

fx_render_timing fx_renderer_timing(const fx_renderer *r) { return r->timing; }
const fx_render_opts *fx_renderer_opts(const fx_renderer *r) { return &r->o; }

/* Side of the close-up, px: half the height holds a panel's bending at x50
 * well enough to read (about 10 px at the break, 640x480). */
static int inset_size(const fx_renderer *r) { return r->o.height / 2; }

/* Rows the auto camera may fill: below the text lines, above the close-up. */
static void scene_band(const fx_renderer *r, int nlines, double band[2])
{
    const rd_font *f = &r->font;
    double H = r->o.height;
    int text = r->o.text ? f->ascent + f->px / 2 + (nlines > 2 ? nlines : 2) * f->line : 0;
    int bottom = r->inset_on ? r->o.height - inset_size(r) - f->px : r->o.height - 3 * f->px;
    band[0] = text / H;
    band[1] = bottom / H;
}

/* Is a close-up worth its corner? Only when it zooms in 2x or more on the
 * main view (the sweeper's scene is its close-up already). The auto camera
 * is judged by the scene's bounding sphere, before it is fitted around the
 * close-up; the others by their distance to the target. */
static int plan_inset(fx_renderer *r, const fx_world *w, rd_camera *ic)
{
    if (!r->o.inset || !rd_inset_camera(r, w, ic)) return 0;
    double e[3], d[3], scene;
    fx_v3_sub(e, ic->target, ic->eye);
    if (r->o.camera == FX_CAM_AUTO) {
        rd_bounds b = r->auto_box;
        if (!r->auto_init) rd_world_bounds(w, &b);
        fx_v3_sub(d, b.hi, b.lo);
        scene = 0.5 * fx_v3_norm(d) / sin(0.5 * r->o.fov_deg * M_PI / 180);
    } else {
        fx_v3_sub(d, r->cam.target, r->cam.eye);
        scene = fx_v3_norm(d);
    }
    return 2 * fx_v3_norm(e) <= scene;
}

/* The close-up in the bottom-right corner: its own background and camera.
 * Its background and depth are filled by glClearTexSubImage, which llvmpipe
 * does as a memory fill, where a scissored glClear is a shaded quad: 0.8 ms
 * of the 3.9 ms draw at 640x480 aa 2 (bench-render-floor); the same bytes
 * (the colour glClear stores, read back in make_fbo; depth 1). */
static void draw_inset(fx_renderer *r, const fx_world *w, const rd_camera *c)
{
    int H = r->o.height, a = r->o.aa, s = inset_size(r), m = r->font.px / 2;
    rd_view *v = &r->inset_view;
    v->vx = r->o.width - s - m; v->vy = H - s - m; v->vw = s; v->vh = s;
    int x = v->vx * a, y = (H - v->vy - s) * a;
    glViewport(x, y, s * a, s * a);
    glScissor(x, y, s * a, s * a);
    glEnable(GL_SCISSOR_TEST);
    if (r->tex_color) {
        static const GLfloat far = 1;
        glClearTexSubImage(r->tex_color, 0, x, y, 0, s * a, s * a, 1, GL_RGBA, GL_UNSIGNED_BYTE, r->inset_bg);
        glClearTexSubImage(r->tex_depth, 0, x, y, 0, s * a, s * a, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &far);
    } else {
        glClearColor(RD_INSET_BG);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    rd_draw_world(r, w, c, a);
    glDisable(GL_SCISSOR_TEST);
}

/* Main camera, close-up plan and the auto camera's band, in that order. */
static int cameras(fx_renderer *r, const fx_world *w, int nlines, rd_camera *ic, fx_err *err)
{
    static const double full[2] = {0, 1};
    double band[2];
    int rc = FX_OK;
    if (r->o.camera != FX_CAM_AUTO && (rc = rd_main_camera(r, w, full, &r->cam, err))) return rc;
    r->inset_on = plan_inset(r, w, ic);
    scene_band(r, nlines, band);
    if (band[1] - band[0] < 0.2) { /* no room for the scene beside the close-up: drop it */
        r->inset_on = 0;
        scene_band(r, nlines, band);
    }
    if (r->o.camera == FX_CAM_AUTO) rc = rd_main_camera(r, w, band, &r->cam, err);
    return rc;
}

static void draw_gl(fx_renderer *r, const fx_world *w, const rd_camera *ic)
{
    int a = r->o.aa;
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glViewport(0, 0, r->sw, r->sh);
    glDisable(GL_SCISSOR_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    /* a flat clear, not a gradient quad (a full-screen quad costs ~2 ms at
     * 1280x960, bench/render); and a memory fill of the textures, not
     * glClear: llvmpipe clears each 64x64 tile as it rasterizes it, which cost
     * 1.29 ms at 1280x960 against 0.35 ms for glClearTexImage (docs/render.md) */
    if (r->tex_color) {
        static const GLfloat far = 1;
        glClearTexImage(r->tex_color, 0, GL_RGBA, GL_UNSIGNED_BYTE, r->bg);
        glClearTexImage(r->tex_depth, 0, GL_DEPTH_COMPONENT, GL_FLOAT, &far);
    } else {
        glClearColor(RD_BG);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE); /* alpha stays 1: the image is opaque */
    r->max_tension = NAN;
    r->nstrips = 0;
    rd_draw_world(r, w, &r->cam, a);
    if (r->inset_on) draw_inset(r, w, ic);
    if (r->o.text) {
        int cx, cy, half;
        rd_axes_layout(r, &cx, &cy, &half);
        rd_draw_axes(r, &r->cam, (cx - half) * a, (r->o.height - cy - half) * a, 2 * half * a);
    }
    glFinish();
}

/* Wall and process CPU clocks, s. */
static void clocks(double t[2])
{
    struct timespec ts;
    t[0] = fx_wall_now();
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    t[1] = ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* t: start, drawn, read back, downsampled, overlaid; tr: resolved (msaa;
 * = t[1] without), counted with the downsample as the antialiasing stage. */
static fx_render_stages stages(double t[5][2], const double tr[2], int k)
{
    return (fx_render_stages){t[1][k] - t[0][k], t[2][k] - tr[k], t[3][k] - t[2][k] + tr[k] - t[1][k], t[4][k] - t[3][k]};
}

int fx_renderer_draw(fx_renderer *r, const fx_world *w, const char *const *lines, int nlines, unsigned char *rgba,
                     fx_err *err)
{
    double t[5][2];
    clocks(t[0]);
    if (!OSMesaMakeCurrent(r->ctx, r->dummy, GL_UNSIGNED_BYTE, 4, 4))
        return fx_errf(err, FX_EIO, "renderer: OSMesaMakeCurrent failed");
    rd_camera ic;
    int rc = cameras(r, w, nlines, &ic, err);
    if (rc) return rc;
    rd_view_make(&r->view, &r->cam, 0, 0, r->o.width, r->o.height);
    draw_gl(r, w, &ic);
    clocks(t[1]);
    double tr[2] = {t[1][0], t[1][1]};
    if (r->o.msaa) { /* resolve: each pixel the mean of its samples, into the single-sample buffer read back */
        glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo_res);
        glBlitFramebuffer(0, 0, r->sw, r->sh, 0, 0, r->sw, r->sh, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_res);
        glFinish();
        clocks(tr);
    }
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (r->o.aa == 1 && r->pack_invert) { /* no filter: read straight into the output, flipped by Mesa (saves a copy) */
        glPixelStorei(GL_PACK_INVERT_MESA, GL_TRUE);
        glReadPixels(0, 0, r->sw, r->sh, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
        glPixelStorei(GL_PACK_INVERT_MESA, GL_FALSE);
        clocks(t[2]);
    } else {
        glReadPixels(0, 0, r->sw, r->sh, GL_RGBA, GL_UNSIGNED_BYTE, r->ss);
        clocks(t[2]);
        rd_downsample(r, rgba);
    }
    clocks(t[3]);
    if (r->o.text) rd_overlay(r, w, rgba, lines, nlines);
    clocks(t[4]);
    r->timing.wall = stages(t, tr, 0);
    r->timing.cpu = stages(t, tr, 1);
    if (glGetError() != GL_NO_ERROR) return fx_errf(err, FX_EIO, "renderer: OpenGL reported an error");
    return FX_OK;
}
