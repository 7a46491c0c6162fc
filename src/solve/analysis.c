/* solve/analysis.c: runs every analysis of a design: assemble -> modal -> static -> dynamics. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "solve/analysis_impl.h"
#include "solve/harmonic_impl.h"
#include "solve/shock_impl.h"
#include "solve/modal_dynamic.h"
#include "solve/assemble_impl.h"
#include "solve/event.h"
#include "core/blas.h"

/* Slot i's workspaces: a system assembled from p (M is fixed by the bodies, so each
 * modal plan, the Cholesky of M, is made once here), its modes and, when a shock starts
 * from its state, a shock workspace (the analysis' own for the top-level state). */
static int slot_create(vibopt_analysis *a, const vibopt_problem *p, size_t i)
{
    vo_slot *sl = &a->slots[i];
    sl->load = vo_states_at(a->states, i)->load;
    for (size_t k = 0; k < p->nshocks; k++)
        sl->nshocks += vo_states_index(a->states, vo_state_of(p, &p->shocks[k].op)) == i;
    for (size_t k = 0; k < p->nharmonics; k++)
        sl->nharmonics += vo_states_index(a->states, vo_state_of(p, &p->harmonics[k].op)) == i;
    for (size_t k = 0; k < p->nevents; k++)
        sl->nevents += vo_states_index(a->states, p->events[k].op) == i;
    sl->sys = vibopt_system_create(p);
    if (!sl->sys || vibopt_system_run(sl->sys, p) != VIBOPT_OK)
        return 0;
    if (!(sl->modal = vibopt_modal_create(sl->sys)))
        return 0;
    if (i == a->top)
        sl->shock = a->shock;
    else if (sl->nshocks && !(sl->shock = vibopt_shock_create(p)))
        return 0;
    if (vo_problem_has_dynamic(p)) {
        sl->mdyn = vo_modal_dyn_create(p, sl->sys);
        sl->shock_view = vo_problem_view(p);
        sl->shock_sys = vibopt_system_create(p);
        if (!sl->mdyn || !sl->shock_view || !sl->shock_sys)
            return 0;
    }
    return 1;
}

static void slot_free(vibopt_analysis *a, vo_slot *sl)
{
    vibopt_system_free(sl->sys);
    vibopt_modal_free(sl->modal);
    if (sl->shock != a->shock)
        vibopt_shock_free(sl->shock);
    vo_modal_dyn_free(sl->mdyn);
    vibopt_problem_free(sl->shock_view);
    vibopt_system_free(sl->shock_sys);
}

/* Each shock runs on the workspace of its own state's slot (contract 11.1). */
static int make_routes(vibopt_analysis *a, const vibopt_problem *p)
{
    a->route = calloc(p->nshocks ? p->nshocks : 1, sizeof *a->route);
    if (!a->route)
        return 0;
    for (size_t k = 0; k < p->nshocks; k++) {
        vibopt_shock *w = a->slots[vo_states_index(a->states,
                                                   vo_state_of(p, &p->shocks[k].op))].shock;
        a->route[k] = w != a->shock ? w : NULL;
    }
    vo_shock_set_route(a->shock, a->route);
    return 1;
}

vibopt_analysis *vibopt_analysis_create(const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(p, NULL);
    if (!p->nbodies)
        return NULL;  /* an empty problem (never loaded): nothing to analyse */
    vibopt_analysis *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    a->p = a->lin = p;
    a->select = VIBOPT_ANALYSIS_ALL;
    a->stat = vibopt_static_create(p);
    a->centres = calloc(p->nbodies ? p->nbodies : 1, sizeof *a->centres);
    a->shock = vibopt_shock_create(p);
    a->harm = vibopt_harmonic_create(p);
    a->states = vo_states_create(p);
    if (!a->stat || !a->centres || !a->shock || !a->harm || !a->states)
        goto fail;
    for (size_t e = 0; e < p->nevents; e++)   /* each event at its own state (11.1) */
        if (vo_states_add(a->states, p, p->events[e].op) != VIBOPT_OK)
            goto fail;
    if (p->nevents && !(a->events = vo_events_create(p)))
        goto fail;
    a->nslots = vo_states_count(a->states);
    a->top = vo_states_index(a->states, p->operating_point);
    a->slots = calloc(a->nslots, sizeof *a->slots);
    if (!a->slots)
        goto fail;
    for (size_t i = 0; i < a->nslots; i++)
        if (!slot_create(a, p, i))
            goto fail;
    if (!make_routes(a, p))
        goto fail;
    a->sys = a->slots[0].sys;
    a->modal = a->slots[0].modal;
    return a;
fail:
    vibopt_analysis_free(a);
    return NULL;
}

