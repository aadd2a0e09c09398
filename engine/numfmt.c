/* engine/numfmt.c — shortest round-trip decimal of a double (numfmt.h).
 *
 * The fast path is exact integer arithmetic: a normal double is v = m 2^E
 * (m < 2^53). With X = floor(log10 v) (from the exponent and one compare)
 * and s = 16 - X, the scaled value v 10^s = m 5^s 2^(E+s) lies in
 * [1e16, 1e17); for 0 <= s <= 27, m 5^s is one 64 x 64 -> 128-bit product,
 * whose integer part f, fraction rem / 2^k and the rounding interval of v
 * (half an ulp each side, a quarter below a power of two) are then compared
 * exactly in 64-bit words. A candidate decimal C (17 digits) parses back to
 * v iff it lies strictly inside that interval, or on its edge when m is even
 * (strtod rounds ties to even). The search needs two candidates at most
 * (see fmt_normal), the digits are made 16 at a time (SSE2). For
 * 28 <= s <= 55 (1e-39 <= |v| < 1e-11, where the rule is 17 digits) m 5^s
 * takes two products (fmt_tiny); subnormals and |v| >= 1e17 go through
 * glibc (slow). fx_fmt_double itself only sorts the double out: NaN, inf
 * and 0 there, the rest by a jump. The tests (tests/test_numfmt.c against
 * glibc, tests/test_numfmt_diff.c against the previous formatter) check
 * the bytes; docs/performance.md, "The CSV formatter", has the figures. */
#include "numfmt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* SSE2 is part of x86-64; elsewhere (or with -DFX_NUMFMT_SCALAR, which the
 * tests build too) the digits go through put8 and layout(), the same bytes */
#if defined(__SSE2__) && !defined(FX_NUMFMT_SCALAR)
#define FX_NUMFMT_SSE2 1
#include <emmintrin.h>
#endif

typedef unsigned __int128 u128; /* m 5^s, once */

static const uint64_t P5[28] = {1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull,
                                1953125ull, 9765625ull, 48828125ull, 244140625ull, 1220703125ull, 6103515625ull,
                                30517578125ull, 152587890625ull, 762939453125ull, 3814697265625ull,
                                19073486328125ull, 95367431640625ull, 476837158203125ull, 2384185791015625ull,
                                11920928955078125ull, 59604644775390625ull, 298023223876953125ull,
                                1490116119384765625ull, 7450580596923828125ull};

static const char DIG2[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                              "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                              "8081828384858687888990919293949596979899";

/* v < 10^8 as 8 digits */
static inline void put8(char *d, uint32_t v)
{
    uint32_t h = v / 10000, l = v % 10000;
    memcpy(d, DIG2 + 2 * (h / 100), 2);
    memcpy(d + 2, DIG2 + 2 * (h % 100), 2);
    memcpy(d + 4, DIG2 + 2 * (l / 100), 2);
    memcpy(d + 6, DIG2 + 2 * (l % 100), 2);
}

/* The decimal d[0].d[1]..d[n-1] x 10^X (no trailing zeros), as %.17g lays it
 * out. d holds 34 bytes, '0' from d[n] on, and o room for FX_NUMFMT_MAX: the
 * copies are of fixed sizes (inlined moves), the pointer then advances by
 * what counts. */
static int layout(char *o, const char *d, int n, int X)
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
        memcpy(p, DIG2 + 2 * a, 2);
        p += 2;
    }
    *p = 0;
    return (int)(p - o);
}

/* Subnormals, |v| < 1e-39 and |v| >= 1e17: glibc's correctly rounded 17
 * digits (%.16e), trailing zeros dropped, no search. v > 0, finite. */
long fx_numfmt_slow_calls;

static __attribute__((noinline, cold)) int slow(char *o, double v)
{
    fx_numfmt_slow_calls++;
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
    return layout(o, d, n, X);
}

/* The glibc path with the sign: returns the whole length. v finite, not 0. */
static __attribute__((noinline, cold)) int slow_signed(char *buf, double v)
{
    int neg = signbit(v) != 0;
    buf[0] = '-';
    return neg + slow(buf + neg, fabs(v));
}

