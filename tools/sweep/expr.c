/* tools/sweep/expr.c — outputs of summary.json and the failure criterion.
 *
 * An output ref is `name` or `name[i]` (i from 0); a dotted name first matches
 * a key spelled with the dots, else descends into objects ("a.b" -> a -> b).
 * The failure criterion `fail_if` is a tiny boolean language:
 *   expr := and { "||" and }     and := cmp { "&&" cmp }
 *   cmp  := "(" expr ")" | ref op rhs      op := < <= > >= == !=
 *   rhs  := number | inf | -inf | null
 * A missing output reads as null. Comparisons with null other than == / !=
 * are "unknown"; || and && use three-valued logic (unknown || true = true). */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

enum { E_OR, E_AND, E_CMP };
enum { OP_LT, OP_LE, OP_GT, OP_GE, OP_EQ, OP_NE };

struct sw_expr {
    int kind;
    sw_expr *l, *r;      /* E_OR, E_AND */
    char ref[SW_KEY_MAX]; /* E_CMP */
    int op;
    int rhs_null;
    double rhs;
};

/* Splits "name[i]" into name and index (-1 without brackets). */
static int ref_split(const char *ref, char *name, size_t n, long *idx)
{
    size_t len = strcspn(ref, "[");
    if (len == 0 || len >= n) return -1;
    for (size_t i = 0; i < len; i++)
        if (!isalnum((unsigned char)ref[i]) && ref[i] != '_' && ref[i] != '.' && ref[i] != '-') return -1;
    memcpy(name, ref, len);
    name[len] = '\0';
    *idx = -1;
    if (!ref[len]) return 0;
    char *end;
    *idx = strtol(ref + len + 1, &end, 10);
    if (end == ref + len + 1 || *idx < 0 || strcmp(end, "]") != 0) return -1;
    return 0;
}

int sw_ref_check(const char *ref, fx_err *err)
{
    char name[SW_KEY_MAX];
    long idx;
    if (ref_split(ref, name, sizeof name, &idx) != 0)
        return fx_errf(err, FX_EINPUT, "not an output name (name or name[index], index from 0)");
    return FX_OK;
}

static const cJSON *lookup_path(const cJSON *obj, const char *path)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, path);
    if (it) return it;
    for (const char *dot = strchr(path, '.'); dot; dot = strchr(dot + 1, '.')) {
        char head[SW_KEY_MAX];
        snprintf(head, sizeof head, "%.*s", (int)(dot - path), path);
        const cJSON *sub = cJSON_GetObjectItemCaseSensitive(obj, head);
        if (cJSON_IsObject(sub) && (it = lookup_path(sub, dot + 1))) return it;
    }
    return NULL;
}

const void *sw_ref_lookup(const void *obj, const char *ref, int *bad)
{
    char name[SW_KEY_MAX];
    long idx;
    *bad = ref_split(ref, name, sizeof name, &idx) != 0;
    if (*bad || !obj) return NULL;
    const cJSON *it = lookup_path(obj, name);
    if (it && idx >= 0) it = cJSON_IsArray(it) ? cJSON_GetArrayItem(it, (int)idx) : NULL;
    return it;
}

/* ---- parser: recursive descent over a cursor ---- */

typedef struct cursor {
    const char *p;
    fx_err *err;
} cursor;

static void skip(cursor *c) { while (isspace((unsigned char)*c->p)) c->p++; }

static int eat(cursor *c, const char *tok)
{
    skip(c);
    size_t n = strlen(tok);
    if (strncmp(c->p, tok, n) != 0) return 0;
    c->p += n;
    return 1;
}

static int parse_or(cursor *c, sw_expr **out);

static int parse_rhs(cursor *c, sw_expr *e)
{
    skip(c);
    if (eat(c, "null")) { e->rhs_null = 1; return FX_OK; }
    if (eat(c, "-inf")) { e->rhs = -INFINITY; return FX_OK; }
    if (eat(c, "inf")) { e->rhs = INFINITY; return FX_OK; }
    char *end;
    e->rhs = strtod(c->p, &end);
    if (end == c->p || isalpha((unsigned char)*end))
        return fx_errf(c->err, FX_EINPUT, "at \"%s\": expected a number, inf or null", c->p);
    c->p = end;
    return FX_OK;
}

