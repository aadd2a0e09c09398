/* bench/tow/bench_tow.c — flexode-tow's cost against its floor (issues 2, 10).
 *
 * floor: a bare ODE loop stepping the same two bodies (tug; debris with the
 *   panels' mass and rigid inertia) joined by the same spring, at the same step,
 *   force by hand with dBodyAddForceAtRelPos, nothing else.
 * floor+: the same loop with a free ODE body joining at each of flexode's
 *   panel break times at that step (flexode steps a broken-off panel as an
 *   ODE body of its own; docs/performance.md).
 * flexode, no recording: fx_tow_build (case 2) stepped by fx_run_loop without
 *   samples.
 * flexode, all in: the same with what flexode-tow records every run.sample_dt
 *   (0.02 s): the energy audit, timeseries.csv, events.csv (fx_tow_out, into a
 *   temporary directory, files closed inside the timing; the plots drawn at
 *   the end are not in it).
 * The four run interleaved, ROUNDS times, in one process; each figure is its
 * best round, and the ratios are of those (the machine is shared: the ratios
 * within a run are what to compare; times are CPU seconds of the process).
 * The cost per sample is (all in - no recording) / samples.
 * Usage: bench-tow [seconds simulated, 200] [--once: one run of each at 2 ms,
 * for callgrind (bench/run.sh: the inclusive cost of floor_two, floor_same,
 * floor_one, tow_bare, tow_all_in)] [--once --phase floor|floor-same|floor-one|bare|all: one run
 * of that one, for a profiler; all also prints the sample callback's own
 * time, a second line] */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "run.h"
#include "tow.h"
#include "tow_out.h"

#define ROUNDS 5

