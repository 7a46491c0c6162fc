/* fixture.h: problems built in code, without the parser, for the cmocka tests and the bench.
 *
 * Every builder returns or fills a vibopt_problem exactly as the reader would leave it (SI,
 * indices instead of names); vibopt_problem_free releases all of it. Prefix fx_. */
#ifndef VO_FIXTURE_H
#define VO_FIXTURE_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/problem_impl.h"

#define FX_G 9.80665   /* standard gravity, m/s^2 */

/* A three-vector argument written in place: fx_mount(..., FX_V3(0.2, 0.1, 0), ...). */
#define FX_V3(a, b, c) ((const double[3]){(a), (b), (c)})

static inline char *fx_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* A problem "test" (file "test.problem") with nb bodies named b0.. and nm body-to-ground
 * mounts named m0.., everything else zero, no load cases. */
static inline vibopt_problem *fx_problem(size_t nb, size_t nm)
{
    vibopt_problem *p = vibopt_problem_create();
    p->name = fx_strdup("test");
    p->file = fx_strdup("test.problem");
    p->nbodies = nb;
    p->nmounts = nm;
    p->bodies = calloc(nb, sizeof *p->bodies);
    p->mounts = calloc(nm ? nm : 1, sizeof *p->mounts);
    for (size_t i = 0; i < nb; i++) {
        char name[32];
        snprintf(name, sizeof name, "b%zu", i);
        p->bodies[i].name = fx_strdup(name);
    }
    for (size_t i = 0; i < nm; i++) {
        char name[32];
        snprintf(name, sizeof name, "m%zu", i);
        p->mounts[i].name = fx_strdup(name);
        p->mounts[i].to = VO_GROUND;
    }
    return p;
}

/* Appends the load case "weight" (gravity on every body) and returns p. */
static inline vibopt_problem *fx_with_weight(vibopt_problem *p)
{
    p->loads = realloc(p->loads, (p->nloads + 1) * sizeof *p->loads);
    vo_load *l = &p->loads[p->nloads++];
    memset(l, 0, sizeof *l);
    l->name = fx_strdup("weight");
    l->gravity = 1;
    l->body = VO_NONE;
    return p;
}

/* Body i: mass (kg), COG (m) and principal moments about global axes (kg m^2). */
static inline void fx_body(vibopt_problem *p, size_t i, const char *name, double mass,
                           double cx, double cy, double cz, double Ixx, double Iyy, double Izz)
{
    vo_body *b = &p->bodies[i];
    free(b->name);
    b->name = fx_strdup(name);
    b->mass = mass;
    b->cog[0] = cx;
    b->cog[1] = cy;
    b->cog[2] = cz;
    memset(b->J, 0, sizeof b->J);
    b->J[0] = Ixx;
    b->J[4] = Iyy;
    b->J[8] = Izz;
}

/* Mount i from body to `to` (a body index or VO_GROUND) at pos (m), stiffness k (N/m) and
 * damping c (N s/m, NULL for none) along its local u v w; orientation stays zero. */
static inline void fx_mount(vibopt_problem *p, size_t i, const char *name, size_t body,
                            size_t to, const double pos[3], const double k[3],
                            const double c[3])
{
    vo_mount *m = &p->mounts[i];
    free(m->name);
    m->name = fx_strdup(name);
    m->body = body;
    m->to = to;
    for (int a = 0; a < 3; a++) {
        m->pos[a] = pos[a];
        m->k[a] = k[a];
        m->c[a] = c ? c[a] : 0;
    }
}

/* Appends a shock pulse along the (normalised) direction (dx, dy, dz); input_force selects
 * the force input instead of the base acceleration. */
static inline vo_shock *fx_add_shock(vibopt_problem *p, const char *name, vo_pulse pulse,
                                     double peak, double duration, double dx, double dy,
                                     double dz, int input_force)
{
    p->shocks = realloc(p->shocks, (p->nshocks + 1) * sizeof *p->shocks);
    vo_shock *s = &p->shocks[p->nshocks++];
    memset(s, 0, sizeof *s);
    s->name = fx_strdup(name);
    s->pulse = pulse;
    s->peak = peak;
    s->duration = duration;
    double n = sqrt(dx * dx + dy * dy + dz * dz);
    s->dir[0] = dx / n;
    s->dir[1] = dy / n;
    s->dir[2] = dz / n;
    s->input_force = input_force;
    return s;
}

/* Appends a fixed-amplitude harmonic on body over [f0, f1] Hz; the caller sets the force,
 * moment or unbalance. */
static inline vo_harmonic *fx_add_harmonic(vibopt_problem *p, const char *name, size_t body,
                                           double f0, double f1, size_t points)
{
    p->harmonics = realloc(p->harmonics, (p->nharmonics + 1) * sizeof *p->harmonics);
    vo_harmonic *h = &p->harmonics[p->nharmonics++];
    memset(h, 0, sizeof *h);
    h->name = fx_strdup(name);
    h->body = body;
    h->range[0] = f0;
    h->range[1] = f1;
    h->points = points;
    h->kind = VO_HARM_FORCE;
    return h;
}

