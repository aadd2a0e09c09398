/* bench/tether/bench_tether.c — issue 3's free-tether workload: the lumped
 * tether's cost and accuracy per integrator and world step, against the chain
 * a typical ODE user would build (every node a dBody, springs added with
 * dBodyAddForce, dWorldStep at its largest stable step), measured in the
 * same run.
 *
 * Workload: a 50 m tether, EA = 779 300 N (ct = 15 586 N/m), rho = 0.01123
 * kg/m, between a 3000 kg body at the origin and a 500 kg body at (50, 0, 0),
 * at rest, 20 N on the latter along +x from t = 0, interior nodes displaced
 * by 0.05 sin(pi x / 50) m in z, no damping, 100 s; N = 10, 50, 200.
 * Error: RMS of the difference of 1 s moving averages of the tension at the
 * 500 kg body, over the RMS of the reference's, against a converged run of
 * the same N (explicit, world step 0.1 ms). The bowed chain is chaotic: the
 * string's motion and the axial waves the snap leaves trade energy, and two
 * converged runs (0.1 and 0.2 ms) part after about 60 s, so the error is
 * given over the first 50 s (the criterion) and over all 100 s, beside that
 * floor. Times are process CPU seconds (the machine may be shared; wall
 * seconds are printed beside them).
 * Usage: bench-tether [N ...]   (default 10 50 200) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "flex.h"
#include "series.h"
#include "run.h"

#define L0 50.0
#define CT 15586.0
#define RHO 0.01123
#define DUR 100.0
#define DT_S 0.01  /* s, tension sample interval */
#define BOW 0.05

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

#define T_CMP 50.0 /* s, the window the 1 % criterion uses */

typedef struct result {
    double cpu, wall, h, err, err100;
    int substeps, scheme;
    double *T;   /* tension samples every DT_S */
    int nT;
} result;

static fx_body *body(fx_world *w, const char *name, double m, double x)
{
    fx_body_def d = fx_body_def_default();
    d.name = name;
    d.mass = m;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 0.1 * m;
    d.pos_w[0] = x;
    return fx_world_add_body(w, &d, NULL);
}

/* Ours: fx_world with the lumped element, `dur` s. */
static result run_ours(int N, int scheme, double h, double dur)
{
    result r = {0};
    fx_err err;
    fx_world *w = fx_world_create(h);
    fx_body *a = body(w, "a", 3000, 0), *b = body(w, "b", 500, L0);
    fx_tether_params p = {.l0 = L0, .ct = CT, .density = RHO, .segments = N, .modes = 1, .scheme = scheme};
    double o[3] = {0, 0, 0};
    fx_elem *e = fx_tether_create("lumped", &p, a, o, b, o, &err);
    fx_world_add_elem(w, e, &err);
    for (int i = 1; i < N; i++) {
        double x[3], v[3];
        fx_lumped_node(e, i, x, v);
        x[2] = BOW * sin(M_PI * i / N);
        fx_lumped_set_node(e, i, x, v);
    }
    fx_thruster th = {.body = b, .frame = FX_FRAME_WORLD, .force = {20, 0, 0}, .t_off = INFINITY};
    fx_world_add_thruster(w, &th);
    long ns = (long)(dur / h + 0.5), every = (long)(DT_S / h + 0.5);
    r.nT = (int)(ns / every);
    r.T = malloc((size_t)r.nT * sizeof *r.T);
    double c0 = cpu_now(), w0 = fx_wall_now();
    for (long k = 1, j = 0; k <= ns; k++) {
        if (fx_world_step(w)) { r.err = INFINITY; break; }
        if (k % every == 0 && j < r.nT) r.T[j++] = ((fx_tether *)e)->tension_b;
    }
    r.cpu = cpu_now() - c0;
    r.wall = fx_wall_now() - w0;
    r.h = h;
    r.scheme = fx_lumped_scheme(e);
    r.substeps = fx_lumped_substeps(e);
    fx_world_destroy(w);
    return r;
}

