/* bench/render/bench_render_floor.c — flexode's frames against a plain
 * OSMesa floor (the goal: frames at most 1.2x a plain OSMesa scene with a
 * 640x480 read-back and PNG level 1; docs/render.md). Never fails.
 *
 * One process, one world: the tow (case 2) stepped 1/25 s between frames
 * from t = 40 s, as bench-render and --frames do. At every pose eight frames
 * are made, in an order that changes from pose to pose, and timed in process
 * CPU time:
 *
 *  - flexode, aa 2 (the default), aa 1, and aa 1 with 4-sample multisampling
 *    (fx_render_opts.msaa: drawn at 640x480 into a multisampled framebuffer,
 *    resolved by glBlitFramebuffer, then read back): fx_renderer_track +
 *    fx_renderer_draw (draw, read-back, downsample, text) into an RGBA
 *    buffer, then fx_png_write at zlib level 1 with the SUB filter, as
 *    render/frames.c writes every frame (there on a writer thread);
 *  - the floor: its own OSMesa context (OSMESA_RGBA, 24-bit depth, as
 *    render/renderer.c makes) drawing into a 640x480 framebuffer object;
 *    a clear, the same two lights, materials and camera matrices (flexode's
 *    main view of that pose, read from the aa 1 renderer), the same meshes
 *    for the bodies (the unit box as 6 quads, the unit sphere as 16 strips
 *    of 33 quads, from client vertex arrays: glDrawArrays), each panel as the
 *    same lit triangle strip (the strip fx_world_draw gives, its deflection
 *    drawn x50 as render/scene.c does) and the tether as a 2 px line strip;
 *    glFinish; glReadPixels of 640x480 RGBA; libpng straight (png_write_row
 *    per row, RGB from RGBA by the filler, zlib level 1, SUB filter: the
 *    encoder settings of flexode's frames);
 *  - the floor with the close-up: the same, plus the same meshes drawn a
 *    second time in the close-up's viewport with flexode's close-up camera
 *    (the picture's content like for like, still without aa, text or lines);
 *  - the floor with the close-up at 2x: the same at 1280x960 (line widths
 *    doubled), read back at 1280x960 and box-filtered 2x2 -> 1 by a plain
 *    C loop: what aa 2 costs without flexode's code;
 *  - the floor with the close-up at msaa 4: the same at 640x480 into
 *    multisampled colour and depth renderbuffers (4 samples: llvmpipe's only
 *    count), resolved by glBlitFramebuffer into a single-sample 640x480
 *    buffer, read back from that: what multisampling costs without flexode's
 *    code;
 *  - the floor, filled: the plain floor with texture attachments whose
 *    background and depth are filled by glClearTexImage instead of glClear,
 *    as render/renderer.c does (llvmpipe's glClear clears tile by tile,
 *    slower): the floor with flexode's own clear.
 *
 * Not in any floor: text, scale bar, axes, legend, trails, the thrust plume,
 * the panels' outlines and dashed references, the auto camera's computation
 * (the floors take flexode's matrices). Why an FBO and not OSMesa's client
 * buffer: with client buffers and several contexts in one process, the
 * OSMesaMakeCurrent of the frame after the 2x floor took 0.41 ms (median,
 * measured) against 0.01 ms otherwise, most likely the copy of the previous
 * context's image into its buffer, charged to the wrong frame; with FBOs
 * every OSMesaMakeCurrent took 0.006 ms and the floor's draw was cheaper.
 *
 * Ratios are of medians over the poses (per-frame sums), all from this run.
 * The floors' read-backs are checked not to be background only (a warning
 * otherwise); the last frame of each kind is left in --out to look at.
 *
 *   bench-render-floor [--frames N] [--out DIR]  (DIR: where the PNGs go, /tmp) */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "render.h"
#include "render_int.h"
#include "run.h"
#include "tow.h"

#include "bench_render_common.h"

enum { W = 640, H = 480, MAXF = 2000 };

/* ---- the floor: a plain OSMesa context and the scene's meshes ---- */

