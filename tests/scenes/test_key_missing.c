/* tests/scenes/test_key_missing.c — a key lookup that no table has stops the
 * program in every build type (engine/config.c get(): an assert alone would
 * vanish under NDEBUG and read vals[-1]). A child process reads a key the
 * tow's table does not have and must die of SIGABRT naming the key; a key the
 * table has reads its default (the negative control: the lookup itself works).
 * This test is built in the default RelWithDebInfo build, where NDEBUG is set. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "tow.h"

static int child_reads(const char *key, int pipefd)
{
    dup2(pipefd, 2);
    fx_config cfg;
    fx_err err;
    if (fx_config_init(&cfg, fx_tow_keys, &err)) _exit(3);
    volatile double v = fx_cfg_d(&cfg, key);
    _exit(v == 15586.0 ? 0 : 4);
}

static int run_child(const char *key, int *sig, char *msg, size_t n)
{
    int fd[2];
    if (pipe(fd)) return -1;
    pid_t p = fork();
    if (p == 0) { close(fd[0]); child_reads(key, fd[1]); }
    close(fd[1]);
    ssize_t k = read(fd[0], msg, n - 1);
    msg[k > 0 ? k : 0] = 0;
    close(fd[0]);
    int st;
    waitpid(p, &st, 0);
    *sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int main(void)
{
    char msg[256];
    int sig, rc = run_child("tether.stiffness", &sig, msg, sizeof msg);
    CHECK(sig == SIGABRT, "a key in no table aborts (signal %d, exit %d)", sig, rc);
    CHECK(strstr(msg, "tether.stiffness") && strstr(msg, "no parameter table"), "the message names the key: %s", msg);
    rc = run_child("tether.ct", &sig, msg, sizeof msg);
    CHECK(sig == 0 && rc == 0, "negative control: tether.ct reads its default 15586 (signal %d, exit %d)", sig, rc);
#ifdef NDEBUG
    printf("built with NDEBUG: the check does not rest on assert\n");
#endif
    return fx_check_report();
}