/* ---- the typical ODE user's chain ---- */

typedef struct ode_chain {
    dWorldID w;
    dBodyID *b;   /* 0 .. N: b[0] the 3000 kg body, b[N] the 500 kg one */
    int n;
} ode_chain;

static ode_chain ode_make(int N)
{
    ode_chain c = {dWorldCreate(), calloc((size_t)N + 1, sizeof(dBodyID)), N};
    dWorldSetGravity(c.w, 0, 0, 0);
    for (int i = 0; i <= N; i++) {
        dMass m;
        double mass = i == 0 ? 3000 : i == N ? 500 : RHO * L0 / N;
        dMassSetSphereTotal(&m, mass, 0.01);
        c.b[i] = dBodyCreate(c.w);
        dBodySetMass(c.b[i], &m);
        dBodySetPosition(c.b[i], L0 * i / N, 0, i == 0 || i == N ? 0 : BOW * sin(M_PI * i / N));
    }
    return c;
}

static void ode_free(ode_chain *c)
{
    dWorldDestroy(c->w);
    free(c->b);
}

/* Springs by hand, as one would: force on both ends of each taut segment. */
static double ode_forces(ode_chain *c)
{
    double k = CT * c->n, ls = L0 / c->n, Tb = 0;
    for (int i = 0; i < c->n; i++) {
        const dReal *p = dBodyGetPosition(c->b[i]), *q = dBodyGetPosition(c->b[i + 1]);
        double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (l <= ls) continue;
        double g = k * (l - ls) / l;
        dBodyAddForce(c->b[i], g * d[0], g * d[1], g * d[2]);
        dBodyAddForce(c->b[i + 1], -g * d[0], -g * d[1], -g * d[2]);
        if (i == c->n - 1) Tb = k * (l - ls);
    }
    dBodyAddForce(c->b[c->n], 20, 0, 0);
    return Tb;
}

/* dur s at step h; NAN-free and below tmax throughout counts as stable. */
static result run_ode(int N, double h, double dur, double tmax)
{
    result r = {0};
    ode_chain c = ode_make(N);
    long ns = (long)(dur / h + 0.5);
    double c0 = cpu_now(), w0 = fx_wall_now(), t_next = DT_S;
    r.nT = (int)(dur / DT_S + 0.5);
    r.T = calloc((size_t)r.nT, sizeof *r.T);
    int j = 0;
    for (long k = 1; k <= ns; k++) {
        double T = ode_forces(&c);
        dWorldStep(c.w, h);
        if (!(T < tmax)) { r.err = INFINITY; break; }
        if (k * h >= t_next - 1e-12 && j < r.nT) { r.T[j++] = T; t_next += DT_S; }
    }
    r.cpu = cpu_now() - c0;
    r.wall = fx_wall_now() - w0;
    r.h = h;
    ode_free(&c);
    return r;
}

/* ---- comparison ---- */

/* 1 s moving-average relative RMS tension error (issue 3) */
static double ma_err(const double *x, const double *ref, int n)
{
    return fx_rms_rel(x, ref, n, (int)(1.0 / DT_S + 0.5));
}

static void row(int N, const char *what, const result *r, double dur)
{
    double steps = dur / r->h;
    printf("| %d | %s | %.3g | %d | %.0f | %.1f | %.3g %% | %.3g %% | %.2f (%.2f wall) |\n", N, what, r->h * 1e3, r->substeps,
           dur / r->cpu, 1e9 * r->cpu / (steps * (N - 1)), 100 * r->err, 100 * r->err100, r->cpu, r->wall);
}

static void errors(result *r, const result *ref)
{
    int n = r->nT < ref->nT ? r->nT : ref->nT, nc = (int)(T_CMP / DT_S + 0.5);
    r->err = ma_err(r->T, ref->T, n < nc ? n : nc);
    r->err100 = n >= ref->nT ? ma_err(r->T, ref->T, n) : NAN;
}

