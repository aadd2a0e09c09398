/* tests/fuzz/fuzz_spec.c — libFuzzer harness for flexode-sweep's spec parser
 * (tools/sweep/spec.c): sw_spec_load on the input as a spec file, without
 * the executable check. A spec that loads has its failure criterion parsed
 * again (it must parse) and, when the grid is small, its plan built (it must
 * have the points the spec's axes promise), written to plan.tsv and read
 * back: every point's values the same, and writing the read plan again is
 * accepted as the same sweep (what resume relies on). An error is one line.
 * Specs asking for more than 4096 values on an axis or draws are skipped: the
 * spec loader holds every axis value in memory (128 bytes each), so their cost
 * is allocation, not parsing (the plan itself streams its points from the
 * axes, docs/sweep.md "Large grids"). The same bytes are also read as a
 * plan.tsv (plan_file below). */
#include <libconfig.h>
#include <sys/stat.h>
#include "fuzz_util.h"
#include "config.h"
#include "sweep.h"

/* Any setting "n" or "draws" above 4096, anywhere. */
static int too_big(const config_setting_t *g)
{
    for (int i = 0; g && i < config_setting_length(g); i++) {
        const config_setting_t *c = config_setting_get_elem(g, (unsigned)i);
        const char *name = config_setting_name(c);
        int t = config_setting_type(c);
        if (name && (!strcmp(name, "n") || !strcmp(name, "draws")) &&
            (((t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64) && config_setting_get_int64(c) > 4096) ||
             (t == CONFIG_TYPE_FLOAT && !(config_setting_get_float(c) <= 4096))))
            return 1;
        if ((config_setting_is_group(c) || config_setting_is_list(c)) && too_big(c)) return 1;
    }
    return 0;
}

static char dir[128];

static void plan_dir(void)
{
    if (dir[0]) return;
    snprintf(dir, sizeof dir, "%s/flexode-fuzz-plan-%ld", access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp",
             (long)getpid());
    mkdir(dir, 0777);
}

/* The same bytes as a sweep directory's plan.tsv (a resumed sweep, --collect
 * and the Slurm tasks read it): an error is one line; a plan that reads gives
 * a value for every column of its first and last points (no round trip is
 * asked: a hand-edited plan need not be written back byte for byte). */
static void plan_file(const uint8_t *data, size_t n)
{
    plan_dir();
    char plan[160];
    snprintf(plan, sizeof plan, "%s/plan.tsv", dir);
    FILE *f = fopen(plan, "wb");
    if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f)) abort();
    sw_plan p;
    fx_err err = {{0}};
    if (sw_plan_read(&p, dir, &err) != FX_OK) {
        for (const char *c = err.msg; *c; c++) FUZZ_CHECK((unsigned char)*c >= 0x20 && *c != 0x7f);
        return;
    }
    FUZZ_CHECK(p.npoints >= 1);
    for (int c = 0; c < p.ncols; c++) {
        char v[SW_VAL_MAX];
        sw_plan_value(&p, 0, c, v, sizeof v);
        sw_plan_value(&p, p.npoints - 1, c, v, sizeof v);
    }
    sw_plan_free(&p);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    plan_file(data, n);
    {
        char *text = fuzz_str(data, n);
        config_t cf;
        config_init(&cf);
        int ok = config_read_string(&cf, text);
        if (!ok) { /* sw_spec_load reads a mixed array [1, "x"] as a list: so does this check */
            fx_config_arrays_as_lists(text);
            config_destroy(&cf);
            config_init(&cf);
            ok = config_read_string(&cf, text);
        }
        int big = ok && too_big(config_root_setting(&cf));
        config_destroy(&cf);
        free(text);
        if (big) return 0;
    }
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
    for (int i = 0; i < s.naxes && pts <= 256; i++) pts *= s.axes[i].n;
    if (s.nmc && pts <= 256) pts *= s.draws;
    if (pts <= 256) { /* plan building formats every value: bounded for speed */
        sw_plan p;
        if (sw_plan_build(&p, &s, &err) == FX_OK) {
            FUZZ_CHECK(p.npoints == pts);
            plan_dir();
            char plan[160];
            snprintf(plan, sizeof plan, "%s/plan.tsv", dir);
            remove(plan);
            rc = sw_plan_write(&p, dir, &err);
            if (rc == FX_OK) { /* a value too long for a line fails as I/O, never as a crash */
                sw_plan q;
                rc = sw_plan_read(&q, dir, &err);
                if (rc) fprintf(stderr, "plan.tsv does not read back: %s\n", err.msg);
                FUZZ_CHECK(rc == FX_OK && "a written plan reads back");
                FUZZ_CHECK(q.npoints == p.npoints && q.ncols == p.ncols);
                for (int i = 0; i < p.npoints; i++)
                    for (int c = 0; c < p.ncols; c++) {
                        char a[SW_VAL_MAX], b[SW_VAL_MAX];
                        sw_plan_value(&p, i, c, a, sizeof a);
                        sw_plan_value(&q, i, c, b, sizeof b);
                        FUZZ_CHECK(!strcmp(a, b) && "every point's value survives plan.tsv");
                    }
                FUZZ_CHECK(sw_plan_write(&q, dir, &err) == FX_OK && "the read plan is the same sweep");
                sw_plan_free(&q);
            }
            sw_plan_free(&p);
        }
    }
    sw_spec_free(&s);
    return 0;
}
