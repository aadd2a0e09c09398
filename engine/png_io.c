/* engine/png_io.c — libpng writer (row by row, no copy of the image) and a
 * reader through libpng's simplified API (any colour type -> RGBA). */
#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "png_io.h"

/* libpng's error pointer: the file and the errno of the failed write. */
typedef struct png_ctx {
    fx_err *err;
    const char *path;
} png_ctx;

static void png_fail(png_structp png, png_const_charp msg)
{
    int e = errno; /* a short fwrite (full disk) leaves the reason here */
    png_ctx *c = png_get_error_ptr(png);
    if (e) fx_errf(c->err, FX_EIO, "%s: write failed (%s; libpng: %s)", c->path, strerror(e), msg);
    else fx_errf(c->err, FX_EIO, "%s: libpng: %s", c->path, msg);
    png_longjmp(png, 1);
}

static void png_warn(png_structp png, png_const_charp msg) { (void)png; (void)msg; }

/* The libpng part; setjmp lives here, with nothing after it that needs volatile.
 * xrgb = 0: rows of RGBA bytes; 1: rows of 32-bit 0x00RRGGBB words in the
 * machine's byte order (cairo's RGB24), stride bytes apart. */
static int encode(FILE *fp, png_ctx *ctx, const unsigned char *px, int w, int h, size_t stride, int xrgb, int level,
                  int filter, fx_err *err)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, png_fail, png_warn);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return fx_errf(err, FX_ENOMEM, "out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return FX_EIO;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, level);
    if (filter) png_set_filter(png, 0, filter & PNG_ALL_FILTERS);
    png_write_info(png, info);
    /* RGB in the file; in memory RGBA, or B G R x (x R G B on a big-endian machine) */
    const unsigned one = 1;
    int little = *(const unsigned char *)&one;
    if (xrgb && little) png_set_bgr(png);
    png_set_filler(png, 0, xrgb && !little ? PNG_FILLER_BEFORE : PNG_FILLER_AFTER);
    for (int y = 0; y < h; y++) png_write_row(png, px + (size_t)y * stride);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return FX_OK;
}

static int write_file(const char *path, const unsigned char *px, int w, int h, size_t stride, int xrgb, int level,
                      int filter, fx_err *err)
{
    char tmp[1024];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
        return fx_errf(err, FX_EIO, "%s: path too long", path);
    FILE *fp = fopen(tmp, "wb");
    if (!fp) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", tmp, strerror(errno));
    png_ctx ctx = {err, path};
    errno = 0;
    int rc = encode(fp, &ctx, px, w, h, stride, xrgb, level, filter, err);
    if (rc == FX_OK && (fflush(fp) != 0 || ferror(fp))) rc = fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno ? errno : EIO));
    if (fclose(fp) != 0 && rc == FX_OK) rc = fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno));
    if (rc == FX_OK && rename(tmp, path) != 0) rc = fx_errf(err, FX_EIO, "%s: cannot rename into place (%s)", path, strerror(errno));
    if (rc != FX_OK) remove(tmp);
    return rc;
}

int fx_png_write(const char *path, const unsigned char *rgba, int w, int h, int level, int filter, fx_err *err)
{
    return write_file(path, rgba, w, h, (size_t)w * 4, 0, level, filter, err);
}

int fx_png_write_xrgb(const char *path, const unsigned char *xrgb, int w, int h, int stride, int level, int filter,
                      fx_err *err)
{
    return write_file(path, xrgb, w, h, (size_t)stride, 1, level, filter, err);
}

int fx_png_read(const char *path, unsigned char **rgba, int *w, int *h, fx_err *err)
{
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    *rgba = NULL;
    if (!png_image_begin_read_from_file(&im, path))
        return fx_errf(err, FX_EINPUT, "%s: not a readable PNG (%s)", path, im.message);
    if ((unsigned long long)im.width * im.height > (1ull << 26)) { /* 64 Mpx: far beyond any frame (8192x8192) */
        png_image_free(&im);
        return fx_errf(err, FX_EINPUT, "%s: %ux%u pixels: too large (at most 67108864)", path, im.width, im.height);
    }
    im.format = PNG_FORMAT_RGBA;
    unsigned char *buf = malloc(PNG_IMAGE_SIZE(im));
    if (!buf) {
        png_image_free(&im);
        return fx_errf(err, FX_ENOMEM, "%s: out of memory", path);
    }
    if (!png_image_finish_read(&im, NULL, buf, 0, NULL)) {
        free(buf);
        return fx_errf(err, FX_EINPUT, "%s: corrupt PNG (%s)", path, im.message);
    }
    *rgba = buf;
    *w = (int)im.width;
    *h = (int)im.height;
    return FX_OK;
}
