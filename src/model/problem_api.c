/* model/problem_api.c: what a program asks of a loaded problem: counts, names, labels, mount
 * parameters (get and checked set) and deep copies. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"
#include "model/event.h"

/* --- counts and names -------------------------------------------------------------------- */

/* Where the list of each kind lives: its count, its array and the element size, with the
 * name as the element's first member (every vo_ list struct starts with `char *name`). */
typedef struct item_list {
    size_t n;
    const void *base;
    size_t size;
} item_list;

static item_list list_of(const vibopt_problem *p, vibopt_item what)
{
    item_list l = {0, NULL, 0};
    switch (what) {
    case VIBOPT_BODIES: l = (item_list){p->nbodies, p->bodies, sizeof *p->bodies}; break;
    case VIBOPT_MOUNTS: l = (item_list){p->nmounts, p->mounts, sizeof *p->mounts}; break;
    case VIBOPT_LOADS: l = (item_list){p->nloads, p->loads, sizeof *p->loads}; break;
    case VIBOPT_SHOCKS: l = (item_list){p->nshocks, p->shocks, sizeof *p->shocks}; break;
    case VIBOPT_HARMONICS:
        l = (item_list){p->nharmonics, p->harmonics, sizeof *p->harmonics};
        break;
    case VIBOPT_VARIABLES:
        l = (item_list){p->design.nvars, p->design.vars, sizeof *p->design.vars};
        break;
    default: break;
    }
    return l;
}

size_t vibopt_problem_count(const vibopt_problem *p, vibopt_item what)
{
    return p ? list_of(p, what).n : 0;
}

const char *vibopt_problem_item_name(const vibopt_problem *p, vibopt_item what, size_t i)
{
    if (!p)
        return NULL;
    item_list l = list_of(p, what);
    if (i >= l.n)
        return NULL;
    const char *const *name = (const char *const *)(const void *)((const char *)l.base + i * l.size);
    return *name;
}

size_t vibopt_problem_find(const vibopt_problem *p, vibopt_item what, const char *name)
{
    size_t n = vibopt_problem_count(p, what);
    for (size_t i = 0; name && i < n; i++) {
        const char *s = vibopt_problem_item_name(p, what, i);
        if (s && strcmp(s, name) == 0)
            return i;
    }
    return VIBOPT_NOT_FOUND;
}

size_t vibopt_problem_dof_label(const vibopt_problem *p, size_t k, char *buf, size_t len)
{
    if (!p || k >= 6 * p->nbodies) {
        if (buf && len)
            buf[0] = '\0';
        return 0;
    }
    int n = snprintf(buf, len, "%s.%s", p->bodies[k / 6].name, vo_dof_names[k % 6]);
    return n > 0 ? (size_t)n : 0;
}

/* --- mount parameters -------------------------------------------------------------------- */

static const char *const param_names[VIBOPT_MOUNT_NPARAMS] = {
    "position.x",  "position.y",  "position.z",  "orientation.a", "orientation.b",
    "orientation.c", "stiffness.u", "stiffness.v", "stiffness.w", "damping.u",
    "damping.v",   "damping.w",   "loss_factor", "travel.u",    "travel.v",
    "travel.w"};

/* The quantity of each parameter, for the reader's plausibility limits (model/units.c). */
static const vo_quantity param_quantity[VIBOPT_MOUNT_NPARAMS] = {
    VO_Q_LENGTH,    VO_Q_LENGTH,    VO_Q_LENGTH,    VO_Q_ANGLE,   VO_Q_ANGLE,  VO_Q_ANGLE,
    VO_Q_STIFFNESS, VO_Q_STIFFNESS, VO_Q_STIFFNESS, VO_Q_DAMPING, VO_Q_DAMPING, VO_Q_DAMPING,
    VO_Q_NONE,      VO_Q_LENGTH,    VO_Q_LENGTH,    VO_Q_LENGTH};

const char *vibopt_mount_param_name(vibopt_mount_param what)
{
    return (unsigned)what < VIBOPT_MOUNT_NPARAMS ? param_names[what] : NULL;
}

