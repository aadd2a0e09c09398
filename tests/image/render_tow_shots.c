/* tests/image/render_tow_shots.c — renders chosen instants of a tow run to
 * PNG through the renderer's lower-level API: the golden frames, their
 * re-renderings in CI, and the negative controls.
 *
 *   render_tow_shots --out DIR --shot NAME@T [--shot ...] [--tip-extra M]
 *                    [--track-fps F] [any flexode-tow option: --case, --set, --size]
 *
 * Each shot NAME@T writes DIR/NAME.png at the step nearest T (s). The trails
 * and the close-up's scale are tracked at --track-fps (25, as --frames).
 * --tip-extra M draws every panel M metres (after exaggeration) further bent:
 * the "deflected a few centimetres more" negative control. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "render.h"
#include "tow.h"

enum { MAX_SHOTS = 16 };

typedef struct shot { char name[64]; double t; long step; } shot;

typedef struct opts {
    const char *out;
    shot shots[MAX_SHOTS];
    int nshots;
    double tip_extra, track_fps;
    char *rest[FX_CLI_MAX_SETS + 8];
    int nrest;
} opts;

static const fx_cli_alias aliases[] = {{"--case", "case", "paper case 1, 2 or 3"}, {0}};

static int parse_shot(opts *o, const char *s)
{
    const char *at = strrchr(s, '@');
    char *end;
    if (!at || at == s || at - s >= 64 || o->nshots == MAX_SHOTS) return -1;
    shot *p = &o->shots[o->nshots];
    p->t = strtod(at + 1, &end);
    if (*end || !(p->t >= 0)) return -1;
    snprintf(p->name, sizeof p->name, "%.*s", (int)(at - s), s);
    o->nshots++;
    return 0;
}

/* Takes our options out of argv; the rest goes to fx_cli_parse. */
static int parse(opts *o, int argc, char **argv)
{
    o->track_fps = 25;
    o->rest[o->nrest++] = argv[0];
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int ours = !strcmp(a, "--out") || !strcmp(a, "--shot") || !strcmp(a, "--tip-extra") || !strcmp(a, "--track-fps");
        if (!ours) {
            if (o->nrest < FX_CLI_MAX_SETS + 7) o->rest[o->nrest++] = argv[i];
            continue;
        }
        if (!v) { fprintf(stderr, "render_tow_shots: %s: needs a value\n", a); return 2; }
        i++;
        if (!strcmp(a, "--out")) o->out = v;
        else if (!strcmp(a, "--shot") && parse_shot(o, v)) { fprintf(stderr, "render_tow_shots: --shot %s: expected NAME@SECONDS\n", v); return 2; }
        else if (!strcmp(a, "--tip-extra")) o->tip_extra = atof(v);
        else if (!strcmp(a, "--track-fps") && !((o->track_fps = atof(v)) > 0)) { fprintf(stderr, "render_tow_shots: --track-fps %s: must be > 0\n", v); return 2; }
    }
    if (!o->out || o->nshots == 0) { fprintf(stderr, "render_tow_shots: needs --out DIR and at least one --shot NAME@T\n"); return 2; }
    return 0;
}

static void text_lines(const fx_tow *tow, const fx_config *cfg, char l[3][96])
{
    snprintf(l[0], 96, "t = %6.2f s   case %d   %s tether", tow->w->t, fx_cfg_i(cfg, "case"), fx_cfg_s(cfg, "tether.model"));
    snprintf(l[1], 96, "T = %7.2f N", ((const fx_tether *)tow->tether)->tension_b);
    l[2][0] = 0;
    for (int i = 0; i < tow->npanels; i++) {
        size_t n = strlen(l[2]);
        double tb = fx_modal_break_time(tow->panels, i);
        if (isnan(tb)) snprintf(l[2] + n, 96 - n, "panel %d tip %+6.1f mm  ", i + 1, 1e3 * fx_modal_tip(tow->panels, i));
        else snprintf(l[2] + n, 96 - n, "panel %d broke  ", i + 1);
    }
}

