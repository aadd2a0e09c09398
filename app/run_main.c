/* app/run_main.c — flexode-run SCENE.cfg: any scene from a file (docs/scenes.md). */
#include "app.h"
#include "sweeper_scene.h"

static const char usage_extra[] =
    "The scene file is the first argument (or --config FILE). --set reaches any key of\n"
    "any element by its path: --set tethers.main.ct=2000, --set bodies.tug.mass=600.\n"
    "--help-keys lists every element kind and key (--help-keys --markdown: docs/scenes.md).\n"
    "Outputs in --out: timeseries.csv, events.csv, summary.json, run.cfg (the scene as run:\n"
    "flexode-run OUT/run.cfg reproduces it byte for byte), plots/*.png, frames/.\n"
    "Examples:\n"
    "  flexode-run scenarios/scenes/tow_case2.cfg\n"
    "  flexode-run scenarios/scenes/sweeper.cfg       # the sweeper (controller sweeper)\n"
    "  flexode-run scenarios/scenes/envisat.cfg --set thrusters.push.force=40,0,0 --out out/envisat40\n";

static const fx_app_controller *const controllers[] = {&fx_sw_controller, NULL};

static const fx_app_def def = {
    .prog = "flexode-run",
    .purpose = "run a scene composed in a file: bodies, appendages, tethers, thrusters",
    .usage_extra = usage_extra,
    .out_default = "out/scene",
    .run_cfg_header = "# flexode-run: the scene as run (every key).\n"
                      "# Rerun with: flexode-run run.cfg\n",
    .controllers = controllers,
};

int main(int argc, char **argv)
{
    static fx_app a;
    return fx_app_main(&def, &a, argc, argv);
}