typedef struct floor_gl {
    OSMesaContext ctx;
    int s;              /* supersampling per axis: 1, or 2 for the aa 2 floor */
    int samples;        /* 0, or the MSAA samples of the colour and depth renderbuffers (s = 1) */
    unsigned char win[4 * 4 * 4]; /* the context's window (we draw into an FBO) */
    GLuint fbo, rb[2];  /* colour and depth renderbuffers, 640s x 480s */
    GLuint fbo_res, rb_res; /* MSAA: the single-sample 640x480 colour buffer it is resolved into */
    int fill;           /* 1: texture attachments filled by glClearTexImage instead of glClear (render/renderer.c's way) */
    GLuint tex[2];      /* fill: colour and depth textures */
    unsigned char *ss;  /* the read-back, 640s x 480s, bottom row first */
    unsigned char *img; /* the 640x480 image, bottom row first (ss itself when s = 1) */
    GLfloat box[24][2][3];                             /* unit box: 6 quads, normal and vertex */
    GLfloat sph[RD_SPH_LAT][RD_SPH_LON + 1][2][3];     /* unit sphere: positions = normals */
    unsigned char bg[2][4];                            /* the clear colours (scene, close-up) as read back */
    int skipped;                                       /* shapes or meshes the floor does not draw */
    double deflection_scale;
} floor_gl;

static int floor_open(floor_gl *f, int s, int samples, fx_err *err)
{
    memset(f, 0, sizeof *f);
    f->s = s;
    f->samples = samples;
    setenv("LP_NUM_THREADS", "0", 0); /* as fx_renderer_create: the calling thread rasterizes */
    f->ss = malloc((size_t)W * H * 4 * s * s);
    f->img = s == 1 ? f->ss : malloc((size_t)W * H * 4);
    if (!f->ss || !f->img) return fx_errf(err, FX_ENOMEM, "out of memory");
    if (!(f->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL))) return fx_errf(err, FX_EIO, "floor: no OSMesa context");
    if (!OSMesaMakeCurrent(f->ctx, f->win, GL_UNSIGNED_BYTE, 4, 4)) return fx_errf(err, FX_EIO, "floor: OSMesaMakeCurrent failed");
    glGenFramebuffers(1, &f->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, f->fbo);
    if (samples < 0) { /* the filled floor: textures */
        f->samples = 0;
        f->fill = 1;
        glGenTextures(2, f->tex);
        glBindTexture(GL_TEXTURE_2D, f->tex[0]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, W * s, H * s, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, f->tex[0], 0);
        glBindTexture(GL_TEXTURE_2D, f->tex[1]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, W * s, H * s, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, NULL);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, f->tex[1], 0);
        glBindTexture(GL_TEXTURE_2D, 0);
        samples = 0;
    } else {
    glGenRenderbuffers(2, f->rb);
    glBindRenderbuffer(GL_RENDERBUFFER, f->rb[0]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, W * s, H * s);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, f->rb[0]);
    glBindRenderbuffer(GL_RENDERBUFFER, f->rb[1]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, W * s, H * s);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, f->rb[1]);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) return fx_errf(err, FX_EIO, "floor: framebuffer incomplete");
    if (samples) {
        GLint got = 0;
        glBindRenderbuffer(GL_RENDERBUFFER, f->rb[0]);
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
        if (got != samples) return fx_errf(err, FX_EIO, "floor: %d MSAA samples asked, %d given", samples, (int)got);
        glGenFramebuffers(1, &f->fbo_res);
        glBindFramebuffer(GL_FRAMEBUFFER, f->fbo_res);
        glGenRenderbuffers(1, &f->rb_res);
        glBindRenderbuffer(GL_RENDERBUFFER, f->rb_res);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, W, H);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, f->rb_res);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) return fx_errf(err, FX_EIO, "floor: resolve framebuffer incomplete");
        glBindFramebuffer(GL_FRAMEBUFFER, f->fbo);
    }
    /* the unit box as render/scene.c's draw_box: corners counter-clockwise from outside */
    static const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int q = 0; q < 6; q++) {
        int a = q / 2, b = (a + 1) % 3, c = (a + 2) % 3;
        float s = n[q][a];
        for (int k = 0; k < 4; k++) {
            float *nv = f->box[4 * q + k][0], *p = f->box[4 * q + k][1];
            memcpy(nv, n[q], sizeof n[q]);
            p[a] = s;
            p[b] = ((k == 1 || k == 2) ? 1.f : -1.f) * s;
            p[c] = k >= 2 ? 1.f : -1.f;
        }
    }
    for (int i = 0; i < RD_SPH_LAT; i++)
        for (int j = 0; j <= RD_SPH_LON; j++)
            for (int k = 0; k < 2; k++) {
                double th = M_PI * (i + k) / RD_SPH_LAT, ph = 2 * M_PI * j / RD_SPH_LON;
                f->sph[i][j][k][0] = (float)(sin(th) * cos(ph));
                f->sph[i][j][k][1] = (float)(sin(th) * sin(ph));
                f->sph[i][j][k][2] = (float)cos(th);
            }
    if (samples) glBindFramebuffer(GL_FRAMEBUFFER, f->fbo_res); /* a multisampled buffer cannot be read */
    glClearColor(0.035f, 0.045f, 0.09f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, f->bg[0]);
    glClearColor(0.05f, 0.06f, 0.1f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, f->bg[1]);
    glBindFramebuffer(GL_FRAMEBUFFER, f->fbo);
    return glGetError() == GL_NO_ERROR ? FX_OK : fx_errf(err, FX_EIO, "floor: OpenGL reported an error at set-up");
}

