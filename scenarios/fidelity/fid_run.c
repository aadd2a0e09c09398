/* scenarios/fidelity/fid_run.c — keys, the model list, the scenes and one
 * model's run (flexode-fidelity forks one process per model). */
#include "fid.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>

#include "cli.h"
#include "render.h"
#include "record.h"
#include "run.h"
#include "spectrum.h"

const char *const fid_cols[FC_N] = {"t", "tension", "tension_debris", "mid_y", "mid_z", "probe_y", "probe_z",
                                    "tip1", "tip2", "length", "nslack"};

static const fx_param_def extra_keys[] = {
    {"fidelity.workload", FX_T_STRING, "tow", 0, 0, 0, "tow|free", "",
     "tow: the paper's tow (--case); free: issue 3's free-tether workload"},
    {"fidelity.lumped", FX_T_STRING, "5,10,20,50,100,200", 0, 0, 0, NULL, "", "lumped segment counts N to run"},
    {"fidelity.modal", FX_T_STRING, "1,3,5,10", 0, 0, 0, NULL, "", "modal string-mode counts n to run"},
    {"fidelity.jobs", FX_T_INT, "0", 0, 0, 64, NULL, "", "runs in parallel (0: one per core)"},
    {"free.bow", FX_T_DOUBLE, "0.05", FX_P_NONNEG, 0, 0, NULL, "m", "free workload: initial bow 0.05 sin(pi x/l0) in z"},
    {0},
};

int fid_keys_init(fid_keys *k, const char *default_case)
{
    int n = 0;
    memset(k, 0, sizeof *k);
    for (const fx_param_def *d = fx_tow_keys; d->key; d++) {
        if (n >= 120) return FX_ENOMEM;
        k->defs[n] = *d;
        if (!strcmp(d->key, "case")) k->defs[n].def = default_case;
        n++;
    }
    for (const fx_param_def *d = extra_keys; d->key; d++) k->defs[n++] = *d;
    return FX_OK;
}

/* "5,10,20" -> models of kind `model`, sizes in [1, max] */
static int parse_list(const char *key, const char *text, const char *model, int max, fid_model *m, int *n, fx_err *err)
{
    const char *p = text;
    while (*p) {
        char *end;
        errno = 0;
        long v = strtol(p, &end, 10);
        if (end == p || errno || v < 1 || v > max || (*end && *end != ','))
            return fx_errf(err, FX_EINPUT, "%s = %s: expected a comma-separated list of integers 1..%d", key, text, max);
        if (*n >= FID_MAX_MODELS) return fx_errf(err, FX_EINPUT, "%s = %s: more than %d models in all", key, text, FID_MAX_MODELS);
        fid_model *q = &m[(*n)++];
        snprintf(q->model, sizeof q->model, "%s", model);
        snprintf(q->label, sizeof q->label, "%s_%ld", model, v);
        q->size = (int)v;
        p = *end ? end + 1 : end;
    }
    return FX_OK;
}

int fid_models(const fx_config *cfg, fid_model *m, int *n, fx_err *err)
{
    int rc;
    *n = 1;
    memset(m, 0, sizeof *m);
    snprintf(m->label, sizeof m->label, "spring");
    snprintf(m->model, sizeof m->model, "spring");
    if ((rc = parse_list("fidelity.lumped", fx_cfg_s(cfg, "fidelity.lumped"), "lumped", 2000, m, n, err))) return rc;
    return parse_list("fidelity.modal", fx_cfg_s(cfg, "fidelity.modal"), "modal", 50, m, n, err);
}

/* ---- scenes ---- */

static fx_body *free_body(fx_world *w, const char *name, double m, double x, fx_err *err)
{
    fx_body_def d = fx_body_def_default();
    d.name = name;
    d.mass = m;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 0.4 * m * 0.25; /* a 0.5 m sphere: drawing only */
    d.pos_w[0] = x;
    d.shape = FX_SHAPE_SPHERE;
    d.dims[0] = 0.5;
    return fx_world_add_body(w, &d, err);
}

static void bow_lumped(fx_elem *e, double a)
{
    int n = fx_lumped_nnodes(e) - 1;
    for (int i = 1; i < n; i++) {
        double p[3], v[3];
        fx_lumped_node(e, i, p, v);
        p[2] += a * sin(M_PI * i / n);
        fx_lumped_set_node(e, i, p, v);
    }
}

