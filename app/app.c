/* app/app.c — the shared skeleton of flexode-run and the scenario front-ends. */
#include "app.h"

#include <stdio.h>
#include <string.h>

static int sample_cb(fx_run *r, void *data)
{
    fx_app *a = data;
    if (a->ctl) return a->ctl->sample(a, r);
    return fx_scene_out_sample(&a->out, r);
}

static int stop_cb(fx_run *r, void *data)
{
    fx_app *a = data;
    return a->ctl->stop(a, r);
}

/* The scene's controller among the program's, or NULL when it has none. */
static int find_controller(fx_app *a, fx_err *err)
{
    if (a->sc.ncontrollers == 0) return FX_OK;
    const fx_scene_controller *c = &a->sc.controllers[0];
    for (const fx_app_controller *const *k = a->def->controllers; k && *k; k++)
        if (!strcmp((*k)->type, c->type)) {
            a->ctl = *k;
            return FX_OK;
        }
    return fx_errf(err, FX_EINPUT, "controllers.%s.type = %s: %s has no such controller", c->name, c->type, a->def->prog);
}

static void default_overlay(const fx_app *a, char lines[3][96])
{
    const fx_scene *sc = &a->sc;
    snprintf(lines[0], 96, "t = %7.2f s   %s", a->b.w->t, *sc->title ? sc->title : a->def->prog);
    lines[1][0] = lines[2][0] = 0;
    for (int i = 0; i < sc->ntethers && i < 3; i++) {
        size_t n = strlen(lines[1]);
        snprintf(lines[1] + n, 96 - n, "%s T = %7.2f N   ", sc->tethers[i].name, ((fx_tether *)a->b.tethers[i])->tension_b);
    }
    for (int i = 0; i < sc->npanels && i < 3; i++) {
        size_t n = strlen(lines[2]);
        double tb = fx_modal_break_time(a->b.panel_elem[i], a->b.panel_idx[i]);
        if (isnan(tb))
            snprintf(lines[2] + n, 96 - n, "%s tip %+6.1f mm   ", sc->panels[i].name,
                     1e3 * fx_modal_tip(a->b.panel_elem[i], a->b.panel_idx[i]));
        else snprintf(lines[2] + n, 96 - n, "%s BROKE at %.2f s   ", sc->panels[i].name, tb);
    }
}

static int frame_cb(fx_run *r, void *data)
{
    fx_app *a = data;
    if (a->ctl) return a->ctl->frame(a, r);
    char l[3][96];
    (a->def->overlay ? a->def->overlay : default_overlay)(a, l);
    const char *lines[3] = {l[0], l[1], l[2]};
    fx_err err;
    int rc = fx_frames_write(a->frames, r->w, lines, 3, &err);
    if (rc) r->err = err;
    return rc;
}

/* flexode-run: the first argument that is neither an option nor an option's
 * value is the scene file; it is taken out of argv. */
static const char *take_scene_arg(int *argc, char **argv)
{
    static const char *const with_value[] = {"--config", "--set", "--out", "--duration", "--dt", "--size", "--fps", NULL};
    for (int i = 1; i < *argc; i++) {
        int valued = 0;
        for (const char *const *w = with_value; *w; w++) valued |= !strcmp(argv[i], *w);
        if (valued) { i++; continue; }
        if (argv[i][0] == '-') continue;
        const char *p = argv[i];
        for (int k = i; k + 1 < *argc; k++) argv[k] = argv[k + 1];
        (*argc)--;
        return p;
    }
    return NULL;
}

static int configure_scene(fx_app *a, const char *scene_path, fx_err *err)
{
    int rc;
    fx_scene_init(&a->sc);
    const char *path = scene_path ? scene_path : a->cli.config_path;
    if (!path) return fx_errf(err, FX_EINPUT, "no scene file: usage %s SCENE.cfg [options]", a->def->prog);
    if (scene_path && a->cli.config_path)
        return fx_errf(err, FX_EINPUT, "--config %s: a scene file %s is already given", a->cli.config_path, scene_path);
    if ((rc = fx_scene_load(&a->sc, path, err))) return rc;
    for (int i = 0; i < a->cli.nsets; i++)
        if ((rc = fx_scene_assign(&a->sc, a->cli.sets[i], err))) return rc;
    return FX_OK;
}

static int configure_flat(fx_app *a, fx_err *err)
{
    int rc;
    if ((rc = fx_config_init(&a->cfg, a->def->keys, err))) return rc;
    if ((rc = fx_cli_config(&a->cli, &a->cfg, a->def->rows, err))) return rc;
    fx_scene_init(&a->sc);
    return a->def->scene_from_config(&a->sc, &a->cfg, err);
}

static int write_run_cfg(const fx_app *a, fx_err *err)
{
    char path[1200];
    fx_path(path, sizeof path, a->cli.out, "run.cfg");
    if (a->def->keys) return fx_config_write(&a->cfg, path, a->def->run_cfg_header, err);
    return fx_scene_write(&a->sc, path, a->def->run_cfg_header, err);
}

