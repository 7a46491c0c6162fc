/* core/parallel.h: the one way vibopt spreads independent work items (multistart runs,
 * Monte Carlo samples, study variants, Pareto points) over threads and, in the MPI build,
 * over processes (contract 9). An item's result is a fixed-width row of doubles, so the
 * rows can be gathered from anywhere bit for bit: every output is built from the rows in
 * item order, which makes it independent of the number of workers. */
#ifndef VO_PARALLEL_H
#define VO_PARALLEL_H

#include <stddef.h>
#include "vibopt/status.h"

/* One item: fill row (width doubles) for item i, using the workspaces of worker w
 * (0 <= w < vo_exec_workers(ex)); a failure returns its status and writes its message
 * into msg (VO_ERRMSG_MAX bytes). Must not touch state shared with other items. */
typedef vibopt_status (*vo_item_fn)(void *ctx, size_t i, int w, double *row, char *msg);

/* How work is spread: jobs threads in this process (>= 1). */
typedef struct vo_exec {
    int jobs;             /* threads, >= 1 */
} vo_exec;

/* vo_exec_workers: how many per-worker workspaces a caller must provide (>= 1). */
int vo_exec_workers(const vo_exec *ex);

/* vo_map: rows[i * width ...] = item i for i < n. On failure the status and message of the
 * lowest failing item (msg, VO_ERRMSG_MAX bytes), whatever the scheduling. ex NULL: serial. */
vibopt_status vo_map(const vo_exec *ex, size_t n, size_t width, vo_item_fn fn, void *ctx,
                     double *rows, char *msg);

#endif
