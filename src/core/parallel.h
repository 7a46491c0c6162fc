/* core/parallel.h: the one way vibopt spreads independent work items (multistart runs,
 * Monte Carlo samples, study variants, Pareto points) over threads and, in the MPI build,
 * over processes (contract 9). An item's result is a fixed-width row of doubles, so the
 * rows can be gathered from anywhere bit for bit: every output is built from the rows in
 * item order, which makes it independent of the number of workers. */
#ifndef VO_PARALLEL_H
#define VO_PARALLEL_H

#include <stddef.h>
#include "vibopt/status.h"
#include "vibopt/parallel.h"

/* One item: fill row (width doubles) for item i, using the workspaces of worker w
 * (0 <= w < vo_exec_workers(ex)); a failure returns its status and writes its message
 * into msg (VO_ERRMSG_MAX bytes). Must not touch state shared with other items. */
typedef vibopt_status (*vo_item_fn)(void *ctx, size_t i, int w, double *row, char *msg);

/* Told when item i has ended well (row filled); called one at a time, in the order the
 * items end, on the thread that ran the item; for progress reports, never for results. */
typedef void (*vo_done_fn)(void *ctx, size_t i, const double *row);

/* How work is spread: jobs threads in this process (>= 1) and, when dist is not NULL, the
 * processes of an MPI run. */
typedef struct vo_exec {
    int jobs;                       /* threads, >= 1 */
    const vibopt_distributor *dist; /* NULL: this process alone (borrowed) */
} vo_exec;

/* vo_exec_workers: how many per-worker workspaces a caller of vo_map must provide (>= 1).
 * Inside an item of another vo_map (a nested map) it is the outer map's thread count:
 * call it where vo_map is called. */
int vo_exec_workers(const vo_exec *ex);

/* vo_map: rows[i * width ...] = item i for i < n. On failure the status and message of the
 * lowest failing item (msg, VO_ERRMSG_MAX bytes), whatever the scheduling; the rows of
 * the items up to that one hold what the items wrote, the others are undefined (items past
 * a failure may not run). ex NULL: serial.
 * Threads: the calling thread is worker 0 and up to jobs - 1 helper threads take the
 * items in increasing order as they become free. A vo_map called from inside an item
 * shares the outer map's threads (it gets a helper only when one is idle) and is never
 * spread over processes.
 * Processes (ex->dist, outermost maps only): item i runs on rank i % size, the rows are
 * all-gathered, and every rank returns the same rows, status and message; so every rank
 * must make the same vo_map calls in the same order. */
vibopt_status vo_map(const vo_exec *ex, size_t n, size_t width, vo_item_fn fn, void *ctx,
                     double *rows, char *msg);

/* vo_map_notify: vo_map, and done (may be NULL) called as each item ends well. */
vibopt_status vo_map_notify(const vo_exec *ex, size_t n, size_t width, vo_item_fn fn,
                            vo_done_fn done, void *ctx, double *rows, char *msg);

/* vo_exec_agree: in an MPI run, make every rank return the same status and message: the
 * failure of the lowest failing rank, else VIBOPT_OK (st and msg, VO_ERRMSG_MAX bytes, are
 * this rank's on entry). Also a barrier. ex NULL or no dist: st unchanged. Collective. */
vibopt_status vo_exec_agree(const vo_exec *ex, vibopt_status st, char *msg);

/* vo_exec_writer: 1 when this process writes the output files (rank 0, or no MPI). */
int vo_exec_writer(const vo_exec *ex);

/* vo_exec_nested: 1 inside an item of a running vo_map (on any of its threads). */
int vo_exec_nested(void);

/* vo_serial_lock / vo_serial_unlock: the process's one lock, around calls into a library
 * that keeps global state and so must never run on two threads at once (PLplot's current
 * stream: report/plot.c holds it from vo_plot_begin to vo_plot_end). Not recursive. */
void vo_serial_lock(void);
void vo_serial_unlock(void);

#endif
