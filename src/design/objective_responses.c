/* design/objective_responses.c: the shock and harmonic quantities the objective needs, planned once. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "design/objective_impl.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "solve/harmonic_impl.h"
#include "solve/shock_impl.h"

struct vo_responses {
    vibopt_shock *shock;
    unsigned long design, planned_design; /* the shock plan is made once per design */
    size_t ns;
    unsigned long *ran;           /* per shock: the design its stored peaks are of (0: none) */
    vibopt_harmonic *harm;
    const vibopt_problem *full;   /* the design with its laws, NULL without an operating point */
    const double *q_op;           /* the operating point's equilibrium, NULL without one */
    /* harmonics whose transmissibility and ground forces are both needed: one sweep gives
     * both, the ground forces kept for the design it was made for */
    size_t nh, nm;
    int *share;
    unsigned long *swept;    /* the design the kept ground forces belong to (0: none) */
    double *rms, *peak;      /* nh and 3 nm per harmonic */
    char errmsg[VO_ERRMSG_MAX];
};

vo_responses *vo_resp_create(const vibopt_problem *p, int need_shock, int need_harm)
{
    vo_responses *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    d->design = 1;
    if (need_shock && !(d->shock = vibopt_shock_create(p)))
        goto fail;
    if (need_harm && !(d->harm = vibopt_harmonic_create(p)))
        goto fail;
    d->ns = p->nshocks;
    if (!(d->ran = calloc(d->ns ? d->ns : 1, sizeof *d->ran)))
        goto fail;
    d->nh = p->nharmonics;
    d->nm = p->nmounts;
    size_t nh = d->nh ? d->nh : 1;
    d->share = calloc(nh, sizeof *d->share);
    d->swept = calloc(nh, sizeof *d->swept);
    d->rms = calloc(nh, sizeof *d->rms);
    d->peak = calloc(nh * 3 * (d->nm ? d->nm : 1), sizeof *d->peak);
    if (!d->share || !d->swept || !d->rms || !d->peak)
        goto fail;
    return d;
fail:
    vo_resp_free(d);
    return NULL;
}

void vo_resp_free(vo_responses *d)
{
    if (!d)
        return;
    vibopt_shock_free(d->shock);
    free(d->ran);
    vibopt_harmonic_free(d->harm);
    free(d->share);
    free(d->swept);
    free(d->rms);
    free(d->peak);
    free(d);
}

const char *vo_resp_errmsg(const vo_responses *d) { return d ? d->errmsg : "no workspace"; }

void vo_resp_set_operating(vo_responses *d, const vibopt_problem *full, const double *q_op)
{
    if (d) {
        d->full = full;
        d->q_op = q_op;
    }
}

void vo_resp_new_design(vo_responses *d)
{
    if (d)
        d->design++;
}

/* --- shock: the shock module's exact modal peaks ----------------------------------- */

int vo_resp_has_shock(const vo_responses *d) { return d && d->shock; }

/* A shock already run for this design (the objective's term, then the Monte Carlo's row of
 * the same sample) is read again, not run again. */
vibopt_status vo_resp_shock(vo_responses *d, const vibopt_problem *view, const vibopt_system *s,
                           size_t i, double *ratio, double *travel)
{
    if (!d->shock || i >= d->ns)
        return VO_ERR(d, VIBOPT_EARG, "shock workspace not planned");
    vibopt_status st = VIBOPT_OK;
    if (d->planned_design != d->design) {
        if ((st = vibopt_shock_plan(d->shock, view, s)) != VIBOPT_OK)
            return VO_ERR(d, st, "%s", vibopt_shock_errmsg(d->shock));
        d->planned_design = d->design;
    }
    vo_shock_set_operating(d->shock, d->full, d->q_op);   /* this design's point */
    if (d->ran[i] != d->design && (st = vibopt_shock_run(d->shock, view, i)) != VIBOPT_OK)
        return VO_ERR(d, st, "%s", vibopt_shock_errmsg(d->shock));
    d->ran[i] = d->design;
    const vibopt_shock_result *r = vibopt_shock_get(d->shock, i);
    for (size_t m = 0; m < view->nmounts; m++) {
        const vo_mount *mt = &view->mounts[m];
        for (int a = 0; a < 3; a++) {
            double tr = (mt->has_travel && mt->travel[a] > 0) ? mt->travel[a] : VO_DEFAULT_TRAVEL;
            ratio[3 * m + (size_t)a] = r->mounts[m].peak_deflection[a] / tr;
            double used = r->mounts[m].peak_travel_used[a];
            travel[3 * m + (size_t)a] = isnan(used) ? 0 : fabs(used); /* no limit: none used */
        }
    }
    return VIBOPT_OK;
}