/* Which C = f + dl (dl a small signed integer) parse back to v, that is,
 * lie in v's interval? The exact value is x = f + rem / 2^k, the ulp
 * g / 2^k (0 <= k <= 62, rem < 2^k, g < 2^63), tw = 2 rem. Above x
 * (dl > 0): C - x < g / 2^(k+1) is dl 2^(k+1) < g + tw, or <= on the
 * edge (incl): dl 2^(k+1) <= W + tw with W = g - !incl (< 2^64). Below
 * (dl <= 0, e = -dl): x - C < g / 2^(k+1) is e 2^(k+1) + tw <= W; a
 * quarter ulp (below a power of two), x - C < g / 2^(k+2), is
 * 2 (e 2^(k+1) + tw) < g (<= when incl), e 2^(k+1) + tw <= W >> 1. So C
 * parses back iff -*below <= dl <= *above, with *below = -1 when not even
 * dl = 0 does; no product overflows. */
static inline void limits(uint64_t tw, int k, uint64_t g, int quarter, int incl, int64_t *above, int64_t *below)
{
    uint64_t W = g - !incl, Wb = W >> quarter;
    *above = (int64_t)((W + tw) >> (k + 1));
    *below = (int64_t)(((Wb - tw) >> (k + 1)) | (0 - (uint64_t)(tw > Wb))); /* -1 if tw > Wb */
}

/* The smallest double >= 10^k, k = -39..17 (exact for k >= 0): a positive
 * double a is >= 10^k iff a >= P10UP[k + 39]. */
static const double P10UP[57] = {
    0x1.5c72fb1552d84p-130, 0x1.b38fb9daa78e5p-127, 0x1.1039d428a8b8fp-123, 0x1.54484932d2e73p-120,
    0x1.a95a5b7f87a0fp-117, 0x1.09d8792fb4c4ap-113, 0x1.4c4e977ba1f5cp-110, 0x1.9f623d5a8a733p-107,
    0x1.039d665896880p-103, 0x1.4484bfeebc2a0p-100, 0x1.95a5efea6b348p-97,  0x1.fb0f6be50601ap-94,
    0x1.3ce9a36f23c10p-90,  0x1.8c240c4aecb14p-87,  0x1.ef2d0f5da7dd9p-84,  0x1.357c299a88ea8p-80,
    0x1.82db34012b252p-77,  0x1.e392010175ee6p-74,  0x1.2e3b40a0e9b50p-70,  0x1.79ca10c924224p-67,
    0x1.d83c94fb6d2adp-64,  0x1.2725dd1d243acp-60,  0x1.70ef54646d497p-57,  0x1.cd2b297d889bdp-54,
    0x1.203af9ee75616p-50,  0x1.6849b86a12b9cp-47,  0x1.c25c268497682p-44,  0x1.19799812dea12p-40,
    0x1.5fd7fe1796496p-37,  0x1.b7cdfd9d7bdbbp-34,  0x1.12e0be826d695p-30,  0x1.5798ee2308c3ap-27,
    0x1.ad7f29abcaf49p-24,  0x1.0c6f7a0b5ed8ep-20,  0x1.4f8b588e368f1p-17,  0x1.a36e2eb1c432dp-14,
    0x1.0624dd2f1a9fcp-10,  0x1.47ae147ae147bp-7,   0x1.999999999999ap-4,   0x1.0000000000000p+0,
    0x1.4000000000000p+3,   0x1.9000000000000p+6,   0x1.f400000000000p+9,   0x1.3880000000000p+13,
    0x1.86a0000000000p+16,  0x1.e848000000000p+19,  0x1.312d000000000p+23,  0x1.7d78400000000p+26,
    0x1.dcd6500000000p+29,  0x1.2a05f20000000p+33,  0x1.74876e8000000p+36,  0x1.d1a94a2000000p+39,
    0x1.2309ce5400000p+43,  0x1.6bcc41e900000p+46,  0x1.c6bf526340000p+49,  0x1.1c37937e08000p+53,
    0x1.6345785d8a000p+56};

