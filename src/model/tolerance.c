/* model/tolerance.c: the tolerance sample, GSL's quasi-random sequences mapped onto the
 * mounts' and bodies' scatter (README 'Robust design'), and the perturbed problems. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_cdf.h>
#include "core/qmc.h"
#include "model/tolerance.h"

#define Z_CUT 6.0           /* a normal sample never goes beyond 6 sigma (= 2x the tolerance) */

/* The tolerance (3 sigma or half-width) of slot j of a mount or body block; 0 = none. */
static double mount_tol(const vo_tolerances *t, size_t j)
{
    return j < 3 ? t->stiffness : j < 6 ? t->position : t->orientation;
}

static double body_tol(const vo_tolerances *t, size_t j)
{
    return j == 0 ? t->mass : j == 1 ? t->inertia : t->cog;
}

static double slot_tol(const vibopt_problem *p, size_t slot)
{
    size_t mounts = VO_TOL_MOUNT * p->nmounts;
    if (slot < mounts)
        return mount_tol(&p->tol, slot % VO_TOL_MOUNT);
    return body_tol(&p->tol, (slot - mounts) % VO_TOL_BODY);
}

/* u in (0, 1) -> the parameter's deviation. */
static double deviate(const vo_tolerances *t, double tol, double u)
{
    if (t->uniform)
        return tol * (2 * u - 1);
    double lo = gsl_cdf_ugaussian_P(-Z_CUT);
    u = fmin(fmax(u, lo), 1 - lo);
    return tol / 3 * gsl_cdf_ugaussian_Pinv(u);
}

static vibopt_status fill(const vibopt_problem *p, size_t skip, size_t stream, vo_sample *s)
{
    double *u = malloc(s->dims * sizeof *u);
    vo_qmc *q = u ? vo_qmc_create(s->dims, p->robust.seed, stream) : NULL;
    if (!q) {
        free(u);
        return VIBOPT_ENOMEM;
    }
    for (size_t i = 0; i < skip; i++)
        vo_qmc_next(q, u);
    for (size_t i = 0; i < s->n; i++) {
        vo_qmc_next(q, u);
        double *row = s->delta + i * s->width;
        for (size_t slot = 0, d = 0; slot < s->width; slot++) {
            double tol = slot_tol(p, slot);
            if (tol > 0)
                row[slot] = deviate(&p->tol, tol, u[d++]);
        }
    }
    vo_qmc_free(q);
    free(u);
    return VIBOPT_OK;
}

vibopt_status vo_sample_make(const vibopt_problem *p, size_t n, size_t skip, size_t stream,
                             vo_sample *s)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    s->width = VO_TOL_MOUNT * p->nmounts + VO_TOL_BODY * p->nbodies;
    for (size_t slot = 0; slot < s->width; slot++)
        s->dims += slot_tol(p, slot) > 0;
    s->sequence = s->dims == 0 ? "none" : vo_qmc_name(s->dims);
    s->delta = calloc(n * s->width > 0 ? n * s->width : 1, sizeof *s->delta);
    if (!s->delta)
        return VIBOPT_ENOMEM;
    vibopt_status st = s->dims ? fill(p, skip, stream, s) : VIBOPT_OK;
    if (st != VIBOPT_OK)
        vo_sample_free(s);
    return st;
}

void vo_sample_free(vo_sample *s)
{
    free(s->delta);
    s->delta = NULL;
    s->n = 0;
}

const double *vo_sample_point(const vo_sample *s, size_t i) { return s->delta + i * s->width; }

void vo_tol_perturb_mounts(vo_mount *m, size_t nm, const double *point)
{
    for (size_t j = 0; j < nm; j++) {
        const double *d = point + VO_TOL_MOUNT * j;
        for (int a = 0; a < 3; a++) {
            m[j].k[a] *= 1 + d[a];
            m[j].pos[a] += d[3 + a];
        }
        /* a link's bushings (from at j - 1, to at j) turn with the rod between their
         * scattered ends (contract 10.5), their angles' scatter on top */
        if (m[j].link_end == 2 && j > 0) {
            vo_body rod = {0};
            vo_link_place(&rod, &m[j - 1], &m[j]);
            for (size_t a = 0; a < 3; a++)
                m[j - 1].orient[a] += point[VO_TOL_MOUNT * (j - 1) + 6 + a];
        }
        if (m[j].link_end != 1)
            for (int a = 0; a < 3; a++)
                m[j].orient[a] += d[6 + a];
    }
}

/* The link bodies of v placed between their bushings' scattered ends (the reader's rule:
 * COG at the midpoint, the slender rod's inertia for the new length), before the bodies'
 * own scatter. */
static void place_links(const vibopt_problem *q, vo_body *b, const double *point)
{
    for (size_t j = 0; j + 1 < q->nmounts; j++) {
        if (q->mounts[j].link_end != 1)
            continue;
        vo_mount ends[2] = {q->mounts[j], q->mounts[j + 1]};
        for (size_t e = 0; e < 2; e++)
            for (size_t a = 0; a < 3; a++)
                ends[e].pos[a] += point[VO_TOL_MOUNT * (j + e) + 3 + a];
        vo_link_place(&b[q->mounts[j].body], &ends[0], &ends[1]);
    }
}

vibopt_problem *vo_tol_sample_problem(const vibopt_problem *q, const double *point, int frozen)
{
    vibopt_problem *v = vo_problem_view(q);
    vo_body *b = v ? malloc((q->nbodies ? q->nbodies : 1) * sizeof *b) : NULL;
    if (!b) {
        vibopt_problem_free(v);
        return NULL;
    }
    memcpy(b, q->bodies, q->nbodies * sizeof *b);
    if (point)
        place_links(q, b, point);
    for (size_t i = 0; point && i < q->nbodies; i++) {
        const double *d = point + VO_TOL_MOUNT * q->nmounts + VO_TOL_BODY * i;
        b[i].mass *= 1 + d[0];
        for (int k = 0; k < 9; k++)
            b[i].J[k] *= 1 + d[1];
        for (int a = 0; a < 3; a++)
            b[i].cog[a] += d[2 + a];
    }
    v->bodies = b;
    v->tol.present = 0;
    v->robust.present = 0;
    if (frozen)
        v->design.nvars = 0;
    return v;
}

void vo_tol_sample_problem_free(vibopt_problem *v)
{
    if (!v)
        return;
    free(v->bodies);
    vibopt_problem_free(v);
}
