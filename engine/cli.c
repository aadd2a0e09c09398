/* engine/cli.c — shared command line and output directory. */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void usage(const fx_cli *c, FILE *f)
{
    fprintf(f, "%s — %s\n\nUsage: %s [options]\n\nOptions:\n", c->prog, c->purpose, c->prog);
    for (const fx_cli_alias *a = c->aliases; a && a->option; a++)
        fprintf(f, "  %-20s %s (same as --set %s=...)\n", a->option, a->help, a->key);
    fprintf(f,
            "  --config FILE        read parameters from a libconfig file (e.g. a run.cfg)\n"
            "  --set KEY=VALUE      override one parameter (repeatable; later wins)\n"
            "  --duration S         simulated time, s (--set run.duration=S)\n"
            "  --dt S               fixed step, s (--set run.dt=S)\n"
            "  --out DIR            output directory (default %s)\n"
            "  --frames             write frames/frame_%%06d.png\n"
            "  --fps N              frames per simulated second (default 25)\n"
            "  --size WxH           frame size (default 640x480)\n"
            "  --video              a movie: video.mp4 with ffmpeg, else video.webp (animated WebP)\n"
            "  --vtk                ParaView files: OUT/vtk/flexode.pvd, a .vtp per part and sample\n"
            "  --quiet              no progress on stderr\n"
            "  --help-keys          list every parameter with its unit and default\n"
            "  --help, --version\n",
            c->out);
    if (c->usage_extra) fprintf(f, "\n%s", c->usage_extra);
    fprintf(f, "\nExit status: 0 ok, 1 the run went numerically wrong (outputs so far kept), 2 bad input.\n");
}

static int need_arg(int i, int argc, char **argv, fx_err *err)
{
    if (i + 1 >= argc) return fx_errf(err, FX_EINPUT, "%s: missing value", argv[i]);
    return FX_OK;
}

static int add_set(fx_cli *c, const char *a, fx_err *err)
{
    if (c->nsets >= FX_CLI_MAX_SETS) return fx_errf(err, FX_EINPUT, "--set: more than %d overrides", FX_CLI_MAX_SETS);
    c->sets[c->nsets++] = a;
    return FX_OK;
}

/* Options with a value that becomes a key: stored as "key=value" strings. */
static int set_key(fx_cli *c, const char *key, const char *val, fx_err *err)
{
    size_t n = strlen(key) + strlen(val) + 2;
    char *s = malloc(n); /* lives until exit, like argv */
    if (!s) return fx_errf(err, FX_ENOMEM, "out of memory");
    snprintf(s, n, "%s=%s", key, val);
    return add_set(c, s, err);
}

