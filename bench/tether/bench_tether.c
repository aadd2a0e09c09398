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
#include "tow.h"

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
static double g_wh; /* explicit sub-steps' w_max h_s for run_ours (0: the element's default) */

static result run_ours(int N, int scheme, double h, double dur)
{
    result r = {0};
    fx_err err;
    fx_world *w = fx_world_create(h);
    fx_body *a = body(w, "a", 3000, 0), *b = body(w, "b", 500, L0);
    fx_tether_params p = {.l0 = L0, .ct = CT, .density = RHO, .segments = N, .modes = 1, .scheme = scheme, .wh = g_wh};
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

/* ---- the floor: a plain-C structure-of-arrays velocity-Verlet chain ----
 *
 * The same tether and ends as the workload (nodes 0 and N the 3000 kg and
 * 500 kg bodies as point masses, 20 N on node N), what a C programmer would
 * write for it and nothing else: one pass for the segment forces (tension
 * only), one for kick and drift, every node at the same step. Velocity
 * Verlet with the kicks merged (leapfrog), linearly stable for w_max h < 2.
 * The node loop runs over interior and end nodes alike (end masses in the
 * inverse-mass array), so it has no branches. */

typedef struct soa_chain {
    int n;
    double *x, *y, *z, *vx, *vy, *vz, *gx, *gy, *gz, *im; /* nodes 0..n; g: segment force / l, 0..n-1 */
} soa_chain;

static soa_chain soa_make(int N)
{
    soa_chain c = {.n = N};
    size_t nn = (size_t)N + 2;
    double *a = calloc(10 * nn, sizeof *a);
    c.x = a; c.y = a + nn; c.z = a + 2 * nn; c.vx = a + 3 * nn; c.vy = a + 4 * nn; c.vz = a + 5 * nn;
    c.gx = a + 6 * nn; c.gy = a + 7 * nn; c.gz = a + 8 * nn; c.im = a + 9 * nn;
    for (int i = 0; i <= N; i++) {
        c.x[i] = L0 * i / N;
        c.z[i] = i == 0 || i == N ? 0 : BOW * sin(M_PI * i / N);
        c.im[i] = 1.0 / (i == 0 ? 3000 : i == N ? 500 : RHO * L0 / N);
    }
    return c;
}

/* Segment forces f_i (on node i, minus on node i+1), then returns the tension of the last. */
static inline double soa_forces(soa_chain *c, double k, double ls)
{
    const int n = c->n;
    const double *restrict x = c->x, *restrict y = c->y, *restrict z = c->z;
    double *restrict gx = c->gx, *restrict gy = c->gy, *restrict gz = c->gz;
    for (int i = 0; i < n; i++) {
        double dx = x[i + 1] - x[i], dy = y[i + 1] - y[i], dz = z[i + 1] - z[i];
        double g = k - k * ls / sqrt(dx * dx + dy * dy + dz * dz);
        g = g > 0 ? g : 0;
        gx[i] = g * dx; gy[i] = g * dy; gz[i] = g * dz;
    }
    double dx = x[n] - x[n - 1], dy = y[n] - y[n - 1], dz = z[n] - z[n - 1];
    return sqrt(gx[n - 1] * gx[n - 1] + gy[n - 1] * gy[n - 1] + gz[n - 1] * gz[n - 1]) * (dx * dx + dy * dy + dz * dz > 0);
}

/* kick (w: h, or h/2 at the ends of the run) and drift h, every node */
static inline void soa_kick_drift(soa_chain *c, double w, double h)
{
    const int n = c->n;
    const double *restrict gx = c->gx, *restrict gy = c->gy, *restrict gz = c->gz, *restrict im = c->im;
    double *restrict x = c->x, *restrict y = c->y, *restrict z = c->z;
    double *restrict vx = c->vx, *restrict vy = c->vy, *restrict vz = c->vz;
    /* node 0: only segment 0; node n: only segment n-1 and the thrust */
    vx[0] += w * im[0] * gx[0]; vy[0] += w * im[0] * gy[0]; vz[0] += w * im[0] * gz[0];
    for (int i = 1; i < n; i++) {
        double a = w * im[i];
        vx[i] += a * (gx[i] - gx[i - 1]);
        vy[i] += a * (gy[i] - gy[i - 1]);
        vz[i] += a * (gz[i] - gz[i - 1]);
    }
    vx[n] += w * im[n] * (20.0 - gx[n - 1]); vy[n] -= w * im[n] * gy[n - 1]; vz[n] -= w * im[n] * gz[n - 1];
    for (int i = 0; i <= n; i++) { x[i] += h * vx[i]; y[i] += h * vy[i]; z[i] += h * vz[i]; }
}

/* dur s at step h: tension at node N every DT_S (the samples fall on steps
 * for the steps used: DT_S / h rounded) */
__attribute__((noinline)) static result run_soa(int N, double h, double dur, double tmax)
{
    result r = {0};
    soa_chain c = soa_make(N);
    double k = CT * N, ls = L0 / N;
    long ns = (long)(dur / h + 0.5);
    double every = DT_S / h, next = every;
    r.nT = (int)(dur / DT_S + 0.5);
    r.T = calloc((size_t)r.nT, sizeof *r.T);
    int j = 0;
    double c0 = cpu_now(), w0 = fx_wall_now(), T = soa_forces(&c, k, ls);
    soa_kick_drift(&c, 0.5 * h, h);
    for (long s = 1; s <= ns; s++) {
        T = soa_forces(&c, k, ls);
        if (!(T < tmax)) { r.err = INFINITY; break; }
        if (s + 0.5 >= next && j < r.nT) { r.T[j++] = T; next += every; }
        soa_kick_drift(&c, h, h);
    }
    r.cpu = cpu_now() - c0;
    r.wall = fx_wall_now() - w0;
    r.h = h;
    r.substeps = 1;
    free(c.x);
    return r;
}

/* ---- the chain's added cost in the tow ---- */

/* CPU seconds of the tow's run loop (default settings: case 1, h = 2 ms, no
 * recording), `dur` s, with the given tether model; lumped: N segments and the
 * integrator ("auto", "explicit", "genalpha"). */
__attribute__((noinline)) static double tow_cpu(const char *model, int N, const char *integ, double dur, int *scheme)
{
    fx_config cfg;
    fx_err err;
    char v[64];
    fx_config_init(&cfg, fx_tow_keys, &err);
    for (const char *const *row = fx_tow_case_rows(1); *row; row++) fx_config_assign(&cfg, *row, "bench", &err);
    fx_config_set(&cfg, "tether.model", model, "bench", &err);
    snprintf(v, sizeof v, "%d", N);
    fx_config_set(&cfg, "tether.segments", v, "bench", &err);
    fx_config_set(&cfg, "tether.integrator", integ, "bench", &err);
    fx_tow tow;
    if (fx_tow_build(&tow, &cfg, &err)) { fprintf(stderr, "%s\n", err.msg); exit(1); }
    fx_run run = {.w = tow.w, .label = "bench", .duration = dur, .quiet = 1};
    double c0 = cpu_now();
    if (fx_run_loop(&run)) { fprintf(stderr, "%s\n", run.err.msg); exit(1); }
    double c = cpu_now() - c0;
    if (scheme) *scheme = strcmp(model, "lumped") ? 0 : fx_lumped_scheme(tow.tether);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return c;
}

/* ---- auto's choice, measured: the tow with each integrator against a converged chain ---- */

typedef struct tow_res { double cpu, err, brk[2], *T; int nT, sub; } tow_res;

static double ma_err(const double *x, const double *ref, int n);

typedef struct tow_sampler { tow_res *res; const fx_tether *th; } tow_sampler;

static int sample_tension(fx_run *r, void *data)
{
    tow_sampler *s = data;
    (void)r;
    s->res->T[s->res->nT++] = s->th->tension_b;
    return 0;
}

/* The tow of `cas` (1 or 2), default settings, lumped N, `integ`; wh > 0
 * sets the explicit sub-steps' w_max h_s; tension every 0.02 s, break times. */
static tow_res tow_case(int cas, int N, const char *integ, double wh, double dur)
{
    fx_config cfg;
    fx_err err;
    char v[64];
    fx_config_init(&cfg, fx_tow_keys, &err);
    snprintf(v, sizeof v, "%d", cas);
    fx_config_set(&cfg, "case", v, "bench", &err);
    for (const char *const *row = fx_tow_case_rows(cas); *row; row++) fx_config_assign(&cfg, *row, "bench", &err);
    fx_config_set(&cfg, "tether.model", "lumped", "bench", &err);
    snprintf(v, sizeof v, "%d", N);
    fx_config_set(&cfg, "tether.segments", v, "bench", &err);
    fx_config_set(&cfg, "tether.integrator", integ, "bench", &err);
    fx_tow tow;
    if (fx_tow_build(&tow, &cfg, &err)) { fprintf(stderr, "%s\n", err.msg); exit(1); }
    fx_tether *th = (fx_tether *)tow.tether;
    if (wh > 0) th->p.wh = wh;
    tow_res o = {.T = malloc(sizeof(double) * (size_t)(dur / 0.02 + 2))};
    tow_sampler sm = {&o, th};
    fx_run run = {.w = tow.w, .label = "bench", .duration = dur, .quiet = 1, .sample_dt = 0.02,
                  .sample = sample_tension, .data = &sm};
    double c0 = cpu_now();
    if (fx_run_loop(&run)) { fprintf(stderr, "%s\n", run.err.msg); exit(1); }
    o.cpu = cpu_now() - c0;
    for (int i = 0; i < 2; i++) o.brk[i] = fx_modal_break_time(tow.panels, i);
    o.sub = fx_lumped_substeps(tow.tether);
    fx_tow_free(&tow);
    fx_config_free(&cfg);
    return o;
}

static int same_break(double a, double b) { return (isnan(a) && isnan(b)) || fabs(a - b) <= 0.002 + 1e-9; }

/* bench-tether --auto N...: the table auto's rule comes from (docs/fidelity.md) */
static void auto_table(int argc, char **argv)
{
    const double dur = 60;
    printf("tow, default settings, h = 2 ms, %g s; reference: explicit sub-steps at w_max h_s = 0.125 (4x finer than the "
           "default), same world step; error: RMS of the 1 s moving-average tension difference over the reference's\n\n", dur);
    printf("| case | N | explicit sub-steps | explicit: CPU s, error, breaks | genalpha: CPU s, error, breaks | reference breaks | fastest within 1 %% and one step |\n");
    printf("| --- | --- | --- | --- | --- | --- | --- |\n");
    for (int cas = 1; cas <= 2; cas++)
        for (int a = 2; a < argc; a++) {
            int N = atoi(argv[a]);
            tow_res ref = tow_case(cas, N, "explicit", 0.125, dur), r[2];
            const char *names[2] = {"explicit", "genalpha"};
            int ok[2];
            for (int i = 0; i < 2; i++) {
                r[i] = tow_case(cas, N, names[i], 0, dur);
                int n = r[i].nT < ref.nT ? r[i].nT : ref.nT;
                r[i].err = ma_err(r[i].T, ref.T, n);
                ok[i] = r[i].err <= 0.01 && same_break(r[i].brk[0], ref.brk[0]) && same_break(r[i].brk[1], ref.brk[1]);
            }
            int best = ok[0] && ok[1] ? (r[0].cpu <= r[1].cpu ? 0 : 1) : ok[0] ? 0 : ok[1] ? 1 : -1;
            printf("| %d | %d | %d |", cas, N, r[0].sub);
            for (int i = 0; i < 2; i++)
                printf(" %.2f, %.3g %%, %.3f / %.3f s%s |", r[i].cpu, 100 * r[i].err, r[i].brk[0], r[i].brk[1], ok[i] ? "" : " (fails)");
            printf(" %.3f / %.3f s | %s |\n", ref.brk[0], ref.brk[1], best < 0 ? "none" : names[best]);
            fflush(stdout);
            free(ref.T); free(r[0].T); free(r[1].T);
        }
}

#define TOW_DUR 20.0 /* s simulated per tow run */
#define TOW_ROUNDS 11 /* the added cost is a difference of two times: its noise is the sum of theirs */

/* The tow with the lumped chain minus the tow with the spring, per simulated
 * second, best of TOW_ROUNDS interleaved rounds. */
static double tow_added(int N, const char *integ, int *scheme)
{
    double sp = INFINITY, lu = INFINITY;
    for (int r = 0; r < TOW_ROUNDS; r++) {
        double a = tow_cpu("spring", N, "auto", TOW_DUR, NULL), b = tow_cpu("lumped", N, integ, TOW_DUR, scheme);
        if (a < sp) sp = a;
        if (b < lu) lu = b;
    }
    return (lu - sp) / TOW_DUR;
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
    for (int r = 0; r < 2 && best->T; r++) { /* the CPU time: best of three runs at the step found */
        result again = run_ode(N, best->h, dur, 10 * tmax);
        if (again.cpu < best->cpu) { best->cpu = again.cpu; best->wall = again.wall; }
        free(again.T);
    }
    int n = (int)(dur / DT_S + 0.5) - 1;
    best->err = n > 100 ? ma_err(best->T, ref->T, n) : NAN; /* over its own (short) run */
    best->err100 = NAN;
    return dur;
}

static void bench_n(int N)
{
    double auto_added = NAN;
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
    /* the floor: its largest step within 1 % (w_max h from the linear limit 2 down) */
    double wmax = 2 * sqrt(CT * N / (RHO * L0 / N)), tmax = 0, floor_cpu = INFINITY, floor_wh = NAN;
    for (int k = 0; k < ref.nT; k++) if (ref.T[k] > tmax) tmax = ref.T[k];
    static const double whs[] = {1.9, 1.6, 1.3, 1.0, 0.7, 0.5};
    for (size_t s = 0; s < sizeof whs / sizeof *whs; s++) {
        result f = run_soa(N, whs[s] / wmax, DUR, 10 * tmax);
        if (isfinite(f.err)) errors(&f, &ref);
        char what[64];
        snprintf(what, sizeof what, "floor: plain-C SoA Verlet, w_max h = %.1f", whs[s]);
        row(N, what, &f, DUR);
        if (f.err <= 0.01 && isfinite(floor_wh) == 0) { floor_cpu = f.cpu; floor_wh = whs[s]; }
        free(f.T);
    }
    printf("| %d | **floor**: largest step within 1 %%: w_max h = %.1f, %.3g ms CPU per simulated s | | | | | | | |\n", N,
           floor_wh, 1e3 * floor_cpu / DUR);
    /* the tow (default settings, case 1): the chain's added cost against the floor, measured right after it */
    static const char *const integs[] = {"auto", "explicit", "genalpha"};
    static const char *const snames[4] = {"", "explicit", "implicit", "genalpha"};
    for (int i = 0; i < 3; i++) {
        int sch = 0;
        double add = tow_added(N, integs[i], &sch);
        /* the floor again, right after (paired: the machine is shared) */
        result f = run_soa(N, floor_wh / wmax, TOW_DUR, 10 * tmax);
        double fl = f.cpu / TOW_DUR;
        free(f.T);
        printf("| %d | **tow, case 1, h = 2 ms, integrator = %s (%s)**: added cost %.3g ms per simulated s, floor %.3g ms: ratio %.2f | | | | | | | |\n",
               N, integs[i], snames[sch], 1e3 * add, 1e3 * fl, add / fl);
        if (i == 0) auto_added = add;
        fflush(stdout);
    }
    result o;
    double dur = ode_ladder(N, &ref, &o);
    row(N, "ODE bodies + dBodyAddForce", &o, dur);
    double ratio = (o.cpu / dur) / (best_cpu / DUR);
    printf("| %d | **ratio**: ODE chain CPU / fastest within 1 %% (%s) | | | %.0fx | | | | |\n", N, best_what, ratio);
    printf("| %d | **ratio**: ODE chain CPU / the chain's added cost in the tow (auto) | | | %.0fx | | | | |\n", N,
           (o.cpu / dur) / auto_added);
    free(o.T);
    free(ref.T);
}

/* bench-tether --wh N: ours, explicit at world step 2 ms, at w_max h_s from 1.9 down */
static void wh_ladder(int N)
{
    result ref = run_ours(N, FX_LUMPED_EXPLICIT, 1e-4, DUR);
    static const double whs[] = {1.9, 1.6, 1.3, 1.0, 0.7, 0.5};
    for (size_t s = 0; s < sizeof whs / sizeof *whs; s++) {
        g_wh = whs[s];
        result r = run_ours(N, FX_LUMPED_EXPLICIT, 2e-3, DUR);
        if (isfinite(r.err)) errors(&r, &ref);
        char what[64];
        snprintf(what, sizeof what, "explicit, w_max h_s = %.1f", whs[s]);
        row(N, what, &r, DUR);
        free(r.T);
        fflush(stdout);
    }
    g_wh = 0;
    free(ref.T);
}

int main(int argc, char **argv)
{
    if (argc > 4 && !strcmp(argv[1], "--one")) { /* --one N h wh [dur]: ours explicit, error vs ref */
        dInitODE2(0);
        int N = atoi(argv[2]);
        double h = atof(argv[3]), dur = argc > 5 ? atof(argv[5]) : 20;
        result ref = run_ours(N, FX_LUMPED_EXPLICIT, 1e-4, dur);
        g_wh = atof(argv[4]);
        result r = run_ours(N, FX_LUMPED_EXPLICIT, h, dur);
        int n = r.nT < ref.nT ? r.nT : ref.nT;
        r.err = ma_err(r.T, ref.T, n);
        double mx = 0;
        for (int k = 0; k < r.nT; k++) if (fabs(r.T[k]) > mx) mx = fabs(r.T[k]);
        printf("N %d h %g wh %g: substeps %d err %.3g max T %.4g cpu %.2f\n", N, h, g_wh, r.substeps, r.err, mx, r.cpu);
        return 0;
    }
    if (argc > 2 && !strcmp(argv[1], "--tow")) { /* --tow N...: only the floor, the tow's added cost (auto) and the ODE chain, 50 s */
        dInitODE2(0);
        for (int a = 2; a < argc; a++) {
            int N = atoi(argv[a]);
            const double dur = T_CMP;
            result ref = run_ours(N, FX_LUMPED_EXPLICIT, 1e-4, dur);
            double wmax = 2 * sqrt(CT * N / (RHO * L0 / N)), tmax = 0, wh = NAN, fl = NAN;
            for (int k = 0; k < ref.nT; k++) if (ref.T[k] > tmax) tmax = ref.T[k];
            static const double whs[] = {1.9, 1.6, 1.3, 1.0, 0.7, 0.5};
            for (size_t s = 0; s < sizeof whs / sizeof *whs && isnan(wh); s++) {
                result f = run_soa(N, whs[s] / wmax, dur, 10 * tmax);
                if (isfinite(f.err)) errors(&f, &ref);
                char what[64];
                snprintf(what, sizeof what, "floor: plain-C SoA Verlet, w_max h = %.1f", whs[s]);
                row(N, what, &f, dur);
                if (f.err <= 0.01) { wh = whs[s]; fl = f.cpu / dur; }
                free(f.T);
            }
            int sch = 0;
            double add = tow_added(N, "auto", &sch);
            result f = run_soa(N, wh / wmax, TOW_DUR, 10 * tmax);
            double fl2 = f.cpu / TOW_DUR;
            free(f.T);
            printf("| %d | **tow, case 1, h = 2 ms, auto (%s)**: added cost %.3g ms per simulated s; floor (w_max h = %.1f) %.3g ms before, %.3g ms right after: ratio %.2f | | | | | | | |\n",
                   N, sch == FX_LUMPED_GENALPHA ? "genalpha" : "explicit", 1e3 * add, wh, 1e3 * fl, 1e3 * fl2, add / fl2);
            result o;
            double od = ode_ladder(N, &ref, &o);
            row(N, "ODE bodies + dBodyAddForce", &o, od);
            printf("| %d | **ratio**: ODE chain CPU / the chain's added cost in the tow (auto) | | | %.0fx | | | | |\n", N, (o.cpu / od) / add);
            fflush(stdout);
            free(o.T);
            free(ref.T);
        }
        dCloseODE();
        return 0;
    }
    if (argc > 2 && !strcmp(argv[1], "--auto")) {
        dInitODE2(0);
        auto_table(argc, argv);
        dCloseODE();
        return 0;
    }
    if (argc > 2 && !strcmp(argv[1], "--wh")) {
        dInitODE2(0);
        for (int i = 2; i < argc; i++) wh_ladder(atoi(argv[i]));
        dCloseODE();
        return 0;
    }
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
