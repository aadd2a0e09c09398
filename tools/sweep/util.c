/* tools/sweep/util.c — files, numbers and buffers for flexode-sweep. */
#define _XOPEN_SOURCE 700
#include "sweep.h"

#include "numfmt.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <ftw.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

char *sw_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

int sw_mkdir_p(const char *path, fx_err *err)
{
    char tmp[SW_PATH_MAX];
    if (snprintf(tmp, sizeof tmp, "%s", path) >= (int)sizeof tmp)
        return fx_errf(err, FX_EINPUT, "%s: path too long", path);
    for (char *p = tmp + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
            return fx_errf(err, FX_EIO, "%s: cannot create directory: %s", tmp, strerror(errno));
        *p = '/';
    }
    if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
        return fx_errf(err, FX_EIO, "%s: cannot create directory: %s", tmp, strerror(errno));
    return FX_OK;
}

static int rm_one(const char *p, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st; (void)flag; (void)ftw;
    return remove(p);
}

int sw_rm_rf(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
    return nftw(path, rm_one, 16, FTW_DEPTH | FTW_PHYS);
}

int sw_write_atomic(const char *path, const char *data, size_t n, fx_err *err)
{
    char tmp[SW_PATH_MAX];
    if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid()) >= (int)sizeof tmp)
        return fx_errf(err, FX_EIO, "%s: path too long", path);
    FILE *f = fopen(tmp, "wb");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    int bad = fwrite(data, 1, n, f) != n;
    bad |= fflush(f) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return fx_errf(err, FX_EIO, "%s: cannot write: %s", path, strerror(e));
    }
    return FX_OK;
}

char *sw_read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, len = 0;
    char *s = malloc(cap);
    while (s) {
        len += fread(s + len, 1, cap - len - 1, f);
        if (len < cap - 1) break;
        char *t = realloc(s, cap *= 2);
        if (!t) { free(s); s = NULL; }
        else s = t;
    }
    int bad = ferror(f);
    fclose(f);
    if (!s || bad) { free(s); return NULL; }
    s[len] = '\0';
    if (n) *n = len;
    return s;
}

/* Significant digits of fx_fmt_double's text: from the first digit that
 * is not 0 to the last (its shortest digits have no trailing zero; zeros
 * before a point, as in 37711262254957720, are the layout's). */
static int sig_digits(const char *s)
{
    int n = 0, last = 0;
    for (; *s && *s != 'e'; s++) {
        if (*s < '0' || *s > '9' || (n == 0 && *s == '0')) continue;
        n++;
        if (*s != '0') last = n;
    }
    return last;
}

/* The rule: the first p = 6, 7, ..., 17 whose %.*g reads back as v. Each
 * try is a printf and a strtod (about 1 us), and a Monte Carlo plan formats
 * every draw, so the answer is found at once where it can be: for a normal
 * v in numfmt's exact range that is not a power of two, the interval of
 * decimals reading back as v is symmetric about v, so a p that reads back
 * makes every larger one read back (the nearest (p+1)-digit decimal is no
 * farther than the nearest p-digit one), and the smallest such p is the
 * digit count of fx_fmt_double's shortest text (engine/numfmt.h: it
 * searches down from 17 to the first failure, and its last success has no
 * trailing zero). So p = max(6, that count); the loop stays for the rest,
 * and as the fallback should the round trip ever fail.
 * test_sweep_unit compares it with the loop on 2.4e5 doubles (1.2e7 once
 * by hand, 0 differ). */
void sw_fmt_double(char *out, size_t n, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff);
    double a = fabs(v);
    if (be != 0 && (bits & ((1ull << 52) - 1)) != 0 && a > 1e-11 && a < 1e17) {
        char s[FX_NUMFMT_MAX];
        fx_fmt_double(s, v);
        int p = sig_digits(s);
        snprintf(out, n, "%.*g", p < 6 ? 6 : p, v);
        if (strtod(out, NULL) == v) return;
    }
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(out, n, "%.*g", prec, v);
        if (strtod(out, NULL) == v || v != v) return;
    }
}

int sw_apply_tmpl(char *out, size_t n, const char *tmpl, const char *val)
{
    const char *at = tmpl[0] ? strstr(tmpl, "{}") : NULL;
    int w;
    if (!at) w = snprintf(out, n, "%s", val);
    else w = snprintf(out, n, "%.*s%s%s", (int)(at - tmpl), tmpl, val, at + 2);
    return w < 0 || (size_t)w >= n ? -1 : 0;
}

int sw_join(char *out, size_t n, const char *dir, const char *name)
{
    int w = snprintf(out, n, "%s/%s", dir, name);
    return w < 0 || (size_t)w >= n ? -1 : 0;
}

double sw_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sw_buf_printf(sw_buf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = b->cap - b->n;
        int w = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? room : 0, fmt, ap);
        va_end(ap);
        if (w < 0) return FX_ENOMEM;
        if (b->s && (size_t)w < room) { b->n += (size_t)w; return FX_OK; }
        size_t cap = b->cap ? b->cap : 1024;
        while (cap < b->n + (size_t)w + 1) cap *= 2;
        char *t = realloc(b->s, cap);
        if (!t) return FX_ENOMEM;
        b->s = t;
        b->cap = cap;
    }
}

void sw_buf_free(sw_buf *b)
{
    free(b->s);
    b->s = NULL;
    b->n = b->cap = 0;
}

int sw_buf_csv(sw_buf *b, const char *v)
{
    if (!strpbrk(v, ",\"\n\r")) return sw_buf_printf(b, "%s", v);
    int rc = sw_buf_printf(b, "\"");
    for (const char *c = v; *c && rc == FX_OK; c++)
        rc = *c == '"' ? sw_buf_printf(b, "\"\"") : sw_buf_printf(b, "%c", *c);
    return rc ? rc : sw_buf_printf(b, "\"");
}
