/* tools/sweep/collect.c — from the points' markers and summary.json files to
 * DIR/points.csv, DIR/summary.json and the plots.
 * Everything here is a pure function of the files on disk, so it runs the same
 * after a local sweep, after a Slurm job, after an interruption (pending points
 * are listed as such) and by hand (`flexode-sweep DIR --collect`). */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void sw_wilson(int k, int n, double z, double *lo, double *hi)
{
    /* Wilson (1927) score interval: centre (p + z²/2n)/(1 + z²/n),
     * half-width z/(1 + z²/n) sqrt(p(1-p)/n + z²/4n²) */
    if (n <= 0) { *lo = 0; *hi = 1; return; }
    double p = (double)k / n, z2 = z * z, d = 1 + z2 / n;
    double c = (p + z2 / (2.0 * n)) / d, h = z / d * sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
    *lo = k == 0 ? 0.0 : c - h;
    *hi = k == n ? 1.0 : c + h;
}

/* What the collect keeps while it reads the points one by one: counts, the
 * outcome's running statistics, the plots' accumulator, and one bit per point
 * (it has a directory) — nothing else per point, so its memory does not grow
 * with the number of points beyond that bitmap (N / 8 bytes). */
typedef struct table {
    unsigned char *seen; /* bit i: point i has a directory (the others are pending, nothing to read) */
    sw_plotacc *acc;
    double *colnum;      /* one point's swept numbers */
    int counts[4];       /* by SW_* */
    int nfail, nknown;
    int nout, worst;     /* outcome: numbers seen, the first point where it is largest */
    double lo, hi, sum;
} table;

static int table_alloc(table *t, const sw_spec *s, const sw_plan *p)
{
    memset(t, 0, sizeof *t);
    t->worst = -1;
    t->lo = INFINITY;
    t->hi = -INFINITY;
    t->seen = calloc((size_t)p->npoints / 8 + 1, 1);
    t->colnum = calloc((size_t)(p->ncols ? p->ncols : 1), sizeof *t->colnum);
    if (!t->seen || !t->colnum) return FX_ENOMEM;
    return sw_plotacc_new(&t->acc, s, p);
}

static void table_free(table *t)
{
    free(t->seen);
    free(t->colnum);
    sw_plotacc_free(t->acc);
}

/* One collected output as CSV text: number, empty (null or missing), string, or JSON. */
static void cell_text(const cJSON *it, char *out, size_t n)
{
    out[0] = '\0';
    if (!it || cJSON_IsNull(it)) return;
    if (cJSON_IsNumber(it)) sw_fmt_double(out, n, it->valuedouble);
    else if (cJSON_IsBool(it)) snprintf(out, n, "%d", cJSON_IsTrue(it) ? 1 : 0);
    else if (cJSON_IsString(it)) snprintf(out, n, "%s", it->valuestring);
    else {
        char *s = cJSON_PrintUnformatted(it);
        snprintf(out, n, "%s", s ? s : "");
        free(s);
    }
}

static cJSON *point_summary(const char *dir, int i)
{
    char path[SW_PATH_MAX];
    sw_point_dir(path, sizeof path, dir, i);
    strncat(path, "/summary.json", sizeof path - strlen(path) - 1);
    char *text = sw_read_file(path, NULL);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    free(text);
    return j;
}

/* One row of points.csv; fills the table entry of point i. */
static int point_row(const sw_spec *s, const sw_plan *p, const sw_expr *fx, const char *dir, int i,
                     table *t, sw_buf *b)
{
    char pdir[SW_PATH_MAX], cell[512];
    sw_result r;
    sw_point_dir(pdir, sizeof pdir, dir, i);
    if (!(t->seen[i / 8] & (1u << (i % 8))) || sw_result_read(pdir, &r) != 0) memset(&r, 0, sizeof r);
    cJSON *sum = r.status == SW_OK ? point_summary(dir, i) : NULL;
    int rc = sw_buf_printf(b, "%d", i);
    for (int c = 0; !rc && c < p->ncols; c++) {
        char v[SW_VAL_MAX];
        sw_plan_value(p, i, c, v, sizeof v);
        char *end;
        double x = strtod(v, &end);
        t->colnum[c] = (end != v && !*end) ? x : NAN;
        if (!(rc = sw_buf_printf(b, ","))) rc = sw_buf_csv(b, v);
    }
    double outcome = NAN;
    for (int k = 0; !rc && k < s->ncollect; k++) {
        int bad;
        const cJSON *it = sw_ref_lookup(sum, s->collect[k], &bad);
        cell_text(it, cell, sizeof cell);
        if (strcmp(s->collect[k], s->outcome) == 0 && cJSON_IsNumber(it)) outcome = it->valuedouble;
        if (!(rc = sw_buf_printf(b, ","))) rc = sw_buf_csv(b, cell);
    }
    int fail = sum && fx ? sw_expr_eval(fx, sum) : -1;
    t->counts[r.status]++;
    t->nknown += fail >= 0;
    t->nfail += fail == 1;
    if (outcome == outcome) { /* min, max, mean of the outcome, and the first point where it is largest */
        t->nout++;
        t->sum += outcome;
        t->lo = outcome < t->lo ? outcome : t->lo;
        if (outcome > t->hi) { t->hi = outcome; t->worst = i; }
    }
    sw_plotacc_add(t->acc, i, t->colnum, outcome, fail);
    cJSON_Delete(sum);
    if (rc) return rc;
    if (fail >= 0) rc = sw_buf_printf(b, ",%d", fail);
    else rc = sw_buf_printf(b, ",");
    snprintf(cell, sizeof cell, "%.4f", r.wall_s);
    if (!rc) rc = sw_buf_printf(b, ",%s,", sw_status_name(r.status));
    if (!rc && (r.status == SW_OK || r.status == SW_FAILED)) rc = sw_buf_printf(b, "%d", r.code);
    if (!rc && r.status == SW_CRASHED) rc = sw_buf_printf(b, ",%d,", r.code);
    else if (!rc) rc = sw_buf_printf(b, ",,");
    if (!rc && r.status != SW_PENDING) rc = sw_buf_printf(b, "%s", cell);
    if (!rc && !(rc = sw_buf_printf(b, ","))) rc = sw_buf_csv(b, r.msg);
    return rc ? rc : sw_buf_printf(b, "\n");
}

