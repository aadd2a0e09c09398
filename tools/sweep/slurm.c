/* tools/sweep/slurm.c — the Slurm backend: one job array, one array task per
 * chunk of points. Each task runs `flexode-sweep --task DIR ID --chunk K`,
 * which runs the not-done points ID*K .. ID*K+K-1 of DIR/plan.tsv exactly as
 * the local backend does (same markers), so resubmitting after a failure, or
 * finishing a sweep locally, only runs what is missing. DIR must be on a file
 * system that the compute nodes share (it is, on a single node). */
#include "sweep.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Runs argv, its stdout and stderr into out (n bytes, NUL-terminated); returns the wait status or -1. */
static int run_capture(char *const argv[], char *out, size_t n)
{
    int fd[2];
    if (pipe(fd) != 0) return -1;
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        dup2(fd[1], 1);
        dup2(fd[1], 2);
        close(fd[0]);
        close(fd[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "flexode-sweep: cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fd[1]);
    size_t len = 0;
    ssize_t r;
    while ((r = read(fd[0], out + len, n - 1 - len)) > 0 || (r < 0 && errno == EINTR))
        if (r > 0) len += (size_t)r;
    out[len] = '\0';
    close(fd[0]);
    int ws;
    while (waitpid(pid, &ws, 0) < 0)
        if (errno != EINTR) return -1;
    return ws;
}

/* Quotes for sh: 'it'\''s' */
static int sh_quote(sw_buf *b, const char *s)
{
    int rc = sw_buf_printf(b, "'");
    for (const char *c = s; !rc && *c; c++) rc = *c == '\'' ? sw_buf_printf(b, "'\\''") : sw_buf_printf(b, "%c", *c);
    return rc ? rc : sw_buf_printf(b, "'");
}

static int write_script(const char *path, const sw_plan *p, const char *dir, const char *self,
                        const sw_slurm_opts *o, fx_err *err)
{
    int ntask = (p->npoints + o->chunk - 1) / o->chunk;
    sw_buf b = {0};
    int rc = sw_buf_printf(&b, "#!/bin/sh\n# flexode-sweep: %d points in %d array tasks of up to %d points\n"
                               "#SBATCH --job-name=flexode-sweep\n#SBATCH --array=0-%d\n"
                               "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n",
                           p->npoints, ntask, o->chunk, ntask - 1);
    if (!rc && o->time) rc = sw_buf_printf(&b, "#SBATCH --time=%s\n", o->time);
    if (!rc && o->partition) rc = sw_buf_printf(&b, "#SBATCH --partition=%s\n", o->partition);
    if (!rc) rc = sw_buf_printf(&b, "#SBATCH --output=%s/slurm/task_%%a.out\n#SBATCH --chdir=%s\nexec ", dir, dir);
    if (!rc) rc = sh_quote(&b, self);
    if (!rc) rc = sw_buf_printf(&b, " --task ");
    if (!rc) rc = sh_quote(&b, dir);
    if (!rc) rc = sw_buf_printf(&b, " \"$SLURM_ARRAY_TASK_ID\" --chunk %d\n", o->chunk);
    if (!rc) rc = sw_write_atomic(path, b.s, b.n, err);
    sw_buf_free(&b);
    return rc;
}

static int count_done(const sw_plan *p, const char *dir)
{
    return sw_count_done(dir, 0, p->npoints, NULL, 0);
}

/* Polls squeue until the job has left the queue; progress from the markers.
 * (sbatch --wait polls too, but only every few seconds and says nothing.) */
static int wait_job(const char *jobid, const sw_plan *p, const char *dir, int quiet, fx_err *err)
{
    char *argv[] = {"squeue", "-h", "-j", (char *)jobid, "-o", "%i %t", NULL};
    char out[8192];
    double last = sw_now();
    for (int errors = 0;;) {
        int ws = run_capture(argv, out, sizeof out);
        int ok = ws >= 0 && WIFEXITED(ws) && WEXITSTATUS(ws) == 0;
        if ((ok && !out[0]) || strstr(out, "Invalid job id")) break; /* ended (and maybe purged) */
        if (!ok && ++errors > 30)
            return fx_errf(err, FX_EIO, "--slurm: squeue -j %s keeps failing: %s", jobid, out);
        if (!quiet && sw_now() - last >= 5.0) {
            last = sw_now();
            fprintf(stderr, "flexode-sweep: job %s: %d/%d points done\n", jobid, count_done(p, dir), p->npoints);
        }
        struct timespec ts = {0, 500000000};
        nanosleep(&ts, NULL);
    }
    int done = count_done(p, dir);
    if (done == p->npoints) return FX_OK;
    if (!quiet)
        fprintf(stderr, "flexode-sweep: job %s ended with %d of %d points not done (see %s/slurm/task_*.out); "
                "rerun the same command to run only those\n", jobid, p->npoints - done, p->npoints, dir);
    return 1;
}

int sw_slurm_submit(const sw_plan *p, const char *dir, const char *self, const sw_slurm_opts *o, fx_err *err)
{
    char sdir[SW_PATH_MAX], script[SW_PATH_MAX], out[4096];
    snprintf(sdir, sizeof sdir, "%s/slurm", dir);
    sw_join(script, sizeof script, sdir, "sweep.sbatch");
    int rc = sw_mkdir_p(sdir, err);
    if (!rc) rc = write_script(script, p, dir, self, o, err);
    if (rc) return rc;
    char *argv[] = {"sbatch", "--parsable", script, NULL};
    if (!o->quiet)
        fprintf(stderr, "flexode-sweep: submitting %s (%d points, chunks of %d)\n", script, p->npoints, o->chunk);
    double t0 = sw_now();
    int ws = run_capture(argv, out, sizeof out);
    if (ws < 0 || !WIFEXITED(ws) || WEXITSTATUS(ws) == 127)
        return fx_errf(err, FX_EINPUT, "--slurm: cannot run sbatch (is Slurm installed and on PATH?)");
    out[strcspn(out, "\n")] = '\0';
    if (WEXITSTATUS(ws) != 0 || !out[0] || out[strspn(out, "0123456789;")] != '\0')
        return fx_errf(err, FX_EIO, "--slurm: sbatch %s: exit %d: %s", script, WEXITSTATUS(ws), out);
    out[strcspn(out, ";")] = '\0'; /* --parsable: "jobid[;cluster]" */
    char jpath[SW_PATH_MAX];
    sw_join(jpath, sizeof jpath, sdir, "jobid");
    sw_buf b = {0};
    if (sw_buf_printf(&b, "%s\n", out) == FX_OK) rc = sw_write_atomic(jpath, b.s, b.n, err);
    sw_buf_free(&b);
    if (!o->quiet)
        fprintf(stderr, "flexode-sweep: submitted job %s%s\n", out,
                o->wait ? "; waiting for it (Ctrl-C stops waiting, not the job)" : "");
    if (!rc && !o->wait && !o->quiet)
        fprintf(stderr, "flexode-sweep: when it has ended: flexode-sweep %s --collect\n", dir);
    if (rc || !o->wait) return rc;
    rc = wait_job(out, p, dir, o->quiet, err);
    if (!o->quiet && rc >= 0) fprintf(stderr, "flexode-sweep: job %s ended after %.1f s\n", out, sw_now() - t0);
    return rc;
}
