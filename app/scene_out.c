/* app/scene_out.c — the generic recorder: channels, results, summary, plots. */
#include "scene_out.h"

#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "membrane.h"
#include "plot.h"

static const char *const world_ch[] = {"t", "energy", "work", "px", "py", "pz", NULL};
static const char *const body_ch[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "tilt_deg", NULL};
static const char *const tether_ch[] = {"tension", "tension_a", "length", "phi_deg", "distance", "midspan", "slack", NULL};
static const char *const thruster_ch[] = {"fx", "fy", "fz", "work", "thrust", NULL};
static const char *const membrane_ch[] = {"deflection", "centre", "contacts", NULL};
static const char *const compliant_ch[] = {"force", "depth", "impulse", NULL};
#define PANEL_TIP FX_MAX_MODES /* panel channel index of "tip"; q1..q12 are 0..11 */

static const char *const body_res[] = {"tilt_max_deg", NULL};
static const char *const panel_res[] = {"break_t", "max_abs_tip", NULL};
static const char *const tether_res[] = {"tension_max", "tension_mean", NULL};
static const char *const thruster_res[] = {"work", NULL};
static const char *const membrane_res[] = {"deflection_max", NULL};
static const char *const compliant_res[] = {"force_max", "depth_max", "impulse", NULL};

static int lookup(const char *const *names, const char *s)
{
    for (int i = 0; names[i]; i++)
        if (!strcmp(names[i], s)) return i;
    return -1;
}

/* An element by name: its FX_CH_* kind and index; -1 if none. */
static int elem_kind(const fx_scene *sc, const char *name, int *idx)
{
    const fx_scene_kind *k = fx_scene_find(sc, name, idx);
    if (!k) return -1;
    if (!strcmp(k->section, "bodies")) return FX_CH_BODY;
    if (!strcmp(k->section, "appendages")) return FX_CH_PANEL;
    if (!strcmp(k->section, "tethers")) return FX_CH_TETHER;
    if (!strcmp(k->section, "membranes")) return FX_CH_MEMBRANE;
    if (!strcmp(k->section, "compliant")) return FX_CH_COMPLIANT;
    if (!strcmp(k->section, "thrusters")) return FX_CH_THRUSTER;
    return -1;
}

/* "elem.chan" or a world channel into c; FX_EINPUT naming spec. */
static int resolve_chan(const fx_scene *sc, const char *spec, fx_chan *c, fx_err *err)
{
    const char *dot = strchr(spec, '.');
    memset(c, 0, sizeof *c);
    if (!dot) {
        c->kind = FX_CH_WORLD;
        c->chan = lookup(world_ch, spec);
        if (c->chan < 0) return fx_errf(err, FX_EINPUT, "outputs.columns: %s: no such channel (world: t, energy, work, px, py, pz)", spec);
        return FX_OK;
    }
    char name[FX_SCENE_NAME];
    size_t n = (size_t)(dot - spec);
    if (n >= sizeof name) return fx_errf(err, FX_EINPUT, "outputs.columns: %s: no such element", spec);
    memcpy(name, spec, n);
    name[n] = 0;
    const char *ch = dot + 1;
    c->kind = elem_kind(sc, name, &c->elem);
    int q;
    char tail;
    switch (c->kind) {
    case FX_CH_BODY: c->chan = lookup(body_ch, ch); break;
    case FX_CH_TETHER: c->chan = lookup(tether_ch, ch); break;
    case FX_CH_THRUSTER: c->chan = lookup(thruster_ch, ch); break;
    case FX_CH_MEMBRANE: c->chan = lookup(membrane_ch, ch); break;
    case FX_CH_COMPLIANT: c->chan = lookup(compliant_ch, ch); break;
    case FX_CH_PANEL:
        if (!strcmp(ch, "tip")) c->chan = PANEL_TIP;
        else if (sscanf(ch, "q%d%c", &q, &tail) == 1 && q >= 1 && q <= sc->panels[c->elem].modes) c->chan = q - 1;
        else c->chan = -1;
        break;
    default: return fx_errf(err, FX_EINPUT, "outputs.columns: %s: the scene has no element %s", spec, name);
    }
    if (c->chan < 0) return fx_errf(err, FX_EINPUT, "outputs.columns: %s: a %s has no channel %s (docs/scenes.md)", spec,
                                    fx_scene_find(sc, name, NULL)->what, ch);
    return FX_OK;
}

/* ---- an element's `channels` list (bodies, appendages, tethers) ---- */

static const char *const *kind_channels(int kind)
{
    return kind == FX_CH_BODY ? body_ch : kind == FX_CH_TETHER ? tether_ch : NULL;
}

/* One entry of element name's channels list: a channel of its kind ("none"
 * alone), each once, and only while outputs.columns is empty (the columns
 * are then the elements' lists). FX_EINPUT naming the entry. */
static int check_channel(const fx_scene *sc, const char *sec, const char *name, int kind, int modes,
                         const char (*ch)[FX_SCENE_STR], int n, int j, fx_err *err)
{
    const char *c = ch[j];
    char valid[160] = "";
    const char *const *tab = kind_channels(kind);
    for (int i = 0; tab && tab[i]; i++) {
        size_t l = strlen(valid);
        snprintf(valid + l, sizeof valid - l, "%s%s", i ? ", " : "", tab[i]);
    }
    if (!tab) snprintf(valid, sizeof valid, "q1 .. q%d, tip", modes);
    int q, ok;
    char tail, canon[16];
    if (tab) ok = lookup(tab, c) >= 0;
    else { /* q<k> as written by the default (q1, not q01) */
        ok = !strcmp(c, "tip") || (sscanf(c, "q%d%c", &q, &tail) == 1 && q >= 1 && q <= modes);
        if (ok && strcmp(c, "tip")) { snprintf(canon, sizeof canon, "q%d", q); ok = !strcmp(c, canon); }
    }
    if (sc->outputs.ncolumns)
        return fx_errf(err, FX_EINPUT, "%s.%s.channels = %s: outputs.columns is given and lists every column (use one or the other)",
                       sec, name, c);
    if (!strcmp(c, "none")) {
        if (n == 1) return FX_OK;
        return fx_errf(err, FX_EINPUT, "%s.%s.channels = none: \"none\" must be the only entry", sec, name);
    }
    if (!ok)
        return fx_errf(err, FX_EINPUT, "%s.%s.channels = %s: no such channel of a %s (%s, or \"none\")", sec, name, c,
                       kind == FX_CH_BODY ? "body" : kind == FX_CH_TETHER ? "tether" : "panel", valid);
    for (int i = 0; i < j; i++)
        if (!strcmp(ch[i], c)) return fx_errf(err, FX_EINPUT, "%s.%s.channels = %s: listed twice", sec, name, c);
    return FX_OK;
}

