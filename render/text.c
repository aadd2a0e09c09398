/* render/text.c — on-frame text and 2-D marks drawn on the CPU into the
 * final (downsampled) image: crisp at any render.aa, and cheap (a glyph cache
 * of printable ASCII rasterized once by FreeType from a DejaVu font). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_int.h"

int rd_font_open(rd_font *f, const char *path, int px, fx_err *err)
{
    memset(f, 0, sizeof *f);
    if (FT_Init_FreeType(&f->lib)) return fx_errf(err, FX_EINPUT, "freetype: cannot initialise");
    if (FT_New_Face(f->lib, path, 0, &f->face))
        return fx_errf(err, FX_EINPUT, "font %s: cannot open (install fonts-dejavu-core)", path);
    FT_Set_Pixel_Sizes(f->face, 0, (FT_UInt)px);
    f->px = px;
    f->ascent = (int)(f->face->size->metrics.ascender >> 6);
    f->line = (int)(f->face->size->metrics.height >> 6);
    for (int c = 32; c < 127; c++) {
        rd_glyph *g = &f->g[c - 32];
        if (FT_Load_Char(f->face, (FT_ULong)c, FT_LOAD_RENDER)) continue;
        FT_GlyphSlot s = f->face->glyph;
        g->w = (int)s->bitmap.width;
        g->h = (int)s->bitmap.rows;
        g->left = s->bitmap_left;
        g->top = s->bitmap_top;
        g->adv = (int)(s->advance.x >> 6);
        if (g->w * g->h == 0) continue;
        if (!(g->bits = malloc((size_t)g->w * g->h))) return fx_errf(err, FX_ENOMEM, "out of memory");
        for (int y = 0; y < g->h; y++) memcpy(g->bits + y * g->w, s->bitmap.buffer + y * s->bitmap.pitch, (size_t)g->w);
    }
    return FX_OK;
}

void rd_font_close(rd_font *f)
{
    for (int i = 0; i < 95; i++) free(f->g[i].bits);
    if (f->face) FT_Done_Face(f->face);
    if (f->lib) FT_Done_FreeType(f->lib);
    memset(f, 0, sizeof *f);
}

static const rd_glyph *glyph(const rd_font *f, char c)
{
    unsigned char u = (unsigned char)c;
    return u >= 32 && u < 127 ? &f->g[u - 32] : &f->g['?' - 32];
}

int rd_text_width(const rd_font *f, const char *s)
{
    int w = 0;
    for (; *s; s++) w += glyph(f, *s)->adv;
    return w;
}

static void blend_px(unsigned char *p, const unsigned char rgb[3], int a)
{
    for (int k = 0; k < 3; k++) p[k] = (unsigned char)((p[k] * (255 - a) + rgb[k] * a + 127) / 255);
}

/* Text with its baseline at y (top-left origin), with a dark shadow so it
 * reads on any background. */
void rd_text(const rd_font *f, unsigned char *img, int w, int h, int x, int y, const char *s, const unsigned char rgb[3])
{
    static const unsigned char shadow[3] = {0, 0, 0};
    for (int pass = 0; pass < 2; pass++) {
        int pen = x + (pass ? 0 : 1), base = y + (pass ? 0 : 1);
        for (const char *c = s; *c; c++) {
            const rd_glyph *g = glyph(f, *c);
            for (int gy = 0; gy < g->h; gy++) {
                int py = base - g->top + gy;
                if (py < 0 || py >= h) continue;
                for (int gx = 0; gx < g->w; gx++) {
                    int px = pen + g->left + gx, a = g->bits[gy * g->w + gx];
                    if (px < 0 || px >= w || a == 0) continue;
                    blend_px(img + 4 * ((size_t)py * w + px), pass ? rgb : shadow, pass ? a : a * 3 / 4);
                }
            }
            pen += g->adv;
        }
    }
}

void rd_fill(unsigned char *img, int w, int h, int x0, int y0, int x1, int y1, const unsigned char rgb[3], int alpha)
{
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > w) x1 = w;
    if (y1 > h) y1 = h;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) blend_px(img + 4 * ((size_t)y * w + x), rgb, alpha);
}