/* 5^s for s = 28..55 (above 2^64, below 2^128) as {high, low} 64-bit words */
static const uint64_t P5W[28][2] = {
    {0x2ull, 0x4fce5e3e2502611ull},           {0xaull, 0x18f07d736b90be55ull},
    {0x32ull, 0x7cb2734119d3b7a9ull},         {0xfcull, 0x6f7c40458122964dull},
    {0x4eeull, 0x2d6d415b85acef81ull},        {0x18a6ull, 0xe32246c99c60ad85ull},
    {0x7b42ull, 0x6fab61f00de36399ull},       {0x2684cull, 0x2e58e9b04570f1fdull},
    {0xc097cull, 0xe7bc90715b34b9f1ull},      {0x3c2f70ull, 0x86aed236c807a1b5ull},
    {0x12ced32ull, 0xa16a1b11e8262889ull},    {0x5e0a1fdull, 0x2712875988becaadull},
    {0x1d6329f1ull, 0xc35ca4bfabb9f561ull},   {0x92efd1b8ull, 0xd0cf37be5aa1cae5ull},
    {0x2deaf189cull, 0x140c16b7c528f679ull},  {0xe596b7b0cull, 0x643c7196d9ccd05dull},
    {0x47bf19673dull, 0xf52e37f2410011d1ull}, {0x166bb7f0435ull, 0xc9e717bb45005915ull},
    {0x701a97b150cull, 0xf18376a85901bd69ull}, {0x23084f676940ull, 0xb7915149bd08b30dull},
    {0xaf298d050e43ull, 0x95d69670b12b7f41ull}, {0x36bcfc1194751ull, 0xed30f03375d97c45ull},
    {0x111b0ec57e6499ull, 0xa1f4b1014d3f6d59ull}, {0x558749db77f700ull, 0x29c77506823d22bdull},
    {0x1aba4714957d300ull, 0xd0e549208b31adb1ull}, {0x85a36366eb71f04ull, 0x147a6da2b7f86475ull},
    {0x29c30f1029939b14ull, 0x6664242d97d9f649ull}, {0xd0cf4b50cfe20765ull, 0xfff4b4e3f741cf6dull}};

#ifdef FX_NUMFMT_SSE2
/* A vector constant the compiler cannot see: GCC turns a multiplication by
 * a constant into shifts and adds (six instructions for x 100), one pmullw
 * does it. */
static inline __m128i opaque(__m128i c)
{
    __asm__("" : "+x"(c));
    return c;
}

/* 10^8 H + L (H, L < 10^8) as 16 ASCII digits (SSE2, every x86-64): H and
 * L in the two 64-bit lanes, each split into two 4-digit numbers (x / 10^4
 * = (x 3518437209) >> 45 for x < 2^32), the four gathered into 16-bit
 * lanes, each split into two 2-digit ones (x / 100 = (x 5243) >> 19 for
 * x < 10^4), each of those into two digits (x / 10 = (x 6554) >> 16 for
 * x < 100), bytes in order. Returns them in one vector (digit i in byte i). */
static inline __m128i digits16(uint32_t H, uint32_t L)
{
    __m128i x = _mm_unpacklo_epi64(_mm_cvtsi32_si128((int)H), _mm_cvtsi32_si128((int)L));
    __m128i q = _mm_srli_epi64(_mm_mul_epu32(x, _mm_set1_epi32((int)3518437209u)), 45);
    __m128i r = _mm_sub_epi32(x, _mm_mul_epu32(q, _mm_set1_epi32(10000)));
    /* 32-bit lanes 0 and 2: q | r << 16; lanes 0, 2 to 0, 1: the 16-bit lanes
     * H / 10^4, H % 10^4, L / 10^4, L % 10^4 */
    x = _mm_shuffle_epi32(_mm_or_si128(q, _mm_slli_epi32(r, 16)), _MM_SHUFFLE(3, 1, 2, 0));
    __m128i y = _mm_srli_epi16(_mm_mulhi_epu16(x, _mm_set1_epi16(5243)), 3);
    r = _mm_sub_epi16(x, _mm_mullo_epi16(y, opaque(_mm_set1_epi16(100))));
    __m128i w = _mm_unpacklo_epi16(y, r); /* eight 2-digit numbers, in order */
    __m128i z = _mm_mulhi_epu16(w, _mm_set1_epi16(6554));
    __m128i u = _mm_sub_epi16(w, _mm_mullo_epi16(z, opaque(_mm_set1_epi16(10))));
    __m128i t = _mm_or_si128(z, _mm_slli_epi16(u, 8)); /* tens digit in the low byte: first in memory */
    return _mm_add_epi8(t, _mm_set1_epi8('0'));
}