static void floor_close(floor_gl *f)
{
    if (f->ctx) OSMesaDestroyContext(f->ctx);
    if (f->img != f->ss) free(f->img);
    free(f->ss);
}

/* The lights and materials are render/scene.c's own (rd_lights, rd_material). */
/* A body at its geometric pose: a box (the bus, in foil when it is no plate
 * or rod) or a sphere (the tug, bare metal). */
static void floor_body(floor_gl *f, const fx_body *b)
{
    static const float foil[3] = {0.85f, 0.66f, 0.28f}, metal[3] = {0.72f, 0.74f, 0.78f};
    static const double org[3] = {0, 0, 0};
    double c[3], R[9];
    fx_body_point_w(b, org, c);
    fx_body_rot(b, R);
    GLdouble M[16] = {R[0], R[3], R[6], 0, R[1], R[4], R[7], 0, R[2], R[5], R[8], 0, c[0], c[1], c[2], 1};
    const double *d = b->dims;
    glPushMatrix();
    glMultMatrixd(M);
    if (b->shape == FX_SHAPE_BOX) {
        double lo = fmin(d[0], fmin(d[1], d[2])), hi = fmax(d[0], fmax(d[1], d[2]));
        rd_material(lo > 0.2 * hi ? foil : metal, lo > 0.2 * hi ? foil : metal, lo > 0.2 * hi ? 20 : 60);
        glScaled(0.5 * d[0], 0.5 * d[1], 0.5 * d[2]);
        glNormalPointer(GL_FLOAT, 6 * sizeof(GLfloat), f->box[0][0]);
        glVertexPointer(3, GL_FLOAT, 6 * sizeof(GLfloat), f->box[0][1]);
        glDrawArrays(GL_QUADS, 0, 24);
    } else if (b->shape == FX_SHAPE_SPHERE) {
        rd_material(metal, metal, 60);
        glScaled(d[0], d[0], d[0]);
        glNormalPointer(GL_FLOAT, 0, f->sph);
        glVertexPointer(3, GL_FLOAT, 0, f->sph);
        for (int i = 0; i < RD_SPH_LAT; i++) glDrawArrays(GL_TRIANGLE_STRIP, i * 2 * (RD_SPH_LON + 1), 2 * (RD_SPH_LON + 1));
    } else {
        f->skipped++;
    }
    glPopMatrix();
}

/* A panel: the strip's rows with the deflection (what is off the root
 * tangent of the centre line) drawn x deflection_scale, as render/scene.c's
 * exaggerate, and one lit triangle strip with its normals. */
