/* tests/sweep/test_sweep_unit.c — flexode-sweep's pieces without processes:
 * Wilson interval, the fail_if language, ranges, Monte Carlo draws, spec errors. */
#include <cjson/cJSON.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "sweep.h"

/* point i's value of column c (one buffer: use it before the next call) */
static const char *pv(const sw_plan *p, int i, int c)
{
    static char v[4][SW_VAL_MAX];
    static int k;
    k = (k + 1) % 4;
    sw_plan_value(p, i, c, v[k], sizeof v[k]);
    return v[k];
}

static const double Z95 = 1.959964; /* two-sided 95 % normal quantile */

static void test_wilson(void)
{
    double lo, hi, lo2, hi2;
    /* Wilson (1927), k = 0: the interval is [0, z²/(n + z²)] in closed form */
    sw_wilson(0, 10, Z95, &lo, &hi);
    CHECK_NEAR(lo, 0.0, 1e-15, "wilson k=0 n=10 lo");
    CHECK_NEAR(hi, Z95 * Z95 / (10 + Z95 * Z95), 1e-12, "wilson k=0 n=10 hi = z^2/(n+z^2)");
    /* k = n: [n/(n + z²), 1] */
    sw_wilson(10, 10, Z95, &lo, &hi);
    CHECK_NEAR(lo, 10 / (10 + Z95 * Z95), 1e-12, "wilson k=n lo = n/(n+z^2)");
    CHECK_NEAR(hi, 1.0, 1e-15, "wilson k=n hi");
    /* symmetry k <-> n-k, and k = n/2 centred on 1/2 */
    sw_wilson(3, 20, Z95, &lo, &hi);
    sw_wilson(17, 20, Z95, &lo2, &hi2);
    CHECK_NEAR(lo, 1 - hi2, 1e-12, "wilson symmetric in k <-> n-k");
    sw_wilson(50, 100, Z95, &lo, &hi);
    CHECK_NEAR(0.5 * (lo + hi), 0.5, 1e-12, "wilson k=n/2 centred");
    /* large n: half-width tends to Wald's z sqrt(p(1-p)/n) = 0.0030990 at n = 1e5, p = 1/2 */
    sw_wilson(50000, 100000, Z95, &lo, &hi);
    CHECK_NEAR(0.5 * (hi - lo), Z95 * sqrt(0.25 / 1e5), 1e-7, "wilson -> wald for large n");
}

static int eval(const char *expr, const char *json)
{
    sw_expr *e;
    fx_err err;
    if (sw_expr_parse(&e, expr, &err) != 0) return -9;
    cJSON *j = cJSON_Parse(json);
    int r = sw_expr_eval(e, j);
    cJSON_Delete(j);
    sw_expr_free(e);
    return r;
}

static void test_expr(void)
{
    const char *sum = "{\"a\": 2, \"b\": 0.5, \"arr\": [1.5, null], \"p\": {\"q\": 3}, \"t.dot\": 7, \"ok\": true}";
    /* expected values: the grammar and three-valued logic of expr.c's header */
    CHECK(eval("a > 1", sum) == 1, "a > 1");
    CHECK(eval("a <= 1", sum) == 0, "a <= 1");
    CHECK(eval("arr[0] != null", sum) == 1, "arr[0] != null");
    CHECK(eval("arr[1] != null", sum) == 0, "arr[1] is null");
    CHECK(eval("arr[0] != null || arr[1] != null", sum) == 1, "or");
    CHECK(eval("arr[5] == null", sum) == 1, "out of range reads null");
    CHECK(eval("missing > 1", sum) == -1, "unknown");
    CHECK(eval("missing > 1 || a > 1", sum) == 1, "unknown || true = true");
    CHECK(eval("missing > 1 && a > 5", sum) == 0, "unknown && false = false");
    CHECK(eval("a > 5 || b > 0.1 && a < 3", sum) == 1, "&& binds tighter than ||");
    CHECK(eval("(a > 5 || b > 0.1) && a > 3", sum) == 0, "parentheses");
    CHECK(eval("p.q == 3", sum) == 1, "dots descend into objects");
    CHECK(eval("t.dot == 7", sum) == 1, "a key spelled with dots");
    CHECK(eval("ok == 1", sum) == 1, "bool as 0/1");
    CHECK(eval("a < inf", sum) == 1, "inf");
    const char *bad[] = {"a >", "a ~ 1", "(a > 1", "a > null", "a > 1 b", "x[", "> 1", "a > 1 |", ""};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) CHECK(eval(bad[i], sum) == -9, "rejects \"%s\"", bad[i]);
    const char *name;
    double level;
    sw_expr *e;
    fx_err err;
    sw_expr_parse(&e, "max_abs_q > 0.01", &err);
    CHECK(sw_expr_threshold(e, &name, &level) && !strcmp(name, "max_abs_q") && level == 0.01, "threshold found");
    sw_expr_free(e);
}

