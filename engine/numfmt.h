/* engine/numfmt.h — doubles to text for the CSV recorders: the shortest
 * decimal (at most 17 significant digits) that parses back (strtod) to exactly
 * the double given, laid out as printf's %.17g would lay out that decimal
 * (plain notation for exponents -4..16, d.ddde+XX otherwise). Non-finite
 * values print as glibc prints them: inf, -inf, nan, -nan.
 *
 * "Shortest" precisely: p = 17, then p = 16, 15, ... while the correctly
 * rounded p-digit decimal still parses back to the same double; the first p
 * that does not ends the search. Exact integer arithmetic (128-bit) covers
 * normal doubles with 1e-11 < |v| < 1e17; the rest (rare in our outputs) goes
 * through snprintf/strtod with the same rule, so every output is the same
 * bytes whichever path made it (tests/unit/test_numfmt.c checks both against
 * glibc on random doubles). */
#ifndef FX_NUMFMT_H
#define FX_NUMFMT_H

#define FX_NUMFMT_MAX 32 /* bytes a buffer needs, terminating NUL included */

/* Writes v into buf (>= FX_NUMFMT_MAX bytes), NUL-terminated; returns the
 * length without the NUL. */
int fx_fmt_double(char *buf, double v);

/* How many calls took the glibc path (the unit test checks the exact path
 * did the rest). */
extern long fx_numfmt_slow_calls;

#endif
