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

vibopt_analysis *vibopt_analysis_create(const vibopt_problem *p)
{
    VO_ARG(p, NULL);
    vibopt_analysis *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    a->p = a->lin = p;
    a->select = VIBOPT_ANALYSIS_ALL;
    a->sys = vibopt_system_create(p);
    a->stat = vibopt_static_create(p);
    a->centres = calloc(p->nbodies ? p->nbodies : 1, sizeof *a->centres);
    a->shock = vibopt_shock_create(p);
    a->harm = vibopt_harmonic_create(p);
    if (!a->sys || !a->stat || !a->centres || !a->shock || !a->harm)
        goto fail;
    if (p->nevents && !(a->events = vo_events_create(p)))
        goto fail;
    if (p->operating_point != VO_NONE && !(a->op = vo_operating_create(p)))
        goto fail;
    /* M is fixed by the bodies, so the modal plan (Cholesky of M) is made once here */
    if (vibopt_system_run(a->sys, p) != VIBOPT_OK)
        goto fail;
    a->modal = vibopt_modal_create(a->sys);
    if (!a->modal)
        goto fail;
    if (vo_problem_has_dynamic(p)) {
        a->mdyn = vo_modal_dyn_create(p, a->sys);
        a->shock_view = vo_problem_view(p);
        a->shock_sys = vibopt_system_create(p);
        if (!a->mdyn || !a->shock_view || !a->shock_sys)
            goto fail;
    }
    return a;
fail:
    vibopt_analysis_free(a);
    return NULL;
}

