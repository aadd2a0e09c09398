/* engine/shaper.c — input shapers, ramp and piecewise-linear thrust profiles
 * (include/flexode/shaper.h; equations in docs/shaping.md). */
#include "shaper.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const names[] = {"none", "ramp", "zv", "zvd", "ei", "profile"};

const char *fx_shaper_name(int kind)
{
    return kind >= 0 && kind <= FX_SHAPER_PROFILE ? names[kind] : "?";
}

int fx_shaper_kind(const char *name)
{
    for (int k = 0; k <= FX_SHAPER_PROFILE; k++)
        if (name && strcmp(name, names[k]) == 0) return k;
    return -1;
}

double fx_shaper_wd(double w, double zeta)
{
    return w * sqrt(1 - zeta * zeta);
}

double fx_shaper_half_period(double w, double zeta)
{
    return M_PI / fx_shaper_wd(w, zeta);
}

void fx_shaper_none(fx_shaper *s)
{
    memset(s, 0, sizeof *s);
    s->kind = FX_SHAPER_NONE;
}

static int check_design(double w, double zeta, fx_err *err)
{
    if (!(w > 0) || !isfinite(w)) return fx_errf(err, FX_EINPUT, "shaper frequency %g rad/s: must be finite and > 0", w);
    if (!(zeta >= 0 && zeta < 1)) return fx_errf(err, FX_EINPUT, "shaper damping ratio %g: must be in [0, 1)", zeta);
    return FX_OK;
}

/* n impulses with weights c_k K^k (k = 0..n-1), spaced half a damped period. */
static int train(fx_shaper *s, int kind, double w, double zeta, const double *c, int n, fx_err *err)
{
    int rc = check_design(w, zeta, err);
    if (rc) return rc;
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->w = w;
    s->zeta = zeta;
    s->n = n;
    double K = exp(-zeta * M_PI / sqrt(1 - zeta * zeta)), dT = fx_shaper_half_period(w, zeta), sum = 0, Kk = 1;
    for (int k = 0; k < n; k++, Kk *= K) {
        s->amp[k] = c[k] * Kk;
        s->tau[k] = k * dT;
        sum += s->amp[k];
    }
    for (int k = 0; k < n; k++) s->amp[k] /= sum;
    s->duration = s->tau[n - 1];
    return FX_OK;
}

int fx_shaper_zv(fx_shaper *s, double w, double zeta, fx_err *err)
{
    return train(s, FX_SHAPER_ZV, w, zeta, (const double[]){1, 1}, 2, err);
}

int fx_shaper_zvd(fx_shaper *s, double w, double zeta, fx_err *err)
{
    return train(s, FX_SHAPER_ZVD, w, zeta, (const double[]){1, 2, 1}, 3, err);
}

int fx_shaper_ei(fx_shaper *s, double w, double zeta, double V, fx_err *err)
{
    if (!(V >= 0 && V < 1)) return fx_errf(err, FX_EINPUT, "EI tolerated vibration %g: must be in [0, 1)", V);
    int rc = train(s, FX_SHAPER_EI, w, zeta, (const double[]){(1 + V) / 4, (1 - V) / 2, (1 + V) / 4}, 3, err);
    if (!rc) s->vtol = V;
    return rc;
}

int fx_shaper_ramp(fx_shaper *s, double T, fx_err *err)
{
    if (!(T > 0) || !isfinite(T)) return fx_errf(err, FX_EINPUT, "ramp time %g s: must be finite and > 0", T);
    memset(s, 0, sizeof *s);
    s->kind = FX_SHAPER_RAMP;
    s->ramp = T;
    s->duration = T;
    return FX_OK;
}

int fx_shaper_profile(fx_shaper *s, const double *tau, const double *val, int n, fx_err *err)
{
    if (n < 2 || n > FX_SHAPER_MAX)
        return fx_errf(err, FX_EINPUT, "profile of %d points: must have 2 to %d", n, FX_SHAPER_MAX);
    if (tau[0] != 0) return fx_errf(err, FX_EINPUT, "profile starts at t = %g s: must start at 0", tau[0]);
    for (int k = 0; k < n; k++) {
        if (k > 0 && !(tau[k] > tau[k - 1]) )
            return fx_errf(err, FX_EINPUT, "profile time %g s after %g s: times must increase", tau[k], tau[k - 1]);
        if (!isfinite(tau[k])) return fx_errf(err, FX_EINPUT, "profile time %g s: must be finite", tau[k]);
        if (!(val[k] >= 0 && val[k] <= 1))
            return fx_errf(err, FX_EINPUT, "profile value %g at t = %g s: must be in [0, 1]", val[k], tau[k]);
    }
    memset(s, 0, sizeof *s);
    s->kind = FX_SHAPER_PROFILE;
    s->n = n;
    memcpy(s->tau, tau, (size_t)n * sizeof *tau);
    memcpy(s->amp, val, (size_t)n * sizeof *val);
    s->duration = tau[n - 1];
    return FX_OK;
}

