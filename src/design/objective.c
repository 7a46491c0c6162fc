/* design/objective.c: design vector -> analyses -> weighted objective and constraints. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "design/objective_impl.h"
#include "design/term_impl.h"
#include "solve/modal_impl.h"
#include "solve/assemble_impl.h"
#include "solve/static_impl.h"
#include "solve/modal_dynamic.h"
#include "model/tolerance.h"
#include "core/parallel.h"
#include "core/blas.h"


#define PENALTY_F 1e6   /* objective of a design whose analyses failed */
#define PENALTY_G 1e3   /* and its constraint values */

/* Which analyses the design section needs beyond modes. */
static void plan_needs(vibopt_objective *o)
{
    const vo_design *d = &o->p->design;
    o->need_static = o->p->nloads > 0;
    int shock_cons = 0;
    unsigned needs = 0;   /* of the enabled terms (design/term_*.c) */
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        needs |= d->terms[t].enabled ? vo_terms[t].impl->needs : 0;
    for (size_t i = 0; i < d->ncons; i++)
        shock_cons |= d->cons[i].kind == VIBOPT_CONS_SHOCK_DEFLECTION ||
                      (d->cons[i].kind == VIBOPT_CONS_TRAVEL && d->cons[i].nshocks);
    o->need_shock = ((needs & VO_NEEDS_SHOCK) || shock_cons) && o->p->nshocks > 0;
    o->need_harm = (needs & VO_NEEDS_SWEEP) && o->p->nharmonics > 0;
    /* isolation: the term's harmonic, or the only one when the term was switched on
     * without the reader (a study's goal) */
    const vo_term *iso = &d->terms[VIBOPT_TERM_ISOLATION];
    o->iso_harm = !iso->enabled ? VO_NONE
                  : iso->harmonic < o->p->nharmonics ? iso->harmonic
                  : o->p->nharmonics == 1 ? 0 : VO_NONE;
    o->need_harm |= (needs & VO_NEEDS_GROUND_FORCES) && o->iso_harm != VO_NONE;
    for (size_t h = 0; h < o->p->nharmonics; h++)
        o->need_harm |= vo_constraints_use_harmonic(d, h);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        o->res.enabled[t] = d->terms[t].enabled;
}

static int alloc_work(vibopt_objective *o)
{
    size_t ng1 = o->ng ? o->ng : 1, nv1 = o->nvars ? o->nvars : 1;
    o->x0 = calloc(nv1, sizeof(double));
    o->xs = calloc(nv1, sizeof(double));
    o->base = malloc((o->nm ? o->nm : 1) * sizeof *o->base);
    o->g = calloc(ng1, sizeof(double));
    o->g0 = calloc(ng1, sizeof(double));
    o->gp = calloc(ng1, sizeof(double));
    o->gm = calloc(ng1, sizeof(double));
    o->checks = calloc(o->nchecks ? o->nchecks : 1, sizeof *o->checks);
    o->phi_save = calloc(2 * o->n, sizeof(double));
    o->bands = calloc(o->nbands ? o->nbands : 1, sizeof *o->bands);
    o->nshock_ratio = 3 * o->nm * o->p->nshocks;
    o->shock_ratio = calloc(o->nshock_ratio ? o->nshock_ratio : 1, sizeof(double));
    o->shock_travel = calloc(o->nshock_ratio ? o->nshock_ratio : 1, sizeof(double));
    size_t nhp = 3 * o->nm * o->p->nharmonics, nh1 = o->p->nharmonics ? o->p->nharmonics : 1;
    o->hpeak = calloc(nhp ? nhp : 1, sizeof(double));
    o->tpeak = calloc(nh1, sizeof(double));
    o->tpeak_hz = calloc(nh1, sizeof(double));
    return o->x0 && o->xs && o->base && o->g && o->g0 && o->gp && o->gm && o->checks &&
           o->phi_save && o->bands && o->shock_ratio && o->shock_travel && o->hpeak &&
           o->tpeak && o->tpeak_hz;
}

/* The design's operating point (contract 6.2) for its modes, modes.operating_point
 * (contract 11.1): its equilibrium, warm-started from the last evaluation's, and the view
 * linearised there, on which the modes and the responses of that state run; the design
 * view itself without an operating point. The shocks, sweeps and events of other states
 * run on their own (design/objective_states.c). */
