/* scenarios/fidelity/fid.h — flexode-fidelity: one scene (the tow of seed 000
 * or issue 3's free tether) run with every tether model, then compared.
 * fid_run.c builds and runs one model (in a child process) and writes
 * runs/<label>.csv and runs/<label>.res; fid_report.c reads them back and
 * writes report.md, the CSV tables and the plots. */
#ifndef FX_FID_H
#define FX_FID_H

#include "cli.h"
#include "config.h"
#include "flex.h"
#include "tow.h"

#define FID_MAX_MODELS 32
enum { FID_TOW = 0, FID_FREE = 1 };

/* Keys: the tow's plus fidelity.* and free.* (built at run time in fid_keys). */
typedef struct fid_keys {
    fx_param_def defs[128];
} fid_keys;
int fid_keys_init(fid_keys *k, const char *default_case);

typedef struct fid_model {
    char label[24];    /* "spring", "lumped_20", "modal_5" */
    char model[8];     /* tether.model */
    int size;          /* segments or modes (0: spring) */
} fid_model;

/* Parses fidelity.lumped / fidelity.modal into the model list (spring first). */
int fid_models(const fx_config *cfg, fid_model *m, int *n, fx_err *err);

/* What a run leaves behind (runs/<label>.res), besides its time series. */
typedef struct fid_result {
    int ok;
    double wall_s, steps, t_end;
    double break_t[2];   /* s, NAN: did not break */
    double max_tip[2];   /* m, peak |tip| while attached */
    double tension_max;  /* N */
    int scheme, substeps, nodes;
    double pluck_f[3];   /* Hz, pluck test: first three transverse frequencies at fid_pluck_tension */
    char error[512];
} fid_result;

/* ---- a scene: the tow, or the free tether (issue 3 benchmark workload) ---- */
typedef struct fid_scene {
    fx_tow tow;          /* the tow's world, or just w/tug/debris/tether for free */
    int workload;
} fid_scene;

/* The free tether: a body of debris.mass at the origin, one of tug.mass at
 * (l0, 0, 0), both at rest, tug.thrust on the latter, the tether between their
 * centres with its interior displaced by free.bow sin(pi x / l0) in z. Built
 * as a scene by the scene builder (app/scene_build.c), then bowed. */
int fid_free_build(fx_tow *tow, const fx_config *cfg, fx_err *err);
int fid_scene_build(fid_scene *s, const fx_config *cfg, int workload, fx_err *err);
void fid_scene_free(fid_scene *s);

/* Transverse offset of the tether at s = x / l from its chord, world frame
 * (spring: zero). */
void fid_tether_offset(const fx_elem *tether, double s, double out_w[3]);

/* Runs model m on cfg (a private copy: the caller forked), writing
 * dir/runs/<label>.csv, .res and _events.csv. Returns the exit code. */
/* Runs one model; with cli->frames it also writes runs/<label>/frames/. */
int fid_run_model(fx_config *cfg, int workload, const fid_model *m, const char *dir, const fx_cli *cli);
int fid_read_result(const char *dir, const fid_model *m, fid_result *r);

/* The pluck test of a tether model (flexode-fidelity's convergence study):
 * the ends fixed fid_pluck_tension apart, a triangular pluck at s = 0.2, the
 * spectrum of z at s = 0.3 over 40 s; f[] the peaks near the string's f_1..f_3. */
double fid_pluck_tension(const fx_config *cfg); /* N, the steady tow's F m2 / (m1 + m2), panels in m2 */
void fid_pluck(const fx_config *cfg, const fid_model *m, double f_hz[3]);
/* The largest peaks of x (sampled every dt) within +-20 % of each f_ref[0..2]. */
void fid_peaks_near(const double *x, int n, double dt, const double f_ref[3], double f_hz[3]);

/* The sampled columns of a run. */
enum { FC_T, FC_TENSION, FC_TENSION_A, FC_MID_Y, FC_MID_Z, FC_PROBE_Y, FC_PROBE_Z, FC_TIP1, FC_TIP2, FC_LENGTH,
       FC_NSLACK, FC_N };
extern const char *const fid_cols[FC_N];
#define FID_PROBE_S 0.3 /* the probe point s = x / l: sees string modes 1, 2 and 3 */

typedef struct fid_series {
    int nrows;
    double *col[FC_N];
} fid_series;
int fid_read_series(const char *dir, const fid_model *m, fid_series *s, fx_err *err);
void fid_series_free(fid_series *s);

/* ---- report ---- */
typedef struct fid_study {
    const fx_config *cfg;
    int workload;
    const char *dir;
    int n;
    fid_model m[FID_MAX_MODELS];
    fid_result r[FID_MAX_MODELS];
    fid_series s[FID_MAX_MODELS];
    double wall_total;   /* s, the whole study */
    int jobs;
    const fx_cli *cli;   /* frames options (each model renders its own frames) */
} fid_study;

int fid_report(fid_study *st, fx_err *err);

#endif