/* The handbook's prism (section 8.3.1): 1000 kg on four springs in the COG plane, with the
 * weight load case. */
static inline vibopt_problem *fx_prism(void)
{
    vibopt_problem *p = fx_with_weight(fx_problem(1, 4));
    fx_body(p, 0, "prism", 1000, 0, 0, 0, 10, 20, 30);
    const double xy[4][2] = {{1, 2}, {1, -2}, {-1, 2}, {-1, -2}};
    const char *names[4] = {"p1", "p2", "p3", "p4"};
    for (size_t i = 0; i < 4; i++)
        fx_mount(p, i, names[i], 0, VO_GROUND, FX_V3(xy[i][0], xy[i][1], 0),
                 FX_V3(10000, 20000, 30000), NULL);
    return p;
}

/* The handbook's engine with problems/engine.problem's mount layout, damping, travel, engine
 * block and weight load case. With with_responses the 10 g vertical half-sine shock and the
 * unbalance harmonic are added. */
static inline vibopt_problem *fx_engine(int with_responses)
{
    vibopt_problem *p = fx_with_weight(fx_problem(1, 4));
    fx_body(p, 0, "engine", 250, 0, 0, 0, 45, 80, 110);
    const double pos[4][3] = {{0.22, 0.18, -0.06}, {0.22, -0.18, -0.06},
                              {-0.26, 0.20, -0.04}, {-0.26, -0.20, -0.04}};
    const char *names[4] = {"front-left", "front-right", "rear-left", "rear-right"};
    for (size_t i = 0; i < 4; i++) {
        fx_mount(p, i, names[i], 0, VO_GROUND, pos[i], FX_V3(150e3, 150e3, 300e3),
                 FX_V3(300, 300, 600));
        vo_mount *m = &p->mounts[i];
        m->travel[0] = m->travel[1] = 0.009;
        m->travel[2] = 0.006;
        for (int a = 0; a < 3; a++) { /* symmetric, as travel: [9, 9, 6] mm reads */
            m->limits.lo[a] = -m->travel[a];
            m->limits.hi[a] = m->travel[a];
        }
        m->has_travel = 1;
    }
    if (with_responses) {
        fx_add_shock(p, "vertical-shock", VO_PULSE_HALF_SINE, 10 * FX_G, 0.01, 0, 0, 1, 0);
        vo_harmonic *h = fx_add_harmonic(p, "unbalance", 0, 0.5, 15, 300);
        h->kind = VO_HARM_UNBALANCE;
        h->unbalance[0] = h->unbalance[1] = 0.2533;
        h->dir[2] = 1;
    }
    vo_engine *e = &p->engine;
    e->present = 1;
    e->cylinders = 4;
    e->strokes = 4;
    e->idle[0] = 750.0 / 60;
    e->idle[1] = 850.0 / 60;
    e->cruise[0] = 2000.0 / 60;
    e->cruise[1] = 3000.0 / 60;
    e->has_idle = e->has_cruise = 1;
    e->norders = 1;
    e->orders = malloc(sizeof(double));
    e->orders[0] = 2;
    e->margin = 0.15;
    return p;
}

/* A block on four mounts in its COG plane at (+a_front | -a_rear, +-b, z), with the weight
 * load case: decoupled when z = 0 and the pairs are symmetric. */
static inline vibopt_problem *fx_block(double a_front, double a_rear, double b, double z)
{
    vibopt_problem *p = fx_with_weight(fx_problem(1, 4));
    fx_body(p, 0, "block", 100, 0, 0, 0, 8, 12, 15);
    const double xy[4][2] = {{a_front, b}, {a_front, -b}, {-a_rear, b}, {-a_rear, -b}};
    const char *names[4] = {"fl", "fr", "rl", "rr"};
    for (size_t i = 0; i < 4; i++)
        fx_mount(p, i, names[i], 0, VO_GROUND, FX_V3(xy[i][0], xy[i][1], z),
                 FX_V3(2.0e4, 2.6e4, 4.1e4), NULL);
    return p;
}

/* Appends a design variable driving nm mounts (the varargs are size_t mount, double sign
 * pairs). initial follows the reader: the first mount's value over its sign, 1 for
 * stiffness.scale. */
