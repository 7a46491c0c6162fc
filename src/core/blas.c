/* core/blas.c: BLAS held to one thread (see core/blas.h). */
#include <cblas.h>
#include "core/blas.h"

void vo_blas_single_thread(void)
{
    /* the matrices here are at most a few hundred rows: threads buy nothing, and a
     * threaded reduction order made the optimum depend on OPENBLAS_NUM_THREADS */
    if (openblas_get_num_threads() != 1)
        openblas_set_num_threads(1);
}
