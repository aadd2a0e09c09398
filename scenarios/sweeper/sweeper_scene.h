/* scenarios/sweeper/sweeper_scene.h — the sweeper as a scene (docs/scenes.md
 * "The sweeper"): flexode-sweeper's flat keys <-> the scene's elements, and
 * the scene controller `sweeper` (app/app.h) that builds and records a
 * sweeper scene for flexode-run and flexode-sweeper alike. */
#ifndef FX_SWEEPER_SCENE_H
#define FX_SWEEPER_SCENE_H

#include "app.h"
#include "sweeper.h"

/* flexode-sweeper: its flat keys (fx_sw_keys) as a scene (sc initialized). */
int fx_sw_scene_from_config(fx_scene *sc, const fx_config *cfg, fx_err *err);
/* A validated scene with controller c of type sweeper as the flat keys (cfg
 * is initialized here; free it). FX_EINPUT naming the scene path when the
 * scene is not one the sweeper's builder makes. */
int fx_sw_config_from_scene(const fx_scene *sc, const fx_scene_controller *c, fx_config *cfg, fx_err *err);
/* Every row of the key pairing names a key both tables have, and every flat
 * key has a row: aborts otherwise (a programming error, every build type). */
void fx_sw_scene_check_table(void);

extern const fx_app_controller fx_sw_controller;

#endif