/* CPU seconds of this process: the machine is shared, and the loops are single-threaded */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* nb > 0: the floor with the same bodies as flexode steps: at each time tb[j]
 * (flexode's panel break times at this step) a free 50 kg box spinning at
 * 0.05 rad/s joins the world, as flexode's broken-off panel does, stepped to
 * the end. one = 0: each body an island of its own (what a bare loop gets);
 * one = 1: every body linked to the tug by a null joint, one island, as
 * flexode's world links its bodies without a geom (engine/world.c). */
__attribute__((noinline)) static double floor_run(double h, double T, double ct, const double *tb, int nb, int one)
{
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, 0);
    dBodyID tug = dBodyCreate(w), deb = dBodyCreate(w);
    dMass m;
    dMassSetSphereTotal(&m, 500, 0.5);
    dBodySetMass(tug, &m);
    dMassSetParameters(&m, 3100, 0, 0, 0, 2000 + 2 * 50 * (25.0 / 3 + 5 + 1), 8000 + 100 * 0.64,
                       8000 + 2 * 50 * (25.0 / 3 + 5 + 1) + 100 * 0.64, 0, 0, 0);
    dBodySetMass(deb, &m);
    if (one) dJointAttach(dJointCreateNull(w, 0), tug, deb);
    dBodySetPosition(tug, 51, 0, 0.3);
    dBodySetAngularVel(deb, 0.05, 0, 0);
    long n = (long)(T / h + 0.5);
    int added = 0;
    double t0 = cpu_now();
    for (long k = 0; k < n; k++) {
        while (added < nb && k * h >= tb[added]) {
            dBodyID pb = dBodyCreate(w);
            dMassSetBoxTotal(&m, 50, 1, 5, 0.02);
            dBodySetMass(pb, &m);
            dBodySetPosition(pb, 0, added ? -3.5 : 3.5, 0);
            dBodySetAngularVel(pb, 0.05, 0, 0);
            if (one) dJointAttach(dJointCreateNull(w, 0), tug, pb);
            added++;
        }
        dVector3 A;
        dBodyGetRelPointPos(deb, 1, 0, 0.3, A);
        const dReal *B = dBodyGetPosition(tug);
        double d[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (l > 50) {
            double f = ct * (l - 50) / l;
            dBodyAddForceAtRelPos(deb, f * d[0], f * d[1], f * d[2], 1, 0, 0.3);
            dBodyAddForce(tug, -f * d[0], -f * d[1], -f * d[2]);
        }
        dBodyAddForce(tug, 20, 0, 0);
        dWorldStep(w, h);
    }
    double el = cpu_now() - t0;
    dWorldDestroy(w);
    return el;
}

/* --phase all: the sample callback's own time as well (fx_scene_out_sample:
 * the row, the series, timeseries.csv and events.csv; not the audit), read
 * by CLOCK_MONOTONIC around each call, the pair of reads included (about 30
 * ns on the machine of docs/performance.md): a wall time, so compare the
 * medians of several runs. A single run, as flexode-tow's: the kept rows'
 * first pages are in it, which the interleaved rounds above mostly reuse. */
static int g_time_sample;
static double g_sample_s;
static long g_sample_n;

static double mono_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int out_sample(fx_run *r, void *data)
{
    if (!g_time_sample) return fx_scene_out_sample((fx_scene_out *)data, r);
    double t0 = mono_now();
    int rc = fx_scene_out_sample((fx_scene_out *)data, r);
    g_sample_s += mono_now() - t0;
    g_sample_n++;
    return rc;
}

/* Wall seconds of the run loop; all_in: with flexode-tow's recorders into dir. */
static double g_tb[FX_MAX_PANELS]; /* the last flexode run's panel break times, ascending */
static int g_nb;

__attribute__((noinline)) static double flexode_run(double h, double T, int all_in, const char *dir, long *nsamples)
{
    fx_config cfg;
    fx_err err;
    fx_config_init(&cfg, fx_tow_keys, &err);
    fx_config_set(&cfg, "case", "2", "bench", &err);
    for (const char *const *row = fx_tow_case_rows(2); *row; row++) fx_config_assign(&cfg, *row, "bench", &err);
    char hs[32];
    snprintf(hs, sizeof hs, "%.17g", h);
    fx_config_set(&cfg, "run.dt", hs, "bench", &err);
    /* the tow as flexode-tow builds it: its scene, the builder, the generic recorder */
    static fx_scene sc;
    fx_built b;
    fx_tow tow;
    if (fx_tow_scene(&sc, &cfg, &err) || fx_scene_validate(&sc, &err) || fx_scene_build(&sc, &b, &err) ||
        fx_tow_from_built(&tow, &sc, &b, &cfg)) { fprintf(stderr, "%s\n", err.msg); exit(1); }
    static fx_scene_out out;
    if (all_in && fx_scene_out_open(&out, &sc, &b, dir, &err)) { fprintf(stderr, "%s\n", err.msg); exit(1); }
    fx_run run = {.w = tow.w, .label = "bench", .duration = T, .quiet = 1,
                  .sample_dt = all_in ? fx_cfg_d(&cfg, "run.sample_dt") : 0,
                  .blowup = all_in ? 10 : 0, .sample = all_in ? out_sample : NULL, .data = &out,
                  .want_p = all_in && out.need_p}; /* as flexode-tow (app/app.c) */
    double t0 = cpu_now();
    if (fx_run_loop(&run)) { fprintf(stderr, "%s\n", run.err.msg); exit(1); }
    if (all_in) {
        fx_events_close(&out.ev, tow.w, &err);
        fx_series_close(&out.ts, &err);
        *nsamples = out.ts.nrows;
    }
    double el = cpu_now() - t0;
    g_nb = 0;
    for (int i = 0; i < tow.npanels; i++) {
        double t = fx_modal_break_time(tow.panels, i);
        if (isnan(t)) continue;
        int j = g_nb++;
        for (; j > 0 && g_tb[j - 1] > t; j--) g_tb[j] = g_tb[j - 1];
        g_tb[j] = t;
    }
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return el;
}

/* One run each, separate functions so that callgrind's inclusive cost of
 * each is the instructions of that run (bench/run.sh). */
__attribute__((noinline)) static double floor_two(double h, double T) { return floor_run(h, T, 1558, NULL, 0, 0); }
__attribute__((noinline)) static double floor_same(double h, double T) { return floor_run(h, T, 1558, g_tb, g_nb, 0); }
__attribute__((noinline)) static double floor_one(double h, double T) { return floor_run(h, T, 1558, g_tb, g_nb, 1); }
__attribute__((noinline)) static double tow_bare(double h, double T) { return flexode_run(h, T, 0, NULL, NULL); }
__attribute__((noinline)) static double tow_all_in(double h, double T, const char *dir, long *ns)
{
    return flexode_run(h, T, 1, dir, ns);
}

static void cleanup(const char *dir)
{
    const char *files[] = {"run.cfg", "timeseries.csv", "events.csv"};
    for (int i = 0; i < 3; i++) {
        char p[64];
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        unlink(p);
    }
    rmdir(dir);
}

int main(int argc, char **argv)
{
    if (argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        printf("usage: bench-tow [SECONDS (simulated, default 200)] [--once [--phase floor|floor-same|floor-one|bare|all]]\n"
               "  flexode-tow case 2 against the bare ODE loop (floor) and floor+ (docs/performance.md);\n"
               "  --once: one run of each at 2 ms, for callgrind; --phase: one run of one of them.\n");
        return 0;
    }
    char *end = NULL;
    double T = argc > 1 ? strtod(argv[1], &end) : 200;
    if (argc > 1 && (end == argv[1] || *end || !(T > 0 && T <= 1e6))) {
        fprintf(stderr, "bench-tow: SECONDS = %s: must be a number in (0, 1e6] (simulated seconds)\n", argv[1]);
        return 2;
    }
    int once = argc > 2 && !strcmp(argv[2], "--once");
    const char *phase = argc > 4 && !strcmp(argv[3], "--phase") ? argv[4] : NULL;
    if (phase && strcmp(phase, "floor") && strcmp(phase, "floor-same") && strcmp(phase, "floor-one") && strcmp(phase, "bare") && strcmp(phase, "all")) {
        fprintf(stderr, "bench-tow: --phase %s: must be floor, floor-same, floor-one, bare or all\n", phase);
        return 2;
    }
    dInitODE2(0);
    char dir[] = "/tmp/bench-tow-XXXXXX";
    if (!mkdtemp(dir)) { perror("mkdtemp"); return 1; }
    if (phase) { /* one run of one of them, for a sampling profiler */
        long ns = 0;
        double h = 0.002, c;
        if (!strcmp(phase, "floor")) c = floor_two(h, T);
        else if (!strcmp(phase, "floor-same")) { tow_bare(h, T); c = floor_same(h, T); }
        else if (!strcmp(phase, "floor-one")) { tow_bare(h, T); c = floor_one(h, T); }
        else {
            g_time_sample = !strcmp(phase, "all");
            c = g_time_sample ? tow_all_in(h, T, dir, &ns) : tow_bare(h, T);
        }
        printf("%s: %ld steps, %.3f s CPU\n", phase, (long)(T / h + 0.5), c);
        if (g_sample_n)
            printf("the sample callback: %.1f ns per sample (%ld samples; wall clock around each call)\n",
                   1e9 * g_sample_s / g_sample_n, g_sample_n);
        cleanup(dir);
        dCloseODE();
        return 0;
    }
    if (once) { /* callgrind: the inclusive cost of each function is one run's instructions */
        long ns = 0;
        double b = tow_bare(0.002, T), c = tow_all_in(0.002, T, dir, &ns), a = floor_two(0.002, T),
               a2 = floor_same(0.002, T), a3 = floor_one(0.002, T);
        printf("once: %ld steps each, %ld samples all in, %d panels broken (floor %.3f s, floor+ %.3f s, floor+ in one "
               "island %.3f s, flexode %.3f s, all in %.3f s)\n", (long)(T / 0.002 + 0.5), ns, g_nb, a, a2, a3, b, c);
        cleanup(dir);
        dCloseODE();
        return 0;
    }
    printf("# flexode-tow case 2, %.0f s simulated; %d interleaved rounds, best of each (process CPU time)\n", T, ROUNDS);
    printf("# floor: the bare ODE loop of the tug and the debris; floor+: the same with a free ODE body joining at each of "
           "flexode's panel break times (flexode steps the broken-off panels as ODE bodies); floor+ 1i: floor+ with its "
           "bodies in one ODE island (null joints), as flexode links them\n");
    printf("| step h (s) | floor (steps/s) | floor+ (steps/s) | floor+ 1i (steps/s) | flexode, no recording (steps/s) "
           "| ratio to floor / floor+ / floor+ 1i | flexode all in (steps/s) | ratio to floor / floor+ / floor+ 1i "
           "| cost per sample (us) | real-time factor, all in |\n");
    printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    const double hs[] = {0.001, 0.002};
    for (int i = 0; i < 2; i++) {
        double h = hs[i], fl = INFINITY, fp = INFINITY, f1 = INFINITY, fx = INFINITY, fa = INFINITY;
        long ns = 0;
        tow_bare(h, T); /* warm-up, and the break times at this step for floor+ */
        int nb = g_nb;
        for (int r = 0; r < ROUNDS; r++) {
            double a = floor_two(h, T), a2 = floor_same(h, T), a3 = floor_one(h, T), b = tow_bare(h, T),
                   c = tow_all_in(h, T, dir, &ns);
            if (a < fl) fl = a;
            if (a2 < fp) fp = a2;
            if (a3 < f1) f1 = a3;
            if (b < fx) fx = b;
            if (c < fa) fa = c;
        }
        double steps = T / h;
        printf("| %.3f | %.0f | %.0f (%d added) | %.0f | %.0f | %.2f / %.2f / %.2f | %.0f | %.2f / %.2f / %.2f | %.2f "
               "| %.0f |\n", h, steps / fl, steps / fp, nb, steps / f1, steps / fx, fx / fl, fx / fp, fx / f1,
               steps / fa, fa / fl, fa / fp, fa / f1, 1e6 * (fa - fx) / ns, T / fa);
    }
    cleanup(dir);
    dCloseODE();
    return 0;
}