/* Writes a spec and loads it; returns the load's code, err filled. */
static int load(sw_spec *s, const char *text, fx_err *err)
{
    char path[] = "/tmp/sweep_unit_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0 || write(fd, text, strlen(text)) != (ssize_t)strlen(text)) return -99;
    close(fd);
    int rc = sw_spec_load(s, path, NULL, 1, err);
    unlink(path);
    return rc;
}

static void test_ranges(void)
{
    sw_spec s;
    fx_err err;
    int rc = load(&s, "scenario = \"/bin/true\"; collect = [\"f\"];\n"
                      "grid = ({ key = \"a\"; scale = \"log\"; from = 1.0; to = 100.0; n = 3; },\n"
                      "        { key = \"b\"; scale = \"linear\"; from = 0; to = 1; n = 5; },\n"
                      "        { key = \"c\"; template = \"{},0,0\"; values = (1, \"x\"); });", &err);
    CHECK(rc == 0, "range spec loads: %s", rc ? err.msg : "");
    if (rc) return;
    /* log range: geometric, from*(to/from)^(i/(n-1)): 1, 10, 100; linear: steps of 1/4 */
    CHECK_NEAR(s.axes[0].num[1], 10.0, 1e-12, "log range middle");
    CHECK(s.axes[0].num[2] == 100.0 && !strcmp(s.axes[0].val[2], "100"), "log range exact end point");
    CHECK_NEAR(s.axes[1].num[3], 0.75, 1e-15, "linear range");
    CHECK(!strcmp(s.axes[2].val[1], "x") && isnan(s.axes[2].num[1]), "string value kept");
    sw_plan p;
    rc = sw_plan_build(&p, &s, &err);
    CHECK(rc == 0 && p.npoints == 30, "full grid 3 x 5 x 2 = 30 points");
    /* row-major, last axis fastest: point 1 is (a0, b0, c1), point 2 is (a0, b1, c0) */
    CHECK(!strcmp(pv(&p, 1, 2), "x") && !strcmp(pv(&p, 2, 1), "0.25"), "last axis varies fastest");
    /* every point against the nested loops of the definition (a outer, c inner) */
    int i = 0, order = 1;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 5; b++)
            for (int c = 0; c < 2; c++, i++)
                order &= !strcmp(pv(&p, i, 0), s.axes[0].val[a]) && !strcmp(pv(&p, i, 1), s.axes[1].val[b]) &&
                         !strcmp(pv(&p, i, 2), s.axes[2].val[c]);
    CHECK(order && i == p.npoints, "points in row-major order, each from its index");
    char **argv;
    sw_plan_argv(&p, 1, "/tmp/pt", &argv, &err);
    CHECK(!strcmp(argv[6], "c=x,0,0"), "template applied: %s", argv[6]);
    sw_argv_free(argv);
    sw_plan_free(&p);
    sw_spec_free(&s);
}

static void test_draws(void)
{
    sw_spec s;
    sw_plan p;
    fx_err err;
    int rc = load(&s, "scenario = \"/bin/true\"; collect = [\"f\"];\n"
                      "montecarlo = { seed = 7; draws = 50; keys = (\n"
                      "  { key = \"u\"; dist = \"uniform\"; min = 2.0; max = 4.0; },\n"
                      "  { key = \"n\"; dist = \"normal\"; mean = 1.0; sd = 0.1; },\n"
                      "  { key = \"l\"; dist = \"lognormal\"; median = 5.0; sigma = 0.2; }); };", &err);
    CHECK(rc == 0, "mc spec loads: %s", rc ? err.msg : "");
    if (rc) return;
    rc = sw_plan_build(&p, &s, &err);
    CHECK(rc == 0 && p.npoints == 50, "50 draws");
    /* oracle: GSL's mt19937 seeded 7, consumed in the documented order
     * (draw 0: u, n, l; draw 1: ...), values printed to round-trip */
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 7);
    int same = 1;
    for (int d = 0; d < 50; d++) {
        double u = 2.0 + 2.0 * gsl_rng_uniform(r), n = 1.0 + gsl_ran_gaussian(r, 0.1);
        double l = gsl_ran_lognormal(r, log(5.0), 0.2);
        same &= strtod(pv(&p, d, 0), NULL) == u && strtod(pv(&p, d, 1), NULL) == n
                && strtod(pv(&p, d, 2), NULL) == l;
    }
    CHECK(same, "draws equal gsl_rng_mt19937(7) in order u, n, l per draw");
    gsl_rng_free(r);
    sw_plan_free(&p);
    sw_spec_free(&s);
}

