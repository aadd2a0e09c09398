/* engine/cli.c — shared command line and output directory. */
#define _GNU_SOURCE /* renameat2 */
#include "cli.h"

#include <dirent.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>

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
    fprintf(f, "\nExit status: 0 ok (every output complete), 1 the run went numerically wrong or an output could not\n"
               "be written (what was written is kept, summary.json says why), 2 bad input (nothing written),\n"
               "128+N stopped by signal N (SIGINT, SIGTERM: outputs complete up to then, status interrupted).\n");
}

/* The value of option argv[i]: present, and not an option itself ("--out
 * --quiet" would make a directory named --quiet). A negative number such as
 * "-5" is a value. */
static int need_arg(int i, int argc, char **argv, fx_err *err)
{
    if (i + 1 >= argc) return fx_errf(err, FX_EINPUT, "%s: missing value", argv[i]);
    const char *v = argv[i + 1];
    if (v[0] == '-' && v[1] == '-')
        return fx_errf(err, FX_EINPUT, "%s %s: missing value (the next argument is an option)", argv[i], v);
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
    return fx_check_steps(cfg, err);
}

int fx_check_steps(const fx_config *cfg, fx_err *err)
{
    if (!fx_config_def(cfg, "run.duration") || !fx_config_def(cfg, "run.dt")) return FX_OK;
    double T = fx_cfg_d(cfg, "run.duration"), h = fx_cfg_d(cfg, "run.dt");
    if (T / h > FX_MAX_STEPS)
        return fx_errf(err, FX_EINPUT, "run.duration = %g: %.3g steps of run.dt = %g s, more than the %.0e a run may take",
                       T, T / h, h, (double)FX_MAX_STEPS);
    return FX_OK;
}

/* ---- the output directory: written as a temporary sibling, moved into place ---- */

static struct {
    int active;
    int merge_only;      /* --out is the working directory or /: never swapped, files moved in */
    char final[1024], work[1100];
    char made[32][1024]; /* parents fx_outdir_prepare created, outermost first */
    int nmade;
} od;

/* Creates the missing parents of dir (not dir itself), remembering them. */
static int make_parents(const char *dir)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(buf, 0777) == 0) {
            if (od.nmade < (int)(sizeof od.made / sizeof *od.made)) snprintf(od.made[od.nmade++], sizeof od.made[0], "%s", buf);
        } else if (errno != EEXIST) {
            return -1;
        }
        *p = '/';
    }
    return 0;
}

static int rm_entry(const char *p, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st; (void)flag; (void)ftw;
    return remove(p);
}

static int rm_rf(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
    return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static void remove_made_parents(void)
{
    for (int i = od.nmade - 1; i >= 0; i--) rmdir(od.made[i]);
    od.nmade = 0;
}

static int has(const char *dir, const char *name)
{
    char p[1200];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return lstat(p, &st) == 0;
}

/* A directory a flexode run wrote (and may replace as a whole). */
static int is_run_dir(const char *dir)
{
    static const char *const marks[] = {"summary.json", "run.cfg", "mission.json", "report.md", NULL};
    for (const char *const *m = marks; *m; m++)
        if (has(dir, *m)) return 1;
    return 0;
}

/* Siblings DIR.flexode-tmp.PID of runs killed by SIGKILL (PID gone): removed. */
static void remove_stale(const char *dir)
{
    char parent[1024], pre[1100];
    const char *slash = strrchr(dir, '/');
    const char *base = slash ? slash + 1 : dir;
    if (slash) snprintf(parent, sizeof parent, "%.*s", (int)(slash - dir > 0 ? slash - dir : 1), dir);
    else snprintf(parent, sizeof parent, ".");
    snprintf(pre, sizeof pre, "%s.flexode-tmp.", base);
    DIR *dp = opendir(parent);
    if (!dp) return;
    struct dirent *d;
    size_t lp = strlen(pre);
    while ((d = readdir(dp))) {
        if (strncmp(d->d_name, pre, lp) != 0) continue;
        char *end;
        long pid = strtol(d->d_name + lp, &end, 10);
        if (*end || pid <= 0 || pid == (long)getpid()) continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* still running */
        char p[2200];
        snprintf(p, sizeof p, "%s/%s", parent, d->d_name);
        rm_rf(p);
    }
    closedir(dp);
}

int fx_outdir_prepare(const char *dir_in, const char **work, fx_err *err)
{
    size_t len = strlen(dir_in);
    if (len == 0) return fx_errf(err, FX_EINPUT, "--out: empty path");
    if (len > 1000) return fx_errf(err, FX_EINPUT, "--out %.40s...: path too long (%zu bytes; at most 1000)", dir_in, len);
    fx_signals_install(); /* from here on a signal ends the run cleanly, never half-way */
    if (od.active) {
        /* a directory inside the run's (a campaign's capture): made in place,
         * moved with the run's when that one is finished */
        struct stat st0;
        char plots[1200];
        if (stat(dir_in, &st0) == 0 && !S_ISDIR(st0.st_mode)) return fx_errf(err, FX_EIO, "%s: exists and is not a directory", dir_in);
        snprintf(plots, sizeof plots, "%s/plots", dir_in);
        int saved = od.nmade;
        if (make_parents(dir_in) || (mkdir(dir_in, 0777) != 0 && errno != EEXIST) || (mkdir(plots, 0777) != 0 && errno != EEXIST))
            return fx_errf(err, FX_EIO, "%s: cannot create (%s)", dir_in, strerror(errno));
        od.nmade = saved; /* inside the run's directory: removed with it */
        *work = dir_in;
        return FX_OK;
    }
    memset(&od, 0, sizeof od);
    snprintf(od.final, sizeof od.final, "%s", dir_in);
    while (len > 1 && od.final[len - 1] == '/') od.final[--len] = 0;
    const char *dir = od.final;
    struct stat st;
    /* a symbolic link: the run goes where it points (rename would replace the link) */
    if (lstat(dir, &st) == 0 && S_ISLNK(st.st_mode)) {
        char *r = realpath(dir_in, NULL);
        if (r && strlen(r) < sizeof od.final) snprintf(od.final, sizeof od.final, "%s", r);
        free(r);
    }
    {   /* the working directory (--out .) or /: moved into, never swapped */
        char *r = realpath(dir, NULL), *cwd = getcwd(NULL, 0);
        od.merge_only = r && (!strcmp(r, "/") || (cwd && !strcmp(r, cwd)));
        if (od.merge_only) snprintf(od.final, sizeof od.final, "%s", r);
        free(r);
        free(cwd);
    }
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode)) return fx_errf(err, FX_EINPUT, "--out %s: exists and is not a directory", dir);
        /* a probe file, since access() says yes to root on a read-only mount */
        char probe[1100];
        snprintf(probe, sizeof probe, "%s/.flexode-probe", dir);
        FILE *f = fopen(probe, "w");
        if (!f) return fx_errf(err, FX_EINPUT, "--out %s: not writable (%s)", dir, strerror(errno));
        fclose(f);
        unlink(probe);
    } else if (errno != ENOENT) {
        return fx_errf(err, FX_EINPUT, "--out %s: %s", dir, strerror(errno));
    }
    int e = 0;
    if (make_parents(dir)) e = errno;
    else remove_stale(dir);
    snprintf(od.work, sizeof od.work, "%s.flexode-tmp.%ld", dir, (long)getpid());
    if (!e && mkdir(od.work, 0777) != 0) e = errno;
    if (e) {
        remove_made_parents();
        return fx_errf(err, FX_EINPUT, "--out %s: cannot create the directory (%s)", dir, strerror(e));
    }
    char plots[1200];
    snprintf(plots, sizeof plots, "%s/plots", od.work);
    if (mkdir(plots, 0777) != 0) {
        e = errno;
        rmdir(od.work);
        remove_made_parents();
        return fx_errf(err, FX_EINPUT, "--out %s: cannot create plots/ (%s)", dir, strerror(e));
    }
    od.active = 1;
    *work = od.work;
    fx_err_alias(od.work, od.final);
    return FX_OK;
}

