/* tests/test_plot.c — engine/plot: a 2x2 figure is written with the right
 * size, is not blank and shows a dense series where it must; a bad path gives
 * FX_EIO naming the path; the same calls give the same bytes; bad input is
 * reported at save time and writes nothing. */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* mkdtemp, clock_gettime */
#endif
#include "check.h"
#include "plot.h"
#include "png_io.h"

#include <cairo.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define W 1200
#define H 800
#define NDENSE 200000

/* Under FX_SANITIZE: fontconfig keeps 288 bytes for the life of the process
 * that even cairo_debug_reset_static_data() does not release (a bare cairo
 * program that shows one string leaks the same); LeakSanitizer would blame
 * this test. Read by LSan only; unused otherwise. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

/* Panel 0: sin and cos, plus in green an oscillation of amplitude 0.5 and a
 * period of 40 samples, about ten periods per pixel column, which fills the
 * band |y| < 0.5 (test_envelope checks the decimation itself). */
static void panel_lines(fx_plot *p, double *x, double *y)
{
    for (int i = 0; i < NDENSE; i++) x[i] = 4 * PI * i / (NDENSE - 1);
    for (int i = 0; i < NDENSE; i++) y[i] = sin(x[i]);
    fx_plot_series(p, 0, x, y, NDENSE, "sin t", -1, FX_PLOT_SOLID);
    for (int i = 0; i < NDENSE; i++) y[i] = cos(x[i]);
    fx_plot_series(p, 0, x, y, NDENSE, "cos t", -1, FX_PLOT_DASHED);
    for (int i = 0; i < NDENSE; i++) y[i] = 0.5 * sin(2 * PI * i / 40.0);
    fx_plot_series(p, 0, x, y, NDENSE, "fast", 2, FX_PLOT_SOLID);
    fx_plot_hline(p, 0, 0.0, NULL);
    fx_plot_panel(p, 0, "Series (200k points each)", "t (s)", "y (m)");
}

/* Panel 1: power laws on log-log axes; the zero and negative points of the
 * second series must be skipped, not crash the axis. */
static void panel_loglog(fx_plot *p, double *x, double *y)
{
    int n = 200;
    for (int i = 0; i < n; i++) x[i] = pow(10.0, -2 + 5.0 * i / (n - 1));
    for (int i = 0; i < n; i++) y[i] = 1 / (x[i] * x[i]);
    fx_plot_series(p, 1, x, y, n, "x^-2", -1, FX_PLOT_SOLID);
    for (int i = 0; i < n; i++) y[i] = i % 50 == 7 ? (i % 2 ? 0.0 : -1.0) : 3 / x[i];
    fx_plot_series(p, 1, x, y, n, "3/x", -1, FX_PLOT_DOTS);
    fx_plot_logx(p, 1, 1);
    fx_plot_logy(p, 1, 1);
    fx_plot_panel(p, 1, "Log-log", "f (Hz)", "PSD");
}

/* Panel 2: a heat map with a NaN hole and the contour z = 0.5. */
static void panel_heat(fx_plot *p)
{
    enum { NX = 60, NY = 40 };
    double x[NX], y[NY], z[NX * NY];
    for (int i = 0; i < NX; i++) x[i] = 0.1 * i;
    for (int j = 0; j < NY; j++) y[j] = 10 + 0.5 * j;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) z[j * NX + i] = exp(-0.2 * (pow(x[i] - 3, 2) + 0.05 * pow(y[j] - 20, 2)));
    for (int j = 30; j < 34; j++)
        for (int i = 5; i < 10; i++) z[j * NX + i] = NAN;
    fx_plot_heatmap(p, 2, x, NX, y, NY, z, "peak ratio", 0.5);
    fx_plot_panel(p, 2, "Heat map, contour z = 0.5", "x (m)", "y (m)");
}

