/* bench/tow/bench_tow.c — flexode-tow's cost against its floor (issue 2).
 *
 * floor: a bare ODE loop stepping the same two bodies (tug; debris with the
 *   panels' mass and rigid inertia) joined by the same spring, at the same step,
 *   force by hand with dBodyAddForceAtRelPos, nothing else.
 * flexode: fx_tow_build (case 2) stepped by fx_world_step, without recording;
 *   and the same through fx_run_loop sampling every run.sample_dt into memory
 *   (what flexode-tow does, minus the file writes).
 * Prints steps per second, real-time factor and the ratio to the floor, each
 * the best of three runs (shared machines are noisy). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "run.h"
#include "tow.h"

__attribute__((noinline)) static double floor_run(double h, double T, double ct)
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
    dBodySetPosition(tug, 51, 0, 0.3);
    dBodySetAngularVel(deb, 0.05, 0, 0);
    long n = (long)(T / h + 0.5);
    double t0 = fx_wall_now();
    for (long k = 0; k < n; k++) {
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
    double el = fx_wall_now() - t0;
    dWorldDestroy(w);
    return n / el;
}

static int count_sample(fx_run *r, void *data)
{
    double p[3];
    fx_world_momentum(r->w, p);
    *(double *)data += fx_world_energy(r->w) + p[0];
    return 0;
}

static double flexode_run(double h, double T, int sampled)
{
    fx_config cfg;
    fx_err err;
    fx_config_init(&cfg, fx_tow_keys, &err);
    fx_config_set(&cfg, "case", "2", "bench", &err);
    for (const char *const *row = fx_tow_case_rows(2); *row; row++) fx_config_assign(&cfg, *row, "bench", &err);
    char hs[32];
    snprintf(hs, sizeof hs, "%.17g", h);
    fx_config_set(&cfg, "run.dt", hs, "bench", &err);
    fx_tow tow;
    if (fx_tow_build(&tow, &cfg, &err)) { fprintf(stderr, "%s\n", err.msg); exit(1); }
    double sink = 0;
    fx_run run = {.w = tow.w, .label = "bench", .duration = T, .quiet = 1,
                  .sample_dt = sampled ? fx_cfg_d(&cfg, "run.sample_dt") : 0,
                  .blowup = sampled ? 10 : 0, .sample = sampled ? count_sample : NULL, .data = &sink};
    fx_run_loop(&run);
    double sps = tow.w->steps / run.wall_s;
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return sink == 12345.678 ? 0 : sps; /* keep the sink alive */
}

static double best3(double (*f)(double, double, int), double h, double T, int s)
{
    double b = 0;
    for (int i = 0; i < 3; i++) { double v = f(h, T, s); if (v > b) b = v; }
    return b;
}

static double floor3(double h, double T)
{
    double b = 0;
    for (int i = 0; i < 3; i++) { double v = floor_run(h, T, 1558); if (v > b) b = v; }
    return b;
}

int main(int argc, char **argv)
{
    double T = argc > 1 ? atof(argv[1]) : 200;
    dInitODE2(0);
    printf("# flexode-tow case 2, %.0f s simulated; best of 3 runs each\n", T);
    printf("| step h (s) | floor: bare ODE (steps/s) | flexode, no recording (steps/s) | ratio to floor | flexode + sampling (steps/s) | ratio | real-time factor |\n");
    printf("| --- | --- | --- | --- | --- | --- | --- |\n");
    const double hs[] = {0.001, 0.002};
    for (int i = 0; i < 2; i++) {
        double h = hs[i];
        double fl = floor3(h, T), fx = best3(flexode_run, h, T, 0), fs = best3(flexode_run, h, T, 1);
        printf("| %.3f | %.0f | %.0f | %.2f | %.0f | %.2f | %.0f |\n", h, fl, fx, fl / fx, fs, fl / fs, fs * h);
    }
    dCloseODE();
    return 0;
}
