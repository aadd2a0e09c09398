/* scenarios/tow_main.c — flexode-tow: the tethered tow of seed 000, paper
 * cases 1-3 (physics.md §1). Parse -> configure -> build -> run -> outputs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "record.h"
#include "render.h"
#include "run.h"
#include "series.h"
#include "tow.h"
#include "tow_out.h"

static const fx_cli_alias aliases[] = {
    {"--case", "case", "paper case 1, 2 or 3 (physics.md §1)"},
    {"--tether", "tether.model", "spring, lumped or modal"},
    {0},
};

static const char usage_extra[] =
    "Outputs in --out: timeseries.csv, events.csv, summary.json, run.cfg, plots/*.png\n"
    "(and frames/ with --frames). Rerun a run with --config OUT/run.cfg.\n"
    "Examples:\n"
    "  flexode-tow --case 2                      # resonance: the panels break\n"
    "  flexode-tow --case 2 --set panel.break_q=inf --out out/case2-nobreak\n";

typedef struct app {
    fx_cli cli;
    fx_config cfg;
    fx_tow tow;
    fx_tow_out out;
    fx_frames *frames;
} app;

static int frame_cb(fx_run *r, void *data)
{
    app *a = data;
    char l0[80], l1[80], l2[96];
    snprintf(l0, sizeof l0, "t = %6.2f s   case %d   %s tether", r->w->t, fx_cfg_i(&a->cfg, "case"),
             fx_cfg_s(&a->cfg, "tether.model"));
    snprintf(l1, sizeof l1, "T = %7.2f N   phi = %5.1f deg", ((fx_tether *)a->tow.tether)->tension_b,
             fx_tow_phi(&a->tow) * 180 / M_PI);
    l2[0] = 0;
    for (int i = 0; i < a->tow.npanels; i++) {
        size_t n = strlen(l2);
        double tb = fx_modal_break_time(a->tow.panels, i);
        if (isnan(tb)) snprintf(l2 + n, sizeof l2 - n, "panel %d tip %+6.1f mm   ", i + 1, 1e3 * fx_modal_tip(a->tow.panels, i));
        else snprintf(l2 + n, sizeof l2 - n, "panel %d BROKE at %.2f s   ", i + 1, tb);
    }
    const char *lines[3] = {l0, l1, l2};
    fx_err err;
    int rc = fx_frames_write(a->frames, r->w, lines, 3, &err);
    if (rc) r->err = err;
    return rc;
}

static int sample_cb(fx_run *r, void *data)
{
    return fx_tow_out_sample(&((app *)data)->out, r);
}

static int setup(app *a, int argc, char **argv, fx_err *err)
{
    a->cli.prog = "flexode-tow";
    a->cli.purpose = "tethered tow of a debris with flexible solar panels (Aslanov & Yudintsev 2014)";
    a->cli.usage_extra = usage_extra;
    a->cli.aliases = aliases;
    a->cli.out = "out/tow";
    int rc = fx_cli_parse(&a->cli, argc, argv, fx_tow_keys, err);
    if (rc) return rc;
    if ((rc = fx_config_init(&a->cfg, fx_tow_keys, err))) return rc;
    if ((rc = fx_cli_config(&a->cli, &a->cfg, fx_tow_case_rows, err))) return rc;
    if ((rc = fx_tow_build(&a->tow, &a->cfg, err))) return rc;
    if (a->cli.frames && (rc = fx_frames_check(&a->cfg, &a->cli, a->tow.w, err))) return rc;
    /* everything is valid: only now touch the output directory */
    if ((rc = fx_outdir_prepare(a->cli.out, &a->cli.out, err))) return rc;
    if (a->cli.frames && !(a->frames = fx_frames_open(a->cli.out, &a->cli, &a->cfg, err))) return FX_EINPUT;
    return fx_tow_out_open(&a->out, &a->tow, &a->cfg, a->cli.out, err);
}

int main(int argc, char **argv)
{
    static app a;
    fx_err err = {{0}};
    dInitODE2(0);
    int rc = setup(&a, argc, argv, &err);
    if (rc == 1) { dCloseODE(); return 0; } /* --help, --version */
    if (rc) {
        fprintf(stderr, "flexode-tow: %s\n", err.msg);
        fx_outdir_abort();
        dCloseODE();
        return fx_exit_status(rc);
    }
    fx_run run = {
        .w = a.tow.w,
        .label = "flexode-tow",
        .vtk_dir = a.cli.vtk ? a.cli.out : NULL,
        .duration = fx_cfg_d(&a.cfg, "run.duration"),
        .sample_dt = fx_cfg_d(&a.cfg, "run.sample_dt"),
        .frame_dt = a.frames ? 1.0 / a.cli.fps : 0,
        .quiet = a.cli.quiet,
        .blowup = 10.0,
        .sample = sample_cb,
        .frame = a.frames ? frame_cb : NULL,
        .data = &a,
    };
    int run_rc = fx_run_loop(&run);
    /* the frame writer drains first: its error is the run's if the run was ok */
    if (a.frames && (rc = fx_frames_close(a.frames, a.cli.video, a.cli.quiet, &err)) && !run_rc) {
        run_rc = rc;
        run.err = err;
    }
    if (run_rc) fprintf(stderr, "flexode-tow: %s\n", run.err.msg);
    err.msg[0] = 0;
    rc = fx_tow_out_close(&a.out, &run, run_rc, &err);
    if (rc && err.msg[0] && (!run_rc || strcmp(err.msg, run.err.msg))) fprintf(stderr, "flexode-tow: %s\n", err.msg);
    if (fx_outdir_finish(&err)) {
        fprintf(stderr, "flexode-tow: %s\n", err.msg);
        if (!rc) rc = FX_EIO;
    }
    if (!a.cli.quiet && !rc) fprintf(stderr, "flexode-tow: wrote %s/ (plots in %s/plots/)\n", fx_outdir_final(), fx_outdir_final());
    fx_tow_free(&a.tow);
    fx_config_free(&a.cfg);
    dCloseODE();
    return rc == FX_EINTR ? fx_exit_status(rc) : rc ? 1 : 0;
}
