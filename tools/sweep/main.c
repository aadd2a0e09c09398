/* tools/sweep/main.c — flexode-sweep's command line: parse, then one of
 * sweep (check the spec, freeze the plan, run locally or on Slurm, collect),
 * --collect (outputs from what is on disk) or --task (one Slurm array task). */
#define _XOPEN_SOURCE 700 /* realpath, mkdtemp */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* s: a short run is enough for the scenario to check every key and value and
 * to write its summary.json (a few steps at the tow's 1 ms step). */
#define SW_CHECK_DURATION "0.01"
/* An interrupted sweep of more points than this is not collected (docs/sweep.md, "Large grids"). */
#define SW_COLLECT_INTERRUPTED_MAX 1000000

static const char USAGE[] =
    "usage: flexode-sweep SPEC.cfg --out DIR [--jobs N] [--scenario EXE] [--no-check] [--quiet]\n"
    "       flexode-sweep SPEC.cfg --out DIR --slurm [--partition P] [--time T] [--chunk K] [--wait]\n"
    "       flexode-sweep DIR --collect [--quiet]\n"
    "       flexode-sweep --task DIR ID --chunk K   (what one Slurm array task runs)\n"
    "Runs a scenario executable over a grid of parameters and/or Monte Carlo draws\n"
    "(see docs/sweep.md). Each point runs in DIR/points/NNNNNN/ (its run.cfg, summary.json,\n"
    "cmd.sh to rerun it alone); a rerun with the same spec and DIR skips finished points.\n"
    "Outputs: DIR/points.csv, DIR/summary.json, DIR/plots/*.png.\n"
    "  --out DIR        sweep directory (created; reused to resume)\n"
    "  --jobs N         points at a time on this machine (default: all cores)\n"
    "  --scenario EXE   run EXE instead of the spec's scenario\n"
    "  --no-check       skip the up-front check run of the first and last point\n"
    "  --slurm          submit a Slurm job array (sbatch) instead of running locally\n"
    "  --partition P, --time T (e.g. 00:30:00), --chunk K (points per array task, default 10)\n"
    "  --wait           with --slurm: wait for the job array, then collect\n"
    "  --collect        write points.csv, summary.json and plots from DIR as it is\n"
    "  --quiet          no progress on stderr\n"
    "Exit status: 0 every point ran (failed points are results, see points.csv), 2 bad input,\n"
    "1 I/O or internal error, 128+N interrupted by signal N (rerun to resume).\n";

typedef struct cli {
    const char *first, *out, *scenario, *partition, *time, *task_dir;
    int jobs, quiet, no_check, slurm, wait, chunk, collect, task_id;
} cli;

static int parse_int(const char *opt, const char *v, int lo, int *out, fx_err *err)
{
    char *end;
    errno = 0;
    long x = v ? strtol(v, &end, 10) : 0;
    if (!v || end == v || *end || errno || x < lo || x > 1000000)
        return fx_errf(err, FX_EINPUT, "%s = %s: must be an integer >= %d", opt, v ? v : "(missing)", lo);
    *out = (int)x;
    return FX_OK;
}

/* Options that take a value; returns 1 if argv[*i] was one. */
static int parse_valued(cli *c, int argc, char **argv, int *i, int *rc, fx_err *err)
{
    const char *o = argv[*i], *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (v && v[0] == '-' && v[1] == '-' && (!strcmp(o, "--out") || !strcmp(o, "--scenario") || !strcmp(o, "--partition") ||
                                            !strcmp(o, "--time") || !strcmp(o, "--jobs") || !strcmp(o, "--chunk") || !strcmp(o, "--task"))) {
        *rc = fx_errf(err, FX_EINPUT, "%s %s: missing value (the next argument is an option)", o, v);
        return 1;
    }
    const char **str = !strcmp(o, "--out") ? &c->out : !strcmp(o, "--scenario") ? &c->scenario
                     : !strcmp(o, "--partition") ? &c->partition : !strcmp(o, "--time") ? &c->time : NULL;
    if (str) {
        if (!v) *rc = fx_errf(err, FX_EINPUT, "%s: needs a value", o);
        *str = v;
    } else if (!strcmp(o, "--jobs")) *rc = parse_int(o, v, 1, &c->jobs, err);
    else if (!strcmp(o, "--chunk")) *rc = parse_int(o, v, 1, &c->chunk, err);
    else if (!strcmp(o, "--task")) {
        c->task_dir = v;
        *rc = parse_int("--task ID", *i + 2 < argc ? argv[*i + 2] : NULL, 0, &c->task_id, err);
        (*i)++;
    } else return 0;
    (*i)++;
    return 1;
}

static int parse_cli(cli *c, int argc, char **argv, fx_err *err)
{
    memset(c, 0, sizeof *c);
    c->chunk = 10;
    int rc = FX_OK;
    for (int i = 1; i < argc && !rc; i++) {
        const char *o = argv[i];
        if (parse_valued(c, argc, argv, &i, &rc, err)) continue;
        if (!strcmp(o, "--quiet")) c->quiet = 1;
        else if (!strcmp(o, "--no-check")) c->no_check = 1;
        else if (!strcmp(o, "--slurm")) c->slurm = 1;
        else if (!strcmp(o, "--wait")) c->wait = 1;
        else if (!strcmp(o, "--collect")) c->collect = 1;
        else if (o[0] == '-') rc = fx_errf(err, FX_EINPUT, "%s: unknown option (see --help)", o);
        else if (!c->first) c->first = o;
        else rc = fx_errf(err, FX_EINPUT, "%s: one spec (or sweep directory) only", o);
    }
    if (rc || c->task_dir) return rc;
    if (!c->first) return fx_errf(err, FX_EINPUT, "SPEC.cfg: missing (see --help)");
    if (!c->collect && !c->out) return fx_errf(err, FX_EINPUT, "--out: missing (the sweep directory)");
    if (c->collect && (c->out || c->slurm)) return fx_errf(err, FX_EINPUT, "--collect: takes only a sweep DIR");
    if (!c->jobs) c->jobs = (int)sysconf(_SC_NPROCESSORS_ONLN) > 0 ? (int)sysconf(_SC_NPROCESSORS_ONLN) : 1;
    return FX_OK;
}

/* Names of the top-level keys of a summary (for a helpful error). */
static void key_list(const cJSON *sum, char *out, size_t n)
{
    out[0] = '\0';
    for (const cJSON *it = sum ? sum->child : NULL; it; it = it->next) {
        size_t l = strlen(out);
        snprintf(out + l, n - l, "%s%s", l ? ", " : "", it->string);
    }
}

static int check_collect(const sw_spec *s, const char *pdir, fx_err *err)
{
    char path[SW_PATH_MAX], keys[400];
    sw_join(path, sizeof path, pdir, "summary.json");
    char *text = sw_read_file(path, NULL);
    cJSON *sum = text ? cJSON_Parse(text) : NULL;
    free(text);
    int rc = FX_OK;
    for (int k = 0; k < s->ncollect && !rc; k++) {
        int bad;
        if (sum && sw_ref_lookup(sum, s->collect[k], &bad)) continue;
        key_list(sum, keys, sizeof keys);
        rc = fx_errf(err, FX_EINPUT, "%s: collect[%d] = \"%s\": not in the scenario's summary.json (it has: %s)",
                     s->path, k, s->collect[k], sum ? keys : "no readable summary.json");
    }
    cJSON_Delete(sum);
    return rc;
}

/* Runs point i for a few steps: the scenario itself validates every key and value. */
static int check_point(const sw_spec *s, const sw_plan *p, int i, const char *tmp, int quiet, fx_err *err)
{
    char pdir[SW_PATH_MAX], what[600] = "";
    char *extra[] = {"--duration", SW_CHECK_DURATION, NULL};
    sw_result r;
    snprintf(pdir, sizeof pdir, "%s/%06d", tmp, i);
    int rc = sw_point_run_once(p, i, pdir, extra, &r, err);
    if (rc) return rc;
    for (int c = 0; c < p->ncols; c++) {
        size_t l = strlen(what);
        char v[SW_VAL_MAX];
        sw_plan_value(p, i, c, v, sizeof v);
        snprintf(what + l, sizeof what - l, " %s=%s", p->colkey[c], v);
    }
    if (r.status == SW_OK) return check_collect(s, pdir, err);
    if (r.status == SW_FAILED && r.code == 2)
        return fx_errf(err, FX_EINPUT, "%s: point %d (%s): the scenario rejects it: %s", s->path, i, what + 1, r.msg);
    if (!quiet)
        fprintf(stderr, "flexode-sweep: warning: check run of point %d (%s) %s (%d): %s\n", i, what + 1,
                sw_status_name(r.status), r.code, r.msg);
    return FX_OK;
}

static int check_spec(const sw_spec *s, const sw_plan *p, int quiet, fx_err *err)
{
    const char *t = getenv("TMPDIR");
    char tmp[SW_PATH_MAX];
    snprintf(tmp, sizeof tmp, "%s/flexode-sweep-check.XXXXXX", t && t[0] ? t : "/tmp");
    if (!mkdtemp(tmp)) return fx_errf(err, FX_EIO, "%s: cannot create: %s", tmp, strerror(errno));
    int rc = check_point(s, p, 0, tmp, quiet, err);
    if (!rc && p->npoints > 1) rc = check_point(s, p, p->npoints - 1, tmp, quiet, err);
    sw_rm_rf(tmp);
    return rc;
}

/* --out before anything runs or is created: a directory we can write in, or
 * absent under an ancestor we can write in. FX_EINPUT (exit 2) otherwise. */
static int check_out(const char *out, fx_err *err)
{
    char p[SW_PATH_MAX], probe[SW_PATH_MAX + 32];
    struct stat st;
    if (snprintf(p, sizeof p, "%s", out) >= (int)sizeof p) return fx_errf(err, FX_EINPUT, "--out %.40s...: path too long", out);
    for (const char *c = out; *c;) { /* a name longer than the file system takes: before any mkdir */
        size_t len = strcspn(c, "/");
        if (len > 255) return fx_errf(err, FX_EINPUT, "--out %.60s...: a name of %zu bytes (File name too long)", out, len);
        c += len + (c[len] == '/');
    }
    int exists = stat(p, &st) == 0;
    if (exists && !S_ISDIR(st.st_mode)) return fx_errf(err, FX_EINPUT, "--out %s: exists and is not a directory", out);
    while (!exists) { /* the nearest existing ancestor */
        char *slash = strrchr(p, '/');
        if (!slash) { snprintf(p, sizeof p, "."); }
        else if (slash == p) p[1] = '\0';
        else *slash = '\0';
        if (stat(p, &st) == 0) {
            if (!S_ISDIR(st.st_mode)) return fx_errf(err, FX_EINPUT, "--out %s: %s is not a directory", out, p);
            break;
        }
        if (errno != ENOENT) return fx_errf(err, FX_EINPUT, "--out %s: %s: %s", out, p, strerror(errno));
    }
    snprintf(probe, sizeof probe, "%s/.flexode-probe.%ld", p, (long)getpid());
    int fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0666); /* access() says yes to root on a read-only mount */
    if (fd < 0) return fx_errf(err, FX_EINPUT, "--out %s: %s is not writable (%s)", out, p, strerror(errno));
    close(fd);
    unlink(probe);
    return FX_OK;
}

