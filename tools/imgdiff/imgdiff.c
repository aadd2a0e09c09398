/* tools/imgdiff/imgdiff.c — flexode-imgdiff A.png B.png [--out diff.png] [--tol SPEC]
 *
 * Compares two images of the same size and prints one line: the largest
 * per-channel difference, the fraction of pixels whose largest channel
 * difference exceeds a threshold, and the mean SSIM of the luminance
 * (Wang, Bovik, Sheikh & Simoncelli 2004, "Image quality assessment: from
 * error visibility to structural similarity", IEEE TIP 13(4): an 11x11
 * Gaussian window with sigma 1.5, K1 = 0.01, K2 = 0.03, L = 255).
 * Exit status: 0 within tolerance, 1 not (or different sizes), 2 bad input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "png_io.h"

typedef struct tol {
    int max;      /* largest per-channel difference allowed, 0..255 */
    int thresh;   /* a pixel is "over" when a channel differs by more than this */
    double frac;  /* fraction of pixels over allowed */
    double ssim;  /* smallest mean SSIM allowed */
} tol;

typedef struct stats {
    int max;
    long over;
    double frac, ssim;
} stats;

static const char usage[] =
    "usage: flexode-imgdiff A.png B.png [--out diff.png] [--tol max=N,thresh=N,frac=F,ssim=S]\n"
    "Compares two PNGs of the same size: largest per-channel difference (0..255), fraction of\n"
    "pixels with a channel differing by more than thresh, and mean SSIM of the luminance.\n"
    "Defaults: max=255 thresh=16 frac=0 ssim=0 (any limit left out does not apply).\n"
    "--out writes a diff image: A dimmed to grey, differences in red, pixels over thresh in yellow.\n"
    "Exit status: 0 within tolerance, 1 not (or the sizes differ), 2 bad input.\n";

static int parse_tol(const char *spec, tol *t)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", spec);
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '='), *end;
        if (!eq) return -1;
        *eq = 0;
        double v = strtod(eq + 1, &end);
        if (*end || eq[1] == 0 || !(v >= 0)) return -1;
        if (!strcmp(tok, "max") && v <= 255) t->max = (int)v;
        else if (!strcmp(tok, "thresh") && v <= 255) t->thresh = (int)v;
        else if (!strcmp(tok, "frac") && v <= 1) t->frac = v;
        else if (!strcmp(tok, "ssim") && v <= 1) t->ssim = v;
        else return -1;
    }
    return 0;
}

static double luma(const unsigned char *p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

/* Separable Gaussian blur of an image of doubles (edges clamped). */
static void blur(const double *in, double *tmp, double *out, int w, int h)
{
    enum { R = 5 };
    double g[2 * R + 1], s = 0;
    for (int i = -R; i <= R; i++) s += g[i + R] = exp(-0.5 * i * i / (1.5 * 1.5));
    for (int i = 0; i <= 2 * R; i++) g[i] /= s;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double a = 0;
            for (int i = -R; i <= R; i++) {
                int xx = x + i < 0 ? 0 : x + i >= w ? w - 1 : x + i;
                a += g[i + R] * in[y * w + xx];
            }
            tmp[y * w + x] = a;
        }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double a = 0;
            for (int i = -R; i <= R; i++) {
                int yy = y + i < 0 ? 0 : y + i >= h ? h - 1 : y + i;
                a += g[i + R] * tmp[yy * w + x];
            }
            out[y * w + x] = a;
        }
}