/* layout16's byte masks for 0 <= X <= 16, 16 bytes read at MASK + 16 - X:
 * 0xff in the bytes i < X, 0 in the rest; 32 bytes further on, '.' in byte
 * X and 0xff elsewhere (a byte minimum with it puts the point in: every
 * digit is above '.') */
static const signed char MASK[64] = {
    -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, '.', -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
    -1, -1, -1, -1};
/* "e-40" ... "e+17": the exponent X in 4 bytes at EXP4 + 4 (X + 40) */
static const char EXP4[233] = "e-40e-39e-38e-37e-36e-35e-34e-33e-32e-31e-30e-29e-28e-27e-26e-25e-24e-23e-22e-21"
                              "e-20e-19e-18e-17e-16e-15e-14e-13e-12e-11e-10e-09e-08e-07e-06e-05e-04e-03e-02e-01"
                              "e+00e+01e+02e+03e+04e+05e+06e+07e+08e+09e+10e+11e+12e+13e+14e+15e+16e+17";

/* The fast path's layout, as layout() lays it out, written straight into o
 * (stores only: copying from a scratch just written stalls the load):
 * the decimal a.V[0]..V[n-2] x 10^X, a the first digit, V the next 16
 * ('0' past the last digit), -40 <= X <= 17, then term (0 for a string,
 * ',' in a row). Where stores overlap, the later one wins. Returns where
 * term went (the text's end: the row goes on after it, no length to add
 * up). */
static inline char *layout16(char *o, char a, __m128i V, int n, int X, char term)
{
    char *p = o;
    if ((unsigned)X < 17u) { /* plain: o[1 + i] = V[i] for i < X, '.' at i = X, V[i - 1] after */
        const signed char *mk = MASK + 16 - X;
        __m128i lt = _mm_loadu_si128((const __m128i *)mk);
        /* S[i] = V[i - 1], S[0] = '0' (not 0: the minimum below must give '.' at X = 0) */
        __m128i S = _mm_or_si128(_mm_slli_si128(V, 1), _mm_cvtsi32_si128('0'));
        __m128i R = _mm_or_si128(_mm_and_si128(lt, V), _mm_andnot_si128(lt, S)); /* V before X, S from X on */
        R = _mm_min_epu8(R, _mm_loadu_si128((const __m128i *)(mk + 32)));
        p[0] = a;
        _mm_storeu_si128((__m128i *)(p + 2), V); /* o[17] = V[15] */
        _mm_storeu_si128((__m128i *)(p + 1), R);
        p += n > X + 1 ? n + 1 : X + 1;
    } else if (X >= -4) { /* 0.000ddd (X < 0) */
        memcpy(p, "0.000000", 8);
        p += 1 - X;
        p[0] = a;
        _mm_storeu_si128((__m128i *)(p + 1), V);
        p += n;
    } else { /* d.ddde-XX (or 1e+17) */
        p[0] = a;
        p[1] = '.';
        _mm_storeu_si128((__m128i *)(p + 2), V);
        p += n > 1 ? n + 1 : 1;
        memcpy(p, EXP4 + 4 * (X + 40), 4);
        p += 4;
    }
    *p = term;
    return p;
}
#endif

/* X0[be - 893] = floor(e2 log10 2) for the biased exponents be = 893..1079
 * of the exact paths (e2 = be - 1023), made at compile time: 78913 / 2^18 =
 * log10(2) - 2.5e-7 gives it exactly for |e2| < 1650 (the 64 keeps the
 * dividend positive, so / is floor); a load instead of the multiply and
 * shifts at every value. Entries past 1079 are not read. */