/* Panel 3: a histogram of a deterministic, roughly normal sample. */
static void panel_bars(fx_plot *p)
{
    double counts[30] = {0};
    unsigned s = 12345;
    for (int k = 0; k < 5000; k++) {
        double u = 0;
        for (int m = 0; m < 12; m++) {
            s = s * 1664525u + 1013904223u; /* Numerical Recipes LCG */
            u += (s >> 8) / 16777216.0;
        }
        int b = (int)((u - 6 + 3) / 6 * 30);
        if (b >= 0 && b < 30) counts[b]++;
    }
    fx_plot_bars(p, 3, -3, 3, counts, 30, "samples");
    fx_plot_vline(p, 3, 0.0, "mean");
    fx_plot_panel(p, 3, "Histogram", "z (-)", "count");
}

static fx_plot *build_figure(double *x, double *y)
{
    fx_plot *p = fx_plot_new(W, H, 2, 2);
    if (!p) return NULL;
    panel_lines(p, x, y);
    panel_loglog(p, x, y);
    panel_heat(p);
    panel_bars(p);
    return p;
}

static int pixel(cairo_surface_t *s, int x, int y, int rgb[3])
{
    const unsigned char *d = cairo_image_surface_get_data(s);
    unsigned v = *(const unsigned *)(d + (size_t)y * cairo_image_surface_get_stride(s) + 4 * (size_t)x);
    rgb[0] = (v >> 16) & 255;
    rgb[1] = (v >> 8) & 255;
    rgb[2] = v & 255;
    return rgb[0] == 255 && rgb[1] == 255 && rgb[2] == 255; /* white? */
}

static void check_png(const char *path)
{
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    int rgb[3], nonwhite = 0, band = 1;
    CHECK(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS, "%s: %s", path, cairo_status_to_string(cairo_surface_status(s)));
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return;
    CHECK(cairo_image_surface_get_width(s) == W && cairo_image_surface_get_height(s) == H, "size %dx%d, want %dx%d",
          cairo_image_surface_get_width(s), cairo_image_surface_get_height(s), W, H);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) nonwhite += !pixel(s, x, y, rgb);
    /* four framed panels, one a filled heat map: well over 10 % ink */
    CHECK(nonwhite > W * H / 10, "only %d of %d pixels are not white", nonwhite, W * H);
    /* the centre of panel 0 lies in the band the green series fills: every
     * pixel of a 21 px vertical run there is ink, and green dominates */
    for (int y = 190; y <= 210; y++) band &= !pixel(s, W / 4, y, rgb);
    pixel(s, W / 4, 200, rgb);
    CHECK(band, "dense series band at (%d, 190..210) has white pixels", W / 4);
    CHECK(rgb[1] > rgb[0] + 40 && rgb[1] > rgb[2] + 40, "centre of the dense band is rgb(%d,%d,%d), want the green series",
          rgb[0], rgb[1], rgb[2]);
    /* the heat map fills the middle of panel 2 */
    CHECK(!pixel(s, W / 4, 3 * H / 4, rgb), "heat map centre (%d, %d) is white", W / 4, 3 * H / 4);
    cairo_surface_destroy(s);
}

static long file_bytes(const char *path, unsigned char **out)
{
    FILE *f = fopen(path, "rb");
    long n;
    *out = NULL;
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    rewind(f);
    *out = malloc(n > 0 ? (size_t)n : 1);
    if (!*out || fread(*out, 1, (size_t)n, f) != (size_t)n) n = -1;
    fclose(f);
    return n;
}

static int same_bytes(const char *a, const char *b)
{
    unsigned char *da, *db;
    long na = file_bytes(a, &da), nb = file_bytes(b, &db);
    int same = na > 0 && na == nb && memcmp(da, db, (size_t)na) == 0;
    free(da);
    free(db);
    return same;
}

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
}

