/* bench/render/bench_render_common.h — what bench-render and
 * bench-render-floor share: the case-2 tow they render, stepping it to a
 * time, process CPU time, the median of a run of samples, and the options. */
#ifndef FX_BENCH_RENDER_COMMON_H
#define FX_BENCH_RENDER_COMMON_H

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "run.h"
#include "tow.h"

/* flexode-tow --case 2 with its defaults. */
static int build(fx_tow *tow, fx_config *cfg, fx_err *err)
{
    static const char *const set[] = {"case=2", NULL};
    int rc = fx_config_init(cfg, fx_tow_keys, err);
    for (int i = 0; !rc && set[i]; i++) rc = fx_config_assign(cfg, set[i], "set", err);
    for (const char *const *row = fx_tow_case_rows(2); !rc && *row; row++) rc = fx_config_assign(cfg, *row, "case", err);
    return rc ? rc : fx_tow_build(tow, cfg, err);
}

static int step_to(fx_world *w, double t, fx_err *err)
{
    while (w->t < t - 0.5 * w->h)
        if (fx_world_step(w)) { *err = w->err; return FX_ENUMERIC; }
    return FX_OK;
}

/* CPU seconds of this process: the machine is shared. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The median of n samples (sorts them in place). */
static int cmp_d(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
static double median_sort(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_d);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The benches' options: --frames N (200; 1..maxf) and --out DIR (/tmp, where the PNGs go). */
static void parse_args(int argc, char **argv, int maxf, int *n, const char **dir)
{
    *n = 200;
    *dir = "/tmp";
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--frames")) *n = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--out")) *dir = argv[i + 1];
    }
    if (*n < 1) *n = 1;
    if (*n > maxf) *n = maxf;
}

#endif
