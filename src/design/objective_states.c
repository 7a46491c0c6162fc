/* design/objective_states.c: the operating states the objective's shocks, sweeps and drive
 * events run at (contract 11.1), each linearised once per evaluated design, as
 * vibopt_analysis_run runs them (solve/analysis.c): its equilibrium and view, its system,
 * modes and responses. */
#include <stdlib.h>
#include <string.h>
#include "design/objective_impl.h"
#include "solve/modal_impl.h"
#include "solve/modal_dynamic.h"
#include "model/event.h"

/* 1 when the objective runs some shock at state load (a term or constraint names it);
 * harm: some harmonic's sweep. */
static int runs_shock_at(const vibopt_objective *o, size_t load)
{
    const vo_design *d = &o->p->design;
    const vo_term *t = &d->terms[VIBOPT_TERM_SHOCK_DEFLECTION];
    for (size_t s = 0; o->need_shock && s < o->p->nshocks; s++)
        if (vo_state_of(o->p, &o->p->shocks[s].op) == load &&
            ((t->enabled && (t->shock == VO_NONE || t->shock == s)) ||
             vo_constraints_use_shock(d, s)))
            return 1;
    return 0;
}

static int runs_harmonic_at(const vibopt_objective *o, size_t load)
{
    const vo_design *d = &o->p->design;
    const vo_term *t = &d->terms[VIBOPT_TERM_TRANSMISSIBILITY];
    for (size_t h = 0; o->need_harm && h < o->p->nharmonics; h++)
        if (vo_state_of(o->p, &o->p->harmonics[h].op) == load &&
            ((t->enabled && (t->harmonic == VO_NONE || t->harmonic == h)) ||
             h == o->iso_harm || vo_constraints_use_harmonic(d, h)))
            return 1;
    return 0;
}

static size_t index_of(const vibopt_objective *o, size_t load)
{
    for (size_t i = 0; i < o->nstates; i++)
        if (o->states[i].load == load)
            return i;
    return VO_NONE;
}

/* A state of its own (not the modes'): its workspaces, made on o->view. */
static int state_init(vibopt_objective *o, vo_ostate *x, size_t load)
{
    const vibopt_problem *p = o->p;
    x->load = load;
    x->own = 1;
    /* none needs a view only where the design's own header says another operating point
     * (as solve/states.c) */
    if ((load != VO_NONE || p->operating_point != VO_NONE) && !(x->op = vo_operating_create(p)))
        return 0;
    x->sys = vibopt_system_create(o->view);
    /* the mass matrix the modal plans factor (as the objective's own system) */
    if (!x->sys || vibopt_system_run(x->sys, o->view) != VIBOPT_OK)
        return 0;
    x->modal = vibopt_modal_create(x->sys);
    if (!x->sys || !x->modal)
        return 0;
    int shock = runs_shock_at(o, load), harm = runs_harmonic_at(o, load);
    if (vo_problem_has_dynamic(p)) {
        x->mdyn = vo_modal_dyn_create(o->view, x->sys);
        x->shock_view = vo_problem_view(p);
        x->shock_sys = vibopt_system_create(p);
        if (!x->mdyn || !x->shock_view || !x->shock_sys)
            return 0;
    }
    if ((shock || harm) && !(x->resp = vo_resp_create(p, shock, harm)))
        return 0;
    return 1;
}

/* The states every shock, harmonic and event of p names, the modes' first (o's own
 * workspaces, refreshed by each evaluation); the others are made here. */
int vo_ostates_create(vibopt_objective *o)
{
    const vibopt_problem *p = o->p;
    size_t cap = 1 + p->nshocks + p->nharmonics + p->nevents;
    if (!(o->states = calloc(cap, sizeof *o->states)))
        return 0;
    o->states[0].load = vo_state_of(p, &p->modes_op);
    o->nstates = 1;
    for (size_t i = 0; i + 1 < cap; i++) {
        size_t load = i < p->nshocks ? vo_state_of(p, &p->shocks[i].op)
                      : i < p->nshocks + p->nharmonics
                          ? vo_state_of(p, &p->harmonics[i - p->nshocks].op)
                          : p->events[i - p->nshocks - p->nharmonics].op;
        if (index_of(o, load) != VO_NONE)
            continue;
        if (!state_init(o, &o->states[o->nstates++], load))
            return 0;
    }
    return 1;
}

void vo_ostates_free(vibopt_objective *o)
{
    for (size_t i = 0; o->states && i < o->nstates; i++) {
        vo_ostate *x = &o->states[i];
        vo_resp_free(x->mc);
        if (!x->own)
            continue;
        vo_operating_free(x->op);
        vibopt_modal_free(x->modal);
        vibopt_system_free(x->sys);
        vo_modal_dyn_free(x->mdyn);
        vibopt_problem_free(x->shock_view);
        vibopt_system_free(x->shock_sys);
        vo_resp_free(x->resp);
    }
    free(o->states);
}

void vo_ostates_new_design(vibopt_objective *o)
{
    o->epoch++;
    vo_resp_new_design(o->responses);
    for (size_t i = 0; o->states && i < o->nstates; i++) {
        if (o->states[i].own)
            vo_resp_new_design(o->states[i].resp);
        vo_resp_new_design(o->states[i].mc);
    }
}

void vo_ostates_forget(vibopt_objective *o)
{
    for (size_t i = 1; o->states && i < o->nstates; i++)
        if (o->states[i].op)
            vo_operating_forget(o->states[i].op);
}

const double *vo_objective_q_op(const vibopt_objective *o)
{
    return o->op && vo_state_of(o->p, &o->p->modes_op) != VO_NONE ? vo_operating_q(o->op)
                                                                   : NULL;
}

