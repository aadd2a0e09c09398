/* engine/png_io.h — PNG in and out with libpng, apart from the renderer so
 * the plots and the tools (flexode-imgdiff) use it without an OpenGL context. */
#ifndef FX_PNG_IO_H
#define FX_PNG_IO_H

#include "fx.h"

/* Writes an RGBA image (top row first) as an 8-bit RGB PNG at zlib level
 * 0..9 with the given row filters (FX_PNG_FILTER_* mask; DEFAULT: libpng's choice), via path.tmp renamed into
 * place, so a frame is either whole or absent. FX_EIO naming the file. */
/* the values are libpng's PNG_FILTER_* masks (png.h stays out of this header) */
enum { FX_PNG_FILTER_DEFAULT = 0, FX_PNG_FILTER_NONE = 0x08, FX_PNG_FILTER_SUB = 0x10, FX_PNG_FILTER_UP = 0x20,
       FX_PNG_FILTER_PAETH = 0x80, FX_PNG_FILTER_ALL = 0xf8 };
int fx_png_write(const char *path, const unsigned char *rgba, int w, int h, int level, int filter, fx_err *err);
/* The same for an image of 32-bit pixels 0x00RRGGBB in the machine's byte
 * order, rows stride bytes apart (cairo's CAIRO_FORMAT_RGB24: the plots). */
int fx_png_write_xrgb(const char *path, const unsigned char *xrgb, int w, int h, int stride, int level, int filter,
                      fx_err *err);
/* Reads any PNG as 8-bit RGBA, top row first (*rgba malloc'd; free it).
 * FX_EINPUT with one line naming the file and the reason. */
int fx_png_read(const char *path, unsigned char **rgba, int *w, int *h, fx_err *err);

#endif