/* Mean SSIM of the luminance; -1 when out of memory. */
static double ssim(const unsigned char *a, const unsigned char *b, int w, int h)
{
    size_t n = (size_t)w * h;
    double *m = malloc(sizeof(double) * n * 7), r = 0;
    if (!m) return -1;
    double *x = m, *y = m + n, *xx = m + 2 * n, *yy = m + 3 * n, *xy = m + 4 * n, *tmp = m + 5 * n, *o = m + 6 * n;
    for (size_t i = 0; i < n; i++) {
        x[i] = luma(a + 4 * i);
        y[i] = luma(b + 4 * i);
        xx[i] = x[i] * x[i]; yy[i] = y[i] * y[i]; xy[i] = x[i] * y[i];
    }
    double *in[5] = {x, y, xx, yy, xy};
    for (int k = 0; k < 5; k++) { blur(in[k], tmp, o, w, h); memcpy(in[k], o, sizeof(double) * n); }
    const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
    for (size_t i = 0; i < n; i++) {
        double mx = x[i], my = y[i], vx = xx[i] - mx * mx, vy = yy[i] - my * my, cxy = xy[i] - mx * my;
        r += (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
    }
    free(m);
    return r / n;
}

static stats compare(const unsigned char *a, const unsigned char *b, int w, int h, int thresh, unsigned char *diff)
{
    stats s = {0, 0, 0, 0};
    for (size_t i = 0; i < (size_t)w * h; i++) {
        int d = 0;
        for (int k = 0; k < 4; k++) {
            int e = abs(a[4 * i + k] - b[4 * i + k]);
            if (e > d) d = e;
        }
        if (d > s.max) s.max = d;
        if (d > thresh) s.over++;
        if (!diff) continue;
        int g = (int)(0.3 * luma(a + 4 * i)), red = d * 4 > 255 ? 255 : d * 4;
        unsigned char *p = diff + 4 * i;
        p[0] = (unsigned char)(d > thresh ? 255 : g + red > 255 ? 255 : g + red);
        p[1] = (unsigned char)(d > thresh ? 220 : g);
        p[2] = (unsigned char)(d > thresh ? 0 : g);
        p[3] = 255;
    }
    s.frac = (double)s.over / ((double)w * h);
    return s;
}

typedef struct args {
    const char *a, *b, *out;
    tol t;
} args;

static int parse_args(int argc, char **argv, args *g)
{
    g->t = (tol){255, 16, 0, 0};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) { fputs(usage, stdout); exit(0); }
        if (!strcmp(argv[i], "--version")) { printf("flexode-imgdiff %s\n", FX_VERSION); exit(0); }
        if (!strcmp(argv[i], "--out") || !strcmp(argv[i], "--tol")) {
            if (i + 1 >= argc) { fprintf(stderr, "flexode-imgdiff: %s: needs a value\n", argv[i]); return 2; }
            if (argv[i + 1][0] == '-' && argv[i + 1][1] == '-') {
                fprintf(stderr, "flexode-imgdiff: %s %s: missing value (the next argument is an option)\n", argv[i], argv[i + 1]);
                return 2;
            }
            if (argv[i][2] == 'o') g->out = argv[++i];
            else if (parse_tol(argv[++i], &g->t)) {
                fprintf(stderr, "flexode-imgdiff: --tol %s: expected max=0..255,thresh=0..255,frac=0..1,ssim=0..1\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] == '-' && argv[i][1]) { fprintf(stderr, "flexode-imgdiff: %s: unknown option (see --help)\n", argv[i]); return 2; }
        else if (!g->a) g->a = argv[i];
        else if (!g->b) g->b = argv[i];
        else { fprintf(stderr, "flexode-imgdiff: %s: only two images are compared\n", argv[i]); return 2; }
    }
    if (!g->b) {
        fprintf(stderr, "flexode-imgdiff: %s: expected two images, A.png B.png (see --help)\n", g->a ? g->a : "(none)");
        return 2;
    }
    return 0;
}

static int report(const args *g, const stats *s)
{
    int ok = s->max <= g->t.max && s->frac <= g->t.frac && s->ssim >= g->t.ssim;
    printf("max %d  over(%d) %.6f (%ld px)  ssim %.6f  -> %s (tol max=%d,frac=%g,ssim=%g)\n", s->max, g->t.thresh, s->frac,
           s->over, s->ssim, ok ? "within tolerance" : "DIFFERENT", g->t.max, g->t.frac, g->t.ssim);
    return ok ? 0 : 1;
}

int main(int argc, char **argv)
{
    args g = {0};
    int rc = parse_args(argc, argv, &g), w[2], h[2];
    if (rc) return rc;
    unsigned char *im[2] = {NULL, NULL}, *diff = NULL;
    fx_err err;
    if (fx_png_read(g.a, &im[0], &w[0], &h[0], &err) || fx_png_read(g.b, &im[1], &w[1], &h[1], &err)) {
        fprintf(stderr, "flexode-imgdiff: %s\n", err.msg);
        rc = 2;
        goto done;
    }
    if (w[0] != w[1] || h[0] != h[1]) {
        printf("sizes differ: %s is %dx%d, %s is %dx%d -> DIFFERENT\n", g.a, w[0], h[0], g.b, w[1], h[1]);
        rc = 1;
        goto done;
    }
    if (g.out && !(diff = malloc((size_t)w[0] * h[0] * 4))) { fprintf(stderr, "flexode-imgdiff: out of memory\n"); rc = 2; goto done; }
    stats s = compare(im[0], im[1], w[0], h[0], g.t.thresh, diff);
    s.ssim = ssim(im[0], im[1], w[0], h[0]);
    rc = report(&g, &s);
    if (diff && fx_png_write(g.out, diff, w[0], h[0], 6, FX_PNG_FILTER_DEFAULT, &err)) {
        fprintf(stderr, "flexode-imgdiff: %s\n", err.msg);
        rc = 2;
    }
done:
    free(im[0]); free(im[1]); free(diff);
    return rc;
}