/* ---- the overlay: text lines, deflection scale, tension legend, scale bar, axes letters ---- */

static const unsigned char WHITE[3] = {235, 238, 245}, GREY[3] = {170, 175, 190}, BLACK[3] = {0, 0, 0};

/* A round bar length (1, 2 or 5 times a power of ten) near a fifth of the width. */
static double nice_length(double want)
{
    double p = pow(10, floor(log10(want))), m = want / p;
    return p * (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10);
}

static void scale_bar(fx_renderer *r, unsigned char *img, int W, int H)
{
    double d[3];
    fx_v3_sub(d, r->cam.target, r->cam.eye);
    double m_per_px = 2 * fx_v3_norm(d) * tan(0.5 * r->cam.fov_deg * M_PI / 180) / H; /* at the target's depth */
    double len = nice_length(0.2 * W * m_per_px);
    int px = (int)(len / m_per_px + 0.5), x0 = r->font.px, y0 = H - r->font.px;
    char s[48];
    rd_fill(img, W, H, x0 - 1, y0 - 4, x0 + px + 1, y0 + 2, BLACK, 160);
    rd_fill(img, W, H, x0, y0 - 3, x0 + px, y0 + 1, WHITE, 255);
    rd_fill(img, W, H, x0, y0 - 8, x0 + 2, y0 + 1, WHITE, 255);
    rd_fill(img, W, H, x0 + px - 2, y0 - 8, x0 + px, y0 + 1, WHITE, 255);
    snprintf(s, sizeof s, "%g m at target depth", len);
    rd_text(&r->font, img, W, H, x0, y0 - 9 - r->font.px / 4, s, WHITE); /* clear of the ticks */
}

/* Under the text line with baseline y: "tension 0 .. N" and its colour bar. */
static void tension_legend(fx_renderer *r, unsigned char *img, int W, int H, int y)
{
    const rd_font *f = &r->font;
    int bw = W / 5, bh = f->px / 2 + 2, x1 = W - f->px, x0 = x1 - bw, yb = y + f->px / 3 + 2;
    char s[64];
    snprintf(s, sizeof s, "tension 0 .. %g N", r->o.tension_scale);
    rd_text(f, img, W, H, x1 - rd_text_width(f, s), y, s, WHITE);
    for (int x = x0; x < x1; x++) {
        float c[3];
        rd_tension_rgb((double)(x - x0) / (bw - 1), c);
        unsigned char u[3] = {(unsigned char)(255 * c[0]), (unsigned char)(255 * c[1]), (unsigned char)(255 * c[2])};
        rd_fill(img, W, H, x, yb, x + 1, yb + bh, u, 255);
    }
}

static void corner_text(fx_renderer *r, unsigned char *img, int W, int H)
{
    const rd_font *f = &r->font;
    int y = f->ascent + f->px / 2; /* the baseline of the scenario's first line */
    char s[64];
    snprintf(s, sizeof s, "panel deflection x%g", r->o.deflection_scale);
    if (r->nstrips > 0) rd_text(f, img, W, H, W - f->px - rd_text_width(f, s), y, s, WHITE);
    if (isfinite(r->max_tension)) tension_legend(r, img, W, H, y + f->line);
}

static void axes_letters(fx_renderer *r, unsigned char *img, int W, int H, int cx, int cy, int half)
{
    static const char *name[3] = {"x", "y", "z"};
    rd_view v;
    rd_view_make(&v, &r->cam, 0, 0, 1, 1);
    for (int k = 0; k < 3; k++) {
        double ex = v.V[4 * k], ey = v.V[4 * k + 1];
        int x = cx + (int)(0.95 * half * ex) - rd_text_width(&r->font, name[k]) / 2;
        int y = cy - (int)(0.95 * half * ey) + r->font.px / 3;
        rd_text(&r->font, img, W, H, x, y, name[k], GREY);
    }
}

