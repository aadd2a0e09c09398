/* bench/sweeper/bench_sweeper.c — the sweeper's cost per step (never pass/fail).
 *
 * bench-sweeper [WINDOW_S [full|grids [START_S]]]: for membranes of 11x11,
 * 21x21 and 41x41 nodes runs the default scenario (contact from t = 5 s, the
 * burn from ~25 s) and times WINDOW_S simulated seconds after START_S (10), split into membrane
 * (springs, integration, node contact: its advance), contact detection (its
 * apply: dCollide of the probe spheres, pending impulses), control (fuel,
 * phases, allocation), relative gravity on the bodies, and the rest (ODE
 * collide + step, thrusters, bookkeeping). "full" also times the whole
 * default scenario (21x21) end to end. Wall-clock on CLOCK_MONOTONIC. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"
#include "sweeper.h"

typedef struct timers {
    double membrane, detect, control, gravity;
    const fx_elem_ops *mem_ops, *grav_ops;
    fx_control_fn control_fn;
    void *control_data;
} timers;

static timers T; /* the wrapped callbacks below have no context argument for it */

static int t_mem_apply(fx_elem *e, fx_world *w)
{
    double t0 = fx_wall_now();
    int rc = T.mem_ops->apply(e, w);
    T.detect += fx_wall_now() - t0;
    return rc;
}

static int t_mem_advance(fx_elem *e, fx_world *w, double h)
{
    double t0 = fx_wall_now();
    int rc = T.mem_ops->advance(e, w, h);
    T.membrane += fx_wall_now() - t0;
    return rc;
}

static int t_grav_apply(fx_elem *e, fx_world *w)
{
    double t0 = fx_wall_now();
    int rc = T.grav_ops->apply(e, w);
    T.gravity += fx_wall_now() - t0;
    return rc;
}

static int t_control(fx_world *w, void *data)
{
    double t0 = fx_wall_now();
    int rc = T.control_fn(w, data);
    T.control += fx_wall_now() - t0;
    return rc;
}

static int build(fx_sweeper *s, fx_config *cfg, int nodes)
{
    fx_err err;
    char set[48];
    snprintf(set, sizeof set, "membrane.nodes=%d", nodes);
    if (fx_config_init(cfg, fx_sw_keys, &err) || fx_config_assign(cfg, set, "set", &err) || fx_sw_build(s, cfg, &err)) {
        fprintf(stderr, "bench-sweeper: %s\n", err.msg);
        return 1;
    }
    return 0;
}

static void wrap(fx_sweeper *s, fx_elem_ops *mo, fx_elem_ops *go)
{
    memset(&T, 0, sizeof T);
    T.mem_ops = s->membrane->ops;
    T.grav_ops = s->gravity->ops;
    *mo = *s->membrane->ops;
    mo->apply = t_mem_apply;
    mo->advance = t_mem_advance;
    s->membrane->ops = mo;
    *go = *s->gravity->ops;
    go->apply = t_grav_apply;
    s->gravity->ops = go;
    T.control_fn = s->w->control;
    s->w->control = t_control;
}

static int grid(int nodes, double start, double window)
{
    static fx_sweeper s;
    fx_config cfg;
    fx_elem_ops mo, go;
    if (build(&s, &cfg, nodes)) return 1;
    while (s.w->t < start) fx_world_step(s.w);
    wrap(&s, &mo, &go);
    long n0 = s.w->steps;
    double t0 = fx_wall_now();
    while (s.w->t < start + window) fx_world_step(s.w);
    double wall = fx_wall_now() - t0, ns = (double)(s.w->steps - n0), us = 1e6 / ns;
    double rest = wall - T.membrane - T.detect - T.control - T.gravity;
    fx_membrane_stats st;
    fx_membrane_stats_get(s.membrane, &st);
    printf("%5dx%-3d %5d  %7.1f  %8.2f  %8.2f  %8.2f  %8.2f  %8.2f  %8.2f  %5d  %8.3f\n", nodes, nodes,
           fx_membrane_substeps(s.membrane), window / wall, wall * us, T.membrane * us, T.detect * us, T.control * us,
           T.gravity * us, rest * us, st.ncontact, 1e3 * T.membrane * us / (nodes * nodes * fx_membrane_substeps(s.membrane)));
    fx_sw_free(&s);
    fx_config_free(&cfg);
    return 0;
}

static int stop_cb(fx_run *r, void *data)
{
    (void)r;
    return fx_sw_finished(data);
}

static int full(void)
{
    static fx_sweeper s;
    fx_config cfg;
    if (build(&s, &cfg, 21)) return 1;
    fx_run r = {.w = s.w, .label = "bench", .duration = fx_cfg_d(&cfg, "run.duration"), .quiet = 1, .stop = stop_cb, .data = &s};
    int rc = fx_run_loop(&r);
    printf("default scenario 21x21: %s, %.1f s simulated in %.2f s wall: %.1fx real time (%.2f us/step)\n",
           rc ? r.err.msg : s.c.verdict, s.w->t, r.wall_s, s.w->t / r.wall_s, 1e6 * r.wall_s / s.w->steps);
    fx_sw_free(&s);
    fx_config_free(&cfg);
    return rc;
}

int main(int argc, char **argv)
{
    double window = argc > 1 ? atof(argv[1]) : 20.0, start = argc > 3 ? atof(argv[3]) : 10.0;
    dInitODE2(0);
    printf("per step (us), h = 1 ms, contact active, %.0f s window after t = %.0f s\n", window, start);
    printf("grid     subst  x real   total  membrane  detect   control  gravity   ODE+rest  nodes  ns/node-substep\n");
    const int grids[3] = {11, 21, 41};
    for (int i = 0; i < 3; i++)
        if (grid(grids[i], start, window)) return 1;
    if (argc > 2 && !strcmp(argv[2], "full")) full();
    /* "grids": the table only */
    dCloseODE();
    return 0;
}