static vibopt_status linearise(vibopt_objective *o, char *msg)
{
    o->lin = o->view;
    if (!o->op)
        return VIBOPT_OK;
    vibopt_status st = vo_operating_run_at(o->op, o->view, vo_state_of(o->p, &o->p->modes_op),
                                           1, msg, VO_ERRMSG_MAX);
    if (st == VIBOPT_OK)
        o->lin = vo_operating_view(o->op);
    return st;
}

/* The modes of the view's design: at frequency-consistent storage rates when mounts have
 * dynamic rates (README 'Dynamic rates'). The message goes to o->errmsg. */
static vibopt_status objective_modes(vibopt_objective *o)
{
    vibopt_status st;
    if (o->mdyn) {
        if ((st = vo_modal_dyn_run(o->mdyn, o->modal, o->lin, o->sys)) != VIBOPT_OK)
            return VO_ERR(o, st, "%s", vo_modal_dyn_errmsg(o->mdyn));
        return VIBOPT_OK;
    }
    if ((st = vo_modal_run_fast(o->modal, o->sys)) != VIBOPT_OK)
        return VO_ERR(o, st, "%s", vibopt_modal_errmsg(o->modal));
    vo_modal_finish(o->modal, o->sys);
    return VIBOPT_OK;
}

/* The isolation term's reference: the rms ground force of the design as written, on the
 * same path an evaluation takes (so the term is exactly 1 there). A failure is kept and
 * reported by every evaluation. */
static void isolation_reference(vibopt_objective *o)
{
    const vo_term *iso = &o->p->design.terms[VIBOPT_TERM_ISOLATION];
    o->iso_ref = 0;
    o->iso_status = VIBOPT_OK;
    if (!iso->enabled)
        return;
    if (o->iso_harm == VO_NONE) {
        o->iso_status = vo_set_error(o->iso_msg, VIBOPT_EINPUT,
                                     "isolation: name the harmonic (the file has %zu)",
                                     o->p->nharmonics);
        return;
    }
    vo_objective_apply(o, o->x0);
    vo_ostates_new_design(o);
    vibopt_status st = linearise(o, o->iso_msg);
    if (st != VIBOPT_OK)
        ; /* the message names the operating point's load case */
    else if ((st = vibopt_system_run(o->sys, o->lin)) != VIBOPT_OK)
        vo_set_error(o->iso_msg, st, "assembly of the design as written failed");
    else if ((st = objective_modes(o)) != VIBOPT_OK)
        vo_set_error(o->iso_msg, st, "%s", o->errmsg);
    vo_ostates_main(o, st);
    vo_ostate *x = NULL;
    if (st == VIBOPT_OK && (st = vo_objective_harmonic_state(o, o->iso_harm, &x)) != VIBOPT_OK)
        vo_set_error(o->iso_msg, st, "%s", o->errmsg);
    if (st == VIBOPT_OK) {   /* at the harmonic's own state (contract 11.1) */
        st = vo_resp_ground_forces(x->resp, x->lin, x->sys, vibopt_modal_get(x->modal),
                                  o->iso_harm, &o->iso_ref, NULL);
        if (st != VIBOPT_OK)
            vo_set_error(o->iso_msg, st, "%s", vo_resp_errmsg(x->resp));
    }
    if (st == VIBOPT_OK && !(o->iso_ref > 0))
        st = vo_set_error(o->iso_msg, VIBOPT_EINPUT, "the design as written passes no force "
                                                     "to ground");
    o->iso_status = st;
}

/* The responses workspace of harmonic h's state. */
static vo_responses *harmonic_resp(const vibopt_objective *o, size_t h)
{
    size_t load = vo_state_of(o->p, &o->p->harmonics[h].op);
    for (size_t i = 0; i < o->nstates; i++)
        if (o->states[i].load == load)
            return i ? o->states[i].resp : o->responses;
    return NULL;
}

/* With robust: a plain objective on each of the sample's problems, the mounts' scatter as
 * its perturb hook, dividing the isolation term by the nominal design as written's. */