static void inset_frame(fx_renderer *r, unsigned char *img, int W, int H)
{
    const rd_view *v = &r->inset_view;
    char s[64];
    rd_fill(img, W, H, v->vx - 1, v->vy - 1, v->vx + v->vw + 1, v->vy, GREY, 255);
    rd_fill(img, W, H, v->vx - 1, v->vy + v->vh, v->vx + v->vw + 1, v->vy + v->vh + 1, GREY, 255);
    rd_fill(img, W, H, v->vx - 1, v->vy, v->vx, v->vy + v->vh, GREY, 255);
    rd_fill(img, W, H, v->vx + v->vw, v->vy, v->vx + v->vw + 1, v->vy + v->vh, GREY, 255);
    snprintf(s, sizeof s, "close-up: %s", r->follow);
    rd_text(&r->font, img, W, H, v->vx + 3, v->vy + r->font.ascent + 2, s, GREY);
}

/* Where body b's label goes, projected: its geometric origin, or for a frame
 * (whose centre is the membrane's) the end of its bars highest on screen. */
static int label_at(const fx_renderer *r, const fx_body *b, double *x, double *y)
{
    static const double org[3] = {0, 0, 0};
    double c[FX_FRAME_MAX_BARS][3], d[FX_FRAME_MAX_BARS][3], p[3];
    int nb = fx_membrane_body_bars(b, c, d), found = 0;
    for (int k = 0; k < nb; k++) /* a bar's ends: 0.5 d along its long axis */
        for (int e = -1; e <= 1; e += 2) {
            double q[3] = {c[k][0], c[k][1], c[k][2]}, qx, qy;
            int ax = d[k][0] >= d[k][1] && d[k][0] >= d[k][2] ? 0 : d[k][1] >= d[k][2] ? 1 : 2;
            q[ax] += 0.5 * e * d[k][ax];
            fx_body_point_w(b, q, p);
            if (rd_project(&r->view, p, &qx, &qy) && (!found || qy < *y)) { *x = qx; *y = qy; found = 1; }
        }
    if (found) return 1;
    fx_body_point_w(b, org, p);
    return rd_project(&r->view, p, x, y);
}

/* Body names beside them in the main view, so a drifting piece says what it is. */
static void body_labels(fx_renderer *r, const fx_world *w, unsigned char *img, int W, int H)
{
    enum { MAXL = 32 };
    const rd_view *iv = &r->inset_view;
    int box[MAXL][4], n = 0; /* labels drawn: x0, y0, x1, y1; a label that would overlap one is left out */
    for (int i = 0; i < w->nbodies && n < MAXL; i++) {
        double x, y;
        if (!label_at(r, w->bodies[i], &x, &y) || x < 0 || y < 0 || x >= W || y >= H) continue;
        if (r->inset_on && x >= iv->vx && y >= iv->vy) continue; /* under the close-up */
        int x0 = (int)x + r->font.px / 2, y0 = (int)y - r->font.px / 2, x1 = x0 + rd_text_width(&r->font, w->bodies[i]->name);
        int clash = 0;
        for (int k = 0; k < n && !clash; k++)
            clash = x0 < box[k][2] && box[k][0] < x1 && y0 - r->font.px < box[k][3] && box[k][1] < y0;
        if (clash) continue;
        box[n][0] = x0; box[n][1] = y0 - r->font.px; box[n][2] = x1; box[n][3] = y0;
        n++;
        rd_text(&r->font, img, W, H, x0, y0, w->bodies[i]->name, GREY);
    }
}

void rd_overlay(fx_renderer *r, const fx_world *w, unsigned char *img, const char *const *lines, int nlines)
{
    int W = r->o.width, H = r->o.height;
    const rd_font *f = &r->font;
    body_labels(r, w, img, W, H);
    for (int i = 0; i < nlines; i++)
        if (lines[i]) rd_text(f, img, W, H, f->px / 2 + 2, f->ascent + f->px / 2 + i * f->line, lines[i], WHITE);
    corner_text(r, img, W, H);
    scale_bar(r, img, W, H);
    int cx, cy, half;
    rd_axes_layout(r, &cx, &cy, &half);
    axes_letters(r, img, W, H, cx, cy, half);
    if (r->inset_on) inset_frame(r, img, W, H);
}
