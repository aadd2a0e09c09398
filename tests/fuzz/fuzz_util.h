/* tests/fuzz/fuzz_util.h — what the harnesses share: the input as a file
 * (the parsers under test read paths) in /dev/shm, one per process. */
#ifndef FX_FUZZ_UTIL_H
#define FX_FUZZ_UTIL_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static inline const char *fuzz_file(const uint8_t *data, size_t n, const char *ext)
{
    static char path[128];
    const char *d = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(path, sizeof path, "%s/flexode-fuzz-%ld%s", d, (long)getpid(), ext);
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    if (n && fwrite(data, 1, n, f) != n) abort();
    if (fclose(f) != 0) abort();
    return path;
}

/* An oracle that holds in every build type (assert vanishes under NDEBUG). */
#define FUZZ_CHECK(c)                                                                   \
    do {                                                                                \
        if (!(c)) {                                                                     \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #c);       \
            abort();                                                                    \
        }                                                                               \
    } while (0)

/* The input as a NUL-terminated string (caller frees). */
static inline char *fuzz_str(const uint8_t *data, size_t n)
{
    char *s = malloc(n + 1);
    if (!s) abort();
    memcpy(s, data, n);
    s[n] = 0;
    return s;
}

#endif
