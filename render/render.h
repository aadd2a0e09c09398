/* render/render.h — offscreen OpenGL (OSMesa) frames of a world, as PNG.
 * render/ reads a world, never steps it. A scenario opens a frame series on its
 * output directory when the user asks for --frames, writes one frame per
 * frame_dt with a few lines of on-frame text, and closes it (assembling
 * video.mp4 with ffmpeg on --video).
 *
 * Two levels:
 *  - fx_frames_*: what scenarios call (keys, numbering, writer thread, video);
 *  - fx_renderer_*: one frame of a world into an RGBA buffer with explicit
 *    options and camera (tests, the benchmark, golden frames).
 * The renderer owns one OSMesa context and everything it caches (font, trails,
 * the auto camera's smoothed state); nothing is global except the llvmpipe
 * environment pinned before the first context (see fx_renderer_create). */
#ifndef FX_RENDER_H
#define FX_RENDER_H

#include "cli.h"
#include "config.h"
#include "png_io.h"
#include "world.h"

/* The render.* keys every scenario with frames includes in its key table;
 * FX_RENDER_KEYS_VIEW lets a scenario choose its own default view (the
 * eye and target, "x,y,z" strings: also the auto camera's direction). */
#define FX_RENDER_KEYS FX_RENDER_KEYS_VIEW("30,-60,25", "25,0,0")
#define FX_RENDER_KEYS_VIEW(eye, target)                                                                \
    {"render.camera", FX_T_STRING, "auto", 0, 0, 0, "auto|fixed|follow", "",                           \
     "auto frames every body, looking along render.target -> render.eye; fixed uses render.eye/target; " \
     "follow keeps render.eye offset from render.follow"},                                              \
    {"render.eye", FX_T_VEC3, eye, 0, 0, 0, NULL, "m", "camera position (fixed) or offset (follow)"},   \
    {"render.target", FX_T_VEC3, target, 0, 0, 0, NULL, "m", "point the fixed camera looks at"},       \
    {"render.follow", FX_T_STRING, "debris", 0, 0, 0, NULL, "", "body the follow camera tracks"},        \
    {"render.aa", FX_T_INT, "2", 0, 1, 4, NULL, "", "supersampling factor per axis (1 = off)"},          \
    {"render.deflection_scale", FX_T_DOUBLE, "50", FX_P_POS, 0, 0, NULL, "",                           \
     "panel deflection drawn this many times larger (printed on the frame)"},                           \
    {"render.tension_scale", FX_T_DOUBLE, "40", FX_P_POS, 0, 0, NULL, "N", "tether tension at the red end of its colour map"}, \
    {"render.thrust_scale", FX_T_DOUBLE, "0", FX_P_NONNEG, 0, 0, NULL, "m/N",                            \
     "plume length per newton of thrust; 0 = auto: 4 body radii at the largest thrust seen"},            \
    {"render.trail", FX_T_DOUBLE, "20", FX_P_NONNEG, 0, 0, NULL, "s", "trajectory trail length (0 = none)"}, \
    {"render.inset", FX_T_INT, "1", 0, 0, 1, NULL, "", "close-up of render.follow in a corner (0 = off)"}, \
    {"render.png_level", FX_T_INT, "1", 0, 0, 9, NULL, "", "zlib level of the PNG frames (bench/render: 1 is 3x faster than 6)"}

/* ---- frame series (scenarios) ---- */
typedef struct fx_frames fx_frames;

/* Reads the render.* keys and cli->width/height/fps; creates out_dir/frames/. */
fx_frames *fx_frames_open(const char *out_dir, const fx_cli *cli, const fx_config *cfg, fx_err *err);
/* Checks the render.* keys against the world (a render.follow body that is
 * not there, when the follow camera or an explicit render.follow needs it):
 * FX_EINPUT naming the key. Call before the output directory is prepared, so
 * bad input leaves nothing behind. */
int fx_frames_check(const fx_config *cfg, const fx_cli *cli, const fx_world *w, fx_err *err);
/* Renders w to frames/frame_%06d.png (numbered from 0) with nlines of text.
 * The PNG is encoded by a writer thread; an error it met is returned here. */
