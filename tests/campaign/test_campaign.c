/* tests/campaign/test_campaign.c BIN WORKDIR MODE — flexode-campaign's
 * bookkeeping, momentum exchange and stopping rule, read from the
 * campaign.json of real runs (a cheap sweeper: --model 2d, an 11-node string).
 * Oracles: docs/campaign.md ("Fuel bookkeeping", "Momentum exchange",
 * "Stopping rule"); the sweeper's own model is docs/model.md §5.
 *   MODE fuel:     fuel used = sum of transfers + captures + recoveries (1e-9),
 *                  each burn's fuel by the rocket equation (1e-9), the debris's
 *                  orbit after agrees with the capture's own summary.
 *   MODE momentum: m_d dv_d + dp_sweeper = thrust impulse - propellant momentum
 *                  (1e-9) without relative gravity; with HCW gravity the same
 *                  balance is off by the gravity impulse (negative control).
 *   MODE stop:     the campaign goes / stops at the right target with the fuel
 *                  just above / below what the next leg needs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "check.h"

#define G0 9.80665 /* m/s^2, standard gravity */

static const char *bin, *work;

static const char sweeper2d[] = "sweeper = { model = \"2d\"; membrane = { nodes = 11; }; };\n";

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) { perror(path); exit(1); }
    fputs(text, f);
    fclose(f);
}

static cJSON *read_json(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return NULL;
    static char buf[1 << 22];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return cJSON_Parse(buf);
}

/* Runs the campaign file cfg with extra args into WORK/out; its campaign.json. */
static cJSON *run(const char *cfg, const char *out, const char *extra)
{
    char cmd[4096], path[1024];
    snprintf(cmd, sizeof cmd, "rm -rf '%s/%s' && '%s' '%s/%s' --quiet --out '%s/%s' %s", work, out, bin, work, cfg, work, out,
             extra ? extra : "");
    int rc = system(cmd);
    CHECK(rc == 0, "%s exits 0 (got %d)", cmd, rc);
    snprintf(path, sizeof path, "%s/%s/campaign.json", work, out);
    cJSON *j = read_json(path);
    CHECK(j != NULL, "%s readable", path);
    if (!j) exit(fx_check_report());
    return j;
}

static double num(const cJSON *o, const char *path)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", path);
    const cJSON *c = o;
    for (char *save = NULL, *k = strtok_r(buf, ".", &save); k && c; k = strtok_r(NULL, ".", &save))
        c = cJSON_GetObjectItemCaseSensitive(c, k);
    if (!cJSON_IsNumber(c)) {
        printf("FAIL missing number %s\n", path);
        fx_check_fail++;
        return NAN;
    }
    return c->valuedouble;
}

static const cJSON *leg(const cJSON *j, int k)
{
    return cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(j, "legs"), k);
}

static int flag(const cJSON *o, const char *key)
{
    return cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, key));
}

static double rocket(double m, double dv, double isp)
{
    return m * (1 - exp(-dv / (isp * G0)));
}

static const char two_targets[] =
    "fuel = 150.0;\n"
    "parking = { altitude = 600e3; inclination = 98.0; raan = 0.0; };\n"
    "targets = (\n"
    "  { name = \"a\"; mass = 1000.0; altitude = 700e3; inclination = 98.1; raan = 0.5; phase = 30.0; },\n"
    "  { name = \"b\"; mass = 500.0; altitude = 720e3; inclination = 98.1; raan = 0.6; phase = -20.0; }\n"
    ");\n";

