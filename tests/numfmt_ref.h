/* tests/numfmt_ref.h — the reference for tests/test_numfmt_diff.c (and the
 * before/after microbenchmark bench/numfmt): engine/numfmt.c's
 * fx_fmt_double as it was at a8432f6 (the 128-bit search p = 17, 16, ... with
 * a division per p), names prefixed ref_, the slow-call counter dropped.
 * Nothing else changed: the new formatter must give these bytes for every
 * double. Include it in one translation unit only. */
#ifndef FX_NUMFMT_REF_H
#define FX_NUMFMT_REF_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef unsigned __int128 ref_u128;

static const uint64_t ref_P10[18] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
                                 100000000ull, 1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull,
                                 10000000000000ull, 100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                 100000000000000000ull};

static const uint64_t ref_P5[28] = {1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull,
                                1953125ull, 9765625ull, 48828125ull, 244140625ull, 1220703125ull, 6103515625ull,
                                30517578125ull, 152587890625ull, 762939453125ull, 3814697265625ull,
                                19073486328125ull, 95367431640625ull, 476837158203125ull, 2384185791015625ull,
                                11920928955078125ull, 59604644775390625ull, 298023223876953125ull,
                                1490116119384765625ull, 7450580596923828125ull};

static const char ref_DIG2[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                              "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                              "8081828384858687888990919293949596979899";

/* v < 10^8 as 8 digits */
static inline void ref_put8(char *d, uint32_t v)
{
    uint32_t h = v / 10000, l = v % 10000;
    memcpy(d, ref_DIG2 + 2 * (h / 100), 2);
    memcpy(d + 2, ref_DIG2 + 2 * (h % 100), 2);
    memcpy(d + 4, ref_DIG2 + 2 * (l / 100), 2);
    memcpy(d + 6, ref_DIG2 + 2 * (l % 100), 2);
}

/* The decimal d[0].d[1]..d[n-1] x 10^X (no trailing zeros), as %.17g lays it
 * out. d holds 34 bytes, '0' from d[n] on, and o room for FX_NUMFMT_MAX: the
 * copies are of fixed sizes (inlined moves), the pointer then advances by
 * what counts. */
static int ref_layout(char *o, const char *d, int n, int X)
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
        memcpy(p, ref_DIG2 + 2 * a, 2);
        p += 2;
    }
    *p = 0;
    return (int)(p - o);
}

/* Subnormals and |v| outside (1e-11, 1e17): glibc's correctly rounded 17
 * digits (%.16e), trailing zeros dropped, no search. v > 0, finite. */

static int ref_slow(char *o, double v)
{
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
    return ref_layout(o, d, n, X);
}

/* Is C (17-digit scale) ref_inside the interval (A - lo, A + up), all times 2^K? */
static inline int ref_inside(ref_u128 C, int K, ref_u128 A, ref_u128 lo, ref_u128 up, int incl)
{
    ref_u128 Cs = C << K;
    if (Cs >= A) {
        ref_u128 d = Cs - A;
        return d < up || (incl && d == up);
    }
    ref_u128 d = A - Cs;
    return d < lo || (incl && d == lo);
}

static int ref_fmt_double(char *buf, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff), neg = (int)(bits >> 63);
    uint64_t fr = bits & ((1ull << 52) - 1);
    if (be == 0x7ff) {
        const char *s = fr ? (neg ? "-nan" : "nan") : (neg ? "-inf" : "inf");
        size_t n = strlen(s);
        memcpy(buf, s, n + 1);
        return (int)n;
    }
    char *o = buf;
    if (neg) *o++ = '-';
    if (be == 0) {
        if (fr == 0) {
            *o++ = '0';
            *o = 0;
            return (int)(o - buf);
        }
        return (int)(o - buf) + ref_slow(o, fabs(v));
    }
    uint64_t m = fr | 1ull << 52;
    int E = be - 1075; /* v = m 2^E, v in [2^(E+52), 2^(E+53)) */
    /* floor(log10 2^(E+52)): 78913 / 2^18 = log10(2) - 2.5e-7, exact for |E + 52| < 1650 */
    int e2 = E + 52, X = e2 >= 0 ? (e2 * 78913) >> 18 : -((-e2 * 78913 + (1 << 18) - 1) >> 18);
    ref_u128 Xn, F;
    int k, bumped = 0;
    for (;;) {
        int s = 16 - X;
        if (s == 28 && !bumped) { /* the estimate may be one low: try X + 1 first */
            X++;
            bumped = 1;
            continue;
        }
        if (s < 0 || s > 27) return (int)(o - buf) + ref_slow(o, fabs(v));
        Xn = (ref_u128)m * ref_P5[s];
        k = -(E + s);
        F = k > 0 ? Xn >> k : Xn << -k;
        if (F >= ref_P10[17]) X++;
        else if (F < ref_P10[16]) X--;
        else break;
    }
    /* exact: v 10^s = A / 2^K, ulp = U / 2^K */
    int s = 16 - X, K = k > 0 ? k + 2 : 2;
    ref_u128 A = k > 0 ? Xn << 2 : F << 2, U = k > 0 ? (ref_u128)ref_P5[s] << 2 : ((ref_u128)ref_P5[s] << -k) << 2;
    ref_u128 rem = k > 0 ? Xn & (((ref_u128)1 << k) - 1) : 0, half = k > 0 ? (ref_u128)1 << (k - 1) : 1;
    ref_u128 up = U >> 1, lo = (m == 1ull << 52 && be > 1) ? U >> 2 : U >> 1;
    int incl = !(m & 1);
    uint64_t f = (uint64_t)F;
    uint64_t best = f + (rem > half || (rem == half && (f & 1)));
    /* p = 16 first with a constant divisor (most recorded values stop there:
     * a division by a variable costs tens of cycles), then the rest */
    uint64_t q1 = f / 10, r1 = f % 10, C1 = 10 * (q1 + (r1 > 5 || (r1 == 5 && (rem != 0 || (q1 & 1)))));
    if (ref_inside(C1, K, A, lo, up, incl)) {
        best = C1;
        for (int j = 2; j <= 16; j++) {
            uint64_t pj = ref_P10[j], q = f / pj, r = f % pj, h = pj >> 1;
            q += r > h || (r == h && (rem != 0 || (q & 1)));
            uint64_t C = q * pj;
            if (!ref_inside(C, K, A, lo, up, incl)) break;
            best = C;
        }
    }
    char d[34];
    memset(d + 17, '0', 17);
    int n;
    if (best >= ref_P10[17]) { /* rounded up to 10^17: the decimal 1 x 10^(X+1) */
        memset(d, '0', 17);
        d[0] = '1';
        n = 1;
        X++;
    } else { /* 17 digits: 1 + 8 + 8, two at a time */
        uint32_t a = (uint32_t)(best / 10000000000000000ull);
        uint64_t b = best % 10000000000000000ull;
        uint32_t hi = (uint32_t)(b / 100000000u), lo = (uint32_t)(b % 100000000u);
        d[0] = (char)('0' + a);
        ref_put8(d + 1, hi);
        ref_put8(d + 9, lo);
        n = 17;
        while (n > 1 && d[n - 1] == '0') n--;
    }
    return (int)(o - buf) + ref_layout(o, d, n, X);
}

#endif
