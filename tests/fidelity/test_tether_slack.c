/* tests/fidelity/test_tether_slack.c — tension only (docs/model.md §1 eq. 6,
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
    /* docs/model.md §1 eq. 6: T = 0 when l <= l0, exactly */
    CHECK(slack_steps > 1000 && nonzero == 0, "%s: %d", what, nonzero);
    CHECK(count_events(r.w, "slack", &ts) == 1, "%s: one slack event", model);
    dBodySetLinearVel(r.a->id, -0.1, 0, 0);
    dBodySetLinearVel(r.b->id, 0.1, 0, 0);
    while (r.w->t < 15.0 - 1e-9) fx_world_step(r.w);
    CHECK(count_events(r.w, "taut", &tt) >= 1 && tt > ts, "%s: taut after slack (slack %.3f s, taut %.3f s)", model, ts, tt);
    /* eq. 6: pulled 1.01 m beyond l0 (quasi-static: the ends part at 0.2 m/s, far below
     * the axial wave speed of 8330 m/s), it pulls ct (l - l0) = 15 742 N; 1 % (the
     * snap taut rings the chain's axial modes by ~ rho c v = 19 N) */
    snprintf(what, sizeof what, "%s: pulled to l0 + %.3f m, T vs ct (l - l0) (N)", model, r.t->length - p.l0);
    CHECK_NEAR(r.t->tension_b, p.ct * (r.t->length - p.l0), 0.01 * p.ct * (r.t->length - p.l0), what);
    rig_free(&r);
}

/* The spring's damper (eq. 6, T = ct x + dt x'): the tow's two bodies (3000 and
 * 500 kg, 20 N on the tug) held taut at the steady stretch plus 0.5 mm, so the
 * stretch oscillates about x_eq = F m_a / ((m_a + m_b) ct) and never goes slack; the
 * oscillation decays as exp(-dt t / (2 m_red)) (a linear damped oscillator in the
 * accelerating frame). The decay rate from a fit of the log of successive peaks
 * over 20 s, within 2 % (symplectic Euler with an explicit damper: O(omega h)). */
static void damping(void)
{
    fx_tether_params p = rig_params(1, 1);
    p.dt = 50.0;
    const double ma = 3000, mb = 500, F = 20, mr = ma * mb / (ma + mb), xeq = F * ma / (ma + mb) / p.ct;
    rig r = rig_make("spring", &p, ma, mb, p.l0 + xeq + 5e-4, 0.002);
    fx_thruster th = {.body = r.b, .frame = FX_FRAME_WORLD, .force = {F, 0, 0}, .t_off = INFINITY};
    fx_world_add_thruster(r.w, &th);
    double x0 = 0, x1 = 0, st = 0, sy = 0, stt = 0, sty = 0, xmin = INFINITY;
    int np = 0, rc = 0;
    while (r.w->t < 20.0 - 1e-9 && !rc) {
        rc = fx_world_step(r.w);
        double x = r.t->length - p.l0 - xeq;
        if (x + xeq < xmin) xmin = x + xeq;
        if (x1 > x0 && x1 > x && x1 > 0) { /* a peak of x at the previous step */
            double t = r.w->t - r.w->h, y = log(x1);
            st += t; sy += y; stt += t * t; sty += t * y; np++;
        }
        x0 = x1; x1 = x;
    }
    double slope = (np * sty - st * sy) / (np * stt - st * st), want = -p.dt / (2 * mr);
    CHECK(rc == 0 && np >= 15, "damped spring: 20 s, %d peaks (%s)", np, rc ? r.w->err.msg : "");
    CHECK(xmin > 0, "damped spring: stays taut (min stretch %g m)", xmin);
    CHECK_NEAR(slope, want, 0.02 * fabs(want), "damped spring: decay rate of the stretch oscillation (1/s)");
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
    damping();
    dCloseODE();
    return fx_check_report();
}
