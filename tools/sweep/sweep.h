/* tools/sweep/sweep.h — flexode-sweep: parameter sweeps and Monte Carlo of any
 * scenario executable that honours the command-line contract of README.md.
 *
 * Data flow:
 *   spec.cfg --sw_spec_load--> sw_spec --sw_plan_build--> sw_plan (points)
 *   sw_plan --sw_plan_write--> DIR/plan.tsv (frozen: what every backend runs)
 *   backend (local fork/exec, or a Slurm array task) runs points, each into
 *   DIR/points/NNNNNN/ and finishes it by writing result.json atomically
 *   (the "done" marker); sw_collect reads markers + summary.json files and
 *   writes DIR/points.csv, DIR/summary.json and DIR/plots/.
 * The sweep never touches a world; it only starts scenario processes.
 * Errors follow include/flexode/fx.h: int return, fx_err with key, value and reason. */
#ifndef FX_SWEEP_H
#define FX_SWEEP_H

#include <stdio.h>

#include "fx.h"

#define SW_KEY_MAX 128
#define SW_VAL_MAX 128
#define SW_PATH_MAX 4096

/* ---- the spec (checked once on load, then const) ---- */

typedef enum { SW_VALUES = 0, SW_LINEAR, SW_LOG } sw_range;
typedef enum { SW_UNIFORM = 0, SW_NORMAL, SW_LOGNORMAL } sw_dist;

/* One grid axis: a scenario key and its n values. */
typedef struct sw_axis {
    char key[SW_KEY_MAX];
    char tmpl[SW_VAL_MAX]; /* "" or a template such as "{},0,0" for a vector key */
    sw_range range;
    int n;
    char (*val)[SW_VAL_MAX]; /* n value strings as passed to --set (before the template) */
    double *num;             /* n numbers (NaN where a listed value is not numeric) */
} sw_axis;

/* One uncertain key of the Monte Carlo part. */
typedef struct sw_mc_key {
    char key[SW_KEY_MAX];
    char tmpl[SW_VAL_MAX];
    sw_dist dist;
    double a, b; /* uniform: min, max; normal: mean, sd; lognormal: median, sigma (of ln x) */
} sw_mc_key;

typedef struct sw_spec {
    char path[SW_PATH_MAX];     /* the spec file as given */
    char scenario[SW_PATH_MAX]; /* resolved absolute path of the executable */
    double duration;            /* s; NaN: the scenario's default */
    int nargs;
    char **args;                /* extra arguments before the --set overrides */
    int nset;
    char **set;                 /* fixed "key=value" overrides */
    int naxes;
    sw_axis *axes;
    int nmc;                    /* Monte Carlo keys (0: no Monte Carlo) */
    sw_mc_key *mc;
    int draws;                  /* N draws (per grid point when both are given) */
    unsigned long seed;
    int ncollect;
    char **collect;             /* summary.json outputs, e.g. "panel_break_t[1]" */
    char fail_if[512];          /* failure criterion; "" for none */
    char outcome[SW_KEY_MAX];   /* the collected output the plots show */
    int outcome_log;            /* plots show log10(outcome) */
} sw_spec;

/* Loads and checks a spec; nothing is run. scenario_override (may be NULL)
 * replaces the spec's `scenario`. check_exe: the scenario must be executable. */
int sw_spec_load(sw_spec *s, const char *path, const char *scenario_override,
                 int check_exe, fx_err *err);
void sw_spec_free(sw_spec *s);

/* ---- the plan: every point's swept values ---- */

/* The plan holds the axes' values and the draws, never the points: point i's
 * values are computed from its index (sw_plan_value), so a 10^7-point grid
 * takes the memory (and plan.tsv the bytes) of its axes and draws only, and
 * its first point starts at once (docs/sweep.md, "Large grids"). */