int fx_frames_write(fx_frames *f, const fx_world *w, const char *const *lines, int nlines, fx_err *err);
/* Finishes pending writes; with video != 0 runs ffmpeg (a clear message on
 * stderr when it is not installed; not an error). Frees f. */
int fx_frames_close(fx_frames *f, int video, int quiet, fx_err *err);

/* ---- one frame at a time (tests, bench) ---- */
enum { FX_CAM_AUTO = 0, FX_CAM_FIXED, FX_CAM_FOLLOW };

typedef struct fx_render_opts {
    int width, height;        /* px, output image */
    int aa;                   /* supersampling factor per axis, 1..4 */
    /* bench and tests only, no render.* key: multisampling, samples per pixel
     * of the (supersampled) buffer, 0 = off. On Debian 12's llvmpipe (4
     * samples only) aa 1 + msaa 4 costs more than aa 2 for a picture of the
     * same quality (bench-render-floor, docs/render.md). */
    int msaa;
    int camera;               /* FX_CAM_* */
    double eye[3], target[3]; /* m, world; eye is an offset for follow, a direction for auto */
    char follow[32];          /* body name for follow (and the inset) */
    double fov_deg;           /* vertical field of view */
    double deflection_scale;  /* panels (fx_draw strips) drawn with deflection x this */
    double tension_scale;     /* N, red end of the tether colour map */
    double thrust_scale;      /* m/N, plume length; 0: 4 radii of the thruster's body at the largest thrust seen */
    double trail_s;           /* s, trail length (0: none) */
    int inset;                /* 1: close-up of the follow body in a corner */
    int text;                 /* 1: text, scale bar, legend (0: scene only) */
    const char *font;         /* TTF path; NULL: DejaVu Sans from fonts-dejavu-core */
    /* test-only: drawn tip deflection added to every panel (m, after scaling,
     * along the panel normal, static tip-load shape) so a test can check that
     * a few centimetres of bending change the image */
    double test_tip_extra;
} fx_render_opts;

/* 640x480, aa 2, auto camera, the FX_RENDER_KEYS defaults. */
fx_render_opts fx_render_opts_default(void);
/* Fills o from the render.* keys and the --size of cli (cli may be NULL). */
int fx_render_opts_from_config(fx_render_opts *o, const fx_config *cfg, const fx_cli *cli, fx_err *err);

/* Seconds spent in each stage of the last fx_renderer_draw: wall time, and
 * the process's CPU time (llvmpipe's rasterizer thread included; the cost
 * when other processes share the cores, but it counts every thread of the
 * process, so it means the stage only when nothing else runs: the benchmark). */
typedef struct fx_render_stages {
    double draw;     /* GL commands and rasterization (glFinish) */
    double readback; /* glReadPixels of the supersampled image */
    double aa;       /* box downsample to the output size (+ the msaa resolve) */
    double overlay;  /* text, scale bar, legend */
} fx_render_stages;
typedef struct fx_render_timing {
    fx_render_stages wall, cpu;
} fx_render_timing;

typedef struct fx_renderer fx_renderer;

/* Creates the OSMesa context. Before the first context of the process it sets
 * LP_NUM_THREADS=0 (unless the user set it): llvmpipe then rasterizes on the
 * calling thread and starts no threads of its own, which leaves the second
 * core to the PNG writer. (Frames are byte-identical whatever the thread
 * count or vector width: tests/image/golden.sh.) FX_EINPUT when the size times aa exceeds
 * what the rasterizer supports, naming render.aa. */
fx_renderer *fx_renderer_create(const fx_render_opts *o, fx_err *err);
void fx_renderer_destroy(fx_renderer *r);
/* Records the bodies' positions for the trails and moves the auto camera
 * (smoothly, by the world's time since the last call). Call once per frame. */
void fx_renderer_track(fx_renderer *r, const fx_world *w);
/* Draws w with nlines of text into rgba (width*height*4 bytes, top row first). */
int fx_renderer_draw(fx_renderer *r, const fx_world *w, const char *const *lines, int nlines, unsigned char *rgba,
                     fx_err *err);
fx_render_timing fx_renderer_timing(const fx_renderer *r);
/* The options in force (font path resolved). */
const fx_render_opts *fx_renderer_opts(const fx_renderer *r);

#endif
