/* scenarios/tow_main.c — flexode-tow: the tethered tow of seed 000, paper
 * cases 1-3 (docs/model.md §1). Its flat keys become a scene (fx_tow_scene),
 * which runs through the skeleton every executable shares (app/app.c). */
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "tow.h"
#include "tow_out.h"

static const fx_cli_alias aliases[] = {
    {"--case", "case", "paper case 1, 2 or 3 (docs/model.md §1)"},
    {"--tether", "tether.model", "spring, lumped or modal"},
    {0},
};

static const char usage_extra[] =
    "Outputs in --out: timeseries.csv, events.csv, summary.json, run.cfg, plots/*.png\n"
    "(and frames/ with --frames). Rerun a run with --config OUT/run.cfg.\n"
    "The same runs as scene files: flexode-run scenarios/scenes/tow_case2.cfg\n"
    "Examples:\n"
    "  flexode-tow --case 2                      # resonance: the panels break\n"
    "  flexode-tow --case 2 --set panel.break_q=inf --out out/case2-nobreak\n";

static fx_tow tow;

static int built(fx_app *a, fx_err *err)
{
    (void)err;
    a->user = &tow;
    return fx_tow_from_built(&tow, &a->sc, &a->b, &a->cfg);
}

static void overlay(const fx_app *a, char l[3][96])
{
    snprintf(l[0], 96, "t = %6.2f s   case %d   %s tether", a->b.w->t, fx_cfg_i(&a->cfg, "case"),
             fx_cfg_s(&a->cfg, "tether.model"));
    snprintf(l[1], 96, "T = %7.2f N   phi = %5.1f deg", ((fx_tether *)tow.tether)->tension_b,
             fx_tow_phi(&tow) * 180 / M_PI);
    l[2][0] = 0;
    for (int i = 0; i < tow.npanels; i++) {
        size_t n = strlen(l[2]);
        double tb = fx_modal_break_time(tow.panels, i);
        if (isnan(tb)) snprintf(l[2] + n, 96 - n, "panel %d tip %+6.1f mm   ", i + 1, 1e3 * fx_modal_tip(tow.panels, i));
        else snprintf(l[2] + n, 96 - n, "panel %d BROKE at %.2f s   ", i + 1, tb);
    }
}

static const fx_app_def def = {
    .prog = "flexode-tow",
    .purpose = "tethered tow of a debris with flexible solar panels (Aslanov & Yudintsev 2014)",
    .usage_extra = usage_extra,
    .out_default = "out/tow",
    .aliases = aliases,
    .keys = fx_tow_keys,
    .rows = fx_tow_case_rows,
    .scene_from_config = fx_tow_scene,
    .built = built,
    .overlay = overlay,
    .plots = fx_tow_plots,
    .result_hook = fx_tow_summary_hook,
    .run_cfg_header = "# flexode-tow: the complete effective configuration.\n"
                      "# Rerun with: flexode-tow --config run.cfg\n",
};

int main(int argc, char **argv)
{
    static fx_app a;
    return fx_app_main(&def, &a, argc, argv);
}