void vibopt_analysis_free(vibopt_analysis *a)
{
    if (!a)
        return;
    for (size_t i = 0; a->slots && i < a->nslots; i++)
        slot_free(a, &a->slots[i]);
    free(a->slots);
    free(a->route);
    vo_states_free(a->states);
    vibopt_static_free(a->stat);
    vibopt_shock_free(a->shock);
    vibopt_harmonic_free(a->harm);
    vo_events_free(a->events);
    free(a->centres);
    free(a);
}

static void run_stiffness_centres(vibopt_analysis *a, const vibopt_problem *p)
{
    for (size_t b = 0; b < p->nbodies; b++) {
        vibopt_stiffness_centre *c = &a->centres[b];
        c->ok = vibopt_center_of_stiffness(p, b, c->position) == VIBOPT_OK;
        double d2 = 0;
        for (int i = 0; i < 3; i++) {
            if (!c->ok)
                c->position[i] = NAN;
            double d = c->position[i] - p->bodies[b].cog[i];
            d2 += d * d;
        }
        c->distance = sqrt(d2);
    }
}

static void warn(vibopt_analysis *a, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warn(vibopt_analysis *a, const char *fmt, ...)
{
    if (a->nwarnings >= VO_MAX_WARNINGS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a->warnings[a->nwarnings++], sizeof a->warnings[0], fmt, ap);
    va_end(ap);
}

/* A mode far softer than anything a mount holds means a DOF that is barely restrained: the
 * numbers are still computed, but an engineer should know which DOF it is. */
static void check_soft_modes(vibopt_analysis *a, const vibopt_problem *p)
{
    const vibopt_modes *r = vibopt_modal_get(a->modal);
    if (r->n == 0)
        return;
    double top = r->omega2[r->n - 1];
    for (size_t m = 0; m < r->n; m++) {
        /* below 0.05 Hz, or 1e-6 of the stiffest mode's frequency (where rounding of the
         * stiff part starts to show); a stiffness ratio of 1e9 alone is not a warning */
        if (r->omega2[m] > 1e-12 * top && r->freq_hz[m] >= 0.05)
            break;
        char lab[160];
        vo_dof_label(p, r->dominant[m], lab, sizeof lab);
        warn(a, "mode %zu (%.4g Hz) is nearly unrestrained, mostly in %s (%.0f%% of its energy)",
             m + 1, r->freq_hz[m], lab, 100 * r->decoupling[m]);
    }
}

/* A time history holds at most 20000 steps of t_end: a finer step was raised, which the
 * engineer who wrote it should hear (the peaks do not depend on it). */
static void check_step(vibopt_analysis *a, const vibopt_problem *p, size_t i)
{
    const vo_shock *sh = &p->shocks[i];
    const vibopt_shock_result *r = vibopt_shock_get(a->shock, i);
    if (sh->dt > 0 && r && r->dt_output > sh->dt)
        warn(a, "%s:%d:%d: shocks[%zu].step: %.4g s is finer than t_end / 20000 (t_end %.4g s); "
             "the time history is written every %.4g s", p->file ? p->file : "problem",
             sh->loc.line, sh->loc.col, i, sh->dt, r->t_end, r->dt_output);
}

/* With dynamic rates the shocks run on a view of p: each axis at its storage rate at the
 * lowest natural frequency f1 of their state, its loss turned into viscous damping
 * (contract 6.4). */
static vibopt_status shock_problem(vibopt_analysis *a, vo_slot *sl, const vibopt_problem **p,
                                   const vibopt_system **s)
{
    if (!sl->mdyn)
        return VIBOPT_OK;
    const vibopt_modes *r = vibopt_modal_get(sl->modal);
    double f1 = r->n ? r->freq_hz[0] : 0;
    if (!(f1 > 0))
        return VO_ERR(a, VIBOPT_ENUMERIC, "shock with dynamic rates: the lowest natural "
                                          "frequency is %g Hz (a free body has no f1)", f1);
    /* the design analysed may be another view of the same model: follow it */
    vo_mount *own = sl->shock_view->mounts;
    *sl->shock_view = **p;
    sl->shock_view->is_view = 1;
    sl->shock_view->mounts = own;
    memcpy(own, (*p)->mounts, (*p)->nmounts * sizeof *own);
    vo_dyn_shock_rates(sl->shock_view->mounts, (*p)->nmounts, f1);
    vibopt_status st = vibopt_system_run(sl->shock_sys, sl->shock_view);
    if (st != VIBOPT_OK)
        return VO_ERR(a, st, "shock with dynamic rates: assembly failed");
    *p = sl->shock_view;
    *s = sl->shock_sys;
    return VIBOPT_OK;
}

/* The shocks of slot i: planned on its state's system, each from its equilibrium. */
static vibopt_status run_slot_shocks(vibopt_analysis *a, size_t i)
{
    vo_slot *sl = &a->slots[i];
    const vibopt_problem *p = sl->lin, *full = a->p;
    const vibopt_system *sys = sl->sys;
    vibopt_status st;
    /* the shocks obey the full problem's laws, from the operating point (contract 6.3);
     * travel and forces are then those of the total deflection (mounts.csv's tangents too).
     * With dynamic rates also without one: the shock view's rates are the dynamic ones, and
     * its curves must not be scaled by them (the increment is (Re g - 1) k_t d, contract
     * part three) */
    if (sl->q || sl->mdyn)
        vo_shock_set_operating(sl->shock, full, sl->q);
    if (!sl->nshocks)
        return VIBOPT_OK;
    if ((st = shock_problem(a, sl, &p, &sys)) != VIBOPT_OK)
        return st;
    if ((st = vibopt_shock_plan(sl->shock, p, sys)) != VIBOPT_OK)
        return VO_ERR(a, st, "shock analysis: %s", vibopt_shock_errmsg(sl->shock));
    for (size_t k = 0; k < p->nshocks; k++) {
        if (vo_states_index(a->states, vo_state_of(full, &full->shocks[k].op)) != i)
            continue;
        if ((st = vibopt_shock_run(sl->shock, p, k)) != VIBOPT_OK)
            return VO_ERR(a, st, "shock '%s': %s", p->shocks[k].name,
                          vibopt_shock_errmsg(sl->shock));
        check_step(a, p, k);
    }
    return VIBOPT_OK;
}

/* Drive events (contract 11.2), each on the system linearised at its own operating point
 * (the shocks' rule for dynamic rates at that state's f1, contract 11.1), from its own
 * start equilibrium. */
static vibopt_status run_events(vibopt_analysis *a)
{
    if (!(a->valid & VIBOPT_ANALYSIS_STATIC))
        return VO_ERR(a, VIBOPT_EARG, "drive events need the static analysis (their start)");
    for (size_t i = 0; i < a->nslots; i++) {
        vo_slot *sl = &a->slots[i];
        const vibopt_problem *lin = sl->lin, *p = lin;
        const vibopt_system *sys = sl->sys;
        vibopt_status st;
        if (!sl->nevents)
            continue;
        if ((st = shock_problem(a, sl, &p, &sys)) != VIBOPT_OK)
            return st;
        if ((st = vo_events_run(a->events, a->p, sl->load, lin, p, sys, a->stat,
                                a->errmsg)) != VIBOPT_OK)
            return st;
    }
    return VIBOPT_OK;
}

static vibopt_status run_shocks(vibopt_analysis *a)
{
    vibopt_status st;
    /* the analysis' own workspace holds the top-level state (mounts.csv's tangents) even
     * where every shock starts from another */
    if (a->slots[a->top].shock == a->shock && (st = run_slot_shocks(a, a->top)) != VIBOPT_OK)
        return st;
    for (size_t i = 0; i < a->nslots; i++)
        if (i != a->top && a->slots[i].nshocks && (st = run_slot_shocks(a, i)) != VIBOPT_OK)
            return st;
    if (a->events && (st = run_events(a)) != VIBOPT_OK)
        return st;
    a->valid |= VIBOPT_ANALYSIS_SHOCK;
    return VIBOPT_OK;
}

static vibopt_status run_harmonics(vibopt_analysis *a)
{
    vibopt_status st;
    const vibopt_problem *p = a->p;
    for (size_t i = 0; i < p->nharmonics; i++) {
        /* each sweep at its own state's system, with the natural frequencies of that
         * state's (frequency-consistent) modes on its grid */
        const vo_slot *sl = &a->slots[vo_states_index(a->states,
                                                      vo_state_of(p, &p->harmonics[i].op))];
        const double *nat = vibopt_modal_get(sl->modal)->freq_hz;
        if ((st = vo_harmonic_run_nat(a->harm, sl->lin, sl->sys, i, nat)) != VIBOPT_OK)
            return VO_ERR(a, st, "harmonic '%s': %s", p->harmonics[i].name,
                          vibopt_harmonic_errmsg(a->harm));
    }
    a->valid |= VIBOPT_ANALYSIS_HARMONIC;
    return VIBOPT_OK;
}

static vibopt_status run_responses(vibopt_analysis *a)
{
    vibopt_status st = VIBOPT_OK;
    if (a->select & VIBOPT_ANALYSIS_SHOCK)
        st = run_shocks(a);
    if (st == VIBOPT_OK && (a->select & VIBOPT_ANALYSIS_HARMONIC))
        st = run_harmonics(a);
    return st;
}

/* ---- operating point at a kink (contract part three) ---------------------------------- */

#define KINK_TRAVEL 0.01   /* within 1 % of the axis' travel on that side ... */
#define KINK_MIN 1e-4      /* ... or 0.1 mm, whichever is larger */

/* Knot j of law L (0-based; the snubber's two gaps, a table's interior points): its
 * position *x and the rates below (*lo) and above (*hi) it, N/m at the axis' rate k (a
 * table's forces scale by k / k_ref). Returns 0 when L has no knot j. A table's end points
 * are no knots: its end segments are extended. */
static int law_knot(const vo_law *L, double k, size_t j, double *x, double *lo, double *hi)
{
    double s = L->k_ref > 0 ? k / L->k_ref : 1.0;
    if (L->kind == VO_LAW_SNUBBER) {
        if (j > 1)
            return 0;
        double out = k + s * L->rate;
        *x = j == 0 ? L->gap_lo : L->gap_hi;
        *lo = j == 0 ? out : k;
        *hi = j == 0 ? k : out;
        return 1;
    }
    if (L->kind != VO_LAW_TABLE || j + 2 >= L->npts)
        return 0;
    size_t i = j + 1;
    *x = L->d[i];
    *lo = s * (L->f[i] - L->f[i - 1]) / (L->d[i] - L->d[i - 1]);
    *hi = s * (L->f[i + 1] - L->f[i]) / (L->d[i + 1] - L->d[i]);
    return 1;
}

/* The window around a knot: 1 % of the travel on the side of d, at least 0.1 mm. */
static double kink_window(const vo_mount *m, int a, double d)
{
    double t = d < 0 ? -m->limits.lo[a] : m->limits.hi[a];
    return m->has_travel && isfinite(t) && t > 0 ? fmax(KINK_TRAVEL * t, KINK_MIN) : KINK_MIN;
}

/* Warn for every curved axis whose deflection at state x lies within the window of a
 * knot: its tangent rate there (which the modes and responses use) is one side's, and a
 * vibration of that size already sees the other's. */
static void check_kinks(vibopt_analysis *a, const vibopt_problem *p, const vo_state *x)
{
    const double *q = x->q;
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double d[3];
        if (!m->nonlinear)
            continue;
        vo_mount_local(p, m, q, d);
        for (int ax = 0; ax < 3; ax++)   /* the mount's own share of an attachment's pair */
            vo_attach_force(m, ax, d[ax], NULL, &d[ax]);
        for (int ax = 0; ax < 3; ax++) {
            double kx, lo, hi, w = kink_window(m, ax, d[ax]);
            for (size_t j = 0; law_knot(&m->law[ax], m->k[ax], j, &kx, &lo, &hi); j++)
                if (lo != hi && fabs(d[ax] - kx) <= w)
                    warn(a, "operating point '%s': mount %s axis %c sits %.3g mm from the "
                         "%s at %.4g mm, where the tangent rate is %.4g N/mm below and "
                         "%.4g N/mm above; the modes and responses use %.4g N/mm",
                         p->loads[x->load].name, m->name, "uvw"[ax],
                         1e3 * fabs(d[ax] - kx), m->law[ax].kind == VO_LAW_SNUBBER
                         ? "snubber gap" : "curve's knot", 1e3 * kx, 1e-3 * lo, 1e-3 * hi,
                         1e-3 * x->view->mounts[i].k[ax]);
        }
    }
}