static int robust_create(vibopt_objective *o)
{
    if (!(o->robust = vo_robust_obj_create(o->p, o->ng, o->nchecks)))
        return 0;
    size_t n = vo_robust_obj_n(o->robust);
    if (!(o->samples = calloc(n, sizeof *o->samples)))
        return 0;
    for (size_t i = 0; i < n; i++) {
        vibopt_objective *s = vibopt_objective_create(vo_robust_obj_problem(o->robust, i));
        if (!(o->samples[i] = s))
            return 0;
        s->perturb = vo_robust_obj_point(o->robust, i);
        s->robust_sample = 1;
        s->iso_ref = o->iso_ref;
        s->iso_status = o->iso_status;
        memcpy(s->iso_msg, o->iso_msg, sizeof s->iso_msg);
    }
    return 1;
}

vibopt_objective *vibopt_objective_create(const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(p, NULL);
    if (!p->nbodies)
        return NULL;  /* an empty problem (never loaded): nothing to evaluate */
    vibopt_objective *o = calloc(1, sizeof *o);
    if (!o)
        return NULL;
    o->p = p;
    o->nvars = p->design.nvars;
    o->n = 6 * p->nbodies;
    o->nm = p->nmounts;
    plan_needs(o);
    o->nbands = vo_bands(p, NULL, 0); /* the bands constraint's size depends on it */
    vo_constraints_count(o, &o->ng, &o->nchecks);
    if (!alloc_work(o))
        goto fail;
    vo_bands(p, o->bands, o->nbands);
    memcpy(o->base, p->mounts, o->nm * sizeof *o->base);
    for (size_t i = 0; i < o->nvars; i++)
        o->x0[i] = p->design.vars[i].initial;
    o->view = vo_problem_view(p);
    o->lin = o->view;
    o->sys = o->view ? vibopt_system_create(o->view) : NULL;
    if (!o->sys || vibopt_system_run(o->sys, o->view) != VIBOPT_OK)
        goto fail;
    if ((p->operating_point != VO_NONE || vo_state_of(p, &p->modes_op) != VO_NONE) &&
        !(o->op = vo_operating_create(p)))
        goto fail;
    o->modal = vibopt_modal_create(o->sys);
    o->stat = vibopt_static_create(o->view);
    if (vo_problem_has_dynamic(p)) {
        o->mdyn = vo_modal_dyn_create(o->view, o->sys);
        /* with any shock, not only a shock term: the Monte Carlo's shock rows run on it */
        int shocks = p->nshocks > 0 || vo_objective_events_needed(p);
        o->shock_view = shocks ? vo_problem_view(p) : NULL;
        o->shock_sys = shocks ? vibopt_system_create(p) : NULL;
        if (!o->mdyn || (shocks && (!o->shock_view || !o->shock_sys)))
            goto fail;
    }
    o->responses = (o->need_shock || o->need_harm) ? vo_resp_create(p, o->need_shock, o->need_harm)
                                             : NULL;
    if (!o->modal || !o->stat || ((o->need_shock || o->need_harm) && !o->responses) ||
        !vo_objective_events_create(o) || !vo_ostates_create(o))
        goto fail;
    /* designs follow each other closely: each nonlinear load case starts from its last
     * equilibrium (a converged one takes no Newton step) */
    vo_static_set_warm(o->stat, 1);
    /* the shocks obey the design's laws (not the shock view's dynamic rates), from the
     * operating point when there is one */
    vo_resp_set_operating(o->responses, o->view, vo_objective_q_op(o));
    /* transmissibility first, then the ground forces of the same harmonic: one sweep (on
     * the workspace of the harmonic's state) */
    size_t th = p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY].harmonic;
    for (size_t h = 0; o->need_harm && p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY].enabled &&
                       h < p->nharmonics; h++)
        if ((th == VO_NONE || th == h) &&
            (h == o->iso_harm || vo_constraints_use_harmonic(&p->design, h)))
            vo_resp_share_sweep(harmonic_resp(o, h), h);
    isolation_reference(o);
    if (p->robust.present && p->tol.present && p->design.present && !robust_create(o))
        goto fail;
    o->res.g = o->g;
    o->res.ng = o->ng;
    o->res.checks = o->checks;
    o->res.nchecks = o->nchecks;
    return o;
fail:
    vibopt_objective_free(o);
    return NULL;
}