#define X0F(be) ((((be) - 1023) * 78913 + (64 << 18)) / (1 << 18) - 64)
#define X0_1(b) X0F(b)
#define X0_4(b) X0_1(b), X0_1((b) + 1), X0_1((b) + 2), X0_1((b) + 3)
#define X0_16(b) X0_4(b), X0_4((b) + 4), X0_4((b) + 8), X0_4((b) + 12)
static const int8_t X0[192] = {X0_16(893), X0_16(909), X0_16(925), X0_16(941), X0_16(957), X0_16(973),
                               X0_16(989), X0_16(1005), X0_16(1021), X0_16(1037), X0_16(1053), X0_16(1069)};

/* C_16 - f and C_15 - f from f mod 1000 (the last two digits r2, the
 * parity of the third and, for Z15, the third itself) and whether anything
 * is left below f (nzr): index 2 (f mod 1000) + nzr. r1 = f mod 10, t the
 * tens digit; rounded half-even (up iff twice the part dropped, plus nzr,
 * plus the parity of what is kept, exceeds twice the half): C_16 - f = 10
 * up - r1 with up = 2 r1 + nzr + (t & 1) > 10, C_15 - f = 100 up - r2 with
 * up = 2 r2 + nzr + par > 100. Z15: 16 when C_15 ends in 000 (its last
 * three digits are those of (f mod 1000) + (C_15 - f), in [0, 1000]), 1
 * otherwise: what C_15 takes off 16 digits (fmt_normal_body's nk). The
 * macros compute each entry at compile time. */
#define CR3(i) ((i) / 2 % 1000)
#define CR2(i) (CR3(i) % 100)
#define CR1(i) (CR2(i) % 10)
#define CNZ(i) ((i) % 2)
#define CAND1(i) (10 * (2 * CR1(i) + CNZ(i) + CR2(i) / 10 % 2 > 10) - CR1(i))
#define CAND2(i) (100 * (2 * CR2(i) + CNZ(i) + CR3(i) / 100 % 2 > 100) - CR2(i))
#define CAND_2(i) {CAND1(i), CAND2(i)}, {CAND1((i) + 1), CAND2((i) + 1)}
#define CAND_10(i) CAND_2(i), CAND_2((i) + 2), CAND_2((i) + 4), CAND_2((i) + 6), CAND_2((i) + 8)
#define CAND_50(i) CAND_10(i), CAND_10((i) + 10), CAND_10((i) + 20), CAND_10((i) + 30), CAND_10((i) + 40)
#define CAND_200(i) CAND_50(i), CAND_50((i) + 50), CAND_50((i) + 100), CAND_50((i) + 150)
#define CAND_1000(i) CAND_200(i), CAND_200((i) + 200), CAND_200((i) + 400), CAND_200((i) + 600), CAND_200((i) + 800)
static const int8_t CAND[2000][2] = {CAND_1000(0), CAND_1000(1000)};
#define Z15E(i) ((CR3(i) + CAND2(i)) % 1000 == 0 ? 16 : 1)
#define Z15_2(i) Z15E(i), Z15E((i) + 1)
#define Z15_10(i) Z15_2(i), Z15_2((i) + 2), Z15_2((i) + 4), Z15_2((i) + 6), Z15_2((i) + 8)
#define Z15_50(i) Z15_10(i), Z15_10((i) + 10), Z15_10((i) + 20), Z15_10((i) + 30), Z15_10((i) + 40)
#define Z15_200(i) Z15_50(i), Z15_50((i) + 50), Z15_50((i) + 100), Z15_50((i) + 150)
#define Z15_1000(i) Z15_200(i), Z15_200((i) + 200), Z15_200((i) + 400), Z15_200((i) + 600), Z15_200((i) + 800)
static const uint8_t Z15[2000] = {Z15_1000(0), Z15_1000(1000)};

/* The decimal 10^8 h9 + lo (h9 < 10^9 the first nine of 17 digits, lo <
 * 10^8 the last eight; or h9 = 10^9, lo = 0: 10^17) times 10^(X - 16), as
 * text followed by term; -40 <= X <= 16. nk: its digits without the
 * trailing zeros when the caller knows them (fmt_normal_body), 0 to count
 * them here. Returns where term went. */