static void bow_shape(double s, double out[3], void *ctx)
{
    fx_v3_set(out, 0, 0, *(const double *)ctx * sin(M_PI * s));
}

/* A 0.5 m sphere of mass m at (x, 0, 0), at rest (drawing only: no contact). */
static fx_scene_body *free_scene_body(fx_scene *sc, const char *name, double m, double x, fx_err *err)
{
    fx_scene_body *b = fx_scene_add(sc, "bodies", name, err);
    if (!b) return NULL;
    b->mass = m;
    fx_v3_set(b->inertia, 0.4 * m * 0.25, 0.4 * m * 0.25, 0.4 * m * 0.25);
    fx_v3_set(b->pos, x, 0, 0);
    snprintf(b->shape, sizeof b->shape, "sphere");
    fx_v3_set(b->dims, 0.5, 0, 0);
    return b;
}

/* The free tether as a scene (bodies debris and tug, the tow's thruster and
 * tether between the bodies' centres), built by the scene builder; then the
 * bow, which no scene key describes. */
int fid_free_build(fx_tow *tow, const fx_config *cfg, fx_err *err)
{
    memset(tow, 0, sizeof *tow);
    if (fx_cfg_d(cfg, "tug.burn_end") <= fx_cfg_d(cfg, "tug.burn_start")) /* as the tow's scene (fx_tow_scene) */
        return fx_errf(err, FX_EINPUT, "tug.burn_end = %g: must be after tug.burn_start = %g",
                       fx_cfg_d(cfg, "tug.burn_end"), fx_cfg_d(cfg, "tug.burn_start"));
    fx_scene *sc = malloc(sizeof *sc); /* tens of kB: off the stack */
    if (!sc) return fx_errf(err, FX_ENOMEM, "out of memory");
    fx_scene_init(sc);
    double bow = fx_cfg_d(cfg, "free.bow");
    fx_built b;
    int rc = FX_EINPUT;
    if (free_scene_body(sc, "debris", fx_cfg_d(cfg, "debris.mass"), 0, err) &&
        free_scene_body(sc, "tug", fx_cfg_d(cfg, "tug.mass"), fx_cfg_d(cfg, "tether.l0"), err))
        rc = fx_tow_scene_thrust(sc, cfg, err);
    if (!rc) rc = fx_tow_scene_tether(sc, cfg, err);
    if (!rc) {
        fx_v3_set(sc->tethers[0].a_point, 0, 0, 0); /* centre to centre */
        sc->run.dt = fx_cfg_d(cfg, "run.dt");
        rc = fx_scene_validate(sc, err);
    }
    if (!rc) {
        rc = fx_scene_build(sc, &b, err);
        if (rc) tow->w = b.w;
        else rc = fx_tow_from_built(tow, sc, &b, cfg);
    }
    free(sc);
    if (rc) return rc;
    const char *model = fx_cfg_s(cfg, "tether.model");
    if (!strcmp(model, "lumped")) bow_lumped(tow->tether, bow);
    else if (!strcmp(model, "modal")) fx_modal_tether_project(tow->tether, bow_shape, &bow);
    return FX_OK;
}

int fid_scene_build(fid_scene *s, const fx_config *cfg, int workload, fx_err *err)
{
    s->workload = workload;
    return workload == FID_FREE ? fid_free_build(&s->tow, cfg, err) : fx_tow_build(&s->tow, cfg, err);
}

void fid_scene_free(fid_scene *s) { fx_tow_free(&s->tow); }

/* ---- read-outs ---- */

void fid_tether_offset(const fx_elem *e, double s, double out[3])
{
    fx_v3_set(out, 0, 0, 0);
    if (!strcmp(e->ops->kind, "tether_modal")) {
        fx_modal_tether_eta(e, s, out);
        return;
    }
    if (strcmp(e->ops->kind, "tether_lumped")) return;
    int n = fx_lumped_nnodes(e) - 1, i = (int)(s * n);
    if (i >= n) i = n - 1;
    double f = s * n - i, a[3], b[3], p0[3], p1[3], d[3], c[3];
    fx_lumped_node(e, 0, a, NULL);
    fx_lumped_node(e, n, b, NULL);
    fx_lumped_node(e, i, p0, NULL);
    fx_lumped_node(e, i + 1, p1, NULL);
    fx_v3_sub(d, b, a);
    for (int k = 0; k < 3; k++) {
        c[k] = a[k] + s * d[k];
        out[k] = p0[k] + f * (p1[k] - p0[k]) - c[k];
    }
    double l2 = fx_v3_dot(d, d);
    if (l2 > 0) fx_v3_axpy(out, -fx_v3_dot(out, d) / l2, d);
}

