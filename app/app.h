/* app/app.h — the one skeleton every executable runs (docs/scenes.md):
 *   parse -> configure -> build -> validate -> prepare --out -> run -> outputs.
 * flexode-run configures from a scene file plus --set paths; a scenario
 * front-end (flexode-tow) configures from its flat keys and turns them into
 * a scene (scene_from_config); from there on the code is the same. Bad input
 * is reported before --out is touched (exit 2); a numerical failure keeps
 * what was written (exit 1). */
#ifndef FX_APP_H
#define FX_APP_H

#include "cli.h"
#include "render.h"
#include "run.h"
#include "scene.h"
#include "scene_build.h"
#include "scene_out.h"

typedef struct fx_app fx_app;

/* A scene controller (controllers.NAME.type): builds the world of a scene that
 * has it and records the run in its own form (the sweeper: its timeseries,
 * events and summary, byte for byte flexode-sweeper's). */
typedef struct fx_app_controller {
    const char *type;
    /* after validation: builds a->b.w (a->b.w set even on failure, so it is freed) */
    int (*build)(fx_app *a, const fx_scene_controller *c, fx_err *err);
    int (*open)(fx_app *a, const char *dir, fx_err *err); /* after run.cfg */
    int (*sample)(fx_app *a, fx_run *r);
    int (*frame)(fx_app *a, fx_run *r);
    int (*stop)(fx_app *a, fx_run *r);
    int (*close)(fx_app *a, fx_run *r, int run_rc, fx_err *err);
    void (*report)(const fx_app *a); /* the line on stderr after a good run */
    void (*free)(fx_app *a);
} fx_app_controller;

typedef struct fx_app_def {
    const char *prog, *purpose, *usage_extra, *out_default;
    const fx_cli_alias *aliases;
    /* A front-end: its flat key table and case rows; NULL for a scene file. */
    const fx_param_def *keys;
    fx_case_rows_fn rows;
    int (*scene_from_config)(fx_scene *sc, const fx_config *cfg, fx_err *err);
    /* (optional) after the build: a front-end finds its bodies and elements */
    int (*built)(fx_app *a, fx_err *err);
    /* (optional) the on-frame text (three lines of 96) */
    void (*overlay)(const fx_app *a, char lines[3][96]);
    /* (optional) the front-end's own plots instead of the defaults */
    fx_scene_plots_fn plots;
    fx_scene_result_hook result_hook;
    const char *run_cfg_header;
    /* the controllers this program has, NULL-terminated (NULL: none) */
    const fx_app_controller *const *controllers;
} fx_app_def;

struct fx_app {
    const fx_app_def *def;
    fx_cli cli;
    fx_config cfg;          /* a front-end's flat keys (cfg.vals NULL for a scene file) */
    fx_config render;       /* view on the render.* values */
    fx_scene sc;
    fx_built b;
    fx_scene_out out;
    fx_frames *frames;
    void *user;             /* the front-end's own state (its `built` fills it) */
    const fx_app_controller *ctl; /* the scene's controller, or NULL */
    void *ctl_data;         /* the controller's state */
};

/* Runs the whole skeleton; returns the exit status (0, 1, 2). */
int fx_app_main(const fx_app_def *def, fx_app *a, int argc, char **argv);

#endif
