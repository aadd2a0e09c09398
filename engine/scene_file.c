/* engine/scene_file.c — the scene file (libconfig): read, write, key listing.
 *
 *   bodies = { tug = { mass = 500.0; ... }; debris = { ... }; };
 *   tethers = { main = { model = "spring"; a = "debris"; b = "tug"; ... }; };
 *   run = { duration = 200.0; dt = 0.002; };
 *
 * The reader goes through fx_scene_set, so a file, --set and the defaults are
 * checked by the same rows. The writer prints every key of every element
 * (17 significant digits, fx_param_format), so a run.cfg rebuilds the scene
 * exactly: read -> write -> read -> write gives the same bytes. */
#include "scene.h"

#include <errno.h>
#include <libconfig.h>
#include <stdio.h>
#include <string.h>

/* A scalar libconfig setting as --set text. */
static int leaf_text(const config_setting_t *s, char *buf, size_t n)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT: snprintf(buf, n, "%d", config_setting_get_int(s)); return 0;
    case CONFIG_TYPE_INT64: snprintf(buf, n, "%lld", config_setting_get_int64(s)); return 0;
    case CONFIG_TYPE_FLOAT: snprintf(buf, n, "%.17g", config_setting_get_float(s)); return 0;
    case CONFIG_TYPE_BOOL: snprintf(buf, n, "%d", config_setting_get_bool(s)); return 0;
    case CONFIG_TYPE_STRING: snprintf(buf, n, "%s", config_setting_get_string(s)); return 0;
    default: return -1;
    }
}

/* A vector [x, y, z] as "x,y,z"; other arrays fail. */
static int vec_text(const config_setting_t *s, char *buf, size_t n)
{
    size_t off = 0;
    buf[0] = 0;
    for (int k = 0; k < config_setting_length(s); k++) {
        char one[48];
        const config_setting_t *e = config_setting_get_elem(s, (unsigned)k);
        if (config_setting_is_aggregate(e) || leaf_text(e, one, sizeof one)) return -1;
        off += (size_t)snprintf(buf + off, off < n ? n - off : 0, "%s%s", k ? "," : "", one);
    }
    return off < n ? 0 : -1;
}

static int file_err(fx_err *err, const char *file, const config_setting_t *s, int rc)
{
    char inner[sizeof err->msg];
    snprintf(inner, sizeof inner, "%s", err->msg);
    return fx_errf(err, rc, "%s:%d: %s", file, config_setting_source_line(s), inner);
}

static int load_list(const fx_scene_key *key, void *elem, const char *path, const config_setting_t *s, fx_err *err)
{
    if (!config_setting_is_array(s) && !config_setting_is_list(s))
        return fx_errf(err, FX_EINPUT, "%s: must be a list of strings [\"...\", ...]", path);
    char (*items)[FX_SCENE_STR] = (void *)((char *)elem + key->off);
    int *n = (int *)((char *)elem + key->count_off);
    *n = 0;
    for (int k = 0; k < config_setting_length(s); k++) {
        const config_setting_t *e = config_setting_get_elem(s, (unsigned)k);
        const char *t = config_setting_get_string(e);
        if (!t) return fx_errf(err, FX_EINPUT, "%s[%d]: must be a string", path, k);
        if (k >= key->max) return fx_errf(err, FX_EINPUT, "%s: more than %d entries", path, key->max);
        if (strlen(t) >= FX_SCENE_STR || strpbrk(t, "\"\\\n"))
            return fx_errf(err, FX_EINPUT, "%s[%d] = %s: too long or has quotes", path, k, t);
        snprintf(items[k], FX_SCENE_STR, "%s", t);
        *n = k + 1;
    }
    return FX_OK;
}

/* One key setting s of an element: path is its full dotted path. */
static int load_key(fx_scene *sc, const fx_scene_kind *k, void *elem, const char *path, const config_setting_t *s,
                    fx_err *err)
{
    const char *name = config_setting_name(s);
    const fx_scene_key *key = k ? fx_scene_key_find(k, name) : NULL;
    if (k && !key) return fx_errf(err, FX_EINPUT, "%s: unknown key of a %s (see --help-keys)", path, k->what);
    if (key && key->kind == FX_SK_LIST) return load_list(key, elem, path, s, err);
    char text[256];
    int bad = config_setting_is_group(s) ? -1
              : config_setting_is_aggregate(s) ? vec_text(s, text, sizeof text)
                                               : leaf_text(s, text, sizeof text);
    if (bad) return fx_errf(err, FX_EINPUT, "%s: unsupported value (a number, a string or [x, y, z])", path);
    fx_param_def want = key ? key->d : (fx_param_def){0};
    if (key && (want.type == FX_T_STRING) != (config_setting_type(s) == CONFIG_TYPE_STRING) &&
        !(want.type == FX_T_DOUBLE && !strcmp(text, "inf")))
        return fx_errf(err, FX_EINPUT, "%s = %s: must be %s", path, text,
                       want.type == FX_T_STRING ? "a string in quotes" : "a number (or a list of numbers)");
    if (key) return fx_scene_key_set(key, elem, path, text, err);
    return fx_scene_set(sc, path, text, "config", err); /* render.* */
}