/* ---- the pluck test ---- */

double fid_pluck_tension(const fx_config *cfg)
{
    double F[3], m1 = fx_cfg_d(cfg, "tug.mass"), m2 = fx_cfg_d(cfg, "debris.mass");
    fx_cfg_v3(cfg, "tug.thrust", F);
    if (strcmp(fx_cfg_s(cfg, "fidelity.workload"), "free"))
        m2 += fx_cfg_i(cfg, "panel.count") * fx_cfg_d(cfg, "panel.mu") * fx_cfg_d(cfg, "panel.length");
    return fx_v3_norm(F) * m2 / (m1 + m2); /* docs/model.md §1: 17.22 N with the panels */
}

void fid_peaks_near(const double *x, int n, double dt, const double f_ref[3], double f[3])
{
    fx_spectrum sp;
    fx_err err;
    f[0] = f[1] = f[2] = NAN;
    if (fx_spectrum_compute(&sp, x, n, dt, &err)) return;
    for (int j = 0; j < 3; j++) {
        fx_spectrum win = sp;
        int k0 = (int)(0.8 * f_ref[j] / sp.df), k1 = (int)(1.2 * f_ref[j] / sp.df) + 1;
        if (k0 < 1 || k1 >= sp.n) continue;
        win.amp = sp.amp + k0 - 1; /* a window of the spectrum with a guard bin each side */
        win.n = k1 - k0 + 2;
        double fw;
        if (fx_spectrum_peaks(&win, 0, 0, win.n * sp.df, &fw, 1) == 1) f[j] = fw + (k0 - 1) * sp.df;
    }
    fx_spectrum_free(&sp);
}

static void pluck_shape(double s, double out[3], void *ctx)
{
    (void)ctx;
    fx_v3_set(out, 0, 0, 0.02 * (s < 0.2 ? s / 0.2 : (1 - s) / 0.8));
}

static fx_elem *pluck_rig(const fx_config *cfg, const fid_model *m, fx_world *w, double l, fx_err *err)
{
    fx_body *a = free_body(w, "a", 1e12, 0, err), *b = free_body(w, "b", 1e12, l, err);
    double o[3] = {0, 0, 0};
    fx_tether_params tp = {
        .l0 = fx_cfg_d(cfg, "tether.l0"), .ct = fx_cfg_d(cfg, "tether.ct"), .density = fx_cfg_d(cfg, "tether.density"),
        .segments = m->size, .modes = m->size,
    };
    if (!a || !b) return NULL;
    fx_elem *e = fx_tether_create(m->model, &tp, a, o, b, o, err);
    if (!e || fx_world_add_elem(w, e, err)) return NULL;
    if (!strcmp(m->model, "modal")) fx_modal_tether_project(e, pluck_shape, NULL);
    else
        for (int i = 1; i < m->size; i++) {
            double p[3], v[3] = {0, 0, 0}, eta[3];
            pluck_shape((double)i / m->size, eta, NULL);
            fx_v3_set(p, l * i / m->size, 0, eta[2]);
            fx_lumped_set_node(e, i, p, v);
        }
    return e;
}