static double *param_slot(vo_mount *m, vibopt_mount_param what)
{
    if (what <= VIBOPT_MOUNT_Z)
        return &m->pos[what - VIBOPT_MOUNT_X];
    if (what <= VIBOPT_MOUNT_C)
        return &m->orient[what - VIBOPT_MOUNT_A];
    if (what <= VIBOPT_MOUNT_KW)
        return &m->k[what - VIBOPT_MOUNT_KU];
    if (what <= VIBOPT_MOUNT_CW)
        return &m->c[what - VIBOPT_MOUNT_CU];
    if (what == VIBOPT_MOUNT_LOSS_FACTOR)
        return &m->eta;
    return &m->travel[what - VIBOPT_MOUNT_TRAVEL_U];
}

double vibopt_problem_mount_get(const vibopt_problem *p, size_t m, vibopt_mount_param what)
{
    if (!p || m >= p->nmounts || (unsigned)what >= VIBOPT_MOUNT_NPARAMS)
        return NAN;
    double v = *param_slot(&p->mounts[m], what);
    return what >= VIBOPT_MOUNT_TRAVEL_U && v == 0 ? NAN : v; /* no travel: not available */
}

vibopt_status vibopt_problem_mount_bodies(const vibopt_problem *p, size_t m, size_t *body,
                                          size_t *to)
{
    VO_ARG(p, VIBOPT_EARG);
    vibopt_problem *q = (vibopt_problem *)(uintptr_t)p; /* the message buffer only */
    VO_ARG_MSG(q, body && to, "vibopt_problem_mount_bodies: NULL argument");
    VO_ARG_MSG(q, m < p->nmounts, "vibopt_problem_mount_bodies: mount %zu of %zu", m,
               p->nmounts);
    *body = p->mounts[m].body;
    *to = p->mounts[m].to == VO_GROUND ? VIBOPT_NOT_FOUND : p->mounts[m].to;
    return VIBOPT_OK;
}

/* What the file accepts for the value (see model/parse.c's parse_mount_props). */
static vibopt_status check_value(vibopt_problem *p, size_t m, vibopt_mount_param what,
                                 double value)
{
    const char *mn = p->mounts[m].name, *pn = param_names[what];
    if (!isfinite(value))
        return VO_ERR(p, VIBOPT_EARG, "mount '%s': %s: expected a finite number, got %g", mn,
                      pn, value);
    char why[VO_UNITS_ERR_MAX];
    if (!vo_units_plausible(param_quantity[what], what == VIBOPT_MOUNT_LOSS_FACTOR ?
                            "loss_factor" : NULL, value, why, sizeof why))
        return VO_ERR(p, VIBOPT_EARG, "mount '%s': %s: %s", mn, pn, why);
    if (what >= VIBOPT_MOUNT_KU && what <= VIBOPT_MOUNT_LOSS_FACTOR && value < 0)
        return VO_ERR(p, VIBOPT_EARG, "mount '%s': %s: expected a value >= 0, got %g", mn, pn,
                      value);
    if (what >= VIBOPT_MOUNT_TRAVEL_U && value <= 0)
        return VO_ERR(p, VIBOPT_EARG, "mount '%s': %s: expected a travel > 0 m, got %g", mn, pn,
                      value);
    if (what == VIBOPT_MOUNT_LOSS_FACTOR && value != 0 && p->mounts[m].dynamic)
        return VO_ERR(p, VIBOPT_EARG, "mount '%s': %s: the mount has dynamic rates, whose loss "
                                      "factors are its loss", mn, pn);
    if (p->mounts[m].att.present) {   /* the reader's rules of an attachment (10.6) */
        if (what >= VIBOPT_MOUNT_KU && what <= VIBOPT_MOUNT_KW && value == 0)
            return VO_ERR(p, VIBOPT_EARG, "mount '%s': %s: the mount has an attachment, its "
                                          "rates must stay above 0", mn, pn);
    }
    if (what >= VIBOPT_MOUNT_KU && what <= VIBOPT_MOUNT_KW && value == 0) {
        const double *k = p->mounts[m].k;
        size_t i = (size_t)(what - VIBOPT_MOUNT_KU);
        /* a curve is scaled by new rate / rate as written: 0 would erase it */
        if (p->mounts[m].law[i].kind != VO_LAW_LINEAR)
            return VO_ERR(p, VIBOPT_EARG,
                          "mount '%s': %s: the axis has a force-deflection curve, its rate "
                          "must stay above 0", mn, pn);
        if (k[(i + 1) % 3] == 0 && k[(i + 2) % 3] == 0)
            return VO_ERR(p, VIBOPT_EARG,
                          "mount '%s': %s: the three stiffnesses must not all be zero", mn, pn);
    }
    return VIBOPT_OK;
}