/* DIR exists, absolute in abs; the plan frozen (or the same as before); the spec copied. */
static int prepare_dir(const cli *c, const sw_plan *p, char *abs, size_t n, fx_err *err)
{
    int rc = sw_mkdir_p(c->out, err);
    char *r = rc ? NULL : realpath(c->out, NULL);
    if (!rc && !r) rc = fx_errf(err, FX_EIO, "--out %s: %s", c->out, strerror(errno));
    if (rc) return rc;
    snprintf(abs, n, "%s", r);
    free(r);
    char path[SW_PATH_MAX];
    sw_join(path, sizeof path, abs, "points");
    if ((rc = sw_mkdir_p(path, err)) || (rc = sw_plan_write(p, abs, err))) return rc;
    size_t len;
    char *spec = sw_read_file(c->first, &len);
    if (!spec) return fx_errf(err, FX_EINPUT, "%s: cannot read: %s", c->first, strerror(errno));
    sw_join(path, sizeof path, abs, "spec.cfg"); /* the latest spec: collect/fail_if may change */
    rc = sw_write_atomic(path, spec, len, err);
    free(spec);
    return rc;
}

/* One local sweep per DIR at a time; the lock goes with the process. */
static int lock_dir(const char *dir, fx_err *err)
{
    char path[SW_PATH_MAX];
    sw_join(path, sizeof path, dir, ".lock");
    int fd = open(path, O_RDWR | O_CREAT, 0666);
    struct flock fl = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
    if (fd < 0) return fx_errf(err, FX_EIO, "%s: %s", path, strerror(errno));
    if (fcntl(fd, F_SETLK, &fl) != 0)
        return fx_errf(err, FX_EINPUT, "--out %s: another flexode-sweep is running there", dir);
    return FX_OK; /* fd stays open until exit */
}