static int write_shot(fx_renderer *r, const fx_tow *tow, const fx_config *cfg, const opts *o, const shot *s,
                      unsigned char *img, fx_err *err)
{
    char l[3][96], path[1024];
    text_lines(tow, cfg, l);
    const char *lines[3] = {l[0], l[1], l[2]};
    int rc = fx_renderer_draw(r, tow->w, lines, 3, img, err);
    if (rc) return rc;
    snprintf(path, sizeof path, "%s/%s.png", o->out, s->name);
    /* level 9: goldens live in git; the bytes do not depend on the level's speed */
    return fx_png_write(path, img, fx_renderer_opts(r)->width, fx_renderer_opts(r)->height, 9, FX_PNG_FILTER_DEFAULT, err);
}

static int run(const opts *o, fx_tow *tow, const fx_config *cfg, fx_renderer *r, unsigned char *img, fx_err *err)
{
    fx_world *w = tow->w;
    long last = 0, every = (long)(1.0 / (o->track_fps * w->h) + 0.5);
    if (every < 1) every = 1;
    for (int i = 0; i < o->nshots; i++) {
        long s = (long)(o->shots[i].t / w->h + 0.5);
        if (s > last) last = s;
    }
    for (long k = 0; k <= last; k++) {
        if (k % every == 0) fx_renderer_track(r, w);
        for (int i = 0; i < o->nshots; i++) {
            int rc;
            if ((long)(o->shots[i].t / w->h + 0.5) == k && (rc = write_shot(r, tow, cfg, o, &o->shots[i], img, err))) return rc;
        }
        if (k < last && fx_world_step(w)) { *err = w->err; return FX_ENUMERIC; }
    }
    return FX_OK;
}

/* mkdir -p */
static int make_dirs(const char *dir, fx_err *err)
{
    char p[1024];
    snprintf(p, sizeof p, "%s", dir);
    for (char *c = p + 1;; c++) {
        char keep = *c;
        if (keep != '/' && keep != 0) continue;
        *c = 0;
        if (mkdir(p, 0777) != 0 && errno != EEXIST) return fx_errf(err, FX_EINPUT, "--out %s: cannot create %s (%s)", dir, p, strerror(errno));
        *c = keep;
        if (!keep) return FX_OK;
    }
}

static int setup(opts *o, fx_cli *cli, fx_config *cfg, fx_tow *tow, fx_err *err)
{
    cli->prog = "render_tow_shots";
    cli->purpose = "renders instants of a tow run (image regression)";
    cli->aliases = aliases;
    int rc = fx_cli_parse(cli, o->nrest, o->rest, fx_tow_keys, err);
    if (rc) return rc;
    if ((rc = fx_config_init(cfg, fx_tow_keys, err)) || (rc = fx_cli_config(cli, cfg, fx_tow_case_rows, err))) return rc;
    if ((rc = fx_tow_build(tow, cfg, err))) return rc;
    return make_dirs(o->out, err);
}

int main(int argc, char **argv)
{
    static opts o;
    static fx_cli cli;
    fx_config cfg = {0};
    fx_tow tow = {0};
    fx_err err = {{0}};
    fx_renderer *r = NULL;
    unsigned char *img = NULL;
    int rc = parse(&o, argc, argv);
    if (rc) return rc;
    dInitODE2(0);
    if ((rc = setup(&o, &cli, &cfg, &tow, &err))) goto done;
    fx_render_opts ro;
    if ((rc = fx_render_opts_from_config(&ro, &cfg, &cli, &err))) goto done;
    ro.test_tip_extra = o.tip_extra;
    if (!(r = fx_renderer_create(&ro, &err))) { rc = FX_EINPUT; goto done; }
    if (!(img = malloc((size_t)ro.width * ro.height * 4))) { rc = fx_errf(&err, FX_ENOMEM, "out of memory"); goto done; }
    rc = run(&o, &tow, &cfg, r, img, &err);
done:
    if (rc == 1) rc = 0; /* --help */
    else if (rc) fprintf(stderr, "render_tow_shots: %s\n", err.msg);
    free(img);
    fx_renderer_destroy(r);
    if (tow.w) fx_tow_free(&tow);
    fx_config_free(&cfg);
    dCloseODE();
    return rc ? fx_exit_status(rc) : 0;
}
