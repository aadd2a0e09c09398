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
#include <unistd.h>

/* Runs argv, its stdout into out (n bytes, NUL-terminated); returns the wait status or -1. */
static int run_capture(char *const argv[], char *out, size_t n)
{
    int fd[2];
    if (pipe(fd) != 0) return -1;
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        dup2(fd[1], 1);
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

int sw_slurm_submit(const sw_plan *p, const char *dir, const char *self, const sw_slurm_opts *o, fx_err *err)
{
    char sdir[SW_PATH_MAX], script[SW_PATH_MAX], out[4096];
    snprintf(sdir, sizeof sdir, "%s/slurm", dir);
    sw_join(script, sizeof script, sdir, "sweep.sbatch");
    int rc = sw_mkdir_p(sdir, err);
    if (!rc) rc = write_script(script, p, dir, self, o, err);
    if (rc) return rc;
    char *argv[] = {"sbatch", "--parsable", o->wait ? "--wait" : "--quiet", script, NULL};
    if (!o->quiet)
        fprintf(stderr, "flexode-sweep: submitting %s (%d points, chunks of %d)%s\n", script, p->npoints, o->chunk,
                o->wait ? "; waiting for the job array" : "");
    double t0 = sw_now();
    int ws = run_capture(argv, out, sizeof out);
    out[strcspn(out, ";\n")] = '\0'; /* --parsable: "jobid[;cluster]" */
    if (ws < 0 || !WIFEXITED(ws) || WEXITSTATUS(ws) == 127)
        return fx_errf(err, FX_EINPUT, "--slurm: cannot run sbatch (is Slurm installed and on PATH?)");
    if (!out[0])
        return fx_errf(err, FX_EIO, "--slurm: sbatch %s failed (exit %d); see its message above", script, WEXITSTATUS(ws));
    char jpath[SW_PATH_MAX];
    sw_join(jpath, sizeof jpath, sdir, "jobid");
    sw_buf b = {0};
    if (sw_buf_printf(&b, "%s\n", out) == FX_OK) rc = sw_write_atomic(jpath, b.s, b.n, err);
    sw_buf_free(&b);
    if (!o->quiet && o->wait)
        fprintf(stderr, "flexode-sweep: job %s ended after %.1f s (sbatch exit %d)\n", out, sw_now() - t0,
                WEXITSTATUS(ws));
    if (!o->quiet && !o->wait)
        fprintf(stderr, "flexode-sweep: submitted job %s; when it has ended: flexode-sweep %s --collect\n", out, dir);
    return rc;
}