static int self_path(char *out, size_t n, fx_err *err)
{
    ssize_t l = readlink("/proc/self/exe", out, n - 1);
    if (l <= 0) return fx_errf(err, FX_EIO, "/proc/self/exe: %s", strerror(errno));
    out[l] = '\0';
    return FX_OK;
}

static int run_backend(const cli *c, const sw_plan *p, const char *dir, fx_err *err)
{
    if (c->slurm) {
        char self[SW_PATH_MAX];
        sw_slurm_opts so = {c->partition, c->time, c->chunk, c->wait, c->quiet};
        int rc = self_path(self, sizeof self, err);
        return rc ? rc : sw_slurm_submit(p, dir, self, &so, err);
    }
    int rc = lock_dir(dir, err);
    sw_run_opts o = {c->jobs, c->quiet, 0, p->npoints};
    return rc ? rc : sw_run_local(p, dir, &o, err);
}

static int cmd_sweep(const cli *c, fx_err *err)
{
    sw_spec s;
    sw_plan p;
    char dir[SW_PATH_MAX];
    int rc = sw_spec_load(&s, c->first, c->scenario, 1, err);
    if (rc) return rc;
    if ((rc = check_out(c->out, err))) goto out_spec;
    if ((rc = sw_plan_build(&p, &s, err))) goto out_spec;
    if (!c->no_check && (rc = check_spec(&s, &p, c->quiet, err))) goto out_plan;
    if ((rc = prepare_dir(c, &p, dir, sizeof dir, err))) goto out_plan;
    rc = run_backend(c, &p, dir, err);
    if (rc > 128 && p.npoints > SW_COLLECT_INTERRUPTED_MAX) {
        /* a large sweep interrupted: points.csv would list millions of pending
         * points (a 10^7 grid: 600 MB, a minute); the markers are what resume needs */
        if (!c->quiet)
            fprintf(stderr, "flexode-sweep: interrupted; %d points: points.csv not written (more than %d points; "
                    "rerun to resume, or flexode-sweep %s --collect)\n", p.npoints, SW_COLLECT_INTERRUPTED_MAX, dir);
    } else if (rc >= 0 && (!c->slurm || c->wait)) { /* 0, or 128+signal: collect what there is */
        int rc2 = sw_collect(&s, &p, dir, c->quiet, err);
        rc = rc2 ? rc2 : rc;
    }
out_plan:
    sw_plan_free(&p);
out_spec:
    sw_spec_free(&s);
    return rc;
}