/* points.csv row by row through a file (tmp + rename, as sw_write_atomic):
 * the memory of one row, whatever the number of points. */
static int write_csv(const sw_spec *s, const sw_plan *p, const sw_expr *fx, const char *dir, table *t, fx_err *err)
{
    char path[SW_PATH_MAX], tmp[SW_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/points.csv", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    sw_count_done(dir, 0, 0, t->seen, p->npoints);
    FILE *f = fopen(tmp, "wb");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    sw_buf b = {0};
    int rc = sw_buf_printf(&b, "point"), bad = 0;
    for (int c = 0; !rc && c < p->ncols; c++)
        if (!(rc = sw_buf_printf(&b, ","))) rc = sw_buf_csv(&b, p->colkey[c]);
    for (int k = 0; !rc && k < s->ncollect; k++)
        if (!(rc = sw_buf_printf(&b, ","))) rc = sw_buf_csv(&b, s->collect[k]);
    if (!rc) rc = sw_buf_printf(&b, ",fail,status,exit,signal,wall_s,message\n");
    for (int i = 0; !rc && !bad; i++) {
        if (b.n >= 1 << 16 || i == p->npoints) { /* in blocks of 64 kB */
            bad = fwrite(b.s, 1, b.n, f) != b.n;
            b.n = 0;
            if (i == p->npoints) break;
        }
        rc = point_row(s, p, fx, dir, i, t, &b);
    }
    sw_buf_free(&b);
    bad |= fflush(f) != 0;
    bad |= fclose(f) != 0;
    if (rc || bad || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return rc ? rc : fx_errf(err, FX_EIO, "%s: cannot write: %s", path, strerror(e));
    }
    return FX_OK;
}

static cJSON *keys_json(const sw_spec *s)
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; k < s->naxes; k++) {
        cJSON *o = cJSON_CreateObject();
        static const char *const scale[] = {"values", "linear", "log"};
        cJSON_AddStringToObject(o, "key", s->axes[k].key);
        if (s->axes[k].tmpl[0]) cJSON_AddStringToObject(o, "template", s->axes[k].tmpl);
        cJSON_AddStringToObject(o, "scale", scale[s->axes[k].range]);
        cJSON *v = cJSON_AddArrayToObject(o, "values");
        for (int i = 0; i < s->axes[k].n; i++) cJSON_AddItemToArray(v, cJSON_CreateString(s->axes[k].val[i]));
        cJSON_AddItemToArray(a, o);
    }
    return a;
}

static cJSON *mc_json(const sw_spec *s)
{
    static const char *const dist[] = {"uniform", "normal", "lognormal"};
    static const char *const pa[] = {"min", "mean", "median"}, *const pb[] = {"max", "sd", "sigma"};
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "seed", (double)s->seed);
    cJSON_AddNumberToObject(o, "draws", s->draws);
    cJSON_AddStringToObject(o, "rng", "gsl_rng_mt19937");
    cJSON *a = cJSON_AddArrayToObject(o, "keys");
    for (int k = 0; k < s->nmc; k++) {
        cJSON *d = cJSON_CreateObject();
        cJSON_AddStringToObject(d, "key", s->mc[k].key);
        if (s->mc[k].tmpl[0]) cJSON_AddStringToObject(d, "template", s->mc[k].tmpl);
        cJSON_AddStringToObject(d, "dist", dist[s->mc[k].dist]);
        cJSON_AddNumberToObject(d, pa[s->mc[k].dist], s->mc[k].a);
        cJSON_AddNumberToObject(d, pb[s->mc[k].dist], s->mc[k].b);
        cJSON_AddItemToArray(a, d);
    }
    return o;
}

