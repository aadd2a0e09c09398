/* tests/image/test_render_msaa.c — multisampling (fx_render_opts.msaa, the
 * bench's "flexode, aa 1, msaa 4" frame: bench/render/bench_render_floor.c)
 * antialiases the scene as the default supersampling does, and leaves the
 * text as crisp as at aa 1.
 *
 * Oracle: the exact area of each pixel covered by a cube's front face. A cube
 * of side S at the origin, turned THETA about y, is seen from (0, -d, 0)
 * looking along +y; its front face stays in the plane y = -S/2, so (the
 * pinhole camera of tests/image/render_probe.h) a point (x, -S/2, z) of it
 * lands at (W/2 + x k, H/2 - z k) with k = probe_k(d - S/2), and pixel (i, j)
 * is the square [i, i+1] x [j, j+1]. The face is lit by directional lights
 * with one normal, so it is one flat colour C on the background B, and a
 * pixel's colour gives its covered fraction a = (c - B).(C - B) / |C - B|^2.
 * The exact fraction a* is computed here on a 16 x 16 grid per pixel. Over the
 * edge pixels (0 < a* < 1):
 *   - err = mean |a - a*|. Rounding a* to 0 or 1 (one sample per pixel, aa 1)
 *     gives 0.25 for a* spread evenly; four samples per pixel (2 x 2
 *     supersampling, or 4 MSAA samples) quarter steps, about 0.06: measured
 *     aa 1 0.213, aa 2 0.065, msaa 4 0.083 (llvmpipe, Mesa 22.3). Bound 0.12.
 *   - mid = of the pixels with 0.2 <= a* <= 0.8 (one to three of four
 *     samples in), the share with 0.1 < a < 0.9: none at aa 1 (a is 0 or 1),
 *     all with four samples: measured aa 1 0, aa 2 1, msaa 4 1 (192 pixels).
 *     Bound 0.9.
 *   - msaa 4 against aa 2, mean |a_msaa - a_aa2| over the edge pixels: the
 *     two sample patterns (ordered 2 x 2 grid, rotated grid) differ by about
 *     a sample on some edge pixels: measured 0.105, and aa 1 against aa 2
 *     0.207. Bound 0.15.
 * Negative control: aa 1 must fail the first two bounds (and the third).
 * Away from the edges every mode must give a = a* within 0.02 (the face where
 * it is predicted, nothing else drawn), and the sum of a over the image the
 * face's area (S k)^2 within 1 %.
 *
 * Text: with the text on, the block of the first text line (drawn after the
 * downsample or resolve, render/text.c, over the flat background in this
 * view) is byte-identical at aa 1, aa 2 and msaa 4, and holds text (pixels
 * off the background), so the check cannot pass on an empty block.
 *
 * Close-up: its background is filled by glClearTexSubImage without msaa and
 * by a scissored glClear with it (render/renderer.c draw_inset): along the
 * square's bottom and right edges the two give the same bytes, which are not
 * the main background's (the close-up is drawn). */
#include "check.h"
#include "render_probe.h"

enum { W = PROBE_W, H = PROBE_H, SUB = 16 };
static const double S = 6, THETA = 0.3, D = 30;

typedef struct frame {
    const char *name;
    int aa, msaa;
    unsigned char img[W * H * 4];
    double a[W * H]; /* covered fraction from the colour */
} frame;

static int render(fx_world *w, frame *f, int text, const char *line, int inset)
{
    fx_render_opts o = fx_render_opts_default();
    o.width = W; o.height = H; o.camera = FX_CAM_FIXED; o.text = text; o.inset = inset; o.trail_s = 0;
    snprintf(o.follow, sizeof o.follow, "cube");
    o.aa = f->aa; o.msaa = f->msaa;
    fx_v3_set(o.eye, 0, inset ? -4 * D : -D, 0); /* the close-up is drawn only when it zooms in 2x or more */
    fx_v3_set(o.target, 0, 0, 0);
    fx_err err;
    fx_renderer *r = fx_renderer_create(&o, &err);
    if (!r) { printf("renderer (%s): %s\n", f->name, err.msg); return 1; }
    const char *lines[1] = {line};
    fx_renderer_track(r, w); /* the close-up's reach */
    int rc = fx_renderer_draw(r, w, lines, line ? 1 : 0, f->img, &err);
    if (rc) printf("draw (%s): %s\n", f->name, err.msg);
    fx_renderer_destroy(r);
    return rc != 0;
}

