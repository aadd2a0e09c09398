/* bench/numfmt/numfmt_prev.h — engine/numfmt.c's fx_fmt_double as it was at
 * b9d34cf (the formatter before the fmt2 changes: the same bytes, more
 * instructions), names prefixed prev_, for bench-numfmt's before/after in
 * one run. Not a test oracle (tests/numfmt_ref.h is). Include it in one
 * translation unit only. */
#ifndef FX_NUMFMT_PREV_H
#define FX_NUMFMT_PREV_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* SSE2 is part of x86-64; elsewhere (or with -DFX_NUMFMT_SCALAR, which the
 * tests build too) the digits go through prev_put8 and prev_layout(), the same bytes */
#if defined(__SSE2__) && !defined(FX_NUMFMT_SCALAR)
#define FX_NUMFMT_PREV_SSE2 1
#include <emmintrin.h>
#endif

typedef unsigned __int128 prev_u128; /* m 5^s, once */

static const uint64_t prev_P10[18] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
                                 100000000ull, 1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull,
                                 10000000000000ull, 100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                 100000000000000000ull};

static const uint64_t prev_P5[28] = {1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull,
                                1953125ull, 9765625ull, 48828125ull, 244140625ull, 1220703125ull, 6103515625ull,
                                30517578125ull, 152587890625ull, 762939453125ull, 3814697265625ull,
                                19073486328125ull, 95367431640625ull, 476837158203125ull, 2384185791015625ull,
                                11920928955078125ull, 59604644775390625ull, 298023223876953125ull,
                                1490116119384765625ull, 7450580596923828125ull};