/* plan.tsv holds axes and draws only: written and read back, every point of a
 * grid x Monte Carlo plan has the same values, and the file is as small as its
 * axes (the 2 x 3 grid x 4 draws here: 2 axis lines, 4 draw lines). */
static void test_plan_file(void)
{
    sw_spec s;
    sw_plan p, q;
    fx_err err;
    int rc = load(&s, "scenario = \"/bin/true\"; collect = [\"f\"];\n"
                      "grid = ({ key = \"a\"; values = [1.0, 2.0]; }, { key = \"b\"; scale = \"linear\"; from = 0; to = 1; n = 3; });\n"
                      "montecarlo = { seed = 3; draws = 4; keys = ({ key = \"u\"; dist = \"uniform\"; min = 0.0; max = 1.0; }); };", &err);
    CHECK(rc == 0, "grid x mc spec loads: %s", rc ? err.msg : "");
    if (rc) return;
    rc = sw_plan_build(&p, &s, &err);
    CHECK(rc == 0 && p.npoints == 24, "2 x 3 grid x 4 draws = 24 points");
    char dir[] = "/tmp/flexode-plan-XXXXXX";
    if (rc || !mkdtemp(dir)) return;
    rc = sw_plan_write(&p, dir, &err);
    CHECK(rc == 0, "plan.tsv written: %s", rc ? err.msg : "");
    rc = rc ? rc : sw_plan_read(&q, dir, &err);
    CHECK(rc == 0, "plan.tsv read back: %s", rc ? err.msg : "");
    if (rc) return;
    int same = q.npoints == p.npoints && q.ncols == p.ncols, shared = 1;
    for (int i = 0; same && i < p.npoints; i++)
        for (int c = 0; c < p.ncols; c++) same &= !strcmp(pv(&p, i, c), pv(&q, i, c));
    /* common random numbers: draw d is the same at every grid point */
    for (int i = 0; i < p.npoints; i++) shared &= !strcmp(pv(&p, i, 2), pv(&p, i % 4, 2));
    CHECK(same, "every point's values survive plan.tsv");
    CHECK(shared, "each draw shared by all grid points");
    CHECK(sw_plan_write(&q, dir, &err) == 0, "rewriting the read plan gives the same file (resume)");
    char path[64];
    snprintf(path, sizeof path, "%s/plan.tsv", dir);
    size_t n = 0;
    char *text = sw_read_file(path, &n);
    int lines = 0;
    for (size_t k = 0; text && k < n; k++) lines += text[k] == '\n';
    /* magic, scenario, 3 col, points, 2 axis, 4 draw lines (no args: no duration in the spec) */
    CHECK(lines == 1 + 1 + 3 + 1 + 2 + 4, "plan.tsv lists axes and draws, not points (%d lines)", lines);
    free(text);
    remove(path);
    rmdir(dir);
    sw_plan_free(&q);
    sw_plan_free(&p);
    sw_spec_free(&s);
}