static int setup(fx_app *a, int argc, char **argv, fx_err *err)
{
    const fx_app_def *d = a->def;
    a->cli.prog = d->prog;
    a->cli.purpose = d->purpose;
    a->cli.usage_extra = d->usage_extra;
    a->cli.aliases = d->aliases;
    a->cli.out = d->out_default;
    const char *scene_path = NULL;
    if (!d->keys) {
        for (int i = 1; i < argc; i++)
            if (!strcmp(argv[i], "--help-keys")) {
                int md = i + 1 < argc && !strcmp(argv[i + 1], "--markdown");
                if (!md) printf("Keys of a scene file (--set SECTION.NAME.KEY=VALUE; vectors x,y,z; lists a;b):\n");
                fx_scene_print_keys(stdout, md);
                return 1;
            }
        scene_path = take_scene_arg(&argc, argv);
    }
    int rc = fx_cli_parse(&a->cli, argc, argv, d->keys ? d->keys : fx_scene_render_defs, err);
    if (rc) return rc;
    rc = d->keys ? configure_flat(a, err) : configure_scene(a, scene_path, err);
    if (rc) return rc;
    /* validate everything before the world exists or --out is touched */
    if ((rc = fx_scene_validate(&a->sc, err))) return rc;
    if ((rc = fx_scene_out_check(&a->sc, err))) return rc;
    if ((rc = find_controller(a, err))) return rc;
    if (a->ctl) rc = a->ctl->build(a, &a->sc.controllers[0], err);
    else rc = fx_scene_build(&a->sc, &a->b, err);
    if (rc) return rc;
    if (d->built && (rc = d->built(a, err))) return rc;
    a->render = fx_scene_render_config(&a->sc);
    if (a->cli.frames && (rc = fx_frames_check(&a->render, &a->cli, a->b.w, err))) return rc;
    /* everything is valid: only now touch the output directory (a run writes
     * into a sibling that fx_outdir_finish moves into place, engine/cli.h) */
    if ((rc = fx_outdir_prepare(a->cli.out, &a->cli.out, err))) return rc;
    if (a->cli.frames && !(a->frames = fx_frames_open(a->cli.out, &a->cli, &a->render, err))) return FX_EINPUT;
    if ((rc = write_run_cfg(a, err))) return rc;
    if (a->ctl) return a->ctl->open(a, a->cli.out, err);
    a->out.params = d->keys ? &a->cfg : NULL;
    a->out.plots = d->plots;
    a->out.result_hook = d->result_hook;
    a->out.plots_data = a;
    return fx_scene_out_open(&a->out, &a->sc, &a->b, a->cli.out, err);
}

static void cleanup(fx_app *a)
{
    if (a->ctl && a->ctl->free) a->ctl->free(a);
    fx_built_free(&a->b);
    fx_config_free(&a->cfg);
    dCloseODE();
}

int fx_app_main(const fx_app_def *def, fx_app *a, int argc, char **argv)
{
    fx_err err = {{0}};
    a->def = def;
    dInitODE2(0);
    int rc = setup(a, argc, argv, &err);
    if (rc == 1) { cleanup(a); return 0; } /* --help, --version, --help-keys */
    if (rc) {
        fprintf(stderr, "%s: %s\n", def->prog, err.msg);
        fx_outdir_abort();
        cleanup(a);
        return fx_exit_status(rc);
    }
    fx_run run = {
        .w = a->b.w,
        .label = def->prog,
        .vtk_dir = a->cli.vtk ? a->cli.out : NULL,
        .duration = a->sc.run.duration,
        .sample_dt = a->sc.run.sample_dt,
        .frame_dt = a->frames ? 1.0 / a->cli.fps : 0,
        .quiet = a->cli.quiet,
        .blowup = a->sc.run.blowup,
        .want_p = !a->ctl && a->out.need_p, /* the momentum columns from the audit's pass */
        .sample = sample_cb,
        .frame = a->frames ? frame_cb : NULL,
        .stop = a->ctl ? stop_cb : NULL,
        .data = a,
    };
    int run_rc = fx_run_loop(&run);
    /* the frame writer drains first: its error is the run's if the run was ok */
    if (a->frames && (rc = fx_frames_close(a->frames, a->cli.video, a->cli.quiet, &err)) && !run_rc) {
        run_rc = rc;
        run.err = err;
    }
    if (run_rc) fprintf(stderr, "%s: %s\n", def->prog, run.err.msg);
    err.msg[0] = 0;
    rc = a->ctl ? a->ctl->close(a, &run, run_rc, &err) : fx_scene_out_close(&a->out, &run, run_rc, &err);
    if (rc && err.msg[0] && (!run_rc || strcmp(err.msg, run.err.msg))) fprintf(stderr, "%s: %s\n", def->prog, err.msg);
    if (fx_outdir_finish(&err)) {
        fprintf(stderr, "%s: %s\n", def->prog, err.msg);
        if (!rc) rc = FX_EIO;
    }
    if (!a->cli.quiet && !rc && a->ctl && a->ctl->report) a->ctl->report(a);
    else if (!a->cli.quiet && !rc)
        fprintf(stderr, "%s: wrote %s/ (plots in %s/plots/)\n", def->prog, fx_outdir_final(), fx_outdir_final());
    cleanup(a);
    return rc == FX_EINTR ? fx_exit_status(rc) : rc ? 1 : 0;
}
