/* tests/fuzz/fuzz_scene.c — libFuzzer harness for the scene reader
 * (engine/scene_file.c, engine/scene.c): the input as a libconfig scene file
 * (fx_scene_load, then fx_scene_validate), and the same bytes as --set
 * PATH=VALUE lines (fx_scene_assign, one per line) on a scene with one element
 * of each kind. Oracles beyond "no crash, no sanitizer report":
 *  - every error is FX_EINPUT with a one-line message (fx_errf escapes
 *    control characters);
 *  - a scene that loads and validates is written (the run.cfg of
 *    flexode-run), read back, validated and written again: the two files are
 *    byte-identical (the promise of engine/scene_file.c and docs/scenes.md:
 *    read -> write -> read -> write gives the same bytes). */
#include "fuzz_util.h"
#include "scene.h"

static void one_line(const fx_err *e)
{
    FUZZ_CHECK(e->msg[0] != 0);
    for (const char *p = e->msg; *p; p++) FUZZ_CHECK((unsigned char)*p >= 0x20 && *p != 0x7f);
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) abort();
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)len + 1);
    if (!b || fread(b, 1, (size_t)len, f) != (size_t)len) abort();
    fclose(f);
    *n = (size_t)len;
    return b;
}

static fx_scene a, b; /* 60 kB each: static, not on the fuzzer's stack */

static void file_part(const uint8_t *data, size_t n)
{
    fx_err err = {{0}};
    fx_scene_init(&a);
    const char *path = fuzz_file(data, n, ".cfg");
    int rc = fx_scene_load(&a, path, &err);
    if (!rc) rc = fx_scene_validate(&a, &err);
    if (rc) {
        FUZZ_CHECK(rc == FX_EINPUT);
        one_line(&err);
        return;
    }
    char out1[160], out2[160];
    snprintf(out1, sizeof out1, "%s.1", path);
    snprintf(out2, sizeof out2, "%s.2", path);
    if (fx_scene_write(&a, out1, "# fuzz\n", &err)) abort();
    fx_scene_init(&b);
    rc = fx_scene_load(&b, out1, &err);
    if (rc) fprintf(stderr, "run.cfg does not load back: %s\n", err.msg);
    FUZZ_CHECK(rc == FX_OK && "run.cfg written from a valid scene must load back");
    rc = fx_scene_validate(&b, &err);
    if (rc) fprintf(stderr, "run.cfg does not validate: %s\n", err.msg);
    FUZZ_CHECK(rc == FX_OK && "run.cfg written from a valid scene must validate");
    if (fx_scene_write(&b, out2, "# fuzz\n", &err)) abort();
    size_t n1, n2;
    char *t1 = slurp(out1, &n1), *t2 = slurp(out2, &n2);
    FUZZ_CHECK(n1 == n2 && !memcmp(t1, t2, n1) && "read -> write -> read -> write must give the same bytes");
    free(t1);
    free(t2);
    remove(out1);
    remove(out2);
}

/* The bytes as --set lines on a scene with one element of each kind. */
static void set_part(const uint8_t *data, size_t n)
{
    fx_err err = {{0}};
    fx_scene_init(&a);
    static const char *const elems[][2] = {{"bodies", "debris"}, {"bodies", "tug"}, {"appendages", "p"},
                                           {"tethers", "main"}, {"thrusters", "push"}};
    for (size_t i = 0; i < sizeof elems / sizeof elems[0]; i++)
        if (!fx_scene_add(&a, elems[i][0], elems[i][1], &err)) abort();
    char *s = fuzz_str(data, n);
    int rc = FX_OK, lines = 0;
    for (char *line = s, *next; line && !rc && lines < 16; line = next, lines++) {
        next = strchr(line, '\n');
        if (next) *next++ = 0;
        rc = fx_scene_assign(&a, line, &err);
    }
    if (!rc) rc = fx_scene_validate(&a, &err);
    if (rc) {
        FUZZ_CHECK(rc == FX_EINPUT);
        one_line(&err);
    }
    free(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n > 65536) return 0; /* the seeds are < 4 kB; longer inputs only slow the search */
    file_part(data, n);
    set_part(data, n);
    return 0;
}