static inline __attribute__((always_inline)) char *emit(char *o, uint64_t h9, uint32_t lo, int X, char term, int nk)
{
#ifdef FX_NUMFMT_SSE2
    char a0;
    __m128i V;
    int n;
    if (h9 >= 1000000000u) { /* rounded up to 10^17: the decimal 1 x 10^(X+1) */
        a0 = '1';
        V = _mm_set1_epi8('0');
        n = 1;
        X++;
    } else { /* 17 digits: 1 + 16; n without the trailing zeros */
        uint32_t h = (uint32_t)h9, a = h / 100000000u;
        a0 = (char)('0' + a);
        V = digits16(h - a * 100000000u, lo);
        /* n: up to the last digit that is not 0, given (nk: then the
         * layout's length does not wait for the digits' vector chain) or
         * counted from the digits (2 nz + 1: n = 1 when all are) */
        if (__builtin_expect(nk != 0, 1)) n = nk;
        else {
            unsigned nz = ~(unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(V, _mm_set1_epi8('0'))) & 0xffffu;
            n = 32 - __builtin_clz(2 * nz + 1);
        }
    }
    return layout16(o, a0, V, n, X, term);
#else
    char d[34];
    memset(d + 17, '0', 17);
    int n = 17;
    (void)nk; /* the portable path counts the zeros itself */
    if (h9 >= 1000000000u) { /* rounded up to 10^17: the decimal 1 x 10^(X+1) */
        memset(d, '0', 17);
        d[0] = '1';
        n = 1;
        X++;
    } else { /* 17 digits: 1 + 8 + 8 */
        uint32_t h = (uint32_t)h9, a = h / 100000000u;
        d[0] = (char)('0' + a);
        put8(d + 1, h - a * 100000000u);
        put8(d + 9, lo);
        while (n > 1 && d[n - 1] == '0') n--;
    }
    char *p = o + layout(o, d, n, X);
    *p = term;
    return p;
#endif
}

/* 1e-39 <= |v| < 1e-11 (X = -39..-12, s = 16 - X = 28..55): numfmt.h's
 * rule there is the correctly rounded 17 digits (glibc's %.16e), which the
 * same exact arithmetic gives with 5^s in two words: m 5^s < 2^181 (three
 * words), f = m 5^s >> k with k = -(E + s) in [61, 125] (f in [1e16, 1e17)),
 * rounded half-even on the remainder. A tail of recorded values lives here
 * (round-off, momenta near 0). */
static __attribute__((noinline)) int fmt_tiny(char *buf, double v, int X)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff), neg = (int)(bits >> 63), s = 16 - X, k = 1075 - be - s;
    uint64_t m = (bits & ((1ull << 52) - 1)) | 1ull << 52;
    u128 lp = (u128)m * P5W[s - 28][1], hp = (u128)m * P5W[s - 28][0];
    u128 T = hp + (uint64_t)(lp >> 64); /* m 5^s = 2^64 T + w0 */
    uint64_t w0 = (uint64_t)lp, f;
    u128 rem, half;
    if (k >= 64) {
        u128 q = T >> (k - 64);
        f = (uint64_t)q;
        rem = (T - (q << (k - 64))) << 64 | w0;
        half = (u128)1 << (k - 1);
    } else {
        f = (uint64_t)(T << (64 - k)) | w0 >> k;
        rem = w0 & ((1ull << k) - 1);
        half = (u128)1 << (k - 1);
    }
    f += rem > half || (rem == half && (f & 1)); /* half-even (a tie needs 60 trailing zero bits in m 5^s: none) */
    uint64_t h9 = f / 100000000u;
    buf[0] = '-';
    return (int)(emit(buf + neg, h9, (uint32_t)(f - h9 * 100000000u), X, 0, 0) - buf);
}