void fid_pluck(const fx_config *cfg, const fid_model *m, double f[3])
{
    double T = fid_pluck_tension(cfg), l0 = fx_cfg_d(cfg, "tether.l0"), ct = fx_cfg_d(cfg, "tether.ct");
    double l = l0 + T / ct, rho_s = fx_cfg_d(cfg, "tether.density") * l0 / l, dt = 0.01, fref[3];
    fx_err err;
    f[0] = f[1] = f[2] = NAN;
    for (int n = 1; n <= 3; n++) fref[n - 1] = n / (2 * l) * sqrt(T / rho_s);
    fx_world *w = fx_world_create(fx_cfg_d(cfg, "run.dt"));
    fx_elem *e = w ? pluck_rig(cfg, m, w, l, &err) : NULL;
    int ns = (int)(40.0 / dt), every = (int)(dt / fx_cfg_d(cfg, "run.dt") + 0.5);
    double *z = e ? malloc((size_t)ns * sizeof *z) : NULL;
    for (int k = 0; z && k < ns; k++) {
        double q[3];
        for (int j = 0; j < (every > 0 ? every : 1); j++) fx_world_step(w);
        fid_tether_offset(e, FID_PROBE_S, q);
        z[k] = q[2];
    }
    if (z) fid_peaks_near(z, ns, every > 0 ? every * fx_cfg_d(cfg, "run.dt") : dt, fref, f);
    for (int j = m->size; !strcmp(m->model, "modal") && j < 3; j++) f[j] = NAN; /* only n modes exist */
    free(z);
    fx_world_destroy(w);
}

/* ---- one model ---- */

typedef struct runner {
    fid_scene sc;
    fx_csv csv;
    fx_events_file ev;
    fid_result res;
    fx_frames *frames;  /* NULL without --frames */
    const char *label;
    char vtk[1200];     /* --vtk: runs/<label>/ (its vtk/ holds the files); empty: none */
} runner;

static int frame(fx_run *r, void *data)
{
    runner *u = data;
    const fx_tether *t = (const fx_tether *)u->sc.tow.tether;
    char l0[96], l1[96];
    snprintf(l0, sizeof l0, "t = %6.2f s   %s", r->w->t, u->label);
    snprintf(l1, sizeof l1, "T = %7.2f N   mid-span offset %+7.1f mm", t->tension_b, 1e3 * t->midspan);
    const char *lines[2] = {l0, l1};
    return fx_frames_write(u->frames, r->w, lines, 2, &r->err);
}

static int sample(fx_run *r, void *data)
{
    runner *u = data;
    const fx_tow *tow = &u->sc.tow;
    const fx_tether *t = (const fx_tether *)tow->tether;
    double row[FC_N], pr[3];
    row[FC_T] = r->w->t;
    row[FC_TENSION] = t->tension_b; /* b is the tug */
    row[FC_TENSION_A] = t->tension_a;
    row[FC_MID_Y] = t->midspan_w[1];
    row[FC_MID_Z] = t->midspan_w[2];
    fid_tether_offset(tow->tether, FID_PROBE_S, pr);
    row[FC_PROBE_Y] = pr[1];
    row[FC_PROBE_Z] = pr[2];
    for (int i = 0; i < 2; i++) {
        int on = i < tow->npanels && isnan(fx_modal_break_time(tow->panels, i));
        double tip = on ? fx_modal_tip(tow->panels, i) : NAN;
        row[FC_TIP1 + i] = tip;
        if (on && fabs(tip) > u->res.max_tip[i]) u->res.max_tip[i] = fabs(tip);
    }
    row[FC_LENGTH] = t->length;
    row[FC_NSLACK] = t->nslack;
    if (t->tension_b > u->res.tension_max) u->res.tension_max = t->tension_b;
    if (fx_events_flush(&u->ev, r->w, &r->err)) return FX_EIO;
    errno = 0;
    return fx_csv_row(&u->csv, row) ? fx_errf(&r->err, FX_EIO, "%s: write failed (%s)", u->csv.path, errno ? strerror(errno) : "I/O error") : FX_OK;
}

static void write_res(const char *path, const fid_result *r)
{
    FILE *f = fopen(path, "w");
    if (!f) return;
    fprintf(f, "ok %d\nwall_s %.9g\nsteps %.17g\nt_end %.17g\nbreak1 %.17g\nbreak2 %.17g\n", r->ok, r->wall_s, r->steps,
            r->t_end, r->break_t[0], r->break_t[1]);
    fprintf(f, "max_tip1 %.17g\nmax_tip2 %.17g\ntension_max %.17g\nscheme %d\nsubsteps %d\nnodes %d\n",
            r->max_tip[0], r->max_tip[1], r->tension_max, r->scheme, r->substeps, r->nodes);
    fprintf(f, "pluck_f1 %.17g\npluck_f2 %.17g\npluck_f3 %.17g\nerror %s\n", r->pluck_f[0], r->pluck_f[1], r->pluck_f[2], r->error);
    fclose(f);
}

