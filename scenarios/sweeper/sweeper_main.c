/* scenarios/sweeper/sweeper_main.c — flexode-sweeper: the momentum-exchange
 * debris sweeper of seed 001 (docs/model.md §5). Its flat keys become a scene
 * (fx_sw_scene_from_config) with the controller `sweeper`, which runs through
 * the skeleton every executable shares (app/app.c): the same code as
 * flexode-run scenarios/scenes/sweeper.cfg. */
#include "app.h"
#include "sweeper_out.h"
#include "sweeper_scene.h"

static const fx_cli_alias aliases[] = {
    {"--model", "model", "3d (four modules, membrane) or 2d (two modules, string)"},
    {"--nodes", "membrane.nodes", "membrane nodes per side"},
    {"--damping", "contact.damping", "exact, flores, hunt-crossley or lankarani-nikravesh"},
    {0},
};

static const char usage_extra[] =
    "Outputs in --out: timeseries.csv, events.csv, summary.json, run.cfg, plots/*.png\n"
    "(and frames/ with --frames). The run ends when the debris is clear (or a phase fails).\n"
    "The same runs as scene files: flexode-run scenarios/scenes/sweeper.cfg (sweeper_2d.cfg)\n"
    "Examples:\n"
    "  flexode-sweeper                                  # 3-d default: capture, burn, release\n"
    "  flexode-sweeper --model 2d --out out/sweeper-2d\n"
    "  flexode-sweeper --set debris.mass=2000 --set module.fuel=80\n";

static const fx_app_controller *const controllers[] = {&fx_sw_controller, NULL};

static const fx_app_def def = {
    .prog = "flexode-sweeper",
    .purpose = "flexible debris sweeper: membrane capture, de-orbit burn and release (seed 001)",
    .usage_extra = usage_extra,
    .out_default = "out/sweeper",
    .aliases = aliases,
    .keys = fx_sw_keys,
    .scene_from_config = fx_sw_scene_from_config,
    .run_cfg_header = FX_SW_RUN_CFG_HEADER,
    .controllers = controllers,
};

int main(int argc, char **argv)
{
    static fx_app a;
    return fx_app_main(&def, &a, argc, argv);
}