/* min, max, mean of the outcome, and the point where it is largest */
static void outcome_json(cJSON *j, const sw_spec *s, const sw_plan *p, const table *t)
{
    int n = t->nout, worst = t->worst;
    double lo = t->lo, hi = t->hi, sum = t->sum;
    cJSON *o = cJSON_AddObjectToObject(j, "outcome");
    cJSON_AddStringToObject(o, "name", s->outcome);
    cJSON_AddNumberToObject(o, "n", n);
    if (n == 0) return;
    cJSON_AddNumberToObject(o, "min", lo);
    cJSON_AddNumberToObject(o, "max", hi);
    cJSON_AddNumberToObject(o, "mean", sum / n);
    cJSON *w = cJSON_AddObjectToObject(o, "max_at");
    cJSON_AddNumberToObject(w, "point", worst);
    for (int c = 0; c < p->ncols; c++) {
        char v[SW_VAL_MAX];
        sw_plan_value(p, worst, c, v, sizeof v);
        cJSON_AddStringToObject(w, p->colkey[c], v);
    }
}

static int write_summary(const sw_spec *s, const sw_plan *p, const char *dir, const table *t, fx_err *err)
{
    cJSON *j = cJSON_CreateObject();
    if (!j) return FX_ENOMEM;
    cJSON_AddStringToObject(j, "tool", "flexode-sweep");
    cJSON_AddStringToObject(j, "version", FX_VERSION);
    cJSON_AddStringToObject(j, "scenario", p->scenario);
    cJSON_AddNumberToObject(j, "points", p->npoints);
    for (int k = 0; k <= SW_CRASHED; k++) cJSON_AddNumberToObject(j, sw_status_name(k), t->counts[k]);
    cJSON_AddBoolToObject(j, "complete", t->counts[SW_PENDING] == 0);
    if (s->naxes) cJSON_AddItemToObject(j, "grid", keys_json(s));
    if (s->nmc) cJSON_AddItemToObject(j, "montecarlo", mc_json(s));
    cJSON *c = cJSON_AddArrayToObject(j, "collect");
    for (int k = 0; k < s->ncollect; k++) cJSON_AddItemToArray(c, cJSON_CreateString(s->collect[k]));
    outcome_json(j, s, p, t);
    if (s->fail_if[0]) {
        double lo, hi;
        sw_wilson(t->nfail, t->nknown, 1.959964, &lo, &hi);
        cJSON *f = cJSON_AddObjectToObject(j, "failure");
        cJSON_AddStringToObject(f, "fail_if", s->fail_if);
        cJSON_AddNumberToObject(f, "failures", t->nfail);
        cJSON_AddNumberToObject(f, "evaluated", t->nknown);
        if (t->nknown > 0) cJSON_AddNumberToObject(f, "p_fail", (double)t->nfail / t->nknown);
        cJSON *ci = cJSON_AddArrayToObject(f, "ci95_wilson");
        cJSON_AddItemToArray(ci, cJSON_CreateNumber(lo));
        cJSON_AddItemToArray(ci, cJSON_CreateNumber(hi));
    }
    char *text = cJSON_Print(j);
    cJSON_Delete(j);
    if (!text) return FX_ENOMEM;
    char path[SW_PATH_MAX];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    sw_buf b = {text, strlen(text), strlen(text) + 1};
    int rc = sw_buf_printf(&b, "\n");
    if (!rc) rc = sw_write_atomic(path, b.s, b.n, err);
    sw_buf_free(&b);
    return rc;
}

int sw_collect(const sw_spec *s, const sw_plan *p, const char *dir, int quiet, fx_err *err)
{
    table t;
    sw_expr *fx = NULL;
    int rc = table_alloc(&t, s, p);
    if (!rc && s->fail_if[0]) rc = sw_expr_parse(&fx, s->fail_if, err);
    if (!rc) rc = write_csv(s, p, fx, dir, &t, err);
    if (!rc) rc = write_summary(s, p, dir, &t, err);
    if (!rc) rc = sw_plots(s, p, t.acc, dir, err);
    if (!rc && !quiet) {
        fprintf(stderr, "flexode-sweep: %d points: %d ok, %d failed, %d crashed, %d pending", p->npoints,
                t.counts[SW_OK], t.counts[SW_FAILED], t.counts[SW_CRASHED], t.counts[SW_PENDING]);
        if (s->fail_if[0]) {
            double lo, hi;
            sw_wilson(t.nfail, t.nknown, 1.959964, &lo, &hi);
            fprintf(stderr, "; fail_if true for %d of %d (%.3g, 95 %% CI %.3g..%.3g)", t.nfail, t.nknown,
                    t.nknown ? (double)t.nfail / t.nknown : 0.0, lo, hi);
        }
        fprintf(stderr, "\n");
    }
    sw_expr_free(fx);
    table_free(&t);
    return rc;
}