const char *fx_outdir_final(void) { return od.final; }

void fx_outdir_abort(void)
{
    fx_err_alias(NULL, NULL);
    if (!od.active) return;
    rm_rf(od.work);
    remove_made_parents();
    od.active = 0;
}

/* Moves every entry of the work directory into dir (replacing same names). */
static int merge_into(const char *dir, fx_err *err)
{
    DIR *dp = opendir(od.work);
    if (!dp) return fx_errf(err, FX_EIO, "%s: cannot open (%s)", od.work, strerror(errno));
    struct dirent *d;
    int rc = FX_OK;
    char from[1400], to[1400];
    while (!rc && (d = readdir(dp))) {
        if (!strcmp(d->d_name, ".") || !strcmp(d->d_name, "..")) continue;
        snprintf(from, sizeof from, "%s/%s", od.work, d->d_name);
        snprintf(to, sizeof to, "%s/%s", dir, d->d_name);
        if (rm_rf(to) != 0 || rename(from, to) != 0)
            rc = fx_errf(err, FX_EIO, "%s: cannot move into place (%s); the run is in %s/", to, strerror(errno), od.work);
    }
    closedir(dp);
    if (!rc) rmdir(od.work);
    return rc;
}

int fx_outdir_finish(fx_err *err)
{
    if (!od.active) return FX_OK;
    const char *dir = od.final;
    int rc = FX_OK;
    /* absent or empty: one rename */
    fx_err_alias(NULL, NULL); /* from here messages may name the sibling itself */
    if (od.merge_only) {
        rc = merge_into(dir, err);
        if (!rc) od.active = 0;
        return rc;
    }
    if (rename(od.work, dir) == 0) {
        od.active = 0;
        return FX_OK;
    }
    if (errno != ENOTEMPTY && errno != EEXIST)
        return fx_errf(err, FX_EIO, "%s: cannot move the run into place (%s); it is in %s/", dir, strerror(errno), od.work);
    if (is_run_dir(dir)) {
        /* an earlier run: swap the two atomically, then remove the old one */
        if (renameat2(AT_FDCWD, od.work, AT_FDCWD, dir, RENAME_EXCHANGE) == 0) {
            if (rm_rf(od.work) != 0)
                rc = fx_errf(err, FX_EIO, "%s: cannot remove the previous run (%s)", od.work, strerror(errno));
        } else {
            char old[1200];
            snprintf(old, sizeof old, "%s.flexode-old.%ld", dir, (long)getpid());
            if (rename(dir, old) != 0 || rename(od.work, dir) != 0)
                rc = fx_errf(err, FX_EIO, "%s: cannot replace the previous run (%s); this one is in %s/", dir,
                             strerror(errno), od.work);
            else rm_rf(old);
        }
    } else {
        /* files that are not a run's (e.g. flexode-sweep's cmd.sh, stdout.txt): kept */
        rc = merge_into(dir, err);
    }
    if (!rc) od.active = 0;
    return rc;
}

const char *fx_path(char *buf, size_t n, const char *dir, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}
