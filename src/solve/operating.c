/* solve/operating.c: a load case's equilibrium and the problem linearised about it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "solve/assemble_impl.h"
#include "solve/newton.h"
#include "solve/operating.h"
#include "solve/static_impl.h"

struct vo_operating {
    size_t n, nm;
    vo_newton *newton;
    vibopt_problem *view;   /* the linearised problem (owns only its mounts) */
    double *F;              /* n: the operating load case's load */
    double *q;              /* n: its equilibrium */
    int have_q;             /* q is a converged equilibrium (warm starts) */
    size_t lc;              /* the load case of the last run (VO_NONE: none) */
    size_t iterations;
};

vo_operating *vo_operating_create(const vibopt_problem *p)
{
    vo_operating *op = calloc(1, sizeof *op);
    if (!op)
        return NULL;
    op->n = 6 * p->nbodies;
    op->nm = p->nmounts;
    op->newton = vo_newton_create(p);
    op->view = vo_problem_view(p);
    op->F = calloc(op->n ? op->n : 1, sizeof(double));
    op->q = calloc(op->n ? op->n : 1, sizeof(double));
    if (!op->newton || !op->view || !op->F || !op->q) {
        vo_operating_free(op);
        return NULL;
    }
    return op;
}

void vo_operating_free(vo_operating *op)
{
    if (!op)
        return;
    vo_newton_free(op->newton);
    vibopt_problem_free(op->view);
    free(op->F);
    free(op->q);
    free(op);
}

/* The view: p's header and mounts, each axis at its tangent rate with a linear law (the
 * view IS the linearised system: a table left in it would be scaled by k / k_ref again).
 * For lc VO_NONE the mounts as written (laws and rates at zero deflection, contract 6.2). */
static void linearise(vo_operating *op, const vibopt_problem *p, size_t lc)
{
    vibopt_problem *v = op->view;
    vo_mount *mounts = v->mounts;
    memcpy(v, p, sizeof *v);
    v->is_view = 1;
    v->errmsg[0] = '\0';
    v->mounts = mounts;
    v->operating_point = lc;
    memcpy(mounts, p->mounts, op->nm * sizeof *mounts);
    for (size_t m = 0; lc != VO_NONE && m < op->nm; m++) {
        vo_mount *mt = &mounts[m];
        double d[3];
        vo_mount_local(p, &p->mounts[m], op->q, d);
        for (int a = 0; a < 3; a++) {
            double t, dm;   /* the mount's own tangent, at its share of the pair's deflection */
            vo_attach_force(&p->mounts[m], a, d[a], NULL, &dm);
            vo_law_force(&p->mounts[m].law[a], p->mounts[m].k[a], dm, &t);
            vo_law lin = {0};
            lin.kind = VO_LAW_LINEAR;
            lin.k_ref = t;
            mt->k[a] = t;
            mt->law[a] = lin;
        }
        mt->nonlinear = 0;
    }
}

void vo_operating_forget(vo_operating *op) { op->have_q = 0; }

vibopt_status vo_operating_run(vo_operating *op, const vibopt_problem *p, int warm, char *msg,
                               size_t len)
{
    return vo_operating_run_at(op, p, p->operating_point, warm, msg, len);
}

vibopt_status vo_operating_run_at(vo_operating *op, const vibopt_problem *p, size_t lc,
                                  int warm, char *msg, size_t len)
{
    if ((lc != VO_NONE && lc >= p->nloads) || 6 * p->nbodies != op->n || p->nmounts != op->nm) {
        snprintf(msg, len, "operating point: no such load case or a workspace of another size");
        return VIBOPT_EARG;
    }
    op->lc = lc;
    if (lc == VO_NONE) {   /* no operating point: q = 0, the mounts as written */
        memset(op->q, 0, op->n * sizeof(double));
        op->have_q = 0;
        op->iterations = 0;
        linearise(op, p, lc);
        return VIBOPT_OK;
    }
    vo_static_load_vector(p, &p->loads[lc], op->F);
    if (!(warm && op->have_q))
        memset(op->q, 0, op->n * sizeof(double));
    op->have_q = 0;
    char why[VO_ERRMSG_MAX / 2];
    vibopt_status st = vo_newton_solve(op->newton, p, op->F, op->q, &op->iterations, why,
                                       sizeof why);
    if (st != VIBOPT_OK) {
        snprintf(msg, len, "operating point '%s': %s", p->loads[lc].name, why);
        return st;
    }
    op->have_q = 1;
    linearise(op, p, lc);
    return VIBOPT_OK;
}

const vibopt_problem *vo_operating_view(const vo_operating *op) { return op->view; }
const double *vo_operating_q(const vo_operating *op) { return op->q; }
size_t vo_operating_iterations(const vo_operating *op) { return op->iterations; }
size_t vo_operating_load(const vo_operating *op) { return op->lc; }
