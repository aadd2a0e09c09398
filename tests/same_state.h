/* tests/same_state.h — two ODE bodies in the same state to the bit:
 * position, quaternion, linear and angular velocity (memcmp, so -0.0 and
 * +0.0 differ and a NaN equals only its own bits). */
#ifndef FX_TEST_SAME_STATE_H
#define FX_TEST_SAME_STATE_H

#include <string.h>

#include <ode/ode.h>

static inline int fx_test_same_body(dBodyID x, dBodyID y)
{
    return !memcmp(dBodyGetPosition(x), dBodyGetPosition(y), 3 * sizeof(dReal)) &&
           !memcmp(dBodyGetQuaternion(x), dBodyGetQuaternion(y), 4 * sizeof(dReal)) &&
           !memcmp(dBodyGetLinearVel(x), dBodyGetLinearVel(y), 3 * sizeof(dReal)) &&
           !memcmp(dBodyGetAngularVel(x), dBodyGetAngularVel(y), 3 * sizeof(dReal));
}

#endif
