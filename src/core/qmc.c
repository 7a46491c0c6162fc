/* core/qmc.c: quasi-random points from GSL (gsl_qrng Sobol, padded by gsl_rng MT19937).
 * Why not GSL's Halton beyond 40 dimensions: with n points fewer than a dimension's prime
 * p, its values are i/p, i < n (reversehalton: 1 - i/p), all inside n/p of the interval,
 * which shrinks a 16-point sample's spread several times over; random padding keeps every
 * dimension's spread right at the price of a slower convergence there. */
#include <stdlib.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>
#include "core/qmc.h"

struct vo_qmc {
    size_t dims, nq;      /* dimensions; of them from the Sobol sequence */
    gsl_qrng *q;          /* NULL when nq == 0 */
    gsl_rng *r;           /* rotation, then the padding dimensions */
    double *shift;        /* dims rotations */
    double *uq;           /* nq scratch */
};

vo_qmc *vo_qmc_create(size_t dims, unsigned long seed, size_t stream)
{
    vo_qmc *q = calloc(1, sizeof *q);
    if (!q)
        return NULL;
    q->dims = dims;
    q->nq = dims < VO_QMC_SOBOL_MAX ? dims : VO_QMC_SOBOL_MAX;
    q->r = gsl_rng_alloc(gsl_rng_mt19937);
    q->shift = malloc((dims ? dims : 1) * sizeof *q->shift);
    q->uq = malloc((q->nq ? q->nq : 1) * sizeof *q->uq);
    if (q->nq)
        q->q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)q->nq);
    if (!q->r || !q->shift || !q->uq || (q->nq && !q->q)) {
        vo_qmc_free(q);
        return NULL;
    }
    gsl_rng_set(q->r, seed);
    for (size_t k = 0; k < stream * dims; k++)
        (void)gsl_rng_uniform(q->r);
    for (size_t d = 0; d < dims; d++)
        q->shift[d] = gsl_rng_uniform(q->r);
    return q;
}

void vo_qmc_free(vo_qmc *q)
{
    if (!q)
        return;
    gsl_qrng_free(q->q);
    gsl_rng_free(q->r);
    free(q->shift);
    free(q->uq);
    free(q);
}

void vo_qmc_next(vo_qmc *q, double *u)
{
    if (q->nq)
        gsl_qrng_get(q->q, q->uq);
    for (size_t d = 0; d < q->dims; d++) {
        double v = (d < q->nq ? q->uq[d] : gsl_rng_uniform(q->r)) + q->shift[d];
        u[d] = v >= 1 ? v - 1 : v;
    }
}

const char *vo_qmc_name(size_t dims)
{
    return dims <= VO_QMC_SOBOL_MAX ? "sobol" : "sobol+mt19937";
}
