/* tests/test_numfmt_diff.c — engine/numfmt.c's fx_fmt_double byte for byte
 * against the formatter it replaced (tests/numfmt_ref.h, a8432f6's code).
 *
 * Oracle: the reference's output (bytes, NUL and returned length) for the
 * same double. That formatter is itself checked against glibc under
 * numfmt.h's rule by tests/test_numfmt.c; this test checks that the faster
 * one keeps every byte, on classes chosen where a shortcut could differ:
 *   bits     uniform bit patterns (every exponent, NaN payloads included)
 *   log      log-uniform in [1e-12, 1e18), random sign (the exact range)
 *   fastexp  a random mantissa at every exponent of the exact range
 *   cents    k / 100            (the search goes deep: 17.22)
 *   fifty    0.02 k             (the time column)
 *   ints     integers: small, below 2^53, in [1e15, 1e17) (ties at p = 16)
 *   pow2     2^e, e = -1074..1023, and 1..3 ulps either side
 *   pow10    strtod("1e<e>"), e = -323..308, and 1..3 ulps either side
 *   short    d-digit decimals (d = 1..17) times 10^e, e = -28..22, +-2 ulps
 *   edge     1e-11 and 1e17 (the exact range's ends), +-1000 ulps
 *   m2p52    mantissa 2^52 (a quarter ulp below), 2^52 + 1, 2^53 - 1
 *   sub      subnormals
 *   tiny     log-uniform in [1e-40, 1e-11), random sign: 17 digits made by
 *            the exact path (fmt_tiny) down to 1e-39, glibc's below; there
 *            the reference is glibc's %.17g itself, checked as well
 *   special  +-0, +-inf, NaNs of random payload and sign
 * Usage: test_numfmt_diff [N [SEED]]: N doubles per class (default 150000,
 * about 2 million in all, a few seconds); the long run by hand is
 * test_numfmt_diff 8000000 (1.04e8 doubles, a few minutes).
 * fx_fmt_row (the CSV row) is checked against the same reference on every
 * one of those doubles, in rows of 0 .. 40 values.
 * Negative controls: glibc's %.17g differs from the reference on most
 * values of the exact-range classes (a formatter with another rule is
 * caught), and the classes reach the deep search (fewer than 15 digits) and
 * the 17-digit stop. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "numfmt.h"
#include "numfmt_ref.h"

static uint64_t rng;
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

static double uniform01(void) { return (next() >> 11) * 0x1p-53; }

static double ulps(double v, int n) /* n ulps away from v (towards +-inf) */
{
    for (; n > 0; n--) v = nextafter(v, INFINITY);
    for (; n < 0; n++) v = nextafter(v, -INFINITY);
    return v;
}

enum { BITS, LOG, FASTEXP, CENTS, FIFTY, INTS, POW2, POW10, SHORT, EDGE, M2P52, SUB, TINY, SPECIAL, NCLASS };
static const char *cname[NCLASS] = {"bits", "log", "fastexp", "cents", "fifty", "ints", "pow2",
                                     "pow10", "short", "edge", "m2p52", "sub", "tiny", "special"};

static double draw(int c, long i)
{
    uint64_t r = next();
    switch (c) {
    case BITS: return from_bits(r);
    case LOG: {
        double v = pow(10.0, -12 + 30 * uniform01());
        return r & 1 ? -v : v;
    }
    case FASTEXP: { /* biased exponents 986..1079: 2^-37 .. 2^56, the exact range and just outside */
        uint64_t be = 986 + (uint64_t)(i % 94);
        return from_bits((r & 0x800fffffffffffffull) | be << 52);
    }
    case CENTS: return (double)(long)(r >> 36) / 100.0 * (r & 1 ? -1 : 1);
    case FIFTY: return 0.02 * (double)(r >> 44);
    case INTS:
        switch (r & 3) {
        case 0: return (double)(r >> 50);
        case 1: return (double)(r >> 11);
        case 2: return (double)(1000000000000000ull + (r >> 8) % 99000000000000000ull);
        default: return -(double)(r >> 30);
        }
    case POW2: return ulps(ldexp(1.0, (int)(i % 2098) - 1074), (int)((r >> 8) % 7) - 3);
    case POW10: {
        char s[16];
        snprintf(s, sizeof s, "1e%d", (int)(i % 632) - 323);
        return ulps(strtod(s, NULL), (int)((r >> 8) % 7) - 3);
    }
    case SHORT: {
        int d = 1 + (int)((r >> 8) % 17), e = (int)((r >> 16) % 51) - 28;
        uint64_t k = next() % 100000000000000000ull, p = 1;
        for (int j = 0; j < d; j++) p *= 10;
        char s[48];
        snprintf(s, sizeof s, "%llue%d", (unsigned long long)(k % p), e);
        return ulps(strtod(s, NULL), (int)((r >> 24) % 5) - 2);
    }
    case EDGE: return ulps(r & 1 ? 1e-11 : 1e17, (int)((r >> 8) % 2001) - 1000) * (r & 2 ? -1 : 1);
    case M2P52: {
        uint64_t be = 1 + (r >> 8) % 2046, fr = (r >> 20) % 3 == 0 ? 0 : (r >> 20) % 3 == 1 ? 1 : (1ull << 52) - 1;
        return from_bits((r & 1ull << 63) | be << 52 | fr);
    }
    case SUB: return from_bits(r & 0x800fffffffffffffull);
    case TINY: {
        double v = pow(10.0, -40 + 29 * uniform01());
        return r & 1 ? -v : v;
    }
    default:
        switch (i % 4) {
        case 0: return r & 1 ? -0.0 : 0.0;
        case 1: return r & 1 ? -INFINITY : INFINITY;
        default: return from_bits((r & 1ull << 63) | 0x7ffull << 52 | ((r >> 12) | 1));
        }
    }
}