static int load_group_keys(fx_scene *sc, const fx_scene_kind *k, void *elem, const char *prefix,
                           const config_setting_t *g, const char *file, fx_err *err)
{
    for (int j = 0; j < config_setting_length(g); j++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)j);
        char path[160];
        snprintf(path, sizeof path, "%s.%s", prefix, config_setting_name(s));
        int rc = load_key(sc, k, elem, path, s, err);
        if (rc) return file_err(err, file, s, rc);
    }
    return FX_OK;
}

static int load_section(fx_scene *sc, const config_setting_t *g, const char *file, fx_err *err)
{
    const char *sec = config_setting_name(g);
    const fx_scene_kind *k = fx_scene_kind_find(sec);
    if (!k && strcmp(sec, "render")) {
        fx_errf(err, FX_EINPUT, "%s: unknown section (bodies, appendages, tethers, thrusters, frame, contact, run, "
                "outputs, render, scene)%s", sec, strcmp(sec, "case") ? "" : "; a flexode-tow run.cfg? rerun it with flexode-tow --config");
        return file_err(err, file, g, FX_EINPUT);
    }
    if (!config_setting_is_group(g)) {
        fx_errf(err, FX_EINPUT, "%s: must be a group { ... }", sec);
        return file_err(err, file, g, FX_EINPUT);
    }
    if (!k) return load_group_keys(sc, NULL, NULL, sec, g, file, err);
    if (k->n_off == (size_t)-1) return load_group_keys(sc, k, fx_scene_elem(sc, k, 0), sec, g, file, err);
    for (int i = 0; i < config_setting_length(g); i++) {
        const config_setting_t *e = config_setting_get_elem(g, (unsigned)i);
        char prefix[96];
        snprintf(prefix, sizeof prefix, "%s.%s", sec, config_setting_name(e));
        if (!config_setting_is_group(e)) {
            fx_errf(err, FX_EINPUT, "%s: a %s must be a group { key = value; ... }", prefix, k->what);
            return file_err(err, file, e, FX_EINPUT);
        }
        void *elem = fx_scene_add(sc, sec, config_setting_name(e), err);
        if (!elem) return file_err(err, file, e, FX_EINPUT);
        int rc = load_group_keys(sc, k, elem, prefix, e, file, err);
        if (rc) return rc;
    }
    return FX_OK;
}

int fx_scene_load(fx_scene *sc, const char *path, fx_err *err)
{
    config_t cf;
    config_init(&cf);
    int rc = FX_OK;
    if (!config_read_file(&cf, path)) {
        if (config_error_type(&cf) == CONFIG_ERR_FILE_IO)
            rc = fx_errf(err, FX_EINPUT, "%s: cannot read the scene file (%s)", path, strerror(errno ? errno : ENOENT));
        else
            rc = fx_errf(err, FX_EINPUT, "%s:%d: %s", path, config_error_line(&cf), config_error_text(&cf));
    } else {
        const config_setting_t *root = config_root_setting(&cf);
        for (int i = 0; i < config_setting_length(root) && !rc; i++)
            rc = load_section(sc, config_setting_get_elem(root, (unsigned)i), path, err);
    }
    config_destroy(&cf);
    return rc;
}

/* ---- writer ---- */

static void write_key(FILE *f, const fx_scene_key *key, const void *elem, const char *indent)
{
    if (fx_scene_key_skipped(key, elem)) return; /* an optional key at its default */
    if (key->kind == FX_SK_LIST) {
        const char(*items)[FX_SCENE_STR] = (const void *)((const char *)elem + key->off);
        int n = *(const int *)((const char *)elem + key->count_off);
        fprintf(f, "%s%s = [", indent, key->d.key);
        for (int i = 0; i < n; i++) fprintf(f, "%s\n%s  \"%s\"", i ? "," : "", indent, items[i]);
        fprintf(f, "%s%s];\n", n ? "\n" : "", n ? indent : "");
        return;
    }
    char val[200];
    fx_value v = fx_scene_key_value(key, elem);
    fx_param_format(&key->d, &v, val, sizeof val);
    fprintf(f, "%s%s = %s;\n", indent, key->d.key, val);
}