typedef struct sw_plan {
    int npoints;
    int ncols;                   /* naxes + nmc */
    char (*colkey)[SW_KEY_MAX];  /* ncols scenario keys */
    char (*coltmpl)[SW_VAL_MAX]; /* ncols templates ("" = value as is) */
    int naxes, nmc, ndraws;      /* ndraws: 1 without Monte Carlo */
    int *axn;                    /* naxes: values per axis */
    int *axoff;                  /* naxes: where each axis starts in axval */
    char (*axval)[SW_VAL_MAX];   /* the axes' values, one after the other */
    double *draw;                /* ndraws x nmc drawn numbers */
    char scenario[SW_PATH_MAX];
    int nargs;                   /* fixed argument vector before the swept --set */
    char **args;
} sw_plan;

/* Full grid (last axis fastest) x draws; draws from gsl_rng_mt19937(seed) in
 * the order draw 0 key 0, draw 0 key 1, ... and shared by every grid point
 * (common random numbers). Point i = grid point i / ndraws, draw i % ndraws. */
int sw_plan_build(sw_plan *p, const sw_spec *s, fx_err *err);
/* DIR/plan.tsv, atomically; if one exists it must be identical (resume). */
int sw_plan_write(const sw_plan *p, const char *dir, fx_err *err);
int sw_plan_read(sw_plan *p, const char *dir, fx_err *err);
void sw_plan_free(sw_plan *p);
/* The value of column c at point i (as passed to --set, before the template). */
void sw_plan_value(const sw_plan *p, int i, int c, char *out, size_t n);
/* argv (NULL-terminated, malloc'd strings in *argv) that runs point i. */
int sw_plan_argv(const sw_plan *p, int i, const char *pdir, char ***argv, fx_err *err);
void sw_argv_free(char **argv);

/* ---- one point ---- */

enum { SW_PENDING = 0, SW_OK, SW_FAILED, SW_CRASHED };

typedef struct sw_result {
    int status;       /* SW_* */
    int code;         /* exit status, or the signal number when crashed */
    double wall_s;
    char msg[512];    /* last non-empty stderr line */
} sw_result;

/* Runs point i once, synchronously, into pdir with extra arguments appended
 * (NULL-terminated, may be NULL); fills r, writes no marker (the spec check). */
int sw_point_run_once(const sw_plan *p, int i, const char *pdir, char *const *extra, sw_result *r, fx_err *err);
/* DIR/points/NNNNNN */
void sw_point_dir(char *out, size_t n, const char *dir, int i);
/* Points of [first, last) with a marker, from one listing of DIR/points (not
 * one lookup per point: a 10^7-point sweep starts at once). When seen is not
 * NULL, bit i of it is set for every point i in [0, npoints) that has a
 * directory (npoints / 8 bytes, zeroed by the caller). */
int sw_count_done(const char *dir, int first, int last, unsigned char *seen, int npoints);
int sw_result_read(const char *pdir, sw_result *r);   /* 0 done, -1 not done */
int sw_result_write(const char *pdir, int i, const sw_result *r, fx_err *err);
const char *sw_status_name(int status);

/* ---- backends ---- */

typedef struct sw_run_opts {
    int jobs;   /* parallel points */
    int quiet;
    int first, last; /* point range [first, last) */
} sw_run_opts;

/* Runs the not-yet-done points of [first, last) with up to jobs children.
 * Returns 0, or 130/143 style (128 + signal) when interrupted, after killing
 * the children it started; finished points keep their markers. */
int sw_run_local(const sw_plan *p, const char *dir, const sw_run_opts *o, fx_err *err);

typedef struct sw_slurm_opts {
    const char *partition; /* NULL: the cluster's default */
    const char *time;      /* e.g. "00:10:00" */
    int chunk;             /* points per array task */
    int wait;
    int quiet;
} sw_slurm_opts;

/* Writes DIR/slurm/sweep.sbatch and submits it; with wait, returns when the
 * job array has ended. self: absolute path of this executable. */
int sw_slurm_submit(const sw_plan *p, const char *dir, const char *self,
                    const sw_slurm_opts *o, fx_err *err);

/* ---- outputs ---- */