static int parse_cmp(cursor *c, sw_expr **out)
{
    static const char *const ops[] = {"<=", ">=", "==", "!=", "<", ">"};
    static const int codes[] = {OP_LE, OP_GE, OP_EQ, OP_NE, OP_LT, OP_GT};
    if (eat(c, "(")) {
        int rc = parse_or(c, out);
        if (!rc && !eat(c, ")")) rc = fx_errf(c->err, FX_EINPUT, "at \"%s\": expected ')'", c->p);
        return rc;
    }
    sw_expr *e = calloc(1, sizeof *e);
    if (!(*out = e)) return FX_ENOMEM;
    e->kind = E_CMP;
    skip(c);
    size_t n = strcspn(c->p, " \t<>=!()|&");
    if (n == 0 || n >= sizeof e->ref) return fx_errf(c->err, FX_EINPUT, "at \"%s\": expected an output name", c->p);
    memcpy(e->ref, c->p, n);
    c->p += n;
    if (sw_ref_check(e->ref, c->err)) return fx_errf(c->err, FX_EINPUT, "\"%s\": not an output name", e->ref);
    int k = 0;
    while (k < 6 && !eat(c, ops[k])) k++;
    if (k == 6) return fx_errf(c->err, FX_EINPUT, "at \"%s\": expected < <= > >= == or !=", c->p);
    e->op = codes[k];
    int rc = parse_rhs(c, e);
    if (!rc && e->rhs_null && e->op != OP_EQ && e->op != OP_NE)
        rc = fx_errf(c->err, FX_EINPUT, "\"%s\": null compares only with == or !=", e->ref);
    return rc;
}

static int parse_chain(cursor *c, sw_expr **out, int kind)
{
    const char *tok = kind == E_OR ? "||" : "&&";
    int rc = kind == E_OR ? parse_chain(c, out, E_AND) : parse_cmp(c, out);
    while (!rc && eat(c, tok)) {
        sw_expr *e = calloc(1, sizeof *e);
        if (!e) return FX_ENOMEM;
        e->kind = kind;
        e->l = *out;
        *out = e;
        rc = kind == E_OR ? parse_chain(c, &e->r, E_AND) : parse_cmp(c, &e->r);
    }
    return rc;
}

static int parse_or(cursor *c, sw_expr **out) { return parse_chain(c, out, E_OR); }

int sw_expr_parse(sw_expr **e, const char *text, fx_err *err)
{
    cursor c = {text, err};
    *e = NULL;
    int rc = parse_or(&c, e);
    skip(&c);
    if (!rc && *c.p) rc = fx_errf(err, FX_EINPUT, "at \"%s\": expected || or && or the end", c.p);
    if (rc) {
        sw_expr_free(*e);
        *e = NULL;
    }
    return rc;
}

void sw_expr_free(sw_expr *e)
{
    if (!e) return;
    sw_expr_free(e->l);
    sw_expr_free(e->r);
    free(e);
}

static int eval_cmp(const sw_expr *e, const cJSON *sum)
{
    int bad;
    const cJSON *it = sw_ref_lookup(sum, e->ref, &bad);
    int is_null = !it || cJSON_IsNull(it);
    if (e->rhs_null) return (e->op == OP_EQ) == is_null;
    double v;
    if (cJSON_IsNumber(it)) v = it->valuedouble;
    else if (cJSON_IsBool(it)) v = cJSON_IsTrue(it);
    else return -1;
    switch (e->op) {
    case OP_LT: return v < e->rhs;
    case OP_LE: return v <= e->rhs;
    case OP_GT: return v > e->rhs;
    case OP_GE: return v >= e->rhs;
    case OP_EQ: return v == e->rhs;
    default: return v != e->rhs;
    }
}

int sw_expr_eval(const sw_expr *e, const void *sum)
{
    if (e->kind == E_CMP) return eval_cmp(e, sum);
    int a = sw_expr_eval(e->l, sum), b = sw_expr_eval(e->r, sum);
    if (e->kind == E_OR) return (a == 1 || b == 1) ? 1 : (a == 0 && b == 0) ? 0 : -1;
    return (a == 0 || b == 0) ? 0 : (a == 1 && b == 1) ? 1 : -1;
}

int sw_expr_threshold(const sw_expr *e, const char **name, double *level)
{
    if (!e || e->kind != E_CMP || e->rhs_null || e->op == OP_EQ || e->op == OP_NE) return 0;
    *name = e->ref;
    *level = e->rhs;
    return 1;
}
