/* core/blas.h: BLAS held to one thread, so that a result cannot depend on the environment (internal). */
#ifndef VO_BLAS_H
#define VO_BLAS_H

/* vo_blas_single_thread: set OpenBLAS to one thread (OPENBLAS_NUM_THREADS and the core
 * count then change no result: a threaded BLAS may sum in another order). Idempotent. */
void vo_blas_single_thread(void);

#endif