/* The design variable that drives parameter `what` of mount m (VO_NONE if none), and the
 * mount's position in its list. Only position, orientation and single stiffness variables
 * drive one parameter; stiffness.scale multiplies whatever the mount holds. */
static size_t driving_variable(const vibopt_problem *p, size_t m, vibopt_mount_param what,
                               size_t *slot)
{
    if (what > VIBOPT_MOUNT_KW)
        return VO_NONE;
    for (size_t i = 0; i < p->design.nvars; i++) {
        const vo_variable *v = &p->design.vars[i];
        if ((int)v->param != (int)what) /* vo_param lists the same nine first, same order */
            continue;
        for (size_t j = 0; j < v->nmounts; j++)
            if (v->mounts[j] == m) {
                *slot = j;
                return i;
            }
    }
    return VO_NONE;
}

/* Only mount m changes (a mirror partner stays where it is: vibopt_problem_variable_set is
 * the named link). A variable that drives the parameter takes the new value as its starting
 * point when every mount it links still agrees with it (always so for a single mount). */
static void follow_variable(vibopt_problem *p, size_t vi, vibopt_mount_param what)
{
    vo_variable *v = &p->design.vars[vi];
    double x = *param_slot(&p->mounts[v->mounts[0]], what) / v->signs[0];
    if (!(x >= v->min && x <= v->max))
        return;
    for (size_t j = 1; j < v->nmounts; j++)
        if (*param_slot(&p->mounts[v->mounts[j]], what) != v->signs[j] * x)
            return;
    v->initial = x;
}

vibopt_status vibopt_problem_mount_set(vibopt_problem *p, size_t m, vibopt_mount_param what,
                                       double value)
{
    if (!p)
        return VIBOPT_EARG;
    if (p->is_view)
        return VO_ERR(p, VIBOPT_EARG, "an optimiser's design is read-only; copy it first "
                      "(vibopt_problem_copy)");
    if (m >= p->nmounts)
        return VO_ERR(p, VIBOPT_EARG, "mount index %zu out of range (the problem has %zu)", m,
                      p->nmounts);
    if ((unsigned)what >= VIBOPT_MOUNT_NPARAMS)
        return VO_ERR(p, VIBOPT_EARG, "unknown mount parameter %d", (int)what);
    vibopt_status st = check_value(p, m, what, value);
    if (st != VIBOPT_OK)
        return st;
    size_t slot = 0, vi = driving_variable(p, m, what, &slot);
    *param_slot(&p->mounts[m], what) = value;
    if (vi != VO_NONE)
        follow_variable(p, vi, what);
    if (what >= VIBOPT_MOUNT_KU && what <= VIBOPT_MOUNT_CW)
        p->mounts[m].part = NULL;
    if (what >= VIBOPT_MOUNT_TRAVEL_U) {
        /* a travel set from code is symmetric: rebound and jounce limits of that size */
        vo_mount *mt = &p->mounts[m];
        int a = (int)(what - VIBOPT_MOUNT_TRAVEL_U);
        mt->limits.lo[a] = -value;
        mt->limits.hi[a] = value;
        mt->has_travel = 1;
    }
    p->errmsg[0] = '\0';
    return VIBOPT_OK;
}

/* --- deep copy ----------------------------------------------------------------------------- */

/* A copy of bytes bytes of src (NULL for NULL; a 1-byte block for 0 bytes, so that NULL
 * means failure); clears *ok when out of memory. */
static void *dup_mem(const void *src, size_t bytes, int *ok)
{
    if (!src)
        return NULL;
    void *d = malloc(bytes ? bytes : 1);
    if (!d) {
        *ok = 0;
        return NULL;
    }
    if (bytes)
        memcpy(d, src, bytes);
    return d;
}

static char *dup_str(const char *s, int *ok)
{
    return s ? dup_mem(s, strlen(s) + 1, ok) : NULL;
}

/* After the shallow struct copy the copy's pointers are still the original's: the helpers
 * below replace every one by a copy (NULL when out of memory), so that on failure
 * vibopt_problem_free releases exactly what the copy owns. */
