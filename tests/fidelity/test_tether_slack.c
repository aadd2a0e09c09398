/* tests/fidelity/test_tether_slack.c — tension only (physics.md §1 eq. 6,
 * §3): a tether whose ends are pushed together carries exactly zero tension
 * and logs `slack`; pulled apart again it logs `taut`. Every model. */
#include "util.h"

static int count_events(const fx_world *w, const char *kind, double *t_first)
{
    int n = 0;
    for (int i = 0; i < w->nevents; i++)
        if (!strcmp(w->events[i].kind, kind)) {
            if (!n && t_first) *t_first = w->events[i].t;
            n++;
        }
    return n;
}

/* Starts 1 cm taut, closes at 0.2 m/s for 5 s (1 m inside l0), then opens
 * at 0.2 m/s for 10 s. */
static void push_pull(const char *model, int scheme)
{
    fx_tether_params p = rig_params(10, 3);
    p.scheme = scheme;
    rig r = rig_make(model, &p, 1e9, 1e9, p.l0 + 0.01, 0.002);
    dBodySetLinearVel(r.a->id, 0.1, 0, 0);
    dBodySetLinearVel(r.b->id, -0.1, 0, 0);
    int nonzero = 0, slack_steps = 0;
    while (r.w->t < 5.0 - 1e-9) {
        fx_world_step(r.w);
        if (r.t->length < p.l0 - 0.01) { /* clearly inside l0 */
            slack_steps++;
            nonzero += r.t->tension_a != 0.0 || r.t->tension_b != 0.0;
        }
    }
    double ts = NAN, tt = NAN;
    char what[96];
    snprintf(what, sizeof what, "%s%s: steps pushed together with tension != 0 (of %d)", model,
             scheme == FX_LUMPED_IMPLICIT ? " implicit" : scheme == FX_LUMPED_GENALPHA ? " genalpha" : "", slack_steps);
    /* physics.md §1 eq. 6: T = 0 when l <= l0, exactly */
    CHECK(slack_steps > 1000 && nonzero == 0, "%s: %d", what, nonzero);
    CHECK(count_events(r.w, "slack", &ts) == 1, "%s: one slack event", model);
    dBodySetLinearVel(r.a->id, -0.1, 0, 0);
    dBodySetLinearVel(r.b->id, 0.1, 0, 0);
    while (r.w->t < 15.0 - 1e-9) fx_world_step(r.w);
    CHECK(count_events(r.w, "taut", &tt) >= 1 && tt > ts, "%s: taut after slack (slack %.3f s, taut %.3f s)", model, ts, tt);
    CHECK(r.t->tension_b > 0, "%s: pulled 1 m beyond l0, it pulls (T = %g N)", model, r.t->tension_b);
    rig_free(&r);
}

int main(void)
{
    dInitODE2(0);
    push_pull("spring", 0);
    push_pull("lumped", FX_LUMPED_EXPLICIT);
    push_pull("lumped", FX_LUMPED_IMPLICIT);
    push_pull("lumped", FX_LUMPED_GENALPHA);
    push_pull("modal", 0);
    dCloseODE();
    return fx_check_report();
}