void vibopt_analysis_free(vibopt_analysis *a)
{
    if (!a)
        return;
    vibopt_system_free(a->sys);
    vibopt_modal_free(a->modal);
    vibopt_static_free(a->stat);
    vibopt_shock_free(a->shock);
    vibopt_harmonic_free(a->harm);
    vo_operating_free(a->op);
    vo_modal_dyn_free(a->mdyn);
    vibopt_problem_free(a->shock_view);
    vibopt_system_free(a->shock_sys);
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
 * lowest natural frequency f1, its loss turned into viscous damping (contract 6.4). */
static vibopt_status shock_problem(vibopt_analysis *a, const vibopt_problem **p,
                                   const vibopt_system **s)
{
    if (!a->mdyn)
        return VIBOPT_OK;
    const vibopt_modes *r = vibopt_modal_get(a->modal);
    double f1 = r->n ? r->freq_hz[0] : 0;
    if (!(f1 > 0))
        return VO_ERR(a, VIBOPT_ENUMERIC, "shock with dynamic rates: the lowest natural "
                                          "frequency is %g Hz (a free body has no f1)", f1);
    /* the design analysed may be another view of the same model: follow it */
    vo_mount *own = a->shock_view->mounts;
    *a->shock_view = **p;
    a->shock_view->is_view = 1;
    a->shock_view->mounts = own;
    memcpy(own, (*p)->mounts, (*p)->nmounts * sizeof *own);
    vo_dyn_shock_rates(a->shock_view->mounts, (*p)->nmounts, f1);
    vibopt_status st = vibopt_system_run(a->shock_sys, a->shock_view);
    if (st != VIBOPT_OK)
        return VO_ERR(a, st, "shock with dynamic rates: assembly failed");
    *p = a->shock_view;
    *s = a->shock_sys;
    return VIBOPT_OK;
}

static vibopt_status run_shocks(vibopt_analysis *a, const vibopt_problem *p)
{
    vibopt_status st;
    /* the shocks obey the full problem's laws, from the operating point (contract 6.3);
     * travel and forces are then those of the total deflection (mounts.csv's tangents too).
     * With dynamic rates also without one: the shock view's rates are the dynamic ones, and
     * its curves must not be scaled by them (the increment is (Re g - 1) k_t d, contract
     * part three) */
    if (a->op || a->mdyn)
        vo_shock_set_operating(a->shock, a->p, a->op ? vo_operating_q(a->op) : NULL);
    const vibopt_system *sys = a->sys;
    const vibopt_problem *lin = p;
    if ((p->nshocks || a->events) && (st = shock_problem(a, &p, &sys)) != VIBOPT_OK)
        return st;
    if (p->nshocks) {
        if ((st = vibopt_shock_plan(a->shock, p, sys)) != VIBOPT_OK)
            return VO_ERR(a, st, "shock analysis: %s", vibopt_shock_errmsg(a->shock));
        for (size_t i = 0; i < p->nshocks; i++) {
            if ((st = vibopt_shock_run(a->shock, p, i)) != VIBOPT_OK)
                return VO_ERR(a, st, "shock '%s': %s", p->shocks[i].name,
                              vibopt_shock_errmsg(a->shock));
            check_step(a, p, i);
        }
    }
    /* drive events on the same planned system, from their start equilibria (contract 11.2) */
    if (a->events && !(a->valid & VIBOPT_ANALYSIS_STATIC))
        return VO_ERR(a, VIBOPT_EARG, "drive events need the static analysis (their start)");
    if (a->events && (st = vo_events_run(a->events, a->p, lin, p, sys, a->stat, a->errmsg)))
        return st;
    a->valid |= VIBOPT_ANALYSIS_SHOCK;
    return VIBOPT_OK;
}

static vibopt_status run_harmonics(vibopt_analysis *a, const vibopt_problem *p)
{
    vibopt_status st;
    /* the sweeps put the natural frequencies the modal solve found on their grids */
    const double *nat = vibopt_modal_get(a->modal)->freq_hz;
    for (size_t i = 0; i < p->nharmonics; i++)
        if ((st = vo_harmonic_run_nat(a->harm, p, a->sys, i, nat)) != VIBOPT_OK)
            return VO_ERR(a, st, "harmonic '%s': %s", p->harmonics[i].name,
                          vibopt_harmonic_errmsg(a->harm));
    a->valid |= VIBOPT_ANALYSIS_HARMONIC;
    return VIBOPT_OK;
}

static vibopt_status run_responses(vibopt_analysis *a, const vibopt_problem *p)
{
    vibopt_status st = VIBOPT_OK;
    if (a->select & VIBOPT_ANALYSIS_SHOCK)
        st = run_shocks(a, p);
    if (st == VIBOPT_OK && (a->select & VIBOPT_ANALYSIS_HARMONIC))
        st = run_harmonics(a, p);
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

/* Warn for every curved axis whose operating-point deflection lies within the window of a
 * knot: its tangent rate there (which the modes and responses use) is one side's, and a
 * vibration of that size already sees the other's. */
static void check_kinks(vibopt_analysis *a, const vibopt_problem *p)
{
    const double *q = vo_operating_q(a->op);
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double d[3];
        if (!m->nonlinear)
            continue;
        vo_mount_local(p, m, q, d);
        for (int ax = 0; ax < 3; ax++)   /* the mount's own share of an attachment's pair */
            vo_attach_force(m, ax, d[ax], NULL, &d[ax]);
        for (int ax = 0; ax < 3; ax++) {
            double x, lo, hi, w = kink_window(m, ax, d[ax]);
            for (size_t j = 0; law_knot(&m->law[ax], m->k[ax], j, &x, &lo, &hi); j++)
                if (lo != hi && fabs(d[ax] - x) <= w)
                    warn(a, "operating point '%s': mount %s axis %c sits %.3g mm from the "
                         "%s at %.4g mm, where the tangent rate is %.4g N/mm below and "
                         "%.4g N/mm above; the modes and responses use %.4g N/mm",
                         p->loads[p->operating_point].name, m->name, "uvw"[ax],
                         1e3 * fabs(d[ax] - x), m->law[ax].kind == VO_LAW_SNUBBER
                         ? "snubber gap" : "curve's knot", 1e3 * x, 1e-3 * lo, 1e-3 * hi,
                         1e-3 * vo_operating_view(a->op)->mounts[i].k[ax]);
        }
    }
}

/* The operating point's equilibrium of p (statics keep the full problem) and the system
 * linearised there, on which every other analysis runs. */
static vibopt_status run_operating_point(vibopt_analysis *a, const vibopt_problem *p)
{
    char msg[VO_ERRMSG_MAX];
    vibopt_status st = vo_operating_run(a->op, p, 0, msg, sizeof msg);
    if (st != VIBOPT_OK)
        return VO_ERR(a, st, "%s", msg);
    a->lin = vo_operating_view(a->op);
    check_kinks(a, p);
    if ((st = vibopt_system_run(a->sys, a->lin)) != VIBOPT_OK)
        return VO_ERR(a, st, "assembly at the operating point failed");
    return VIBOPT_OK;
}

vibopt_status vibopt_analysis_run(vibopt_analysis *a, const vibopt_problem *p)
{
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
    if (a->op && (st = run_operating_point(a, p)) != VIBOPT_OK)
        return st;
    const vibopt_problem *lp = a->lin;
    if (a->select & ~(unsigned)VIBOPT_ANALYSIS_STATIC) {
        /* k*(f) = k_t g(f), k_t the tangent rates of the system just assembled from lp
         * (contract part three): the dynamic modes read their rates from lp, not p */
        if (a->mdyn) {
            if ((st = vo_modal_dyn_run(a->mdyn, a->modal, lp, a->sys)) != VIBOPT_OK)
                return VO_ERR(a, st, "%s", vo_modal_dyn_errmsg(a->mdyn));
        } else if ((st = vibopt_modal_run(a->modal, a->sys)) != VIBOPT_OK)
            return VO_ERR(a, st, "%s", vibopt_modal_errmsg(a->modal));
        a->valid |= VIBOPT_ANALYSIS_MODES;
        check_soft_modes(a, lp);
    }
    run_stiffness_centres(a, lp);
    a->has_tra = lp->engine.present && (a->valid & VIBOPT_ANALYSIS_MODES) &&
                 vibopt_tra_compute(lp, lp->engine.body,
                                                         vibopt_modal_get(a->modal),
                                                         &a->tra) == VIBOPT_OK;
    return run_responses(a, lp);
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
