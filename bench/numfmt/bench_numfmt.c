/* bench/numfmt/bench_numfmt.c — ns per value of fx_fmt_double (engine/numfmt.c),
 * of the formatter before it (bench/numfmt/numfmt_prev.h, b9d34cf), of the one
 * before that (tests/numfmt_ref.h, a8432f6) and of glibc's %.17g (thread CPU
 * time), on the same values, in interleaved rounds (old, prev, new, old, prev,
 * new, ...) so that a loaded machine slows them alike; prints the median of
 * each and the median and range of the paired ratios old / new and
 * prev / new. Never pass/fail.
 *
 * Usage: bench-numfmt [--once] [CSV ...] (--once: one pass of the old, the prev
 * and the new formatter, for valgrind --tool=callgrind's instruction counts) — with no file, log-uniform random doubles
 * in [1e-10, 1e16) (random sign: the exact range, no glibc fallback); each CSV (e.g. flexode-tow's
 * timeseries.csv) gives its numeric fields, row by row as the recorder
 * formats them, and then the same values as that file's rows through
 * fx_fmt_row (ns per row, the recorder's call). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "numfmt.h"
#include "numfmt_prev.h"
#include "numfmt_ref.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); /* CPU time: the machine is shared */
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmpd);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

static unsigned sink;

/* not inlined, so that callgrind shows each formatter's inclusive cost */
static __attribute__((noinline)) int old_fmt(char *b, double v) { return ref_fmt_double(b, v); }
static __attribute__((noinline)) int prev_fmt(char *b, double v) { return prev_fmt_double(b, v); }

static double run(int which, const double *v, long n, int reps)
{
    char b[64];
    double t0 = now();
    for (int r = 0; r < reps; r++)
        for (long i = 0; i < n; i++) {
            int len = which == 0   ? old_fmt(b, v[i])
                      : which == 1 ? fx_fmt_double(b, v[i])
                      : which == 3 ? prev_fmt(b, v[i])
                                   : snprintf(b, sizeof b, "%.17g", v[i]);
            sink += (unsigned)len + (unsigned char)b[len > 1 ? len - 1 : 0];
        }
    return (now() - t0) / ((double)n * reps) * 1e9;
}

static int once; /* --once: one pass of each (for callgrind's instruction counts) */

/* fx_fmt_row over the values as rows of nc (the CSV recorder's call), ns per
 * row: the median of 15 rounds (once: one pass, for callgrind) */
static void bench_rows(const char *name, const double *v, long n, int nc)
{
    long rows = n / nc;
    if (rows < 1) return;
    char *b = malloc((size_t)nc * (FX_NUMFMT_MAX + 1) + 1);
    enum { ROUNDS = 15 };
    int reps = once ? 1 : (int)(2000000 / n) + 1, nr = once ? 1 : ROUNDS;
    double t[ROUNDS];
    for (int r = 0; r < nr; r++) {
        double t0 = now();
        for (int k = 0; k < reps; k++)
            for (long i = 0; i < rows; i++) sink += (unsigned)fx_fmt_row(b, v + i * nc, nc) + (unsigned char)b[0];
        t[r] = (now() - t0) / ((double)rows * reps) * 1e9;
    }
    if (once) printf("%s: %ld rows of %d once (fx_fmt_row)\n", name, rows, nc);
    else printf("  fx_fmt_row, %ld rows of %d: %.1f ns per row (%.2f ns per value), median of %d rounds\n", rows, nc,
                median(t, ROUNDS), median(t, ROUNDS) / nc, ROUNDS);
    free(b);
}

static void bench(const char *name, const double *v, long n)
{
    if (once) {
        run(0, v, n, 1);
        run(3, v, n, 1);
        run(1, v, n, 1);
        printf("%s: %ld values once each\n", name, n);
        return;
    }
    enum { ROUNDS = 15 };
    int reps = (int)(2000000 / n) + 1;
    double o[ROUNDS], p[ROUNDS], w[ROUNDS], g[ROUNDS], q[ROUNDS], qp[ROUNDS];
    for (int r = 0; r < ROUNDS; r++) {
        o[r] = run(0, v, n, reps);
        p[r] = run(3, v, n, reps);
        w[r] = run(1, v, n, reps);
        g[r] = r < 5 ? run(2, v, n, reps / 8 + 1) : 0;
        q[r] = o[r] / w[r];
        qp[r] = p[r] / w[r];
    }
    double qs[ROUNDS], qps[ROUNDS];
    memcpy(qs, q, sizeof q);
    qsort(qs, ROUNDS, sizeof *qs, cmpd);
    memcpy(qps, qp, sizeof qp);
    qsort(qps, ROUNDS, sizeof *qps, cmpd);
    printf("%s, %ld values (%d rounds): old %.1f ns, prev %.1f ns, new %.1f ns, %%.17g %.0f ns per value;\n"
           "  old/new %.2f (min %.2f, max %.2f), prev/new %.2f (min %.2f, max %.2f)\n",
           name, n, ROUNDS, median(o, ROUNDS), median(p, ROUNDS), median(w, ROUNDS), median(g, 5), median(q, ROUNDS),
           qs[0], qs[ROUNDS - 1], median(qp, ROUNDS), qps[0], qps[ROUNDS - 1]);
}

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--once")) {
        once = 1;
        argv++;
        argc--;
    }
    if (argc < 2) {
        long n = 200000;
        double *v = malloc(sizeof *v * (size_t)n);
        uint64_t s = 0x9e3779b97f4a7c15ull;
        for (long i = 0; i < n; i++) {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            v[i] = pow(10.0, -10 + 26 * ((s >> 11) * 0x1p-53)) * (s & 1 ? -1 : 1);
        }
        bench("random, log-uniform 1e-10..1e16", v, n);
        free(v);
    }
    for (int a = 1; a < argc; a++) {
        FILE *f = fopen(argv[a], "r");
        if (!f) {
            fprintf(stderr, "bench-numfmt: %s: cannot open\n", argv[a]);
            return 2;
        }
        long n = 0, cap = 1 << 16;
        int nc = 0, first = 1; /* the header's columns: the rows' width */
        double *v = malloc(sizeof *v * (size_t)cap);
        char line[65536];
        while (fgets(line, sizeof line, f)) {
            if (first) {
                nc = 1;
                for (const char *c = line; *c; c++) nc += *c == ',';
                first = 0;
            }
            for (char *p = line; *p;) {
                char *e;
                double x = strtod(p, &e);
                if (e != p && (*e == ',' || *e == '\n' || *e == 0)) {
                    if (n == cap) v = realloc(v, sizeof *v * (size_t)(cap *= 2));
                    v[n++] = x;
                }
                p = strchr(p, ',');
                if (!p) break;
                p++;
            }
        }
        fclose(f);
        if (n) bench(argv[a], v, n);
        if (n) bench_rows(argv[a], v, n, nc);
        free(v);
    }
    return (int)(sink & 0); /* sink keeps the work */
}
