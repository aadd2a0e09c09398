/* app/scene_build.h — scene -> world (docs/scenes.md): the one builder every
 * executable uses. It calls the flex/ constructors in the scene's order:
 * each body and then the appendage panels it hosts (they move its centre of
 * mass, not its geometric frame), then thrusters, then tethers. That order
 * is the tow's (scenarios/tow_model.c), so a tow built from a scene is the
 * same world, step for step. Then the membranes on their frame bodies with
 * their compliant pairs (the sweeper's frame, flex/membrane.h), then the
 * rigid contacts.
 *
 * A body with shape frame is the square frame of flex/membrane.h (side
 * dims[0], bar section dims[1]): its mass key is the bars', to which the
 * boundary nodes of the membranes spanning it are added (the sweeper's
 * frame.mass); inertia 0,0,0 is the bars' boxes' (boundary nodes included),
 * about the centre of mass com; collide = 1 gives each bar a box geom. */
#ifndef FX_SCENE_BUILD_H
#define FX_SCENE_BUILD_H

#include "flex.h"
#include "scene.h"
#include "world.h"

typedef struct fx_built {
    fx_world *w;
    fx_body *bodies[FX_SCENE_MAX_BODIES];          /* scene order */
    fx_elem *modal[FX_SCENE_MAX_BODIES];           /* the modal element on body i, or NULL */
    fx_elem *panel_elem[FX_SCENE_MAX_PANELS];      /* element that holds panel i */
    int panel_idx[FX_SCENE_MAX_PANELS];            /* its index in that element */
    fx_elem *tethers[FX_SCENE_MAX_TETHERS];
    fx_thruster *thrusters[FX_SCENE_MAX_THRUSTERS];
    fx_elem *membranes[FX_SCENE_MAX_MEMBRANES];     /* scene order (no controller) */
} fx_built;

/* Builds the world of a validated scene (fx_scene_validate); FX_EINPUT names
 * the element when a constructor refuses it. On failure b->w may be set:
 * fx_built_free it. */
int fx_scene_build(const fx_scene *sc, fx_built *b, fx_err *err);
void fx_built_free(fx_built *b);

/* Principal moments of a solid box (sides d), sphere (radius d[0]),
 * cylinder (radius d[0], length d[1] along z) or capsule (radius d[0],
 * cylinder part d[1] along z) of mass m. */
void fx_scene_solid_inertia(const char *shape, double m, const double d[3], double J[3]);
/* Index of a body by name, -1 if none. */
int fx_scene_body_index(const fx_scene *sc, const char *name);

#endif
