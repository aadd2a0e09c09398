/* scenarios/sweeper/sweeper_main.c — flexode-sweeper: the momentum-exchange
 * debris sweeper of seed 001 (docs/model.md §5). Parse -> configure -> build ->
 * prepare --out -> run until departure is done -> outputs. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "render.h"
#include "run.h"
#include "sweeper.h"
#include "sweeper_out.h"

static const fx_cli_alias aliases[] = {
    {"--model", "model", "3d (four modules, membrane) or 2d (two modules, string)"},
    {"--nodes", "membrane.nodes", "membrane nodes per side"},
    {"--damping", "contact.damping", "exact, flores, hunt-crossley or lankarani-nikravesh"},
    {0},
};

static const char usage_extra[] =
    "Outputs in --out: timeseries.csv, events.csv, summary.json, run.cfg, plots/*.png\n"
    "(and frames/ with --frames). The run ends when the debris is clear (or a phase fails).\n"
    "Examples:\n"
    "  flexode-sweeper                                  # 3-d default: capture, burn, release\n"
    "  flexode-sweeper --model 2d --out out/sweeper-2d\n"
    "  flexode-sweeper --set debris.mass=2000 --set module.fuel=80\n";

typedef struct app {
    fx_cli cli;
    fx_config cfg;
    fx_sweeper sw;
    fx_sw_out out;
    fx_frames *frames;
} app;

static int sample_cb(fx_run *r, void *data)
{
    return fx_sw_out_sample(&((app *)data)->out, r);
}

static int stop_cb(fx_run *r, void *data)
{
    (void)r;
    return fx_sw_finished(&((app *)data)->sw);
}

static int frame_cb(fx_run *r, void *data)
{
    app *a = data;
    return fx_sw_out_frame(a->frames, &a->sw, r);
}

static int setup(app *a, int argc, char **argv, fx_err *err)
{
    a->cli.prog = "flexode-sweeper";
    a->cli.purpose = "flexible debris sweeper: membrane capture, de-orbit burn and release (seed 001)";
    a->cli.usage_extra = usage_extra;
    a->cli.aliases = aliases;
    a->cli.out = "out/sweeper";
    int rc = fx_cli_parse(&a->cli, argc, argv, fx_sw_keys, err);
    if (rc) return rc;
    if ((rc = fx_config_init(&a->cfg, fx_sw_keys, err))) return rc;
    if ((rc = fx_cli_config(&a->cli, &a->cfg, NULL, err))) return rc;
    if ((rc = fx_sw_build(&a->sw, &a->cfg, err))) return rc;
    if (a->cli.frames && (rc = fx_frames_check(&a->cfg, &a->cli, a->sw.w, err))) return rc;
    if ((rc = fx_outdir_prepare(a->cli.out, &a->cli.out, err))) return rc;
    if (a->cli.frames && !(a->frames = fx_frames_open(a->cli.out, &a->cli, &a->cfg, err))) return FX_EINPUT;
    return fx_sw_out_open(&a->out, &a->sw, a->cli.out, err);
}

static void report(const app *a)
{
    const fx_sweeper *s = &a->sw;
    fprintf(stderr, "flexode-sweeper: %s; dv %.3f m/s of %.3f, perigee %.1f -> %.1f km; wrote %s/\n", s->c.verdict,
            s->c.dv_sensed, s->cp.dv_target, s->perigee0 / 1e3, fx_sw_perigee(s) / 1e3, fx_outdir_final());
}

int main(int argc, char **argv)
{
    static app a;
    fx_err err = {{0}};
    dInitODE2(0);
    int rc = setup(&a, argc, argv, &err);
    if (rc == 1) { dCloseODE(); return 0; }
    if (rc) {
        fprintf(stderr, "flexode-sweeper: %s\n", err.msg);
        fx_outdir_abort();
        if (a.sw.w) fx_sw_free(&a.sw);
        fx_config_free(&a.cfg);
        dCloseODE();
        return fx_exit_status(rc);
    }
    fx_run run = {
        .w = a.sw.w,
        .label = "flexode-sweeper",
        .vtk_dir = a.cli.vtk ? a.cli.out : NULL,
        .duration = fx_cfg_d(&a.cfg, "run.duration"),
        .sample_dt = fx_cfg_d(&a.cfg, "run.sample_dt"),
        .frame_dt = a.frames ? 1.0 / a.cli.fps : 0,
        .quiet = a.cli.quiet,
        .blowup = 10.0,
        .sample = sample_cb,
        .frame = a.frames ? frame_cb : NULL,
        .stop = stop_cb,
        .data = &a,
    };
    int run_rc = fx_run_loop(&run);
    /* the frame writer drains first: its error is the run's if the run was ok */
    if (a.frames && (rc = fx_frames_close(a.frames, a.cli.video, a.cli.quiet, &err)) && !run_rc) {
        run_rc = rc;
        run.err = err;
    }
    if (run_rc) fprintf(stderr, "flexode-sweeper: %s\n", run.err.msg);
    err.msg[0] = 0;
    rc = fx_sw_out_close(&a.out, &run, run_rc, &err);
    if (rc && err.msg[0] && (!run_rc || strcmp(err.msg, run.err.msg))) fprintf(stderr, "flexode-sweeper: %s\n", err.msg);
    if (fx_outdir_finish(&err)) {
        fprintf(stderr, "flexode-sweeper: %s\n", err.msg);
        if (!rc) rc = FX_EIO;
    }
    if (!a.cli.quiet && !rc) report(&a);
    fx_sw_free(&a.sw);
    fx_config_free(&a.cfg);
    dCloseODE();
    return rc == FX_EINTR ? fx_exit_status(rc) : rc ? 1 : 0;
}
