/* tests/fidelity/util.h — a two-body tether rig shared by the tether oracle
 * tests (docs/model.md §3): body a at the origin, body b at (l, 0, 0), a tether
 * of any model between their centres. */
#ifndef FX_TEST_FID_UTIL_H
#define FX_TEST_FID_UTIL_H

#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "freq.h"
#include "flex.h"

typedef struct rig {
    fx_world *w;
    fx_body *a, *b;
    fx_elem *e;
    fx_tether *t;
} rig;

/* The paper's tether (docs/model.md §1): l0 50 m, ct 15586 N/m, rho 0.01123 kg/m. */
static inline fx_tether_params rig_params(int segments, int modes)
{
    fx_tether_params p;
    memset(&p, 0, sizeof p);
    p.l0 = 50; p.ct = 15586; p.dt = 0; p.density = 0.01123;
    p.segments = segments; p.modes = modes;
    return p;
}

static inline fx_body *rig_body(fx_world *w, const char *name, double m, double x)
{
    fx_body_def d = fx_body_def_default();
    fx_err err;
    d.name = name;
    d.mass = m;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = 0.4 * m * 0.25; /* a 0.5 m sphere */
    d.pos_w[0] = x;
    return fx_world_add_body(w, &d, &err);
}

/* Bodies of masses ma, mb at distance l; model "spring" | "lumped" | "modal". */
static inline rig rig_make(const char *model, const fx_tether_params *p, double ma, double mb, double l, double h)
{
    rig r;
    fx_err err;
    double o[3] = {0, 0, 0};
    r.w = fx_world_create(h);
    r.a = rig_body(r.w, "a", ma, 0);
    r.b = rig_body(r.w, "b", mb, l);
    r.e = fx_tether_create(model, p, r.a, o, r.b, o, &err);
    if (!r.e) { printf("tether_create: %s\n", err.msg); exit(1); }
    fx_world_add_elem(r.w, r.e, &err);
    r.t = (fx_tether *)r.e;
    return r;
}

static inline void rig_free(rig *r) { fx_world_destroy(r->w); }


#endif
