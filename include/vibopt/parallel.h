/* vibopt/parallel.h: how a run spreads its independent work (multistart runs, Monte Carlo
 * samples, study variants, Pareto points) over threads and processes (README 'On a
 * cluster'). Every result is the same for every number of threads and processes. */
#ifndef VIBOPT_PARALLEL_H
#define VIBOPT_PARALLEL_H

#include <stddef.h>
#include "vibopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A distributor: the hook through which an MPI program (vibopt-mpi's src/cli/mpi.c) lets
 * the library spread work items over processes ("ranks") without the library depending on
 * MPI. Every rank runs the same calls in the same order: the library calls the two
 * collectives below at the same points on every rank, so each callback must be collective.
 * Item i of a work list belongs to rank i % size. A callback returns 0 when done; any other
 * value makes the run fail (the communication itself failed). Threads: the library calls
 * the callbacks from the thread that made the call, never from its worker threads, one at a
 * time; handles sharing one distributor run one after another (every rank enters the
 * collectives in the same order; libvibopt(3), THREAD SAFETY). */
typedef struct vibopt_distributor {
    void *ctx;                /* passed to the callbacks */
    int rank, size;           /* this process, and how many there are (size >= 1) */
    /* allgather: rows holds n items of width doubles each; on entry this rank has filled
     * its own items (i % size == rank); on return every item holds the row its rank
     * computed, bit for bit, on every rank. */
    int (*allgather)(void *ctx, double *rows, size_t n, size_t width);
    /* agree: every rank passes its key (SIZE_MAX: nothing to report), status and message
     * (msgcap bytes, NUL-terminated); on return every rank holds the key, status and
     * message of the rank with the lowest key (ties: the lowest rank). */
    int (*agree)(void *ctx, size_t *key, int *status, char *msg, size_t msgcap);
} vibopt_distributor;

/* vibopt_default_jobs: the number of online CPUs (sysconf(_SC_NPROCESSORS_ONLN)), at
 * least 1: the default thread count of the command. */
VIBOPT_API int vibopt_default_jobs(void);

#ifdef __cplusplus
}
#endif

#endif