static void floor_strip(void *ctx, const double *a, const double *b, int n)
{
    static const float cell[3] = {0.16f, 0.26f, 0.62f}, back[3] = {0.42f, 0.44f, 0.5f};
    floor_gl *f = ctx;
    enum { NMAX = 256 };
    if (n < 2 || n > NMAX) { f->skipped++; return; }
    double A[NMAX][3], B[NMAX][3], C[NMAX][3], t[3];
    for (int k = 0; k < n; k++)
        for (int j = 0; j < 3; j++) C[k][j] = 0.5 * (a[3 * k + j] + b[3 * k + j]);
    if (n >= 3)
        for (int j = 0; j < 3; j++) t[j] = -3 * C[0][j] + 4 * C[1][j] - C[2][j];
    else
        fx_v3_sub(t, C[1], C[0]);
    double l = fx_v3_norm(t);
    if (l > 0) fx_v3_scale(t, t, 1.0 / l);
    double c0[3];
    fx_v3_copy(c0, C[0]);
    for (int k = 0; k < n; k++) {
        double r[3];
        fx_v3_sub(r, C[k], c0);
        fx_v3_axpy(r, -fx_v3_dot(r, t), t);
        fx_v3_scale(r, r, f->deflection_scale - 1);
        for (int j = 0; j < 3; j++) {
            A[k][j] = a[3 * k + j] + r[j];
            B[k][j] = b[3 * k + j] + r[j];
            C[k][j] += r[j];
        }
    }
    rd_material(cell, back, 40);
    glBegin(GL_TRIANGLE_STRIP);
    for (int k = 0; k < n; k++) {
        double tv[3], wv[3], nv[3];
        fx_v3_sub(tv, C[k < n - 1 ? k + 1 : n - 1], C[k > 0 ? k - 1 : 0]);
        fx_v3_sub(wv, A[k], B[k]);
        fx_v3_cross(nv, tv, wv);
        glNormal3dv(nv);
        glVertex3dv(A[k]);
        glVertex3dv(B[k]);
    }
    glEnd();
}

static void floor_polyline(void *ctx, const double *p, int n, double value)
{
    (void)ctx;
    float rgb[3] = {0.7f, 0.7f, 0.7f};
    if (isfinite(value)) rd_tension_rgb(value / 40.0, rgb); /* render.tension_scale's default */
    glDisable(GL_LIGHTING);
    glColor3fv(rgb);
    glBegin(GL_LINE_STRIP);
    for (int i = 0; i < n; i++) glVertex3dv(p + 3 * i);
    glEnd();
    glEnable(GL_LIGHTING);
}

static void floor_mesh(void *ctx, const double *p, int nx, int ny)
{
    (void)p; (void)nx; (void)ny;
    ((floor_gl *)ctx)->skipped++; /* no membrane in the tow */
}

/* The scene in viewport (x, y, w, h) (GL origin, bottom left), cleared to
 * bg, seen through view v. */
static void floor_scene(floor_gl *f, const fx_world *w, const rd_view *v, const int vp[4], const float bg[3])
{
    glViewport(vp[0], vp[1], vp[2], vp[3]);
    if (f->fill) { /* the clear colour's bytes as glClear stores them (floor_open), depth 1 */
        static const GLfloat far = 1;
        const unsigned char *b = vp[0] == 0 && vp[1] == 0 ? f->bg[0] : f->bg[1];
        glClearTexSubImage(f->tex[0], 0, vp[0], vp[1], 0, vp[2], vp[3], 1, GL_RGBA, GL_UNSIGNED_BYTE, b);
        glClearTexSubImage(f->tex[1], 0, vp[0], vp[1], 0, vp[2], vp[3], 1, GL_DEPTH_COMPONENT, GL_FLOAT, &far);
    } else {
        glScissor(vp[0], vp[1], vp[2], vp[3]);
        glEnable(GL_SCISSOR_TEST);
        glClearColor(bg[0], bg[1], bg[2], 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
    }
    rd_lights();
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(v->P);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(v->V);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    for (int i = 0; i < w->nbodies; i++) floor_body(f, w->bodies[i]);
    fx_draw out = {.ctx = f, .polyline = floor_polyline, .strip = floor_strip, .mesh = floor_mesh};
    fx_world_draw(w, &out);
}

/* libpng straight: RGB from the RGBA read-back, bottom row first in memory. */
static int floor_png(const char *path, const unsigned char *img, fx_err *err)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return fx_errf(err, FX_EIO, "%s: cannot write", path);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : NULL);
        fclose(fp);
        return fx_errf(err, FX_EIO, "%s: libpng failed", path);
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, W, H, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_write_info(png, info);
    png_set_filler(png, 0, PNG_FILLER_AFTER);
    for (int y = 0; y < H; y++) png_write_row(png, img + (size_t)(H - 1 - y) * W * 4);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return fclose(fp) ? fx_errf(err, FX_EIO, "%s: write failed", path) : FX_OK;
}