static inline vo_variable *fx_var(vibopt_problem *p, const char *name, vo_param par, double min,
                                  double max, size_t nm, ...)
{
    vo_design *d = &p->design;
    d->present = 1;
    d->vars = realloc(d->vars, (d->nvars + 1) * sizeof *d->vars);
    vo_variable *v = &d->vars[d->nvars++];
    memset(v, 0, sizeof *v);
    v->name = fx_strdup(name);
    v->param = par;
    v->min = min;
    v->max = max;
    v->nmounts = nm;
    v->mounts = calloc(nm, sizeof *v->mounts);
    v->signs = calloc(nm, sizeof *v->signs);
    va_list ap;
    va_start(ap, nm);
    for (size_t i = 0; i < nm; i++) {
        v->mounts[i] = va_arg(ap, size_t);
        v->signs[i] = va_arg(ap, double);
    }
    va_end(ap);
    const vo_mount *m = &p->mounts[v->mounts[0]];
    if (par <= VO_PARAM_POS_Z)
        v->initial = m->pos[par - VO_PARAM_POS_X] / v->signs[0];
    else if (par <= VO_PARAM_ORI_C)
        v->initial = m->orient[par - VO_PARAM_ORI_A] / v->signs[0];
    else if (par <= VO_PARAM_K_W)
        v->initial = m->k[par - VO_PARAM_K_U] / v->signs[0];
    else
        v->initial = 1.0;
    return v;
}

/* Enables objective term t with a weight, on the first shock, harmonic and load case. */
static inline void fx_term(vibopt_problem *p, vibopt_term t, double weight)
{
    vo_term *tm = &p->design.terms[t];
    tm->enabled = 1;
    tm->weight = weight;
    tm->shock = 0;
    tm->harmonic = 0;
    tm->load = 0;
}

/* A malloc'ed copy of n DOF indices, for a term's or constraint's dofs list. */
static inline size_t *fx_dofs(size_t n, const size_t *dofs)
{
    size_t *d = malloc(n * sizeof *d);
    memcpy(d, dofs, n * sizeof *d);
    return d;
}

/* The optimizer: block, located at test.problem:41:5 for error messages. */
static inline void fx_optimizer(vibopt_problem *p, const char *alg, size_t maxev, size_t starts,
                                unsigned long seed)
{
    vo_optimizer *o = &p->design.opt;
    snprintf(o->algorithm, sizeof o->algorithm, "%s", alg);
    o->max_evaluations = maxev;
    o->starts = starts;
    o->seed = seed;
    o->loc.line = 41;
    o->loc.col = 5;
}

/* fx_engine's design section as in problems/engine.problem: pair positions and pair
 * stiffness scales with mirror signs, its terms and constraints. */
static inline void fx_engine_design(vibopt_problem *p)
{
    fx_var(p, "front-x", VO_PARAM_POS_X, 0.15, 0.30, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_var(p, "front-y", VO_PARAM_POS_Y, 0.14, 0.23, 2, (size_t)0, 1.0, (size_t)1, -1.0);
    fx_var(p, "front-z", VO_PARAM_POS_Z, -0.09, -0.02, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_var(p, "rear-x", VO_PARAM_POS_X, -0.32, -0.18, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    fx_var(p, "rear-y", VO_PARAM_POS_Y, 0.15, 0.24, 2, (size_t)2, 1.0, (size_t)3, -1.0);
    fx_var(p, "rear-z", VO_PARAM_POS_Z, -0.09, -0.02, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    fx_var(p, "front-stiffness", VO_PARAM_K_SCALE, 0.6, 2.4, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_var(p, "rear-stiffness", VO_PARAM_K_SCALE, 0.6, 2.4, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    fx_term(p, VIBOPT_TERM_DECOUPLING, 1);
    fx_term(p, VIBOPT_TERM_CENTER_OF_STIFFNESS, 0.2);
    fx_term(p, VIBOPT_TERM_TILT, 0.2);
    fx_term(p, VIBOPT_TERM_FREQUENCY_PLACEMENT, 1);
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_FREQUENCY);
    c->has_min = c->has_max = 1;
    c->min = 5;
    c->max = 18;
    const size_t zrx[2] = {2, 3};
    c = vo_design_add_constraint(&p->design, VIBOPT_CONS_DECOUPLING);
    c->has_min = 1;
    c->min = 0.85;
    c->ndofs = 2;
    c->dofs = fx_dofs(2, zrx);
    c = vo_design_add_constraint(&p->design, VIBOPT_CONS_STATIC_DEFLECTION);
    c->has_max = 1;
    c->max = 0.005;
    c->load = 0;
    c = vo_design_add_constraint(&p->design, VIBOPT_CONS_TILT);
    c->has_max = 1;
    c->max = 0.5 * VO_PI / 180;
    c->load = 0;
    if (p->nshocks) {
        fx_term(p, VIBOPT_TERM_SHOCK_DEFLECTION, 0.2);
        c = vo_design_add_constraint(&p->design, VIBOPT_CONS_SHOCK_DEFLECTION);
        c->has_max = 1;
        c->max = 1.0;
        c->shock = 0;
    }
    fx_optimizer(p, "auto", 20000, 16, 1);
}

#endif