void vibopt_objective_free(vibopt_objective *o)
{
    if (!o)
        return;
    for (size_t i = 0; o->samples && i < vo_robust_obj_n(o->robust); i++)
        vibopt_objective_free(o->samples[i]);
    free(o->samples);
    vo_robust_obj_free(o->robust);
    vo_ostates_free(o);
    vo_resp_free(o->responses);
    vo_objective_events_free(o);
    vo_operating_free(o->op);
    vibopt_static_free(o->stat);
    vibopt_modal_free(o->modal);
    vo_modal_dyn_free(o->mdyn);
    vibopt_problem_free(o->shock_view);
    vibopt_system_free(o->shock_sys);
    vibopt_system_free(o->sys);
    vibopt_problem_free(o->view);
    free(o->x0);
    free(o->xs);
    free(o->base);
    free(o->g);
    free(o->g0);
    free(o->gp);
    free(o->gm);
    free(o->checks);
    free(o->phi_save);
    free(o->bands);
    free(o->shock_ratio);
    free(o->shock_travel);
    free(o->hpeak);
    free(o->tpeak);
    free(o->tpeak_hz);
    free(o);
}

size_t vibopt_objective_nvars(const vibopt_objective *o) { return o ? o->nvars : 0; }
size_t vibopt_objective_ng(const vibopt_objective *o) { return o ? o->ng : 0; }
const double *vibopt_objective_initial(const vibopt_objective *o) { return o ? o->x0 : NULL; }
const vibopt_objective_result *vibopt_objective_get(const vibopt_objective *o)
{
    return o ? &o->res : NULL;
}
const vibopt_problem *vibopt_objective_design(const vibopt_objective *o)
{
    return o ? o->view : NULL;
}
const char *vibopt_objective_errmsg(const vibopt_objective *o)
{
    return o ? o->errmsg : VO_NO_HANDLE;
}

/* The field of mount m that parameter par sets (NULL for stiffness.scale). */
static double *param_slot(vo_mount *m, vo_param par)
{
    if (par <= VO_PARAM_POS_Z)
        return &m->pos[par - VO_PARAM_POS_X];
    if (par <= VO_PARAM_ORI_C)
        return &m->orient[par - VO_PARAM_ORI_A];
    if (par <= VO_PARAM_K_W)
        return &m->k[par - VO_PARAM_K_U];
    return NULL;
}

void vo_objective_apply(vibopt_objective *o, const double *x)
{
    vo_mount *mt = o->view->mounts;
    memcpy(mt, o->base, o->nm * sizeof *mt);
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < o->nvars; i++) {
            const vo_variable *v = &o->p->design.vars[i];
            int is_scale = v->param == VO_PARAM_K_SCALE;
            if (is_scale != pass)
                continue;
            for (size_t j = 0; j < v->nmounts; j++) {
                vo_mount *m = &mt[v->mounts[j]];
                double *slot = param_slot(m, v->param);
                if (slot) {
                    *slot = v->signs[j] * x[i];
                } else { /* a factor on the stiffness as written: the sign does not apply */
                    for (int a = 0; a < 3; a++)
                        m->k[a] *= x[i];
                }
            }
        }
    if (o->perturb) /* a tolerance sample: production scatter on top of the design */
        vo_tol_perturb_mounts(mt, o->nm, o->perturb);
}

static void penalise(vibopt_objective *o, vibopt_status st)
{
    vibopt_objective_result *r = &o->res;
    r->status = st;
    r->objective = PENALTY_F;
    for (size_t i = 0; i < o->ng; i++)
        o->g[i] = PENALTY_G;
    for (size_t k = 0; k < o->nchecks; k++)
        o->checks[k].satisfied = 0;
    r->max_violation = o->ng ? PENALTY_G : 0;
    r->feasible = o->ng == 0;
}

/* Shock ratios of every shock the term or the constraint names, each at its own state
 * (the term: term_shock_deflection.c). */
static vibopt_status shock_terms(vibopt_objective *o)
{
    const vo_design *d = &o->p->design;
    vibopt_objective_result *r = &o->res;
    size_t ts = d->terms[VIBOPT_TERM_SHOCK_DEFLECTION].shock;
    int term_on = d->terms[VIBOPT_TERM_SHOCK_DEFLECTION].enabled;
    for (size_t s = 0; s < o->p->nshocks; s++) {
        int in_term = term_on && (ts == VO_NONE || ts == s);
        int in_cons = vo_constraints_use_shock(d, s);
        if (!in_term && !in_cons)
            continue;
        double *ratio = o->shock_ratio + 3 * o->nm * s;
        vibopt_status st = vo_objective_shock_at(o, s, ratio, o->shock_travel + 3 * o->nm * s);
        if (st != VIBOPT_OK)
            return st;
        for (size_t i = 0; i < 3 * o->nm; i++)
            r->shock_ratio = fmax(r->shock_ratio, ratio[i]);
    }
    return VIBOPT_OK;
}

