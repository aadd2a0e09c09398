/* tests/test_numfmt.c — engine/numfmt.c against glibc on 1.2e6 doubles.
 *
 * Oracles: (1) round trip: strtod of the output is bitwise the double given
 * (NaN: a NaN of the same sign); (2) the digits: the output is byte for byte
 * what the rule of numfmt.h gives when glibc makes the digits (printf's %.*e
 * is correctly rounded, strtod correctly parses; in the shortest range the
 * search p = 17, 16, ... stops at the first p whose rounding does not parse
 * back, outside it 17 digits), laid out as %.17g lays out a decimal;
 * non-finite values as glibc's %.10g prints them.
 * Random doubles: a third uniform bit patterns (every exponent, so mostly the
 * glibc fallback), a third log-uniform in [1e-12, 1e18) (the exact 128-bit
 * path), a sixth subnormals, a sixth short decimals and edges (k / 100,
 * 0.02 k, integers, powers of two and ten and their neighbours), where the
 * shortest search goes deep. Negative control: %.10g, the format the CSVs
 * had before, must fail the round trip on this set. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "numfmt.h"

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static uint64_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double from_bits(uint64_t b)
{
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

static uint64_t bits_of(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

/* The reference: glibc's digits under numfmt.h's rule, %.17g's layout. */
static void reference(char *out, double v)
{
    if (!isfinite(v) || v == 0) {
        snprintf(out, 64, "%.10g", v);
        return;
    }
    char s[64], t[64];
    snprintf(s, sizeof s, "%.16e", v);
    double a = fabs(v);
    int shortest = a > 1e-11 && a < 1e17 && a >= 0x1p-1022; /* numfmt.h's range: 1e-11 is below 10^-11 */
    for (int q = 16; shortest && q >= 1; q--) {
        snprintf(t, sizeof t, "%.*e", q - 1, v);
        if (strtod(t, NULL) != v) break;
        strcpy(s, t);
    }
    /* s = [-]d[.ddd]e<X>: rebuild the decimal with %.17g's layout rule,
     * written out independently of numfmt.c's */
    const char *c = s;
    char sign[2] = "";
    if (*c == '-') { sign[0] = '-'; c++; }
    char d[24];
    int n = 0;
    d[n++] = *c++;
    if (*c == '.')
        for (c++; *c != 'e'; c++) d[n++] = *c;
    int X = atoi(strchr(c, 'e') + 1);
    while (n > 1 && d[n - 1] == '0') n--;
    d[n] = 0;
    if (X < -4 || X >= 17) {
        sprintf(out, "%s%c%s%s%se%c%02d", sign, d[0], n > 1 ? "." : "", d + 1, "", X < 0 ? '-' : '+', abs(X));
    } else if (X >= 0) {
        char ip[24], fp[24] = "";
        for (int i = 0; i <= X; i++) ip[i] = i < n ? d[i] : '0';
        ip[X + 1] = 0;
        if (n > X + 1) strcpy(fp, d + X + 1);
        sprintf(out, "%s%s%s%s", sign, ip, fp[0] ? "." : "", fp);
    } else {
        sprintf(out, "%s0.%0*d%s", sign, -X - 1, 0, d);
        if (X == -1) sprintf(out, "%s0.%s", sign, d);
    }
}

static long n_bad_trip, n_bad_ref, n_fast, n_total, n_old_bad;

static void one(double v)
{
    char got[FX_NUMFMT_MAX + 8], want[64];
    memset(got, 'x', sizeof got);
    int len = fx_fmt_double(got, v);
    reference(want, v);
    n_total++;
    double a = fabs(v);
    if (isfinite(v) && a > 1e-11 && a < 1e17 && a >= 0x1p-1022) n_fast++;
    int ok_len = len == (int)strlen(got) && len < FX_NUMFMT_MAX;
    double back = strtod(got, NULL);
    int trip = isnan(v) ? isnan(back) && signbit(back) == signbit(v) : bits_of(back) == bits_of(v);
    if (!trip || !ok_len) {
        if (n_bad_trip++ < 5) printf("round trip: %a -> \"%s\" -> %a (len %d)\n", v, got, back, len);
    }
    if (strcmp(got, want)) {
        if (n_bad_ref++ < 5) printf("digits: %a: got \"%s\" want \"%s\"\n", v, got, want);
    }
    char old[64];
    snprintf(old, sizeof old, "%.10g", v);
    if (isfinite(v) && strtod(old, NULL) != v) n_old_bad++;
}

