/* tests/sweeper/test_sweeper_scene.c — the pairing of flexode-sweeper's flat
 * keys with the scene's elements (scenarios/sweeper/sweeper_scene.c) carries
 * every key exactly: flat keys -> scene -> scene file -> scene -> flat keys
 * gives back every value bit for bit, with every key moved off its default
 * (so a row that pointed two keys at one field, or dropped one, would show),
 * for the 3-d and the 2-d model. The byte-identity test of the runs
 * (tests/scenes/sweeper_identity.sh) only sees the defaults.
 * Negative controls: a scene key changed between the two conversions shows in
 * its flat key, and only there. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sweeper_scene.h"

/* Every flat key off its default, within its bounds and the cross-checks. */
static int perturb(fx_config *cfg, const char *model, fx_err *err)
{
    int rc = fx_config_init(cfg, fx_sw_keys, err);
    for (int i = 0; !rc && i < cfg->n; i++) {
        const fx_param_def *d = &cfg->defs[i];
        fx_value *v = &cfg->vals[i];
        char text[128] = "";
        if (!strncmp(d->key, "render.", 7)) continue; /* copied as values: checked below */
        switch (d->type) {
        case FX_T_DOUBLE: /* 0.9 (1 + 1e-9 pi) of the default: digits a rounding would lose */
            snprintf(text, sizeof text, "%.17g", v->v[0] != 0 ? v->v[0] * 0.9 * (1 + 1e-9 * M_PI) : 0.0123456789012345);
            break;
        case FX_T_INT: snprintf(text, sizeof text, "%d", (int)v->v[0] + (v->v[0] > 3 ? -2 : 3)); break;
        case FX_T_VEC3:
            snprintf(text, sizeof text, "%.17g,%.17g,%.17g", 0.9 * v->v[0] + 0.0123456789012345,
                     0.9 * v->v[1] + 0.0234567890123456, 0.9 * v->v[2] + 0.0345678901234567);
            break;
        default:
            if (!strcmp(d->key, "model")) snprintf(text, sizeof text, "%s", model);
            else if (!strcmp(d->key, "orbit.gravity")) snprintf(text, sizeof text, "nonlinear");
            else if (!strcmp(d->key, "contact.damping")) snprintf(text, sizeof text, "flores");
            else if (!strcmp(d->key, "debris.shape")) snprintf(text, sizeof text, "box");
            else if (!strcmp(d->key, "burn.shaper")) snprintf(text, sizeof text, "zvd");
            break;
        }
        if (*text) rc = fx_config_set(cfg, d->key, text, "set", err);
    }
    if (!rc) rc = fx_config_set(cfg, "debris.dims", "0.5,1.5,0.7000000000000001", "set", err); /* a box: three sides */
    if (!rc) rc = fx_config_set(cfg, "render.eye", "1.25,-2.5,3.125", "set", err);
    return rc;
}

static int same_value(const fx_param_def *d, const fx_value *a, const fx_value *b)
{
    if (d->type == FX_T_STRING) return !strcmp(a->s, b->s);
    return !memcmp(a->v, b->v, sizeof a->v); /* bit for bit */
}

/* Flat keys that differ between a and b; the first named in *first. */
static int count_diff(const fx_config *a, const fx_config *b, const char **first)
{
    int n = 0;
    *first = NULL;
    for (int i = 0; i < a->n; i++)
        if (!same_value(&a->defs[i], &a->vals[i], &b->vals[i])) {
            if (!n) *first = a->defs[i].key;
            n++;
        }
    return n;
}

static void one_model(const char *model)
{
    static fx_scene sc, sc2;
    fx_config flat, back, back2;
    fx_err err = {{0}};
    CHECK(perturb(&flat, model, &err) == 0, "%s: perturbed flat keys: %s", model, err.msg);
    int moved = 0;
    fx_config def;
    fx_config_init(&def, fx_sw_keys, &err);
    const char *first;
    moved = count_diff(&flat, &def, &first);
    /* every key but the render ones left alone (and model for 3d) is off its default */
    int nrender = 0;
    for (int i = 0; i < def.n; i++) nrender += !strncmp(def.defs[i].key, "render.", 7);
    int want_moved = def.n - nrender + 1 - (strcmp(model, "3d") ? 0 : 1);
    CHECK(moved == want_moved, "%s: %d of %d keys off their default (want %d)", model, moved, def.n, want_moved);
    fx_scene_init(&sc);
    CHECK(fx_sw_scene_from_config(&sc, &flat, &err) == 0, "%s: flat -> scene: %s", model, err.msg);
    CHECK(fx_scene_validate(&sc, &err) == 0, "%s: the scene validates: %s", model, err.msg);
    /* through the scene file: the writer and the reader keep every digit */
    char path[64];
    snprintf(path, sizeof path, "test_sweeper_scene_%s.cfg", model);
    CHECK(fx_scene_write(&sc, path, NULL, &err) == 0, "%s: write: %s", model, err.msg);
    fx_scene_init(&sc2);
    CHECK(fx_scene_load(&sc2, path, &err) == 0, "%s: read back: %s", model, err.msg);
    remove(path);
    CHECK(sc2.ncontrollers == 1 && sc2.nmembranes == 1 && sc2.ncompliant == 1 &&
              sc2.nthrusters == (strcmp(model, "3d") ? 2 : 4),
          "%s: the scene has one controller, membrane, pair and %d modules", model, sc2.nthrusters);
    CHECK(fx_sw_config_from_scene(&sc2, &sc2.controllers[0], &back, &err) == 0, "%s: scene -> flat: %s", model, err.msg);
    int n = count_diff(&flat, &back, &first);
    CHECK(n == 0, "%s: flat -> scene -> file -> scene -> flat keeps every key bit for bit (%d differ, first %s)", model, n,
          first ? first : "-");
    /* negative control: a scene key changed in between shows in its flat key alone */
    sc2.controllers[0].kd_l *= 1 + 1e-15;
    CHECK(fx_sw_config_from_scene(&sc2, &sc2.controllers[0], &back2, &err) == 0, "%s: scene -> flat: %s", model, err.msg);
    n = count_diff(&back, &back2, &first);
    CHECK(n == 1 && first && !strcmp(first, "control.kd_l"),
          "%s: negative control: controllers.control.kd_l changed by 1e-15 shows in control.kd_l only (%d, %s)", model, n,
          first ? first : "-");
    fx_config_free(&back2);
    fx_config_free(&back);
    fx_config_free(&flat);
    fx_config_free(&def);
}

int main(void)
{
    fx_sw_scene_check_table(); /* aborts if a row names a key either table lacks */
    one_model("3d");
    one_model("2d");
    return fx_check_report();
}