/* The plain box filter, s = 2: each output channel the rounded mean of its 2x2 block. */
static void floor_box2(floor_gl *f)
{
    const size_t row = (size_t)W * 2 * 4;
    for (int y = 0; y < H; y++) {
        const unsigned char *r0 = f->ss + 2 * y * row, *r1 = r0 + row;
        unsigned char *o = f->img + (size_t)y * W * 4;
        for (int x = 0; x < W; x++)
            for (int k = 0; k < 4; k++)
                o[4 * x + k] = (unsigned char)((r0[8 * x + k] + r0[8 * x + 4 + k] + r1[8 * x + k] + r1[8 * x + 4 + k] + 2) >> 2);
    }
}

/* ---- the benchmark ---- */

/* per frame, s: flexode aa 2, aa 1 and aa 1 + msaa 4 (render, PNG); the floors (draw, read-back, PNG) */
enum { FX2_R, FX2_P, FX1_R, FX1_P, FXM_R, FXM_P, FL_D, FL_B, FL_P, FC_D, FC_B, FC_P, FS_D, FS_B, FS_P, FM_D, FM_B, FM_P,
       FF_D, FF_B, FF_P, NST };
static double T[NST][MAXF];
static double TS[3][4][MAXF]; /* flexode aa 2, aa 1, msaa: draw, read-back, downsample (+ resolve), text (fx_renderer_timing) */

/* The median of v[0..n), v left as it is. */
static double median(const double *v, int n)
{
    static double s[MAXF];
    memcpy(s, v, sizeof *v * n);
    return median_sort(s, n);
}
static double med_ms(int st, int n) { return 1e3 * median(T[st], n); }
static double med_sum_ms(int a, int b, int c, int n)
{
    static double s[MAXF];
    for (int i = 0; i < n; i++) s[i] = T[a][i] + T[b][i] + (c >= 0 ? T[c][i] : 0);
    return 1e3 * median_sort(s, n);
}

/* flexode's frame: what --frames does per frame (track, draw), then the PNG frames.c writes */
static int fx_frame(fx_renderer *r, const fx_tow *tow, unsigned char *img, const char *dir, int st, int i, fx_err *err)
{
    const int kind = (st - FX2_R) / 2; /* 0 aa 2, 1 aa 1, 2 msaa */
    char line[64], path[512];
    snprintf(line, sizeof line, "t = %6.2f s   case 2   bench", tow->w->t);
    const char *lines[1] = {line};
    const fx_render_opts *o = fx_renderer_opts(r);
    double t0 = cpu_now();
    fx_renderer_track(r, tow->w);
    int rc = fx_renderer_draw(r, tow->w, lines, 1, img, err);
    double t1 = cpu_now();
    if (o->msaa) snprintf(path, sizeof path, "%s/bench_floor_flexode_aa%d_msaa%d.png", dir, o->aa, o->msaa);
    else snprintf(path, sizeof path, "%s/bench_floor_flexode_aa%d.png", dir, o->aa);
    if (!rc) rc = fx_png_write(path, img, o->width, o->height, 1, FX_PNG_FILTER_SUB, err);
    T[st][i] = t1 - t0;
    T[st + 1][i] = cpu_now() - t1;
    fx_render_stages c = fx_renderer_timing(r).cpu;
    TS[kind][0][i] = c.draw; TS[kind][1][i] = c.readback; TS[kind][2][i] = c.aa; TS[kind][3][i] = c.overlay;
    return rc;
}