static int run_loop(runner *u, const fx_config *cfg, double frame_dt)
{
    fx_run run = {
        .w = u->sc.tow.w, .label = "flexode-fidelity", .duration = fx_cfg_d(cfg, "run.duration"),
        .sample_dt = fx_cfg_d(cfg, "run.sample_dt"), .quiet = 1, .blowup = 10.0, .sample = sample, .data = u,
        .frame_dt = u->frames ? frame_dt : 0, .frame = u->frames ? frame : NULL,
        .vtk_dir = u->vtk[0] ? u->vtk : NULL,
    };
    int rc = fx_run_loop(&run);
    fid_result *r = &u->res;
    const fx_tow *tow = &u->sc.tow;
    r->ok = rc == FX_OK;
    if (rc) snprintf(r->error, sizeof r->error, "%s", run.err.msg);
    r->wall_s = run.wall_s;
    r->steps = (double)tow->w->steps;
    r->t_end = tow->w->t;
    for (int i = 0; i < 2; i++) r->break_t[i] = i < tow->npanels ? fx_modal_break_time(tow->panels, i) : NAN;
    if (!strcmp(tow->tether->ops->kind, "tether_lumped")) {
        r->scheme = fx_lumped_scheme(tow->tether);
        r->substeps = fx_lumped_substeps(tow->tether);
        r->nodes = fx_lumped_nnodes(tow->tether) - 2;
    }
    return rc;
}

/* runs/<label>/frames/ for this model's frames. */
static int open_frames(runner *u, const fx_config *cfg, const char *dir, const fx_cli *cli, fx_err *err)
{
    char sub[1200];
    snprintf(sub, sizeof sub, "%s/runs/%s", dir, u->label);
    if (mkdir(sub, 0777) && errno != EEXIST) return fx_errf(err, FX_EIO, "%s: cannot create (%s)", sub, strerror(errno));
    u->frames = fx_frames_open(sub, cli, cfg, err);
    return u->frames ? FX_OK : FX_EIO;
}

int fid_run_model(fx_config *cfg, int workload, const fid_model *m, const char *dir, const fx_cli *cli)
{
    runner u;
    fx_err err = {{0}};
    char path[1200], val[32];
    memset(&u, 0, sizeof u);
    u.label = m->label;
    fx_config_set(cfg, "tether.model", m->model, "fidelity", &err);
    snprintf(val, sizeof val, "%d", m->size > 0 ? m->size : 1);
    if (!strcmp(m->model, "lumped")) fx_config_set(cfg, "tether.segments", val, "fidelity", &err);
    if (!strcmp(m->model, "modal")) fx_config_set(cfg, "tether.modes", val, "fidelity", &err);
    snprintf(path, sizeof path, "%s/runs/%s.csv", dir, m->label);
    int rc = fid_scene_build(&u.sc, cfg, workload, &err);
    if (!rc) rc = fx_csv_open(&u.csv, path, fid_cols, FC_N, &err);
    snprintf(path, sizeof path, "%s/runs/%s_events.csv", dir, m->label);
    if (!rc) rc = fx_events_open(&u.ev, path, &err);
    u.res.break_t[0] = u.res.break_t[1] = NAN;
    if (!rc && cli && cli->frames) rc = open_frames(&u, cfg, dir, cli, &err);
    if (!rc && cli && cli->vtk) {
        snprintf(u.vtk, sizeof u.vtk, "%s/runs/%s", dir, u.label);
        if (mkdir(u.vtk, 0777) && errno != EEXIST) rc = fx_errf(&err, FX_EIO, "%s: cannot create (%s)", u.vtk, strerror(errno));
    }
    if (rc) snprintf(u.res.error, sizeof u.res.error, "%s", err.msg);
    else rc = run_loop(&u, cfg, cli ? 1.0 / cli->fps : 0);
    if (u.frames && fx_frames_close(u.frames, cli->video, 1, &err) && !rc) {
        snprintf(u.res.error, sizeof u.res.error, "%s", err.msg);
        rc = FX_EIO;
    }
    u.res.pluck_f[0] = u.res.pluck_f[1] = u.res.pluck_f[2] = NAN;
    if (strcmp(m->model, "spring")) fid_pluck(cfg, m, u.res.pluck_f);
    if (u.ev.f && fx_events_close(&u.ev, u.sc.tow.w, &err) && !rc) { snprintf(u.res.error, sizeof u.res.error, "%s", err.msg); rc = FX_EIO; }
    if (u.csv.f && fx_csv_close(&u.csv, &err) && !rc) { snprintf(u.res.error, sizeof u.res.error, "%s", err.msg); rc = FX_EIO; }
    if (rc) u.res.ok = 0;
    snprintf(path, sizeof path, "%s/runs/%s.res", dir, m->label);
    write_res(path, &u.res);
    if (u.sc.tow.w) fid_scene_free(&u.sc);
    return fx_exit_status(rc);
}