/* fx_fmt_row against the reference value by value: rows of 0 .. ROW_MAX
 * values, in turn, of each class's doubles; the reference row is the
 * values' reference texts joined by ',' with '\n' after (record.c's CSV
 * row before fx_fmt_row). */
enum { ROW_MAX = 40, ROW_BYTES = ROW_MAX * (FX_NUMFMT_MAX + 1) + 1 };
static double row_v[ROW_MAX];
static char row_want[ROW_BYTES + 8];
static int row_n, row_len, row_target;
static long rows, row_values, row_bad;

static void row_flush(void)
{
    char got[ROW_BYTES + 8];
    memset(got, 'x', sizeof got);
    if (row_n > 0) row_len--; /* the last comma */
    row_want[row_len++] = '\n';
    long slow0 = fx_numfmt_slow_calls;
    size_t lg = fx_fmt_row(got, row_v, row_n);
    fx_numfmt_slow_calls = slow0; /* the single values' glibc-path calls are counted, below */
    if (lg != (size_t)row_len || memcmp(got, row_want, (size_t)row_len)) {
        if (row_bad++ < 5) printf("row of %d: got \"%.*s\" (%zu) want \"%.*s\" (%d)\n", row_n,
                                  lg <= ROW_BYTES ? (int)lg : 0, got, lg, row_len, row_want, row_len);
    }
    rows++;
    row_values += row_n;
    row_n = row_len = 0;
    row_target = (int)(rows % (ROW_MAX + 1));
}

