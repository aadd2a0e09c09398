/* scenarios/campaign/campaign_main.c — flexode-campaign: the sweeper de-orbits
 * a list of debris in succession until its fuel runs out (issue 13,
 * docs/campaign.md). Parse -> load and check the campaign file -> build every
 * capture once -> prepare --out -> run -> outputs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign_run.h"
#include "cli.h"
#include "sweeper.h"

static const char usage[] =
    "flexode-campaign — the sweeper de-orbits several debris in succession until its fuel runs out\n\n"
    "Usage: flexode-campaign CAMPAIGN.cfg [options]   (or --config CAMPAIGN.cfg)\n\n"
    "Options:\n"
    "  --set KEY=VALUE   override a campaign key (repeatable): fuel=80, campaign.reserve=20,\n"
    "                    sweeper.membrane.nodes=11 (any flexode-sweeper key), targets.2.mass=1500\n"
    "  --duration S      run.duration of every capture (s)\n"
    "  --out DIR         output directory (default out/campaign)\n"
    "  --frames          each capture writes frames/ (--fps N, --size WxH, --video as flexode-sweeper)\n"
    "  --quiet           no progress on stderr\n"
    "  --help-keys       the campaign's and a target's keys\n"
    "  --help, --version\n\n"
    "Outputs in --out: campaign.csv (one row per target), campaign.json (= summary.json),\n"
    "plots/fuel.png, plots/dv.png, plots/perigee.png, and captures/NN-name/ for each capture:\n"
    "flexode-sweeper's timeseries.csv, events.csv, summary.json, run.cfg (flexode-sweeper --config\n"
    "run.cfg reproduces it), plots/. Model and file format: docs/campaign.md.\n"
    "Example:\n"
    "  flexode-campaign scenarios/campaigns/leo_upper_stages.cfg --out out/campaign\n\n"
    "Exit status: 0 ok, 1 a capture went numerically wrong (outputs so far kept), 2 bad input.\n";

typedef struct args {
    fx_cli cli;
    const char *file;
    const char *sets[FX_CLI_MAX_SETS];
    int nsets;
    double duration;
} args;

static int parse(args *a, int argc, char **argv, fx_err *err)
{
    a->cli.prog = "flexode-campaign";
    a->cli.out = "out/campaign";
    a->cli.fps = 25;
    a->cli.width = 640;
    a->cli.height = 480;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) { fputs(usage, stdout); return 1; }
        if (!strcmp(o, "--version")) { printf("flexode-campaign %s\n", FX_VERSION); return 1; }
        if (!strcmp(o, "--help-keys")) {
            fx_config c;
            if (fx_config_init(&c, fx_camp_keys, err)) return FX_EINPUT;
            printf("Campaign keys (--set KEY=VALUE; the sweeper's own: --set sweeper.KEY=VALUE, see flexode-sweeper --help-keys):\n");
            fx_config_print_keys(&c, stdout);
            fx_config_free(&c);
            if (fx_config_init(&c, fx_camp_target_keys, err)) return FX_EINPUT;
            printf("Keys of each target (targets = ( { ... }, ... ); --set targets.N.KEY=VALUE):\n");
            fx_config_print_keys(&c, stdout);
            fx_config_free(&c);
            return 1;
        }
        if (!strcmp(o, "--quiet")) { a->cli.quiet = 1; continue; }
        if (!strcmp(o, "--frames")) { a->cli.frames = 1; continue; }
        if (!strcmp(o, "--video")) { a->cli.frames = a->cli.video = 1; continue; }
        if (o[0] != '-') {
            if (a->file) return fx_errf(err, FX_EINPUT, "%s: a second campaign file (%s is the first)", o, a->file);
            a->file = o;
            continue;
        }
        static const char *const with_value[] = {"--config", "--set", "--out", "--duration", "--fps", "--size", NULL};
        int known = 0;
        for (const char *const *w = with_value; *w && !known; w++) known = !strcmp(o, *w);
        if (!known) return fx_errf(err, FX_EINPUT, "%s: unknown option (see --help)", o);
        if (i + 1 >= argc) return fx_errf(err, FX_EINPUT, "%s: missing value", o);
        if (argv[i + 1][0] == '-' && argv[i + 1][1] == '-')
            return fx_errf(err, FX_EINPUT, "%s %s: missing value (the next argument is an option)", o, argv[i + 1]);
        const char *v = argv[++i];
        char *end;
        if (!strcmp(o, "--config")) {
            if (a->file) return fx_errf(err, FX_EINPUT, "--config %s: a second campaign file (%s is the first)", v, a->file);
            a->file = v;
        } else if (!strcmp(o, "--set")) {
            if (a->nsets >= FX_CLI_MAX_SETS) return fx_errf(err, FX_EINPUT, "--set: more than %d", FX_CLI_MAX_SETS);
            a->sets[a->nsets++] = v;
        } else if (!strcmp(o, "--out")) {
            a->cli.out = v;
        } else if (!strcmp(o, "--duration")) {
            a->duration = strtod(v, &end);
            if (*end || !(a->duration > 0) || !isfinite(a->duration))
                return fx_errf(err, FX_EINPUT, "--duration %s: must be a number > 0 (s)", v);
        } else if (!strcmp(o, "--fps")) {
            a->cli.fps = strtod(v, &end);
            if (*end || !(a->cli.fps > 0) || a->cli.fps > 1000) return fx_errf(err, FX_EINPUT, "--fps %s: must be a number in (0, 1000]", v);
        } else {
            int w, h;
            char tail;
            if (sscanf(v, "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
                return fx_errf(err, FX_EINPUT, "--size %s: expected WxH with 16..8192 pixels each", v);
            a->cli.width = w;
            a->cli.height = h;
        }
    }
    if (!a->file) return fx_errf(err, FX_EINPUT, "CAMPAIGN.cfg: missing (the campaign file; see --help)");
    return FX_OK;
}

static void report(const fx_campaign *c, const char *out)
{
    int attempted = 0;
    for (int j = 0; j < c->nlegs; j++) attempted += c->legs[j].attempted;
    fprintf(stderr, "flexode-campaign: %d of %d removed (%d attempted), stop: %s; fuel %.2f -> %.2f kg; "
            "flexode-mission's budget: %d; %.1f s wall; wrote %s/\n", c->removed, c->in->norder,
            attempted, c->stop_reason, c->fuel0, c->fuel_left, c->analytic_removable,
            c->wall_s, out);
}

int main(int argc, char **argv)
{
    static args a;
    static fx_camp_input in;
    static fx_campaign c;
    fx_err err = {{0}};
    dInitODE2(0);
    int rc = parse(&a, argc, argv, &err);
    if (rc == 1) { dCloseODE(); return 0; }
    if (!rc) {
        rc = fx_camp_load(&in, a.file, a.sets, a.nsets, &err);
        in.duration = a.duration;
        in.frames = a.cli.frames;
    }
    if (!rc) rc = fx_camp_prepare(&c, &in, &a.cli, &err);
    if (!rc) rc = fx_outdir_prepare(a.cli.out, &a.cli.out, &err);
    if (rc) {
        fprintf(stderr, "flexode-campaign: %s\n", err.msg);
        fx_camp_free(&in);
        dCloseODE();
        return 2;
    }
    int run_rc = fx_camp_run(&c, a.cli.out, &err);
    if (run_rc) fprintf(stderr, "flexode-campaign: %s\n", err.msg);
    fx_err e2 = {{0}};
    rc = fx_camp_write(&c, a.cli.out, run_rc, &e2);
    if (rc) fprintf(stderr, "flexode-campaign: %s\n", e2.msg);
    if (fx_outdir_finish(&e2)) {
        fprintf(stderr, "flexode-campaign: %s\n", e2.msg);
        if (!rc) rc = FX_EIO;
    }
    if (!a.cli.quiet && !run_rc && !rc) report(&c, fx_outdir_final());
    fx_camp_free(&in);
    dCloseODE();
    if (run_rc == FX_EINTR) return fx_exit_status(run_rc);
    return run_rc || rc ? 1 : 0;
}
