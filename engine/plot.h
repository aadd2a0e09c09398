/* engine/plot.h — paper-style figures as PNG, drawn with cairo.
 * A figure is a grid of panels; each panel has a title, axis labels, any number
 * of line series (with a legend), optional dashed reference lines, and linear or
 * log axes chosen per panel. Axis ranges are automatic (nice ticks) unless set.
 * Owns only its own memory; never touches a world. Deterministic: the same calls
 * give the same PNG bytes.
 *
 * The calls below only record; fx_plot_save lays out and draws. They cannot
 * fail on their own: a bad argument (panel index out of range, NaN range,
 * heat-map centres not increasing, ...) or a failed allocation is remembered,
 * the first one wins, and fx_plot_save returns it (FX_EINPUT or FX_ENOMEM,
 * message naming the call, panel and value) without writing anything. Given a
 * NULL fx_plot the recording calls do nothing. Text is "DejaVu Sans" via cairo's toy API
 * at fixed pixel sizes (title 14, labels 12, ticks 11), sized for 1200x800
 * with 2x2 panels. */
#ifndef FX_PLOT_H
#define FX_PLOT_H

#include "fx.h"

typedef struct fx_plot fx_plot;

enum { FX_PLOT_SOLID = 0, FX_PLOT_DASHED = 1, FX_PLOT_DOTS = 2 };

/* A figure of width x height pixels with rows x cols panels (index row-major).
 * NULL for sizes outside 1..32767 px, grids outside 1..64, or no memory. */
fx_plot *fx_plot_new(int width, int height, int rows, int cols);
void fx_plot_free(fx_plot *p);

/* Titles and labels of panel idx (any may be NULL). */
void fx_plot_panel(fx_plot *p, int idx, const char *title, const char *xlabel, const char *ylabel);
void fx_plot_logx(fx_plot *p, int idx, int on);
void fx_plot_logy(fx_plot *p, int idx, int on);
/* Fixes an axis range (otherwise automatic from the data, padded to nice ticks).
 * Automatic: the extent of everything drawn (series, reference lines, bars
 * with their zero base, heat-map cells) padded 5 %; a heat map fills its frame
 * unpadded; bars stand on 0; a constant gets +-10 % (+-1 at 0, half a decade
 * on log axes). Points outside a fixed range do not widen the other axis.
 * Log axes skip values <= 0; a fixed log range must be > 0 (checked by save). */
void fx_plot_xrange(fx_plot *p, int idx, double lo, double hi);
void fx_plot_yrange(fx_plot *p, int idx, double lo, double hi);

/* A series of n points; the data are copied. color < 0 picks the next colour of
 * the palette; style is FX_PLOT_SOLID, _DASHED or _DOTS (markers only).
 * label NULL leaves it out of the legend. NaN points break the line (so do
 * values <= 0 on a log axis). color >= 0 indexes the 8-colour palette (mod 8:
 * tab10 blue, orange, green, red, purple, brown, pink, cyan). A series with
 * more points than twice the panel width is drawn through the first, min, max
 * and last point of each pixel column: same envelope, ~4 points per column. */
void fx_plot_series(fx_plot *p, int idx, const double *x, const double *y, int n,
                    const char *label, int color, int style);
/* Dashed reference lines across the panel, with an optional label. Unlabelled
 * lines are grey; labelled ones take the panel's next palette colour so the
 * legend can tell them apart. Both count in the automatic range. */
void fx_plot_hline(fx_plot *p, int idx, double y, const char *label);
void fx_plot_vline(fx_plot *p, int idx, double x, const char *label);

/* Heat map on panel idx: z[j*nx + i] at (x[i], y[j]) (cell centres, strictly
 * increasing), colour bar labelled zlabel; NaN cells drawn grey. When level is
 * finite, the contour z = level is drawn as a thick black line (e.g. a failure
 * boundary). Colours: viridis over the finite z range. One heat map per panel:
 * a second call replaces the first. */
void fx_plot_heatmap(fx_plot *p, int idx, const double *x, int nx, const double *y, int ny,
                     const double *z, const char *zlabel, double level);
/* Histogram bars on panel idx: nbins bins between lo and hi with counts
 * (each bin (hi - lo) / nbins wide; filled with the next palette colour,
 * darker outline; on a log y axis bars start at the frame's bottom and counts
 * <= 0 are not drawn). */
void fx_plot_bars(fx_plot *p, int idx, double lo, double hi, const double *counts, int nbins,
                  const char *label);

/* Writes the PNG; FX_EIO with the path and reason on failure ("out/x.png: No
 * such file or directory"). The PNG is written to png_path + ".part" and then
 * renamed, so a failed save leaves no half file under png_path. The plot is
 * not changed: saving again gives the same bytes. */
int fx_plot_save(fx_plot *p, const char *png_path, fx_err *err);

#endif