static double ode_ladder(int N, const result *ref, result *best)
{
    double wmax = 2 * sqrt(CT * N / (RHO * L0 / N)), h = 1.9 / wmax, dur = N > 100 ? 2.0 : 5.0, tmax = 0;
    for (int k = 0; k < ref->nT; k++) if (ref->T[k] > tmax) tmax = ref->T[k];
    for (int tries = 0; tries < 8; tries++, h *= 0.8) {
        *best = run_ode(N, h, dur, 10 * tmax);
        if (isfinite(best->err)) break;
        free(best->T);
        best->T = NULL;
    }
    int n = (int)(dur / DT_S + 0.5) - 1;
    best->err = n > 100 ? ma_err(best->T, ref->T, n) : NAN; /* over its own (short) run */
    best->err100 = NAN;
    return dur;
}

static void bench_n(int N)
{
    result ref = run_ours(N, FX_LUMPED_EXPLICIT, 1e-4, DUR), ref2 = run_ours(N, FX_LUMPED_EXPLICIT, 2e-4, DUR);
    ref.err = ref.err100 = 0;
    errors(&ref2, &ref);
    row(N, "explicit (reference)", &ref, DUR);
    row(N, "explicit (floor: a 2nd converged run)", &ref2, DUR);
    free(ref2.T);
    /* the rows: each integrator at world steps around where it is cheapest within 1 % */
    static const struct { int scheme; double h; } runs[] = {
        {FX_LUMPED_EXPLICIT, 2e-3}, {FX_LUMPED_EXPLICIT, 5e-3}, {FX_LUMPED_IMPLICIT, 5e-3},
        {FX_LUMPED_GENALPHA, 2e-3}, {FX_LUMPED_GENALPHA, 5e-3}, {FX_LUMPED_GENALPHA, 1e-2}, {FX_LUMPED_GENALPHA, 2e-2},
    };
    static const char *const names[4] = {"", "explicit", "implicit (backward Euler)", "generalized-alpha"};
    double best_cpu = INFINITY;
    char best_what[64] = "";
    for (size_t s = 0; s < sizeof runs / sizeof runs[0]; s++) {
        int scheme = runs[s].scheme;
        double h = runs[s].h;
        result r = run_ours(N, scheme, h, DUR);
        errors(&r, &ref);
        row(N, names[scheme], &r, DUR);
        if (r.err <= 0.01 && r.cpu < best_cpu) {
            best_cpu = r.cpu;
            snprintf(best_what, sizeof best_what, "%s h = %g ms", names[scheme], h * 1e3);
        }
        free(r.T);
    }
    result o;
    double dur = ode_ladder(N, &ref, &o);
    row(N, "ODE bodies + dBodyAddForce", &o, dur);
    double ratio = (o.cpu / dur) / (best_cpu / DUR);
    printf("| %d | **ratio**: ODE chain CPU / fastest within 1 %% (%s) | | | %.0fx | | | | |\n", N, best_what, ratio);
    free(o.T);
    free(ref.T);
}

int main(int argc, char **argv)
{
    int Ns[8] = {10, 50, 200}, n = 3;
    if (argc > 1) {
        n = 0;
        for (int i = 1; i < argc && n < 8; i++) Ns[n++] = atoi(argv[i]);
    }
    dInitODE2(0);
    printf("free tether, %g s simulated; tension error: RMS of the 1 s moving-average difference from the reference\n\n", DUR);
    printf("| N | integrator | h, ms | sub-steps | real-time factor (CPU) | ns / node / step | error 0-%g s | error 0-%g s | CPU s |\n", T_CMP, DUR);
    printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (int i = 0; i < n; i++) {
        bench_n(Ns[i]);
        fflush(stdout);
    }
    dCloseODE();
    return 0;
}
