/* render/render.h — offscreen OpenGL (OSMesa) frames of a world, as PNG.
 * render/ reads a world, never steps it. A scenario opens a frame series on its
 * output directory when the user asks for --frames, writes one frame per
 * frame_dt with a few lines of on-frame text, and closes it (assembling
 * video.mp4 with ffmpeg on --video). */
#ifndef FX_RENDER_H
#define FX_RENDER_H

#include "cli.h"
#include "config.h"
#include "world.h"

/* The render.* keys every scenario with frames includes in its key table. */
#define FX_RENDER_KEYS                                                                                  \
    {"render.camera", FX_T_STRING, "auto", 0, 0, 0, "auto|fixed|follow", "",                           \
     "auto frames every body; fixed uses render.eye/target; follow keeps render.eye offset from render.follow"}, \
    {"render.eye", FX_T_VEC3, "30,-60,25", 0, 0, 0, NULL, "m", "camera position (fixed) or offset (follow)"}, \
    {"render.target", FX_T_VEC3, "25,0,0", 0, 0, 0, NULL, "m", "point the fixed camera looks at"},     \
    {"render.follow", FX_T_STRING, "debris", 0, 0, 0, NULL, "", "body the follow camera tracks"},        \
    {"render.aa", FX_T_INT, "2", 0, 1, 4, NULL, "", "supersampling factor per axis (1 = off)"}

typedef struct fx_frames fx_frames;

/* Reads the render.* keys and cli->width/height/fps; creates out_dir/frames/. */
fx_frames *fx_frames_open(const char *out_dir, const fx_cli *cli, const fx_config *cfg, fx_err *err);
/* Renders w to frames/frame_%06d.png (numbered from 0) with nlines of text. */
int fx_frames_write(fx_frames *f, const fx_world *w, const char *const *lines, int nlines, fx_err *err);
/* Finishes pending writes; with video != 0 runs ffmpeg (a clear message on
 * stderr when it is not installed; not an error). Frees f. */
int fx_frames_close(fx_frames *f, int video, int quiet, fx_err *err);

#endif
