/* engine/plot.h — paper-style figures as PNG, drawn with cairo.
 * A figure is a grid of panels; each panel has a title, axis labels, any number
 * of line series (with a legend), optional dashed reference lines, and linear or
 * log axes chosen per panel. Axis ranges are automatic (nice ticks) unless set.
 * Owns only its own memory; never touches a world. Deterministic: the same calls
 * give the same PNG bytes. */
#ifndef FX_PLOT_H
#define FX_PLOT_H

#include "fx.h"

typedef struct fx_plot fx_plot;

enum { FX_PLOT_SOLID = 0, FX_PLOT_DASHED = 1, FX_PLOT_DOTS = 2 };

/* A figure of width x height pixels with rows x cols panels (index row-major). */
fx_plot *fx_plot_new(int width, int height, int rows, int cols);
void fx_plot_free(fx_plot *p);

/* Titles and labels of panel idx (any may be NULL). */
void fx_plot_panel(fx_plot *p, int idx, const char *title, const char *xlabel, const char *ylabel);
void fx_plot_logx(fx_plot *p, int idx, int on);
void fx_plot_logy(fx_plot *p, int idx, int on);
/* Fixes an axis range (otherwise automatic from the data, padded to nice ticks). */
void fx_plot_xrange(fx_plot *p, int idx, double lo, double hi);
void fx_plot_yrange(fx_plot *p, int idx, double lo, double hi);

/* A series of n points; the data are copied. color < 0 picks the next colour of
 * the palette; style is FX_PLOT_SOLID, _DASHED or _DOTS (markers only).
 * label NULL leaves it out of the legend. NaN points break the line. */
void fx_plot_series(fx_plot *p, int idx, const double *x, const double *y, int n,
                    const char *label, int color, int style);
/* Dashed reference lines across the panel, with an optional label. */
void fx_plot_hline(fx_plot *p, int idx, double y, const char *label);
void fx_plot_vline(fx_plot *p, int idx, double x, const char *label);

/* Heat map on panel idx: z[j*nx + i] at (x[i], y[j]) (cell centres, strictly
 * increasing), colour bar labelled zlabel; NaN cells drawn grey. When level is
 * finite, the contour z = level is drawn as a thick black line (e.g. a failure
 * boundary). */
void fx_plot_heatmap(fx_plot *p, int idx, const double *x, int nx, const double *y, int ny,
                     const double *z, const char *zlabel, double level);
/* Histogram bars on panel idx: nbins bins between lo and hi with counts. */
void fx_plot_bars(fx_plot *p, int idx, double lo, double hi, const double *counts, int nbins,
                  const char *label);

/* Writes the PNG; FX_EIO with the path and reason on failure. */
int fx_plot_save(fx_plot *p, const char *png_path, fx_err *err);

#endif