/* The floor's frame; with the close-up when r's frame had one (r: the aa 1 renderer, just drawn at this pose). */
static int floor_frame(floor_gl *f, const fx_renderer *r, const fx_world *w, int closeup, const char *dir, int st, int i,
                       long *fg, fx_err *err)
{
    static const float bg[3] = {0.035f, 0.045f, 0.09f}, bg_inset[3] = {0.05f, 0.06f, 0.1f};
    const int s = f->s, full[4] = {0, 0, W * s, H * s};
    char path[512];
    rd_view iv;
    int ivp[4];
    if (closeup && r->inset_on) { /* flexode's close-up camera of this pose, in the same viewport */
        rd_camera ic;
        const rd_view *v = &r->inset_view;
        if (!rd_inset_camera(r, w, &ic)) closeup = 0;
        rd_view_make(&iv, &ic, 0, 0, v->vw, v->vh);
        ivp[0] = s * v->vx; ivp[1] = s * (H - v->vy - v->vh); ivp[2] = s * v->vw; ivp[3] = s * v->vh;
    } else {
        closeup = 0;
    }
    double t0 = cpu_now();
    if (!OSMesaMakeCurrent(f->ctx, f->win, GL_UNSIGNED_BYTE, 4, 4)) return fx_errf(err, FX_EIO, "floor: OSMesaMakeCurrent failed");
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glLineWidth(2.0f * s); /* as flexode's, line widths scale with the supersampling */
    floor_scene(f, w, &r->view, full, bg);
    if (closeup) floor_scene(f, w, &iv, ivp, bg_inset);
    glFinish();
    double t1 = cpu_now();
    if (f->samples) { /* resolve: the samples' mean into the single-sample buffer, read from there */
        glBindFramebuffer(GL_READ_FRAMEBUFFER, f->fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, f->fbo_res);
        glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, f->fbo_res);
    }
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, W * s, H * s, GL_RGBA, GL_UNSIGNED_BYTE, f->ss);
    if (f->samples) glBindFramebuffer(GL_FRAMEBUFFER, f->fbo);
    if (s == 2) floor_box2(f);
    double t2 = cpu_now();
    char tag[16] = "";
    if (s == 2) snprintf(tag, sizeof tag, "_aa2");
    if (f->samples) snprintf(tag, sizeof tag, "_msaa%d", f->samples);
    if (f->fill) snprintf(tag, sizeof tag, "_filled");
    snprintf(path, sizeof path, "%s/bench_floor%s%s.png", dir, closeup ? "_closeup" : "", tag);
    int rc = floor_png(path, f->img, err);
    double t3 = cpu_now();
    T[st][i] = t1 - t0; T[st + 1][i] = t2 - t1; T[st + 2][i] = t3 - t2;
    if (glGetError() != GL_NO_ERROR && !rc) rc = fx_errf(err, FX_EIO, "floor: OpenGL reported an error");
    long n = 0; /* not all background: pixels of neither clear colour (outside the timing) */
    for (size_t p = 0; p < (size_t)W * H; p++) n += memcmp(f->img + 4 * p, f->bg[0], 3) && memcmp(f->img + 4 * p, f->bg[1], 3);
    *fg = n;
    return rc;
}

static double loadavg(void)
{
    double l = 0;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (fp) { if (fscanf(fp, "%lf", &l) != 1) l = 0; fclose(fp); }
    return l;
}

/* The kinds of frame: flexode aa 2, aa 1 and aa 1 + msaa 4; the floor, with
 * the close-up, with the close-up at 2x, and with the close-up at msaa 4. */
enum { K_FX2, K_FX1, K_FXM, K_FL, K_FC, K_FS, K_FM, K_FF, NK };