/* Peak transmissibility and its frequency of each harmonic the term names, into o->tpeak
 * and o->tpeak_hz, each swept at its own state (a harmonic without a force has none: the
 * reader allows it only among others; the term: term_transmissibility.c). */
static vibopt_status transmissibility_sweeps(vibopt_objective *o)
{
    size_t th = o->p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY].harmonic;
    for (size_t h = 0; h < o->p->nharmonics; h++) {
        if (th != VO_NONE && th != h)
            continue;
        double peak, hz;
        vo_ostate *x;
        vibopt_status st = vo_objective_harmonic_state(o, h, &x);
        if (st != VIBOPT_OK)
            return st;
        st = vo_resp_transmissibility(x->resp, x->lin, x->sys, vibopt_modal_get(x->modal), h,
                                      &peak, &hz);
        if (st != VIBOPT_OK)
            return VO_ERR(o, st, "harmonic %s: %s", o->p->harmonics[h].name,
                          vo_resp_errmsg(x->resp));
        o->tpeak[h] = peak;
        o->tpeak_hz[h] = hz;
    }
    return VIBOPT_OK;
}

/* Ground forces of the harmonics the isolation term and the transmitted_force constraints
 * name, one sweep each at its own state: the term's rms into o->iso_rms (the term:
 * term_isolation.c); the states of the isolation_db constraints' harmonics are run too
 * (their constraint reads the mounts and modes there). */
static vibopt_status ground_force_terms(vibopt_objective *o)
{
    const vo_design *d = &o->p->design;
    int iso_on = d->terms[VIBOPT_TERM_ISOLATION].enabled;
    if (iso_on && o->iso_status != VIBOPT_OK)
        return vo_set_error(o->errmsg, o->iso_status, "isolation: %s", o->iso_msg);
    for (size_t h = 0; h < o->p->nharmonics; h++) {
        int iso = iso_on && h == o->iso_harm, cons = vo_constraints_use_harmonic(d, h);
        if (!iso && !cons)
            continue;
        double rms, *peak = cons ? o->hpeak + 3 * o->nm * h : NULL;
        vo_ostate *x;
        vibopt_status st = vo_objective_harmonic_state(o, h, &x);
        if (st != VIBOPT_OK)
            return st;
        st = vo_resp_ground_forces(x->resp, x->lin, x->sys, vibopt_modal_get(x->modal), h, &rms,
                                   peak);
        if (st != VIBOPT_OK)
            return VO_ERR(o, st, "harmonic %s: %s", o->p->harmonics[h].name,
                          vo_resp_errmsg(x->resp));
        if (iso)
            o->iso_rms = rms;
    }
    for (size_t i = 0; i < d->ncons; i++) {
        vo_ostate *x;
        const vo_constraint *c = &d->cons[i];
        vibopt_status st = VIBOPT_OK;
        if (c->kind == VIBOPT_CONS_ISOLATION_DB && c->has_min && c->harmonic < o->p->nharmonics)
            st = vo_objective_harmonic_state(o, c->harmonic, &x);
        if (st != VIBOPT_OK)
            return st;
    }
    return VIBOPT_OK;
}

static vibopt_status run_responses(vibopt_objective *o)
{
    vibopt_objective_result *r = &o->res;
    const vo_design *d = &o->p->design;
    r->shock_ratio = NAN;        /* none until a shock runs (fmax keeps the first value) */
    r->transmissibility_hz = NAN; /* none until a sweep has a peak */
    r->terms[VIBOPT_TERM_SHOCK_DEFLECTION] = 0;
    r->terms[VIBOPT_TERM_TRANSMISSIBILITY] = 0;
    r->terms[VIBOPT_TERM_ISOLATION] = 0;
    vibopt_status st = o->need_shock ? shock_terms(o) : VIBOPT_OK;
    if (st == VIBOPT_OK && o->need_harm && d->terms[VIBOPT_TERM_TRANSMISSIBILITY].enabled)
        st = transmissibility_sweeps(o);
    if (st == VIBOPT_OK)
        st = ground_force_terms(o);
    if (st == VIBOPT_OK && o->events)   /* each at its own state */
        st = vo_objective_events_run(o);
    return st;
}

