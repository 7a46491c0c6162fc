/* model/parse_design.c: the engine: and design: sections of the .problem reader. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"
#include "model/terms_impl.h"
#include "model/event.h"

/* ---- engine ------------------------------------------------------------------------------ */

static const char *const engine_keys[] = {"cylinders", "strokes", "crank_axis", "idle", "cruise",
                                          "orders",    "margin",  "avoid",      "body", NULL};

void vo_parse_design_defaults(vo_design *d, vo_engine *e)
{
    e->strokes = 4;
    e->margin = 0.15;
    snprintf(d->opt.algorithm, sizeof d->opt.algorithm, "auto");
    d->opt.max_evaluations = 20000;
    d->opt.starts = 0;
    d->opt.seed = 1;
    d->opt.xtol_rel = 1e-6;
    d->opt.ftol_rel = 1e-9;
    d->opt.max_time = 0;
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        d->terms[t].weight = 1;
        d->terms[t].load = d->terms[t].shock = d->terms[t].harmonic = VO_NONE;
    }
}

/* [low, high] with 0 < low <= high */
static vibopt_status parse_speed_band(vo_pctx *c, struct fy_node *n, const char *key,
                                      double band[2], int *has)
{
    VO_TRY(vo_pvec(c, n, key, VO_Q_FREQUENCY, VO_POS, 2, band, has));
    if (*has && band[0] > band[1]) {
        struct fy_node *k, *v = vo_pget(n, key, &k);
        vo_ppush_key(c, key, k);
        return vo_perr(c, v, "expected [low, high] with low <= high, got [%g, %g] Hz", band[0],
                       band[1]);
    }
    return VIBOPT_OK;
}

static vibopt_status parse_order(vo_pctx *c, struct fy_node *item, double *out)
{
    const vo_engine *e = &c->p->engine;
    size_t len;
    const char *s;
    VO_TRY(vo_pscalar(c, item, "an order (a number or firing)", &s, &len));
    if (len == 6 && memcmp(s, "firing", 6) == 0) {
        /* firing order: cylinders fire once per 2 revolutions (4-stroke) or once per one */
        *out = (double)e->cylinders * 2.0 / (double)e->strokes;
        return VIBOPT_OK;
    }
    if (!vo_units_number(s, len, out))
        return vo_perr(c, item, "expected an order (a number or firing), got '%.*s'",
                       (int)(len > 40 ? 40 : len), s);
    return vo_pnum_node(c, item, VO_Q_NONE, VO_POS, out);
}