static int copy_lists(vibopt_problem *c, const vibopt_problem *p)
{
    int ok = 1;
    c->bodies = dup_mem(p->bodies, p->nbodies * sizeof *c->bodies, &ok);
    c->mounts = dup_mem(p->mounts, p->nmounts * sizeof *c->mounts, &ok);
    c->loads = dup_mem(p->loads, p->nloads * sizeof *c->loads, &ok);
    c->shocks = dup_mem(p->shocks, p->nshocks * sizeof *c->shocks, &ok);
    c->harmonics = dup_mem(p->harmonics, p->nharmonics * sizeof *c->harmonics, &ok);
    if (!ok) {
        /* the arrays that were copied hold the original's names: forget those lists */
        free(c->bodies), free(c->mounts), free(c->loads), free(c->shocks), free(c->harmonics);
        c->bodies = NULL, c->mounts = NULL, c->loads = NULL, c->shocks = NULL;
        c->harmonics = NULL;
        c->nbodies = c->nmounts = c->nloads = c->nshocks = c->nharmonics = 0;
        return 0;
    }
    for (size_t i = 0; i < c->nbodies; i++)
        c->bodies[i].name = dup_str(p->bodies[i].name, &ok);
    for (size_t i = 0; i < c->nmounts; i++) {
        c->mounts[i].name = dup_str(p->mounts[i].name, &ok);
        for (int a = 0; a < 3; a++) {
            vo_law *L = &c->mounts[i].law[a];
            const vo_law *o = &p->mounts[i].law[a];
            L->d = dup_mem(o->d, o->npts * sizeof(double), &ok);
            L->f = dup_mem(o->f, o->npts * sizeof(double), &ok);
            if (!vo_dyn_copy(&c->mounts[i].dyn[a], &p->mounts[i].dyn[a]) ||
                !vo_dyn_copy(&c->mounts[i].att.dyn[a], &p->mounts[i].att.dyn[a]))
                ok = 0;
        }
    }
    for (size_t i = 0; i < c->nloads; i++)
        c->loads[i].name = dup_str(p->loads[i].name, &ok);
    for (size_t i = 0; i < c->nharmonics; i++) {
        vo_harmonic *h = &c->harmonics[i];
        const vo_harmonic *o = &p->harmonics[i];
        h->name = dup_str(o->name, &ok);
        h->crank_speed = dup_mem(o->crank_speed, o->ncrank * sizeof(double), &ok);
        h->crank_torque = dup_mem(o->crank_torque, o->ncrank * sizeof(double), &ok);
    }
    for (size_t i = 0; i < c->nshocks; i++) {
        vo_shock *s = &c->shocks[i];
        const vo_shock *o = &p->shocks[i];
        s->name = dup_str(o->name, &ok);
        s->file = dup_str(o->file, &ok);
        s->table_t = dup_mem(o->table_t, o->ntable * sizeof(double), &ok);
        s->table_a = dup_mem(o->table_a, o->ntable * sizeof(double), &ok);
    }
    return ok;
}

static int copy_design(vo_design *d, const vo_design *o)
{
    int ok = 1, arrays = 1;
    d->vars = dup_mem(o->vars, o->nvars * sizeof *d->vars, &arrays);
    d->parts = dup_mem(o->parts, o->nparts * sizeof *d->parts, &arrays);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        d->terms[t].dofs = dup_mem(o->terms[t].dofs, o->terms[t].ndofs * sizeof(size_t), &ok);
    d->cons = dup_mem(o->cons, o->ncons * sizeof *d->cons, &arrays);
    if (!arrays) {
        free(d->vars), free(d->parts), free(d->cons);
        d->vars = NULL, d->parts = NULL, d->cons = NULL;
        d->nvars = d->nparts = d->ncons = 0;
        return 0;
    }
    for (size_t k = 0; k < d->ncons; k++) {
        vo_constraint *c = &d->cons[k];
        const vo_constraint *oc = &o->cons[k];
        c->dofs = dup_mem(oc->dofs, oc->ndofs * sizeof(size_t), &ok);
        c->loads = dup_mem(oc->loads, oc->nloads * sizeof(size_t), &ok);
        c->shocks = dup_mem(oc->shocks, oc->nshocks * sizeof(size_t), &ok);
        c->events = dup_mem(oc->events, oc->nevents * sizeof(size_t), &ok);
    }
    for (size_t i = 0; i < d->nvars; i++) {
        vo_variable *v = &d->vars[i];
        const vo_variable *ov = &o->vars[i];
        v->name = dup_str(ov->name, &ok);
        v->mounts = dup_mem(ov->mounts, ov->nmounts * sizeof *v->mounts, &ok);
        v->signs = dup_mem(ov->signs, ov->nmounts * sizeof *v->signs, &ok);
    }
    for (size_t i = 0; i < d->nparts; i++) {
        d->parts[i].name = dup_str(o->parts[i].name, &ok);
        for (int a = 0; a < 3; a++) {
            ok &= vo_law_copy(&d->parts[i].law[a], &o->parts[i].law[a]);
            ok &= vo_dyn_copy(&d->parts[i].dyn[a], &o->parts[i].dyn[a]);
            ok &= vo_dyn_copy(&d->parts[i].att.dyn[a], &o->parts[i].att.dyn[a]); /* 10.6 */
        }
    }
    return ok;
}

