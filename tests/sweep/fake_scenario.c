/* tests/sweep/fake_scenario.c — a tiny scenario executable that honours
 * the command-line contract of README.md, for testing flexode-sweep without the
 * physics: its outputs are closed-form functions of its keys, and it fails,
 * crashes or dawdles on request, deterministically.
 *   keys: x, y (numbers, default 1 and 2), v (vector a,b,c, default 0,0,0),
 *         mode (ok | numeric | crash), sleep (s, default 0)
 *   summary.json: f = x*y + v[0], g = (x-1)^2 + (y-2)^2, arr = [x, y or null
 *         when y <= 0], steps = duration/1 ms, plus the parameters.
 *   $FLEXODE_FAKE_LOG: appends "start P" and "end P" (P = $FLEXODE_SWEEP_POINT)
 *         so tests can count how often each point ran. */
#include <errno.h>
#include <fcntl.h>
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct fake {
    double x, y, v[3], sleep_s, duration;
    char mode[16];
    const char *out;
    int quiet;
} fake;

static int input_error(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "fake: ");
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\n");
    return 2;
}

static int num(const char *key, const char *v, double *out)
{
    char *end;
    *out = strtod(v, &end);
    if (end == v || *end || !isfinite(*out)) return input_error("%s = %s: not a finite number", key, v);
    return 0;
}

static int set_key(fake *f, const char *key, const char *v)
{
    if (!strcmp(key, "x")) return num(key, v, &f->x);
    if (!strcmp(key, "y")) return num(key, v, &f->y);
    if (!strcmp(key, "sleep")) return num(key, v, &f->sleep_s);
    if (!strcmp(key, "v")) {
        if (sscanf(v, "%lf,%lf,%lf", &f->v[0], &f->v[1], &f->v[2]) != 3) return input_error("%s = %s: not a vector x,y,z", key, v);
        return 0;
    }
    if (!strcmp(key, "mode")) {
        if (strcmp(v, "ok") && strcmp(v, "numeric") && strcmp(v, "crash")) return input_error("%s = %s: not ok, numeric or crash", key, v);
        snprintf(f->mode, sizeof f->mode, "%s", v);
        return 0;
    }
    return input_error("%s = %s: unknown key", key, v);
}

static int read_config(fake *f, const char *path)
{
    config_t cf;
    config_init(&cf);
    int rc = 0;
    double d;
    const char *s;
    if (!config_read_file(&cf, path)) rc = input_error("--config %s: %s", path, config_error_text(&cf));
    if (!rc && config_lookup_float(&cf, "x", &d)) f->x = d;
    if (!rc && config_lookup_float(&cf, "y", &d)) f->y = d;
    if (!rc && config_lookup_string(&cf, "mode", &s)) rc = set_key(f, "mode", s);
    config_destroy(&cf);
    return rc;
}

static int parse(fake *f, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(o, "--quiet")) { f->quiet = 1; continue; }
        if (!v) return input_error("%s: needs a value%s", o, "");
        i++;
        if (!strcmp(o, "--out")) f->out = v;
        else if (!strcmp(o, "--duration")) {
            if (num(o, v, &f->duration) || f->duration <= 0) return input_error("--duration = %s: must be > 0 (s)%s", v, "");
        } else if (!strcmp(o, "--config")) {
            if (read_config(f, v)) return 2;
        } else if (!strcmp(o, "--set")) {
            char key[128];
            const char *eq = strchr(v, '=');
            if (!eq || eq - v >= (long)sizeof key) return input_error("--set %s: must read key=value%s", v, "");
            snprintf(key, sizeof key, "%.*s", (int)(eq - v), v);
            if (set_key(f, key, eq + 1)) return 2;
        } else if (strcmp(o, "--dt") != 0) return input_error("%s: unknown option%s", o, "");
    }
    if (!f->out) return input_error("--out: missing%s%s", "", "");
    return 0;
}

static void log_line(const char *what)
{
    const char *path = getenv("FLEXODE_FAKE_LOG"), *pt = getenv("FLEXODE_SWEEP_POINT");
    if (!path) return;
    char line[64];
    int n = snprintf(line, sizeof line, "%s %s\n", what, pt ? pt : "-");
    int fd = open(path, O_WRONLY | O_APPEND | O_CREAT, 0666);
    if (fd >= 0 && write(fd, line, (size_t)n) != n) fd = fd + 0;
    if (fd >= 0) close(fd);
}

static FILE *out_file(const fake *f, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", f->out, name);
    return fopen(path, "w");
}

static int write_outputs(const fake *f)
{
    FILE *s = out_file(f, "summary.json"), *c = out_file(f, "run.cfg");
    FILE *t = out_file(f, "timeseries.csv"), *e = out_file(f, "events.csv");
    if (!s || !c || !t || !e) return input_error("--out %s: %s", f->out, strerror(errno));
    fprintf(c, "x = %.17g;\ny = %.17g;\nv = [%.17g, %.17g, %.17g];\nmode = \"%s\";\nduration = %.17g;\n",
            f->x, f->y, f->v[0], f->v[1], f->v[2], f->mode, f->duration);
    fprintf(t, "t,f\n0,0\n%.17g,%.17g\n", f->duration, f->x * f->y);
    fprintf(e, "t,kind,detail\n");
    fprintf(s, "{\n\"scenario\": \"fake\",\n\"parameters\": {\"x\": %.17g, \"y\": %.17g, \"v\": [%.17g, %.17g, %.17g]},\n",
            f->x, f->y, f->v[0], f->v[1], f->v[2]);
    fprintf(s, "\"f\": %.17g,\n\"g\": %.17g,\n", f->x * f->y + f->v[0], (f->x - 1) * (f->x - 1) + (f->y - 2) * (f->y - 2));
    if (f->y > 0) fprintf(s, "\"arr\": [%.17g, %.17g],\n", f->x, f->y);
    else fprintf(s, "\"arr\": [%.17g, null],\n", f->x);
    fprintf(s, "\"steps\": %.0f,\n\"wall_s\": 0\n}\n", f->duration / 1e-3);
    fclose(s); fclose(c); fclose(t); fclose(e);
    return 0;
}

int main(int argc, char **argv)
{
    fake f = {.x = 1, .y = 2, .duration = 1, .mode = "ok"};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) { puts("usage: fake_scenario [--set key=value]... --out DIR"); return 0; }
        if (!strcmp(argv[i], "--version")) { puts("fake_scenario 1"); return 0; }
    }
    int rc = parse(&f, argc, argv);
    if (rc) return rc;
    mkdir(f.out, 0777);
    log_line("start");
    if (f.sleep_s > 0) {
        struct timespec ts = {(time_t)f.sleep_s, (long)((f.sleep_s - floor(f.sleep_s)) * 1e9)};
        nanosleep(&ts, NULL);
    }
    if (!strcmp(f.mode, "crash")) abort();
    if (!strcmp(f.mode, "numeric")) {
        fprintf(stderr, "fake: step 3: element fake: NaN in the state\n");
        return 1;
    }
    if ((rc = write_outputs(&f))) return rc;
    if (!f.quiet) printf("fake: done\n");
    log_line("end");
    return 0;
}
