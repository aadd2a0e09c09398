/* scenarios/fidelity/spectrum.c — Hann-windowed amplitude spectra with GSL's
 * radix-2 real FFT, and interpolated peaks. */
#include "spectrum.h"

#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>

int fx_spectrum_compute(fx_spectrum *s, const double *x, int n, double dt, fx_err *err)
{
    memset(s, 0, sizeof *s);
    if (n < 8 || !(dt > 0)) return fx_errf(err, FX_EINPUT, "spectrum: %d samples at dt = %g s: need >= 8, dt > 0", n, dt);
    size_t m = 1;
    while (m < 4 * (size_t)n) m <<= 1;
    double *buf = calloc(m, sizeof *buf), mean = 0;
    s->amp = malloc((m / 2) * sizeof *s->amp);
    if (!buf || !s->amp) { free(buf); fx_spectrum_free(s); return fx_errf(err, FX_ENOMEM, "spectrum: out of memory"); }
    for (int i = 0; i < n; i++) mean += x[i] / n;
    for (int i = 0; i < n; i++) buf[i] = (x[i] - mean) * (0.5 - 0.5 * cos(2 * M_PI * i / (n - 1)));
    gsl_fft_real_radix2_transform(buf, 1, m); /* half-complex: re k at k, im k at m - k */
    s->n = (int)(m / 2);
    s->df = 1.0 / (m * dt);
    s->t_rec = n * dt;
    s->amp[0] = fabs(buf[0]) * 4.0 / n;
    for (size_t k = 1; k < m / 2; k++) s->amp[k] = hypot(buf[k], buf[m - k]) * 4.0 / n; /* Hann gain 1/2 */
    free(buf);
    return FX_OK;
}

void fx_spectrum_free(fx_spectrum *s)
{
    free(s->amp);
    s->amp = NULL;
    s->n = 0;
}

static double refine(const fx_spectrum *s, int k)
{
    double a = log(s->amp[k - 1] + 1e-300), b = log(s->amp[k] + 1e-300), c = log(s->amp[k + 1] + 1e-300);
    double den = a - 2 * b + c, d = den < 0 ? 0.5 * (a - c) / den : 0.0;
    return (k + d) * s->df;
}

static int is_peak(const fx_spectrum *s, int k, int w)
{
    for (int j = k - w; j <= k + w; j++)
        if (j >= 0 && j < s->n && j != k && s->amp[j] > s->amp[k]) return 0;
    return 1;
}

int fx_spectrum_peaks(const fx_spectrum *s, double fmin, double rel, double sep_hz, double *f_hz, int maxp)
{
    int k0 = (int)ceil(fmin / s->df), np = 0, w = (int)(sep_hz / s->df + 0.5);
    if (k0 < 1) k0 = 1;
    if (w < 1) w = 1;
    double top = 0;
    for (int k = k0; k < s->n; k++) if (s->amp[k] > top) top = s->amp[k];
    for (int k = k0; k < s->n - 1 && np < maxp; k++)
        if (s->amp[k] >= rel * top && s->amp[k] > s->amp[k - 1] && is_peak(s, k, w)) f_hz[np++] = refine(s, k);
    return np;
}