static vo_study_def *copy_study(const vo_study_def *o)
{
    int ok = 1;
    vo_study_def *s = dup_mem(o, sizeof *o, &ok);
    if (!s)
        return NULL;
    s->variants = dup_mem(o->variants, o->nvariants * sizeof *s->variants, &ok);
    if (!ok) {
        s->nvariants = 0;
        vo_study_def_free(s);
        return NULL;
    }
    for (size_t i = 0; i < s->nvariants; i++) {
        s->variants[i].name = dup_str(o->variants[i].name, &ok);
        s->variants[i].text = dup_str(o->variants[i].text, &ok);
    }
    if (!ok) {
        vo_study_def_free(s);
        return NULL;
    }
    return s;
}

static int copy_warnings(vibopt_problem *c, const vibopt_problem *p)
{
    int ok = 1;
    c->warnings = dup_mem(p->warnings, p->nwarnings * sizeof *c->warnings, &ok);
    if (!ok) {
        c->nwarnings = 0;
        return 0;
    }
    for (size_t i = 0; i < c->nwarnings; i++)
        c->warnings[i] = dup_str(p->warnings[i], &ok);
    return ok;
}

/* The mounts' part names point into the design's parts: point them into the copy's. */
static void relink_parts(vibopt_problem *c, const vibopt_problem *p)
{
    for (size_t i = 0; i < c->nmounts; i++) {
        const char *part = c->mounts[i].part;
        c->mounts[i].part = NULL;
        for (size_t j = 0; part && j < p->design.nparts; j++)
            if (part == p->design.parts[j].name)
                c->mounts[i].part = c->design.parts[j].name;
    }
}

vibopt_problem *vibopt_problem_copy(const vibopt_problem *p)
{
    if (!p)
        return NULL;
    vibopt_problem *c = malloc(sizeof *c);
    if (!c)
        return NULL;
    *c = *p;
    c->is_view = 0;
    c->errmsg[0] = '\0';
    c->study = NULL;
    c->text = NULL;
    c->snap = NULL;
    int ok = 1;
    c->events = vo_event_list_copy(p->events, p->nevents, &ok);
    c->nevents = c->events ? p->nevents : 0;
    c->file = dup_str(p->file, &ok);
    c->name = dup_str(p->name, &ok);
    c->engine.orders = dup_mem(p->engine.orders, p->engine.norders * sizeof(double), &ok);
    c->engine.avoid = dup_mem(p->engine.avoid, 2 * p->engine.navoid * sizeof(double), &ok);
    ok &= copy_lists(c, p);
    ok &= copy_design(&c->design, &p->design);
    ok &= copy_warnings(c, p);
    ok &= vo_measured_copy(&c->measured, &p->measured, 6 * p->nbodies);
    c->text = dup_str(p->text, &ok);
    c->snap = vo_snapshot_copy(p->snap);
    ok &= !p->snap || c->snap;
    if (ok)
        relink_parts(c, p);
    if (ok && p->study)
        ok = (c->study = copy_study(p->study)) != NULL;
    if (!ok) {
        vibopt_problem_free(c);
        return NULL;
    }
    return c;
}
