/* render/render_int.h — what the render/ files share and nobody else sees:
 * the renderer's state, the camera, the font, and the stage functions.
 * Every function takes the renderer (or a piece of it): no globals. */
#ifndef FX_RENDER_INT_H
#define FX_RENDER_INT_H

#define GL_GLEXT_PROTOTYPES 1 /* FBOs: libOSMesa exports the GL 3.0 entry points */
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include "membrane.h"
#include "render.h"

/* A camera: where it is, what it looks at, and the world "up". */
typedef struct rd_camera {
    double eye[3], target[3], up[3];
    double fov_deg;
    double znear, zfar; /* m */
    double shift_y;     /* where the target lands on screen, NDC (0: centre, 1: top edge) */
} rd_camera;

/* Column-major 4x4 view and projection (for glLoadMatrixd and for projecting
 * label positions on the CPU). */
typedef struct rd_view {
    double V[16], P[16];
    int vx, vy, vw, vh; /* viewport in output pixels, origin top-left */
} rd_view;

/* Recent positions of one body (a ring of samples, oldest dropped by time). */
enum { RD_TRAIL_CAP = 400 };
typedef struct rd_trail {
    double t[RD_TRAIL_CAP];
    double p[RD_TRAIL_CAP][3];
    int head, n; /* next slot, samples held */
} rd_trail;

typedef struct rd_glyph {
    unsigned char *bits; /* coverage, w*h */
    int w, h, left, top, adv;
} rd_glyph;

typedef struct rd_font {
    FT_Library lib;
    FT_Face face;
    int px;              /* pixel size */
    int ascent, line;    /* px */
    rd_glyph g[95];      /* ASCII 32..126 */
} rd_font;

/* Scene bounds collected from bodies and element geometry. */
typedef struct rd_bounds {
    double lo[3], hi[3];
    int n;
} rd_bounds;

/* The scene's and the close-up's backgrounds (glClearColor arguments). */
#define RD_BG 0.035f, 0.045f, 0.09f, 1
#define RD_INSET_BG 0.05f, 0.06f, 0.1f, 1

/* Unit sphere, lat-long, as a triangle-strip list (positions = normals). */
enum { RD_SPH_LAT = 16, RD_SPH_LON = 32 };

struct fx_renderer {
    fx_render_opts o;
    char follow[32], font_path[256];
    OSMesaContext ctx;
    unsigned char dummy[4 * 4 * 4]; /* OSMesa wants a window buffer; we draw into an FBO */
    GLuint fbo, rb_color, rb_depth;
    GLuint tex_color, tex_depth; /* without msaa the FBO's attachments are textures, cleared by memory fills (glClearTexImage) */
    unsigned char bg[4], inset_bg[4]; /* the backgrounds (scene, close-up) as glClear writes them (read back once) */
    GLuint fbo_res, rb_res;  /* msaa: the single-sample buffer the samples are resolved into */
    int sw, sh;              /* supersampled size */
    int pack_invert;         /* GL_MESA_pack_invert: at aa 1 glReadPixels writes the image top row first itself */
    unsigned char *ss;       /* sw*sh*4 read-back, bottom row first */
    rd_font font;
    rd_trail *trails; int ntrails;
    /* auto camera state: smoothed scene box, world time of the last track */
    rd_bounds auto_box;
    double auto_t;
    int auto_init;
    double inset_reach;      /* m, largest reach of the close-up's body seen by track */
    double inset_dir[3];     /* close-up view direction at the last track (0: none yet) */
    double thrust_ref;       /* N, largest thrust seen by track (the auto plume scale) */
    float sphere[RD_SPH_LAT][RD_SPH_LON + 1][2][3];
    /* per draw: what the overlay needs */
    rd_camera cam;
    rd_view view, inset_view;
    int inset_on;
    double max_tension;      /* N, largest tension drawn this frame (NaN: no tether) */
    int nstrips;             /* panels drawn this frame (the deflection note only with panels) */
    fx_render_timing timing;
};

/* camera.c */
void rd_bounds_reset(rd_bounds *b);
void rd_bounds_add(rd_bounds *b, const double p[3], double r);
void rd_world_bounds(const fx_world *w, rd_bounds *b);
/* band: the rows [top, bottom) (fractions of the height) the auto camera
 * fits the scene into, clear of the text and the close-up. */
int rd_main_camera(fx_renderer *r, const fx_world *w, const double band[2], rd_camera *c, fx_err *err);
int rd_inset_camera(const fx_renderer *r, const fx_world *w, rd_camera *c);
/* How far the body and its appendages extend from its geometric origin c. */
double rd_inset_reach(const fx_world *w, const fx_body *b, double c[3]);
void rd_inset_dir(const fx_renderer *r, const fx_world *w, const double prev[3], double dir[3]);
void rd_view_make(rd_view *v, const rd_camera *c, int x, int y, int w, int h);
/* Projects a world point to output pixels (top-left origin); 0 when behind the eye. */
int rd_project(const rd_view *v, const double p[3], double *px, double *py);
/* Radius of the sphere about the geometric origin that holds the body's shape, m. */
double rd_body_extent(const fx_body *b);

/* scene.c */
/* The scene's two lights (fixed to the camera) and a material (front and
 * back colour, shininess): the renderer's GL state, shared with bench/render's floor. */
void rd_lights(void);
void rd_material(const float front[3], const float back[3], float shininess);
void rd_scene_init(fx_renderer *r);
void rd_draw_world(fx_renderer *r, const fx_world *w, const rd_camera *c, int aa_lines);
void rd_draw_axes(const fx_renderer *r, const rd_camera *c, int px, int py, int size);
void rd_trails_track(fx_renderer *r, const fx_world *w);

/* downsample.c: the box filter, r->ss -> out (width*height*4, top row first) */
void rd_downsample(const fx_renderer *r, unsigned char *out);

/* text.c */
int rd_font_open(rd_font *f, const char *path, int px, fx_err *err);
void rd_font_close(rd_font *f);
int rd_text_width(const rd_font *f, const char *s);
void rd_text(const rd_font *f, unsigned char *img, int w, int h, int x, int y, const char *s, const unsigned char rgb[3]);
void rd_fill(unsigned char *img, int w, int h, int x0, int y0, int x1, int y1, const unsigned char rgb[3], int alpha);
void rd_overlay(fx_renderer *r, const fx_world *w, unsigned char *img, const char *const *lines, int nlines);

/* Where the axes triad sits (output pixels, top-left origin): centre, half size. */
static inline void rd_axes_layout(const fx_renderer *r, int *cx, int *cy, int *half)
{
    *half = r->o.height / 14;
    *cx = r->font.px + *half;
    *cy = r->o.height - 2 * r->font.px - 2 * *half;
}

/* colour map shared by the tether and its legend: 0 .. 1 -> blue .. red */
void rd_tension_rgb(double u, float rgb[3]);

#endif