static const char prev_DIG2[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                              "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                              "8081828384858687888990919293949596979899";

/* v < 10^8 as 8 digits */
static inline void prev_put8(char *d, uint32_t v)
{
    uint32_t h = v / 10000, l = v % 10000;
    memcpy(d, prev_DIG2 + 2 * (h / 100), 2);
    memcpy(d + 2, prev_DIG2 + 2 * (h % 100), 2);
    memcpy(d + 4, prev_DIG2 + 2 * (l / 100), 2);
    memcpy(d + 6, prev_DIG2 + 2 * (l % 100), 2);
}

/* The decimal d[0].d[1]..d[n-1] x 10^X (no trailing zeros), as %.17g lays it
 * out. d holds 34 bytes, '0' from d[n] on, and o room for FX_NUMFMT_MAX: the
 * copies are of fixed sizes (inlined moves), the pointer then advances by
 * what counts. */
static int prev_layout(char *o, const char *d, int n, int X)
{
    char *p = o;
    if (X >= -4 && X < 17) {
        if (X >= 0) {
            memcpy(p, d, 17);
            p += X + 1;
            if (n > X + 1) {
                *p = '.';
                memcpy(p + 1, d + X + 1, 16);
                p += n - X;
            }
        } else {
            memcpy(p, "0.000000", 8);
            p += 1 - X;
            memcpy(p, d, 17);
            p += n;
        }
    } else {
        p[0] = d[0];
        p[1] = '.';
        memcpy(p + 2, d + 1, 16);
        p += n > 1 ? n + 1 : 1;
        *p++ = 'e';
        *p++ = X < 0 ? '-' : '+';
        int a = X < 0 ? -X : X;
        if (a >= 100) {
            *p++ = (char)('0' + a / 100);
            a %= 100;
        }
        memcpy(p, prev_DIG2 + 2 * a, 2);
        p += 2;
    }
    *p = 0;
    return (int)(p - o);
}

/* Subnormals and |v| outside (1e-11, 1e17): glibc's correctly rounded 17
 * digits (%.16e), trailing zeros dropped, no search. v > 0, finite. */
static long prev_slow_calls;

static __attribute__((noinline, cold, unused)) int prev_slow(char *o, double v)
{
    prev_slow_calls++;
    char s[40];
    snprintf(s, sizeof s, "%.16e", v);
    char d[34];
    memset(d, '0', sizeof d);
    int n = 0;
    const char *c = s;
    d[n++] = *c++;
    if (*c == '.')
        for (c++; *c != 'e'; c++) d[n++] = *c;
    int X = atoi(c + 1);
    while (n > 1 && d[n - 1] == '0') n--;
    return prev_layout(o, d, n, X);
}

/* Which C = f + dl (dl a small signed integer) parse back to v, that is,
 * lie in v's interval? The exact value is x = f + rem / 2^k, the ulp
 * g / 2^k (0 <= k <= 62, rem < 2^k, g < 2^63). Above x (dl > 0):
 * C - x < g / 2^(k+1) is dl 2^(k+1) < g + 2 rem (< 2^64). Below (dl <= 0):
 * x - C < g / 2^(k+1) (or g / 2^(k+2), a quarter ulp, for which k <= 61) is
 * e 2^(k+1) + 2 rem < g (or e 2^(k+2) + 4 rem < g), e = -dl. On the edge
 * when incl. A product a 2^j < W is a <= (W - 1) >> j, a 2^j <= W is
 * a <= W >> j: no product overflows. So C parses back iff
 * -*below <= dl <= *above, with *below = -1 when not even dl = 0 does. */
static inline void prev_limits(uint64_t rem, int k, uint64_t g, int quarter, int incl, int64_t *above, int64_t *below)
{
    *above = (int64_t)((g + 2 * rem - !incl) >> (k + 1));
    uint64_t t = (rem << (1 + quarter)) + !incl; /* strict a 2^j + t < g is a 2^j + t + 1 <= g */
    *below = t <= g ? (int64_t)((g - t) >> (k + 1 + quarter)) : -1;
}

/* The smallest double >= 10^k, k = -11..17 (exact for k >= 0): a positive
 * double a is >= 10^k iff a >= prev_P10UP[k + 11]. */
static const double prev_P10UP[29] = {
    0x1.5fd7fe1796496p-37, 0x1.b7cdfd9d7bdbbp-34, 0x1.12e0be826d695p-30, 0x1.5798ee2308c3ap-27,
    0x1.ad7f29abcaf49p-24, 0x1.0c6f7a0b5ed8ep-20, 0x1.4f8b588e368f1p-17, 0x1.a36e2eb1c432dp-14,
    0x1.0624dd2f1a9fcp-10, 0x1.47ae147ae147bp-7,  0x1.999999999999ap-4,  0x1.0000000000000p+0,
    0x1.4000000000000p+3,  0x1.9000000000000p+6,  0x1.f400000000000p+9,  0x1.3880000000000p+13,
    0x1.86a0000000000p+16, 0x1.e848000000000p+19, 0x1.312d000000000p+23, 0x1.7d78400000000p+26,
    0x1.dcd6500000000p+29, 0x1.2a05f20000000p+33, 0x1.74876e8000000p+36, 0x1.d1a94a2000000p+39,
    0x1.2309ce5400000p+43, 0x1.6bcc41e900000p+46, 0x1.c6bf526340000p+49, 0x1.1c37937e08000p+53,
    0x1.6345785d8a000p+56};

#ifdef FX_NUMFMT_PREV_SSE2
/* 10^8 H + L (H, L < 10^8) as 16 ASCII digits (SSE2, every x86-64):
 * H and L split into four 4-digit numbers in 16-bit lanes, each into two
 * 2-digit ones (x / 100 = (x 5243) >> 19 for x < 10^4), each of those into
 * two digits (x / 10 = (x 6554) >> 16 for x < 100), bytes in order.
 * Returns them in one vector (digit i in byte i). */
static inline __m128i prev_digits16(uint32_t H, uint32_t L)
{
    uint64_t q = (uint64_t)(H / 10000) | (uint64_t)(H % 10000) << 16 | (uint64_t)(L / 10000) << 32 |
                 (uint64_t)(L % 10000) << 48;
    __m128i x = _mm_cvtsi64_si128((long long)q);
    __m128i y = _mm_srli_epi16(_mm_mulhi_epu16(x, _mm_set1_epi16(5243)), 3);
    __m128i r = _mm_sub_epi16(x, _mm_mullo_epi16(y, _mm_set1_epi16(100)));
    __m128i w = _mm_unpacklo_epi16(y, r); /* eight 2-digit numbers, in order */
    __m128i z = _mm_mulhi_epu16(w, _mm_set1_epi16(6554));
    __m128i u = _mm_sub_epi16(w, _mm_mullo_epi16(z, _mm_set1_epi16(10)));
    __m128i t = _mm_or_si128(z, _mm_slli_epi16(u, 8)); /* tens digit in the low byte: first in memory */
    return _mm_add_epi8(t, _mm_set1_epi8('0'));
}

/* The fast path's prev_layout, as prev_layout() lays it out, written straight into o
 * (stores only: copying from a scratch just written stalls the load):
 * the decimal a.V[0]..V[n-2] x 10^X, a the first digit, V the next 16
 * ('0' past the last digit), |X| < 100. */
static inline int prev_layout16(char *o, char a, __m128i V, int n, int X)
{
    char *p = o;
    if (X >= -4 && X < 17) {
        if (X >= 0) { /* o[1 + i] = V[i] for i < X, '.' at i = X, V[i - 1] after */
            const __m128i idx = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
            __m128i xs = _mm_set1_epi8((char)X), lt = _mm_cmplt_epi8(idx, xs), eq = _mm_cmpeq_epi8(idx, xs);
            __m128i gt = _mm_cmpgt_epi8(idx, xs), S = _mm_slli_si128(V, 1);
            __m128i R = _mm_or_si128(_mm_or_si128(_mm_and_si128(V, lt), _mm_and_si128(_mm_set1_epi8('.'), eq)),
                                     _mm_and_si128(S, gt));
            p[0] = a;
            _mm_storeu_si128((__m128i *)(p + 1), R);
            p[17] = (char)(_mm_extract_epi16(V, 7) >> 8);
            p += n > X + 1 ? n + 1 : X + 1;
        } else {
            memcpy(p, "0.000000", 8);
            p += 1 - X;
            p[0] = a;
            _mm_storeu_si128((__m128i *)(p + 1), V);
            p += n;
        }
    } else {
        p[0] = a;
        p[1] = '.';
        _mm_storeu_si128((__m128i *)(p + 2), V);
        p += n > 1 ? n + 1 : 1;
        *p++ = 'e';
        *p++ = X < 0 ? '-' : '+';
        int e = X < 0 ? -X : X;
        memcpy(p, prev_DIG2 + 2 * e, 2);
        p += 2;
    }
    *p = 0;
    return (int)(p - o);
}

#endif

static int prev_fmt_double(char *buf, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff), neg = (int)(bits >> 63);
    uint64_t fr = bits & ((1ull << 52) - 1);
    char *o = buf;
    *o = '-';
    o += neg;
    if (be == 0x7ff) { /* as glibc prints them: inf, -inf, nan, -nan */
        memcpy(o, fr ? "nan" : "inf", 4);
        return neg + 3;
    }
    if (be == 0) {
        if (fr == 0) {
            *o++ = '0';
            *o = 0;
            return (int)(o - buf);
        }
        return (int)(o - buf) + prev_slow(o, fabs(v));
    }
    /* v in [2^e2, 2^(e2+1)); |v| in [10^-11, 10^17) needs e2 in [-37, 56] */
    int e2 = be - 1023;
    if ((unsigned)(e2 + 37) > 93u) return (int)(o - buf) + prev_slow(o, fabs(v));
    /* X = floor(log10 |v|): X0 = floor(e2 log10 2) (78913 / 2^18 = log10(2) -
     * 2.5e-7, exact for |e2| < 1650; the 64 keeps the shifted value
     * positive), then X0 + 1 if |v| >= 10^(X0+1) */
    int X = ((e2 * 78913 + (64 << 18)) >> 18) - 64;
    X += fabs(v) >= prev_P10UP[X + 12];
    int s = 16 - X;
    if ((unsigned)s > 27u) return (int)(o - buf) + prev_slow(o, fabs(v));
    uint64_t m = fr | 1ull << 52, g = prev_P5[s];
    int E = be - 1075; /* v = m 2^E */
    /* v 10^s = m 5^s 2^-k = f + rem / 2^k in [1e16, 1e17) (f < 2^57): for
     * k > 0, k <= 62 (m 5^27 < 2^116) and rem < 2^62; for k <= 0 (v above
     * about 3e15) it is the integer f, and g = 5^s 2^-k with k = 0 below
     * gives the ulp in the same units. The ulp at this scale is g / 2^k,
     * below 1e17 / 2^52 = 22.2. */
    prev_u128 Xn = (prev_u128)m * g;
    uint64_t xl = (uint64_t)Xn, xh = (uint64_t)(Xn >> 64), f, rem;
    int k = -(E + s);
    if (k > 0) {
        f = xh << (64 - k) | xl >> k;
        rem = xl & ((1ull << k) - 1);
    } else {
        f = xl << -k;
        g <<= -k;
        rem = 0;
        k = 0;
    }
    /* the interval of doubles that parse to v: half an ulp above, half (a
     * quarter below a power of two) below, edges included when m is even */
    int quarter = (fr == 0) & (be > 1), incl = !(m & 1);
    /* The search p = 17, 16, ...: C_p, the exact value rounded half-even to
     * p digits, while C_p parses back (lies in the interval). Two shortcuts
     * give the same last C_p: (1) when C_p is a multiple of 10^(18-p),
     * C_(p-1) = C_p (the exact value is within half of 10^(17-p) of it);
     * (2) the interval is narrower than an ulp, at most 22.2 at this scale,
     * so two distinct candidates from p = 15 on (multiples of 100) never
     * both parse back. So after C_16 and C_15 the search only drops the
     * trailing zeros of the last C_p. */
    /* rounding half-even without branches: with R twice the part dropped
     * (plus 1 if anything is left below it), up iff R + odd > twice the half */
    uint64_t best = f + (2 * rem + (f & 1) > 1ull << k);
    uint64_t q1 = f / 10, r1 = f - 10 * q1, q2 = f / 100, r2 = f - 100 * q2, nzr = rem != 0;
    uint64_t C1 = 10 * (q1 + (2 * r1 + nzr + (q1 & 1) > 10));
    uint64_t C2 = 100 * (q2 + (2 * r2 + nzr + (q2 & 1) > 100));
    /* C_17, or C_16 if it parses back, then C_15 if it does too (when C_16
     * is a multiple of 100, C_15 = C_16); selects, not branches */
    int64_t above, below;
    prev_limits(rem, k, g, quarter, incl, &above, &below);
    int64_t d1 = (int64_t)(C1 - f), d2 = (int64_t)(C2 - f);
    int in1 = (d1 >= -below) & (d1 <= above), in2 = (d2 >= -below) & (d2 <= above);
    uint64_t m1 = 0 - (uint64_t)in1, m2 = 0 - (uint64_t)in2, c = C1 ^ ((C1 ^ C2) & m2);
    best ^= (best ^ c) & m1;
#ifdef FX_NUMFMT_PREV_SSE2
    char a0;
    __m128i V;
    int n;
    if (best >= prev_P10[17]) { /* rounded up to 10^17: the decimal 1 x 10^(X+1) */
        a0 = '1';
        V = _mm_set1_epi8('0');
        n = 1;
        X++;
    } else { /* 17 digits: 1 + 16; n without the trailing zeros */
        uint64_t h9 = best / 100000000u; /* the first 9 digits */
        a0 = (char)('0' + h9 / 100000000u);
        V = prev_digits16((uint32_t)(h9 % 100000000u), (uint32_t)(best % 100000000u));
        /* n: up to the last digit that is not 0 */
        unsigned nz = ~(unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(V, _mm_set1_epi8('0'))) & 0xffffu;
        n = nz ? 33 - __builtin_clz(nz) : 1;
    }
    return (int)(o - buf) + prev_layout16(o, a0, V, n, X);
#else
    char d[34];
    memset(d + 17, '0', 17);
    int n = 17;
    if (best >= prev_P10[17]) { /* rounded up to 10^17: the decimal 1 x 10^(X+1) */
        memset(d, '0', 17);
        d[0] = '1';
        n = 1;
        X++;
    } else { /* 17 digits: 1 + 8 + 8 */
        uint64_t h9 = best / 100000000u;
        d[0] = (char)('0' + h9 / 100000000u);
        prev_put8(d + 1, (uint32_t)(h9 % 100000000u));
        prev_put8(d + 9, (uint32_t)(best % 100000000u));
        while (n > 1 && d[n - 1] == '0') n--;
    }
    return (int)(o - buf) + prev_layout(o, d, n, X);
#endif
}

#endif