/* Is q inside the convex quad c (corners in order)? */
static int inside(const double c[4][2], double x, double y)
{
    int pos = 0, neg = 0;
    for (int k = 0; k < 4; k++) {
        const double *p = c[k], *q = c[(k + 1) % 4];
        double z = (q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]);
        pos += z > 0;
        neg += z < 0;
    }
    return !(pos && neg);
}

/* a* of every pixel, and the face's area in px^2. */
static double exact(const fx_body *b, double *astar)
{
    double R[9], k = probe_k(D - S / 2), c[4][2];
    fx_body_rot(b, R);
    static const double sx[4] = {-1, 1, 1, -1}, sz[4] = {-1, -1, 1, 1};
    for (int n = 0; n < 4; n++) {
        double p[3] = {sx[n] * S / 2, -S / 2, sz[n] * S / 2}, q[3];
        for (int i = 0; i < 3; i++) q[i] = R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2];
        c[n][0] = W / 2.0 + q[0] * k;
        c[n][1] = H / 2.0 - q[2] * k;
    }
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            int m = 0;
            for (int v = 0; v < SUB; v++)
                for (int u = 0; u < SUB; u++) m += inside(c, i + (u + 0.5) / SUB, j + (v + 0.5) / SUB);
            astar[j * W + i] = (double)m / (SUB * SUB);
        }
    return S * k * S * k;
}

/* a from the colours: background at a corner, the face at the centre. */
static void coverage(frame *f)
{
    const unsigned char *B = f->img, *C = f->img + 4 * (H / 2 * W + W / 2);
    double cb[3], n2 = 0;
    for (int i = 0; i < 3; i++) { cb[i] = C[i] - B[i]; n2 += cb[i] * cb[i]; }
    for (int p = 0; p < W * H; p++) {
        double dot = 0;
        for (int i = 0; i < 3; i++) dot += (f->img[4 * p + i] - B[i]) * cb[i];
        f->a[p] = n2 > 0 ? dot / n2 : 0;
    }
}

typedef struct stats {
    double err, mid, off, sum; /* edge mean |a - a*|, share of mid values, largest |a - a*| off the edges, sum of a */
} stats;

static stats measure(const frame *f, const double *astar)
{
    stats s = {0, 0, 0, 0};
    int ne = 0, nh = 0;
    for (int p = 0; p < W * H; p++) {
        double e = fabs(f->a[p] - astar[p]);
        s.sum += f->a[p];
        if (astar[p] > 0 && astar[p] < 1) {
            ne++;
            s.err += e;
        } else if (e > s.off) {
            s.off = e;
        }
        if (astar[p] >= 0.2 && astar[p] <= 0.8) { /* half covered or so: 1 to 3 of 4 samples in */
            nh++;
            s.mid += f->a[p] > 0.1 && f->a[p] < 0.9;
        }
    }
    s.err /= ne;
    s.mid /= nh;
    printf("%-8s edge pixels %d: mean |a - a*| %.3f; of the %d with 0.2 <= a* <= 0.8, share with 0.1 < a < 0.9 %.3f; "
           "off the edges max |a - a*| %.3f; sum of a %.1f px^2\n", f->name, ne, s.err, nh, s.mid, s.off, s.sum);
    return s;
}

/* mean over the edge pixels of |a_f - a_g| */
static double between(const frame *f, const frame *g, const double *astar)
{
    double t = 0;
    int n = 0;
    for (int p = 0; p < W * H; p++)
        if (astar[p] > 0 && astar[p] < 1) { t += fabs(f->a[p] - g->a[p]); n++; }
    return t / n;
}