static void row_add(double v, const char *want, int lw)
{
    while (row_n == row_target) row_flush();
    row_v[row_n++] = v;
    memcpy(row_want + row_len, want, (size_t)lw);
    row_len += lw;
    row_want[row_len++] = ',';
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 150000;
    rng = argc > 2 ? strtoull(argv[2], NULL, 0) : 0x9e3779b97f4a7c15ull;
    if (!rng) rng = 1;
    long total = 0, bad = 0, deep = 0, stop17 = 0, fast = 0;
    for (int c = 0; c < NCLASS; c++) {
        long cbad = 0, cdeep = 0, c17 = 0, cfast = 0, glibc_differs = 0, glibc_n = 0;
        long tiny_n = 0, tiny_glibc = 0, tiny_short = 0, slow0 = fx_numfmt_slow_calls; /* the TINY class */
        for (long i = 0; i < n; i++) {
            double v = draw(c, i);
            char got[FX_NUMFMT_MAX + 8], want[FX_NUMFMT_MAX + 8];
            memset(got, 'x', sizeof got);
            memset(want, 'y', sizeof want);
            int lg = fx_fmt_double(got, v), lw = ref_fmt_double(want, v);
            if (lg != lw || memcmp(got, want, (size_t)lw + 1)) {
                if (cbad++ < 5)
                    printf("%s: %a (%.17g): got \"%.*s\" (%d) want \"%s\" (%d)\n", cname[c], v, v,
                           lg >= 0 && lg < FX_NUMFMT_MAX ? lg : 0, got, lg, want, lw);
            }
            row_add(v, want, lw);
            /* digits the reference printed (mantissa digits, sign, point and exponent aside) */
            int digits = 0;
            for (const char *p = want; *p && *p != 'e'; p++) digits += *p >= '0' && *p <= '9';
            const char *q = want + (want[0] == '-');
            if (q[0] == '0' && q[1] == '.') { /* leading zeros of 0.000ddd do not count */
                for (q += 2; *q == '0'; q++) digits--;
                digits--;
            }
            double a = fabs(v);
            int in_fast = isfinite(v) && a > 1e-11 && a < 1e17 && a >= 0x1p-1022;
            cfast += in_fast;
            if (in_fast && digits < 15) cdeep++;
            if (in_fast && digits == 17) c17++;
            if (c == TINY && isfinite(v) && a >= 1e-39 && a < 1e-11) {
                /* numfmt.h's rule there is %.16e's digits in %.17g's layout: %.17g itself */
                char g[64];
                snprintf(g, sizeof g, "%.17g", v);
                tiny_n++;
                tiny_glibc += strcmp(g, got) != 0;
                /* negative control: where 16 digits would parse back, a formatter with the
                 * shortest rule here prints fewer than the 17 of the reference */
                snprintf(g, sizeof g, "%.16g", v);
                tiny_short += strtod(g, NULL) == v && digits == 17;
            }
            if (in_fast && glibc_n < 2000) {
                char g[64];
                snprintf(g, sizeof g, "%.17g", v);
                glibc_differs += strcmp(g, want) != 0;
                glibc_n++;
            }
        }
        printf("%-8s %ld doubles, %ld in the exact range (%ld of them under 15 digits, %ld of 17), "
               "%ld differ from the reference; %%.17g differs on %ld of %ld\n",
               cname[c], n, cfast, cdeep, c17, cbad, glibc_differs, glibc_n);
        CHECK(cbad == 0, "%s: %ld of %ld outputs differ from the reference", cname[c], cbad, n);
        /* negative control: a formatter with another rule (%.17g) is caught in every class of the exact range
         * (%.17g agrees where 17 digits are needed and the layouts agree: under half of random values) */
        if (c == LOG || c == FASTEXP || c == CENTS || c == FIFTY || c == SHORT)
            CHECK(glibc_differs > glibc_n / 4, "%s: %%.17g differs from the reference on only %ld of %ld", cname[c],
                  glibc_differs, glibc_n);
        if (c == TINY) {
            long slow = fx_numfmt_slow_calls - slow0;
            printf("%-8s %ld in [1e-39, 1e-11): %%.17g differs on %ld; 16 digits would parse back on %ld; "
                   "%ld glibc-path calls\n", cname[c], tiny_n, tiny_glibc, tiny_short, slow);
            CHECK(tiny_glibc == 0, "tiny: %%.17g differs from fx_fmt_double on %ld of %ld", tiny_glibc, tiny_n);
            CHECK(tiny_short > tiny_n / 4, "tiny: only %ld of %ld would print shorter under the shortest rule",
                  tiny_short, tiny_n);
            /* the exact path (fmt_tiny) made them, not the glibc fallback */
            CHECK(tiny_n > n / 2 && slow <= n - tiny_n, "tiny: %ld glibc-path calls for %ld values below 1e-39",
                  slow, n - tiny_n);
        }
        total += n;
        bad += cbad;
        deep += cdeep;
        stop17 += c17;
        fast += cfast;
    }
    row_flush();
    printf("%ld doubles, %ld in the exact range, %ld under 15 digits, %ld of 17 digits, %ld differ\n", total, fast,
           deep, stop17, bad);
    printf("fx_fmt_row: %ld rows of 0 .. %d values, %ld values, %ld rows differ\n", rows, ROW_MAX, row_values, row_bad);
    CHECK(row_bad == 0, "%ld of %ld rows differ from the values' reference texts", row_bad, rows);
    /* every value went through a row (else the row check saw fewer than the single one) */
    CHECK(row_values == total, "rows held %ld values of %ld", row_values, total);
    /* coverage: both ends of the search are reached (else a shortcut in either could go unseen) */
    CHECK(deep > total / 20, "only %ld of %ld reached the deep search", deep, total);
    CHECK(stop17 > total / 40, "only %ld of %ld stopped at 17 digits", stop17, total);
    /* the new formatter's exact path made the values of its range (not the glibc fallback) */
    CHECK(fx_numfmt_slow_calls <= total - fast, "%ld glibc-path calls for %ld values outside the exact range",
          fx_numfmt_slow_calls, total - fast);
    return fx_check_report();
}
