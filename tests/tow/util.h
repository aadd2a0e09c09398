/* tests/tow/util.h — small builders shared by the tow oracle tests. */
#ifndef FX_TEST_TOW_UTIL_H
#define FX_TEST_TOW_UTIL_H

#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "freq.h"
#include "flex.h"
#include "tow.h"

/* The paper's panel (docs/model.md §1): 5 m, EJ 1840, mu 10, root (x, side*1, 0),
 * spanning side*y, bending along z. */
static inline fx_panel_params test_panel(double x, double side, int modes)
{
    fx_panel_params p;
    memset(&p, 0, sizeof p);
    p.length = 5; p.ej = 1840; p.mu = 10; p.width = 1; p.modes = modes;
    p.break_q = INFINITY;
    fx_v3_set(p.root_g, x, side, 0);
    fx_v3_set(p.span_b, 0, side, 0);
    fx_v3_set(p.bend_b, 0, 0, 1);
    return p;
}

/* A host body (bus mass, diagonal inertia J) with panels; returns the element. */
static inline fx_elem *test_host(fx_world *w, fx_body **host, double m_bus, double J, const fx_panel_params *pp, int np)
{
    fx_body_def d = fx_body_def_default();
    d.name = "host";
    d.mass = m_bus;
    d.inertia[0] = d.inertia[4] = d.inertia[8] = J;
    fx_err err;
    *host = fx_world_add_body(w, &d, &err);
    double I[9] = {J, 0, 0, 0, J, 0, 0, 0, J}, c0[3] = {0, 0, 0};
    fx_elem *e = fx_modal_create(*host, m_bus, I, c0, pp, np, &err);
    if (!e) { printf("modal_create: %s\n", err.msg); exit(1); }
    fx_world_add_elem(w, e, &err);
    return e;
}

/* A tow configuration: case n, then key=value overrides (NULL-terminated). */
static inline void test_tow_config(fx_config *cfg, int n, const char *const *sets)
{
    fx_err err;
    char c[8];
    fx_config_init(cfg, fx_tow_keys, &err);
    snprintf(c, sizeof c, "%d", n);
    fx_config_set(cfg, "case", c, "test", &err);
    for (const char *const *r = fx_tow_case_rows(n); *r; r++) fx_config_assign(cfg, *r, "test", &err);
    for (; sets && *sets; sets++)
        if (fx_config_assign(cfg, *sets, "test", &err)) { printf("config: %s\n", err.msg); exit(1); }
}


#endif