int fx_shaper_profile_parse(fx_shaper *s, const char *key, const char *text, fx_err *err)
{
    double t[FX_SHAPER_MAX], v[FX_SHAPER_MAX];
    int n = 0;
    const char *p = text;
    for (;;) {
        while (*p == ' ' || *p == ';' || *p == '\t') p++;
        if (!*p) break;
        if (n == FX_SHAPER_MAX)
            return fx_errf(err, FX_EINPUT, "%s = %s: more than %d points", key, text, FX_SHAPER_MAX);
        char *end;
        t[n] = strtod(p, &end);
        if (end == p || *end != ',') return fx_errf(err, FX_EINPUT, "%s = %s: expected pairs t,s separated by spaces", key, text);
        p = end + 1;
        v[n] = strtod(p, &end);
        if (end == p || (*end && *end != ' ' && *end != ';' && *end != '\t'))
            return fx_errf(err, FX_EINPUT, "%s = %s: expected pairs t,s separated by spaces", key, text);
        p = end;
        n++;
    }
    fx_err e2 = {{0}};
    int rc = fx_shaper_profile(s, t, v, n, &e2);
    if (rc) return fx_errf(err, rc, "%s = %s: %s", key, text, e2.msg);
    return FX_OK;
}

/* Profile interpolation P(tau), tau >= 0. */
static double profile_at(const fx_shaper *s, double tau)
{
    if (tau >= s->tau[s->n - 1]) return s->amp[s->n - 1];
    int k = 1;
    while (s->tau[k] <= tau) k++;
    double a = s->tau[k - 1], b = s->tau[k];
    return s->amp[k - 1] + (s->amp[k] - s->amp[k - 1]) * (tau - a) / (b - a);
}

double fx_shaper_step(const fx_shaper *s, double tau)
{
    if (tau < 0) return 0;
    switch (s->kind) {
    case FX_SHAPER_RAMP: return tau >= s->ramp ? 1.0 : tau / s->ramp;
    case FX_SHAPER_ZV:
    case FX_SHAPER_ZVD:
    case FX_SHAPER_EI: {
        if (tau >= s->tau[s->n - 1]) return 1.0; /* exactly 1 once every impulse has acted */
        double g = 0;
        for (int i = 0; i < s->n && s->tau[i] <= tau; i++) g += s->amp[i];
        return g;
    }
    case FX_SHAPER_PROFILE: return profile_at(s, tau);
    default: return 1.0;
    }
}

static double cosine(double T, double tau)
{
    if (!(T > 0)) return tau >= 0 ? 1.0 : 0.0;
    double x = tau / T;
    return x >= 1 ? 1.0 : x <= 0 ? 0.0 : 0.5 * (1 - cos(M_PI * x));
}

double fx_shaper_cosine_ramp(const fx_shaper *s, double T, double tau)
{
    if (s->kind != FX_SHAPER_ZV && s->kind != FX_SHAPER_ZVD && s->kind != FX_SHAPER_EI) return cosine(T, tau);
    double g = 0;
    for (int i = 0; i < s->n; i++) g += s->amp[i] * cosine(T, tau - s->tau[i]);
    return g;
}

double fx_shaper_scale(const fx_shaper *s, double t_on, double t_off, double t)
{
    if (s->kind == FX_SHAPER_NONE || s->kind == FX_SHAPER_PROFILE) {
        if (!(t >= t_on && t < t_off)) return 0;
        return s->kind == FX_SHAPER_NONE ? 1.0 : profile_at(s, t - t_on);
    }
    double v = fx_shaper_step(s, t - t_on) - (isfinite(t_off) ? fx_shaper_step(s, t - t_off) : 0);
    return v < 0 ? 0 : v > 1 ? 1 : v; /* only round-off can leave [0, 1] */
}

