/* tests/bad_input/test_nonfinite.c — a NaN or inf never reaches an output
 * unnamed (docs/robustness.md "Bounds before the run"): fx_run_check_finite
 * names the body and the channel, fx_run_loop stops with FX_ENUMERIC at the
 * first sample, fx_series_add refuses a non-finite value naming its column
 * (a NaN only where the scenario declared it a value), and fx_errf keeps a
 * message on one line with its reason. Oracles: the exact texts of
 * engine/run.c, scenarios/series.c and engine/fx.c. Negative controls: the
 * untouched world passes the check, a declared-NaN column takes NaN. */
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "cli.h"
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
