/* design/catalogue.c: snapping the continuous optimum's stiffnesses to catalogue parts
 * (README 'Catalogue'). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "design/optimize_impl.h"

#define MAX_COMBOS 256

static size_t uf_find(size_t *parent, size_t i)
{
    while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
    return i;
}

/* Group the mounts whose stiffness one variable links; returns the number of groups and
 * writes each mount's group index. */
static size_t stiffness_groups(const vibopt_problem *p, size_t *parent, size_t *group)
{
    size_t nm = p->nmounts, ng = 0;
    for (size_t m = 0; m < nm; m++)
        parent[m] = m;
    for (size_t i = 0; i < p->design.nvars; i++) {
        const vo_variable *v = &p->design.vars[i];
        if (v->param < VO_PARAM_K_U)
            continue;
        for (size_t j = 1; j < v->nmounts; j++)
            parent[uf_find(parent, v->mounts[j])] = uf_find(parent, v->mounts[0]);
    }
    for (size_t m = 0; m < nm; m++)
        group[m] = VO_NONE;
    for (size_t m = 0; m < nm; m++) {
        size_t r = uf_find(parent, m);
        if (group[r] == VO_NONE)
            group[r] = ng++;
        group[m] = group[r];
    }
    return ng;
}

/* Distance in log-stiffness over the three axes, summed over the group's mounts. */
static double part_distance(const vibopt_problem *cont, const vo_part *q, const size_t *group,
                            size_t g)
{
    double d = 0;
    for (size_t m = 0; m < cont->nmounts; m++) {
        if (group[m] != g)
            continue;
        for (int a = 0; a < 3; a++)
            if (q->k[a] > 0 && cont->mounts[m].k[a] > 0) {
                double e = log(q->k[a]) - log(cont->mounts[m].k[a]);
                d += e * e;
            }
    }
    return d;
}

/* The nearest two parts of each group into cand[2 g], cand[2 g + 1] (equal when there is
 * only one part). */
static void nearest_parts(const vibopt_optimizer *h, const size_t *group, size_t ng, size_t *cand)
{
    const vo_design *d = &h->p->design;
    for (size_t g = 0; g < ng; g++) {
        size_t b0 = 0, b1 = VO_NONE;
        double d0 = HUGE_VAL, d1 = HUGE_VAL;
        for (size_t q = 0; q < d->nparts; q++) {
            double e = part_distance(h->cont_view, &d->parts[q], group, g);
            if (e < d0) {
                b1 = b0, d1 = d0;
                b0 = q, d0 = e;
            } else if (e < d1) {
                b1 = q, d1 = e;
            }
        }
        cand[2 * g] = b0;
        cand[2 * g + 1] = b1 == VO_NONE ? b0 : b1;
    }
}

/* The stage: the groups, their two candidate parts, the best combination so far. */
typedef struct cat_ctx {
    size_t ng, ncombo;
    size_t *group, *cand;
    int *fixed;                 /* per target (worker w at w + 1, h at 0): nv flags */
    double *x;                  /* the same for the combination's start */
    vo_best keep;
    size_t keep_c;
    size_t tried, failed;       /* combinations run, and those no design of which evaluated */
} cat_ctx;

/* Base mounts of target with the parts of combination c, and the fixed stiffness
 * variables' values in x (stiffness.scale 1 on the part, stiffness.u|v|w the part's own),
 * the others at the continuous optimum of h. */
static void apply_combo(const vibopt_optimizer *h, vibopt_optimizer *target, const cat_ctx *k,
                        size_t c, double *x, int *fixed)
{
    const vibopt_problem *p = h->p;
    vo_mount *base = target->obj->base;
    memcpy(base, p->mounts, p->nmounts * sizeof *base);
    for (size_t m = 0; m < p->nmounts; m++) {
        size_t g = k->group[m], pick = (k->ng <= 8 && ((c >> g) & 1u)) ? 1 : 0;
        vo_mount_take_part(&base[m], &p->design.parts[k->cand[2 * g + pick]]);
    }
    memcpy(x, h->xcont, h->nv * sizeof(double));
    for (size_t i = 0; i < h->nv; i++) {
        const vo_variable *v = &p->design.vars[i];
        fixed[i] = v->param >= VO_PARAM_K_U;
        if (v->param == VO_PARAM_K_SCALE)
            x[i] = 1.0;
        else if (fixed[i] && v->nmounts && v->signs[0] != 0)
            x[i] = base[v->mounts[0]].k[v->param - VO_PARAM_K_U] / v->signs[0];
    }
}

/* A group with a single part makes half the combinations repeats. */
static int repeat(const cat_ctx *k, size_t c)
{
    int dup = 0;
    for (size_t g = 0; g < k->ng && k->ng <= 8; g++) /* c >> g: g below the width of c */
        dup |= ((c >> g) & 1u) && k->cand[2 * g] == k->cand[2 * g + 1];
    return dup;
}