/* A parsed failure criterion (see expr.c for the grammar). */
typedef struct sw_expr sw_expr;
int sw_expr_parse(sw_expr **e, const char *text, fx_err *err);
void sw_expr_free(sw_expr *e);
/* Evaluates against a summary.json object: 1 fail, 0 not, -1 cannot tell. */
int sw_expr_eval(const sw_expr *e, const void *cjson_summary);
/* When the expression is a single comparison `name OP number`: returns 1 and
 * the name and threshold (for drawing the failure boundary). */
int sw_expr_threshold(const sw_expr *e, const char **name, double *level);

/* Looks up "name" or "name[i]" (dots descend into objects) in a cJSON object.
 * Returns the cJSON item or NULL (missing); *bad = 1 if the ref is malformed. */
const void *sw_ref_lookup(const void *cjson_obj, const char *ref, int *bad);
int sw_ref_check(const char *ref, fx_err *err);

/* Reads every point: DIR/points.csv, DIR/summary.json, DIR/plots/ (PNG). */
int sw_collect(const sw_spec *s, const sw_plan *p, const char *dir, int quiet, fx_err *err);

/* Wilson score interval for k of n at z (1.959964 for 95 %). */
void sw_wilson(int k, int n, double z, double *lo, double *hi);

/* What the plots need, gathered point by point while points.csv is written
 * (plots.c), in memory bounded whatever the number of points: a map keeps at
 * most SW_MAP_CELLS x SW_MAP_CELLS cells (means over blocks of points beyond
 * that), a line one entry per axis value, Monte Carlo at most SW_MC_KEEP
 * draws (every k-th beyond that). sw_plotacc_add: point i (in plan order,
 * each point once), colnum its ncols swept numbers (NaN if not numeric),
 * outcome NaN where missing, fail 1, 0 or -1 (unknown). */
#define SW_MAP_CELLS 512
#define SW_MC_KEEP (1 << 19)
typedef struct sw_plotacc sw_plotacc;
int sw_plotacc_new(sw_plotacc **a, const sw_spec *s, const sw_plan *p);
void sw_plotacc_add(sw_plotacc *a, int i, const double *colnum, double outcome, int fail);
void sw_plotacc_free(sw_plotacc *a);
/* A map's cells (two grid keys; else -1): *bx x *by, in drawing order (row j,
 * column i at j * bx + i): the mean of the shown outcome (NaN with draws or
 * no number) and the fail_if fraction (NaN: none known); zo, zf hold bx * by. */
int sw_plotacc_map(const sw_plotacc *a, int *bx, int *by, double *zo, double *zf);
int sw_plots(const sw_spec *s, const sw_plan *p, const sw_plotacc *a, const char *dir, fx_err *err);

/* ---- utilities (util.c) ---- */

int sw_mkdir_p(const char *path, fx_err *err);
int sw_rm_rf(const char *path);
/* Writes a whole file via path.tmp + rename, so readers never see half of it. */
int sw_write_atomic(const char *path, const char *data, size_t n, fx_err *err);
char *sw_read_file(const char *path, size_t *n); /* malloc'd, NUL-terminated; NULL on error */
/* Shortest decimal that reads back as the same double. */
void sw_fmt_double(char *out, size_t n, double v);
/* Replaces "{}" in tmpl by val ("" tmpl: val itself). */
int sw_apply_tmpl(char *out, size_t n, const char *tmpl, const char *val);
double sw_now(void); /* monotonic seconds */
char *sw_strdup(const char *s);
/* out = dir + "/" + name; -1 when it does not fit. */
int sw_join(char *out, size_t n, const char *dir, const char *name);

/* A growable string buffer for building files. */
typedef struct sw_buf {
    char *s;
    size_t n, cap;
} sw_buf;
int sw_buf_printf(sw_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void sw_buf_free(sw_buf *b);
/* Appends v quoted for CSV when needed. */
int sw_buf_csv(sw_buf *b, const char *v);

#endif