static void test_figure(const char *dir, double *x, double *y)
{
    char a[512], b[512];
    fx_err err = {{0}};
    double t0 = now_ms(), t1;
    fx_plot *p = build_figure(x, y);
    int rc;
    snprintf(a, sizeof a, "%s/fig_a.png", dir);
    snprintf(b, sizeof b, "%s/fig_b.png", dir);
    CHECK(p != NULL, "fx_plot_new(%d, %d, 2, 2) failed", W, H);
    if (!p) return;
    rc = fx_plot_save(p, a, &err);
    t1 = now_ms();
    CHECK(rc == FX_OK, "save %s: rc %d: %s", a, rc, err.msg);
    CHECK(access(a, F_OK) == 0, "%s does not exist after save", a);
    printf("info: build + draw + save, 2x2 at %dx%d with 3 x %d-point series: %.0f ms\n", W, H, NDENSE, t1 - t0);
    check_png(a);
    /* saving the same plot again and a fresh plot of the same calls: same bytes */
    rc = fx_plot_save(p, b, &err);
    CHECK(rc == FX_OK && same_bytes(a, b), "saving the same plot twice gave different files (rc %d)", rc);
    fx_plot_free(p);
    p = build_figure(x, y);
    rc = p ? fx_plot_save(p, b, &err) : -99;
    CHECK(rc == FX_OK && same_bytes(a, b), "the same calls twice gave different files (rc %d)", rc);
    fx_plot_free(p);
    remove(a);
    remove(b);
}

/* Decimation keeps the envelope: 200k samples of +-0.1 noise with a one-sample
 * spike to 0.9 every 1999 samples (about every third pixel column). Drawn
 * through first and last per column, or one sample in k, the spikes vanish;
 * kept as min/max per column, each crosses the row at y = 0.6. */
static void test_envelope(const char *dir, double *x, double *y)
{
    char path[512];
    fx_err err = {{0}};
    fx_plot *p = fx_plot_new(400, 300, 1, 1);
    cairo_surface_t *s;
    int rgb[3], hits = 0, row;
    snprintf(path, sizeof path, "%s/envelope.png", dir);
    for (int i = 0; i < NDENSE; i++) {
        x[i] = (double)i / NDENSE;
        y[i] = i % 1999 == 1000 ? 0.9 : (i % 2 ? 0.1 : -0.1);
    }
    fx_plot_series(p, 0, x, y, NDENSE, NULL, 2, FX_PLOT_SOLID);
    fx_plot_xrange(p, 0, 0, 1);
    fx_plot_yrange(p, 0, -1, 1);
    CHECK(fx_plot_save(p, path, &err) == FX_OK, "save %s: %s", path, err.msg);
    fx_plot_free(p);
    s = cairo_image_surface_create_from_png(path);
    CHECK(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS, "%s unreadable", path);
    /* no title or labels: the frame spans about y = 16..270 px, so 0.6 is near
     * row 16 + 0.2 * 254 = 67; any row between 0.5 and 0.8 would do */
    row = 67;
    for (int px = 60; cairo_surface_status(s) == CAIRO_STATUS_SUCCESS && px < 380; px++) {
        pixel(s, px, row, rgb);
        hits += rgb[1] > rgb[0] + 40 && rgb[1] > rgb[2] + 40;
    }
    /* about 320 columns / 3.3 columns per spike ~ 95 spikes */
    CHECK(hits > 40, "only %d green pixels on row %d: spikes lost by decimation", hits, row);
    cairo_surface_destroy(s);
    remove(path);
}

static void test_bad_path(const char *dir)
{
    char path[512];
    fx_err err = {{0}};
    fx_plot *p = fx_plot_new(200, 100, 1, 1);
    int rc;
    snprintf(path, sizeof path, "%s/no/such/dir/fig.png", dir);
    rc = fx_plot_save(p, path, &err);
    CHECK(rc == FX_EIO, "save to %s: rc %d, want FX_EIO (%d)", path, rc, FX_EIO);
    CHECK(strstr(err.msg, path) != NULL, "message \"%s\" does not name the path", err.msg);
    fx_plot_free(p);
}

/* A bad panel index is remembered and reported by save, which writes nothing. */
static void test_bad_input(const char *dir)
{
    char path[512];
    fx_err err = {{0}};
    double v[2] = {1, 2};
    fx_plot *p = fx_plot_new(200, 100, 1, 2);
    int rc;
    snprintf(path, sizeof path, "%s/bad.png", dir);
    fx_plot_series(p, 7, v, v, 2, NULL, -1, FX_PLOT_SOLID);
    fx_plot_yrange(p, 0, 1, 1); /* second error: the first must be the one reported */
    rc = fx_plot_save(p, path, &err);
    CHECK(rc == FX_EINPUT, "panel 7 of 2: rc %d, want FX_EINPUT (%d)", rc, FX_EINPUT);
    CHECK(strstr(err.msg, "panel index 7") != NULL, "message \"%s\" does not name index 7", err.msg);
    CHECK(access(path, F_OK) != 0, "%s was written despite the error", path);
    fx_plot_free(p);
    p = fx_plot_new(200, 100, 1, 1);
    fx_plot_logy(p, 0, 1);
    fx_plot_yrange(p, 0, 0, 10);
    rc = fx_plot_save(p, path, &err);
    CHECK(rc == FX_EINPUT && strstr(err.msg, "log y range") != NULL, "log range [0, 10]: rc %d, \"%s\"", rc, err.msg);
    fx_plot_free(p);
    CHECK(fx_plot_new(0, 100, 1, 1) == NULL, "a 0-pixel-wide figure was accepted");
}

