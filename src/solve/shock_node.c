/* solve/shock_node.c: shocks on a series pair (mount + attachment, contract 10.6) with
 * damping or a dynamic rate: the massless node between the two is an internal coordinate
 * (an ODE state of the integration when the pair is damped, an algebraic balance when only a
 * dynamic rate acts); shock_impl.h gives the equations. */
#include <float.h>
#include <math.h>
#include <string.h>
#include "solve/shock_impl.h"

#define NODE_MAX_ITER 200      /* safeguarded Newton steps of an algebraic node */

double vo_shock_axis(const vibopt_shock *w, const double *x, size_t m, int a)
{
    size_t b = w->ends[2 * m], to = w->ends[2 * m + 1];
    const double *G = w->G + 36 * m + 6 * a;
    double s = 0;
    for (size_t j = 0; j < 6; j++) {
        s += G[j] * x[6 * b + j];
        if (to != VO_GROUND)
            s += G[18 + j] * x[6 * to + j];
    }
    return s;
}

void vo_shock_axis_add(const vibopt_shock *w, size_t m, int a, double s, double *f)
{
    size_t ends[2] = {w->ends[2 * m], w->ends[2 * m + 1]};
    int ne = ends[1] == VO_GROUND ? 1 : 2;
    for (int e = 0; e < ne; e++) {
        const double *G = w->G + 36 * m + 18 * (size_t)e + 6 * a;
        for (size_t c = 0; c < 6; c++)
            f[6 * ends[e] + c] += s * G[c];
    }
}

void vo_shock_axis_outer(const vibopt_shock *w, size_t m, int a, double s, double *K)
{
    size_t n = w->n, ends[2] = {w->ends[2 * m], w->ends[2 * m + 1]};
    int ne = ends[1] == VO_GROUND ? 1 : 2;
    for (int e1 = 0; e1 < ne; e1++)
        for (int e2 = 0; e2 < ne; e2++) {
            const double *G1 = w->G + 36 * m + 18 * (size_t)e1 + 6 * a;
            const double *G2 = w->G + 36 * m + 18 * (size_t)e2 + 6 * a;
            for (size_t c = 0; c < 6; c++)
                for (size_t r = 0; r < 6; r++)
                    K[(6 * ends[e2] + c) * n + 6 * ends[e1] + r] += s * G1[r] * G2[c];
        }
}

void vo_shock_nodes_plan(vibopt_shock *w, const vibopt_problem *p)
{
    w->nnode = w->nxode = 0;
    for (size_t m = 0; m < w->nmt; m++) {
        const vo_mount *mt = &p->mounts[m];
        for (int a = 0; mt->att.present && a < 3; a++) {
            double cm = mt->c[a], cb = mt->att.c[a];
            int dyn = mt->dyn[a].kind != VO_DYN_NONE || mt->att.dyn[a].kind != VO_DYN_NONE;
            if (!(cm + cb > 0) && !dyn)
                continue;   /* the static pair of vo_attach_force is exact */
            vo_node *nd = &w->node[w->nnode++];
            memset(nd, 0, sizeof *nd);
            nd->m = m;
            nd->a = a;
            nd->cm = cm;
            nd->cb = cb;
            nd->kb = mt->att.k[a];
            nd->ode = cm + cb > 0;
            if (nd->ode) {
                nd->ix = w->nxode++;
                /* the assembly put the mount's damping across the whole pair */
                vo_shock_axis_outer(w, m, a, -cm, w->C);
            }
        }
    }
}

const vo_node *vo_shock_node_of(const vibopt_shock *w, size_t m, int a)
{
    for (size_t i = 0; i < w->nnode; i++)
        if (w->node[i].m == m && w->node[i].a == a)
            return &w->node[i];
    return NULL;
}

