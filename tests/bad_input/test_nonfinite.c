/* tests/bad_input/test_nonfinite.c — a NaN or inf never reaches an output
 * unnamed (docs/robustness.md "Bounds before the run"): fx_run_check_finite
 * names the body and the channel, fx_run_loop stops with FX_ENUMERIC at the
 * first sample, fx_series_add refuses a non-finite value naming its column
 * (a NaN only where the scenario declared it a value), and fx_errf keeps a
 * message on one line with its reason. Oracles: the exact texts of
 * engine/run.c, scenarios/series.c and engine/fx.c; for the rows kept at
 * the CSV buffer's edge, the file's bytes. Negative controls: the
 * untouched world passes the check, a declared-NaN column takes NaN. */
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "cli.h"
#include "numfmt.h"
#include "run.h"
#include "series.h"
#include "tow.h"

int main(void)
{
    dInitODE2(0);
    fx_config cfg;
    fx_tow tow;
    fx_err err = {{0}};
    memset(&tow, 0, sizeof tow);
    CHECK(fx_config_init(&cfg, fx_tow_keys, &err) == FX_OK, "%s", err.msg);
    CHECK(fx_tow_build(&tow, &cfg, &err) == FX_OK, "%s", err.msg);

    /* negative control: a fresh world is finite */
    CHECK(fx_run_check_finite(tow.w, &err) == FX_OK, "%s", err.msg);

    dBodySetLinearVel(tow.tug->id, NAN, 0, 0);
    int rc = fx_run_check_finite(tow.w, &err);
    CHECK(rc == FX_ENUMERIC, "rc %d", rc);
    CHECK(strstr(err.msg, "body tug: velocity is not finite") != NULL, "%s", err.msg);

    fx_run run = {.w = tow.w, .label = "test", .duration = 1, .sample_dt = 0.02, .quiet = 1, .blowup = 10};
    rc = fx_run_loop(&run);
    CHECK(rc == FX_ENUMERIC, "run loop rc %d", rc);
    CHECK(strstr(run.err.msg, "body tug") && strstr(run.err.msg, "step 0"), "%s", run.err.msg);
    CHECK(tow.w->steps == 0, "stopped before stepping: %ld steps", tow.w->steps);
    /* the audit's one pass with the momentum (fx_run.want_p, for a recorder
     * of px, py, pz) stops the same way, with the same message */
    fx_run run_p = {.w = tow.w, .label = "test", .duration = 1, .sample_dt = 0.02, .quiet = 1, .blowup = 10, .want_p = 1};
    rc = fx_run_loop(&run_p);
    CHECK(rc == FX_ENUMERIC && !strcmp(run_p.err.msg, run.err.msg), "want_p: rc %d, \"%s\" (without: \"%s\")", rc,
          run_p.err.msg, run.err.msg);
    fx_tow_free(&tow);

    /* the time series: inf refused naming the column; NaN only where declared */
    char path[] = "/tmp/flexode-nonfinite-XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0, "mkstemp");
    close(fd);
    const char *names[] = {"t", "tension", "q1_1"};
    fx_series s;
    CHECK(fx_series_open(&s, path, names, 3, &err) == FX_OK, "%s", err.msg);
    fx_series_allow_nan(&s, 2);
    double ok_row[] = {0.5, 17.0, NAN};
    CHECK(fx_series_add(&s, ok_row, &err) == FX_OK, "declared NaN column: %s", err.msg);
    double bad_row[] = {0.52, INFINITY, 0.0};
    rc = fx_series_add(&s, bad_row, &err);
    CHECK(rc == FX_ENUMERIC, "rc %d", rc);
    CHECK(strstr(err.msg, "t = 0.52 s: timeseries.csv column tension is inf") != NULL, "%s", err.msg);
    double nan_row[] = {0.54, NAN, 0.0};
    rc = fx_series_add(&s, nan_row, &err);
    CHECK(rc == FX_ENUMERIC && strstr(err.msg, "column tension is NaN"), "%s", err.msg);
    CHECK(s.nrows == 1, "only the good row kept: %d", s.nrows);
    CHECK(fx_series_close(&s, &err) == FX_OK, "%s", err.msg);
    /* every column, in a vector's first and second lane and the odd tail
     * (series.c checks two values at once): inf and -inf refused in each,
     * declared NaN or not; NaN (either sign) only in the declared ones */
    enum { NC = 7 };
    const char *wide[NC] = {"t", "a", "b", "c", "d", "e", "f"};
    CHECK(fx_series_open(&s, path, wide, NC, &err) == FX_OK, "%s", err.msg);
    fx_series_allow_nan(&s, 2);
    fx_series_allow_nan(&s, 5);
    fx_series_allow_nan(&s, 6);
    int kept = 0, refused_ok = 0;
    const double vals[4] = {INFINITY, -INFINITY, NAN, -NAN};
    const char *what[4] = {"inf", "-inf", "NaN", "NaN"};
    for (int c = 1; c < NC; c++)
        for (int k = 0; k < 4; k++) {
            double row[NC] = {1.0, DBL_MAX, -DBL_MAX, 4.5, 5e-324, 0.0, -0.0}; /* finite to the edges */
            row[c] = vals[k];
            rc = fx_series_add(&s, row, &err);
            int declared = c == 2 || c == 5 || c == 6, want_ok = k >= 2 && declared;
            char want[80];
            snprintf(want, sizeof want, "column %s is %s", wide[c], what[k]);
            if (want_ok) kept += rc == FX_OK;
            else refused_ok += rc == FX_ENUMERIC && strstr(err.msg, want) != NULL;
        }
    CHECK(kept == 6, "NaN of either sign kept in the 3 declared columns: %d of 6", kept);
    CHECK(refused_ok == 18, "inf, -inf everywhere and NaN in undeclared columns refused naming them: %d of 18",
          refused_ok);
    CHECK(s.nrows == 6, "the kept rows only: %d", s.nrows);
    CHECK(fx_series_close(&s, &err) == FX_OK, "%s", err.msg);

    /* at the CSV buffer's edge: a row is formatted into the buffer before it
     * is checked (fx_csv_stage), or checked first (row_passes) when the
     * buffer has no room left and is written out by the row that follows.
     * A refused row after every kept one, over more than three buffers
     * (engine/record.c: CSV_BUF = 256 KiB), so that refused rows meet the
     * full buffer too. Oracle: the file is the header and the kept rows
     * (fx_fmt_row of each), no byte of a refused one; every refused row
     * named its column. */
    CHECK(fx_series_open(&s, path, wide, NC, &err) == FX_OK, "%s", err.msg);
    fx_series_allow_nan(&s, 5);
    enum { NPAIR = 8000 };
    size_t cap = 16 + (size_t)NPAIR * NC * (FX_NUMFMT_MAX + 1), want_len = 0;
    char *want = malloc(cap);
    CHECK(want != NULL, "malloc");
    want_len = (size_t)snprintf(want, cap, "t,a,b,c,d,e,f\n");
    int refused_edge = 0, kept_edge = 0;
    for (int i = 0; i < NPAIR; i++) {
        double good[NC], bad[NC];
        for (int c = 0; c < NC; c++) good[c] = bad[c] = (i + 1) * 0.1234567890123 + c / 7.0; /* 16-17 digits */
        if (i % 3 == 0) good[5] = NAN; /* declared: kept */
        bad[1 + i % (NC - 1)] = i % 2 ? INFINITY : NAN; /* NaN in column e is a value: inf there (i odd) */
        if (1 + i % (NC - 1) == 5) bad[5] = INFINITY;
        rc = fx_series_add(&s, good, &err);
        kept_edge += rc == FX_OK;
        if (rc == FX_OK && want) want_len += fx_fmt_row(want + want_len, good, NC);
        rc = fx_series_add(&s, bad, &err);
        refused_edge += rc == FX_ENUMERIC && strstr(err.msg, "timeseries.csv column ") != NULL;
    }
    CHECK(kept_edge == NPAIR && refused_edge == NPAIR, "kept %d, refused %d of %d each", kept_edge, refused_edge, NPAIR);
    CHECK(s.nrows == NPAIR, "rows kept: %d", s.nrows);
    /* the kept rows in memory (the plots' data) through its growth and the
     * pages mapped ahead of it (series.c, map_ahead): the values added, bit
     * for bit */
    int same = 0;
    for (int c = 0; c < NC; c++) {
        double *col = fx_series_get(&s, c);
        for (int i = 0; col && i < s.nrows; i++) {
            double w = c == 5 && i % 3 == 0 ? NAN : (i + 1) * 0.1234567890123 + c / 7.0;
            same += !memcmp(&col[i], &w, sizeof w) || (isnan(w) && isnan(col[i]));
        }
        free(col);
    }
    CHECK(same == NC * NPAIR, "kept values: %d of %d as added", same, NC * NPAIR);
    CHECK(fx_series_close(&s, &err) == FX_OK, "%s", err.msg);
    FILE *f = fopen(path, "rb");
    char *got = malloc(want_len + 2);
    size_t got_len = f && got ? fread(got, 1, want_len + 1, f) : 0;
    if (f) fclose(f);
    CHECK(want_len > 3 * (1u << 18), "the rows span more than three buffers: %zu bytes", want_len);
    CHECK(got_len == want_len && want && got && !memcmp(got, want, want_len),
          "the file is the kept rows alone: %zu bytes, want %zu", got_len, want_len);
    free(got);
    free(want);
    remove(path);

    /* one line, reason kept */
    char big[12000];
    memset(big, 'v', sizeof big - 1);
    big[sizeof big - 1] = 0;
    big[100] = '\n';
    fx_errf(&err, FX_EINPUT, "tug.mass = %s: must be > 0 (kg)", big);
    CHECK(strchr(err.msg, '\n') == NULL, "newline escaped");
    CHECK(strncmp(err.msg, "tug.mass = vvv", 14) == 0, "head kept: %.40s", err.msg);
    size_t L = strlen(err.msg);
    const char *reason = ": must be > 0 (kg)";
    CHECK(L > strlen(reason) && strcmp(err.msg + L - strlen(reason), reason) == 0, "reason kept at the end: %s",
          err.msg + (L > 60 ? L - 60 : 0));
    CHECK(L < sizeof err.msg, "fits the buffer: %zu", L);
    CHECK(strstr(err.msg, "bytes cut]") != NULL, "the cut is said");
    fx_config_free(&cfg);
    dCloseODE();
    return fx_check_report();
}