/* Every operating state's equilibrium of p (statics keep the full problem) and each used
 * slot's system linearised there, on which the other analyses run (contract 11.1). */
static vibopt_status run_states(vibopt_analysis *a, const vibopt_problem *p)
{
    char msg[VO_ERRMSG_MAX];
    vibopt_status st = vo_states_run(a->states, p, 0, msg, sizeof msg);
    if (st != VIBOPT_OK)
        return VO_ERR(a, st, "%s", msg);
    for (size_t i = 0; i < a->nslots; i++) {
        const vo_state *x = vo_states_at(a->states, i);
        vo_slot *sl = &a->slots[i];
        sl->lin = x->view;
        sl->q = x->q;
        if (x->load == VO_NONE)
            continue;   /* the system of p as written: assembled already (slot 0) */
        check_kinks(a, p, x);
        if ((st = vibopt_system_run(sl->sys, sl->lin)) != VIBOPT_OK)
            return VO_ERR(a, st, "assembly at the operating point failed");
    }
    return VIBOPT_OK;
}

/* Slot i's modes (frequency-consistent with dynamic rates): k*(f) = k_t g(f), k_t the
 * tangent rates of the system just assembled from its view (contract part three). */
static vibopt_status slot_modes(vibopt_analysis *a, size_t i)
{
    vo_slot *sl = &a->slots[i];
    vibopt_status st;
    if (sl->mdyn) {
        if ((st = vo_modal_dyn_run(sl->mdyn, sl->modal, sl->lin, sl->sys)) != VIBOPT_OK)
            return VO_ERR(a, st, "%s", vo_modal_dyn_errmsg(sl->mdyn));
    } else if ((st = vibopt_modal_run(sl->modal, sl->sys)) != VIBOPT_OK)
        return VO_ERR(a, st, "%s", vibopt_modal_errmsg(sl->modal));
    return VIBOPT_OK;
}