static int check_elem_channels(const fx_scene *sc, fx_err *err)
{
    int rc;
    for (int i = 0; i < sc->nbodies; i++)
        for (int j = 0; j < sc->bodies[i].nchannels; j++)
            if ((rc = check_channel(sc, "bodies", sc->bodies[i].name, FX_CH_BODY, 0, sc->bodies[i].channels,
                                    sc->bodies[i].nchannels, j, err))) return rc;
    for (int i = 0; i < sc->npanels; i++)
        for (int j = 0; j < sc->panels[i].nchannels; j++)
            if ((rc = check_channel(sc, "appendages", sc->panels[i].name, FX_CH_PANEL, sc->panels[i].modes,
                                    sc->panels[i].channels, sc->panels[i].nchannels, j, err))) return rc;
    for (int i = 0; i < sc->ntethers; i++)
        for (int j = 0; j < sc->tethers[i].nchannels; j++)
            if ((rc = check_channel(sc, "tethers", sc->tethers[i].name, FX_CH_TETHER, 0, sc->tethers[i].channels,
                                    sc->tethers[i].nchannels, j, err))) return rc;
    return FX_OK;
}

/* Default columns: t, each element's main channels (or its `channels`
 * list), the energy audit and momentum. */
static int default_columns(const fx_scene *sc, char out[][FX_SCENE_STR], int max, int *n, fx_err *err)
{
    static const char *const bch[] = {"x", "y", "z", "wx", "wy", "wz", "tilt_deg"};
    static const char *const tch[] = {"tension", "length", "phi_deg", "distance", "midspan"};
    char tmp[FX_SCENE_MAX_COLS * 2][FX_SCENE_STR];
    int k = 0;
#define PUT(...) snprintf(tmp[k < 2 * max - 1 ? k++ : k], FX_SCENE_STR, __VA_ARGS__)
/* (a checked channel name is a few letters: %.30s keeps name.channel within FX_SCENE_STR) */
#define LISTED(e) for (int j = 0; j < (e).nchannels; j++) if (strcmp((e).channels[j], "none")) PUT("%s.%.30s", (e).name, (e).channels[j])
    PUT("t");
    for (int i = 0; i < sc->nbodies; i++) {
        if (sc->bodies[i].nchannels) { LISTED(sc->bodies[i]); continue; }
        for (int j = 0; j < 7; j++) PUT("%s.%s", sc->bodies[i].name, bch[j]);
    }
    for (int i = 0; i < sc->npanels; i++) {
        if (sc->panels[i].nchannels) { LISTED(sc->panels[i]); continue; }
        for (int j = 0; j < sc->panels[i].modes; j++) PUT("%s.q%d", sc->panels[i].name, j + 1);
        PUT("%s.tip", sc->panels[i].name);
    }
    for (int i = 0; i < sc->ntethers; i++) {
        if (sc->tethers[i].nchannels) { LISTED(sc->tethers[i]); continue; }
        for (int j = 0; j < 5; j++) PUT("%s.%s", sc->tethers[i].name, tch[j]);
    }
    for (int i = 0; i < sc->nthrusters; i++)
        for (int j = 0; j < 3; j++) PUT("%s.%s", sc->thrusters[i].name, thruster_ch[j]);
    for (int i = 0; i < sc->nmembranes; i++)
        for (int j = 0; j < 3; j++) PUT("%s.%s", sc->membranes[i].name, membrane_ch[j]);
    for (int i = 0; i < sc->ncompliant; i++)
        for (int j = 0; j < 3; j++) PUT("%s.%s", sc->compliant[i].name, compliant_ch[j]);
    for (int j = 1; j < 6; j++) PUT("%s", world_ch[j]);
#undef PUT
#undef LISTED
    if (k > max)
        return fx_errf(err, FX_EINPUT, "outputs.columns = []: the default has %d or more channels, more than %d: list them "
                       "(or choose fewer with the elements' channels)", k, max);
    for (int i = 0; i < k; i++) memcpy(out[i], tmp[i], FX_SCENE_STR);
    *n = k;
    return FX_OK;
}

/* "alias=chan" -> alias and chan (no alias: both the channel). */
static void split_alias(const char *spec, char *alias, char *chan)
{
    const char *eq = strchr(spec, '=');
    if (eq) {
        snprintf(alias, FX_SCENE_STR, "%.*s", (int)(eq - spec), spec);
        snprintf(chan, FX_SCENE_STR, "%s", eq + 1);
    } else {
        snprintf(alias, FX_SCENE_STR, "%s", spec);
        snprintf(chan, FX_SCENE_STR, "%s", spec);
    }
    for (char *s = alias + strlen(alias); s > alias && s[-1] == ' ';) *--s = 0;
    char *c = chan;
    while (*c == ' ') c++;
    memmove(chan, c, strlen(c) + 1);
}

/* ---- results ---- */