/* Every term's value from the evaluation's analyses, by its file (the descriptor table,
 * design/term_impl.h); every term the problem allows is computed, enabled or not. */
static void term_values(vibopt_objective *o, const vibopt_modes *m)
{
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        o->res.terms[t] = vo_terms[t].impl->eval(o, m);
}

static void finish_result(vibopt_objective *o)
{
    vibopt_objective_result *r = &o->res;
    const vo_design *d = &o->p->design;
    vo_constraints_eval(o);
    r->objective = 0;
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        if (d->terms[t].enabled)
            r->objective += d->terms[t].weight * r->terms[t];
    double gmax = 0;
    for (size_t i = 0; i < o->ng; i++)
        gmax = fmax(gmax, o->g[i]);
    r->max_violation = gmax;
    r->feasible = gmax <= VIBOPT_FEASIBILITY_TOL;
    r->status = VIBOPT_OK;
}

/* One sample point of the robust objective: design x on it, into its row. */
typedef struct robust_ctx {
    vibopt_objective *o;
    const double *x;
} robust_ctx;

static vibopt_status robust_item(void *ctx, size_t i, int w, double *row, char *msg)
{
    const robust_ctx *c = ctx;
    vibopt_objective *s = c->o->samples[i];
    (void)w; /* each point has its own workspace: any worker may run it */
    /* the catalogue stage swaps parts into the nominal base: the sample follows */
    memcpy(s->base, c->o->base, s->nm * sizeof *s->base);
    vibopt_status st = vibopt_objective_run(s, c->x);
    if (st != VIBOPT_OK)
        return vo_set_error(msg, st, "tolerance sample %zu: %s", i + 1, s->errmsg);
    vo_robust_obj_row(c->o->robust, &s->res, row);
    return VIBOPT_OK;
}

/* The robust objective (README 'Robust design'): x on the whole sample, whose statistics
 * replace the nominal objective, g and checks. The points go over o->jobs threads; inside a
 * multistart's run they share its threads, taking those the other runs leave idle. The
 * statistics read the rows in sample order: the same for every schedule. */
static vibopt_status robust_run(vibopt_objective *o, const double *x)
{
    char msg[VO_ERRMSG_MAX] = "";
    robust_ctx c = {o, x};
    vo_exec ex = {o->jobs, NULL};
    vibopt_status st = vo_map(&ex, vo_robust_obj_n(o->robust), vo_robust_obj_width(o->robust),
                              robust_item, &c, vo_robust_obj_rows(o->robust), msg);
    if (st != VIBOPT_OK)
        return vo_set_error(o->errmsg, st, "%s", msg);
    vo_robust_obj_finish(o->robust, &o->p->robust, &o->res, o->g, o->checks);
    return VIBOPT_OK;
}

/* The system of the design: without shocks and harmonics the modes and statics need no
 * damping, and its assembly is a third of the stiffness's cost again; a Monte Carlo sample
 * (design/robust.c sets perturb on objectives of its own) reads the system's damping after
 * the run for its shocks. */
static vibopt_status assemble(vibopt_objective *o)
{
    if (o->need_shock || o->need_harm || o->events || (o->perturb && !o->robust_sample))
        return vibopt_system_run(o->sys, o->lin);
    return vo_system_run_stiffness(o->sys, o->lin);
}

vibopt_status vibopt_objective_run(vibopt_objective *o, const double *x)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(o, VIBOPT_EARG);
    VO_ARG_MSG(o, !x || vo_all_finite(x, o->nvars),
               "vibopt_objective_run: a design variable is not finite");
    vo_objective_apply(o, x ? x : o->x0);
    vo_ostates_new_design(o);
    o->nevals++;
    /* the operating point first: the modes and responses are linearised there, the
     * statics keep the full (nonlinear) design */
    vibopt_status st = linearise(o, o->errmsg);
    if (st != VIBOPT_OK)
        ; /* the message names the operating point's load case */
    else if ((st = assemble(o)) != VIBOPT_OK)
        VO_ERR(o, st, "assembly of the design failed");
    else
        st = objective_modes(o);
    vo_ostates_main(o, st);
    if (st == VIBOPT_OK) {
        if (o->need_static && (st = vibopt_static_run(o->stat, o->view, o->sys)) != VIBOPT_OK)
            VO_ERR(o, st, "%s", vibopt_static_errmsg(o->stat));
    }
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    if (st == VIBOPT_OK)
        st = run_responses(o);
    if (st != VIBOPT_OK) {
        penalise(o, st);
        return st;
    }
    term_values(o, m);
    finish_result(o);
    if (o->robust && (st = robust_run(o, x ? x : o->x0)) != VIBOPT_OK) {
        penalise(o, st);
        return st;
    }
    return VIBOPT_OK;
}

