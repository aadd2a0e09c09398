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
#include <sys/stat.h>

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
        if (!t) {
            char v[300];
            fx_config_value_text(e, v, sizeof v);
            return fx_errf(err, FX_EINPUT, "%s[%d] = %s: must be a string", path, k, v);
        }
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
    /* render.* keys: their rows in fx_scene_render_defs (the path is the key) */
    const fx_param_def *d = key ? &key->d : NULL;
    for (int i = 0; !k && fx_scene_render_defs[i].key; i++)
        if (!strcmp(fx_scene_render_defs[i].key, path)) d = &fx_scene_render_defs[i];
    int rc = fx_config_leaf_text(s, d, path, text, sizeof text, err);
    if (rc) return rc;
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
        fx_errf(err, FX_EINPUT, "%s: unknown section (bodies, appendages, tethers, thrusters, membranes, compliant, "
                "controllers, frame, contact, run, outputs, render, scene)%s", sec,
                !strcmp(sec, "case")    ? "; a flexode-tow run.cfg? rerun it with flexode-tow --config"
                : !strcmp(sec, "model") ? "; a flexode-sweeper run.cfg? rerun it with flexode-sweeper --config"
                                        : "");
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
    static const fx_config_kind kind = {"", "scene file", ":%d",
                                        "duplicate name (each key, element and section may appear once)"};
    config_t cf;
    int rc = fx_config_read(&cf, path, &kind, err);
    if (rc) return rc;
    const config_setting_t *root = config_root_setting(&cf);
    for (int i = 0; i < config_setting_length(root) && !rc; i++)
        rc = load_section(sc, config_setting_get_elem(root, (unsigned)i), path, err);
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