static vibopt_status parse_orders(vo_pctx *c, struct fy_node *n)
{
    vo_engine *e = &c->p->engine;
    struct fy_node *k, *v = vo_pget(n, "orders", &k), *item;
    size_t count = 1;
    void *it = NULL;
    vo_pmark m = {0, {0, 0}};
    if (k) {
        m = vo_ppush_key(c, "orders", k);
        if (v && fy_node_is_sequence(v)) {
            VO_TRY(vo_pseq_node(c, v, &count));
            if (!count)
                return vo_perr(c, v, "expected at least one order, got an empty list");
        }
    }
    e->orders = calloc(count, sizeof *e->orders);
    if (!e->orders)
        return vo_pnomem(c);
    e->norders = count;
    if (!k) {
        e->orders[0] = (double)e->cylinders * 2.0 / (double)e->strokes;
        return VIBOPT_OK;
    }
    if (!v || !fy_node_is_sequence(v)) {
        VO_TRY(parse_order(c, v, &e->orders[0]));
    } else {
        for (size_t i = 0; (item = fy_node_sequence_iterate(v, &it)) != NULL && i < count; i++) {
            vo_pmark mi = vo_ppush_index(c, i, item);
            VO_TRY(parse_order(c, item, &e->orders[i]));
            vo_ppop(c, mi);
        }
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_parse_engine(vo_pctx *c, struct fy_node *n)
{
    vo_engine *e = &c->p->engine;
    long cyl = 0, strokes = 4;
    VO_TRY(vo_pcheck_keys(c, n, engine_keys));
    e->present = 1;
    VO_TRY(vo_pint(c, n, "cylinders", 1, 64, VO_REQ, &cyl, NULL));
    VO_TRY(vo_pint(c, n, "strokes", 2, 4, 0, &strokes, NULL));
    if (strokes == 3) {
        struct fy_node *k, *v = vo_pget(n, "strokes", &k);
        vo_ppush_key(c, "strokes", k);
        return vo_perr(c, v, "expected 2 or 4, got 3");
    }
    e->cylinders = (int)cyl;
    e->strokes = (int)strokes;
    VO_TRY(vo_pdir(c, n, "crank_axis", 0, e->crank_axis, NULL));
    /* the powertrain body whose torque roll axis is reported (bodies are read by now) */
    VO_TRY(vo_pref(c, n, "body", "body", c->p->bodies, c->p->nbodies, sizeof *c->p->bodies, 0,
                   &e->body, NULL));
    VO_TRY(parse_speed_band(c, n, "idle", e->idle, &e->has_idle));
    VO_TRY(parse_speed_band(c, n, "cruise", e->cruise, &e->has_cruise));
    struct fy_node *ik, *ck;
    vo_pget(n, "idle", &ik);
    vo_pget(n, "cruise", &ck);
    e->idle_loc = ik ? vo_pnode_loc(c, ik) : (vo_loc){0, 0};
    e->cruise_loc = ck ? vo_pnode_loc(c, ck) : (vo_loc){0, 0};
    VO_TRY(parse_orders(c, n));
    VO_TRY(vo_pnum(c, n, "margin", VO_Q_PERCENT, VO_NONNEG, &e->margin, NULL));
    if (!(e->margin < 1)) {
        struct fy_node *k, *v = vo_pget(n, "margin", &k);
        vo_ppush_key(c, "margin", k);
        return vo_perr(c, v, "must be below 100%% (a bare number is a fraction: 0.15 = 15%%), "
                             "got %g%%", 100 * e->margin);
    }
    struct fy_node *k, *v = vo_pget(n, "avoid", &k);
    if (k) {
        vo_pmark m = vo_ppush_key(c, "avoid", k);
        VO_TRY(vo_pbands(c, v, &e->avoid, &e->navoid));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

/* ---- catalogue --------------------------------------------------------------------------- */

static const char *const design_keys[] = {"variables",   "catalogue", "objective",
                                          "constraints", "optimizer", NULL};
static const char *const part_keys[] = {"part",    "stiffness",
                                        "damping", "travel",
                                        "curves",  "dynamic",
                                        "rotational_stiffness", "rotational_damping",
                                        "attachment", NULL};

/* dynamic: of a part, read by the mounts' reader into a scratch mount carrying the part's
 * rates (a form written against the axis' rate sees the part's); the forms then belong to
 * the part, also when the reader failed half-way (the problem frees them). */
static vibopt_status parse_part_dynamic(vo_pctx *c, struct fy_node *item, vo_part *pt)
{
    vo_mount scratch;
    memset(&scratch, 0, sizeof scratch);
    memcpy(scratch.k, pt->k, sizeof scratch.k);
    vibopt_status st = vo_parse_dynamic(c, item, &scratch);
    memcpy(pt->dyn, scratch.dyn, sizeof pt->dyn);
    pt->has_dynamic = scratch.dynamic;
    return st;
}

/* A part's rotational rates (contract 10.4, what a 6-DOF bushing's data sheet gives) and
 * its attachment (10.6: a part sold with its bracket); vo_mount_take_part gives both to the
 * mount the optimiser snaps to the part. */
static vibopt_status parse_part_rotational(vo_pctx *c, struct fy_node *item, vo_part *pt)
{
    int has_k, has_c;
    VO_TRY(vo_pvec(c, item, "rotational_stiffness", VO_Q_ROT_STIFFNESS, VO_NONNEG, 3, pt->kr,
                   &has_k));
    VO_TRY(vo_pvec(c, item, "rotational_damping", VO_Q_ROT_DAMPING, VO_NONNEG, 3, pt->cr,
                   &has_c));
    pt->has_rotational = has_k || has_c;
    return vo_parse_part_attach(c, item, pt);
}

static vibopt_status parse_part(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_part *pt = &c->p->design.parts[i];
    VO_TRY(vo_pcheck_keys(c, item, part_keys));
    VO_TRY(vo_pname(c, item, "part", c->p->design.parts, i, sizeof *pt, "part"));
    VO_TRY(vo_pvec(c, item, "stiffness", VO_Q_STIFFNESS, VO_REQ | VO_NONNEG, 3, pt->k, NULL));
    if (pt->k[0] == 0 && pt->k[1] == 0 && pt->k[2] == 0) {
        struct fy_node *k, *v = vo_pget(item, "stiffness", &k);
        vo_ppush_key(c, "stiffness", k);
        return vo_perr(c, v, "must not be all zero");
    }
    VO_TRY(vo_pvec(c, item, "damping", VO_Q_DAMPING, VO_NONNEG, 3, pt->c, &pt->has_damping));
    VO_TRY(vo_pcurves(c, item, pt->k, pt->law, &pt->has_curves));
    VO_TRY(vo_ptravel(c, item, &pt->limits, pt->travel, &pt->has_travel));
    VO_TRY(parse_part_dynamic(c, item, pt));
    return parse_part_rotational(c, item, pt);
}

vibopt_status vo_parse_catalogue(vo_pctx *c, struct fy_node *design)
{
    vo_design *d = &c->p->design;
    VO_TRY(vo_pcheck_keys(c, design, design_keys));
    return vo_plist(c, design, "catalogue", 0, "part", sizeof *d->parts, (void **)&d->parts,
                    &d->nparts, parse_part);
}

/* ---- variables --------------------------------------------------------------------------- */

static const char *const variable_keys[] = {"name", "mounts", "mount", "param",
                                            "signs", "min",   "max",   NULL};

static const struct {
    const char *name;
    vo_param param;
    vo_quantity q;
    const char *unit;           /* SI unit, for messages */
} params[] = {
    {"position.x", VO_PARAM_POS_X, VO_Q_LENGTH, "m"},
    {"position.y", VO_PARAM_POS_Y, VO_Q_LENGTH, "m"},
    {"position.z", VO_PARAM_POS_Z, VO_Q_LENGTH, "m"},
    {"orientation.a", VO_PARAM_ORI_A, VO_Q_ANGLE, "rad"},
    {"orientation.b", VO_PARAM_ORI_B, VO_Q_ANGLE, "rad"},
    {"orientation.c", VO_PARAM_ORI_C, VO_Q_ANGLE, "rad"},
    {"stiffness.u", VO_PARAM_K_U, VO_Q_STIFFNESS, "N/m"},
    {"stiffness.v", VO_PARAM_K_V, VO_Q_STIFFNESS, "N/m"},
    {"stiffness.w", VO_PARAM_K_W, VO_Q_STIFFNESS, "N/m"},
    {"stiffness.scale", VO_PARAM_K_SCALE, VO_Q_NONE, ""},
};
#define N_PARAMS (sizeof params / sizeof params[0])

/* The value a param has in mount m as written (scale: 1). */
static double param_value(const vo_mount *m, vo_param p)
{
    switch (p) {
    case VO_PARAM_POS_X: case VO_PARAM_POS_Y: case VO_PARAM_POS_Z:
        return m->pos[p - VO_PARAM_POS_X];
    case VO_PARAM_ORI_A: case VO_PARAM_ORI_B: case VO_PARAM_ORI_C:
        return m->orient[p - VO_PARAM_ORI_A];
    case VO_PARAM_K_U: case VO_PARAM_K_V: case VO_PARAM_K_W:
        return m->k[p - VO_PARAM_K_U];
    default:
        return 1.0;
    }
}

static vibopt_status parse_param(vo_pctx *c, struct fy_node *item, vo_variable *v, size_t *pi)
{
    const char *s;
    size_t len;
    VO_TRY(vo_pstr(c, item, "param", VO_REQ, &s, &len, NULL));
    for (size_t i = 0; i < N_PARAMS; i++)
        if (strlen(params[i].name) == len && memcmp(params[i].name, s, len) == 0) {
            v->param = params[i].param;
            *pi = i;
            return VIBOPT_OK;
        }
    struct fy_node *k, *n = vo_pget(item, "param", &k);
    vo_ppush_key(c, "param", k);
    return vo_perr(c, n,
                   "expected position.x|y|z, orientation.a|b|c, stiffness.u|v|w or "
                   "stiffness.scale, got '%.*s'",
                   (int)(len > 40 ? 40 : len), s);
}

/* mounts: [a, b] or mount: a */
static vibopt_status parse_var_mounts(vo_pctx *c, struct fy_node *item, vo_variable *v)
{
    const vibopt_problem *p = c->p;
    struct fy_node *k1, *k2, *list = vo_pget(item, "mounts", &k1), *e;
    vo_pget(item, "mount", &k2);
    if (k1 && k2)
        return vo_perr(c, k2, "give either mounts: [..] or mount: NAME, not both");
    if (!k1 && !k2)
        return vo_perr(c, item, "missing required key 'mounts' (or 'mount')");
    size_t count = 1;
    vo_pmark m = {0, {0, 0}};
    if (k1) {
        m = vo_ppush_key(c, "mounts", k1);
        VO_TRY(vo_pseq_node(c, list, &count));
        if (!count)
            return vo_perr(c, list, "expected at least one mount name, got an empty list");
    }
    v->mounts = calloc(count, sizeof *v->mounts);
    v->signs = calloc(count, sizeof *v->signs);
    if (!v->mounts || !v->signs)
        return vo_pnomem(c);
    v->nmounts = count;
    if (k2)
        return vo_pref(c, item, "mount", "mount", p->mounts, p->nmounts, sizeof *p->mounts,
                       VO_REQ, &v->mounts[0], NULL);
    void *it = NULL;
    for (size_t i = 0; (e = fy_node_sequence_iterate(list, &it)) != NULL && i < count; i++) {
        vo_pmark mi = vo_ppush_index(c, i, e);
        const char *s;
        size_t len;
        char d[96];
        VO_TRY(vo_pscalar(c, e, "a mount name", &s, &len));
        v->mounts[i] = vo_pfind(p->mounts, p->nmounts, sizeof *p->mounts, s, len);
        if (v->mounts[i] == VO_NONE)
            return vo_perr(c, e, "unknown mount %s", vo_pdescribe(e, d, sizeof d));
        for (size_t j = 0; j < i; j++)
            if (v->mounts[j] == v->mounts[i])
                return vo_perr(c, e, "mount %s is listed twice", vo_pdescribe(e, d, sizeof d));
        vo_ppop(c, mi);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* A link's bushing sits where the link's ends are and turns with the rod (contract 10.5):
 * a variable may change its rates, not move or turn it (the link's body would not follow). */
static vibopt_status check_link_param(vo_pctx *c, struct fy_node *item, const vo_variable *v,
                                      size_t pi)
{
    if (v->param >= VO_PARAM_K_U)
        return VIBOPT_OK;
    for (size_t i = 0; i < v->nmounts; i++) {
        const vo_mount *m = &c->p->mounts[v->mounts[i]];
        if (!m->link_end)
            continue;
        struct fy_node *k, *n = vo_pget(item, "param", &k);
        vo_ppush_key(c, "param", k);
        return vo_perr(c, n, "mount '%s' is a link's bushing: the link's ends place and turn "
                             "it, so %s cannot move it (stiffness.u|v|w and stiffness.scale "
                             "can vary it)", m->name, params[pi].name);
    }
    return VIBOPT_OK;
}

static vibopt_status parse_signs(vo_pctx *c, struct fy_node *item, vo_variable *v)
{
    struct fy_node *k, *n = vo_pget(item, "signs", &k), *e;
    void *it = NULL;
    char d[96];
    for (size_t i = 0; i < v->nmounts; i++)
        v->signs[i] = 1.0;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "signs", k);
    size_t count;
    VO_TRY(vo_pseq_node(c, n, &count));
    if (count != v->nmounts)
        return vo_perr(c, n, "expected %zu signs (one per listed mount), got %s", v->nmounts,
                       vo_pdescribe(n, d, sizeof d));
    for (size_t i = 0; (e = fy_node_sequence_iterate(n, &it)) != NULL && i < count; i++) {
        vo_pmark mi = vo_ppush_index(c, i, e);
        VO_TRY(vo_pnum_node(c, e, VO_Q_NONE, 0, &v->signs[i]));
        if (v->signs[i] != 1.0 && v->signs[i] != -1.0)
            return vo_perr(c, e, "expected 1 or -1, got %s", vo_pdescribe(e, d, sizeof d));
        vo_ppop(c, mi);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static int close_enough(double a, double b)
{
    return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b)) + 1e-15;
}

/* The linked mounts must agree with the first one through their signs. */
static vibopt_status check_linked(vo_pctx *c, struct fy_node *item, vo_variable *v, size_t pi)
{
    const vo_mount *ms = c->p->mounts;
    if (v->param == VO_PARAM_K_SCALE) {
        v->initial = 1.0;
        return VIBOPT_OK;
    }
    v->initial = param_value(&ms[v->mounts[0]], v->param) / v->signs[0];
    for (size_t i = 1; i < v->nmounts; i++) {
        double have = param_value(&ms[v->mounts[i]], v->param);
        double want = v->signs[i] * v->initial;
        if (!close_enough(have, want)) {
            struct fy_node *k;
            vo_pget(item, "mounts", &k);
            if (k)
                vo_ppush_key(c, "mounts", k);
            return vo_perr(c, k ? k : item,
                           "linked mounts disagree: mount '%s' has %s = %g %s, but the variable "
                           "(%g %s from mount '%s') times its sign %+g gives %g %s",
                           ms[v->mounts[i]].name, params[pi].name, have, params[pi].unit,
                           v->initial, params[pi].unit, ms[v->mounts[0]].name, v->signs[i], want,
                           params[pi].unit);
        }
    }
    return VIBOPT_OK;
}

/* An SI value in the file's default unit of q (the units: block being read), for messages. */
static double in_file_units(const vo_pctx *c, vo_quantity q, double si)
{
    double sc = c->units.scale[q];
    return sc > 0 ? si / sc : si;
}

static const char *file_unit(const vo_pctx *c, vo_quantity q)
{
    return q == VO_Q_NONE || !c->units.name[q] ? "" : c->units.name[q];
}

static vibopt_status check_bounds(vo_pctx *c, struct fy_node *item, vo_variable *v, size_t pi)
{
    struct fy_node *k, *n;
    if (v->min > v->max) {
        n = vo_pget(item, "max", &k);
        vo_ppush_key(c, "max", k);
        return vo_perr(c, n, "must not be less than min, got min %g > max %g %s",
                       in_file_units(c, params[pi].q, v->min),
                       in_file_units(c, params[pi].q, v->max), file_unit(c, params[pi].q));
    }
    double tol = 1e-12 * (fabs(v->min) + fabs(v->max));
    if (v->initial < v->min - tol || v->initial > v->max + tol) {
        n = vo_pget(item, v->initial < v->min ? "min" : "max", &k);
        vo_ppush_key(c, v->initial < v->min ? "min" : "max", k);
        /* in the file's units, as written there (README, "Units") */
        vo_quantity q = params[pi].q;
        return vo_perr(c, n,
                       "the design as written (%g %s, from mount '%s') is outside [min, max] = "
                       "[%g, %g] %s",
                       in_file_units(c, q, v->initial), file_unit(c, q),
                       c->p->mounts[v->mounts[0]].name, in_file_units(c, q, v->min),
                       in_file_units(c, q, v->max), file_unit(c, q));
    }
    return VIBOPT_OK;
}

static int params_conflict(vo_param a, vo_param b)
{
    int ka = a >= VO_PARAM_K_U && a <= VO_PARAM_K_SCALE;
    int kb = b >= VO_PARAM_K_U && b <= VO_PARAM_K_SCALE;
    return a == b || (ka && kb && (a == VO_PARAM_K_SCALE || b == VO_PARAM_K_SCALE));
}

/* No mount parameter may be driven by two variables. */
static vibopt_status check_conflicts(vo_pctx *c, struct fy_node *item, size_t i)
{
    const vo_design *d = &c->p->design;
    const vo_variable *v = &d->vars[i];
    for (size_t j = 0; j < i; j++)
        for (size_t a = 0; a < v->nmounts; a++)
            for (size_t b = 0; b < d->vars[j].nmounts; b++)
                if (v->mounts[a] == d->vars[j].mounts[b] &&
                    params_conflict(v->param, d->vars[j].param))
                    return vo_perr(c, item,
                                   "mount '%s' is already driven by variable '%s' on a "
                                   "conflicting parameter",
                                   c->p->mounts[v->mounts[a]].name, d->vars[j].name);
    return VIBOPT_OK;
}

static vibopt_status parse_variable(vo_pctx *c, struct fy_node *item, size_t i)
{
    vo_variable *v = &c->p->design.vars[i];
    size_t pi = 0;
    v->loc = vo_pnode_loc(c, item);
    VO_TRY(vo_pcheck_keys(c, item, variable_keys));
    VO_TRY(vo_pname(c, item, "name", c->p->design.vars, i, sizeof *v, "variable"));
    VO_TRY(parse_param(c, item, v, &pi));
    VO_TRY(parse_var_mounts(c, item, v));
    VO_TRY(check_link_param(c, item, v, pi));
    VO_TRY(parse_signs(c, item, v));
    VO_TRY(vo_pnum(c, item, "min", params[pi].q, VO_REQ, &v->min, NULL));
    VO_TRY(vo_pnum(c, item, "max", params[pi].q, VO_REQ, &v->max, NULL));
    if (v->param == VO_PARAM_K_SCALE && !(v->min > 0)) {
        struct fy_node *k, *n = vo_pget(item, "min", &k);
        vo_ppush_key(c, "min", k);
        return vo_perr(c, n, "a stiffness scale must be positive, got %g", v->min);
    }
    VO_TRY(check_linked(c, item, v, pi));
    VO_TRY(check_bounds(c, item, v, pi));
    return check_conflicts(c, item, i);
}

/* ---- objective and constraints ------------------------------------------------------------ */

/* DOF names: x y z rx ry rz of the first body, or BODY.x etc. */
static vibopt_status parse_dof(vo_pctx *c, struct fy_node *n, size_t *dof)
{
    const vibopt_problem *p = c->p;
    const char *s, *dot;
    size_t len, b = 0;
    char d[96];
    VO_TRY(vo_pscalar(c, n, "a DOF name", &s, &len));
    dot = NULL;
    for (size_t i = len; i-- > 0;)
        if (s[i] == '.') {
            dot = s + i;
            break;
        }
    const char *dn = dot ? dot + 1 : s;
    size_t dl = len - (size_t)(dn - s);
    if (dot && (b = vo_pfind(p->bodies, p->nbodies, sizeof *p->bodies, s,
                             (size_t)(dot - s))) == VO_NONE)
        return vo_perr(c, n, "unknown body in DOF %s", vo_pdescribe(n, d, sizeof d));
    for (size_t k = 0; k < 6; k++)
        if (strlen(vo_dof_names[k]) == dl && memcmp(vo_dof_names[k], dn, dl) == 0) {
            *dof = 6 * b + k;
            return VIBOPT_OK;
        }
    return vo_perr(c, n, "expected a DOF x, y, z, rx, ry, rz or BODY.x ..., got %s",
                   vo_pdescribe(n, d, sizeof d));
}

static vibopt_status parse_dofs(vo_pctx *c, struct fy_node *map, size_t **dofs, size_t *ndofs)
{
    struct fy_node *k, *n = vo_pget(map, "dofs", &k), *e;
    void *it = NULL;
    size_t count;
    char d[96];
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "dofs", k);
    VO_TRY(vo_pseq_node(c, n, &count));
    if (!count)
        return vo_perr(c, n, "expected at least one DOF, got an empty list");
    *dofs = calloc(count, sizeof **dofs);
    if (!*dofs)
        return vo_pnomem(c);
    *ndofs = count;
    for (size_t i = 0; (e = fy_node_sequence_iterate(n, &it)) != NULL && i < count; i++) {
        vo_pmark mi = vo_ppush_index(c, i, e);
        VO_TRY(parse_dof(c, e, &(*dofs)[i]));
        for (size_t j = 0; j < i; j++)
            if ((*dofs)[j] == (*dofs)[i])
                return vo_perr(c, e, "DOF %s is listed twice", vo_pdescribe(e, d, sizeof d));
        vo_ppop(c, mi);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* load: NAME, default the first load with gravity: true */
static vibopt_status parse_load_ref(vo_pctx *c, struct fy_node *map, size_t *load)
{
    const vibopt_problem *p = c->p;
    int has;
    VO_TRY(vo_pref(c, map, "load", "load", p->loads, p->nloads, sizeof *p->loads, 0, load, &has));
    for (size_t i = 0; !has && i < p->nloads; i++)
        if (p->loads[i].gravity) {
            *load = i;
            return VIBOPT_OK;
        }
    if (!has)
        return vo_perr(c, map, "missing required key 'load' (no load has gravity: true)");
    return VIBOPT_OK;
}

static vibopt_status need_some(vo_pctx *c, struct fy_node *n, size_t count, const char *what)
{
    if (count == 0)
        return vo_perr(c, n, "needs at least one entry in %s:", what);
    return VIBOPT_OK;
}

/* 1 when harmonic h applies a force (an unbalance, or a force besides any moment). */
static int harmonic_has_force(const vo_harmonic *h)
{
    return h->kind == VO_HARM_UNBALANCE || h->force[0] != 0 || h->force[1] != 0 ||
           h->force[2] != 0;
}

/* transmissibility: {harmonic: NAME}: a force ratio, so the harmonic (or, without a name,
 * at least one) must apply a force; a pure moment is the isolation term's case. */
static vibopt_status parse_transmissibility(vo_pctx *c, struct fy_node *n, vo_term *t)
{
    const vibopt_problem *p = c->p;
    int has = 0;
    VO_TRY(need_some(c, n, p->nharmonics, "harmonics"));
    VO_TRY(vo_pref(c, n, "harmonic", "harmonic", p->harmonics, p->nharmonics,
                   sizeof *p->harmonics, 0, &t->harmonic, &has));
    if (has) {
        if (harmonic_has_force(&p->harmonics[t->harmonic]))
            return VIBOPT_OK;
        struct fy_node *k, *v = vo_pget(n, "harmonic", &k);
        vo_ppush_key(c, "harmonic", k);
        return vo_perr(c, v, "harmonic %s applies no force (a pure moment), so it has no "
                             "transmissibility: use the isolation term "
                             "(isolation: {harmonic: %s})",
                       p->harmonics[t->harmonic].name, p->harmonics[t->harmonic].name);
    }
    for (size_t i = 0; i < p->nharmonics; i++)
        if (harmonic_has_force(&p->harmonics[i]))
            return VIBOPT_OK;
    return vo_perr(c, n, "no harmonic applies a force (all are pure moments), so there is no "
                         "transmissibility: use the isolation term (isolation: {harmonic: %s})",
                   p->harmonics[0].name);
}

/* harmonic: NAME of the isolation term and the transmitted_force constraint: required when
 * the file has several harmonics, default the only one. */
static vibopt_status parse_one_harmonic(vo_pctx *c, struct fy_node *n, size_t *harmonic)
{
    const vibopt_problem *p = c->p;
    struct fy_node *k;
    VO_TRY(need_some(c, n, p->nharmonics, "harmonics"));
    vo_pget(n, "harmonic", &k);
    if (p->nharmonics > 1 && !k)
        return vo_perr(c, n, "missing required key 'harmonic' (the file has %zu harmonics)",
                       p->nharmonics);
    *harmonic = 0;
    return vo_pref(c, n, "harmonic", "harmonic", p->harmonics, p->nharmonics,
                   sizeof *p->harmonics, 0, harmonic, NULL);
}

static vibopt_status term_options(vo_pctx *c, struct fy_node *n, vibopt_term id, vo_term *t)
{
    vibopt_problem *p = c->p;
    switch (id) {
    case VIBOPT_TERM_DECOUPLING:
        return parse_dofs(c, n, &t->dofs, &t->ndofs);
    case VIBOPT_TERM_TILT:
        return parse_load_ref(c, n, &t->load);
    case VIBOPT_TERM_SHOCK_DEFLECTION:
        VO_TRY(need_some(c, n, p->nshocks, "shocks"));
        return vo_pref(c, n, "shock", "shock", p->shocks, p->nshocks, sizeof *p->shocks, 0,
                       &t->shock, NULL);
    case VIBOPT_TERM_TRANSMISSIBILITY:
        return parse_transmissibility(c, n, t);
    case VIBOPT_TERM_ISOLATION:
        return parse_one_harmonic(c, n, &t->harmonic);
    case VIBOPT_TERM_FREQUENCY_PLACEMENT: {
        struct fy_node *k, *v = vo_pget(n, "avoid", &k);
        if (k) {
            vo_pmark m = vo_ppush_key(c, "avoid", k);
            VO_TRY(vo_pbands(c, v, &p->engine.avoid, &p->engine.navoid));
            vo_ppop(c, m);
        }
        const vo_engine *e = &p->engine;
        if (!e->navoid && !(e->present && (e->has_idle || e->has_cruise)))
            return vo_perr(c, n, "no forbidden bands: give engine idle/cruise speeds or avoid: "
                                 "[[a, b], ...]");
        return VIBOPT_OK;
    }
    case VIBOPT_TERM_CENTER_OF_STIFFNESS:
    case VIBOPT_TERM_TRA_ALIGNMENT:
        return VIBOPT_OK;
    case VIBOPT_NTERMS:   /* not a term */
        break;
    }
    return VIBOPT_OK;
}

static vibopt_status parse_term(vo_pctx *c, struct fy_node *key, struct fy_node *n,
                                vibopt_term id)
{
    vo_term *t = &c->p->design.terms[id];
    t->enabled = 1;
    t->loc = vo_pnode_loc(c, key);
    if (vo_pis_null(n)) /* "decoupling:" alone: the defaults */
        return term_options(c, NULL, id, t);
    if (n && fy_node_is_scalar(n)) /* "decoupling: 0.5": the weight */
        VO_TRY(vo_pnum_node(c, n, VO_Q_NONE, VO_NONNEG, &t->weight));
    else {
        const char *keys[3] = {"weight", vo_term_option((int)id), NULL};   /* the term's row */
        VO_TRY(vo_pcheck_keys(c, n, keys));
        VO_TRY(vo_pnum(c, n, "weight", VO_Q_NONE, VO_NONNEG, &t->weight, NULL));
    }
    return term_options(c, fy_node_is_mapping(n) ? n : NULL, id, t);
}

static vibopt_status parse_objective(vo_pctx *c, struct fy_node *design)
{
    struct fy_node *k, *n = vo_pget(design, "objective", &k);
    struct fy_node_pair *pr;
    void *it = NULL;
    const char *names[VIBOPT_NTERMS + 1];
    if (!k)
        return VIBOPT_OK;
    for (int i = 0; i < VIBOPT_NTERMS; i++)
        names[i] = vibopt_term_name(i);
    names[VIBOPT_NTERMS] = NULL;
    vo_pmark m = vo_ppush_key(c, "objective", k);
    VO_TRY(vo_pcheck_keys(c, n, names));
    while ((pr = fy_node_mapping_iterate(n, &it)) != NULL) {
        size_t len;
        const char *s = fy_node_get_scalar(fy_node_pair_key(pr), &len);
        for (int id = 0; id < VIBOPT_NTERMS; id++)
            if (strlen(vibopt_term_name(id)) == len && memcmp(vibopt_term_name(id), s, len) == 0) {
                vo_pmark mt = vo_ppush_key(c, vibopt_term_name(id), fy_node_pair_key(pr));
                VO_TRY(parse_term(c, fy_node_pair_key(pr),
                                  vo_pderef(fy_node_pair_value(pr)), (vibopt_term)id));
                vo_ppop(c, mt);
            }
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static const char *const cons_keys[VIBOPT_NCONS][5] = {
    [VIBOPT_CONS_FREQUENCY] = {"min", "max", NULL},
    [VIBOPT_CONS_DECOUPLING] = {"min", "dofs", NULL},
    [VIBOPT_CONS_STATIC_DEFLECTION] = {"load", "max", NULL},
    [VIBOPT_CONS_TILT] = {"load", "max", NULL},
    [VIBOPT_CONS_SHOCK_DEFLECTION] = {"shock", "max", NULL},
    [VIBOPT_CONS_TRAVEL] = {"loads", "shocks", "events", "max", NULL},
    [VIBOPT_CONS_BANDS] = {NULL},
    [VIBOPT_CONS_TRANSMITTED_FORCE] = {"harmonic", "events", "max", NULL},
    [VIBOPT_CONS_ISOLATION_DB] = {"harmonic", "min", NULL},
};

static vibopt_status parse_cons_frequency(vo_pctx *c, struct fy_node *n, vo_constraint *k)
{
    VO_TRY(vo_pnum(c, n, "min", VO_Q_FREQUENCY, VO_NONNEG, &k->min, &k->has_min));
    VO_TRY(vo_pnum(c, n, "max", VO_Q_FREQUENCY, VO_POS, &k->max, &k->has_max));
    if (!k->has_min && !k->has_max)
        return vo_perr(c, n, "expected min and/or max, got neither");
    if (k->has_min && k->has_max && !(k->min < k->max)) {
        struct fy_node *kk, *v = vo_pget(n, "max", &kk);
        vo_ppush_key(c, "max", kk);
        return vo_perr(c, v, "must be greater than min, got min %g >= max %g Hz", k->min, k->max);
    }
    return VIBOPT_OK;
}

/* A list of names of arr's elements (loads, shocks) at map[key] into a new index array. */
static vibopt_status parse_ref_list(vo_pctx *c, struct fy_node *map, const char *key,
                                    const char *what, const void *arr, size_t n, size_t stride,
                                    size_t **out, size_t *nout)
{
    struct fy_node *k, *list = vo_pderef(vo_pget(map, key, &k)), *item;
    size_t count = 0;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, key, k);
    VO_TRY(vo_pseq_node(c, list, &count));
    if (!(*out = calloc(count ? count : 1, sizeof **out)))
        return vo_pnomem(c);
    void *it = NULL;
    for (size_t i = 0; (item = fy_node_sequence_iterate(list, &it)) != NULL; i++) {
        vo_pmark mi = vo_ppush_index(c, i, item);
        size_t len;
        const char *s = fy_node_is_scalar(vo_pderef(item)) ? fy_node_get_scalar(vo_pderef(item), &len)
                                                           : NULL;
        size_t idx = s ? vo_pfind(arr, n, stride, s, len) : VO_NONE;
        if (idx == VO_NONE)
            return vo_perr(c, item, "expected the name of a %s of the file", what);
        (*out)[(*nout)++] = idx;
        vo_ppop(c, mi);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

static vibopt_status parse_cons_travel(vo_pctx *c, struct fy_node *n, vo_constraint *k)
{
    const vibopt_problem *p = c->p;
    VO_TRY(parse_ref_list(c, n, "loads", "load case", p->loads, p->nloads, sizeof *p->loads,
                          &k->loads, &k->nloads));
    VO_TRY(parse_ref_list(c, n, "shocks", "shock", p->shocks, p->nshocks, sizeof *p->shocks,
                          &k->shocks, &k->nshocks));
    VO_TRY(parse_ref_list(c, n, "events", "drive event", p->events, p->nevents,
                          sizeof *p->events, &k->events, &k->nevents));
    if (!k->nloads && !k->nshocks && !k->nevents)
        return vo_perr(c, n, "expected loads: [...] and/or shocks: [...] (or events: [...]) to check");
    int any = 0;
    for (size_t m = 0; m < p->nmounts; m++)
        any |= p->mounts[m].has_travel;
    if (!any)
        return vo_perr(c, n, "no mount has travel: give travel: on the mounts to limit");
    return vo_pnum(c, n, "max", VO_Q_PERCENT, VO_POS, &k->max, &k->has_max);
}

static vibopt_status parse_cons_options(vo_pctx *c, struct fy_node *n, vo_constraint *k)
{
    vibopt_problem *p = c->p;
    switch (k->kind) {
    case VIBOPT_CONS_FREQUENCY:
        return parse_cons_frequency(c, n, k);
    case VIBOPT_CONS_DECOUPLING:
        VO_TRY(vo_pnum(c, n, "min", VO_Q_PERCENT, VO_REQ | VO_POS, &k->min, &k->has_min));
        if (k->min > 1) {
            struct fy_node *kk, *v = vo_pget(n, "min", &kk);
            vo_ppush_key(c, "min", kk);
            return vo_perr(c, v, "must be at most 100%% (a bare number is a fraction), got %g",
                           k->min);
        }
        return parse_dofs(c, n, &k->dofs, &k->ndofs);
    case VIBOPT_CONS_STATIC_DEFLECTION:
        VO_TRY(parse_load_ref(c, n, &k->load));
        return vo_pnum(c, n, "max", VO_Q_LENGTH, VO_REQ | VO_POS, &k->max, &k->has_max);
    case VIBOPT_CONS_TILT:
        VO_TRY(parse_load_ref(c, n, &k->load));
        return vo_pnum(c, n, "max", VO_Q_ANGLE, VO_REQ | VO_POS, &k->max, &k->has_max);
    case VIBOPT_CONS_SHOCK_DEFLECTION:
        VO_TRY(need_some(c, n, p->nshocks, "shocks"));
        VO_TRY(vo_pref(c, n, "shock", "shock", p->shocks, p->nshocks, sizeof *p->shocks, 0,
                       &k->shock, NULL));
        return vo_pnum(c, n, "max", VO_Q_PERCENT, VO_REQ | VO_POS, &k->max, &k->has_max);
    case VIBOPT_CONS_TRAVEL:
        k->max = 1; /* 100 % of the travel unless max says otherwise */
        return parse_cons_travel(c, n, k);
    case VIBOPT_CONS_BANDS: {
        const vo_engine *e = &p->engine;
        if (!e->navoid && !(e->present && (e->has_idle || e->has_cruise)))
            return vo_perr(c, n, "no forbidden bands: give engine idle/cruise speeds or "
                                 "frequency_placement's avoid: [[a, b], ...]");
        k->has_max = 1; /* the depth into a band, Hz, at most 0 */
        return VIBOPT_OK;
    }
    case VIBOPT_CONS_TRANSMITTED_FORCE:
        /* over a harmonic's grid and/or the drive events listed (contract 11.2) */
        VO_TRY(parse_ref_list(c, n, "events", "drive event", p->events, p->nevents,
                              sizeof *p->events, &k->events, &k->nevents));
        k->harmonic = VO_NONE;
        if (!k->nevents || vo_pget(n, "harmonic", NULL))
            VO_TRY(parse_one_harmonic(c, n, &k->harmonic));
        return vo_pnum(c, n, "max", VO_Q_FORCE, VO_REQ | VO_POS, &k->max, &k->has_max);
    case VIBOPT_CONS_ISOLATION_DB:   /* contract 10.6 (model/parse_attach.c) */
        VO_TRY(parse_one_harmonic(c, n, &k->harmonic));
        return vo_parse_cons_isolation(c, n, k);
    default:
        return VIBOPT_OK;
    }
}

/* One constraint of kind id from mapping n (bands: also an empty value). */
static vibopt_status parse_constraint(vo_pctx *c, struct fy_node *n, vibopt_cons id)
{
    vo_constraint *k = vo_design_add_constraint(&c->p->design, id);
    if (!k)
        return vo_pnomem(c);
    k->loc = vo_pnode_loc(c, n);
    if (id == VIBOPT_CONS_BANDS && vo_pis_null(n))
        return parse_cons_options(c, NULL, k);
    VO_TRY(vo_pcheck_keys(c, n, cons_keys[id]));
    return parse_cons_options(c, n, k);
}

/* A constraint kind's value: one constraint, or a list of them (README, "Constraints"). */
static vibopt_status parse_constraint_kind(vo_pctx *c, struct fy_node *v, vibopt_cons id)
{
    if (!v || !fy_node_is_sequence(v))
        return parse_constraint(c, v, id);
    void *it = NULL;
    struct fy_node *item;
    size_t count;
    VO_TRY(vo_pseq_node(c, v, &count));
    if (count == 0)
        return vo_perr(c, v, "an empty list: give at least one %s constraint",
                       vibopt_constraint_name((int)id));
    for (size_t i = 0; (item = fy_node_sequence_iterate(v, &it)) != NULL; i++) {
        vo_pmark mi = vo_ppush_index(c, i, item);
        VO_TRY(parse_constraint(c, vo_pderef(item), id));
        vo_ppop(c, mi);
    }
    return VIBOPT_OK;
}

static vibopt_status parse_constraints(vo_pctx *c, struct fy_node *design)
{
    struct fy_node *k, *n = vo_pget(design, "constraints", &k);
    const char *names[VIBOPT_NCONS + 1];
    if (!k)
        return VIBOPT_OK;
    for (int i = 0; i < VIBOPT_NCONS; i++)
        names[i] = vibopt_constraint_name(i);
    names[VIBOPT_NCONS] = NULL;
    vo_pmark m = vo_ppush_key(c, "constraints", k);
    VO_TRY(vo_pcheck_keys(c, n, names));
    for (int id = 0; id < VIBOPT_NCONS; id++) {
        struct fy_node *kk, *v = vo_pget(n, vibopt_constraint_name(id), &kk);
        if (!kk)
            continue;
        vo_pmark mk = vo_ppush_key(c, vibopt_constraint_name(id), kk);
        VO_TRY(parse_constraint_kind(c, vo_pderef(v), (vibopt_cons)id));
        vo_ppop(c, mk);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* ---- optimizer --------------------------------------------------------------------------- */

static const char *const optimizer_keys[] = {"algorithm", "max_evaluations", "starts",
                                             "seed",      "xtol_rel",        "ftol_rel",
                                             "max_time",  NULL};

static vibopt_status parse_optimizer(vo_pctx *c, struct fy_node *design)
{
    vo_optimizer *o = &c->p->design.opt;
    struct fy_node *k, *n = vo_pget(design, "optimizer", &k);
    const char *s;
    size_t len;
    int has;
    long maxev = 20000, starts = 0, seed = 1;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "optimizer", k);
    o->loc = vo_pnode_loc(c, n);
    VO_TRY(vo_pcheck_keys(c, n, optimizer_keys));
    VO_TRY(vo_pstr(c, n, "algorithm", 0, &s, &len, &has));
    if (has && (len == 0 || len >= sizeof o->algorithm || memchr(s, '\0', len))) {
        struct fy_node *ka, *va = vo_pget(n, "algorithm", &ka);
        vo_ppush_key(c, "algorithm", ka);
        return vo_perr(c, va,
                       "expected auto or an NLopt algorithm name (at most %zu characters), got "
                       "%zu characters",
                       sizeof o->algorithm - 1, len);
    }
    if (has)
        snprintf(o->algorithm, sizeof o->algorithm, "%.*s", (int)len, s);
    VO_TRY(vo_pint(c, n, "max_evaluations", 1, LONG_MAX, 0, &maxev, NULL));
    VO_TRY(vo_pint(c, n, "starts", 0, 1000000, 0, &starts, NULL));
    VO_TRY(vo_pint(c, n, "seed", 0, LONG_MAX, 0, &seed, NULL));
    o->max_evaluations = (size_t)maxev;
    o->starts = (size_t)starts;
    o->seed = (unsigned long)seed;
    VO_TRY(vo_pnum(c, n, "xtol_rel", VO_Q_NONE, VO_NONNEG, &o->xtol_rel, NULL));
    VO_TRY(vo_pnum(c, n, "ftol_rel", VO_Q_NONE, VO_NONNEG, &o->ftol_rel, NULL));
    VO_TRY(vo_pnum(c, n, "max_time", VO_Q_TIME, VO_NONNEG, &o->max_time, NULL));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_parse_design(vo_pctx *c, struct fy_node *n)
{
    vo_design *d = &c->p->design;
    d->present = 1;
    VO_TRY(vo_plist(c, n, "variables", VO_REQ, "variable", sizeof *d->vars, (void **)&d->vars,
                    &d->nvars, parse_variable));
    VO_TRY(parse_objective(c, n));
    VO_TRY(parse_constraints(c, n));
    VO_TRY(parse_optimizer(c, n));
    int any = 0;
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        any |= d->terms[t].enabled;
    any |= d->ncons > 0;
    if (!any)
        return vo_perr(c, n, "nothing to optimise: give an objective and/or constraints");
    return VIBOPT_OK;
}