/* --- gradient ------------------------------------------------------------------------ */

/* Finite-difference step of variable i: small against its range (or its value). */
static double fd_step(const vo_variable *v, double x)
{
    double range = v->max - v->min;
    return range > 0 ? 1e-6 * range : 1e-7 * fmax(fabs(x), 1e-3);
}

/* phi^T K phi of a saved mode for the view's current mounts: sum over mounts of the
 * local stiffness times the local deflection squared (zero-length springs); into *er the
 * rotational rates' part, the rates times the local rotation difference squared (contract
 * 10.4: K holds them, turned by the mount's orientation), kept apart so that a variable
 * that leaves them alone differences them to exactly 0. */
static double mode_energy(const vibopt_objective *o, const double *phi, double *er)
{
    double e = 0;
    *er = 0;
    for (size_t j = 0; j < o->nm; j++) {
        const vo_mount *m = &o->view->mounts[j];
        double d[3], ke[3];
        const double *k = vo_attach_static_rates(m, ke);   /* an attachment's series rates */
        vo_mount_local(o->view, m, phi, d);
        e += k[0] * d[0] * d[0] + k[1] * d[1] * d[1] + k[2] * d[2] * d[2];
        if (m->rotational) {
            vo_mount_rot_local(o->view, m, phi, d);
            *er += m->kr[0] * d[0] * d[0] + m->kr[1] * d[1] * d[1] + m->kr[2] * d[2] * d[2];
        }
    }
    return e;
}

/* A mode counts as simple when its w^2 is apart from its neighbours' (else the eigenvalue
 * is not differentiable and the central difference stays). */
static int mode_simple(const vibopt_modes *m, size_t r)
{
    double tol = 1e-6 * fmax(fabs(m->omega2[r]), 1e-9);
    return (r == 0 || m->omega2[r] - m->omega2[r - 1] > tol) &&
           (r + 1 == m->n || m->omega2[r + 1] - m->omega2[r] > tol);
}

/* d(w_r^2)/dx_j = phi_r^T dK/dx_j phi_r for the view's mode r (saved in phi), by a central
 * difference of the mount energies: exact for positions and stiffnesses, on which K is
 * quadratic or linear, and O(h^2) for orientations (and for the rate of a mount with an
 * attachment, whose series rate is not linear in it). */
static double eigen_sensitivity(vibopt_objective *o, const double *x, size_t j, const double *phi)
{
    double h = fd_step(&o->p->design.vars[j], x[j]);
    memcpy(o->xs, x, o->nvars * sizeof(double));
    o->xs[j] = x[j] + h;
    vo_objective_apply(o, o->xs);
    double rp, rm, ep = mode_energy(o, phi, &rp);
    o->xs[j] = x[j] - h;
    vo_objective_apply(o, o->xs);
    double em = mode_energy(o, phi, &rm);
    return ((ep - em) + (rp - rm)) / (2 * h);
}

/* The rows of one frequency constraint, from row on; returns the next row. */
static size_t frequency_constraint_rows(vibopt_objective *o, const vo_constraint *c,
                                        const double *x, const int *free, double *dg,
                                        size_t row)
{
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    for (int side = 0; side < 2; side++) {
        int on = side == 0 ? c->has_min : c->has_max;
        if (!on)
            continue;
        size_t r = side == 0 ? 0 : m->n - 1;
        double lim = side == 0 ? c->min : c->max, f = m->freq_hz[r];
        double scale = (side == 0 ? -1.0 : 1.0) / (lim > 0 ? lim : 1.0);
        if (mode_simple(m, r) && f > 0) {
            /* apply() below leaves the modes alone, but keep phi apart from the view */
            double *phi = o->phi_save + (size_t)side * o->n;
            memcpy(phi, m->phi + r * o->n, o->n * sizeof(double));
            for (size_t j = 0; j < o->nvars; j++)
                if (!free || free[j])
                    dg[row * o->nvars + j] =
                        scale * eigen_sensitivity(o, x, j, phi) / (8 * VO_PI * VO_PI * f);
        }
        row++;
    }
    return row;
}

