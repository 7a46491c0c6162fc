/* core/blas.c: BLAS held to one thread inside the library, the caller's count restored on
 * return (see core/blas.h). */
#include <pthread.h>
#include <cblas.h>
#include "core/blas.h"

static pthread_mutex_t guard_lock = PTHREAD_MUTEX_INITIALIZER;
static unsigned long guard_depth; /* library calls running now, over every thread */
static int guard_saved;           /* the caller's thread count at the outermost enter */

void vo_blas_single_thread(void)
{
    /* the matrices here are at most a few hundred rows: threads buy nothing, and a
     * threaded reduction order made the optimum depend on OPENBLAS_NUM_THREADS */
    if (openblas_get_num_threads() != 1)
        openblas_set_num_threads(1);
}

int vo_blas_enter(void)
{
    pthread_mutex_lock(&guard_lock);
    if (guard_depth++ == 0) {
        guard_saved = openblas_get_num_threads();
        if (guard_saved != 1)
            openblas_set_num_threads(1);
    }
    pthread_mutex_unlock(&guard_lock);
    return 1;
}

void vo_blas_leave(int token)
{
    if (!token)
        return;
    pthread_mutex_lock(&guard_lock);
    if (guard_depth && --guard_depth == 0 && guard_saved > 1)
        openblas_set_num_threads(guard_saved);
    pthread_mutex_unlock(&guard_lock);
}

void vo_blas_cleanup(int *token) { vo_blas_leave(*token); }
