/* tests/check.h — the test kit: CHECK / CHECK_NEAR count failures and say
 * where; a test's main returns fx_check_report() (0 pass, 1 fail), whose last
 * line "N passed, M failed" CTest logs. Every CHECK_NEAR names its oracle in a
 * comment next to it (docs/model.md section, closed form, paper figure). */
#ifndef FX_CHECK_H
#define FX_CHECK_H

#include <math.h>
#include <stdio.h>

static int fx_check_pass, fx_check_fail;

#define CHECK(cond, ...)                                                              \
    do {                                                                              \
        if (cond) fx_check_pass++;                                                    \
        else {                                                                        \
            fx_check_fail++;                                                          \
            printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                    \
            printf(__VA_ARGS__);                                                      \
            printf("\n");                                                             \
        }                                                                             \
    } while (0)

/* |got - want| <= tol (absolute); prints both and the relative error. */
#define CHECK_NEAR(got, want, tol, what)                                              \
    do {                                                                              \
        double g_ = (got), w_ = (want), t_ = (tol);                                   \
        int ok_ = fabs(g_ - w_) <= t_;                                                \
        if (ok_) fx_check_pass++;                                                     \
        else fx_check_fail++;                                                         \
        printf("%s %-40s got %.10g want %.10g (err %.3g, rel %.3g, tol %.3g)\n",      \
               ok_ ? "ok  " : "FAIL", what, g_, w_, fabs(g_ - w_),                    \
               w_ != 0 ? fabs(g_ - w_) / fabs(w_) : fabs(g_), t_);                    \
    } while (0)

static inline int fx_check_report(void)
{
    printf("%d passed, %d failed\n", fx_check_pass, fx_check_fail);
    return fx_check_fail ? 1 : 0;
}

#endif
