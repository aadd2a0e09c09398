/* tests/fuzz/fuzz_png.c — libFuzzer harness for flexode-imgdiff's PNG reader
 * (engine/png_io.c fx_png_read): any bytes give either an error naming the
 * file or an RGBA image of the size it reports (every byte readable). */
#include "fuzz_util.h"
#include "png_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    unsigned char *rgba = NULL;
    int w = 0, h = 0;
    fx_err err = {{0}};
    const char *path = fuzz_file(data, n, ".png");
    int rc = fx_png_read(path, &rgba, &w, &h, &err);
    if (rc == FX_OK) {
        FUZZ_CHECK(rgba && w > 0 && h > 0);
        unsigned sum = 0;
        for (size_t i = 0; i < (size_t)w * h * 4; i++) sum += rgba[i]; /* ASan: the whole buffer is there */
        (void)sum;
        free(rgba);
    } else {
        FUZZ_CHECK(!rgba);
        FUZZ_CHECK(strstr(err.msg, path));
    }
    return 0;
}
