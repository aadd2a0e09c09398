/* bench/render/bench_render.c — milliseconds per frame of the tow (case 2)
 * by stage: draw (GL commands + rasterization), read-back (glReadPixels),
 * antialiasing (box downsample), overlay (text), and PNG encoding at zlib
 * levels 1 and 6 with the row filters libpng offers. Frames are rendered as
 * --frames would: the world steps 1/25 s between frames, from t = 40 s (both
 * panels attached and bending). Prints a markdown table; never fails.
 *
 * Process CPU time and medians, because other processes may share the cores.
 *
 *   bench-render [--frames N] [--out DIR]  (DIR: where the PNGs go, /tmp) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "render.h"
#include "run.h"
#include "tow.h"

#include "bench_render_common.h"

/* Per-frame seconds of each stage: draw, read-back, downsample, text, 4 encoders. */
enum { NST = 8, MAXF = 2000 };
typedef struct acc { double t[NST][MAXF]; size_t bytes[4]; } acc;

static const struct { int level, filter; const char *name; } encs[4] = {
    {1, FX_PNG_FILTER_SUB, "L1 sub"}, {1, FX_PNG_FILTER_DEFAULT, "L1 adaptive"},
    {6, FX_PNG_FILTER_SUB, "L6 sub"}, {6, FX_PNG_FILTER_DEFAULT, "L6 adaptive"},
};

static int frame(fx_renderer *r, fx_tow *tow, unsigned char *img, const char *dir, int i, acc *a, fx_err *err)
{
    char line[64], path[512];
    snprintf(line, sizeof line, "t = %6.2f s   case 2   bench", tow->w->t);
    const char *lines[1] = {line};
    fx_renderer_track(r, tow->w);
    int rc = fx_renderer_draw(r, tow->w, lines, 1, img, err);
    if (rc) return rc;
    fx_render_timing t = fx_renderer_timing(r);
    a->t[0][i] = t.cpu.draw; a->t[1][i] = t.cpu.readback; a->t[2][i] = t.cpu.aa; a->t[3][i] = t.cpu.overlay;
    const fx_render_opts *o = fx_renderer_opts(r);
    for (int e = 0; e < 4; e++) {
        snprintf(path, sizeof path, "%s/bench_render_%d.png", dir, e);
        double t0 = cpu_now();
        if ((rc = fx_png_write(path, img, o->width, o->height, encs[e].level, encs[e].filter, err))) return rc;
        a->t[4 + e][i] = cpu_now() - t0;
        FILE *fp = fopen(path, "rb");
        if (fp) { fseek(fp, 0, SEEK_END); a->bytes[e] += (size_t)ftell(fp); fclose(fp); }
    }
    return FX_OK;
}

static int bench(int w, int h, int aa, int n, const char *dir, fx_err *err)
{
    fx_tow tow;
    fx_config cfg = {0};
    static acc a;
    memset(&a, 0, sizeof a);
    int rc = build(&tow, &cfg, err);
    if (rc) return rc;
    fx_render_opts o = fx_render_opts_default();
    o.width = w; o.height = h; o.aa = aa;
    fx_renderer *r = fx_renderer_create(&o, err);
    unsigned char *img = malloc((size_t)w * h * 4);
    if (!r || !img) { rc = r ? fx_errf(err, FX_ENOMEM, "out of memory") : FX_EINPUT; goto done; }
    if ((rc = step_to(tow.w, 40.0, err))) goto done;
    for (int i = 0; i < n && !rc; i++) {
        rc = frame(r, &tow, img, dir, i, &a, err);
        if (!rc) rc = step_to(tow.w, tow.w->t + 0.04, err);
    }
    if (rc) goto done;
    double med[NST];
    for (int st = 0; st < NST; st++) med[st] = 1e3 * median_sort(a.t[st], n);
    printf("| %dx%d | %d | %.2f | %.2f | %.2f | %.2f | **%.2f** |", w, h, aa, med[0], med[1], med[2], med[3],
           med[0] + med[1] + med[2] + med[3]);
    for (int e = 0; e < 4; e++) printf(" %.2f (%zu kB) |", med[4 + e], a.bytes[e] / n / 1024);
    printf("\n");
done:
    free(img);
    fx_renderer_destroy(r);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return rc;
}

int main(int argc, char **argv)
{
    int n;
    const char *dir;
    parse_args(argc, argv, MAXF, &n, &dir);
    static const int sizes[][3] = {{640, 480, 2}, {640, 480, 1}, {1280, 720, 2}, {1280, 720, 1}, {320, 240, 2}};
    fx_err err = {{0}};
    dInitODE2(0);
    double load = 0;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (fp) { if (fscanf(fp, "%lf", &load) != 1) load = 0; fclose(fp); }
    printf("ms of CPU per frame (process CPU time: contention-proof), median of %d frames of the tow (case 2, from t = 40 s, 1/25 s apart); "
           "LP_NUM_THREADS=%s; load average %.2f at start\n\n", n, getenv("LP_NUM_THREADS") ? getenv("LP_NUM_THREADS") : "0 (the renderer's default)", load);
    printf("| size | aa | draw | read-back | downsample | text | render total |");
    for (int e = 0; e < 4; e++) printf(" PNG %s |", encs[e].name);
    printf("\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    int rc = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0] && !rc; s++)
        rc = bench(sizes[s][0], sizes[s][1], sizes[s][2], n, dir, &err);
    if (rc) fprintf(stderr, "bench-render: %s\n", err.msg);
    dCloseODE();
    return rc ? 1 : 0;
}
