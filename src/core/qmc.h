/* core/qmc.h: the quasi-random points behind the tolerance sample and the multistart's
 * start points: GSL's Sobol sequence on the first 40 dimensions (its limit), padded with
 * MT19937 draws beyond, every dimension rotated (Cranley-Patterson) by a draw of the same
 * generator, so one seed fixes everything (README 'Same file, same seed, same numbers'). */
#ifndef VO_QMC_H
#define VO_QMC_H

#include <stddef.h>

#define VO_QMC_SOBOL_MAX 40     /* GSL's Sobol dimensions; beyond them, pseudo-random */

typedef struct vo_qmc vo_qmc;

/* vo_qmc_create: a sequence of dims >= 1 dimensions; the generator is seeded with seed and
 * its stream-th block of dims draws are the rotation (stream 0, 1, ...: independent
 * rotations of the same sequence). NULL when out of memory. */
vo_qmc *vo_qmc_create(size_t dims, unsigned long seed, size_t stream);
void vo_qmc_free(vo_qmc *q);

/* vo_qmc_next: the next point into u (dims values in [0, 1)). */
void vo_qmc_next(vo_qmc *q, double *u);

/* vo_qmc_name: "sobol" when dims <= 40, else "sobol+mt19937". */
const char *vo_qmc_name(size_t dims);

#endif