/* Rows of the frequency constraints (the first g entries): df_r/dp = d(w^2)/dp / (8 pi^2 f_r),
 * replacing the central differences where the mode is simple. */
static void frequency_rows(vibopt_objective *o, const double *x, const int *free, double *dg)
{
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    size_t row = 0;
    /* with dynamic rates a mode's frequency moves its own rates: the differences stay */
    if (!dg || m->n == 0 || o->mdyn)
        return;
    /* the frequency constraints come first in g (kind order, model/design.c) */
    for (size_t i = 0; i < o->p->design.ncons; i++) {
        const vo_constraint *c = &o->p->design.cons[i];
        if (c->kind == VIBOPT_CONS_FREQUENCY)
            row = frequency_constraint_rows(o, c, x, free, dg, row);
    }
}

/* Central (or, for a stiffness near zero, forward) difference of variable j. */
static vibopt_status fd_column(vibopt_objective *o, const double *x, size_t j, double f0,
                               double *df, double *dg)
{
    const vo_variable *v = &o->p->design.vars[j];
    double h = fd_step(v, x[j]);
    int forward = v->param >= VO_PARAM_K_U && x[j] - h <= 0;
    memcpy(o->xs, x, o->nvars * sizeof(double));
    o->xs[j] = x[j] + h;
    vibopt_status st = vibopt_objective_run(o, o->xs);
    double fp = o->res.objective, fm = f0;
    memcpy(o->gp, o->g, o->ng * sizeof(double));
    if (!forward) {
        o->xs[j] = x[j] - h;
        if (st == VIBOPT_OK)
            st = vibopt_objective_run(o, o->xs);
        fm = o->res.objective;
        memcpy(o->gm, o->g, o->ng * sizeof(double));
    } else {
        memcpy(o->gm, o->g0, o->ng * sizeof(double));
    }
    if (st != VIBOPT_OK)
        return st;
    double den = forward ? h : 2 * h;
    if (df)
        df[j] = (fp - fm) / den;
    for (size_t i = 0; dg && i < o->ng; i++)
        dg[i * o->nvars + j] = (o->gp[i] - o->gm[i]) / den;
    return VIBOPT_OK;
}

vibopt_status vibopt_objective_gradient(vibopt_objective *o, const double *x, const int *free,
                                        double *df, double *dg)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(o, VIBOPT_EARG);
    VO_ARG_MSG(o, x && vo_all_finite(x, o->nvars),
               "vibopt_objective_gradient: no design (NULL) or a variable not finite");
    size_t nv = o->nvars;
    if (df)
        memset(df, 0, nv * sizeof(double));
    if (dg)
        memset(dg, 0, o->ng * nv * sizeof(double));
    vibopt_status st = vibopt_objective_run(o, x);
    if (st != VIBOPT_OK)
        return st;
    double f0 = o->res.objective;
    memcpy(o->g0, o->g, o->ng * sizeof(double));
    for (size_t j = 0; j < nv && st == VIBOPT_OK; j++)
        if (!free || free[j])
            st = fd_column(o, x, j, f0, df, dg);
    /* back to x: the modes there are what the frequency rows differentiate */
    vibopt_status st2 = vibopt_objective_run(o, x);
    if (st != VIBOPT_OK || st2 != VIBOPT_OK)
        return st != VIBOPT_OK ? st : st2;
    /* the analytic rows differentiate K of the design's rates; about an operating point K
     * also moves with the equilibrium, and with robust: the rows would be the nominal
     * design's, not the sample's: the central differences stay there */
    if (!vo_objective_q_op(o) && !o->robust)
        frequency_rows(o, x, free, dg);
    vo_objective_apply(o, x);
    return VIBOPT_OK;
}

void vibopt_objective_set_jobs(vibopt_objective *o, int jobs)
{
    VO_ARG_VOID(o);
    o->jobs = jobs > 1 ? jobs : 1;
}

void vo_objective_forget(vibopt_objective *o)
{
    vo_static_forget(o->stat);
    if (o->op)
        vo_operating_forget(o->op);
    vo_ostates_forget(o);
    for (size_t i = 0; o->samples && i < vo_robust_obj_n(o->robust); i++)
        vo_objective_forget(o->samples[i]);
}
