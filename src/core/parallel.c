/* core/parallel.c: vo_map (serial for now; the thread pool replaces the loop). */
#include "core/error.h"
#include "core/parallel.h"

int vo_exec_workers(const vo_exec *ex)
{
    return ex && ex->jobs > 1 ? ex->jobs : 1;
}

vibopt_status vo_map(const vo_exec *ex, size_t n, size_t width, vo_item_fn fn, void *ctx,
                     double *rows, char *msg)
{
    (void)ex;
    for (size_t i = 0; i < n; i++) {
        vibopt_status st = fn(ctx, i, 0, rows + i * width, msg);
        if (st != VIBOPT_OK)
            return st;
    }
    return VIBOPT_OK;
}