/* Normal doubles with 2^-130 <= |v| < 2^57: the exact path for |v| in
 * [1e-11, 1e17), fmt_tiny() below, slow_signed() for the rest; the text,
 * then term (0: fx_fmt_double's NUL, ',': fx_fmt_row's comma). Returns
 * where term went. */
static inline __attribute__((always_inline)) char *fmt_normal_body(char *buf, double v, char term)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff);
    /* X = floor(log10 |v|): X0 = floor(e2 log10 2) (the table), then X0 + 1
     * if |v| >= 10^(X0+1) */
    int X = X0[be - 893];
    X += fabs(v) >= P10UP[(unsigned)(X + 40)]; /* (unsigned: no sign extension) */
    int s = 16 - X;
    if ((unsigned)s > 27u) {
        char *p = buf + (s >= 28 && s <= 55 ? fmt_tiny(buf, v, X) : slow_signed(buf, v));
        *p = term;
        return p;
    }
    uint64_t fr = bits & ((1ull << 52) - 1), m = fr | 1ull << 52, g = P5[(unsigned)s];
    /* v = m 2^E, E = be - 1075; v 10^s = m 5^s 2^-k = f + rem / 2^k in
     * [1e16, 1e17) (f < 2^57), k = -(E + s): for k > 0, k <= 62
     * (m 5^27 < 2^116) and rem < 2^62; for k <= 0 (v above about 3e15) it is
     * the integer f, and g = 5^s 2^-k with k = 0 below gives the ulp in the
     * same units. The ulp at this scale is g / 2^k, below 1e17 / 2^52 = 22.2. */
    int k = 1075 - be - s;
    u128 Pm = (u128)m * g;
    uint64_t xl = (uint64_t)Pm, xh = (uint64_t)(Pm >> 64), f, rem;
    if (k > 0) {
        f = xh << (64 - k) | xl >> k;
        rem = xl - (f << k); /* the low k bits of xl */
    } else {
        f = xl << -k;
        g <<= -k;
        rem = 0;
        k = 0;
    }
    /* The search p = 17, 16, ...: C_p, the exact value rounded half-even to
     * p digits, while C_p parses back (lies in the interval). Two shortcuts
     * give the same last C_p: (1) when C_p is a multiple of 10^(18-p),
     * C_(p-1) = C_p (the exact value is within half of 10^(17-p) of it);
     * (2) the interval is narrower than an ulp, at most 22.2 at this scale,
     * so two distinct candidates from p = 15 on (multiples of 100) never
     * both parse back. So after C_16 and C_15 the search only drops the
     * trailing zeros of the last C_p.
     * The interval of doubles that parse to v first: half an ulp above,
     * half (a quarter below a power of two) below, edges included when m is
     * even; C = f + d parses back iff -below <= d <= above, one unsigned
     * compare (above + below >= 0: C_17 always parses back). */
    uint64_t tw = 2 * rem;
    int64_t above, below;
    limits(tw, k, g, fr == 0, !(m & 1), &above, &below); /* a power of two: fr == 0 (be > 1 here) */
    uint64_t span = (uint64_t)(above + below);
    /* C_17 - f: half-even, up iff twice the fraction plus the parity of f
     * exceeds 1 */
    int64_t d0 = tw + (f & 1) > 1ull << k;
    /* f = 10^8 h9 + l8 (h9 the first nine digits): C_16 and C_15 are f plus
     * an offset (CAND) that changes the last two digits and may carry into
     * the others */
    uint64_t h9 = f / 100000000u;
    uint32_t l8 = (uint32_t)(f - h9 * 100000000u), i = 2 * (l8 % 1000) + (rem != 0);
    int64_t d1 = CAND[i][0], d2 = CAND[i][1]; /* all offsets 64-bit: one sign extension each */
    int in1 = (uint64_t)(d1 + below) <= span, in2 = (uint64_t)(d2 + below) <= span;
    /* C_17, or C_16 if it parses back, then C_15 if it does too: selects */
    /* (a mask for the second: as a ?: GCC makes it a branch, mispredicted) */
    int64_t c = in2 ? d2 : d1, m1 = -(int64_t)in1;
    uint32_t lo = l8 + (uint32_t)(d0 ^ ((d0 ^ c) & m1)); /* in [0, 10^8]: the offset >= -(f mod 100) */
    uint32_t cy = lo >= 100000000u;
    int neg = (int)(bits >> 63); /* the sign bit (v is not 0 here) */
    buf[0] = '-';
    /* The digits without trailing zeros, known here without the digits
     * but where C_15 is kept and ends in 000: C_17 kept (C_16 does not
     * parse back) does not end in 0, or C_16 = C_17 would (the exact value
     * is within half a unit of C_17, so a multiple of 10 there is also the
     * nearest), and C_16 kept but not C_15 does not end in 00, likewise;
     * C_15 ends in 00. So n = 17, 16 or 15, by arithmetic on in1 and in2
     * (as ?: GCC makes branches of it, mispredicted), and 0 (emit counts
     * them from the digits) when C_15 ends in 000: rare but for the
     * columns whose values have few digits, where it follows the column. */
    uint32_t L = lo - cy * 100000000u;
    /* whether C_15 ends in 000 from f mod 1000 by the table (Z15: nk = 15
     * or 0 where C_15 is kept), no test on L at the end of the chain */
    int c15 = in1 & in2, nk = 17 - in1 - (Z15[i] & -c15);
    return emit(buf + neg, h9 + cy, L, X, term, nk);
}

