/* tests/fuzz/fuzz_config.c — libFuzzer harness for the configuration parser
 * (engine/config.c) with the tow's real key table: fx_config_load on the input
 * as a libconfig file, and fx_config_assign on it as one --set key=value.
 * Oracle beyond "no crash, no sanitizer report": a file that loads must give a
 * one-line message-free success, and its run.cfg (fx_config_write) must load
 * back to the same values (what --config run.cfg promises). An error message
 * must be one line (no control characters: fx_errf escapes them). */
#include "config.h"
#include "fuzz_util.h"
#include "tow.h"

static void one_line(const fx_err *e)
{
    for (const char *p = e->msg; *p; p++) FUZZ_CHECK((unsigned char)*p >= 0x20 && *p != 0x7f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    fx_config a, b;
    fx_err err = {{0}};
    if (fx_config_init(&a, fx_tow_keys, &err)) abort();
    const char *path = fuzz_file(data, n, ".cfg");
    int rc = fx_config_load(&a, path, NULL, &err);
    if (rc) {
        FUZZ_CHECK(rc == FX_EINPUT);
        one_line(&err);
    } else {
        char out[160];
        snprintf(out, sizeof out, "%s.out", path);
        if (fx_config_write(&a, out, "# fuzz\n", &err)) abort();
        if (fx_config_init(&b, fx_tow_keys, &err)) abort();
        rc = fx_config_load(&b, out, NULL, &err);
        FUZZ_CHECK(rc == FX_OK && "run.cfg written from a valid config must load back");
        for (int i = 0; i < a.n; i++) {
            FUZZ_CHECK(!memcmp(a.vals[i].v, b.vals[i].v, sizeof a.vals[i].v) && "run.cfg must reproduce every number");
            FUZZ_CHECK(!strcmp(a.vals[i].s, b.vals[i].s));
        }
        fx_config_free(&b);
        remove(out);
    }
    fx_config_free(&a);
    /* the same bytes as --set KEY=VALUE */
    if (fx_config_init(&a, fx_tow_keys, &err)) abort();
    char *s = fuzz_str(data, n);
    rc = fx_config_assign(&a, s, "set", &err);
    if (rc) one_line(&err);
    free(s);
    fx_config_free(&a);
    return 0;
}
