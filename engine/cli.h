/* engine/cli.h — the command line every scenario shares (README, the command-line contract "Command
 * line and outputs"), the effective configuration it builds, and the output
 * directory. Scenario-specific options are aliases of keys (--case N is
 * --set case=N) so everything a user sets ends up in run.cfg. */
#ifndef FX_CLI_H
#define FX_CLI_H

#include "config.h"

#define FX_CLI_MAX_SETS 256

typedef struct fx_cli_alias {
    const char *option; /* "--case" */
    const char *key;    /* "case" */
    const char *help;
} fx_cli_alias;

typedef struct fx_cli {
    const char *prog;        /* "flexode-tow" */
    const char *purpose;     /* one line for --help */
    const char *usage_extra; /* extra --help text (outputs, examples), may be NULL */
    const fx_cli_alias *aliases; /* terminated by {0} */
    /* parsed */
    const char *config_path;
    const char *sets[FX_CLI_MAX_SETS]; /* "key=value", in order */
    int nsets;
    const char *out;         /* output directory */
    int quiet, frames, video;
    int vtk;                 /* --vtk: ParaView files in OUT/vtk/ at the sample rate */
    int png;                 /* --frames given: PNG files (--video alone may make only a movie) */
    double fps;
    int width, height;
} fx_cli;

/* Parses argv. Returns FX_OK, 1 when --help/--version/--help-keys was printed
 * (exit 0), or FX_EINPUT with err naming the option, the value and the reason.
 * --duration S and --dt S become --set run.duration=S / run.dt=S. */
int fx_cli_parse(fx_cli *cli, int argc, char **argv, const fx_param_def *defs, fx_err *err);

/* Case rows: for a scenario with a "case" key, returns the "key=value" list of
 * case n (NULL-terminated), or NULL when n is not a case. */
typedef const char *const *(*fx_case_rows_fn)(int n);

/* Builds the effective configuration: defaults, then the case row (the case is
 * the last one given in the file or on the command line), then the file, then
 * --set in order. */
int fx_cli_config(const fx_cli *cli, fx_config *cfg, fx_case_rows_fn rows, fx_err *err);

/* A run never writes into --out directly. fx_outdir_prepare checks dir (absent,
 * or a writable directory), creates its missing parents and a temporary
 * sibling DIR.flexode-tmp.PID with plots/, sets *work to that sibling (write
 * everything there) and installs the SIGINT/SIGTERM handlers (fx.h). FX_EINPUT
 * naming --out on failure, with the parents it created removed again. Call
 * only after all input is validated.
 * fx_outdir_finish moves the run into place when it ends (finished, failed or
 * interrupted): into an absent or empty dir by one rename; over an earlier run
 * (a dir holding summary.json, run.cfg, mission.json or report.md) by an
 * atomic exchange, the old run then removed, so old and new files never mix
 * and a run killed before this point leaves the earlier one untouched; into a
 * dir holding other files (flexode-sweep's cmd.sh, stdout.txt) entry by entry,
 * those files kept. fx_outdir_abort removes the sibling (bad input found after
 * prepare). While a run directory is being written, fx_outdir_prepare of a
 * directory inside it (a campaign's capture) just creates it and plots/. */
int fx_outdir_prepare(const char *dir, const char **work, fx_err *err);
int fx_outdir_finish(fx_err *err);
void fx_outdir_abort(void);
/* The --out given to fx_outdir_prepare (trailing slashes removed). */
const char *fx_outdir_final(void);

/* A run may take at most this many steps (run.duration / run.dt). */
#define FX_MAX_STEPS 2e9
/* FX_EINPUT when run.duration / run.dt exceeds FX_MAX_STEPS (fx_cli_config calls it). */
int fx_check_steps(const fx_config *cfg, fx_err *err);

/* dir/name into buf. */
const char *fx_path(char *buf, size_t n, const char *dir, const char *name);

#endif