/* 1 when slot i's modes are needed: the modes' own, and those of a state that a selected
 * shock, event or harmonic runs at. */
static int slot_needs_modes(const vibopt_analysis *a, size_t i)
{
    const vo_slot *sl = &a->slots[i];
    return i == 0 || ((sl->nshocks || sl->nevents) && (a->select & VIBOPT_ANALYSIS_SHOCK)) ||
           (sl->nharmonics && (a->select & VIBOPT_ANALYSIS_HARMONIC));
}

vibopt_status vibopt_analysis_run(vibopt_analysis *a, const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(a, VIBOPT_EARG);
    VO_ARG_MSG(a, p, "vibopt_analysis_run: no problem (NULL)");
    vibopt_status st;
    a->p = a->lin = p;
    a->nwarnings = 0;
    a->valid = 0;
    a->has_tra = 0;
    if ((st = vibopt_system_run(a->sys, p)) != VIBOPT_OK)
        return VO_ERR(a, st, "assembly failed");
    /* static first: a singular K names its free DOFs, which is the useful message */
    if (a->select & VIBOPT_ANALYSIS_STATIC) {
        st = vibopt_static_run(a->stat, p, a->sys);
        a->static_ok = st == VIBOPT_OK;
        if (st != VIBOPT_OK)
            return VO_ERR(a, st, "%s", vibopt_static_errmsg(a->stat));
        a->valid |= VIBOPT_ANALYSIS_STATIC;
    }
    for (size_t i = 1; i < a->nslots; i++)   /* slot 0's is a->sys, assembled above */
        if ((st = vibopt_system_run(a->slots[i].sys, p)) != VIBOPT_OK)
            return VO_ERR(a, st, "assembly failed");
    if ((st = run_states(a, p)) != VIBOPT_OK)
        return st;
    const vibopt_problem *lp = a->lin = a->slots[0].lin;
    if (a->select & ~(unsigned)VIBOPT_ANALYSIS_STATIC) {
        for (size_t i = 0; i < a->nslots; i++)
            if (slot_needs_modes(a, i) && (st = slot_modes(a, i)) != VIBOPT_OK)
                return st;
        a->valid |= VIBOPT_ANALYSIS_MODES;
        check_soft_modes(a, lp);
    }
    run_stiffness_centres(a, lp);
    a->has_tra = lp->engine.present && (a->valid & VIBOPT_ANALYSIS_MODES) &&
                 vibopt_tra_compute(lp, lp->engine.body,
                                                         vibopt_modal_get(a->modal),
                                                         &a->tra) == VIBOPT_OK;
    return run_responses(a);
}