static void report(int n, double load0, const long fg[NK], int cam_differs, int skipped)
{
    const char *lp = getenv("LP_NUM_THREADS");
    double fl = med_sum_ms(FL_D, FL_B, FL_P, n), fc = med_sum_ms(FC_D, FC_B, FC_P, n), fs = med_sum_ms(FS_D, FS_B, FS_P, n),
           fm = med_sum_ms(FM_D, FM_B, FM_P, n), ff = med_sum_ms(FF_D, FF_B, FF_P, n);
    printf("ms of CPU per frame (process CPU time), median of %d poses of the tow (case 2, from t = 40 s, 1/25 s apart), "
           "640x480, the %d kinds interleaved pose by pose in one process; LP_NUM_THREADS=%s; load average %.2f at start, %.2f at end\n\n",
           n, NK, lp ? lp : "0 (the renderer's default)", load0, loadavg());
    printf("| frame | render | PNG L1 SUB | total | total / floor | / floor with close-up | / floor with close-up, 2x | / floor with close-up, msaa 4 |\n"
           "|---|---|---|---|---|---|---|---|\n");
    static const struct { const char *name, *aa; int r, p; } fx[3] = {
        {"flexode, aa 2 (default)", "downsample", FX2_R, FX2_P},
        {"flexode, aa 1", "downsample", FX1_R, FX1_P},
        {"flexode, aa 1, msaa 4", "resolve + copy", FXM_R, FXM_P}};
    for (int k = 0; k < 3; k++) {
        double t = med_sum_ms(fx[k].r, fx[k].p, -1, n);
        printf("| %s (draw %.2f + read-back %.2f + %s %.2f + text %.2f) | %.2f | %.2f | **%.2f** | **%.2f** | %.2f | %.2f | %.2f |\n",
               fx[k].name, 1e3 * median(TS[k][0], n), 1e3 * median(TS[k][1], n), fx[k].aa, 1e3 * median(TS[k][2], n),
               1e3 * median(TS[k][3], n), med_ms(fx[k].r, n), med_ms(fx[k].p, n), t, t / fl, t / fc, t / fs, t / fm);
    }
    static const struct { const char *name, *b; int d; } fk[5] = {
        {"floor", "read-back", FL_D}, {"floor with close-up", "read-back", FC_D},
        {"floor with close-up, 2x", "read-back + box filter", FS_D}, {"floor with close-up, msaa 4", "resolve + read-back", FM_D},
        {"floor, filled (glClearTexImage, not glClear)", "read-back", FF_D}};
    double tot[5] = {fl, fc, fs, fm, ff};
    for (int k = 0; k < 5; k++) {
        int d = fk[k].d;
        printf("| %s (draw %.2f + %s %.2f) | %.2f | %.2f | **%.2f** | %.2f | %.2f | %.2f | %.2f |\n", fk[k].name, med_ms(d, n), fk[k].b,
               med_ms(d + 1, n), med_sum_ms(d, d + 1, -1, n), med_ms(d + 2, n), tot[k], tot[k] / fl, tot[k] / fc, tot[k] / fs,
               tot[k] / fm);
    }
    printf("\nagainst the filled floor: flexode aa 2 %.2f, aa 1 %.2f, aa 1 + msaa 4 %.2f\n", med_sum_ms(FX2_R, FX2_P, -1, n) / ff,
           med_sum_ms(FX1_R, FX1_P, -1, n) / ff, med_sum_ms(FXM_R, FXM_P, -1, n) / ff);
    printf("\nrender: flexode's fx_renderer_track + fx_renderer_draw (draw, read-back, downsample or msaa resolve, text); the floor's draw + "
           "read-back (+ box filter at 2x, + resolve at msaa 4). Totals and ratios are medians of per-frame sums.\n");
    printf("floor read-back: at least %ld of %d pixels not background in every frame (%.1f %%); with the close-up %ld (%.1f %%), "
           "at 2x %ld (%.1f %%), at msaa 4 %ld (%.1f %%)\n",
           fg[K_FL], W * H, 100.0 * fg[K_FL] / (W * H), fg[K_FC], 100.0 * fg[K_FC] / (W * H), fg[K_FS], 100.0 * fg[K_FS] / (W * H),
           fg[K_FM], 100.0 * fg[K_FM] / (W * H));
    if (fg[K_FL] < W * H / 1000 || fg[K_FC] < W * H / 1000 || fg[K_FS] < W * H / 1000 || fg[K_FM] < W * H / 1000 ||
        fg[K_FF] < W * H / 1000)
        printf("WARNING: the floor's read-back is (almost) all background: the floor did not draw the scene\n");
    if (cam_differs) printf("WARNING: the flexode renderers framed %d poses differently (the floor takes aa 1's camera)\n", cam_differs);
    if (skipped) printf("WARNING: the floor skipped %d shapes or meshes it does not draw\n", skipped);
}

static int views_differ(const fx_renderer *a, const fx_renderer *b)
{
    return memcmp(a->view.V, b->view.V, sizeof a->view.V) || memcmp(a->view.P, b->view.P, sizeof a->view.P);
}

