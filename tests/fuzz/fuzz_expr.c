/* tests/fuzz/fuzz_expr.c — libFuzzer harness for fail_if expressions
 * (tools/sweep/expr.c): sw_expr_parse on the input, then sw_expr_eval against
 * a fixed summary (numbers, null, arrays, a nested object). Evaluation must
 * give 0, 1 or the "unknown" value the header documents; errors are one line. */
#include <cjson/cJSON.h>

#include "fuzz_util.h"
#include "sweep.h"

static const char SUMMARY[] =
    "{\"status\":\"ok\",\"max_abs_q\":0.0123,\"panel_break_t\":[48.26,null],\"tension_max\":34.5,"
    "\"a.b\":1,\"a\":{\"b\":2,\"c\":[1,2,3]},\"inf_like\":1e308,\"neg\":-5}";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    static cJSON *sum;
    if (!sum) sum = cJSON_Parse(SUMMARY);
    char *s = fuzz_str(data, n);
    sw_expr *e = NULL;
    fx_err err = {{0}};
    int rc = sw_expr_parse(&e, s, &err);
    if (rc == FX_OK) {
        int v = sw_expr_eval(e, sum);
        FUZZ_CHECK(v >= -1 && v <= 1);
        const char *name;
        double level;
        (void)sw_expr_threshold(e, &name, &level);
        sw_expr_free(e);
    } else {
        for (const char *p = err.msg; *p; p++) FUZZ_CHECK((unsigned char)*p >= 0x20 && *p != 0x7f);
    }
    free(s);
    return 0;
}
