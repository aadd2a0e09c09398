/* tests/fuzz/fuzz_spec.c — libFuzzer harness for flexode-sweep's spec parser
 * (tools/sweep/spec.c): sw_spec_load on the input as a spec file, without
 * the executable check. A spec that loads has its failure criterion parsed
 * again (it must parse) and, when the grid is small, its plan built (it must
 * have the points the spec's axes promise). An error is one line. */
#include "fuzz_util.h"
#include "sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    sw_spec s;
    fx_err err = {{0}};
    const char *path = fuzz_file(data, n, ".cfg");
    int rc = sw_spec_load(&s, path, NULL, 0, &err);
    if (rc) {
        for (const char *p = err.msg; *p; p++) FUZZ_CHECK((unsigned char)*p >= 0x20 && *p != 0x7f);
        return 0;
    }
    if (s.fail_if[0]) {
        sw_expr *e = NULL;
        rc = sw_expr_parse(&e, s.fail_if, &err);
        FUZZ_CHECK(rc == FX_OK && "a loaded spec's fail_if parses");
        sw_expr_free(e);
    }
    long pts = 1;
    for (int i = 0; i < s.naxes && pts <= 4096; i++) pts *= s.axes[i].n;
    if (s.nmc && pts <= 4096) pts *= s.draws;
    if (pts <= 4096) {
        sw_plan p;
        if (sw_plan_build(&p, &s, &err) == FX_OK) {
            FUZZ_CHECK(p.npoints == pts);
            sw_plan_free(&p);
        }
    }
    sw_spec_free(&s);
    return 0;
}
