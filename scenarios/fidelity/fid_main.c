/* scenarios/fidelity/fid_main.c — flexode-fidelity: does tether fidelity
 * change the verdict of a tow? Parse -> configure -> run every model (one
 * child process each, up to one per core; each writes only its own files, so
 * the outputs do not depend on the scheduling) -> compare -> report. It runs
 * several worlds, so it uses the study skeleton (app/app_study.h), which
 * keeps fx_app_main's order and conventions; the tow workload's world is
 * built from the tow's scene by the scene builder (fx_tow_build). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app_study.h"
#include "cli.h"
#include "fid.h"
#include "run.h"

static const fx_cli_alias aliases[] = {
    {"--case", "case", "paper case 1, 2 or 3 (docs/model.md §1; default 2)"},
    {"--workload", "fidelity.workload", "tow (default) or free (issue 3's free tether, 100 s)"},
    {"--lumped", "fidelity.lumped", "lumped segment counts, e.g. 5,10,20,50,100,200"},
    {"--modal", "fidelity.modal", "modal string-mode counts, e.g. 1,3,5,10"},
    {"--jobs", "fidelity.jobs", "runs in parallel (0: one per core)"},
    {0},
};

static const char usage_extra[] =
    "Runs the tow (or the free tether) once with each tether model: the massless\n"
    "spring, the lumped chain for each N and the string modes for each n\n"
    "(tether.model is ignored). Outputs in --out: report.md (verdict, convergence,\n"
    "cost), runs/<model>.csv (time series) and _events.csv, verdict.csv,\n"
    "convergence.csv, cost.csv, summary.json, run.cfg, plots/*.png.\n"
    "Examples:\n"
    "  flexode-fidelity                              # case 2, all models, 200 s\n"
    "  flexode-fidelity --case 3 --lumped 20,100 --modal 5\n"
    "  flexode-fidelity --workload free --out out/free\n";

/* The free workload is issue 3's: case 1's tether, 100 s, unless given. */
static const char *scan_workload(const fx_cli *cli)
{
    const char *w = "tow";
    for (int i = 0; i < cli->nsets; i++)
        if (!strncmp(cli->sets[i], "fidelity.workload=", 18)) w = cli->sets[i] + 18;
    return w;
}

static fid_keys keys; /* the tow's keys and fidelity's; parsed against case 2's defaults */
static fid_study st;

static int configure(fx_study *s, fx_err *err)
{
    fx_cli *cli = &s->cli;
    fx_config *cfg = &s->cfg;
    int rc, is_free = !strcmp(scan_workload(cli), "free");
    if (is_free) fid_keys_init(&keys, "1");
    if ((rc = fx_config_init(cfg, keys.defs, err))) return rc;
    if (is_free && (rc = fx_config_set(cfg, "run.duration", "100", "default", err))) return rc;
    return fx_cli_config(cli, cfg, fx_tow_case_rows, err);
}

static int prepare_out(fx_study *s, fx_err *err)
{
    char path[1200];
    const char *dir = s->cli.out;
    st.cli = &s->cli;
    st.dir = dir;
    snprintf(path, sizeof path, "%s/runs", dir);
    if (mkdir(path, 0777) && errno != EEXIST) return fx_errf(err, FX_EINPUT, "--out %s: cannot create runs/ (%s)", dir, strerror(errno));
    return FX_OK;
}

/* Runs the models, the costliest first, at most `jobs` at a time. */
static int run_all(fid_study *st, fx_config *cfg)
{
    int order[FID_MAX_MODELS], running = 0, next = 0, failed = 0;
    for (int i = 0; i < st->n; i++) order[i] = i;
    for (int i = 1; i < st->n; i++) /* lumped by N descending first: the long poles */
        for (int j = i; j > 0 && st->m[order[j]].size * (st->m[order[j]].model[0] == 'l') >
                                     st->m[order[j - 1]].size * (st->m[order[j - 1]].model[0] == 'l'); j--) {
            int t = order[j]; order[j] = order[j - 1]; order[j - 1] = t;
        }
    while (next < st->n || running > 0) {
        if (next < st->n && running < st->jobs) {
            fflush(NULL);
            pid_t pid = fork();
            if (pid == 0) _exit(fid_run_model(cfg, st->workload, &st->m[order[next]], st->dir, st->cli));
            if (pid < 0) return FX_ENOMEM;
            running++;
            next++;
            continue;
        }
        int status;
        if (wait(&status) > 0) {
            running--;
            failed += !WIFEXITED(status) || WEXITSTATUS(status) != 0;
        }
    }
    return failed;
}

static int jobs_of(const fx_config *cfg, int n)
{
    int j = fx_cfg_i(cfg, "fidelity.jobs");
    if (j <= 0) j = (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (j < 1) j = 1;
    return j > n ? n : j;
}

static int study(fx_study *s, fx_err *err)
{
    fx_config *cfg = &s->cfg;
    memset(&st, 0, sizeof st);
    st.cfg = cfg;
    st.dir = s->cli.out;
    st.workload = strcmp(fx_cfg_s(cfg, "fidelity.workload"), "free") ? FID_TOW : FID_FREE;
    int rc = fid_models(cfg, st.m, &st.n, err);
    if (rc) return rc;
    st.jobs = jobs_of(cfg, st.n);
    /* one build up front, so bad combinations fail before anything is written */
    fid_scene sc;
    rc = fid_scene_build(&sc, cfg, st.workload, err);
    if (sc.tow.w) fid_scene_free(&sc);
    return rc;
}

static int run(fx_study *s, int *failed, fx_err *err)
{
    double t0 = fx_wall_now();
    if (!s->cli.quiet) fprintf(stderr, "flexode-fidelity: %d models, %d at a time ...\n", st.n, st.jobs);
    *failed = run_all(&st, &s->cfg);
    st.wall_total = fx_wall_now() - t0;
    if (*failed && !s->cli.quiet) fprintf(stderr, "flexode-fidelity: %d model run(s) failed (see report.md)\n", *failed);
    return fid_report(&st, err);
}

static void done(const fx_study *s, const char *final_dir)
{
    (void)s;
    fprintf(stderr, "flexode-fidelity: wrote %s/report.md in %.1f s\n", final_dir, st.wall_total);
}

int main(int argc, char **argv)
{
    static fx_study s;
    fid_keys_init(&keys, "2");
    static const fx_study_def def = {
        .prog = "flexode-fidelity",
        .purpose = "tether fidelity: spring vs lumped-mass vs string-mode tethers on one tow",
        .usage_extra = usage_extra,
        .out_default = "out/fidelity",
        .aliases = aliases,
        .keys = keys.defs,
        .configure = configure,
        .check = study,
        .prepare = prepare_out,
        .run = run,
        .done = done,
    };
    return fx_study_main(&def, &s, argc, argv);
}
