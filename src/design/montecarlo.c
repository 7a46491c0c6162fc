/* design/montecarlo.c: the tolerance Monte Carlo from code (vibopt/robust.h): the run
 * pipeline's robustness section of one design, in memory, with the sample's size and seed
 * settable; the same bits as results.json's robustness for the same file, samples and seed. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/robust.h"
#include "core/blas.h"
#include "core/error.h"
#include "core/parallel.h"
#include "design/objective_impl.h"
#include "design/robust.h"

#define MC_SAMPLES_MAX 100000 /* robust.samples' largest value (model/parse_robust.c) */

struct vibopt_montecarlo {
    const vibopt_problem *p;  /* borrowed */
    double *x;                /* the design variables (nvars), NULL: the design as written */
    size_t nvars;             /* their number at the create (an edit since is refused) */
    size_t samples;           /* 0: the file's */
    unsigned long seed;       /* 0: the file's */
    vibopt_robustness *r;     /* the last run's, NULL before one */
    char errmsg[VO_ERRMSG_MAX];
};

vibopt_montecarlo *vibopt_montecarlo_create(const vibopt_problem *p, const double *x)
{
    VO_ARG(p, NULL);
    vibopt_montecarlo *mc = calloc(1, sizeof *mc);
    if (!mc)
        return NULL;
    mc->p = p;
    size_t nv = p->design.present ? p->design.nvars : 0;
    if (x && nv) {
        if (!(mc->x = malloc(nv * sizeof *mc->x))) {
            free(mc);
            return NULL;
        }
        memcpy(mc->x, x, nv * sizeof *mc->x);
    }
    mc->nvars = nv;
    return mc;
}

void vibopt_montecarlo_free(vibopt_montecarlo *mc)
{
    if (!mc)
        return;
    vibopt_robustness_free(mc->r);
    free(mc->x);
    free(mc);
}

vibopt_status vibopt_montecarlo_set(vibopt_montecarlo *mc, size_t samples, unsigned long seed)
{
    VO_ARG(mc, VIBOPT_EARG);
    if (samples == 1 || samples > MC_SAMPLES_MAX)
        return VO_ERR(mc, VIBOPT_EARG,
                      "vibopt_montecarlo_set: samples %zu: expected 0 (the file's) or 2 to %d",
                      samples, MC_SAMPLES_MAX);
    if (seed > 4294967295UL)
        return VO_ERR(mc, VIBOPT_EARG,
                      "vibopt_montecarlo_set: seed %lu: expected 0 (the file's) to 4294967295",
                      seed);
    mc->samples = samples;
    mc->seed = seed;
    return VIBOPT_OK;
}

/* The design at the variables x, as the optimiser hands its design to the pipeline
 * (optimize.c, copy_design): the objective's mounts at x; a stiffness a variable drives is no
 * longer the part the file names. */
static vibopt_status design_at(const vibopt_montecarlo *mc, const vibopt_problem *base,
                               vibopt_problem **q, char *msg)
{
    const vibopt_problem *p = mc->p;
    *q = NULL;
    if (!vo_all_finite(mc->x, p->design.nvars))
        return vo_set_error(msg, VIBOPT_EARG, "design variables: a value is not finite");
    /* the plain objective places the variables (without robust: it plans no sample) */
    vibopt_problem *plain = vo_problem_view(p);
    if (plain)
        plain->robust.present = 0;
    vibopt_objective *o = plain ? vibopt_objective_create(plain) : NULL;
    vibopt_problem *v = o ? vo_problem_view(base) : NULL;
    if (!v) {
        vibopt_objective_free(o);
        vibopt_problem_free(plain);
        return vo_set_error(msg, VIBOPT_ENOMEM, "out of memory or a singular mass matrix");
    }
    vo_objective_apply(o, mc->x);
    memcpy(v->mounts, vibopt_objective_design(o)->mounts, p->nmounts * sizeof *v->mounts);
    for (size_t i = 0; i < p->design.nvars; i++) {
        const vo_variable *var = &p->design.vars[i];
        if (var->param >= VO_PARAM_K_U)
            for (size_t j = 0; j < var->nmounts; j++)
                v->mounts[var->mounts[j]].part = NULL;
    }
    vibopt_objective_free(o);
    vibopt_problem_free(plain);
    *q = v;
    return VIBOPT_OK;
}

vibopt_status vibopt_montecarlo_run(vibopt_montecarlo *mc, int jobs)
{
    VO_ARG(mc, VIBOPT_EARG);
    vibopt_robustness_free(mc->r);
    mc->r = NULL;
    mc->errmsg[0] = '\0';
    if (!mc->p->tol.present)
        return VO_ERR(mc, VIBOPT_EARG,
                      "vibopt_montecarlo_run: %s has no tolerances: block (nothing to sample)",
                      mc->p->file ? mc->p->file : "the problem");
    size_t nv = mc->p->design.present ? mc->p->design.nvars : 0;
    if (mc->x && nv != mc->nvars)
        return VO_ERR(mc, VIBOPT_EARG, "vibopt_montecarlo_run: the problem has %zu design "
                      "variables, %zu when the handle was made (create it again after an "
                      "edit)", nv, mc->nvars);
    int blas = vo_blas_enter();
    char msg[VO_ERRMSG_MAX] = "";
    /* the file as loaded with the sample's size and seed set; mounts as written */
    vibopt_problem *pv = vo_problem_view(mc->p), *q = NULL;
    vibopt_status st = pv ? VIBOPT_OK : vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    if (pv && mc->samples)
        pv->robust.samples = mc->samples;
    if (pv && mc->seed)
        pv->robust.seed = mc->seed;
    if (st == VIBOPT_OK && mc->x)
        st = design_at(mc, pv, &q, msg);
    if (st == VIBOPT_OK) {
        vo_exec ex = {jobs > 1 ? jobs : 1, NULL};
        st = vo_robust_analyse(pv, q ? q : pv, &ex, &mc->r, msg);
    }
    if (st != VIBOPT_OK)
        vo_set_error(mc->errmsg, st, "tolerances: %s", msg);
    vibopt_problem_free(q);
    vibopt_problem_free(pv);
    vo_blas_leave(blas);
    return st;
}

const vibopt_robustness *vibopt_montecarlo_get(const vibopt_montecarlo *mc)
{
    VO_ARG(mc, NULL);
    return mc->r;
}

const char *vibopt_montecarlo_errmsg(const vibopt_montecarlo *mc)
{
    return mc ? mc->errmsg : VO_NO_HANDLE;
}