/* engine/png_io.c's writer of 32-bit 0x00RRGGBB pixels (the plots' cairo
 * RGB24 surface) with rows stride bytes apart: read back by libpng
 * (fx_png_read, RGBA), every pixel must be the word's red, green and blue,
 * alpha 255. The pattern has r != b almost everywhere, so an encoder that
 * took the bytes in memory order (B G R on this little-endian machine) fails,
 * and a stride taken as 4 w shears the rows (negative control: the same
 * buffer read as if rows were 4 w apart differs). */
static void test_xrgb(const char *dir)
{
    enum { XW = 37, XH = 23, STRIDE = 4 * XW + 12 };
    unsigned char *buf = calloc(XH, STRIDE), *rgba = NULL;
    char path[512];
    fx_err err = {{0}};
    int w = 0, h = 0, bad = 0, sheared = 0;
    for (int y = 0; y < XH; y++)
        for (int x = 0; x < XW; x++) {
            uint32_t v = (uint32_t)(7 * x) << 16 | (uint32_t)((x * y) & 255) << 8 | (uint32_t)(11 * y);
            memcpy(buf + (size_t)y * STRIDE + 4 * x, &v, 4);
        }
    snprintf(path, sizeof path, "%s/xrgb.png", dir);
    CHECK(fx_png_write_xrgb(path, buf, XW, XH, STRIDE, 3, FX_PNG_FILTER_UP, &err) == FX_OK, "write: %s", err.msg);
    CHECK(fx_png_read(path, &rgba, &w, &h, &err) == FX_OK && w == XW && h == XH, "read back: %s (%dx%d)", err.msg, w, h);
    if (rgba && w == XW && h == XH) {
        for (int y = 0; y < XH; y++)
            for (int x = 0; x < XW; x++) {
                const unsigned char *o = rgba + 4 * ((size_t)y * XW + x);
                uint32_t v, vs;
                memcpy(&v, buf + (size_t)y * STRIDE + 4 * x, 4);
                memcpy(&vs, buf + 4 * ((size_t)y * XW + x), 4); /* the rows 4 w apart */
                bad += o[0] != (v >> 16 & 255) || o[1] != (v >> 8 & 255) || o[2] != (v & 255) || o[3] != 255;
                sheared += o[0] != (vs >> 16 & 255) || o[1] != (vs >> 8 & 255) || o[2] != (vs & 255);
            }
        CHECK(bad == 0, "xrgb PNG: %d of %d pixels differ from their 0x00RRGGBB words", bad, XW * XH);
        CHECK(sheared > XW * XH / 2, "negative control: rows read 4 w apart match %d of %d pixels", XW * XH - sheared,
              XW * XH);
    }
    free(rgba);
    free(buf);
    remove(path);
}

int main(void)
{
    char dir[] = "/tmp/fx_test_plot_XXXXXX";
    double *x = malloc(NDENSE * sizeof *x), *y = malloc(NDENSE * sizeof *y);
    if (!x || !y || !mkdtemp(dir)) {
        CHECK(0, "setup: memory or mkdtemp(%s)", dir);
        return fx_check_report();
    }
    test_figure(dir, x, y);
    test_envelope(dir, x, y);
    test_bad_path(dir);
    test_bad_input(dir);
    test_xrgb(dir);
    rmdir(dir);
    free(x);
    free(y);
    cairo_debug_reset_static_data(); /* cairo's font caches: for leak checkers */
    return fx_check_report();
}