/* fx_fmt_double's call of it: out of line, its fast path a jump */
static __attribute__((noinline)) int fmt_normal(char *buf, double v) { return (int)(fmt_normal_body(buf, v, 0) - buf); }

/* A double outside the exact range (be the biased exponent): NaN, inf and
 * 0 as glibc prints them, the rest (subnormal, tiny, huge) by glibc. */
static inline __attribute__((always_inline)) int fmt_rest(char *buf, double v, uint64_t bits, int be)
{
    int neg = (int)(bits >> 63);
    uint64_t fr = bits & ((1ull << 52) - 1);
    char *o = buf + neg;
    buf[0] = '-';
    if (be == 0x7ff) { /* as glibc prints them: inf, -inf, nan, -nan */
        memcpy(o, fr ? "nan" : "inf", 4);
        return neg + 3;
    }
    if ((be | fr) == 0) {
        memcpy(o, "0", 2);
        return neg + 1;
    }
    return slow_signed(buf, v);
}

int fx_fmt_double(char *buf, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff);
    /* v in [2^e2, 2^(e2+1)), e2 = be - 1023; |v| in [10^-39, 10^17) needs
     * e2 in [-130, 56] */
    if ((unsigned)(be - 893) <= 186u) return fmt_normal(buf, v);
    return fmt_rest(buf, v, bits, be);
}

/* fx_fmt_double's cases in a loop, the exact path and the rest inlined in
 * it: no call and no saved registers per value of the row (fmt_normal_body
 * is the code fx_fmt_double jumps to, fmt_rest its other cases: the same
 * bytes). The exact path writes the comma where fx_fmt_double writes its
 * NUL and returns the pointer past the text, so the row moves on without
 * a length. A broken panel's NaN columns take fmt_rest's first case. */
static inline __attribute__((always_inline)) size_t fmt_row(char *buf, const double *v, int n, int *odd)
{
    char *p = buf;
    for (int i = 0; i < n; i++) {
        uint64_t bits;
        memcpy(&bits, &v[i], sizeof bits);
        int be = (int)(bits >> 52 & 0x7ff);
        if ((unsigned)(be - 893) <= 186u) p = fmt_normal_body(p, v[i], ',') + 1;
        else {
            if (be == 0x7ff) *odd = 1; /* NaN or inf: only here, off the exact path (a store, no register) */
            p += fmt_rest(p, v[i], bits, be);
            *p++ = ',';
        }
    }
    if (n > 0) p--; /* the last value's comma */
    *p++ = '\n';
    return (size_t)(p - buf);
}

size_t fx_fmt_row(char *buf, const double *v, int n)
{
    int odd = 0;
    return fmt_row(buf, v, n, &odd);
}

size_t fx_fmt_row_odd(char *buf, const double *v, int n, int *odd) { return fmt_row(buf, v, n, odd); }