static void write_kind(FILE *f, const fx_scene *sc, const fx_scene_kind *k)
{
    int n = fx_scene_count(sc, k);
    if (n == 0) return;
    fprintf(f, "%s = {\n", k->section);
    for (int i = 0; i < n; i++) {
        const void *e = fx_scene_elem(sc, k, i);
        const char *ind = "  ";
        if (k->n_off != (size_t)-1) {
            fprintf(f, "  %s = {\n", (const char *)e);
            ind = "    ";
        }
        for (const fx_scene_key *key = k->keys; key->d.key; key++) write_key(f, key, e, ind);
        if (k->n_off != (size_t)-1) fprintf(f, "  };\n");
    }
    fprintf(f, "};\n");
}

int fx_scene_write(const fx_scene *sc, const char *path, const char *header, fx_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f) return fx_errf(err, FX_EIO, "%s: cannot write (%s)", path, strerror(errno));
    if (header) fprintf(f, "%s", header);
    for (const fx_scene_kind *k = fx_scene_kinds; k->section; k++) write_kind(f, sc, k);
    fprintf(f, "render = {\n");
    char val[200];
    for (int i = 0; fx_scene_render_defs[i].key; i++) {
        fx_param_format(&fx_scene_render_defs[i], &sc->render[i], val, sizeof val);
        fprintf(f, "  %s = %s;\n", fx_scene_render_defs[i].key + strlen("render."), val);
    }
    fprintf(f, "};\n");
    if (fclose(f) != 0) return fx_errf(err, FX_EIO, "%s: write failed (%s)", path, strerror(errno));
    return FX_OK;
}

/* ---- --help-keys and the generated part of docs/scenes.md ---- */

static const char *type_name(const fx_scene_key *key)
{
    if (key->kind == FX_SK_LIST) return "list of strings";
    switch (key->d.type) {
    case FX_T_DOUBLE: return "number";
    case FX_T_INT: return "integer";
    case FX_T_VEC3: return "[x, y, z]";
    case FX_T_STRING: return key->d.choices ? key->d.choices : "string";
    }
    return "?";
}

/* Markdown table text: a '|' would end the cell. */
static const char *md_cell(const char *s, char *buf, size_t n)
{
    size_t k = 0;
    for (; s && *s && k + 3 < n; s++) {
        if (*s == '|') buf[k++] = '\\';
        buf[k++] = *s;
    }
    buf[k] = 0;
    return buf;
}

static void print_row(FILE *f, int md, const char *key, const char *type, const char *unit, const char *def,
                      const char *help)
{
    char t[128], h[512];
    if (md)
        fprintf(f, "| `%s` | %s | %s | %s%s%s | %s |\n", key, md_cell(type, t, sizeof t), unit && *unit ? unit : "-",
                *def ? "`" : "", *def ? def : "(empty)", *def ? "`" : "", md_cell(help, h, sizeof h));
    else
        fprintf(f, "    %-12s %-18s %-8s default %-12s %s\n", key, type, unit && *unit ? unit : "-", *def ? def : "\"\"",
                help ? help : "");
}

void fx_scene_print_keys(void *file, int md)
{
    FILE *f = file;
    for (const fx_scene_kind *k = fx_scene_kinds; k->section; k++) {
        int named = k->n_off != (size_t)-1;
        if (md && named)
            fprintf(f, "\n### `%s` — %s\n\nPaths `%s.NAME.KEY`; up to %d elements.\n\n", k->section, k->doc, k->section, k->max);
        else if (md)
            fprintf(f, "\n### `%s` — %s\n\nPaths `%s.KEY`.\n\n", k->section, k->doc, k->section);
        else
            fprintf(f, "%s%s — %s\n", k->section, named ? ".NAME" : "", k->doc);
        if (md) fprintf(f, "| key | type | unit | default | meaning |\n| --- | --- | --- | --- | --- |\n");
        for (const fx_scene_key *key = k->keys; key->d.key; key++)
            print_row(f, md, key->d.key, type_name(key), key->d.unit, key->d.def, key->d.help);
    }
    if (md)
        fprintf(f, "\n### `render` — frames (render/render.h)\n\n| key | type | unit | default | meaning |\n| --- | --- | --- | --- | --- |\n");
    else
        fprintf(f, "render — frames (render/render.h)\n");
    for (int i = 0; fx_scene_render_defs[i].key; i++) {
        const fx_param_def *d = &fx_scene_render_defs[i];
        fx_scene_key k = {*d, 0, FX_SK_SCALAR, 0, 0};
        print_row(f, md, d->key + strlen("render."), type_name(&k), d->unit, d->def, d->help);
    }
}
