/* opt_tu.h: design-section fixtures for the objective and optimiser tests (no parser). */
#ifndef VO_OPT_TU_H
#define VO_OPT_TU_H

#include <math.h>
#include <stdarg.h>
#include "tu.h"

#define OTU_G 9.80665

/* Append a design variable driving nm mounts (indices, signs from the varargs: size_t
 * mount, double sign pairs). initial follows the parser: the first mount's value over
 * its sign, 1 for stiffness.scale. */
static inline vo_variable *otu_var(vibopt_problem *p, const char *name, vo_param par, double min,
                                   double max, size_t nm, ...)
{
    vo_design *d = &p->design;
    d->present = 1;
    d->vars = realloc(d->vars, (d->nvars + 1) * sizeof *d->vars);
    vo_variable *v = &d->vars[d->nvars++];
    memset(v, 0, sizeof *v);
    v->name = tu_strdup(name);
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

static inline void otu_term(vibopt_problem *p, vibopt_term t, double weight)
{
    vo_term *tm = &p->design.terms[t];
    tm->enabled = 1;
    tm->weight = weight;
    tm->shock = 0;
    tm->harmonic = 0;
    tm->load = 0;
}

static inline size_t *otu_dofs(size_t n, const size_t *dofs)
{
    size_t *d = malloc(n * sizeof *d);
    memcpy(d, dofs, n * sizeof *d);
    return d;
}

static inline void otu_optimizer(vibopt_problem *p, const char *alg, size_t maxev, size_t starts,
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

/* The handbook's engine with our mount layout (as problems/engine.problem). With
 * with_dyn the vertical shock and the unbalance harmonic are added. */
static inline vibopt_problem *otu_engine(int with_dyn)
{
    vibopt_problem *p = tu_problem(1, 4);
    tu_body(p, 0, "engine", 250, 0, 0, 0, 45, 80, 110);
    const double pos[4][3] = {{0.22, 0.18, -0.06}, {0.22, -0.18, -0.06},
                              {-0.26, 0.20, -0.04}, {-0.26, -0.20, -0.04}};
    const char *names[4] = {"front-left", "front-right", "rear-left", "rear-right"};
    for (size_t i = 0; i < 4; i++) {
        tu_mount(p, i, names[i], 0, VO_GROUND, pos[i][0], pos[i][1], pos[i][2], 150e3, 150e3,
                 300e3);
        vo_mount *m = &p->mounts[i];
        m->c[0] = m->c[1] = 300;
        m->c[2] = 600;
        m->travel[0] = m->travel[1] = 0.009;
        m->travel[2] = 0.006;
        m->has_travel = 1;
    }
    if (with_dyn) {
        p->nshocks = 1;
        p->shocks = calloc(1, sizeof *p->shocks);
        vo_shock *s = &p->shocks[0];
        s->name = tu_strdup("vertical-shock");
        s->pulse = VO_PULSE_HALF_SINE;
        s->peak = 10 * OTU_G;
        s->duration = 0.01;
        s->dir[2] = 1;
        p->nharmonics = 1;
        p->harmonics = calloc(1, sizeof *p->harmonics);
        vo_harmonic *h = &p->harmonics[0];
        h->name = tu_strdup("unbalance");
        h->body = 0;
        h->kind = VO_HARM_UNBALANCE;
        h->unbalance[0] = h->unbalance[1] = 0.2533;
        h->dir[2] = 1;
        h->range[0] = 0.5;
        h->range[1] = 15;
        h->points = 300;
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

/* The engine's design section: pair positions and pair stiffness scales (mirror signs). */
static inline void otu_engine_design(vibopt_problem *p)
{
    otu_var(p, "front-x", VO_PARAM_POS_X, 0.15, 0.30, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    otu_var(p, "front-y", VO_PARAM_POS_Y, 0.14, 0.23, 2, (size_t)0, 1.0, (size_t)1, -1.0);
    otu_var(p, "front-z", VO_PARAM_POS_Z, -0.09, -0.02, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    otu_var(p, "rear-x", VO_PARAM_POS_X, -0.32, -0.18, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    otu_var(p, "rear-y", VO_PARAM_POS_Y, 0.15, 0.24, 2, (size_t)2, 1.0, (size_t)3, -1.0);
    otu_var(p, "rear-z", VO_PARAM_POS_Z, -0.09, -0.02, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    otu_var(p, "front-stiffness", VO_PARAM_K_SCALE, 0.6, 2.4, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    otu_var(p, "rear-stiffness", VO_PARAM_K_SCALE, 0.6, 2.4, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    otu_term(p, VIBOPT_TERM_DECOUPLING, 1);
    otu_term(p, VIBOPT_TERM_CENTER_OF_STIFFNESS, 0.2);
    otu_term(p, VIBOPT_TERM_TILT, 0.2);
    otu_term(p, VIBOPT_TERM_FREQUENCY_PLACEMENT, 1);
    vo_constraint *c = p->design.cons;
    c[VIBOPT_CONS_FREQUENCY].enabled = 1;
    c[VIBOPT_CONS_FREQUENCY].has_min = c[VIBOPT_CONS_FREQUENCY].has_max = 1;
    c[VIBOPT_CONS_FREQUENCY].min = 5;
    c[VIBOPT_CONS_FREQUENCY].max = 18;
    const size_t zrx[2] = {2, 3};
    c[VIBOPT_CONS_DECOUPLING].enabled = c[VIBOPT_CONS_DECOUPLING].has_min = 1;
    c[VIBOPT_CONS_DECOUPLING].min = 0.85;
    c[VIBOPT_CONS_DECOUPLING].ndofs = 2;
    c[VIBOPT_CONS_DECOUPLING].dofs = otu_dofs(2, zrx);
    c[VIBOPT_CONS_STATIC_DEFLECTION].enabled = c[VIBOPT_CONS_STATIC_DEFLECTION].has_max = 1;
    c[VIBOPT_CONS_STATIC_DEFLECTION].max = 0.005;
    c[VIBOPT_CONS_TILT].enabled = c[VIBOPT_CONS_TILT].has_max = 1;
    c[VIBOPT_CONS_TILT].max = 0.5 * VO_PI / 180;
    if (p->nshocks) {
        otu_term(p, VIBOPT_TERM_SHOCK_DEFLECTION, 0.2);
        c[VIBOPT_CONS_SHOCK_DEFLECTION].enabled = c[VIBOPT_CONS_SHOCK_DEFLECTION].has_max = 1;
        c[VIBOPT_CONS_SHOCK_DEFLECTION].max = 1.0;
        c[VIBOPT_CONS_SHOCK_DEFLECTION].shock = 0;
    }
    otu_optimizer(p, "auto", 20000, 16, 1);
}

/* A cube-like body on four mounts in its COG plane at (+-a, +-b, z): decoupled when z = 0
 * and the pairs are symmetric. */
static inline vibopt_problem *otu_block(double a_front, double a_rear, double b, double z)
{
    vibopt_problem *p = tu_problem(1, 4);
    tu_body(p, 0, "block", 100, 0, 0, 0, 8, 12, 15);
    const double xy[4][2] = {{a_front, b}, {a_front, -b}, {-a_rear, b}, {-a_rear, -b}};
    const char *names[4] = {"fl", "fr", "rl", "rr"};
    for (size_t i = 0; i < 4; i++)
        tu_mount(p, i, names[i], 0, VO_GROUND, xy[i][0], xy[i][1], z, 2.0e4, 2.6e4, 4.1e4);
    return p;
}

#endif
