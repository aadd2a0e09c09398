/* tools/sweep/local.c — one point's run directory and marker, and the local
 * backend (fork/exec on local cores).
 *
 * A point is done exactly when DIR/points/NNNNNN/result.json exists; it is
 * written atomically (tmp + rename) after the scenario has exited, so a sweep
 * killed at any moment leaves every point either done or not started, and a
 * rerun starts the not-done ones from an emptied directory.
 * Signals: SIGCHLD, SIGINT, SIGTERM and SIGHUP are blocked and taken with
 * sigtimedwait in the main loop (no handler, no global flag); on SIGINT/TERM/
 * HUP the running children get SIGTERM, their points stay not-done, and the
 * caller writes points.csv from the markers. */
#define _GNU_SOURCE /* strsignal */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <limits.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

const char *sw_status_name(int status)
{
    static const char *const names[] = {"pending", "ok", "failed", "crashed"};
    return status >= 0 && status <= SW_CRASHED ? names[status] : "?";
}

void sw_point_dir(char *out, size_t n, const char *dir, int i)
{
    snprintf(out, n, "%s/points/%06d", dir, i);
}

int sw_result_read(const char *pdir, sw_result *r)
{
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/result.json", pdir);
    char *text = sw_read_file(path, NULL);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    free(text);
    memset(r, 0, sizeof *r);
    if (!j) return -1;
    const cJSON *st = cJSON_GetObjectItem(j, "status");
    const char *name = cJSON_GetStringValue(st);
    for (int k = SW_OK; name && k <= SW_CRASHED; k++)
        if (strcmp(name, sw_status_name(k)) == 0) r->status = k;
    r->code = (int)cJSON_GetNumberValue(cJSON_GetObjectItem(j, r->status == SW_CRASHED ? "signal" : "exit"));
    r->wall_s = cJSON_GetNumberValue(cJSON_GetObjectItem(j, "wall_s"));
    const char *msg = cJSON_GetStringValue(cJSON_GetObjectItem(j, "message"));
    snprintf(r->msg, sizeof r->msg, "%s", msg ? msg : "");
    cJSON_Delete(j);
    return r->status == SW_PENDING ? -1 : 0;
}

int sw_result_write(const char *pdir, int i, const sw_result *r, fx_err *err)
{
    cJSON *j = cJSON_CreateObject();
    if (!j) return FX_ENOMEM;
    cJSON_AddNumberToObject(j, "index", i);
    cJSON_AddStringToObject(j, "status", sw_status_name(r->status));
    cJSON_AddNumberToObject(j, r->status == SW_CRASHED ? "signal" : "exit", r->code);
    cJSON_AddNumberToObject(j, "wall_s", r->wall_s);
    cJSON_AddStringToObject(j, "message", r->msg);
    char *text = cJSON_Print(j);
    cJSON_Delete(j);
    if (!text) return FX_ENOMEM;
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/result.json", pdir);
    int rc = sw_write_atomic(path, text, strlen(text), err);
    free(text);
    return rc;
}

/* The last non-empty line of a file (the scenario's one-line error). */
static void last_line(const char *path, char *out, size_t n)
{
    out[0] = '\0';
    char *t = sw_read_file(path, NULL);
    if (!t) return;
    size_t end = strlen(t);
    while (end > 0 && (t[end - 1] == '\n' || t[end - 1] == '\r' || t[end - 1] == ' ')) end--;
    size_t start = end;
    while (start > 0 && t[start - 1] != '\n') start--;
    snprintf(out, n, "%.*s", (int)(end - start), t + start);
    free(t);
}

/* cmd.sh: reruns this point alone, by hand, into its own directory. */
static int write_cmd(const char *pdir, char **argv, fx_err *err)
{
    sw_buf b = {0};
    int rc = sw_buf_printf(&b, "#!/bin/sh\n# flexode-sweep: this point alone (sh cmd.sh)\nexec");
    for (char **a = argv; !rc && *a; a++) {
        rc = sw_buf_printf(&b, " '");
        for (const char *c = *a; !rc && *c; c++) rc = *c == '\'' ? sw_buf_printf(&b, "'\\''") : sw_buf_printf(&b, "%c", *c);
        if (!rc) rc = sw_buf_printf(&b, "'");
    }
    if (!rc) rc = sw_buf_printf(&b, "\n");
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/cmd.sh", pdir);
    if (!rc) rc = sw_write_atomic(path, b.s, b.n, err);
    sw_buf_free(&b);
    return rc;
}

/* In the child: files, environment, signal mask, then exec (never returns).
 * $FLEXODE_SWEEP_POINT is the point's index, or "check" for the spec check. */