void vo_ostates_main(vibopt_objective *o, vibopt_status st)
{
    vo_ostate *x = &o->states[0];
    x->lin = o->lin;
    x->q = vo_objective_q_op(o);
    x->sys = o->sys;
    x->modal = o->modal;
    x->mdyn = o->mdyn;
    x->shock_view = o->shock_view;
    x->shock_sys = o->shock_sys;
    x->resp = o->responses;
    x->epoch = o->epoch;
    x->st = st;
    vo_resp_set_operating(x->resp, o->view, x->q);
    vo_resp_set_operating(x->mc, o->view, x->q);
}

/* State x of the design just applied: the equilibrium (warm from its last one), the view
 * linearised there, its system (damping too: shocks and sweeps run on it) and its modes
 * (frequency-consistent with dynamic rates). */
static vibopt_status state_run(vibopt_objective *o, vo_ostate *x)
{
    vibopt_status st = VIBOPT_OK;
    x->epoch = o->epoch;
    x->runs++;
    x->lin = o->view;
    x->q = NULL;
    if (x->op && (st = vo_operating_run_at(x->op, o->view, x->load, 1, o->errmsg,
                                           VO_ERRMSG_MAX)) == VIBOPT_OK) {
        x->lin = vo_operating_view(x->op);
        x->q = x->load != VO_NONE ? vo_operating_q(x->op) : NULL;
    }
    if (st == VIBOPT_OK && (st = vibopt_system_run(x->sys, x->lin)) != VIBOPT_OK)
        VO_ERR(o, st, "assembly at the operating point %s failed",
               vo_state_name(o->p, x->load));
    if (st == VIBOPT_OK && x->mdyn) {
        if ((st = vo_modal_dyn_run(x->mdyn, x->modal, x->lin, x->sys)) != VIBOPT_OK)
            VO_ERR(o, st, "%s", vo_modal_dyn_errmsg(x->mdyn));
    } else if (st == VIBOPT_OK) {
        if ((st = vo_modal_run_fast(x->modal, x->sys)) != VIBOPT_OK)
            VO_ERR(o, st, "%s", vibopt_modal_errmsg(x->modal));
        else
            vo_modal_finish(x->modal, x->sys);
    }
    vo_resp_set_operating(x->resp, o->view, x->q);
    vo_resp_set_operating(x->mc, o->view, x->q);
    return x->st = st;
}

vibopt_status vo_objective_state(vibopt_objective *o, size_t load, vo_ostate **out)
{
    size_t i = index_of(o, load);
    *out = NULL;
    if (i == VO_NONE)
        return VO_ERR(o, VIBOPT_EARG, "operating point %s: not planned",
                      vo_state_name(o->p, load));
    vo_ostate *x = &o->states[i];
    /* the modes' state is the evaluation's own (vo_ostates_main) */
    vibopt_status st = x->epoch == o->epoch || !x->own ? x->st : state_run(o, x);
    if (st == VIBOPT_OK)
        *out = x;
    return st;
}

vibopt_status vo_ostate_shock_problem(vibopt_objective *o, vo_ostate *x,
                                      const vibopt_problem **p, const vibopt_system **s)
{
    *p = x->lin;
    *s = x->sys;
    if (!x->shock_view)
        return VIBOPT_OK;
    const vibopt_modes *m = vibopt_modal_get(x->modal);
    double f1 = m->n ? m->freq_hz[0] : 0;
    if (!(f1 > 0))
        return VO_ERR(o, VIBOPT_ENUMERIC, "shock with dynamic rates: the lowest natural "
                                          "frequency is %g Hz", f1);
    if (x->sp_epoch != o->epoch) {   /* once per design: the term, events and rows share it */
        memcpy(x->shock_view->mounts, x->lin->mounts, o->nm * sizeof *x->lin->mounts);
        vo_dyn_shock_rates(x->shock_view->mounts, o->nm, f1);
        vibopt_status st = vibopt_system_run(x->shock_sys, x->shock_view);
        if (st != VIBOPT_OK)
            return VO_ERR(o, st, "shock with dynamic rates: assembly failed");
        x->sp_epoch = o->epoch;
    }
    *p = x->shock_view;
    *s = x->shock_sys;
    return VIBOPT_OK;
}

vibopt_status vo_objective_shock_at(vibopt_objective *o, size_t s, double *ratio,
                                    double *travel)
{
    vo_ostate *x;
    const vibopt_problem *sp;
    const vibopt_system *ss;
    vibopt_status st = vo_objective_state(o, vo_state_of(o->p, &o->p->shocks[s].op), &x);
    if (st == VIBOPT_OK)
        st = vo_ostate_shock_problem(o, x, &sp, &ss);
    if (st != VIBOPT_OK)
        return st;
    vo_responses *r = vo_resp_has_shock(x->resp) ? x->resp : x->mc;
    if (!r) {   /* the Monte Carlo's shock rows take every shock: a workspace on first use */
        if (!(x->mc = r = vo_resp_create(o->p, 1, 0)))
            return VO_ERR(o, VIBOPT_ENOMEM, "out of memory");
        vo_resp_set_operating(r, o->view, x->q);
    }
    if ((st = vo_resp_shock(r, sp, ss, s, ratio, travel)) != VIBOPT_OK)
        return VO_ERR(o, st, "shock %s: %s", o->p->shocks[s].name, vo_resp_errmsg(r));
    return VIBOPT_OK;
}

vibopt_status vo_objective_harmonic_state(vibopt_objective *o, size_t h, vo_ostate **x)
{
    return vo_objective_state(o, vo_state_of(o->p, &o->p->harmonics[h].op), x);
}