int main(void)
{
    static frame f[3] = {{.name = "aa 1", .aa = 1}, {.name = "aa 2", .aa = 2}, {.name = "msaa 4", .aa = 1, .msaa = 4}};
    static double astar[W * H];
    dInitODE2(0);
    fx_world *w = fx_world_create(0.001);
    fx_body_def d = fx_body_def_default();
    d.name = "cube"; d.mass = 1; d.inertia[0] = d.inertia[4] = d.inertia[8] = 1;
    d.quat[0] = cos(THETA / 2); d.quat[2] = sin(THETA / 2); /* about y: the view axis */
    d.shape = FX_SHAPE_BOX; fx_v3_set(d.dims, S, S, S);
    fx_err err;
    const fx_body *b = fx_world_add_body(w, &d, &err);
    CHECK(b != NULL, "add body: %s", err.msg);
    if (!b) return fx_check_report();
    double area = exact(b, astar);
    stats s[3];
    for (int i = 0; i < 3; i++) {
        CHECK(!render(w, &f[i], 0, NULL, 0), "render %s", f[i].name);
        coverage(&f[i]);
        s[i] = measure(&f[i], astar);
        /* away from the edges the image is a* (the face where predicted, nothing else) */
        CHECK(s[i].off <= 0.02, "%s: a pixel off the edges is %.3f from its exact coverage", f[i].name, s[i].off);
        CHECK_NEAR(s[i].sum, area, 0.01 * area, "sum of coverage = (S k)^2, px^2");
    }
    /* antialiased: four samples per pixel (bounds: see the head of the file) */
    for (int i = 1; i < 3; i++) {
        CHECK(s[i].err <= 0.12, "%s: edge coverage error %.3f > 0.12", f[i].name, s[i].err);
        CHECK(s[i].mid >= 0.9, "%s: only %.3f of half-covered pixels have intermediate values", f[i].name, s[i].mid);
    }
    double m2 = between(&f[2], &f[1], astar), m1 = between(&f[0], &f[1], astar);
    printf("edge pixels, mean |a - a(aa 2)|: msaa 4 %.3f, aa 1 %.3f\n", m2, m1);
    CHECK(m2 <= 0.15, "msaa 4 is %.3f from aa 2 on the edges", m2);
    /* negative control: one sample per pixel fails every bound */
    CHECK(s[0].err > 0.12, "aa 1 must fail the coverage bound: %.3f", s[0].err);
    CHECK(s[0].mid < 0.9, "aa 1 must fail the intermediate-values bound: %.3f", s[0].mid);
    CHECK(m1 > 0.15, "aa 1 must fail the closeness to aa 2: %.3f", m1);

    /* text: the same bytes in every mode, and there is text */
    const char *line = "t = 12.34 s   msaa";
    for (int i = 0; i < 3; i++) CHECK(!render(w, &f[i], 1, line, 0), "render %s with text", f[i].name);
    int y1 = H / 12, x1 = W / 2, differ = 0, ink = 0; /* the first line's block: top left, clear of the cube */
    for (int y = 0; y < y1; y++)
        for (int x = 0; x < x1; x++) {
            const unsigned char *p0 = f[0].img + 4 * (y * W + x);
            for (int i = 1; i < 3; i++) differ += memcmp(p0, f[i].img + 4 * (y * W + x), 3) != 0;
            ink += probe_drawn(f[0].img, x, y);
        }
    printf("text block %dx%d: %d text pixels, %d pixels differ from aa 1 (aa 2 and msaa 4)\n", x1, y1, ink, differ);
    CHECK(ink > 50, "the text block holds text: %d pixels", ink);
    CHECK(differ == 0, "the text is the same bytes at aa 1, aa 2 and msaa 4: %d pixels differ", differ);

    /* the close-up's background: filled by glClearTexSubImage without msaa,
     * a scissored glClear with it (render/renderer.c draw_inset); the same
     * bytes along the square's bottom and right edges (clear of the cube),
     * and not the main background (the close-up is there) */
    for (int i = 0; i < 3; i += 2) CHECK(!render(w, &f[i], 0, NULL, 1), "render %s with the close-up", f[i].name);
    int side = H / 2, m = (H / 36 > 9 ? H / 36 : 9) / 2, vx = W - side - m, vy = H - side - m, ring = 0, bgdiff = 0;
    differ = 0;
    for (int k = 1; k < side - 1; k++) {
        int px[2][2] = {{vx + k, vy + side - 2}, {vx + side - 2, vy + k}};
        for (int e = 0; e < 2; e++) {
            const unsigned char *p0 = f[0].img + 4 * (px[e][1] * W + px[e][0]), *p2 = f[2].img + 4 * (px[e][1] * W + px[e][0]);
            ring++;
            differ += memcmp(p0, p2, 3) != 0;
            bgdiff += memcmp(p0, f[0].img, 3) != 0; /* pixel (0, 0): the main background */
        }
    }
    printf("close-up edge: %d pixels, %d differ between aa 1 (fill) and msaa 4 (glClear), %d not the main background\n", ring, differ, bgdiff);
    CHECK(bgdiff == ring, "the close-up is drawn: %d of %d edge pixels are its background", bgdiff, ring);
    CHECK(differ == 0, "the close-up's filled background is glClear's bytes: %d pixels differ", differ);
    fx_world_destroy(w);
    dCloseODE();
    return fx_check_report();
}