static void child_exec(const char *pdir, int i, char **argv, const sigset_t *mask)
{
    char path[SW_PATH_MAX], idx[32];
    snprintf(path, sizeof path, "%s/stdout.txt", pdir);
    int out = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    snprintf(path, sizeof path, "%s/stderr.txt", pdir);
    int er = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    int in = open("/dev/null", O_RDONLY);
    if (out < 0 || er < 0 || in < 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(er, 2);
    if (i >= 0) snprintf(idx, sizeof idx, "%d", i);
    else snprintf(idx, sizeof idx, "check");
    setenv("FLEXODE_SWEEP_POINT", idx, 1);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigprocmask(SIG_SETMASK, mask, NULL);
    execv(argv[0], argv);
    fprintf(stderr, "flexode-sweep: cannot run %s: %s\n", argv[0], strerror(errno));
    _exit(127);
}

/* Empties the point's directory, writes cmd.sh, forks the scenario with
 * extra (NULL or NULL-terminated) arguments appended. */
static int point_start(const sw_plan *p, const char *pdir, int i, char *const *extra, const sigset_t *mask,
                       pid_t *pid, fx_err *err)
{
    char **argv = NULL;
    if (sw_rm_rf(pdir) != 0) return fx_errf(err, FX_EIO, "%s: cannot empty: %s", pdir, strerror(errno));
    int rc = sw_mkdir_p(pdir, err);
    if (!rc) rc = sw_plan_argv(p, i, pdir, &argv, err);
    int n = 0, k = 0;
    while (!rc && argv[n]) n++;
    while (!rc && extra && extra[k]) k++;
    char **t = rc ? NULL : realloc(argv, (size_t)(n + k + 1) * sizeof *t);
    if (!rc && !t) rc = FX_ENOMEM;
    if (rc) goto out_argv;
    argv = t;
    for (int a = 0; a <= k && k > 0; a++) argv[n + a] = a < k ? sw_strdup(extra[a]) : NULL;
    if ((rc = write_cmd(pdir, argv, err))) goto out_argv;
    *pid = fork();
    if (*pid == 0) child_exec(pdir, extra ? -1 : i, argv, mask);
    if (*pid < 0) rc = fx_errf(err, FX_EIO, "fork: %s", strerror(errno));
out_argv:
    sw_argv_free(argv);
    return rc;
}

/* From the child's wait status to the point's result. */
static void point_result(const char *pdir, int wstatus, double wall, sw_result *r)
{
    char path[SW_PATH_MAX];
    memset(r, 0, sizeof *r);
    r->wall_s = wall;
    snprintf(path, sizeof path, "%s/stderr.txt", pdir);
    last_line(path, r->msg, sizeof r->msg);
    if (WIFSIGNALED(wstatus)) {
        r->status = SW_CRASHED;
        r->code = WTERMSIG(wstatus);
        if (!r->msg[0]) snprintf(r->msg, sizeof r->msg, "killed by signal %d (%s)", r->code, strsignal(r->code));
        return;
    }
    r->code = WEXITSTATUS(wstatus);
    r->status = r->code == 0 ? SW_OK : SW_FAILED;
    snprintf(path, sizeof path, "%s/summary.json", pdir);
    if (r->status == SW_OK && access(path, R_OK) != 0) {
        r->status = SW_FAILED;
        snprintf(r->msg, sizeof r->msg, "exit 0 but no summary.json");
    }
}

static int point_finish(const char *dir, int i, int wstatus, double wall, sw_result *r, fx_err *err)
{
    char pdir[SW_PATH_MAX];
    sw_point_dir(pdir, sizeof pdir, dir, i);
    point_result(pdir, wstatus, wall, r);
    return sw_result_write(pdir, i, r, err);
}

int sw_point_run_once(const sw_plan *p, int i, const char *pdir, char *const *extra, sw_result *r, fx_err *err)
{
    sigset_t cur;
    pid_t pid;
    int ws;
    sigprocmask(SIG_SETMASK, NULL, &cur);
    double t0 = sw_now();
    int rc = point_start(p, pdir, i, extra, &cur, &pid, err);
    if (rc) return rc;
    while (waitpid(pid, &ws, 0) < 0)
        if (errno != EINTR) return fx_errf(err, FX_EIO, "waitpid: %s", strerror(errno));
    point_result(pdir, ws, sw_now() - t0, r);
    return FX_OK;
}

/* s: how long an interrupted sweep waits for its points to obey SIGTERM */
#define SW_KILL_GRACE 5.0

typedef struct slot {
    pid_t pid;
    int index;
    double t0;
} slot;

typedef struct runner {
    const sw_plan *plan;
    const char *dir;
    const sw_run_opts *o;
    slot *slots;
    int running, done, failed, todo;
    double t0, last_print, t_int; /* t_int: when interrupted */
    int interrupted; /* the signal that stopped us, or 0 */
} runner;

static void progress(runner *r, int final)
{
    double now = sw_now();
    if (r->o->quiet || (!final && now - r->last_print < 1.0)) return;
    r->last_print = now;
    double rate = r->done / (now - r->t0 > 1e-9 ? now - r->t0 : 1e-9);
    fprintf(stderr, "flexode-sweep: %d/%d points done, %d failed, %.2f points/s", r->done, r->todo, r->failed, rate);
    if (!final && rate > 0) fprintf(stderr, ", about %.0f s left", (r->todo - r->done) / rate);
    fprintf(stderr, "\n");
}

/* Reaps every exited child; writes markers unless we are being interrupted. */
static int reap(runner *r, fx_err *err)
{
    int ws;
    pid_t pid;
    while ((pid = waitpid(-1, &ws, WNOHANG)) > 0) {
        int k = 0;
        while (k < r->o->jobs && r->slots[k].pid != pid) k++;
        if (k == r->o->jobs) continue;
        slot s = r->slots[k];
        r->slots[k].pid = 0;
        r->running--;
        if (r->interrupted && !(WIFEXITED(ws) && WEXITSTATUS(ws) == 0)) continue;
        sw_result res;
        int rc = point_finish(r->dir, s.index, ws, sw_now() - s.t0, &res, err);
        if (rc) return rc;
        r->done++;
        if (res.status != SW_OK) {
            r->failed++;
            if (!r->o->quiet)
                fprintf(stderr, "flexode-sweep: point %06d %s (%s %d): %s\n", s.index, sw_status_name(res.status),
                        res.status == SW_CRASHED ? "signal" : "exit", res.code, res.msg);
        }
        progress(r, 0);
    }
    return FX_OK;
}

static void stop_children(runner *r, int sig)
{
    for (int k = 0; k < r->o->jobs; k++)
        if (r->slots[k].pid > 0) kill(r->slots[k].pid, sig);
}

int sw_count_done(const char *dir, int first, int last, unsigned char *seen, int npoints)
{
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/points", dir);
    DIR *d = opendir(path);
    struct dirent *e;
    int n = 0;
    while (d && (e = readdir(d))) {
        char *end;
        if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
        long i = strtol(e->d_name, &end, 10);
        if (*end || i < 0 || i > INT_MAX) continue;
        if (seen && i < npoints) seen[i / 8] |= (unsigned char)(1u << (i % 8));
        if (i < first || i >= last) continue;
        snprintf(path, sizeof path, "%s/points/%s/result.json", dir, e->d_name);
        n += access(path, F_OK) == 0;
    }
    if (d) closedir(d);
    return n;
}

/* Starts points until every slot is busy or none is left. */
static int fill_slots(runner *r, int *next, const sigset_t *old, fx_err *err)
{
    while (!r->interrupted && r->running < r->o->jobs && *next < r->o->last) {
        int i = (*next)++;
        char pdir[SW_PATH_MAX];
        sw_result res;
        sw_point_dir(pdir, sizeof pdir, r->dir, i);
        if (sw_result_read(pdir, &res) == 0) continue; /* done before: resume skips it */
        int k = 0;
        while (r->slots[k].pid > 0) k++;
        int rc = point_start(r->plan, pdir, i, NULL, old, &r->slots[k].pid, err);
        if (rc) return rc;
        r->slots[k].index = i;
        r->slots[k].t0 = sw_now();
        r->running++;
    }
    return FX_OK;
}

static int run_loop(runner *r, const sigset_t *set, const sigset_t *old, fx_err *err)
{
    int next = r->o->first, rc = FX_OK;
    const struct timespec tick = {1, 0};
    while (rc == FX_OK) {
        rc = fill_slots(r, &next, old, err);
        if (rc || r->running == 0) break;
        siginfo_t info;
        int sig = sigtimedwait(set, &info, &tick);
        if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP) {
            if (!r->o->quiet && !r->interrupted)
                fprintf(stderr, "flexode-sweep: interrupted (%s); stopping %d running points\n", strsignal(sig), r->running);
            if (!r->interrupted) r->t_int = sw_now();
            r->interrupted = sig;
            stop_children(r, SIGTERM);
        }
        if (r->interrupted && sw_now() - r->t_int > SW_KILL_GRACE) stop_children(r, SIGKILL);
        rc = reap(r, err);
        if (sig < 0 && errno == EAGAIN && !r->interrupted) progress(r, 0);
    }
    if (rc) { /* our own failure: do not leave orphans running */
        stop_children(r, SIGTERM);
        while (r->running > 0 && wait(NULL) > 0) r->running--;
    }
    return rc;
}

int sw_run_local(const sw_plan *p, const char *dir, const sw_run_opts *o, fx_err *err)
{
    runner r = {.plan = p, .dir = dir, .o = o};
    r.slots = calloc((size_t)o->jobs, sizeof *r.slots);
    if (!r.slots) return FX_ENOMEM;
    r.todo = o->last - o->first - sw_count_done(dir, o->first, o->last, NULL, 0);
    r.t0 = r.last_print = sw_now();
    if (!o->quiet)
        fprintf(stderr, "flexode-sweep: %d points to run (%d already done), %d at a time\n", r.todo,
                o->last - o->first - r.todo, o->jobs);
    sigset_t set, old;
    sigemptyset(&set);
    sigaddset(&set, SIGCHLD);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    sigprocmask(SIG_BLOCK, &set, &old);
    int rc = run_loop(&r, &set, &old, err);
    sigprocmask(SIG_SETMASK, &old, NULL);
    free(r.slots);
    if (!rc) progress(&r, 1);
    if (!rc && r.interrupted) return 128 + r.interrupted;
    return rc;
}