void vo_resp_share_sweep(vo_responses *d, size_t i)
{
    if (d && i < d->nh)
        d->share[i] = 1;
}

/* The harmonic workspace is planned for the amplitude lists of the mounts as written; a
 * design whose catalogue parts bring, change or drop one gets a workspace of its own (the
 * catalogue stage only: the continuous designs keep the mounts' forms). */
static vibopt_status fit_harm(vo_responses *d, const vibopt_problem *view)
{
    if (!d->harm)
        return VO_ERR(d, VIBOPT_EARG, "harmonic workspace not planned");
    if (vo_harmonic_fits(d->harm, view))
        return VIBOPT_OK;
    vibopt_harmonic *w = vibopt_harmonic_create(view);
    if (!w)
        return VO_ERR(d, VIBOPT_ENOMEM, "out of memory planning the harmonic responses");
    vibopt_harmonic_free(d->harm);
    d->harm = w;
    return VIBOPT_OK;
}

/* --- transmissibility: the harmonic module's peak-only sweep ------------------------- */

/* The natural frequencies on the grid are the modal module's (same K and M), and only the
 * total ground force is formed: no per-point storage, amplitudes or phases. */
vibopt_status vo_resp_transmissibility(vo_responses *d, const vibopt_problem *view,
                                      const vibopt_system *s, const vibopt_modes *modes,
                                      size_t i, double *peak, double *peak_hz)
{
    *peak = 0;
    *peak_hz = 0;
    vibopt_status st = fit_harm(d, view);
    if (st != VIBOPT_OK)
        return st;
    const double *nat = (modes && modes->n == s->n) ? modes->freq_hz : NULL;
    double pk = 0, hz = 0;
    if (i < d->nh && d->share[i]) {
        d->swept[i] = 0;
        st = vo_harmonic_both_nat(d->harm, view, s, i, nat, &pk, &hz, &d->rms[i],
                                  d->peak + 3 * d->nm * i);
        if (st == VIBOPT_OK)
            d->swept[i] = d->design;
        if (st == VIBOPT_OK && pk < 0) /* as the peak-only sweep's "no applied force" */
            st = VIBOPT_EINPUT;
    } else {
        st = vo_harmonic_peak_transmissibility_nat(d->harm, view, s, i, nat, &pk, &hz);
    }
    if (st == VIBOPT_EINPUT) /* a pure moment applies no force: no transmissibility */
        return VIBOPT_OK;
    if (st != VIBOPT_OK)
        return VO_ERR(d, st, "%s", vibopt_harmonic_errmsg(d->harm));
    if (isfinite(pk)) {
        *peak = pk;
        *peak_hz = hz;
    }
    return VIBOPT_OK;
}

/* --- isolation and transmitted_force: the harmonic module's ground forces ------------ */

vibopt_status vo_resp_ground_forces(vo_responses *d, const vibopt_problem *view,
                                   const vibopt_system *s, const vibopt_modes *modes, size_t i,
                                   double *rms, double *peak)
{
    vibopt_status st = fit_harm(d, view);
    if (st != VIBOPT_OK)
        return st;
    const double *nat = (modes && modes->n == s->n) ? modes->freq_hz : NULL;
    double r = 0;
    if (i < d->nh && d->share[i] && d->swept[i] == d->design) { /* swept with the peak */
        r = d->rms[i];
        if (peak)
            memcpy(peak, d->peak + 3 * d->nm * i, 3 * d->nm * sizeof *peak);
    } else {
        st = vo_harmonic_ground_forces_nat(d->harm, view, s, i, nat, &r, peak);
    }
    if (st != VIBOPT_OK)
        return VO_ERR(d, st, "%s", vibopt_harmonic_errmsg(d->harm));
    if (!isfinite(r))
        return VO_ERR(d, VIBOPT_ENUMERIC, "harmonic: ground force not finite");
    if (rms)
        *rms = r;
    return VIBOPT_OK;
}
