/* scenarios/fidelity/spectrum.h — amplitude spectra and their peaks (GSL FFT),
 * for flexode-fidelity's spectra and the tether tests' frequency oracles. */
#ifndef FX_SPECTRUM_H
#define FX_SPECTRUM_H

#include "fx.h"

typedef struct fx_spectrum {
    int n;          /* bins 0 .. n-1, f = k df */
    double df;      /* Hz */
    double *amp;    /* single-sided amplitude (Hann window, mean removed) */
    double t_rec;   /* s, record length n dt */
} fx_spectrum;

/* Spectrum of x[0..n-1] sampled every dt s, zero-padded to a power of two at
 * least 4 n (finer bins to interpolate on). FX_ENOMEM or FX_EINPUT (n < 8). */
int fx_spectrum_compute(fx_spectrum *s, const double *x, int n, double dt, fx_err *err);
void fx_spectrum_free(fx_spectrum *s);

/* Up to maxp peaks above fmin (Hz), in increasing frequency: bins that are
 * the largest within +-sep_hz (4 / record length clears the Hann window's
 * side lobes) and at least rel times the largest amplitude above fmin, each
 * refined by a parabola through log-amplitudes (Gaussian interpolation).
 * Returns how many. */
int fx_spectrum_peaks(const fx_spectrum *s, double fmin, double rel, double sep_hz, double *f_hz, int maxp);

#endif
