/* solve/shock_op.c: what both shock paths read about the mounts: the operating point a shock
 * starts from and the problem whose force-deflection laws it obeys. */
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
    if (w->force_integration)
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
    const vo_mount *mt = &vo_shock_law_problem(w, p)->mounts[m];
    double dt = w->has_op ? w->dop[3 * m + (size_t)a] + d : d;
    return vo_law_force(&mt->law[a], mt->k[a], dt, NULL);
}