typedef struct fx_ref { int kind, elem, res; } fx_ref;
enum { RES_ONE = 0, RES_ARRAY, RES_MAX };

static int resolve_ref(const fx_scene *sc, const char *s, fx_ref *r, const char *spec, fx_err *err)
{
    char name[FX_SCENE_NAME], res[FX_SCENE_STR];
    while (*s == ' ') s++;
    const char *dot = strchr(s, '.');
    if (!dot || (size_t)(dot - s) >= sizeof name)
        return fx_errf(err, FX_EINPUT, "outputs.results: %s: expected element.result", spec);
    snprintf(name, sizeof name, "%.*s", (int)(dot - s), s);
    snprintf(res, sizeof res, "%s", dot + 1);
    for (char *e = res + strlen(res); e > res && e[-1] == ' ';) *--e = 0;
    r->kind = elem_kind(sc, name, &r->elem);
    const char *const *tab = r->kind == FX_CH_BODY ? body_res : r->kind == FX_CH_PANEL ? panel_res
                           : r->kind == FX_CH_TETHER ? tether_res : r->kind == FX_CH_THRUSTER ? thruster_res
                           : r->kind == FX_CH_MEMBRANE ? membrane_res : r->kind == FX_CH_COMPLIANT ? compliant_res : NULL;
    if (!tab) return fx_errf(err, FX_EINPUT, "outputs.results: %s: the scene has no element %s", spec, name);
    r->res = lookup(tab, res);
    if (r->res < 0) return fx_errf(err, FX_EINPUT, "outputs.results: %s: %s has no result %s", spec, name, res);
    return FX_OK;
}

