/* tests/freq.h — frequency of a sampled oscillation, shared by the oracle tests. */
#ifndef FX_TEST_FREQ_H
#define FX_TEST_FREQ_H

#include <math.h>

/* Frequency (rad/s) of x(t) from its upward zero crossings (linear interpolation). */
static inline double test_freq(const double *x, int n, double dt)
{
    double first = -1, last = -1;
    int k = 0;
    for (int i = 1; i < n; i++)
        if (x[i - 1] < 0 && x[i] >= 0) {
            double t = (i - 1 + x[i - 1] / (x[i - 1] - x[i])) * dt;
            if (first < 0) first = t;
            last = t;
            k++;
        }
    const double two_pi = 6.283185307179586;
    return k > 1 ? two_pi * (k - 1) / (last - first) : NAN;
}

#endif