/* vo_opt_runs' setup: target on combination c, its free variables the unsnapped ones. */
static int combo_setup(void *ctx, const vibopt_optimizer *h, vibopt_optimizer *target, int w,
                       size_t c, double *x)
{
    cat_ctx *k = ctx;
    if (repeat(k, c))
        return 0;
    int *fixed = k->fixed + (size_t)(w + 1) * h->nv;
    apply_combo(h, target, k, c, x, fixed);
    vo_opt_set_free(target, fixed);
    vo_opt_best_reset(target);
    return 1;
}

static int better(const vo_best *a, const vo_best *b)
{
    if (!b->have)
        return a->have;
    if (!a->have)
        return 0;
    if (a->feasible != b->feasible)
        return a->feasible;
    return a->feasible ? a->f < b->f : a->viol < b->viol;
}

/* vo_opt_runs' after: keep combination c when it beats the best so far. */
static void combo_after(void *ctx, vibopt_optimizer *h, size_t c)
{
    cat_ctx *k = ctx;
    k->tried++;
    k->failed += !h->best.have;   /* dropped: said in the results, not hidden */
    if (!better(&h->best, &k->keep))
        return;
    k->keep.have = 1;
    k->keep.feasible = h->best.feasible;
    k->keep.f = h->best.f;
    k->keep.viol = h->best.viol;
    memcpy(k->keep.x, h->best.x, h->nv * sizeof(double));
    k->keep_c = c;
}

/* The combinations one after another on h (one thread, or no free variable left: a run
 * without one is no NLopt run, which the side-by-side replay does not stand for). */
static vibopt_status serial_combos(vibopt_optimizer *h, cat_ctx *k)
{
    vibopt_status st = VIBOPT_OK;
    for (size_t c = 0; c < k->ncombo && st == VIBOPT_OK && !h->stop; c++) {
        if (!combo_setup(k, h, h, -1, c, k->x))
            continue;
        st = vo_opt_local_run(h, k->x);
        combo_after(k, h, c);
    }
    return st;
}

static size_t free_after_snap(const vibopt_optimizer *h)
{
    size_t n = 0;
    for (size_t i = 0; i < h->nv; i++) {
        const vo_variable *v = &h->p->design.vars[i];
        n += v->max > v->min && v->param < VO_PARAM_K_U;
    }
    return n;
}

static vibopt_status run_combos(vibopt_optimizer *h, cat_ctx *k)
{
    size_t runs = 0;
    for (size_t c = 0; c < k->ncombo; c++)
        runs += !repeat(k, c);
    if (runs < 2 || !free_after_snap(h) || !h->workers)
        return serial_combos(h, k);
    vo_opt_runs spec = {k->ncombo, combo_setup, combo_after, 0, vo_opt_evals(h), k};
    return vo_opt_parallel_runs(h, &spec);
}

vibopt_status vo_opt_catalogue(vibopt_optimizer *h)
{
    size_t nm = h->p->nmounts ? h->p->nmounts : 1, nv = h->nv ? h->nv : 1;
    size_t targets = (size_t)vo_exec_workers(&h->ex) + 1;
    size_t *parent = malloc(nm * sizeof *parent);
    cat_ctx k = {0};
    k.group = malloc(nm * sizeof *k.group);
    k.cand = malloc(2 * nm * sizeof *k.cand);
    k.fixed = calloc(targets * nv, sizeof *k.fixed);
    k.x = calloc(nv, sizeof *k.x);
    k.keep.x = calloc(nv, sizeof *k.keep.x);
    k.keep.f = k.keep.viol = HUGE_VAL;
    vibopt_status st = VIBOPT_OK;
    if (!parent || !k.group || !k.cand || !k.fixed || !k.x || !k.keep.x) {
        st = VO_ERR(h, VIBOPT_ENOMEM, "out of memory in the catalogue stage");
        goto done;
    }
    k.ng = stiffness_groups(h->p, parent, k.group);
    nearest_parts(h, k.group, k.ng, k.cand);
    k.ncombo = k.ng <= 8 ? (size_t)1 << k.ng : 1;
    st = run_combos(h, &k);
    if (st == VIBOPT_OK && !k.keep.have && !h->stop) {
        /* every combination failed to evaluate: the continuous optimum is no catalogue
         * design, and keeping it silently would hide that the parts were never tried */
        const char *why = vibopt_objective_errmsg(h->obj);
        st = VO_ERR(h, VIBOPT_ENUMERIC, "catalogue: no combination of parts could be "
                    "evaluated%s%s", why && *why ? ": " : "", why ? why : "");
    }
    h->res.has_catalogue = k.keep.have;
    h->res.catalogue_tried = k.tried;
    h->res.catalogue_failed = k.failed;
    if (!k.keep.have) { /* interrupted before any combination: back to the file's mounts */
        memcpy(h->obj->base, h->p->mounts, h->p->nmounts * sizeof *h->obj->base);
    } else {
        apply_combo(h, h, &k, k.keep_c, k.x, k.fixed);
        h->best.have = 1;
        h->best.feasible = k.keep.feasible;
        h->best.f = k.keep.f;
        h->best.viol = k.keep.viol;
        memcpy(h->best.x, k.keep.x, h->nv * sizeof(double));
    }
done:
    free(parent);
    free(k.group);
    free(k.cand);
    free(k.fixed);
    free(k.x);
    free(k.keep.x);
    return st;
}
