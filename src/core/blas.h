/* core/blas.h: BLAS held to one thread inside the library, the caller's count restored on return (internal). */
#ifndef VO_BLAS_H
#define VO_BLAS_H

/* vo_blas_single_thread: set OpenBLAS to one thread (OPENBLAS_NUM_THREADS and the core
 * count then change no result: a threaded BLAS may sum in another order). Idempotent. Inside
 * the library it runs between vo_blas_enter and vo_blas_leave. */
void vo_blas_single_thread(void);

/* vo_blas_enter / vo_blas_leave: the guard pair of every public call that runs BLAS or
 * LAPACK: the outermost enter (over all threads) saves the caller's OpenBLAS thread count and
 * sets one thread; the matching last leave restores the count. Nested and concurrent calls
 * (distinct handles on several threads) share the one saved count. enter returns a token for
 * leave. */
int vo_blas_enter(void);
void vo_blas_leave(int token);

/* VO_BLAS_GUARD(): the pair around a whole public function, as its first statement: enter
 * now, leave on every return (GCC's and clang's cleanup attribute). */
void vo_blas_cleanup(int *token);
#if defined(__GNUC__)
#define VO_BLAS_GUARD() \
    int vo_blas_token_ __attribute__((cleanup(vo_blas_cleanup), unused)) = vo_blas_enter()
#else
#error "VO_BLAS_GUARD needs the cleanup attribute (GCC or clang)"
#endif

#endif