int fid_read_result(const char *dir, const fid_model *m, fid_result *r)
{
    char path[1200], key[32], line[640];
    memset(r, 0, sizeof *r);
    r->break_t[0] = r->break_t[1] = NAN;
    snprintf(path, sizeof path, "%s/runs/%s.res", dir, m->label);
    FILE *f = fopen(path, "r");
    if (!f) return FX_EIO;
    while (fgets(line, sizeof line, f)) {
        double v = NAN;
        if (sscanf(line, "%31s", key) != 1) continue;
        const char *val = line + strlen(key) + 1;
        if (!strcmp(key, "error")) { snprintf(r->error, sizeof r->error, "%s", val); r->error[strcspn(r->error, "\n")] = 0; continue; }
        v = strtod(val, NULL);
        if (!strcmp(key, "ok")) r->ok = (int)v;
        else if (!strcmp(key, "wall_s")) r->wall_s = v;
        else if (!strcmp(key, "steps")) r->steps = v;
        else if (!strcmp(key, "t_end")) r->t_end = v;
        else if (!strcmp(key, "break1")) r->break_t[0] = v;
        else if (!strcmp(key, "break2")) r->break_t[1] = v;
        else if (!strcmp(key, "max_tip1")) r->max_tip[0] = v;
        else if (!strcmp(key, "max_tip2")) r->max_tip[1] = v;
        else if (!strcmp(key, "tension_max")) r->tension_max = v;
        else if (!strcmp(key, "scheme")) r->scheme = (int)v;
        else if (!strcmp(key, "substeps")) r->substeps = (int)v;
        else if (!strcmp(key, "nodes")) r->nodes = (int)v;
        else if (!strncmp(key, "pluck_f", 7) && key[7] >= '1' && key[7] <= '3') r->pluck_f[key[7] - '1'] = v;
    }
    fclose(f);
    return FX_OK;
}

/* ---- time series back from runs/<label>.csv ---- */

static int grow(fid_series *s, int *cap)
{
    int nc = *cap ? 2 * *cap : 4096;
    for (int c = 0; c < FC_N; c++) {
        double *p = realloc(s->col[c], (size_t)nc * sizeof *p);
        if (!p) return FX_ENOMEM;
        s->col[c] = p;
    }
    *cap = nc;
    return FX_OK;
}

int fid_read_series(const char *dir, const fid_model *m, fid_series *s, fx_err *err)
{
    char path[1200], line[2048];
    int cap = 0;
    memset(s, 0, sizeof *s);
    snprintf(path, sizeof path, "%s/runs/%s.csv", dir, m->label);
    FILE *f = fopen(path, "r");
    if (!f) return fx_errf(err, FX_EIO, "%s: %s", path, strerror(errno));
    if (!fgets(line, sizeof line, f)) { fclose(f); return fx_errf(err, FX_EIO, "%s: empty", path); }
    while (fgets(line, sizeof line, f)) {
        if (s->nrows == cap && grow(s, &cap)) { fclose(f); return fx_errf(err, FX_ENOMEM, "out of memory reading %s", path); }
        char *p = line;
        for (int c = 0; c < FC_N; c++) {
            s->col[c][s->nrows] = strtod(p, &p);
            if (*p == ',') p++;
        }
        s->nrows++;
    }
    fclose(f);
    return FX_OK;
}

void fid_series_free(fid_series *s)
{
    for (int c = 0; c < FC_N; c++) free(s->col[c]);
    memset(s, 0, sizeof *s);
}
