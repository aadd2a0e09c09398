/* engine/config.h — typed, validated parameters (README, "Scenarios": the key contract).
 *
 * A scenario declares its keys in a table of fx_param_def (key, type, default,
 * bounds, unit, help). Values come, in order, from the defaults, the case row
 * (a list of "key=value" strings), a libconfig file (--config) and --set
 * key=value; later sources win. Every value is checked against its definition;
 * an unknown key is an error. fx_config_write() writes the complete effective
 * configuration as a libconfig file that reproduces the run (run.cfg). */
#ifndef FX_CONFIG_H
#define FX_CONFIG_H

#include "fx.h"

typedef enum { FX_T_DOUBLE, FX_T_INT, FX_T_VEC3, FX_T_STRING } fx_type;

enum {
    FX_P_POS = 1 << 0,     /* > 0 (each component for vectors) */
    FX_P_NONNEG = 1 << 1,  /* >= 0 */
    FX_P_INF = 1 << 2,     /* +inf allowed (written "inf") */
};

typedef struct fx_param_def {
    const char *key;     /* dotted, lower case: "tether.ct" */
    fx_type type;
    const char *def;     /* default, in --set syntax: "15586", "1,0,0.3", "spring" */
    unsigned flags;      /* FX_P_* */
    double min, max;     /* inclusive bounds when min < max (ints and doubles) */
    const char *choices; /* FX_T_STRING: "spring|lumped|modal", or NULL for free text */
    const char *unit;    /* "N/m", "" */
    const char *help;
} fx_param_def;

typedef struct fx_value {
    double v[3];  /* doubles and ints in v[0]; vectors in v[0..2] */
    char s[64];
    char origin[16]; /* "default", "case", "config", "set" */
} fx_value;

typedef struct fx_config {
    const fx_param_def *defs;
    int n;
    fx_value *vals;
    const char *foreign; /* a top-level name in --config files the caller reads itself (NULL: none) */
} fx_config;

/* Sets every key to its default. */
int fx_config_init(fx_config *c, const fx_param_def *defs, fx_err *err);
void fx_config_free(fx_config *c);

/* key=value in --set syntax. origin tags where it came from. */
int fx_config_set(fx_config *c, const char *key, const char *text, const char *origin, fx_err *err);
/* "key=value" */
int fx_config_assign(fx_config *c, const char *assignment, const char *origin, fx_err *err);
/* Reads a libconfig file: groups give the dotted keys (tether = { ct = 1558.0; };
 * or a top-level "tether.ct" is not libconfig syntax). Unknown keys are errors.
 * When only_key is not NULL, reads just that key (used to find "case" first). */
int fx_config_load(fx_config *c, const char *path, const char *only_key, fx_err *err);
/* Writes every key (grouped) with a header comment; FX_EIO on failure. */
int fx_config_write(const fx_config *c, const char *path, const char *header, fx_err *err);

const fx_param_def *fx_config_def(const fx_config *c, const char *key);
/* Typed getters; the key must exist in the table (a programming error otherwise). */
double fx_cfg_d(const fx_config *c, const char *key);
int fx_cfg_i(const fx_config *c, const char *key);
void fx_cfg_v3(const fx_config *c, const char *key, double out[3]);
const char *fx_cfg_s(const fx_config *c, const char *key);

/* One value against one definition (the scene tables reuse the checks and
 * messages): text in --set syntax, errors name d->key. */
int fx_param_parse(const fx_param_def *d, const char *text, fx_value *out, fx_err *err);
/* One value in libconfig syntax, doubles with 17 significant digits. */
void fx_param_format(const fx_param_def *d, const fx_value *v, char *buf, size_t n);

/* One libconfig setting (a scalar or a list of numbers) as --set text, for
 * every reader of libconfig files (config files, scenes, campaigns), so they
 * all take the same types and write the same digits. d is the key's row, or
 * NULL when the reader does not know the key's type (it is checked later):
 * then a number, a string or a list of numbers. A boolean, a group, a string
 * where a number belongs ("inf" aside, for FX_P_INF keys), a number where a
 * string belongs, or text longer than n: FX_EINPUT with one line
 * "key = value: a boolean where a number belongs" (the caller adds where). */
struct config_setting_t;
int fx_config_leaf_text(const struct config_setting_t *s, const fx_param_def *d, const char *key, char *buf,
                        size_t n, fx_err *err);

/* A setting as a message shows it: 1.5, true, "text", {...}, [...]; returns buf. */
const char *fx_config_value_text(const struct config_setting_t *s, char *buf, size_t n);

/* config_read_file, except that a file libconfig refuses only because an
 * array [ ] mixes types ([1.0, true, 0.0], [0, 1.5, 0]) is read with its
 * arrays as lists ( ), so the reader's checks name the element, its value and
 * the reason; cf is config_init'ed by the caller; CONFIG_TRUE, or CONFIG_FALSE
 * with libconfig's error in cf (for such a file, the first error besides the
 * mixed array, which is named once the file reads). fx_config_arrays_as_lists rewrites the text. */
struct config_t;
int fx_config_read_file(struct config_t *cf, const char *path);
void fx_config_arrays_as_lists(char *text);

/* libconfig's "duplicate setting name" names no key: the name given twice
 * on that line of the file (else the line's first name; "" if none). */
void fx_config_duplicate_name(const char *path, int line, char *out, size_t n);

/* How a kind of libconfig file names itself in the one-line errors of
 * fx_config_read: "<prefix><path>: cannot read the <noun> (why)",
 * "<prefix><path>: is a directory, not a <noun>",
 * "<prefix><path><line_fmt>: <libconfig's reason>" (line_fmt holds one %d),
 * and for a name given twice "...<line_fmt>: NAME: <dup>". */
typedef struct fx_config_kind {
    const char *prefix, *noun, *line_fmt, *dup;
} fx_config_kind;

/* Reads the libconfig file at path into cf (config_init'ed here). FX_OK: the
 * caller owns cf and config_destroy()s it. Otherwise cf is already destroyed
 * and err holds one line in k's words. */
struct config_t;
int fx_config_read(struct config_t *cf, const char *path, const fx_config_kind *k, fx_err *err);

/* Prints the key table (for --help-keys) to a FILE*. */
void fx_config_print_keys(const fx_config *c, void *file);

#endif
