/* solve/shock_op.c: what both shock paths read about the mounts: the operating point a shock
 * starts from and the problem whose force-deflection laws it obeys. */
#include <math.h>
#include <string.h>
#include "solve/assemble_impl.h"
#include "solve/shock_impl.h"

void vo_shock_set_operating(vibopt_shock *w, const vibopt_problem *full, const double *q_op)
{
    w->full = full && full->nmounts == w->nmt && full->nbodies == w->nb ? full : NULL;
    w->has_op = w->full && q_op;
    memset(w->dop, 0, 3 * (w->nmt ? w->nmt : 1) * sizeof(double));
    for (size_t i = 0; i < w->n; i++)
        w->qop[i] = w->has_op ? q_op[i] : 0.0;
    for (size_t m = 0; w->has_op && m < w->nmt; m++)
        vo_mount_local(full, &full->mounts[m], w->qop, w->dop + 3 * m);
}

void vo_shock_force_integration(vibopt_shock *w, int on) { w->force_integration = on != 0; }

void vo_shock_set_route(vibopt_shock *w, vibopt_shock *const *route) { w->route = route; }

const vibopt_shock *vo_shock_of(const vibopt_shock *w, size_t idx)
{
    return w->route && idx < w->nshocks && w->route[idx] ? w->route[idx] : w;
}

const double *vo_shock_operating_deflection(const vibopt_shock *w, size_t m)
{
    return w->dop + 3 * m;
}

const vibopt_problem *vo_shock_law_problem(const vibopt_shock *w, const vibopt_problem *p)
{
    return w->full ? w->full : p;
}

int vo_shock_needs_integration(const vibopt_shock *w, const vibopt_problem *p)
{
    const vibopt_problem *lp = vo_shock_law_problem(w, p);
    if (w->force_integration || w->nxode)   /* a damped series pair's node is a state */
        return 1;
    for (size_t m = 0; m < lp->nmounts; m++)
        for (int a = 0; a < 3; a++)
            if (lp->mounts[m].law[a].kind != VO_LAW_LINEAR)
                return 1;
    return 0;
}

double vo_shock_mount_force(const vibopt_shock *w, const vibopt_problem *p, size_t m, int a,
                            double d)
{
    const vibopt_problem *lp = vo_shock_law_problem(w, p);
    const vo_mount *mt = &lp->mounts[m];
    const vo_node *nd = vo_shock_node_of(w, m, a);
    if (nd)   /* a series pair with a node: its elastic force, the dashpots left out */
        return vo_shock_node_static(w, lp, nd, d, NULL);
    double dt = w->has_op ? w->dop[3 * m + (size_t)a] + d : d;
    /* with an attachment the series pair's force (contract 10.6) */
    return vo_attach_force(mt, a, dt, NULL, NULL) + w->kdyn[3 * m + (size_t)a] * d;
}

void vo_shock_plan_rates(vibopt_shock *w, const vibopt_problem *p)
{
    for (size_t m = 0; m < w->nmt; m++)
        for (int a = 0; a < 3; a++)
            w->kplan[3 * m + (size_t)a] =
                p->mounts[m].dyn[a].kind != VO_DYN_NONE ? p->mounts[m].k[a] : NAN;
}

void vo_shock_dynamic_rates(vibopt_shock *w, const vibopt_problem *p)
{
    const vibopt_problem *lp = vo_shock_law_problem(w, p);
    for (size_t m = 0; m < w->nmt; m++)
        for (int a = 0; a < 3; a++) {
            size_t j = 3 * m + (size_t)a;
            const vo_mount *mt = &lp->mounts[m];
            double kt;
            w->kdyn[j] = 0;
            if (isnan(w->kplan[j]))
                continue;
            vo_law_force(&mt->law[a], mt->k[a], w->dop[j], &kt);
            w->kdyn[j] = w->kplan[j] - kt;
        }
    vo_shock_nodes_run(w, lp);   /* a node's increment is its mount's own */
}

void vo_shock_dynamic_force(const vibopt_shock *w, const double *q, double *f, double *K)
{
    size_t n = w->n;
    for (size_t m = 0; m < w->nmt; m++) {
        size_t ends[2] = {w->ends[2 * m], w->ends[2 * m + 1]};
        int ne = ends[1] == VO_GROUND ? 1 : 2;
        for (int a = 0; a < 3; a++) {
            double kd = w->kdyn[3 * m + (size_t)a];
            if (kd == 0)
                continue;
            const double *rows[2] = {w->G + 36 * m + 6 * a, w->G + 36 * m + 18 + 6 * a};
            double d = 0;
            for (int e = 0; e < ne; e++)
                for (size_t c = 0; c < 6; c++)
                    d += rows[e][c] * q[6 * ends[e] + c];
            for (int e = 0; e < ne; e++)
                for (size_t c = 0; c < 6; c++)
                    f[6 * ends[e] + c] += rows[e][c] * kd * d;
            for (int e1 = 0; K && e1 < ne; e1++)
                for (int e2 = 0; e2 < ne; e2++)
                    for (size_t c = 0; c < 6; c++)
                        for (size_t r = 0; r < 6; r++)
                            K[(6 * ends[e2] + c) * n + 6 * ends[e1] + r] +=
                                kd * rows[e1][r] * rows[e2][c];
        }
    }
}
