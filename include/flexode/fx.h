/* include/flexode/fx.h — what every flexode module shares: error codes, the error
 * buffer, and small 3-vector helpers. Owns nothing; depends on nothing but libc.
 *
 * Errors: a function that can fail returns int (0 ok, negative FX_E*) and fills
 * an fx_err with one line naming key, value and reason, e.g.
 *   "tether.ct = -5: must be > 0 (N/m)".
 * Library code never exits, aborts or prints; main maps FX_EINPUT to exit
 * status 2 and FX_ENUMERIC to exit status 1. */
#ifndef FX_H
#define FX_H

#include <math.h>
#include <stddef.h>

#include "flexode/version.h" /* generated: the version of CMakeLists.txt project() */


#ifdef __cplusplus
extern "C" {
#endif

#define FX_VERSION FLEXODE_VERSION

enum {
    FX_OK = 0,
    FX_ENUMERIC = -1, /* the run went numerically wrong: exit 1 */
    FX_EINPUT = -2,   /* bad input (option, key, value, file): exit 2 */
    FX_EIO = -3,      /* could not write an output: exit 2 before the run, 1 during */
    FX_ENOMEM = -4,
    FX_EINTR = -5     /* stopped by SIGINT/SIGTERM: exit 128 + the signal */
};

typedef struct fx_err {
    char msg[512];
} fx_err;

/* Fills e (if not NULL) with a printf-style message and returns code. The
 * message is kept to one line: control characters are escaped (\n, \t, \xNN)
 * and a message longer than the buffer loses its middle ("[... N bytes cut]"),
 * so the reason at its end survives a 10 kB key or value. */
int fx_errf(fx_err *e, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Messages name `to` where they would name `from` (the output directory's
 * temporary sibling, engine/cli.c: messages name the --out the user gave). */
void fx_err_alias(const char *from, const char *to);

/* Exit status for an error code: 0, 1 (numeric, I/O during a run), 2 (input)
 * or 128 + N (FX_EINTR: the signal N recorded by fx_signal_caught()). */
int fx_exit_status(int code);

/* SIGINT/SIGTERM: fx_signals_install() makes them set a flag (SA_RESTART)
 * instead of killing the process; fx_signal_caught() is the signal number
 * caught so far, 0 if none. The run loop stops at the next step. */
void fx_signals_install(void);
int fx_signal_caught(void);

/* ---- 3-vectors as double[3]; rotation matrices row-major double[9] ---- */
static inline void fx_v3_set(double o[3], double x, double y, double z) { o[0] = x; o[1] = y; o[2] = z; }
static inline void fx_v3_copy(double o[3], const double a[3]) { o[0] = a[0]; o[1] = a[1]; o[2] = a[2]; }
static inline void fx_v3_add(double o[3], const double a[3], const double b[3]) { o[0] = a[0] + b[0]; o[1] = a[1] + b[1]; o[2] = a[2] + b[2]; }
static inline void fx_v3_sub(double o[3], const double a[3], const double b[3]) { o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2]; }
static inline void fx_v3_scale(double o[3], const double a[3], double s) { o[0] = a[0] * s; o[1] = a[1] * s; o[2] = a[2] * s; }
static inline void fx_v3_axpy(double o[3], double s, const double a[3]) { o[0] += s * a[0]; o[1] += s * a[1]; o[2] += s * a[2]; }
static inline double fx_v3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double fx_v3_norm(const double a[3]) { return sqrt(fx_v3_dot(a, a)); }
static inline void fx_v3_cross(double o[3], const double a[3], const double b[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}
/* o = R a (R row-major 3x3, as ODE's dMatrix3 without the padding) */
static inline void fx_m3_mul(double o[3], const double R[9], const double a[3])
{
    double x = R[0] * a[0] + R[1] * a[1] + R[2] * a[2];
    double y = R[3] * a[0] + R[4] * a[1] + R[5] * a[2];
    double z = R[6] * a[0] + R[7] * a[1] + R[8] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* o = R^T a */
static inline void fx_m3_tmul(double o[3], const double R[9], const double a[3])
{
    double x = R[0] * a[0] + R[3] * a[1] + R[6] * a[2];
    double y = R[1] * a[0] + R[4] * a[1] + R[7] * a[2];
    double z = R[2] * a[0] + R[5] * a[1] + R[8] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}

#ifdef __cplusplus
}
#endif

#endif