static int parse_size(fx_cli *c, const char *s, fx_err *err)
{
    int w, h;
    char tail;
    if (sscanf(s, "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
        return fx_errf(err, FX_EINPUT, "--size %s: expected WxH with 16..8192 pixels each", s);
    c->width = w;
    c->height = h;
    return FX_OK;
}

static int parse_one(fx_cli *c, int *i, int argc, char **argv, const fx_param_def *defs, fx_err *err)
{
    const char *o = argv[*i];
    int rc;
    for (const fx_cli_alias *a = c->aliases; a && a->option; a++)
        if (strcmp(o, a->option) == 0) {
            if ((rc = need_arg(*i, argc, argv, err))) return rc;
            return set_key(c, a->key, argv[++*i], err);
        }
    if (!strcmp(o, "--help") || !strcmp(o, "-h")) { usage(c, stdout); return 1; }
    if (!strcmp(o, "--version")) { printf("%s %s\n", c->prog, FX_VERSION); return 1; }
    if (!strcmp(o, "--help-keys")) {
        fx_config cfg;
        if (fx_config_init(&cfg, defs, err)) return FX_EINPUT;
        printf("Parameters of %s (--set KEY=VALUE; vectors as x,y,z):\n", c->prog);
        fx_config_print_keys(&cfg, stdout);
        fx_config_free(&cfg);
        return 1;
    }
    if (!strcmp(o, "--quiet")) { c->quiet = 1; return FX_OK; }
    if (!strcmp(o, "--vtk")) { c->vtk = 1; return FX_OK; }
    if (!strcmp(o, "--frames")) { c->frames = c->png = 1; return FX_OK; }
    if (!strcmp(o, "--video")) { c->video = 1; c->frames = 1; return FX_OK; }
    static const char *const with_value[] = {"--config", "--set", "--out", "--duration", "--dt", "--size", "--fps", NULL};
    int known = 0;
    for (const char *const *w = with_value; *w && !known; w++) known = !strcmp(o, *w);
    if (!known) return fx_errf(err, FX_EINPUT, "%s: unknown option (see --help)", o);
    if ((rc = need_arg(*i, argc, argv, err))) return rc;
    const char *v = argv[++*i];
    if (!strcmp(o, "--config")) { c->config_path = v; return FX_OK; }
    if (!strcmp(o, "--set")) return add_set(c, v, err);
    if (!strcmp(o, "--out")) { c->out = v; return FX_OK; }
    if (!strcmp(o, "--duration")) return set_key(c, "run.duration", v, err);
    if (!strcmp(o, "--dt")) return set_key(c, "run.dt", v, err);
    if (!strcmp(o, "--size")) return parse_size(c, v, err);
    char *end; /* --fps, the last of with_value */
    c->fps = strtod(v, &end);
    if (*end || !(c->fps > 0) || c->fps > 1000) return fx_errf(err, FX_EINPUT, "--fps %s: must be a number in (0, 1000]", v);
    return FX_OK;
}

int fx_cli_parse(fx_cli *c, int argc, char **argv, const fx_param_def *defs, fx_err *err)
{
    c->fps = 25;
    c->width = 640;
    c->height = 480;
    for (int i = 1; i < argc; i++) {
        int rc = parse_one(c, &i, argc, argv, defs, err);
        if (rc) return rc;
    }
    return FX_OK;
}

/* The case that will be in force: the last of the file's and the sets'. */
static int find_case(const fx_cli *cli, fx_config *cfg, fx_err *err)
{
    if (!fx_config_def(cfg, "case")) return FX_OK;
    int rc;
    if (cli->config_path && (rc = fx_config_load(cfg, cli->config_path, "case", err))) return rc;
    for (int i = 0; i < cli->nsets; i++)
        if (!strncmp(cli->sets[i], "case=", 5) && (rc = fx_config_assign(cfg, cli->sets[i], "set", err))) return rc;
    return FX_OK;
}

int fx_cli_config(const fx_cli *cli, fx_config *cfg, fx_case_rows_fn rows, fx_err *err)
{
    int rc = find_case(cli, cfg, err);
    if (rc) return rc;
    if (rows && fx_config_def(cfg, "case")) {
        int n = fx_cfg_i(cfg, "case");
        const char *const *row = rows(n);
        if (!row) return fx_errf(err, FX_EINPUT, "case = %d: unknown case", n);
        for (; *row; row++)
            if ((rc = fx_config_assign(cfg, *row, "case", err))) return rc;
    }
    if (cli->config_path && (rc = fx_config_load(cfg, cli->config_path, NULL, err))) return rc;
    for (int i = 0; i < cli->nsets; i++)
        if (strncmp(cli->sets[i], "case=", 5) && (rc = fx_config_assign(cfg, cli->sets[i], "set", err))) return rc;
    return FX_OK;
}

static int mkdir_p(const char *dir)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(buf, 0777) && errno != EEXIST) return -1;
        *p = '/';
    }
    if (mkdir(buf, 0777) && errno != EEXIST) return -1;
    return 0;
}

int fx_outdir_prepare(const char *dir, fx_err *err)
{
    char plots[1100];
    if (strlen(dir) > 1000) return fx_errf(err, FX_EINPUT, "--out %.40s...: path too long", dir);
    if (mkdir_p(dir)) return fx_errf(err, FX_EINPUT, "--out %s: cannot create the directory (%s)", dir, strerror(errno));
    struct stat st;
    if (stat(dir, &st) || !S_ISDIR(st.st_mode)) return fx_errf(err, FX_EINPUT, "--out %s: not a directory", dir);
    /* a probe file, since access() says yes to root on a read-only mount */
    char probe[1100];
    snprintf(probe, sizeof probe, "%s/.flexode-probe", dir);
    FILE *f = fopen(probe, "w");
    if (!f) return fx_errf(err, FX_EINPUT, "--out %s: not writable (%s)", dir, strerror(errno));
    fclose(f);
    unlink(probe);
    snprintf(plots, sizeof plots, "%s/plots", dir);
    if (mkdir(plots, 0777) && errno != EEXIST)
        return fx_errf(err, FX_EINPUT, "--out %s: cannot create plots/ (%s)", dir, strerror(errno));
    return FX_OK;
}

const char *fx_path(char *buf, size_t n, const char *dir, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}
