/* engine/record.c — CSV, events and JSON recorders. */
#include "record.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "numfmt.h"

enum { CSV_BUF = 1 << 18 };

int fx_csv_open(fx_csv *c, const char *path, const char *const *cols, int ncols, fx_err *err)
{
    c->buf = NULL;
    c->len = 0;
    snprintf(c->path, sizeof c->path, "%s", path);
    c->f = fopen(path, "w");
    if (!c->f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    c->ncols = ncols;
    c->row_max = (size_t)(ncols > 0 ? ncols : 1) * (FX_NUMFMT_MAX + 1) + 1; /* values, commas, newline */
    c->cap = c->row_max > CSV_BUF ? c->row_max : CSV_BUF;
    if (!(c->buf = malloc(c->cap))) return fx_errf(err, FX_ENOMEM, "%s: out of memory for its buffer", path);
    for (int i = 0; i < ncols; i++) fprintf(c->f, "%s%s", i ? "," : "", cols[i]);
    fputc('\n', c->f);
    if (ferror(c->f)) return fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno));
    return FX_OK;
}

/* The buffered rows into the stream; nonzero (errno set) when that failed. */
static int csv_drain(fx_csv *c)
{
    size_t n = c->len;
    c->len = 0;
    return (n && fwrite(c->buf, 1, n, c->f) != n) || ferror(c->f);
}

/* The one write path of a row: the shortest round-trip text of each value
 * (engine/numfmt.h, fx_fmt_row), straight into the buffer. */
int fx_csv_row(fx_csv *c, const double *v)
{
    if (c->cap - c->len < c->row_max && csv_drain(c)) return FX_EIO;
    c->len += fx_fmt_row(c->buf + c->len, v, c->ncols);
    return FX_OK;
}

size_t fx_csv_stage(fx_csv *c, const double *v, int *odd)
{
    if (c->cap - c->len < c->row_max) return 0;
    return fx_fmt_row_odd(c->buf + c->len, v, c->ncols, odd);
}

/* fclose's result, and ferror's before it: errno from whichever failed. */
static int close_checked(FILE *f, const char *path, fx_err *err)
{
    errno = 0;
    int bad = fflush(f) != 0 || ferror(f);
    int e = errno;
    if (fclose(f) != 0 && !bad) { bad = 1; e = errno; }
    if (!bad) return FX_OK;
    return fx_errf(err, FX_EIO, "%s: write failed (%s)", path, e ? strerror(e) : "I/O error");
}

int fx_csv_close(fx_csv *c, fx_err *err)
{
    int rc = FX_OK;
    if (c->f) {
        errno = 0;
        int bad = csv_drain(c), e = errno;
        if (bad && e) { /* the last rows' write failed: its reason (the close would not know it) */
            close_checked(c->f, c->path, NULL);
            rc = fx_errf(err, FX_EIO, "%s: write failed (%s)", c->path, strerror(e));
        } else rc = close_checked(c->f, c->path, err);
    }
    free(c->buf);
    c->buf = NULL;
    c->f = NULL;
    return rc;
}

int fx_events_open(fx_events_file *ev, const char *path, fx_err *err)
{
    ev->written = 0;
    ev->failed = 0;
    snprintf(ev->path, sizeof ev->path, "%s", path);
    ev->f = fopen(path, "w");
    if (!ev->f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    fprintf(ev->f, "t,kind,detail\n");
    if (ferror(ev->f)) return fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno));
    return FX_OK;
}

int fx_events_flush(fx_events_file *ev, const fx_world *w, fx_err *err)
{
    if (!ev->f) return FX_OK;
    if (ev->failed) return fx_errf(err, FX_EIO, "%s: write failed earlier", ev->path);
    if (ev->written == w->nevents) return FX_OK;
    for (; ev->written < w->nevents; ev->written++) {
        const fx_event *e = &w->events[ev->written];
        fprintf(ev->f, "%.6f,%s,%s\n", e->t, e->kind, e->detail);
    }
    errno = 0;
    if (fflush(ev->f) != 0 || ferror(ev->f)) {
        ev->failed = 1;
        return fx_errf(err, FX_EIO, "%s: write failed (%s)", ev->path, errno ? strerror(errno) : "I/O error");
    }
    return FX_OK;
}

int fx_events_close(fx_events_file *ev, const fx_world *w, fx_err *err)
{
    int rc = w ? fx_events_flush(ev, w, err) : FX_OK;
    if (ev->f) {
        int rc2 = close_checked(ev->f, ev->path, rc ? NULL : err);
        if (!rc) rc = rc2;
    }
    ev->f = NULL;
    return rc;
}

void fx_json_num(cJSON *o, const char *key, double v)
{
    if (isfinite(v)) cJSON_AddNumberToObject(o, key, v);
    else cJSON_AddNullToObject(o, key);
}

cJSON *fx_summary_new(const char *scenario, const fx_config *cfg)
{
    cJSON *s = cJSON_CreateObject();
    cJSON_AddStringToObject(s, "scenario", scenario);
    cJSON_AddStringToObject(s, "version", FX_VERSION);
    cJSON *p = cJSON_AddObjectToObject(s, "parameters");
    for (int i = 0; i < cfg->n; i++) {
        const fx_param_def *d = &cfg->defs[i];
        const fx_value *v = &cfg->vals[i];
        if (d->key[0] == 'c' && !strcmp(d->key, "case")) cJSON_AddNumberToObject(s, "case", v->v[0]);
        switch (d->type) {
        case FX_T_STRING: cJSON_AddStringToObject(p, d->key, v->s); break;
        case FX_T_INT: cJSON_AddNumberToObject(p, d->key, v->v[0]); break;
        case FX_T_DOUBLE:
            if (isinf(v->v[0])) cJSON_AddStringToObject(p, d->key, "inf");
            else cJSON_AddNumberToObject(p, d->key, v->v[0]);
            break;
        case FX_T_VEC3: cJSON_AddItemToObject(p, d->key, cJSON_CreateDoubleArray(v->v, 3)); break;
        }
    }
    return s;
}

int fx_summary_write(cJSON *s, const char *path, fx_err *err)
{
    char *txt = cJSON_Print(s);
    if (!txt) return fx_errf(err, FX_ENOMEM, "summary: out of memory");
    FILE *f = fopen(path, "w");
    int rc = FX_OK;
    if (!f) rc = fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    else {
        fprintf(f, "%s\n", txt);
        rc = close_checked(f, path, err);
    }
    cJSON_free(txt);
    return rc;
}
