/* design/objective_terms.c: the constraint values of one evaluated design, and the kernels the
 * constraints share with the terms (design/term_*.c). */
#include <math.h>
#include <string.h>
#include "design/objective_impl.h"
#include "solve/assemble_impl.h"
#include "model/event.h"

double vo_max_tilt(const vibopt_problem *p, const vibopt_static_case *c)
{
    double t = 0;
    for (size_t b = 0; b < p->nbodies; b++)
        t = fmax(t, c->bodies[b].tilt);
    return t;
}

double vo_mount_deflection(const vibopt_static_case *c, size_t mount)
{
    const double *d = c->mounts[mount].deflection;
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* --- constraints ----------------------------------------------------------------- */

/* A limit used as a scale: a zero or negative limit scales by 1 instead. */
static double scale_of(double limit) { return limit > 0 ? limit : 1.0; }

static size_t cons_dofs(const vo_constraint *c, size_t n) { return c->ndofs ? c->ndofs : n; }

static size_t shock_count(const vibopt_problem *p, size_t shock)
{
    return shock == VO_NONE ? p->nshocks : (shock < p->nshocks ? 1 : 0);
}

/* How many scaled values g and reported checks constraint c adds (fixed for the
 * objective's life, so that the optimiser sees a constant number of constraints). */
static void cons_size(const vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    const vibopt_problem *p = o->p;
    size_t ng = 0, nk = 1;
    switch (c->kind) {
    case VIBOPT_CONS_FREQUENCY:
        ng = nk = (size_t)(c->has_min != 0) + (size_t)(c->has_max != 0);
        break;
    case VIBOPT_CONS_DECOUPLING:
        ng = c->has_min ? cons_dofs(c, o->n) : 0;
        break;
    case VIBOPT_CONS_STATIC_DEFLECTION:
        ng = c->has_max && c->load < p->nloads ? o->nm : 0;
        break;
    case VIBOPT_CONS_TILT:
        ng = c->has_max && c->load < p->nloads ? 1 : 0;
        break;
    case VIBOPT_CONS_SHOCK_DEFLECTION:
        ng = c->has_max ? 3 * o->nm * shock_count(p, c->shock) : 0;
        break;
    case VIBOPT_CONS_TRAVEL:
        ng = 3 * o->nm * (c->nloads + c->nshocks + c->nevents);
        break;
    case VIBOPT_CONS_BANDS:
        ng = o->nbands ? o->n : 0;
        break;
    case VIBOPT_CONS_TRANSMITTED_FORCE:
        ng = c->has_max ? 3 * o->nm * ((c->harmonic < p->nharmonics) + c->nevents) : 0;
        break;
    case VIBOPT_CONS_ISOLATION_DB:
        ng = c->has_min && c->harmonic < p->nharmonics ? 3 * o->nm : 0;
        break;
    default:
        break;
    }
    *g += ng;
    *k += ng ? nk : 0;
}

int vo_constraints_use_shock(const vo_design *d, size_t s)
{
    for (size_t i = 0; i < d->ncons; i++) {
        const vo_constraint *c = &d->cons[i];
        if (c->kind == VIBOPT_CONS_SHOCK_DEFLECTION && (c->shock == VO_NONE || c->shock == s))
            return 1;
        for (size_t j = 0; c->kind == VIBOPT_CONS_TRAVEL && j < c->nshocks; j++)
            if (c->shocks[j] == s)
                return 1;
    }
    return 0;
}

int vo_constraints_use_harmonic(const vo_design *d, size_t h)
{
    for (size_t i = 0; i < d->ncons; i++)
        if (d->cons[i].kind == VIBOPT_CONS_TRANSMITTED_FORCE && d->cons[i].harmonic == h)
            return 1;
    return 0;
}

void vo_constraints_count(const vibopt_objective *o, size_t *ng, size_t *nchecks)
{
    *ng = *nchecks = 0;
    for (size_t i = 0; i < o->p->design.ncons; i++)
        cons_size(o, &o->p->design.cons[i], ng, nchecks);
}

static void add_check(vibopt_objective *o, size_t *k, const vo_constraint *c, const char *bound,
                      const char *subject, double value, double limit, double gmax)
{
    vibopt_check *ck = &o->checks[(*k)++];
    ck->cons = (int)c->kind;
    ck->name = vibopt_constraint_name((int)c->kind);
    ck->bound = bound;
    ck->subject = subject;
    ck->value = value;
    ck->limit = limit;
    ck->satisfied = gmax <= VIBOPT_FEASIBILITY_TOL;
}

static void eval_frequency(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    if (c->has_min) {
        double f = m->freq_hz[0];
        o->g[*g] = (c->min - f) / scale_of(c->min);
        add_check(o, k, c, "min", NULL, f, c->min, o->g[(*g)++]);
    }
    if (c->has_max) {
        double f = m->freq_hz[m->n - 1];
        o->g[*g] = (f - c->max) / scale_of(c->max);
        add_check(o, k, c, "max", NULL, f, c->max, o->g[(*g)++]);
    }
}

static void eval_decoupling(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    size_t cnt = cons_dofs(c, o->n);
    double worst = 1, gmax = -1;
    for (size_t i = 0; i < cnt; i++) {
        double e = vo_best_fraction(m, c->ndofs ? c->dofs[i] : i);
        o->g[*g + i] = c->min - e;
        worst = fmin(worst, e);
        gmax = fmax(gmax, c->min - e);
    }
    *g += cnt;
    add_check(o, k, c, "min", NULL, worst, c->min, gmax);
}

static void eval_static(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    const vibopt_static_case *sc = vibopt_static_get(o->stat, c->load);
    double worst = 0;
    for (size_t i = 0; i < o->nm; i++) {
        double d = vo_mount_deflection(sc, i);
        o->g[*g + i] = (d - c->max) / scale_of(c->max);
        worst = fmax(worst, d);
    }
    *g += o->nm;
    add_check(o, k, c, "max", o->p->loads[c->load].name, worst, c->max,
              (worst - c->max) / scale_of(c->max));
}

static void eval_tilt(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    double t = vo_max_tilt(o->p, vibopt_static_get(o->stat, c->load));
    o->g[*g] = (t - c->max) / scale_of(c->max);
    add_check(o, k, c, "max", o->p->loads[c->load].name, t, c->max, o->g[(*g)++]);
}

static void eval_shock(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    size_t first = c->shock == VO_NONE ? 0 : c->shock;
    size_t cnt = 3 * o->nm * shock_count(o->p, c->shock);
    const double *r = o->shock_ratio + 3 * o->nm * first;
    double worst = 0;
    for (size_t i = 0; i < cnt; i++) {
        o->g[*g + i] = (r[i] - c->max) / scale_of(c->max);
        worst = fmax(worst, r[i]);
    }
    *g += cnt;
    add_check(o, k, c, "max", c->shock == VO_NONE ? NULL : o->p->shocks[c->shock].name, worst,
              c->max, (worst - c->max) / scale_of(c->max));
}

/* Travel used by every mount axis with a limit, in each listed load case (the static
 * deflection from the unloaded state) and shock (the largest share over the shock of the
 * limit on the side reached, jounce or rebound); axes without a limit give an inactive
 * -max. */
static void eval_travel(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    double worst = 0;
    size_t nls = c->nloads + c->nshocks;
    for (size_t i = 0; i < nls + c->nevents; i++) {
        const vibopt_static_case *sc =
            i < c->nloads ? vibopt_static_get(o->stat, c->loads[i]) : NULL;
        /* a drive event's: the largest share over the event, total deflection (11.2) */
        const double *used = sc ? NULL
                             : i < nls ? o->shock_travel + 3 * o->nm * c->shocks[i - c->nloads]
                                       : o->ev_travel + 3 * o->nm * c->events[i - nls];
        for (size_t m = 0; m < o->nm; m++)
            for (int a = 0; a < 3; a++) {
                const vo_mount *mt = &o->view->mounts[m];
                double u = 0;
                int has = mt->has_travel && mt->travel[a] > 0;
                if (sc)
                    u = fabs(vo_travel_used(&mt->limits, a, sc->mounts[m].deflection[a], &has));
                else if (has)
                    u = used[3 * m + (size_t)a];
                o->g[(*g)++] = has ? (u - c->max) / scale_of(c->max) : -1.0;
                worst = fmax(worst, has ? u : 0);
            }
    }
    add_check(o, k, c, "max", NULL, worst, c->max, (worst - c->max) / scale_of(c->max));
}

/* Depth of every mode into the forbidden bands (Hz, negative outside: the distance to the
 * nearest edge), relative to its frequency; the check reports the largest depth, >= 0. */
static void eval_bands(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    double worst = 0, gmax = -1e300;
    for (size_t r = 0; r < m->n; r++) {
        double f = m->freq_hz[r], depth = vo_band_depth(o->bands, o->nbands, f);
        o->g[*g + r] = depth / scale_of(f);
        gmax = fmax(gmax, o->g[*g + r]);
        worst = fmax(worst, depth);
    }
    *g += m->n;
    add_check(o, k, c, "max", NULL, worst, 0, gmax);
}

/* Peak force of every ground mount axis over the harmonic's grid (N); a mount between
 * bodies gives an inactive -1. The check reports the largest. */
static void eval_transmitted_force(vibopt_objective *o, const vo_constraint *c, size_t *g,
                                   size_t *k)
{
    int harm = c->harmonic < o->p->nharmonics;
    double worst = 0;
    /* the harmonic's grid, then each drive event listed (peak elastic + damping force) */
    for (size_t i = 0; i < (size_t)harm + c->nevents; i++) {
        const double *peak = harm && i == 0 ? o->hpeak + 3 * o->nm * c->harmonic
                                            : o->ev_force + 3 * o->nm * c->events[i - (size_t)harm];
        for (size_t m = 0; m < o->nm; m++)
            for (size_t a = 0; a < 3; a++) {
                int ground = o->view->mounts[m].to == VO_GROUND;
                double f = peak[3 * m + a];
                o->g[(*g)++] = ground ? (f - c->max) / scale_of(c->max) : -1.0;
                worst = fmax(worst, ground ? f : 0);
            }
    }
    const char *subject = harm ? o->p->harmonics[c->harmonic].name
                          : c->nevents == 1 ? o->p->events[c->events[0]].name : NULL;
    add_check(o, k, c, "max", subject, worst, c->max, (worst - c->max) / scale_of(c->max));
}

/* isolation_db (contract 10.6): every axis of the mounts with an attachment at least min dB
 * at every grid point of the harmonic (at the rates and natural frequencies of the
 * harmonic's own state, run by ground_force_terms); the others give an inactive -1. The
 * check reports the smallest. */
static void eval_isolation_db(vibopt_objective *o, const vo_constraint *c, size_t *g, size_t *k)
{
    const vo_ostate *x = NULL;   /* run for this design already */
    size_t load = vo_state_of(o->p, &o->p->harmonics[c->harmonic].op);
    for (size_t i = 0; i < o->nstates; i++)
        x = o->states[i].load == load ? &o->states[i] : x;
    const vibopt_modes *md = vibopt_modal_get(x ? x->modal : o->modal);
    const vibopt_problem *lin = x ? x->lin : o->lin;
    const vo_harmonic *h = &o->p->harmonics[c->harmonic];
    double worst = INFINITY, s = fmax(fabs(c->min), 1.0);
    for (size_t m = 0; m < o->nm; m++)
        for (int a = 0; a < 3; a++) {
            const vo_mount *mt = &lin->mounts[m];
            double v = mt->att.present
                           ? vo_attach_isolation_sweep_min(mt, a, h, md->freq_hz, md->n)
                           : NAN;
            o->g[(*g)++] = mt->att.present ? (c->min - v) / s : -1.0;
            worst = mt->att.present ? fmin(worst, v) : worst;
        }
    add_check(o, k, c, "min", h->name, worst, c->min, (c->min - worst) / s);
}

void vo_constraints_eval(vibopt_objective *o)
{
    size_t g = 0, k = 0;
    for (size_t i = 0; i < o->p->design.ncons; i++) {
        const vo_constraint *c = &o->p->design.cons[i];
        size_t ng = 0, nk = 0;
        cons_size(o, c, &ng, &nk);
        if (!ng)
            continue;
        switch (c->kind) {
        case VIBOPT_CONS_FREQUENCY: eval_frequency(o, c, &g, &k); break;
        case VIBOPT_CONS_DECOUPLING: eval_decoupling(o, c, &g, &k); break;
        case VIBOPT_CONS_STATIC_DEFLECTION: eval_static(o, c, &g, &k); break;
        case VIBOPT_CONS_TILT: eval_tilt(o, c, &g, &k); break;
        case VIBOPT_CONS_SHOCK_DEFLECTION: eval_shock(o, c, &g, &k); break;
        case VIBOPT_CONS_TRAVEL: eval_travel(o, c, &g, &k); break;
        case VIBOPT_CONS_BANDS: eval_bands(o, c, &g, &k); break;
        case VIBOPT_CONS_TRANSMITTED_FORCE: eval_transmitted_force(o, c, &g, &k); break;
        case VIBOPT_CONS_ISOLATION_DB: eval_isolation_db(o, c, &g, &k); break;
        default: break;
        }
    }
}
