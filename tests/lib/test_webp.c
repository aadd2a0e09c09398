/* tests/lib/test_webp.c — the movie --video leaves without ffmpeg.
 * Usage: test_webp RUN_DIR NFRAMES FPS [DUMP.png]
 * RUN_DIR holds video.webp and frames/ from the same run (--frames --video):
 * the movie must have NFRAMES frames of the frames' size, frame k starting at
 * round(1000 k / FPS) ms (the player's clock = the simulation's), and each
 * decoded frame must match that frame's PNG to lossy-coding accuracy (mean
 * absolute difference below 4 levels of 255 at quality 80), while the
 * negative control (frame k against PNG k + NFRAMES/2, a different moment of
 * the run) must differ by more, so the comparison can fail. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <webp/demux.h>

#include "check.h"
#include "png_io.h"

static double mad(const unsigned char *a, const unsigned char *b, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) s += abs((int)a[4 * i + c] - (int)b[4 * i + c]);
    return s / (3.0 * n);
}

int main(int argc, char **argv)
{
    if (argc < 4) { fprintf(stderr, "usage: test_webp RUN_DIR NFRAMES FPS [DUMP.png]\n"); return 2; }
    const char *dir = argv[1];
    int want_n = atoi(argv[2]);
    double fps = atof(argv[3]);
    char path[1024];
    snprintf(path, sizeof path, "%s/video.webp", dir);
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL, "%s missing", path);
    if (!f) return fx_check_report();
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    rewind(f);
    unsigned char *bytes = malloc(size);
    CHECK(fread(bytes, 1, size, f) == (size_t)size, "short read");
    fclose(f);
    CHECK(size > 12 && !memcmp(bytes, "RIFF", 4) && !memcmp(bytes + 8, "WEBP", 4), "not a RIFF/WEBP file");

    WebPData data = {bytes, (size_t)size};
    WebPAnimDecoderOptions o;
    WebPAnimDecoderOptionsInit(&o);
    o.color_mode = MODE_RGBA;
    WebPAnimDecoder *dec = WebPAnimDecoderNew(&data, &o);
    CHECK(dec != NULL, "WebPAnimDecoderNew failed");
    if (!dec) return fx_check_report();
    WebPAnimInfo info;
    WebPAnimDecoderGetInfo(dec, &info);
    CHECK_NEAR(info.frame_count, want_n, 0, "frame count = frames written");

    unsigned char *png0 = NULL;
    int pw = 0, ph = 0;
    fx_err err;
    snprintf(path, sizeof path, "%s/frames/frame_000000.png", dir);
    CHECK(fx_png_read(path, &png0, &pw, &ph, &err) == 0, "%s", err.msg);
    free(png0);
    CHECK_NEAR(info.canvas_width, pw, 0, "movie width = frame width");
    CHECK_NEAR(info.canvas_height, ph, 0, "movie height = frame height");

    double worst = 0, worst_neg = 1e9;
    int k = 0, bad_ts = 0;
    while (WebPAnimDecoderHasMoreFrames(dec)) {
        uint8_t *rgba;
        int ts;
        if (!WebPAnimDecoderGetNext(dec, &rgba, &ts)) { CHECK(0, "decode failed at frame %d", k); break; }
        /* ts is the frame's end time: frame k ends where frame k + 1 starts */
        if (ts != (int)(1000.0 * (k + 1) / fps + 0.5)) bad_ts++;
        unsigned char *ref = NULL, *neg = NULL;
        int w, h;
        snprintf(path, sizeof path, "%s/frames/frame_%06d.png", dir, k);
        if (fx_png_read(path, &ref, &w, &h, &err) == 0 && w == pw && h == ph) {
            double d = mad(rgba, ref, w * h);
            if (d > worst) worst = d;
            if (k == 0 && argc > 4) {
                fx_png_write(argv[4], rgba, w, h, 6, FX_PNG_FILTER_DEFAULT, &err);
            }
        } else CHECK(0, "%s unreadable", path);
        snprintf(path, sizeof path, "%s/frames/frame_%06d.png", dir, (k + want_n / 2) % want_n);
        if (fx_png_read(path, &neg, &w, &h, &err) == 0) {
            double d = mad(rgba, neg, w * h);
            if (d < worst_neg) worst_neg = d;
        }
        free(ref);
        free(neg);
        k++;
    }
    CHECK_NEAR(bad_ts, 0, 0, "frames with a wrong timestamp");
    printf("worst mean |movie - PNG| = %.3f levels; closest other moment = %.3f levels\n", worst, worst_neg);
    CHECK(worst < 4.0, "movie differs from its frames by %.3f levels (bound 4, quality 80 lossy)", worst);
    CHECK(worst_neg > worst, "negative control: a frame of another moment (%.3f) is not farther than its own (%.3f)", worst_neg, worst);
    WebPAnimDecoderDelete(dec);
    free(bytes);
    return fx_check_report();
}
