/* render/downsample.c — the antialiasing filter: the supersampled GL image
 * (bottom row first) to the output image (top row first). Built with -O3
 * (render/CMakeLists.txt) so GCC vectorizes the aa = 2 loop: 4x faster. */
#include <stdint.h>
#include <string.h>

#include "render_int.h"

/* Box filter aa x aa -> 1, reading the GL image bottom row first so the
 * output is top row first. Alpha needs no care: drawing never writes it
 * (glColorMask), so it stays opaque. aa = 2 (the default) has its own loop
 * that the compiler vectorizes; other factors round the mean with a
 * fixed-point reciprocal (exact for sums below 2^24 / n), since an integer
 * division per channel cost more than the rest of the filter (bench/render). */
static void down2(const unsigned char *restrict r0, const unsigned char *restrict r1, unsigned char *restrict o, int w)
{
    for (int x = 0; x < 4 * w; x += 4, r0 += 8, r1 += 8)
        for (int k = 0; k < 4; k++) o[x + k] = (unsigned char)((r0[k] + r0[4 + k] + r1[k] + r1[4 + k] + 2) >> 2);
}

static void down_n(const fx_renderer *r, int y, unsigned char *o)
{
    enum { RUN = 64 };
    const int a = r->o.aa, W = r->o.width, n = a * a;
    const uint32_t m = ((1u << 24) + n - 1) / n, half = (uint32_t)n / 2;
    uint32_t acc[4 * RUN];
    for (int x0 = 0; x0 < W; x0 += RUN) {
        int nx = W - x0 < RUN ? W - x0 : RUN;
        memset(acc, 0, sizeof acc);
        for (int j = 0; j < a; j++) {
            const unsigned char *s = r->ss + ((size_t)(r->sh - 1 - (y * a + j)) * r->sw + (size_t)x0 * a) * 4;
            for (int x = 0; x < nx; x++)
                for (int i = 0; i < a; i++, s += 4)
                    for (int k = 0; k < 4; k++) acc[4 * x + k] += s[k];
        }
        for (int x = 0; x < 4 * nx; x++) o[4 * x0 + x] = (unsigned char)(((acc[x] + half) * m) >> 24);
    }
}

void rd_downsample(const fx_renderer *r, unsigned char *out)
{
    const int a = r->o.aa, W = r->o.width, H = r->o.height;
    const size_t row = (size_t)r->sw * 4;
    for (int y = 0; y < H; y++) {
        unsigned char *o = out + (size_t)y * W * 4;
        const unsigned char *s = r->ss + (size_t)(r->sh - 1 - y * a) * row; /* top of the output row's block */
        if (a == 1) memcpy(o, s, row);
        else if (a == 2) down2(s, s - row, o, W);
        else down_n(r, y, o);
    }
}