static void test_fuel(void)
{
    char cfg[2048], path[1024];
    snprintf(cfg, sizeof cfg, "%s%s", sweeper2d, two_targets);
    snprintf(path, sizeof path, "%s/fuel.cfg", work);
    write_file(path, cfg);
    cJSON *j = run("fuel.cfg", "fuel", NULL);
    double dry = num(j, "dry_mass"), isp = num(j, "isp"), sum = 0, used = num(j, "fuel_used");
    CHECK(num(j, "attempted") == 2, "both targets attempted (%g)", num(j, "attempted"));
    for (int k = 0; k < 2; k++) {
        const cJSON *L = leg(j, k);
        /* docs/campaign.md "Transfer legs": fuel = (dry + fuel) (1 - exp(-dv / (Isp g0))) */
        double fb = num(L, "fuel_before"), ft = num(L, "transfer.fuel");
        double want = rocket(dry + fb, num(L, "transfer.dv"), isp);
        CHECK_NEAR(ft, want, 1e-9 * want, "transfer fuel by the rocket equation, kg");
        CHECK_NEAR(num(L, "fuel_after_transfer"), fb - ft, 1e-9 * fb, "fuel after the transfer, kg");
        /* the capture starts with what the transfer left, split over the modules */
        CHECK_NEAR(num(L, "capture.fuel_start"), fb - ft, 1e-12 * fb, "capture starts with the fuel left, kg");
        double fc = num(L, "capture.fuel");
        snprintf(path, sizeof path, "%s/fuel/captures/%02d-%s/summary.json", work, k + 1, k ? "b" : "a");
        cJSON *s = read_json(path);
        CHECK(s != NULL, "capture summary %s", path);
        if (s) {
            CHECK_NEAR(fc, num(s, "fuel_used_total"), 1e-12 * fc, "capture fuel = the capture's own summary, kg");
            /* the same orbit two ways: rotated 3-d elements vs the sweeper's in-plane perigee */
            CHECK_NEAR(num(L, "debris_orbit_after.perigee_km"), num(s, "perigee_after_km"), 1e-6,
                       "debris perigee after, campaign vs capture summary, km");
            cJSON_Delete(s);
        }
        double fr = num(L, "recovery.fuel"), want_r = rocket(dry + num(L, "fuel_after_capture"), num(L, "recovery.dv"), isp);
        CHECK_NEAR(fr, want_r, 1e-9 * want_r, "recovery fuel by the rocket equation, kg");
        sum += ft + fc + fr;
    }
    /* docs/campaign.md "Fuel bookkeeping" */
    CHECK_NEAR(used, sum, 1e-9 * used, "fuel used = sum of transfers + captures + recoveries, kg");
    CHECK_NEAR(num(j, "fuel_initial") - num(j, "fuel_left"), used, 1e-9 * used, "fuel initial - left = used, kg");
    /* negative control for the momentum test: with HCW gravity the balance is off */
    double res = num(leg(j, 0), "capture.momentum_residual_rel");
    CHECK(res > 1e-3, "negative control: HCW gravity's impulse shows in the momentum balance (%g)", res);
    cJSON_Delete(j);
}

static void test_momentum(void)
{
    char cfg[2048], path[1024];
    snprintf(cfg, sizeof cfg, "%s%s", sweeper2d, two_targets);
    snprintf(path, sizeof path, "%s/mom.cfg", work);
    write_file(path, cfg);
    cJSON *j = run("mom.cfg", "mom", "--set sweeper.orbit.gravity=none");
    for (int k = 0; k < 2; k++) {
        const cJSON *L = leg(j, k), *c = cJSON_GetObjectItemCaseSensitive(L, "capture");
        CHECK(flag(c, "ok"), "capture %d ok", k + 1);
        double md = num(c, "debris_mass"), lhs[3], rhs[3], nr = 0;
        const cJSON *dv = cJSON_GetObjectItemCaseSensitive(c, "debris_dv"), *dp = cJSON_GetObjectItemCaseSensitive(c, "sweeper_dp");
        const cJSON *J = cJSON_GetObjectItemCaseSensitive(c, "thrust_impulse"), *pp = cJSON_GetObjectItemCaseSensitive(c, "propellant_momentum");
        for (int i = 0; i < 3; i++) {
            /* docs/campaign.md "Momentum exchange": m_d dv_d + dP_s = J - p_prop */
            lhs[i] = md * cJSON_GetArrayItem(dv, i)->valuedouble + cJSON_GetArrayItem(dp, i)->valuedouble;
            rhs[i] = cJSON_GetArrayItem(J, i)->valuedouble - cJSON_GetArrayItem(pp, i)->valuedouble;
            nr += rhs[i] * rhs[i];
        }
        nr = sqrt(nr);
        for (int i = 0; i < 3; i++) CHECK_NEAR(lhs[i], rhs[i], 1e-9 * nr, "m_d dv_d + dp_s = J - p_prop, kg m/s");
        /* the debris gets the de-orbit dv along the burn: |dv_d| ~ dv_target (1 %) */
        double dvn = 0;
        for (int i = 0; i < 3; i++) dvn += pow(cJSON_GetArrayItem(dv, i)->valuedouble, 2);
        CHECK_NEAR(sqrt(dvn), num(c, "dv_target"), 0.01 * num(c, "dv_target"), "debris |dv| = the de-orbit dv (1 %), m/s");
    }
    cJSON_Delete(j);
}

/* docs/campaign.md "Stopping rule": go iff F - reserve >= need(F), need(F) =
 * (dry + F)(1 - e1) + margin ((dry + F) e1 + m_d)(1 - e2). */
