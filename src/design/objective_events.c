/* design/objective_events.c: the drive events the optimiser's travel and transmitted_force
 * constraints name (contract 11.2), run for each design on its laws from its start
 * equilibria. */
#include <math.h>
#include <stdlib.h>
#include "design/objective_impl.h"
#include "solve/event.h"

/* 1 when constraint c of p lists event e. */
static int cons_uses(const vo_constraint *c, size_t e)
{
    for (size_t j = 0; j < c->nevents; j++)
        if (c->events[j] == e)
            return 1;
    return 0;
}

int vo_objective_uses_event(const vibopt_problem *p, size_t e)
{
    for (size_t i = 0; i < p->design.ncons; i++)
        if (cons_uses(&p->design.cons[i], e))
            return 1;
    return 0;
}

int vo_objective_events_needed(const vibopt_problem *p)
{
    for (size_t e = 0; e < p->nevents; e++)
        if (vo_objective_uses_event(p, e))
            return 1;
    return 0;
}

/* Event e of the design just evaluated, planned at its state (lin, sp), into ev_travel
 * and ev_force. */
static vibopt_status run_event(vibopt_objective *o, const vibopt_problem *lin,
                               const vibopt_problem *sp, size_t e)
{
    vibopt_status st = vo_events_run_one(o->events, lin, sp, o->stat, e, o->errmsg);
    if (st != VIBOPT_OK)
        return st;
    const vo_event_result *r = vo_events_get(o->events, e);
    for (size_t m = 0; m < o->nm; m++)
        for (size_t a = 0; a < 3; a++) {
            size_t j = 3 * o->nm * e + 3 * m + a;
            o->ev_travel[j] =
                r->mounts[m].has_travel[a] ? fabs(r->mounts[m].peak_travel_used[a]) : 0;
            o->ev_force[j] = r->mounts[m].peak_force[a];
        }
    return VIBOPT_OK;
}

int vo_objective_events_create(vibopt_objective *o)
{
    const vibopt_problem *p = o->p;
    if (!vo_objective_events_needed(p))
        return 1;
    size_t k = 3 * o->nm * p->nevents;
    o->events = vo_events_create(p);
    o->ev_travel = calloc(2 * (k ? k : 1), sizeof(double));
    if (!o->events || !o->ev_travel)
        return 0;
    o->ev_force = o->ev_travel + k;
    return 1;
}

void vo_objective_events_free(vibopt_objective *o)
{
    vo_events_free(o->events);
    free(o->ev_travel);
}

vibopt_status vo_objective_events_run(vibopt_objective *o)
{
    vibopt_status st = VIBOPT_OK;
    /* each state's events on the design linearised there (contract 11.1): planned once */
    for (size_t e = 0; st == VIBOPT_OK && e < o->p->nevents; e++) {
        size_t load = o->p->events[e].op;
        int first = 1;
        for (size_t k = 0; k < e && first; k++)
            first = !(o->p->events[k].op == load && vo_objective_uses_event(o->p, k));
        if (!vo_objective_uses_event(o->p, e) || !first)
            continue;
        vo_ostate *x;
        const vibopt_problem *sp;
        const vibopt_system *ss;
        if ((st = vo_objective_state(o, load, &x)) != VIBOPT_OK ||
            (st = vo_ostate_shock_problem(o, x, &sp, &ss)) != VIBOPT_OK ||
            (st = vo_events_plan(o->events, o->view, load, sp, ss, o->errmsg)) != VIBOPT_OK)
            break;
        for (size_t k = e; st == VIBOPT_OK && k < o->p->nevents; k++)
            if (o->p->events[k].op == load && vo_objective_uses_event(o->p, k))
                st = run_event(o, x->lin, sp, k);
    }
    return st;
}