int main(int argc, char **argv)
{
    int n;
    const char *dir;
    parse_args(argc, argv, MAXF, &n, &dir);
    fx_err err = {{0}};
    dInitODE2(0);
    double load = loadavg();

    fx_tow tow;
    fx_config cfg = {0};
    static floor_gl fl, fl2, flm, flf; /* zero: floor_close is safe before floor_open */
    fx_renderer *r2 = NULL, *r1 = NULL, *rm = NULL;
    unsigned char *img = malloc((size_t)W * H * 4);
    long fg_min[NK] = {0, 0, 0, -1, -1, -1, -1, -1};
    int rc = build(&tow, &cfg, &err);
    if (rc) { fprintf(stderr, "bench-render-floor: %s\n", err.msg); return 1; }
    fx_render_opts o = fx_render_opts_default(); /* 640x480, aa 2: the defaults of --frames */
    if (!(r2 = fx_renderer_create(&o, &err))) { rc = FX_EIO; goto done; }
    o.aa = 1;
    if (!(r1 = fx_renderer_create(&o, &err))) { rc = FX_EIO; goto done; }
    o.msaa = 4; /* render.aa=1 render.msaa=4: llvmpipe's only sample count */
    if (!(rm = fx_renderer_create(&o, &err))) { rc = FX_EIO; goto done; }
    if ((rc = floor_open(&fl, 1, 0, &err)) || (rc = floor_open(&fl2, 2, 0, &err)) || (rc = floor_open(&flm, 1, 4, &err)) ||
        (rc = floor_open(&flf, 1, -1, &err)))
        goto done;
    fl.deflection_scale = fl2.deflection_scale = flm.deflection_scale = flf.deflection_scale = o.deflection_scale;
    if (!img) { rc = fx_errf(&err, FX_ENOMEM, "out of memory"); goto done; }
    if (tow.w->space && dSpaceGetNumGeoms(tow.w->space) > 0)
        fprintf(stderr, "bench-render-floor: warning: the world has collision geoms, which flexode draws and the floor does not\n");
    if ((rc = step_to(tow.w, 40.0, &err))) goto done;
    int cam_differs = 0;
    for (int i = 0; i < n && !rc; i++) {
        /* The order changes from pose to pose: the floors take the aa 1
         * renderer's cameras of the pose, so aa 1 goes first; the seven
         * other kinds follow in an order rotated by one every pose, so
         * each takes each place equally often. */
        static const int rest[NK - 1] = {K_FX2, K_FL, K_FXM, K_FC, K_FF, K_FS, K_FM};
        int seq[NK];
        seq[0] = K_FX1;
        for (int k = 0; k < NK - 1; k++) seq[1 + k] = rest[(k + i) % (NK - 1)];
        for (int k = 0; k < NK && !rc; k++) {
            long fg = 0;
            switch (seq[k]) {
            case K_FX2: rc = fx_frame(r2, &tow, img, dir, FX2_R, i, &err); break;
            case K_FX1: rc = fx_frame(r1, &tow, img, dir, FX1_R, i, &err); break;
            case K_FXM: rc = fx_frame(rm, &tow, img, dir, FXM_R, i, &err); break;
            case K_FL: rc = floor_frame(&fl, r1, tow.w, 0, dir, FL_D, i, &fg, &err); break;
            case K_FC: rc = floor_frame(&fl, r1, tow.w, 1, dir, FC_D, i, &fg, &err); break;
            case K_FS: rc = floor_frame(&fl2, r1, tow.w, 1, dir, FS_D, i, &fg, &err); break;
            case K_FM: rc = floor_frame(&flm, r1, tow.w, 1, dir, FM_D, i, &fg, &err); break;
            default: rc = floor_frame(&flf, r1, tow.w, 0, dir, FF_D, i, &fg, &err); break;
            }
            if (seq[k] >= K_FL && (fg_min[seq[k]] < 0 || fg < fg_min[seq[k]])) fg_min[seq[k]] = fg;
        }
        /* the renderers framed the pose alike (the floors' camera is aa 1's) */
        cam_differs += views_differ(r1, r2) || views_differ(r1, rm);
        if (!rc) rc = step_to(tow.w, tow.w->t + 0.04, &err);
    }
    if (!rc) {
        report(n, load, fg_min, cam_differs, fl.skipped + fl2.skipped + flm.skipped + flf.skipped);
        GLint ms = 0;
        OSMesaMakeCurrent(flm.ctx, flm.win, GL_UNSIGNED_BYTE, 4, 4);
        glGetIntegerv(GL_MAX_SAMPLES, &ms);
        printf("GL_RENDERER %s, GL_VERSION %s, GL_MAX_SAMPLES %d\n", (const char *)glGetString(GL_RENDERER),
               (const char *)glGetString(GL_VERSION), (int)ms);
    }
done:
    if (rc) fprintf(stderr, "bench-render-floor: %s\n", err.msg);
    free(img);
    floor_close(&fl);
    floor_close(&fl2);
    floor_close(&flm);
    floor_close(&flf);
    fx_renderer_destroy(r1);
    fx_renderer_destroy(r2);
    fx_renderer_destroy(rm);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    dCloseODE();
    return rc ? 1 : 0;
}