static double uniform01(void) { return (next() >> 11) * 0x1p-53; }

int main(void)
{
    /* named values: the format's look (the oracle: in the shortest range, Python's repr; outside, %.17g's digits) */
    static const struct { double v; const char *s; } named[] = {
        {0.0, "0"}, {-0.0, "-0"}, {0.1, "0.1"}, {0.02, "0.02"}, {1.0 / 3, "0.3333333333333333"},
        {100000, "100000"}, {1e16, "10000000000000000"}, {1e17, "1e+17"}, {1e-5, "1e-05"},
        {1e-4, "0.0001"}, {17.22, "17.22"}, {-2.5e-9, "-2.5e-09"}, {5e-324, "4.9406564584124654e-324"}, {1e-12, "9.9999999999999998e-13"},
        {1.7976931348623157e308, "1.7976931348623157e+308"}, {0.3, "0.3"}, {1e23, "9.9999999999999992e+22"}, {1e16 + 2, "10000000000000002"}, {123456.789, "123456.789"}, {0.1 + 0.2, "0.30000000000000004"},
    };
    for (size_t i = 0; i < sizeof named / sizeof *named; i++) {
        char got[FX_NUMFMT_MAX];
        fx_fmt_double(got, named[i].v);
        CHECK(!strcmp(got, named[i].s), "%a: got \"%s\" want \"%s\"", named[i].v, got, named[i].s);
    }
    /* non-finite: as glibc's %.10g (what the CSVs printed before) */
    double nf[] = {INFINITY, -INFINITY, NAN, -NAN};
    for (int i = 0; i < 4; i++) {
        char got[FX_NUMFMT_MAX], want[32];
        fx_fmt_double(got, nf[i]);
        snprintf(want, sizeof want, "%.10g", nf[i]);
        CHECK(!strcmp(got, want), "non-finite: got \"%s\" want \"%s\"", got, want);
    }
    const long N = 1200000;
    for (long i = 0; i < N; i++) {
        double v;
        switch (i % 6) {
        case 0: case 1: v = from_bits(next()); break; /* any pattern */
        case 2: case 3: /* log-uniform 1e-12 .. 1e18, random sign */
            v = pow(10.0, -12 + 30 * uniform01());
            if (next() & 1) v = -v;
            break;
        case 4: v = from_bits(next() & 0x800fffffffffffffull); break; /* subnormal */
        default: {
            uint64_t r = next();
            long k = (long)(r >> 40);
            switch (r & 7) {
            case 0: v = k / 100.0; break;
            case 1: v = 0.02 * (double)(k & 0xffff); break;
            case 2: v = (double)k; break;
            case 3: v = ldexp(1.0, (int)(k % 2000) - 1000); break;
            case 4: v = nextafter(ldexp(1.0, (int)(k % 200) - 100), 0); break;
            case 5: v = pow(10.0, (double)(k % 40 - 20)); break;
            case 6: v = nextafter(pow(10.0, (double)(k % 40 - 20)), INFINITY); break;
            default: v = (k % 1000) * 1e-3 + 1e-7 * (double)(k % 7); break;
            }
        }
        }
        one(v);
    }
    printf("%ld doubles, %ld in the exact 128-bit range, %ld round-trip failures, %ld digit mismatches; "
           "%%.10g would fail the round trip on %ld\n", n_total, n_fast, n_bad_trip, n_bad_ref, n_old_bad);
    CHECK(n_bad_trip == 0, "%ld outputs do not parse back to their double", n_bad_trip);
    CHECK(n_bad_ref == 0, "%ld outputs differ from glibc's digits", n_bad_ref);
    CHECK(n_fast > N / 3, "only %ld of %ld in the fast path's range", n_fast, N);
    /* the exact path made every output in its range (else this test compared glibc with itself) */
    CHECK(fx_numfmt_slow_calls <= n_total - n_fast, "%ld glibc-path calls for %ld values outside the exact range",
          fx_numfmt_slow_calls, n_total - n_fast);
    /* negative control: the old format loses digits on most of this set */
    CHECK(n_old_bad > N / 2, "%%.10g failed the round trip on only %ld of %ld", n_old_bad, N);
    return fx_check_report();
}