static void test_errors(void)
{
    /* issue 6: unknown key, empty range, bad distribution -> FX_EINPUT naming the key */
    static const char *const cases[][2] = {
        {"grdi = ();", "grdi: unknown key"},
        {"grid = ({ key = \"a\"; scael = \"log\"; });", "grid[0].scael: unknown key"},
        {"grid = ({ key = \"a\"; scale = \"log\"; from = 1.0; to = 2.0; n = 0; });", "grid[0].n = 0: empty range"},
        {"grid = ({ key = \"a\"; values = []; });", "grid[0].values = []: empty range"},
        {"grid = ({ key = \"a\"; scale = \"log\"; from = 0.0; to = 2.0; n = 3; });", "grid[0].from = 0: a log range"},
        {"montecarlo = { seed = 1; draws = 5; keys = ({ key = \"a\"; dist = \"gauss\"; }); };",
         "montecarlo.keys[0].dist = \"gauss\": bad distribution"},
        {"montecarlo = { seed = 1; draws = 5; keys = ({ key = \"a\"; dist = \"normal\"; mean = 1.0; sd = -1.0; }); };",
         "montecarlo.keys[0].sd = -1: bad distribution"},
        {"montecarlo = { seed = 1; draws = 5; keys = ({ key = \"a\"; dist = \"uniform\"; min = 1.0; max = 1.0; }); };",
         "montecarlo.keys[0].max = 1: bad distribution"},
        {"montecarlo = { seed = 1; draws = 0; keys = ({ key = \"a\"; dist = \"uniform\"; min = 0; max = 1; }); };",
         "montecarlo.draws = 0"},
        {"grid = ({ key = \"a\"; values = [1]; }, { key = \"a\"; values = [2]; });", "key \"a\" is swept twice"},
        {"grid = ({ key = \"a\"; values = [1]; }); fail_if = \"f >\";", "fail_if = \"f >\""},
        {"grid = ({ key = \"a\"; template = \"x,y\"; values = [1]; });", "grid[0].template = \"x,y\""},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        char text[1024];
        sw_spec s;
        fx_err err = {""};
        snprintf(text, sizeof text, "scenario = \"/bin/true\"; collect = [\"f\"];\n%s", cases[i][0]);
        int rc = load(&s, text, &err);
        CHECK(rc == FX_EINPUT && strstr(err.msg, cases[i][1]) && !strchr(err.msg, '\n'),
              "spec error \"%s\": got \"%s\"", cases[i][1], err.msg);
        if (rc == 0) sw_spec_free(&s);
    }
}

/* The plots' accumulator (tools/sweep/plots.c): a map of at most
 * SW_MAP_CELLS cells per axis is each point's own value, bit for bit; beyond,
 * block k of n drawn positions covers ceil(k n / b) .. ceil((k + 1) n / b) - 1
 * and holds their mean and fail fraction (closed form below). The x axis runs
 * from 1029 down to 0, so it is drawn reversed: position pos has x = pos. */
static void test_plotacc(void)
{
    sw_spec s;
    fx_err err;
    int rc = load(&s, "scenario = \"/bin/true\"; collect = [\"f\"];\n"
                      "grid = ({ key = \"x\"; scale = \"linear\"; from = 1029.0; to = 0.0; n = 1030; },\n"
                      "        { key = \"y\"; values = [1.0, 2.0]; });", &err);
    CHECK(rc == 0, "map spec loads: %s", rc ? err.msg : "");
    if (rc) return;
    sw_plan p = {0};
    p.npoints = 1030 * 2;
    sw_plotacc *a;
    rc = sw_plotacc_new(&a, &s, &p);
    CHECK(rc == 0, "accumulator for 1030 x 2");
    for (int i = 0; !rc && i < p.npoints; i++) { /* x index i / 2, y index i % 2 (the last axis fastest) */
        double x = 1029 - i / 2, col[2] = {x, 1.0 + i % 2};
        sw_plotacc_add(a, i, col, x, i % 2 ? -1 : (int)x % 2 == 0);
    }
    static double zo[SW_MAP_CELLS * SW_MAP_CELLS], zf[SW_MAP_CELLS * SW_MAP_CELLS];
    int bx = 0, by = 0, okz = 1, okf = 1, oknan = 1;
    CHECK(!rc && sw_plotacc_map(a, &bx, &by, zo, zf) == 0 && bx == SW_MAP_CELLS && by == 2,
          "1030 x values in %d cells, 2 y values in 2 (got %d x %d)", SW_MAP_CELLS, bx, by);
    for (int k = 0; k < bx && by == 2; k++) {
        int lo = (k * 1030 + bx - 1) / bx, hi = ((k + 1) * 1030 + bx - 1) / bx - 1, even = 0;
        for (int q = lo; q <= hi; q++) even += q % 2 == 0;
        okz &= zo[k] == 0.5 * (lo + hi) && zo[bx + k] == 0.5 * (lo + hi);
        okf &= fabs(zf[k] - (double)even / (hi - lo + 1)) < 1e-15;
        oknan &= isnan(zf[bx + k]);
    }
    CHECK(okz, "each cell: the mean x of its block ((lo + hi) / 2, exact)");
    CHECK(okf, "each cell: the fraction of even x in its block");
    CHECK(oknan, "no fail_if known: NaN");
    sw_plotacc_free(a);
    sw_spec_free(&s);
    /* 7 x 3: every cell one point, its value exactly (values with no short binary form) */
    rc = load(&s, "scenario = \"/bin/true\"; collect = [\"f\"];\n"
                  "grid = ({ key = \"x\"; values = [1, 2, 3, 4, 5, 6, 7]; }, { key = \"y\"; values = [3, 2, 1]; });", &err);
    CHECK(rc == 0, "small map spec loads: %s", rc ? err.msg : "");
    if (rc) return;
    p.npoints = 21;
    rc = sw_plotacc_new(&a, &s, &p);
    for (int i = 0; !rc && i < 21; i++) {
        double col[2] = {0, 0};
        sw_plotacc_add(a, i, col, i == 5 ? NAN : 0.1 * i + 1.0 / 3.0, i % 3 == 1);
    }
    int exact = 1;
    if (!rc && sw_plotacc_map(a, &bx, &by, zo, zf) == 0 && bx == 7 && by == 3)
        for (int i = 0; i < 21; i++) { /* point i: x index i / 3, y index i % 3, drawn at row 2 - i % 3 (y decreases) */
            int cell = (2 - i % 3) * 7 + i / 3;
            exact &= i == 5 ? isnan(zo[cell]) : zo[cell] == 0.1 * i + 1.0 / 3.0;
            exact &= zf[cell] == (i % 3 == 1);
        }
    else exact = 0;
    CHECK(exact, "7 x 3: every cell is its point's outcome and fail flag, bit for bit; no number: NaN");
    sw_plotacc_free(a);
    sw_spec_free(&s);
}

