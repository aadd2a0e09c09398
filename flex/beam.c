/* flex/beam.c — clamped-free beam modes (docs/model.md §2), computed, not tabulated.
 *
 * The textbook shape cosh x - cos x - a (sinh x - sin x) loses every digit to
 * cancellation for high modes (a -> 1, cosh x ~ e^x / 2). With d = 1 - a,
 * cosh x - a sinh x = e^-x + d sinh x, and d = (sin k - cos k - e^-k) /
 * (sin k + sinh k) is computed without cancellation. */
#include "flex.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

/* cos k + 1/cosh k: the root equation cosh k cos k = -1 divided by cosh k,
 * well scaled for every k. */
static double root_eq(double k, void *unused)
{
    (void)unused;
    return cos(k) + 1.0 / cosh(k);
}

double fx_cantilever_root(int j)
{
    /* root j lies in ((j-1) pi, j pi): the sign changes once there */
    gsl_function F = {root_eq, NULL};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    double lo = (j - 1) * M_PI + (j == 1 ? 0.5 : 1e-9), hi = j * M_PI, r = 0;
    gsl_root_fsolver_set(s, &F, lo, hi);
    for (int it = 0; it < 200; it++) {
        gsl_root_fsolver_iterate(s);
        r = gsl_root_fsolver_root(s);
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0, 1e-15) == GSL_SUCCESS) break;
    }
    gsl_root_fsolver_free(s);
    return r;
}

/* Unnormalized shape and its second derivative at s for root k. */
static double raw_shape(double k, double s, double *d2)
{
    double a = (cos(k) + cosh(k)) / (sin(k) + sinh(k));
    double d = (sin(k) - cos(k) - exp(-k)) / (sin(k) + sinh(k));
    double x = k * s, e = exp(-x), sh = sinh(x) * d;
    if (d2) *d2 = k * k * (e + sh + cos(x) - a * sin(x));
    return e + sh - cos(x) + a * sin(x);
}

double fx_cantilever_shape(double k, double s, double *d2)
{
    double c = 1.0 / raw_shape(k, 1.0, NULL);
    double f = c * raw_shape(k, s, d2);
    if (d2) *d2 *= c;
    return f;
}

int fx_beam_modes_compute(fx_beam_modes *bm, int n, double l, double ej, double mu, fx_err *err)
{
    if (n < 1 || n > FX_MAX_MODES) return fx_errf(err, FX_EINPUT, "panel.modes = %d: must be 1..%d", n, FX_MAX_MODES);
    gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc(96);
    if (!tab) return fx_errf(err, FX_ENOMEM, "out of memory");
    bm->n = n;
    for (int j = 0; j < n; j++) {
        double k = fx_cantilever_root(j + 1);
        double c = 1.0 / raw_shape(k, 1.0, NULL);
        bm->k[j] = k;
        bm->omega[j] = k * k * sqrt(ej / (mu * l * l * l * l));
        double sf = 0, sff = 0, sxf = 0;
        for (size_t i = 0; i < tab->n; i++) {
            double s, wt;
            gsl_integration_glfixed_point(0.0, 1.0, i, &s, &wt, tab);
            double f = c * raw_shape(k, s, NULL);
            sf += wt * f;
            sff += wt * f * f;
            sxf += wt * s * f;
        }
        bm->I_f[j] = l * sf;
        bm->I_ff[j] = l * sff;
        bm->I_xf[j] = l * l * sxf;
    }
    gsl_integration_glfixed_table_free(tab);
    return FX_OK;
}
