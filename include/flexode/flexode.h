/* flexode/flexode.h — the whole public C API of libflexode, the core
 * library (docs/api.md): the world, bodies, thrusters and the element
 * interface (world.h), the error codes and vector helpers (fx.h), the
 * elements (flex.h: modal appendage, tethers; contact.h; membrane.h), thrust
 * profiles (shaper.h) and the version (version.h). C11; usable from C++. */
#ifndef FLEXODE_FLEXODE_H
#define FLEXODE_FLEXODE_H

#include "flexode/version.h"
#include "fx.h"
#include "world.h"
#include "shaper.h"
#include "flex.h"
#include "contact.h"
#include "membrane.h"

#endif