void vo_shock_nodes_run(vibopt_shock *w, const vibopt_problem *lp)
{
    for (size_t i = 0; i < w->nnode; i++) {
        vo_node *nd = &w->node[i];
        const vo_mount *mt = &lp->mounts[nd->m];
        size_t j = 3 * nd->m + (size_t)nd->a;
        double kt, xop;
        vo_attach_force(mt, nd->a, w->dop[j], NULL, &xop);
        nd->xop = xop;
        nd->fop = vo_law_force(&mt->law[nd->a], mt->k[nd->a], xop, &kt);
        nd->kd = isnan(w->kplan[j]) ? 0 : w->kplan[j] - kt;
        w->kdyn[j] = 0;
    }
}

/* The algebraic node's x for the pair's dynamic deflection d: the root of
 * r(x) = F(x_op + x) + kd x - f_op - kb (d - x), which lies between 0 and d (r(0) = -kb d and
 * r(d) has the sign of d while the mount's law with its increment increases); Newton's steps,
 * a bisection where one leaves the bracket. *kt: F' at the root. NaN when r does not vanish
 * in the bracket. */
static double alg_root(const vo_mount *mt, const vo_node *nd, double d, double *kt)
{
    const vo_law *L = &mt->law[nd->a];
    double k = mt->k[nd->a], kb = nd->kb, lo = fmin(0, d), hi = fmax(0, d);
    double x = d * kb / (kb + k + nd->kd), t;
    if (!(x >= lo && x <= hi))
        x = 0.5 * (lo + hi);
    double r = vo_law_force(L, k, nd->xop + x, &t) + nd->kd * x - nd->fop - kb * (d - x);
    for (int it = 0; it < NODE_MAX_ITER && r != 0; it++) {
        if (r > 0)
            hi = x;
        else
            lo = x;
        double s = t + nd->kd + kb, nx = s > 0 ? x - r / s : 0.5 * (lo + hi);
        if (!(nx > lo && nx < hi))
            nx = 0.5 * (lo + hi);
        if (fabs(nx - x) <= 2 * DBL_EPSILON * fmax(fabs(x), fabs(nd->xop)) || nx == x)
            break;
        x = nx;
        r = vo_law_force(L, k, nd->xop + x, &t) + nd->kd * x - nd->fop - kb * (d - x);
    }
    *kt = t;
    double scale = fabs(nd->fop) + kb * fabs(d) + DBL_MIN;
    return fabs(r) <= 1e-9 * scale ? x : NAN;
}

double vo_shock_node_static(const vibopt_shock *w, const vibopt_problem *lp, const vo_node *nd,
                            double d, double *tangent)
{
    (void)w;
    const vo_mount *mt = &lp->mounts[nd->m];
    double kt, x = alg_root(mt, nd, d, &kt), km = kt + nd->kd;
    if (tangent)
        *tangent = km + nd->kb > 0 ? km * nd->kb / (km + nd->kb) : 0;
    return nd->fop + nd->kb * (d - x);
}

void vo_shock_node_eval(const vibopt_shock *w, const vibopt_problem *lp, const vo_node *nd,
                        double d, double dv, double x, vo_node_eval *e)
{
    const vo_mount *mt = &lp->mounts[nd->m];
    size_t j = 3 * nd->m + (size_t)nd->a;
    e->fs = vo_attach_force(mt, nd->a, w->dop[j] + d, &e->ts, NULL);
    e->g = e->gd = e->gv = e->gx = 0;
    if (!nd->ode) {
        e->f = vo_shock_node_static(w, lp, nd, d, &e->dfd);
        e->dfv = e->dfx = 0;
        return;
    }
    double kt, F = vo_law_force(&mt->law[nd->a], mt->k[nd->a], nd->xop + x, &kt);
    double km = kt + nd->kd, kb = nd->kb, cm = nd->cm, cb = nd->cb, c = cm + cb;
    double R = nd->fop + kb * (d - x) + cb * dv - F - nd->kd * x;
    e->g = R / c;
    e->f = F + nd->kd * x + cm * e->g;
    e->dfd = cm * kb / c;
    e->dfv = cm * cb / c;
    e->dfx = (cb * km - cm * kb) / c;
    e->gd = kb / c;
    e->gv = cb / c;
    e->gx = -(kb + km) / c;
}