static int cmd_collect(const cli *c, fx_err *err)
{
    sw_plan p;
    sw_spec s;
    char spec[SW_PATH_MAX];
    int rc = sw_plan_read(&p, c->first, err);
    if (rc) return rc;
    snprintf(spec, sizeof spec, "%s/spec.cfg", c->first);
    if (!(rc = sw_spec_load(&s, spec, p.scenario, 0, err))) {
        rc = sw_collect(&s, &p, c->first, c->quiet, err);
        sw_spec_free(&s);
    }
    sw_plan_free(&p);
    return rc;
}

/* A Slurm array task: points ID*K .. ID*K+K-1, one at a time per allocated CPU. */
static int cmd_task(const cli *c, fx_err *err)
{
    sw_plan p;
    int rc = sw_plan_read(&p, c->task_dir, err);
    if (rc) return rc;
    const char *cpus = getenv("SLURM_CPUS_PER_TASK");
    sw_run_opts o = {cpus && atoi(cpus) > 0 ? atoi(cpus) : 1, c->quiet, c->task_id * c->chunk, 0};
    o.last = o.first + c->chunk < p.npoints ? o.first + c->chunk : p.npoints;
    if (o.first >= p.npoints) rc = fx_errf(err, FX_EINPUT, "--task %d: beyond the %d points", c->task_id, p.npoints);
    else rc = sw_run_local(&p, c->task_dir, &o, err);
    sw_plan_free(&p);
    return rc;
}

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) { fputs(USAGE, stdout); return 0; }
        if (!strcmp(argv[i], "--version")) { printf("flexode-sweep %s\n", FX_VERSION); return 0; }
    }
    cli c;
    fx_err err = {""};
    int rc = parse_cli(&c, argc, argv, &err);
    if (!rc) rc = c.task_dir ? cmd_task(&c, &err) : c.collect ? cmd_collect(&c, &err) : cmd_sweep(&c, &err);
    if (rc < 0) {
        fprintf(stderr, "flexode-sweep: %s\n", err.msg);
        return fx_exit_status(rc);
    }
    return rc; /* 0, or 128 + the signal that interrupted the sweep */
}