const vibopt_system *vibopt_analysis_system(const vibopt_analysis *a) { return a ? a->sys : NULL; }
const vibopt_modes *vibopt_analysis_modes(const vibopt_analysis *a)
{
    VO_ARG(a, NULL);
    return vibopt_modal_get(a->modal);
}
const vibopt_static *vibopt_analysis_static(const vibopt_analysis *a) { return a ? a->stat : NULL; }
const vibopt_stiffness_centre *vibopt_analysis_stiffness_centre(const vibopt_analysis *a, size_t body)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(a, NULL);
    return body < a->p->nbodies ? &a->centres[body] : NULL;
}
const char *vibopt_analysis_errmsg(const vibopt_analysis *a)
{
    return a ? a->errmsg : VO_NO_HANDLE;
}
const vibopt_tra *vibopt_analysis_tra(const vibopt_analysis *a)
{
    VO_ARG(a, NULL);
    return a->has_tra ? &a->tra : NULL;
}

size_t vibopt_analysis_warning_count(const vibopt_analysis *a) { return a ? a->nwarnings : 0; }
const char *vibopt_analysis_warning(const vibopt_analysis *a, size_t i)
{
    VO_ARG(a, NULL);
    return i < a->nwarnings ? a->warnings[i] : NULL;
}
const vibopt_shock *vibopt_analysis_shock(const vibopt_analysis *a) { return a ? a->shock : NULL; }
const vibopt_harmonic *vibopt_analysis_harmonic(const vibopt_analysis *a)
{
    return a ? a->harm : NULL;
}

vibopt_status vibopt_analysis_select(vibopt_analysis *a, unsigned analyses)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(a, VIBOPT_EARG);
    if (analyses & ~(unsigned)VIBOPT_ANALYSIS_ALL)
        return VO_ERR(a, VIBOPT_EARG, "vibopt_analysis_select: unknown analysis bits 0x%x",
                      analyses & ~(unsigned)VIBOPT_ANALYSIS_ALL);
    if (analyses == 0)
        analyses = VIBOPT_ANALYSIS_ALL;
    /* shocks are integrated and sweeps gridded on the modes */
    if (analyses & (VIBOPT_ANALYSIS_SHOCK | VIBOPT_ANALYSIS_HARMONIC))
        analyses |= VIBOPT_ANALYSIS_MODES;
    /* drive events run with the shocks, from their start load cases' equilibria */
    if ((analyses & VIBOPT_ANALYSIS_SHOCK) && a->events)
        analyses |= VIBOPT_ANALYSIS_STATIC;
    a->select = analyses;
    return VIBOPT_OK;
}

unsigned vibopt_analysis_valid(const vibopt_analysis *a) { return a ? a->valid : 0; }