/* Times where s is not linear: every impulse of the step up and down, the
 * ramp's corners, the profile's points. */
static int breakpoints(const fx_shaper *s, double t_on, double t_off, double *b)
{
    int n = 0;
    double edge[2] = {t_on, t_off};
    for (int e = 0; e < 2; e++) {
        if (!isfinite(edge[e])) continue;
        switch (s->kind) {
        case FX_SHAPER_RAMP: b[n++] = edge[e]; b[n++] = edge[e] + s->ramp; break;
        case FX_SHAPER_ZV:
        case FX_SHAPER_ZVD:
        case FX_SHAPER_EI:
            for (int i = 0; i < s->n; i++) b[n++] = edge[e] + s->tau[i];
            break;
        case FX_SHAPER_PROFILE:
            if (e == 0)
                for (int i = 0; i < s->n; i++) b[n++] = edge[e] + s->tau[i];
            else b[n++] = edge[e];
            break;
        default: b[n++] = edge[e]; break;
        }
    }
    return n;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double fx_shaper_scale_mean(const fx_shaper *s, double t_on, double t_off, double t0, double t1)
{
    double b[2 * FX_SHAPER_MAX + 4], cut[2 * FX_SHAPER_MAX + 6];
    int nb = breakpoints(s, t_on, t_off, b), nc = 0;
    cut[nc++] = t0;
    for (int i = 0; i < nb; i++)
        if (b[i] > t0 && b[i] < t1) cut[nc++] = b[i];
    if (nc == 1) return fx_shaper_scale(s, t_on, t_off, 0.5 * (t0 + t1)); /* linear over the whole step */
    qsort(cut + 1, (size_t)(nc - 1), sizeof *cut, cmp_d);
    cut[nc++] = t1;
    /* s is linear between cuts: the midpoint rule is exact, and a midpoint
     * never sits on a jump */
    double sum = 0;
    for (int i = 0; i + 1 < nc; i++)
        if (cut[i + 1] > cut[i]) sum += (cut[i + 1] - cut[i]) * fx_shaper_scale(s, t_on, t_off, 0.5 * (cut[i] + cut[i + 1]));
    return sum / (t1 - t0);
}

double fx_shaper_delay(const fx_shaper *s)
{
    double d = 0;
    switch (s->kind) {
    case FX_SHAPER_RAMP: return 0.5 * s->ramp;
    case FX_SHAPER_ZV:
    case FX_SHAPER_ZVD:
    case FX_SHAPER_EI:
        for (int i = 0; i < s->n; i++) d += s->amp[i] * s->tau[i];
        return d;
    case FX_SHAPER_PROFILE: /* trapezoids of 1 - P */
        for (int k = 1; k < s->n; k++) d += (s->tau[k] - s->tau[k - 1]) * (1 - 0.5 * (s->amp[k] + s->amp[k - 1]));
        return d;
    default: return 0;
    }
}

double fx_shaper_residual(const fx_shaper *s, double w, double zeta)
{
    double wd = fx_shaper_wd(w, zeta), a = zeta * w;
    double complex lam = a + I * wd, z = 0;
    double tend = s->duration, norm = 1;
    switch (s->kind) {
    case FX_SHAPER_ZV:
    case FX_SHAPER_ZVD:
    case FX_SHAPER_EI:
        for (int i = 0; i < s->n; i++) z += s->amp[i] * cexp(lam * (s->tau[i] - tend));
        break;
    case FX_SHAPER_RAMP: /* g' = 1/T on [0, T] */
        z = (1 - cexp(-lam * tend)) / (lam * s->ramp);
        break;
    case FX_SHAPER_PROFILE: /* the jump at 0, then each segment's slope */
        z = s->amp[0] * cexp(-lam * tend);
        for (int k = 1; k < s->n; k++) {
            double c = (s->amp[k] - s->amp[k - 1]) / (s->tau[k] - s->tau[k - 1]);
            z += c * (cexp(lam * (s->tau[k] - tend)) - cexp(lam * (s->tau[k - 1] - tend))) / lam;
        }
        norm = s->amp[s->n - 1];
        break;
    default: return 1.0;
    }
    return norm > 0 ? cabs(z) / norm : NAN;
}