static void test_stop(void)
{
    char cfg[2048], path[1024], extra[256];
    snprintf(cfg, sizeof cfg, "%s%s", sweeper2d, two_targets);
    snprintf(path, sizeof path, "%s/stop.cfg", work);
    write_file(path, cfg);
    /* one target: the fuel that exactly pays its leg, in closed form */
    cJSON *j = run("stop.cfg", "stop0", "--duration 2 --set campaign.order=1");
    double dry = num(j, "dry_mass"), isp = num(j, "isp"), nmod = num(j, "modules"), margin = 1.2, md = 1000;
    double e1 = exp(-num(leg(j, 0), "transfer.dv") / (isp * G0)), e2 = exp(-num(leg(j, 0), "dv_deorbit_analytic") / (isp * G0));
    double a = (1 - e1) + margin * e1 * (1 - e2), b = margin * md * (1 - e2), F = (a * dry + b) / (1 - a);
    cJSON_Delete(j);
    double fp = F / nmod * (1 + 1e-6);
    snprintf(extra, sizeof extra, "--duration 2 --set campaign.order=1 --set fuel=%.17g", fp);
    j = run("stop.cfg", "stop_above", extra);
    CHECK(flag(leg(j, 0), "attempted"), "fuel 1e-6 above the first leg's need: target 1 attempted");
    double need = a * (dry + nmod * fp) + b;
    CHECK_NEAR(num(leg(j, 0), "fuel_need"), need, 1e-9 * need, "need(F) = (dry + F)(1 - e1) + margin ((dry + F) e1 + m_d)(1 - e2), kg");
    cJSON_Delete(j);
    snprintf(extra, sizeof extra, "--duration 2 --set campaign.order=1 --set fuel=%.17g", F / nmod * (1 - 1e-6));
    j = run("stop.cfg", "stop_below", extra);
    CHECK(!flag(leg(j, 0), "attempted"), "fuel 1e-6 below: target 1 not attempted");
    CHECK(!strcmp(cJSON_GetObjectItemCaseSensitive(j, "stop_reason")->valuestring, "fuel"), "stop reason fuel");
    CHECK(num(j, "removed") == 0 && num(j, "fuel_left") == num(j, "fuel_initial"), "nothing removed, nothing spent");
    snprintf(path, sizeof path, "%s/stop_below/captures", work);
    FILE *f = fopen(path, "r");
    CHECK(!f, "no capture directory when nothing was attempted");
    if (f) fclose(f);
    cJSON_Delete(j);
    /* two targets: the second leg's need against what the first left, moved
     * by the reserve (full captures: the first leg must spend about what it
     * needed, or the reserve would stop it too) */
    j = run("stop.cfg", "stop2", NULL);
    double L1 = num(leg(j, 0), "fuel_after"), N2 = num(leg(j, 1), "fuel_need");
    CHECK(flag(leg(j, 1), "attempted"), "both attempted without a reserve");
    cJSON_Delete(j);
    for (int s = -1; s <= 1; s += 2) {
        snprintf(extra, sizeof extra, "--set campaign.reserve=%.17g", L1 - N2 + s * 1e-6 * N2);
        j = run("stop.cfg", s < 0 ? "stop2_above" : "stop2_below", extra);
        CHECK(flag(leg(j, 0), "attempted"), "target 1 attempted");
        CHECK_NEAR(num(leg(j, 0), "fuel_after"), L1, 1e-12 * L1, "the reserve does not change the first leg, kg");
        if (s < 0) {
            CHECK(flag(leg(j, 1), "attempted"), "usable fuel 1e-6 above the second leg's need: target 2 attempted");
        } else {
            CHECK(!flag(leg(j, 1), "attempted"), "usable fuel 1e-6 below: target 2 not attempted");
            const cJSON *st = cJSON_GetObjectItemCaseSensitive(j, "stop_target");
            CHECK(cJSON_IsString(st) && !strcmp(st->valuestring, "b"), "stops at target b");
        }
        cJSON_Delete(j);
    }
}

int main(int argc, char **argv)
{
    if (argc != 4) { fprintf(stderr, "usage: %s FLEXODE-CAMPAIGN WORKDIR fuel|momentum|stop\n", argv[0]); return 2; }
    bin = argv[1];
    work = argv[2];
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", work);
    if (system(cmd)) return 2;
    if (!strcmp(argv[3], "fuel")) test_fuel();
    else if (!strcmp(argv[3], "momentum")) test_momentum();
    else if (!strcmp(argv[3], "stop")) test_stop();
    else return 2;
    return fx_check_report();
}
