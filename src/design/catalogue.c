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

/* Base mounts with the parts of combination c, and the fixed stiffness variables' values
 * in x (stiffness.scale 1 on the part, stiffness.u|v|w the part's own). */
static void apply_combo(vibopt_optimizer *h, const size_t *group, const size_t *cand, size_t ng,
                        size_t c, double *x, int *fixed)
{
    const vibopt_problem *p = h->p;
    vo_mount *base = h->obj->base;
    memcpy(base, p->mounts, p->nmounts * sizeof *base);
    for (size_t m = 0; m < p->nmounts; m++) {
        size_t g = group[m], pick = (ng <= 8 && ((c >> g) & 1u)) ? 1 : 0;
        vo_mount_take_part(&base[m], &p->design.parts[cand[2 * g + pick]]);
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

vibopt_status vo_opt_catalogue(vibopt_optimizer *h)
{
    size_t nm = h->p->nmounts, nv = h->nv ? h->nv : 1;
    size_t *parent = malloc((nm ? nm : 1) * sizeof *parent);
    size_t *group = malloc((nm ? nm : 1) * sizeof *group);
    size_t *cand = malloc(2 * (nm ? nm : 1) * sizeof *cand);
    int *fixed = calloc(nv, sizeof *fixed);
    double *x = calloc(nv, sizeof *x), *keep_x = calloc(nv, sizeof *keep_x);
    vibopt_status st = VIBOPT_OK;
    if (!parent || !group || !cand || !fixed || !x || !keep_x) {
        st = VO_ERR(h, VIBOPT_ENOMEM, "out of memory in the catalogue stage");
        goto done;
    }
    size_t ng = stiffness_groups(h->p, parent, group);
    nearest_parts(h, group, ng, cand);
    size_t ncombo = ng <= 8 ? (size_t)1 << ng : 1;
    vo_best keep = {0, 0, HUGE_VAL, HUGE_VAL, keep_x};
    size_t keep_c = 0;
    for (size_t c = 0; c < ncombo && st == VIBOPT_OK && !h->stop; c++) {
        int dup = 0; /* a group with a single part makes half the combinations repeats */
        for (size_t g = 0; g < ng && ng <= 8; g++) /* c >> g: g below the width of c */
            dup |= ((c >> g) & 1u) && cand[2 * g] == cand[2 * g + 1];
        if (dup)
            continue;
        apply_combo(h, group, cand, ng, c, x, fixed);
        vo_opt_set_free(h, fixed);
        vo_opt_best_reset(h);
        st = vo_opt_local_run(h, x);
        if (better(&h->best, &keep)) {
            keep.have = 1;
            keep.feasible = h->best.feasible;
            keep.f = h->best.f;
            keep.viol = h->best.viol;
            memcpy(keep_x, h->best.x, h->nv * sizeof(double));
            keep_c = c;
        }
    }
    h->res.has_catalogue = keep.have;
    if (!keep.have) { /* interrupted before any combination: back to the file's mounts */
        memcpy(h->obj->base, h->p->mounts, nm * sizeof *h->obj->base);
    } else {
        apply_combo(h, group, cand, ng, keep_c, x, fixed);
        h->best.have = 1;
        h->best.feasible = keep.feasible;
        h->best.f = keep.f;
        h->best.viol = keep.viol;
        memcpy(h->best.x, keep_x, h->nv * sizeof(double));
    }
done:
    free(parent);
    free(group);
    free(cand);
    free(fixed);
    free(x);
    free(keep_x);
    return st;
}
