/* app/app_study.h — the skeleton of an executable that runs several worlds
 * and compares them (flexode-fidelity: one run per tether model, forked), so
 * it cannot be fx_app_main's single run. It shares that skeleton's order and
 * conventions (app/app.h):
 *   parse -> configure -> check -> prepare --out -> runs and report -> finish.
 * Bad input is reported before --out is touched: one line "PROG: message",
 * exit 2, nothing written. After --out is prepared the runs write into the
 * sibling directory fx_outdir_finish moves into place (engine/cli.h); a
 * failed run exits 1 and keeps what was written; SIGINT/SIGTERM exit as
 * fx_exit_status(FX_EINTR). */
#ifndef FX_APP_STUDY_H
#define FX_APP_STUDY_H

#include "cli.h"
#include "config.h"

typedef struct fx_study fx_study;

typedef struct fx_study_def {
    const char *prog, *purpose, *usage_extra, *out_default;
    const fx_cli_alias *aliases;
    /* the key table the options are parsed against (--set, --config) */
    const fx_param_def *keys;
    /* s->cfg from the parsed options (a front-end may choose defaults from
     * them, as fidelity's free workload does) */
    int (*configure)(fx_study *s, fx_err *err);
    /* (optional) every check that needs no output directory */
    int (*check)(fx_study *s, fx_err *err);
    /* (optional) after --out is prepared (s->cli.out is the directory to write) */
    int (*prepare)(fx_study *s, fx_err *err);
    /* the runs and the report; *failed: runs that failed (exit 1, the report
     * still written); a nonzero return is the report's own failure (err) */
    int (*run)(fx_study *s, int *failed, fx_err *err);
    /* (optional) the last line on success, without --quiet; final_dir is --out */
    void (*done)(const fx_study *s, const char *final_dir);
} fx_study_def;

struct fx_study {
    const fx_study_def *def;
    fx_cli cli;
    fx_config cfg;
    void *user;  /* the front-end's own state */
};

/* Runs the whole skeleton; returns the exit status (0, 1, 2, or a signal's). */
int fx_study_main(const fx_study_def *def, fx_study *s, int argc, char **argv);

#endif