/* Parses "alias=expr" into alias, form and refs. */
static int parse_result(const fx_scene *sc, const char *spec, char *alias, int *form, fx_ref *refs, int *n, fx_err *err)
{
    char expr[FX_SCENE_STR];
    if (!strchr(spec, '=')) return fx_errf(err, FX_EINPUT, "outputs.results: %s: expected alias=element.result", spec);
    split_alias(spec, alias, expr);
    char *body = expr;
    *form = RES_ONE;
    *n = 0;
    size_t len = strlen(expr);
    if (expr[0] == '[' && len > 1 && expr[len - 1] == ']') {
        *form = RES_ARRAY;
        expr[len - 1] = 0;
        body = expr + 1;
    } else if (!strncmp(expr, "max(", 4) && expr[len - 1] == ')') {
        *form = RES_MAX;
        expr[len - 1] = 0;
        body = expr + 4;
    }
    char *save = NULL;
    for (char *tok = strtok_r(body, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (*n >= FX_SCENE_MAX_PANELS + FX_SCENE_MAX_TETHERS) return fx_errf(err, FX_EINPUT, "outputs.results: %s: too many entries", spec);
        int rc = resolve_ref(sc, tok, &refs[(*n)++], spec, err);
        if (rc) return rc;
    }
    if (*form == RES_ONE && *n != 1) return fx_errf(err, FX_EINPUT, "outputs.results: %s: expected one element.result", spec);
    return FX_OK;
}

int fx_scene_out_check(const fx_scene *sc, fx_err *err)
{
    char cols[FX_SCENE_MAX_COLS][FX_SCENE_STR];
    int n = sc->outputs.ncolumns, rc;
    if ((rc = check_elem_channels(sc, err))) return rc;
    if (n == 0 && (rc = default_columns(sc, cols, FX_SCENE_MAX_COLS, &n, err))) return rc;
    for (int i = 0; i < n; i++) {
        char alias[FX_SCENE_STR], chan[FX_SCENE_STR];
        fx_chan c;
        split_alias(sc->outputs.ncolumns ? sc->outputs.columns[i] : cols[i], alias, chan);
        if ((rc = resolve_chan(sc, chan, &c, err))) return rc;
    }
    for (int i = 0; i < sc->outputs.nresults; i++) {
        char alias[FX_SCENE_STR];
        int form, nr;
        fx_ref refs[FX_SCENE_MAX_PANELS + FX_SCENE_MAX_TETHERS];
        if ((rc = parse_result(sc, sc->outputs.results[i], alias, &form, refs, &nr, err))) return rc;
    }
    return FX_OK;
}

static void make_plan(fx_scene_out *o);

int fx_scene_out_open(fx_scene_out *o, const fx_scene *sc, const fx_built *b, const char *dir, fx_err *err)
{
    const fx_config *params = o->params;
    fx_scene_plots_fn plots = o->plots;
    fx_scene_result_hook hook = o->result_hook;
    void *pd = o->plots_data;
    memset(o, 0, sizeof *o);
    o->params = params;
    o->plots = plots;
    o->plots_data = pd;
    o->result_hook = hook;
    o->sc = sc;
    o->b = b;
    o->dir = dir;
    for (int i = 0; i < sc->ncompliant; i++) { /* each pair's membrane and body, by name */
        for (int k = 0; k < sc->nmembranes; k++)
            if (!strcmp(sc->membranes[k].name, sc->compliant[i].a)) o->compliant_mb[i][0] = k;
        o->compliant_mb[i][1] = fx_scene_body_index(sc, sc->compliant[i].b);
    }
    char specs[FX_SCENE_MAX_COLS][FX_SCENE_STR], chan[FX_SCENE_STR];
    int n = sc->outputs.ncolumns, rc;
    if (n) memcpy(specs, sc->outputs.columns, sizeof specs);
    else if ((rc = default_columns(sc, specs, FX_SCENE_MAX_COLS, &n, err))) return rc;
    const char *names[FX_SCENE_MAX_COLS];
    for (int i = 0; i < n; i++) {
        split_alias(specs[i], o->names[i], chan);
        if ((rc = resolve_chan(sc, chan, &o->cols[i], err))) return rc;
        names[i] = o->names[i];
    }
    o->ncols = n;
    for (int i = 0; i < sc->ntethers; i++) {
        o->tether_ab[i][0] = fx_scene_body_index(sc, sc->tethers[i].a);
        o->tether_ab[i][1] = fx_scene_body_index(sc, sc->tethers[i].b);
    }
    /* the tilt's maximum is a result only without outputs.results or when one names a body */
    o->need_tilt = sc->outputs.nresults == 0;
    for (int i = 0; i < sc->outputs.nresults && !o->need_tilt; i++) {
        char alias[FX_SCENE_STR];
        int form, nr = 0;
        fx_ref refs[FX_SCENE_MAX_PANELS + FX_SCENE_MAX_TETHERS];
        if (parse_result(sc, sc->outputs.results[i], alias, &form, refs, &nr, NULL)) o->need_tilt = 1;
        for (int k = 0; k < nr; k++) o->need_tilt |= refs[k].kind == FX_CH_BODY;
    }
    make_plan(o);
    char path[1200];
    if ((rc = fx_series_open(&o->ts, fx_path(path, sizeof path, dir, "timeseries.csv"), names, n, err))) return rc;
    for (int i = 0; i < n; i++) /* a broken panel's q and tip are nan, by design */
        if (o->cols[i].kind == FX_CH_PANEL) fx_series_allow_nan(&o->ts, i);
    return fx_events_open(&o->ev, fx_path(path, sizeof path, dir, "events.csv"), err);
}

static double body_tilt(const fx_body *b)
{
    double R[9];
    fx_body_rot(b, R);
    double c = R[0] > 1 ? 1 : R[0] < -1 ? -1 : R[0];
    return acos(c) * 180.0 / M_PI;
}

/* Compliant pair i's channel: its membrane's contact force and depth, its body's impulse. */
static double compliant_value(const fx_scene_out *o, int i, int chan)
{
    const fx_elem *e = o->b->membranes[o->compliant_mb[i][0]];
    if (chan == 2) {
        double J[3];
        fx_membrane_contact_impulse(e, o->b->bodies[o->compliant_mb[i][1]], J);
        return fx_v3_norm(J);
    }
    fx_membrane_stats st;
    fx_membrane_stats_get(e, &st);
    return chan == 0 ? fx_v3_norm(st.f_contact) : st.depth_max;
}

/* ---- the sample ----
 * The plan (make_plan, at open) gives each column a slot of o->val: the
 * world's, each body's, tether's and panel's channels have a block of slots,
 * filled once per sample with what the columns of that element need (a body's
 * position once for x, y, z, a tether's distance and phi; a panel's q, all
 * of them, in one copy); a column of the
 * other kinds (thrusters, membranes, compliant pairs) has a slot of its own,
 * filled by chan_value. A row is then a gather. Each value is computed by the
 * same calls, in the same order of operations, as when every column computed
 * its own. */
enum { BODY_SLOTS = 10, TETHER_SLOTS = 7, PANEL_SLOTS = FX_MAX_MODES + 1 }; /* an element's channels */
enum { SLOT_BODY = 6, SLOT_TETHER = SLOT_BODY + BODY_SLOTS * FX_SCENE_MAX_BODIES,
       SLOT_PANEL = SLOT_TETHER + TETHER_SLOTS * FX_SCENE_MAX_TETHERS,
       SLOT_OTHER = SLOT_PANEL + PANEL_SLOTS * FX_SCENE_MAX_PANELS };
_Static_assert(SLOT_OTHER + FX_SCENE_MAX_COLS == FX_SCENE_OUT_SLOTS, "scene_out.h: FX_SCENE_OUT_SLOTS");
_Static_assert(PANEL_TIP == 12, "sample_panel: a broken panel's 13 slots");
_Static_assert(sizeof body_ch / sizeof *body_ch == BODY_SLOTS + 1 && sizeof tether_ch / sizeof *tether_ch == TETHER_SLOTS + 1,
               "a body's and a tether's slots are its channels");

/* body_need bits; tether_need bits (phi's end points at a body's origin are that body's x) */
enum { NEED_X = 1, NEED_V = 2, NEED_W = 4, NEED_TILT = 8 };
enum { NEED_PHI = 1, NEED_DIST = 2, PHI_A_AT_X = 4, PHI_B_AT_X = 8 };

/* where body, tether or panel i's block of slots starts */
static int body_slot(int i) { return SLOT_BODY + BODY_SLOTS * i; }
static int tether_slot(int i) { return SLOT_TETHER + TETHER_SLOTS * i; }
static int panel_slot(int i) { return SLOT_PANEL + PANEL_SLOTS * i; }
static double *body_val(fx_scene_out *o, int i) { return o->val + body_slot(i); }
static double *tether_val(fx_scene_out *o, int i) { return o->val + tether_slot(i); }
static double *panel_val(fx_scene_out *o, int i) { return o->val + panel_slot(i); }

static int at_origin(const double p[3])
{
    static const double zero[3] = {0, 0, 0};
    return !memcmp(p, zero, sizeof zero); /* +0.0 only: then the transform is the origin's, bit for bit */
}

static void make_plan(fx_scene_out *o)
{
    const fx_scene *sc = o->sc;
    for (int i = 0; i < sc->nbodies && o->need_tilt; i++) o->body_need[i] |= NEED_TILT;
    for (int i = 0; i < o->ncols; i++) {
        const fx_chan *c = &o->cols[i];
        int e = c->elem, ch = c->chan;
        switch (c->kind) {
        case FX_CH_WORLD:
            o->slot[i] = (short)ch;
            if (ch >= 3) o->need_p = 1;
            break;
        case FX_CH_BODY:
            o->slot[i] = (short)(body_slot(e) + ch);
            o->body_need[e] |= ch < 3 ? NEED_X : ch < 6 ? NEED_V : ch < 9 ? NEED_W : NEED_TILT;
            break;
        case FX_CH_TETHER: {
            const fx_scene_tether *t = &sc->tethers[e];
            int a = o->tether_ab[e][0], b = o->tether_ab[e][1];
            o->slot[i] = (short)(tether_slot(e) + ch);
            if (ch == 4) {
                o->tether_need[e] |= NEED_DIST;
                o->body_need[a] |= NEED_X;
                o->body_need[b] |= NEED_X;
            } else if (ch == 3) {
                o->tether_need[e] |= NEED_PHI;
                if (at_origin(t->a_point)) { o->tether_need[e] |= PHI_A_AT_X; o->body_need[a] |= NEED_X; }
                if (at_origin(t->b_point)) { o->tether_need[e] |= PHI_B_AT_X; o->body_need[b] |= NEED_X; }
            }
            break;
        }
        case FX_CH_PANEL:
            o->slot[i] = (short)(panel_slot(e) + ch);
            break;
        default:
            o->slot[i] = (short)(SLOT_OTHER + o->nother);
            o->other_col[o->nother++] = (short)i;
        }
    }
}

static void sample_body(fx_scene_out *o, int i, unsigned need)
{
    static const double zero[3] = {0, 0, 0};
    const fx_body *bd = o->b->bodies[i];
    double *v = body_val(o, i);
    if (need & NEED_X) fx_body_point_w(bd, zero, v);
    if (need & NEED_V) fx_body_point_vel_w(bd, zero, v + 3);
    if (need & NEED_W) {
        const dReal *w = dBodyGetAngularVel(bd->id);
        v[6] = w[0]; v[7] = w[1]; v[8] = w[2];
    }
    if (need & NEED_TILT) v[9] = body_tilt(bd);
}

/* The angle between tether i's chord (a point -> b point) and its body a's
 * x axis, rad, with the bodies resolved at open and an end point at a body's
 * origin read from this sample's x of that body. */
static double tether_phi(fx_scene_out *o, int i, unsigned need)
{
    const fx_scene_tether *t = &o->sc->tethers[i];
    int ia = o->tether_ab[i][0], ib = o->tether_ab[i][1];
    const fx_body *a = o->b->bodies[ia];
    double A[3], B[3], d[3], xb[3];
    if (need & PHI_A_AT_X) fx_v3_copy(A, body_val(o, ia));
    else fx_body_point_w(a, t->a_point, A);
    if (need & PHI_B_AT_X) fx_v3_copy(B, body_val(o, ib));
    else fx_body_point_w(o->b->bodies[ib], t->b_point, B);
    fx_v3_sub(d, B, A);
    const dReal *R = dBodyGetRotation(a->id); /* ODE's rows of 4: the x axis is R[0], R[4], R[8] */
    fx_v3_set(xb, R[0], R[4], R[8]);
    double c = fx_v3_dot(d, xb) / fx_v3_norm(d);
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

/* After the bodies (distance and phi read their x). */
static void sample_tether(fx_scene_out *o, int i, unsigned need)
{
    const fx_tether *t = (const fx_tether *)o->b->tethers[i];
    double *v = tether_val(o, i);
    v[0] = t->tension_b;
    v[1] = t->tension_a;
    v[2] = t->length;
    if (need & NEED_PHI) v[3] = tether_phi(o, i, need) * 180.0 / M_PI;
    if (need & NEED_DIST) {
        double d[3];
        fx_v3_sub(d, body_val(o, o->tether_ab[i][1]), body_val(o, o->tether_ab[i][0]));
        v[4] = fx_v3_norm(d);
    }
    v[5] = t->midspan;
    v[6] = t->slack;
}

/* Panel i's q and tip (nan after its break), and the largest |tip| while intact. */
static void sample_panel(fx_scene_out *o, int i)
{
    const fx_elem *e = o->b->panel_elem[i];
    int k = o->b->panel_idx[i];
    double *v = panel_val(o, i);
    static const double broken[PANEL_TIP + 1] = {NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    if (!isnan(fx_modal_break_time(e, k))) {
        memcpy(v, broken, sizeof broken);
        return;
    }
    double tip = fx_modal_tip(e, k);
    memcpy(v, fx_modal_qs(e, k), FX_MAX_MODES * sizeof *v); /* every q: a fixed-size copy (the columns read theirs) */
    v[PANEL_TIP] = tip;
    if (fabs(tip) > o->max_abs_tip[i]) o->max_abs_tip[i] = fabs(tip);
}

/* A column of a thruster, membrane or compliant pair. */
static double chan_value(const fx_scene_out *o, const fx_chan *c)
{
    const fx_built *b = o->b;
    switch (c->kind) {
    case FX_CH_MEMBRANE: {
        const fx_elem *e = b->membranes[c->elem];
        if (c->chan == 0) return fx_membrane_max_deflection(e);
        if (c->chan == 1) return fx_membrane_deflection(e, fx_membrane_centre_node(e));
        fx_membrane_stats st;
        fx_membrane_stats_get(e, &st);
        return st.ncontact;
    }
    case FX_CH_COMPLIANT: return compliant_value(o, c->elem, c->chan);
    default: {
        const fx_thruster *th = b->thrusters[c->elem];
        return c->chan < 3 ? th->f_w[c->chan] : c->chan == 3 ? th->work : fx_v3_norm(th->f_w);
    }
    }
}

/* The results tracked over the samples, besides the panels' (sample_panel). */
static void track(fx_scene_out *o, const fx_run *r)
{
    const fx_scene *sc = o->sc;
    double t = r->w->t;
    for (int i = 0; i < sc->ntethers; i++) {
        double T = ((const fx_tether *)o->b->tethers[i])->tension_b;
        if (T > o->tension_max[i]) o->tension_max[i] = T;
        if (t >= sc->outputs.mean_t0 && t <= sc->outputs.mean_t1) {
            o->tension_sum[i] += T;
            o->tension_n[i]++;
        }
    }
    for (int i = 0; i < sc->nbodies && o->need_tilt; i++) {
        double a = body_val(o, i)[9];
        if (a > o->tilt_max[i]) o->tilt_max[i] = a;
    }
    for (int i = 0; i < sc->nmembranes; i++) {
        double d = fx_membrane_max_deflection(o->b->membranes[i]);
        if (d > o->defl_max[i]) o->defl_max[i] = d;
    }
    for (int i = 0; i < sc->ncompliant; i++) {
        double f = compliant_value(o, i, 0), d = compliant_value(o, i, 1);
        if (f > o->cforce_max[i]) o->cforce_max[i] = f;
        if (d > o->cdepth_max[i]) o->cdepth_max[i] = d;
    }
}

int fx_scene_out_sample(fx_scene_out *o, fx_run *r)
{
    const fx_scene *sc = o->sc;
    double *v = o->val, row[FX_SCENE_MAX_COLS];
    v[0] = r->w->t;
    v[1] = r->energy;
    v[2] = r->work;
    if (o->need_p && r->want_p) fx_v3_copy(v + 3, r->p); /* the audit's (fx_run.want_p) */
    else if (o->need_p) fx_world_momentum(r->w, v + 3);
    for (int i = 0; i < sc->nbodies; i++)
        if (o->body_need[i]) sample_body(o, i, o->body_need[i]);
    for (int i = 0; i < sc->ntethers; i++) sample_tether(o, i, o->tether_need[i]);
    for (int i = 0; i < sc->npanels; i++) sample_panel(o, i);
    for (int j = 0; j < o->nother; j++) v[SLOT_OTHER + j] = chan_value(o, &o->cols[o->other_col[j]]);
#pragma GCC unroll 4
    for (int i = 0; i < o->ncols; i++) row[i] = v[o->slot[i]];
    track(o, r);
    fx_err err;
    int rc = fx_series_add(&o->ts, row, &err);
    if (!rc) rc = fx_events_flush(&o->ev, r->w, &err);
    if (rc) r->err = err;
    return rc;
}

int fx_scene_out_col(const fx_scene_out *o, const char *channel)
{
    fx_chan c;
    if (resolve_chan(o->sc, channel, &c, NULL)) return -1;
    for (int i = 0; i < o->ncols; i++)
        if (o->cols[i].kind == c.kind && o->cols[i].elem == c.elem && o->cols[i].chan == c.chan) return i;
    return -1;
}

/* ---- summary ---- */

static double result_value(const fx_scene_out *o, const fx_ref *r)
{
    switch (r->kind) {
    case FX_CH_BODY: return o->tilt_max[r->elem];
    case FX_CH_PANEL:
        if (r->res == 0) return fx_modal_break_time(o->b->panel_elem[r->elem], o->b->panel_idx[r->elem]);
        return o->max_abs_tip[r->elem];
    case FX_CH_TETHER:
        if (r->res == 0) return o->tension_max[r->elem];
        return o->tension_n[r->elem] ? o->tension_sum[r->elem] / o->tension_n[r->elem] : NAN;
    case FX_CH_MEMBRANE: return o->defl_max[r->elem];
    case FX_CH_COMPLIANT:
        return r->res == 0 ? o->cforce_max[r->elem] : r->res == 1 ? o->cdepth_max[r->elem] : compliant_value(o, r->elem, 2);
    default: return o->b->thrusters[r->elem]->work;
    }
}

static cJSON *num_or_null(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static void add_aliased(const fx_scene_out *o, cJSON *s)
{
    for (int i = 0; i < o->sc->outputs.nresults; i++) {
        char alias[FX_SCENE_STR];
        int form, n;
        fx_ref refs[FX_SCENE_MAX_PANELS + FX_SCENE_MAX_TETHERS];
        if (parse_result(o->sc, o->sc->outputs.results[i], alias, &form, refs, &n, NULL)) continue; /* checked before the run */
        if (form == RES_ONE) {
            fx_json_num(s, alias, result_value(o, &refs[0]));
            if (o->result_hook) o->result_hook(o, s, alias, o->plots_data);
        } else if (form == RES_ARRAY) {
            cJSON *a = cJSON_AddArrayToObject(s, alias);
            for (int k = 0; k < n; k++) cJSON_AddItemToArray(a, num_or_null(result_value(o, &refs[k])));
        } else {
            double m = 0; /* of an empty list; the results are magnitudes */
            for (int k = 0; k < n; k++) {
                double v = result_value(o, &refs[k]);
                if (k == 0 || v > m) m = v;
            }
            fx_json_num(s, alias, m);
            if (o->result_hook) o->result_hook(o, s, alias, o->plots_data);
        }
    }
}

static void add_elem_results(const fx_scene_out *o, cJSON *res, int kind, int n, const char *const *names,
                             const char *(*name_of)(const fx_scene *, int))
{
    for (int i = 0; i < n; i++) {
        cJSON *e = cJSON_AddObjectToObject(res, name_of(o->sc, i));
        for (int k = 0; names[k]; k++) {
            fx_ref r = {kind, i, k};
            fx_json_num(e, names[k], result_value(o, &r));
        }
    }
}

static const char *body_name(const fx_scene *sc, int i) { return sc->bodies[i].name; }
static const char *panel_name(const fx_scene *sc, int i) { return sc->panels[i].name; }
static const char *tether_name(const fx_scene *sc, int i) { return sc->tethers[i].name; }
static const char *thruster_name(const fx_scene *sc, int i) { return sc->thrusters[i].name; }
static const char *membrane_name(const fx_scene *sc, int i) { return sc->membranes[i].name; }
static const char *compliant_name(const fx_scene *sc, int i) { return sc->compliant[i].name; }

static cJSON *summary(const fx_scene_out *o, const fx_run *r, int run_rc)
{
    const fx_scene *sc = o->sc;
    cJSON *s;
    if (o->params) s = fx_summary_new(sc->outputs.scenario, o->params);
    else {
        s = cJSON_CreateObject();
        cJSON_AddStringToObject(s, "scenario", sc->outputs.scenario);
        cJSON_AddStringToObject(s, "version", FX_VERSION);
        cJSON_AddItemToObject(s, "parameters", fx_scene_json(sc));
    }
    cJSON_AddStringToObject(s, "status", fx_run_status(run_rc));
    if (run_rc) cJSON_AddStringToObject(s, "error", r->err.msg);
    if (sc->outputs.nresults) add_aliased(o, s);
    else {
        cJSON *res = cJSON_AddObjectToObject(s, "results");
        add_elem_results(o, res, FX_CH_BODY, sc->nbodies, body_res, body_name);
        add_elem_results(o, res, FX_CH_PANEL, sc->npanels, panel_res, panel_name);
        add_elem_results(o, res, FX_CH_TETHER, sc->ntethers, tether_res, tether_name);
        add_elem_results(o, res, FX_CH_THRUSTER, sc->nthrusters, thruster_res, thruster_name);
        add_elem_results(o, res, FX_CH_MEMBRANE, sc->nmembranes, membrane_res, membrane_name);
        add_elem_results(o, res, FX_CH_COMPLIANT, sc->ncompliant, compliant_res, compliant_name);
    }
    cJSON_AddNumberToObject(s, "t_end", r->w->t);
    cJSON_AddNumberToObject(s, "steps", (double)r->w->steps);
    double E = fx_world_energy(r->w), W = fx_run_thrust_work(r->w);
    cJSON_AddNumberToObject(s, "energy_initial", r->e0);
    cJSON_AddNumberToObject(s, "energy_residual", E - W - r->e0);
    cJSON_AddNumberToObject(s, "wall_s", r->wall_s);
    fx_json_num(s, "real_time_factor", r->wall_s > 0 ? r->w->t / r->wall_s : NAN);
    return s;
}

cJSON *fx_scene_json(const fx_scene *sc)
{
    cJSON *root = cJSON_CreateObject();
    for (const fx_scene_kind *k = fx_scene_kinds; k->section; k++) {
        int named = k->n_off != (size_t)-1, n = fx_scene_count(sc, k);
        cJSON *sec = cJSON_AddObjectToObject(root, k->section);
        for (int i = 0; i < n; i++) {
            const void *e = fx_scene_elem(sc, k, i);
            cJSON *o = named ? cJSON_AddObjectToObject(sec, (const char *)e) : sec;
            for (const fx_scene_key *key = k->keys; key->d.key; key++) {
                if (fx_scene_key_skipped(key, e)) continue; /* an optional key at its default */
                if (key->kind == FX_SK_LIST) {
                    const char(*items)[FX_SCENE_STR] = (const void *)((const char *)e + key->off);
                    int m = *(const int *)((const char *)e + key->count_off);
                    cJSON *a = cJSON_AddArrayToObject(o, key->d.key);
                    for (int j = 0; j < m; j++) cJSON_AddItemToArray(a, cJSON_CreateString(items[j]));
                    continue;
                }
                fx_value v = fx_scene_key_value(key, e);
                switch (key->d.type) {
                case FX_T_STRING: cJSON_AddStringToObject(o, key->d.key, v.s); break;
                case FX_T_INT: cJSON_AddNumberToObject(o, key->d.key, v.v[0]); break;
                case FX_T_DOUBLE:
                    if (isinf(v.v[0])) cJSON_AddStringToObject(o, key->d.key, "inf");
                    else cJSON_AddNumberToObject(o, key->d.key, v.v[0]);
                    break;
                case FX_T_VEC3: cJSON_AddItemToObject(o, key->d.key, cJSON_CreateDoubleArray(v.v, 3)); break;
                }
            }
        }
    }
    return root;
}

/* ---- default plots per element kind ---- */

static const char *col_name(const fx_scene_out *o, const char *fmt, const char *elem, int j)
{
    static char buf[FX_SCENE_STR];
    char ch[FX_SCENE_STR];
    snprintf(ch, sizeof ch, fmt, elem, j);
    int c = fx_scene_out_col(o, ch);
    if (c < 0) return NULL;
    snprintf(buf, sizeof buf, "%s", o->names[c]);
    return buf;
}

static int plot_panels(const fx_scene_out *o, fx_err *err)
{
    const fx_scene *sc = o->sc;
    fx_plot *p = fx_plot_new(1200, 420 * sc->npanels, sc->npanels, 1);
    for (int i = 0; i < sc->npanels; i++) {
        const fx_scene_panel *sp = &sc->panels[i];
        char title[128], label[32];
        double tb = fx_modal_break_time(o->b->panel_elem[i], o->b->panel_idx[i]);
        if (isnan(tb)) snprintf(title, sizeof title, "panel %s: tip deflection (intact)", sp->name);
        else snprintf(title, sizeof title, "panel %s: tip deflection (breaks at t = %.2f s)", sp->name, tb);
        fx_plot_panel(p, i, title, "t, s", "q, m");
        for (int j = 0; j < sp->modes; j++) {
            const char *n = col_name(o, "%s.q%d", sp->name, j + 1);
            snprintf(label, sizeof label, "mode %d", j + 1);
            if (n) fx_series_plot(p, i, &o->ts, n, label, j + 1, FX_PLOT_SOLID);
        }
        const char *n = col_name(o, "%s.tip", sp->name, 0);
        if (n) fx_series_plot(p, i, &o->ts, n, "total", 0, FX_PLOT_SOLID);
        if (isfinite(sp->break_q)) {
            fx_plot_hline(p, i, sp->break_q, "break_q");
            fx_plot_hline(p, i, -sp->break_q, NULL);
        }
    }
    return fx_plot_save_in(p, o->dir, "deflection.png", err);
}

static int plot_tethers(const fx_scene_out *o, fx_err *err)
{
    const fx_scene *sc = o->sc;
    fx_plot *p = fx_plot_new(1200, 380 * sc->ntethers, sc->ntethers, 1);
    for (int i = 0; i < sc->ntethers; i++) {
        char title[320];
        snprintf(title, sizeof title, "tether %s (%s, %s -> %s): tension at %s", sc->tethers[i].name,
                 sc->tethers[i].model, sc->tethers[i].a, sc->tethers[i].b, sc->tethers[i].b);
        fx_plot_panel(p, i, title, "t, s", "T, N");
        const char *n = col_name(o, "%s.tension", sc->tethers[i].name, 0);
        if (n) fx_series_plot(p, i, &o->ts, n, NULL, i % 6, FX_PLOT_SOLID);
    }
    return fx_plot_save_in(p, o->dir, "tension.png", err);
}

static int plot_bodies(const fx_scene_out *o, fx_err *err)
{
    const fx_scene *sc = o->sc;
    fx_plot *p = fx_plot_new(1200, 800, 2, 1);
    fx_plot_panel(p, 0, "bodies: x of the geometric origin", "t, s", "x, m");
    fx_plot_panel(p, 1, "bodies: tilt of the body x axis from the world x axis", "t, s", "deg");
    for (int i = 0; i < sc->nbodies; i++) {
        const char *n = col_name(o, "%s.x", sc->bodies[i].name, 0);
        if (n) fx_series_plot(p, 0, &o->ts, n, sc->bodies[i].name, i % 6, FX_PLOT_SOLID);
        n = col_name(o, "%s.tilt_deg", sc->bodies[i].name, 0);
        if (n) fx_series_plot(p, 1, &o->ts, n, sc->bodies[i].name, i % 6, FX_PLOT_SOLID);
    }
    return fx_plot_save_in(p, o->dir, "bodies.png", err);
}

static int plot_energy(const fx_scene_out *o, double e0, fx_err *err)
{
    const fx_series *s = &o->ts;
    int ce = fx_scene_out_col(o, "energy"), cw = fx_scene_out_col(o, "work");
    fx_plot *p = fx_plot_new(1200, 800, 2, 1);
    fx_plot_panel(p, 0, "energy audit: total energy E and thrust work W", "t, s", "J");
    fx_plot_panel(p, 1, "residual E - W - E0 (zero for an exact integration without damping)", "t, s", "J");
    if (ce >= 0 && cw >= 0) {
        double *t = fx_series_get(s, 0), *e = fx_series_get(s, ce), *wk = fx_series_get(s, cw);
        double *res = malloc((size_t)(s->nrows ? s->nrows : 1) * sizeof *res);
        if (t && e && wk && res) {
            for (int r = 0; r < s->nrows; r++) res[r] = e[r] - wk[r] - e0;
            fx_plot_series(p, 0, t, e, s->nrows, "E", 0, FX_PLOT_SOLID);
            fx_plot_series(p, 0, t, wk, s->nrows, "W (thrust work)", 1, FX_PLOT_DASHED);
            fx_plot_series(p, 1, t, res, s->nrows, NULL, 3, FX_PLOT_SOLID);
        }
        free(t); free(e); free(wk); free(res);
    }
    return fx_plot_save_in(p, o->dir, "energy.png", err);
}

static int plot_membranes(const fx_scene_out *o, fx_err *err)
{
    const fx_scene *sc = o->sc;
    fx_plot *p = fx_plot_new(1200, 800, 2, 1);
    fx_plot_panel(p, 0, "membranes: largest node deflection from the flat plane", "t, s", "m");
    fx_plot_panel(p, 1, "compliant pairs: contact force of the membrane's nodes", "t, s", "N");
    for (int i = 0; i < sc->nmembranes; i++) {
        const char *n = col_name(o, "%s.deflection", sc->membranes[i].name, 0);
        if (n) fx_series_plot(p, 0, &o->ts, n, sc->membranes[i].name, i % 6, FX_PLOT_SOLID);
    }
    for (int i = 0; i < sc->ncompliant; i++) {
        const char *n = col_name(o, "%s.force", sc->compliant[i].name, 0);
        if (n) fx_series_plot(p, 1, &o->ts, n, sc->compliant[i].name, i % 6, FX_PLOT_SOLID);
    }
    return fx_plot_save_in(p, o->dir, "membrane.png", err);
}

static int default_plots(const fx_scene_out *o, double e0, fx_err *err)
{
    int rc;
    if (o->sc->nmembranes && (rc = plot_membranes(o, err))) return rc;
    if (o->sc->npanels && (rc = plot_panels(o, err))) return rc;
    if (o->sc->ntethers && (rc = plot_tethers(o, err))) return rc;
    if ((rc = plot_bodies(o, err))) return rc;
    return plot_energy(o, e0, err);
}

int fx_scene_out_close(fx_scene_out *o, fx_run *r, int run_rc, fx_err *err)
{
    /* every other output first, so the summary's status covers them all */
    fx_err e;
    int rc = fx_events_close(&o->ev, r->w, &e);
    if (!rc) rc = fx_csv_close(&o->ts.csv, &e);
    if (!rc) rc = o->plots ? o->plots(o, r->e0, o->plots_data, &e) : default_plots(o, r->e0, &e);
    int first = rc && !run_rc; /* an output failed in a run that was ok: its error is the run's */
    if (first) {
        run_rc = rc;
        r->err = e;
    }
    char path[1200];
    cJSON *s = summary(o, r, run_rc);
    int src = fx_summary_write(s, fx_path(path, sizeof path, o->dir, "summary.json"), err);
    cJSON_Delete(s);
    fx_series_close(&o->ts, NULL);
    if (src) return src;
    if (first) *err = e; /* later failures after the first are not repeated */
    return run_rc;
}