/* sw_fmt_double against its rule, the loop p = 6..17 of %.*g until strtod
 * reads back the same double (tools/sweep/util.c; the fast path takes p
 * from fx_fmt_double's digit count): byte for byte on 2.4e5 doubles of the
 * kinds a plan formats (normal and lognormal draws, grid values k / 100 and
 * log-spaced, uniform bit patterns, powers of two and ten and their
 * neighbours, integers). Negative control: the same comparison against
 * %.17g finds differences, so the comparison sees the text. */
static void fmt_rule(char *out, size_t n, double v)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(out, n, "%.*g", prec, v);
        if (strtod(out, NULL) == v || v != v) return;
    }
}

static void test_fmt(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 20261217);
    long bad = 0, ctl = 0, total = 0;
    char a[64], b[64];
    for (long i = 0; i < 240000; i++) {
        double v;
        switch (i % 8) {
        case 0: v = 0.05 + gsl_ran_gaussian(r, 0.02); break;
        case 1: v = 1840.0 * exp(gsl_ran_gaussian(r, 0.2)); break;
        case 2: v = (double)(i / 8 % 20001 - 10000) / 100.0; break;
        case 3: v = pow(10.0, -12.0 + 30.0 * gsl_rng_uniform(r)); break;
        case 4: {
            uint64_t u = (uint64_t)gsl_rng_get(r) << 32 ^ (uint64_t)gsl_rng_get(r);
            memcpy(&v, &u, sizeof v);
            break;
        }
        case 5: v = nextafter(ldexp(1.0, (int)(i / 8 % 200) - 100), (i / 8) % 3 ? INFINITY : 0.0); break;
        case 6: v = nextafter(pow(10.0, (double)(i / 8 % 40) - 20), (i / 8) % 2 ? INFINITY : -INFINITY); break;
        default: v = (double)(i / 8) * ((i / 8) % 2 ? 1.0 : -7.0); break;
        }
        sw_fmt_double(a, sizeof a, v);
        fmt_rule(b, sizeof b, v);
        bad += strcmp(a, b) != 0;
        snprintf(b, sizeof b, "%.17g", v);
        ctl += strcmp(a, b) != 0;
        total++;
    }
    gsl_rng_free(r);
    CHECK(bad == 0, "sw_fmt_double = the loop of %%.*g on %ld doubles (%ld differ)", total, bad);
    CHECK(ctl > total / 4, "negative control: %%.17g differs on %ld of %ld", ctl, total);
}

int main(void)
{
    test_fmt();
    test_wilson();
    test_expr();
    test_ranges();
    test_draws();
    test_plan_file();
    test_errors();
    test_plotacc();
    return fx_check_report();
}
