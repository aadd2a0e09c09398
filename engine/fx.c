/* engine/fx.c — the error buffer and the stop-on-signal flag. */
#define _POSIX_C_SOURCE 200809L
#include "fx.h"

#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Escapes control characters of src into dst (NUL-terminated, at most n bytes
 * including the NUL); returns the escaped length it needed. */
static size_t escape(char *dst, size_t n, const char *src)
{
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)src; *p; p++) {
        char one[8];
        if (*p == '\n') snprintf(one, sizeof one, "\\n");
        else if (*p == '\r') snprintf(one, sizeof one, "\\r");
        else if (*p == '\t') snprintf(one, sizeof one, "\\t");
        else if (*p < 0x20 || *p == 0x7f) snprintf(one, sizeof one, "\\x%02x", *p);
        else { one[0] = (char)*p; one[1] = 0; }
        for (const char *o = one; *o; o++, k++)
            if (k + 1 < n) dst[k] = *o;
    }
    if (n) dst[k < n ? k : n - 1] = 0;
    return k;
}

static char alias_from[1200], alias_to[1200];

void fx_err_alias(const char *from, const char *to)
{
    snprintf(alias_from, sizeof alias_from, "%s", from ? from : "");
    snprintf(alias_to, sizeof alias_to, "%s", to ? to : "");
}

/* The first occurrence of alias_from in s replaced by alias_to, in place (s has n bytes). */
static void apply_alias(char *s, size_t n)
{
    size_t lf = strlen(alias_from), lt = strlen(alias_to);
    char *p = lf ? strstr(s, alias_from) : NULL;
    if (!p) return;
    size_t rest = strlen(p + lf);
    if ((size_t)(p - s) + lt + rest + 1 > n) return;
    memmove(p + lt, p + lf, rest + 1);
    memcpy(p, alias_to, lt);
}

int fx_errf(fx_err *e, int code, const char *fmt, ...)
{
    if (!e) return code;
    va_list ap;
    va_start(ap, fmt);
    char small[sizeof e->msg];
    int len = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    char *raw = small;
    if (len >= (int)sizeof small && (raw = malloc((size_t)len + 1))) {
        va_start(ap, fmt);
        vsnprintf(raw, (size_t)len + 1, fmt, ap);
        va_end(ap);
    }
    if (!raw) raw = small; /* out of memory: the head only */
    size_t need = escape(NULL, 0, raw);
    char *esc = need < sizeof e->msg ? NULL : malloc(need + 1);
    if (!esc) {
        escape(e->msg, sizeof e->msg, raw);
    } else {
        /* keep the head (what is wrong) and the tail (why); cut the middle */
        escape(esc, need + 1, raw);
        const size_t head = 200, tail = 240;
        char mid[48];
        snprintf(mid, sizeof mid, " [... %zu bytes cut] ", need - head - tail);
        snprintf(e->msg, sizeof e->msg, "%.*s%s%s", (int)head, esc, mid, esc + need - tail);
        free(esc);
    }
    if (raw != small) free(raw);
    apply_alias(e->msg, sizeof e->msg);
    return code;
}

static volatile sig_atomic_t caught;

static void on_signal(int sig)
{
    if (!caught) caught = sig;
}

void fx_signals_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int fx_signal_caught(void) { return caught; }

int fx_exit_status(int code)
{
    if (code == FX_OK) return 0;
    if (code == FX_EINPUT) return 2;
    if (code == FX_EINTR) return 128 + (caught ? caught : 15);
    return 1;
}
