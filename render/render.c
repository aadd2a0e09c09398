/* render/render.c — placeholder until the OSMesa renderer lands: --frames
 * reports that frames are not available in this build. */
#include "render.h"

fx_frames *fx_frames_open(const char *out_dir, const fx_cli *cli, const fx_config *cfg, fx_err *err)
{
    (void)out_dir; (void)cli; (void)cfg;
    fx_errf(err, FX_EINPUT, "--frames: the renderer is not built in this version");
    return NULL;
}

int fx_frames_write(fx_frames *f, const fx_world *w, const char *const *lines, int nlines, fx_err *err)
{
    (void)f; (void)w; (void)lines; (void)nlines;
    return fx_errf(err, FX_EINPUT, "--frames: the renderer is not built in this version");
}

int fx_frames_close(fx_frames *f, int video, int quiet, fx_err *err)
{
    (void)f; (void)video; (void)quiet; (void)err;
    return FX_OK;
}
