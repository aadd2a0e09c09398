/* engine/numfmt.h — doubles to text for the CSV recorders: a decimal of at
 * most 17 significant digits that parses back (strtod) to exactly the double
 * given, laid out as printf's %.17g would lay out that decimal (plain
 * notation for exponents -4..16, d.ddde+XX otherwise). Non-finite values
 * print as glibc prints them: inf, -inf, nan, -nan.
 *
 * The digits: for normal doubles with 1e-11 < |v| < 1e17 (where recorded
 * values live), the shortest by this rule: p = 17, then p = 16, 15, ... while
 * the correctly rounded p-digit decimal still parses back to the same double;
 * the first p that does not ends the search. Exact integer arithmetic
 * makes them. Outside that range (subnormals, tiny round-off,
 * huge values): the correctly rounded 17 digits, trailing zeros dropped
 * (glibc's %.16e), which always parse back. Either way the bytes depend on
 * the double alone (tests/test_numfmt.c checks both against glibc on random
 * doubles). */
#ifndef FX_NUMFMT_H
#define FX_NUMFMT_H

#include <stddef.h>

#define FX_NUMFMT_MAX 48 /* bytes a buffer needs (the text is at most 24; fixed-size copies use the rest) */

/* Writes v into buf (>= FX_NUMFMT_MAX bytes), NUL-terminated; returns the
 * length without the NUL. */
int fx_fmt_double(char *buf, double v);

/* A CSV row: v[0], ..., v[n-1] each as fx_fmt_double writes it, ','
 * between them and '\n' after the last (n = 0: "\n" alone), into buf (at
 * least n (FX_NUMFMT_MAX + 1) + 1 bytes), not NUL-terminated; returns its
 * length. The same bytes as fx_fmt_double value by value, faster. */
size_t fx_fmt_row(char *buf, const double *v, int n);

/* fx_fmt_row, and *odd set to 1 when a value of the row is NaN or infinite
 * (left as it was otherwise): the CSV recorder's check of a row
 * (scenarios/series.c) rides on the formatter's own sorting of the values,
 * no second pass over the row. */
size_t fx_fmt_row_odd(char *buf, const double *v, int n, int *odd);

/* How many calls took the glibc path (the unit test checks the exact path
 * did the rest). */
extern long fx_numfmt_slow_calls;

#endif
