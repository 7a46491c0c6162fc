/* core/parallel.c: vo_map, a map of work items over POSIX threads and MPI ranks.
 *
 * Threads: one pool per outermost vo_map call, on its caller's stack: jobs - 1 tokens,
 * each the right to start a helper thread. A map (outermost or nested inside an item)
 * starts a helper whenever it hands out an item while a token is free and items remain,
 * and a token that comes back goes at once to the newest map still holding items, so the
 * threads a finished outer map no longer needs go to the nested maps still running (a
 * study's last variant gets both cores for its multistart the moment the other variants
 * end, not when its own next run begins). The pool is found by nested maps through a
 * thread-local pointer set only while a map runs: no state outlives a call. Rows are
 * written by the item alone, so the schedule never shows. */
#include <limits.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "core/blas.h"
#include "core/error.h"
#include "core/parallel.h"

/* Helper threads one map may start (the stack array below); more jobs still count for the
 * workspaces, and the other maps of the pool may use the rest. */
#define VO_MAP_HELPERS 1023

struct vo_run;

typedef struct vo_pool {
    pthread_mutex_t lock;
    pthread_cond_t freed;     /* a token came back */
    int jobs;                 /* threads in all, the outermost caller's included */
    int tokens;               /* helper threads that may still be started */
    struct vo_run *open;      /* the maps that may still start helpers, newest first */
} vo_pool;

/* One vo_map call (outermost or nested). */
typedef struct vo_run {
    vo_pool *pool;
    size_t n, width;
    const size_t *items;      /* the items of this rank (NULL: 0 .. n-1) */
    size_t nitems;
    vo_item_fn fn;
    vo_done_fn done;
    void *ctx;
    double *rows;
    size_t next;              /* next position in the item list */
    size_t fail;              /* lowest failing item (SIZE_MAX: none) */
    vibopt_status fail_st;
    char *msg;
    int nhelpers;             /* started (all joined before the call returns) */
    int maxhelpers;           /* min(pool->jobs - 1, VO_MAP_HELPERS) */
    int closed;               /* an item was refused: no helper starts any more */
    struct vo_run *older;     /* the pool's open list */
    pthread_t threads[VO_MAP_HELPERS];  /* on the stack: a map allocates nothing */
} vo_run;

/* The pool of the map this thread is working in (NULL outside any map, or in a serial
 * one), and how deep in items this thread is (a serial map's items count too): only a
 * map outside every item may use the ranks. */
static _Thread_local vo_pool *tls_pool;
static _Thread_local int tls_depth;

/* The lock of vo_serial_lock: state of the process because what it guards (PLplot) is. */
static pthread_mutex_t serial_lock = PTHREAD_MUTEX_INITIALIZER;

void vo_serial_lock(void) { pthread_mutex_lock(&serial_lock); }
void vo_serial_unlock(void) { pthread_mutex_unlock(&serial_lock); }

int vibopt_default_jobs(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 1 ? (n > INT_MAX ? INT_MAX : (int)n) : 1;
}

static int exec_jobs(const vo_exec *ex) { return ex && ex->jobs > 1 ? ex->jobs : 1; }

int vo_exec_workers(const vo_exec *ex)
{
    return tls_pool ? tls_pool->jobs : exec_jobs(ex);
}

int vo_exec_nested(void) { return tls_pool != NULL || tls_depth > 0; }

static int distributed(const vo_exec *ex)
{
    return ex && ex->dist && ex->dist->size > 1 && !vo_exec_nested();
}

int vo_exec_writer(const vo_exec *ex)
{
    return !ex || !ex->dist || ex->dist->rank == 0;
}

static void *helper_main(void *arg);

/* r may take one more helper now (under the pool's lock). */
static int wants_helper(const vo_run *r)
{
    return !r->closed && r->next < r->nitems && r->nhelpers < r->maxhelpers;
}

/* Start a helper for r (a token is taken; under the pool's lock); on failure the token
 * goes back to the waiters, not to another map (a thread that cannot start now would fail
 * again). */
static void start_helper(vo_run *r)
{
    if (pthread_create(&r->threads[r->nhelpers], NULL, helper_main, r) == 0) {
        r->nhelpers++; /* changed under the lock only, and never after r is closed */
        return;
    }
    r->pool->tokens++;
    pthread_cond_signal(&r->pool->freed);
}

/* A token back to the pool: to the newest open map that has items left, or to the waiters. */
static void give_token(vo_pool *pool)
{
    pthread_mutex_lock(&pool->lock);
    vo_run *r = pool->open;
    while (r && !wants_helper(r))
        r = r->older;
    if (r) {
        start_helper(r);
    } else {
        pool->tokens++;
        pthread_cond_signal(&pool->freed);
    }
    pthread_mutex_unlock(&pool->lock);
}

/* Take r off the pool's open list (under the lock): it starts no helper from now on. */
static void close_run(vo_run *r)
{
    if (r->closed)
        return;
    r->closed = 1;
    for (vo_run **p = &r->pool->open; *p; p = &(*p)->older)
        if (*p == r) {
            *p = r->older;
            break;
        }
}

/* Take the next item (SIZE_MAX: none left, or past the lowest failure: those items cannot
 * change the outcome) and, when a token is free and items remain, start a helper. */
static size_t take(vo_run *r)
{
    pthread_mutex_lock(&r->pool->lock);
    size_t i = SIZE_MAX;
    if (r->next < r->nitems) {
        size_t k = r->next++;
        i = r->items ? r->items[k] : k;
        if (i > r->fail)
            i = SIZE_MAX;
    }
    if (i == SIZE_MAX) {
        close_run(r);
    } else if (r->pool->tokens > 0 && wants_helper(r)) {
        r->pool->tokens--;
        start_helper(r);
    }
    pthread_mutex_unlock(&r->pool->lock);
    return i;
}

/* Work on r's items as worker w until none is left. */
static void participate(vo_run *r, int w)
{
    char msg[VO_ERRMSG_MAX];
    size_t i;
    while ((i = take(r)) != SIZE_MAX) {
        msg[0] = '\0';
        double *row = r->rows + i * r->width;
        tls_depth++;
        vibopt_status st = r->fn(r->ctx, i, w, row, msg);
        tls_depth--;
        pthread_mutex_lock(&r->pool->lock);
        if (st != VIBOPT_OK && i < r->fail) {
            r->fail = i;
            r->fail_st = st;
            memcpy(r->msg, msg, VO_ERRMSG_MAX);
            r->msg[VO_ERRMSG_MAX - 1] = '\0';
        } else if (st == VIBOPT_OK && r->done) {
            r->done(r->ctx, i, row);
        }
        pthread_mutex_unlock(&r->pool->lock);
    }
}

/* A helper's worker index: its slot + 1 (the map's caller is worker 0). */
static void *helper_main(void *arg)
{
    vo_run *r = arg;
    pthread_mutex_lock(&r->pool->lock);
    int w = 0;
    for (int k = 0; k < r->nhelpers; k++)
        if (pthread_equal(r->threads[k], pthread_self()))
            w = k + 1;
    pthread_mutex_unlock(&r->pool->lock);
    tls_pool = r->pool;
    participate(r, w);
    give_token(r->pool);
    return NULL;
}

/* Run the items of r on this thread and on helpers, then join the helpers. While it waits
 * for them the caller's thread is idle: its token is lent to the pool, so that a nested
 * map still running on a helper (a study's longest variant, a start's tolerance sample)
 * can start a thread in its place; it takes a token back before it goes on, so that no
 * more than jobs threads ever work at once. */
static void run_items(vo_run *r)
{
    pthread_mutex_lock(&r->pool->lock);
    r->older = r->pool->open;
    r->pool->open = r;
    pthread_mutex_unlock(&r->pool->lock);
    participate(r, 0); /* returns once take closed r: nhelpers is final */
    if (r->nhelpers == 0)
        return;
    give_token(r->pool);
    for (int k = 0; k < r->nhelpers; k++)
        pthread_join(r->threads[k], NULL);
    pthread_mutex_lock(&r->pool->lock);
    while (r->pool->tokens == 0)
        pthread_cond_wait(&r->pool->freed, &r->pool->lock);
    r->pool->tokens--;
    pthread_mutex_unlock(&r->pool->lock);
}

/* The items of this rank, i % size == rank (NULL when out of memory: *count 0). */
static size_t *rank_items(const vibopt_distributor *d, size_t n, size_t *count)
{
    size_t rank = (size_t)d->rank, size = (size_t)d->size;
    size_t m = n > rank ? (n - rank + size - 1) / size : 0;
    size_t *it = malloc((m ? m : 1) * sizeof *it);
    *count = it ? m : 0;
    for (size_t k = 0; it && k < m; k++)
        it[k] = rank + k * size;
    return it;
}

/* Run r on this thread's pool, or on a fresh one when this is the outermost map. */
static void run_on_pool(vo_run *r, int jobs)
{
    vo_pool own;
    int outer = tls_pool == NULL;
    if (outer) {
        /* BLAS one thread per worker, set before any helper exists (the setting is the
         * process's: setting it while workers call BLAS would race) */
        vo_blas_single_thread();
        pthread_mutex_init(&own.lock, NULL);
        pthread_cond_init(&own.freed, NULL);
        own.jobs = jobs;
        own.tokens = jobs - 1;
        own.open = NULL;
        tls_pool = &own;
    }
    r->pool = tls_pool;
    r->maxhelpers = r->pool->jobs - 1 < VO_MAP_HELPERS ? r->pool->jobs - 1 : VO_MAP_HELPERS;
    run_items(r);
    if (outer) {
        tls_pool = NULL;
        pthread_mutex_destroy(&own.lock);
        pthread_cond_destroy(&own.freed);
    }
}

/* The ranks' rows and outcome, made the same on every rank. */
static vibopt_status gather(const vibopt_distributor *d, vo_run *r, char *msg)
{
    size_t key = r->fail;
    int st = (int)r->fail_st;
    /* the rows first, also after a failure: those up to the lowest failing item are kept */
    if (d->allgather(d->ctx, r->rows, r->n, r->width) != 0)
        return vo_set_error(msg, VIBOPT_EIO, "MPI: the ranks could not exchange their results");
    if (d->agree(d->ctx, &key, &st, msg, VO_ERRMSG_MAX) != 0)
        return vo_set_error(msg, VIBOPT_EIO, "MPI: the ranks could not exchange their status");
    return key != SIZE_MAX ? (vibopt_status)st : VIBOPT_OK;
}

vibopt_status vo_map_notify(const vo_exec *ex, size_t n, size_t width, vo_item_fn fn,
                            vo_done_fn done, void *ctx, double *rows, char *msg)
{
    vo_run r;
    memset(&r, 0, offsetof(vo_run, threads)); /* the thread slots are written as used */
    r.n = r.nitems = n;
    r.width = width;
    r.fn = fn;
    r.done = done;
    r.ctx = ctx;
    r.rows = rows;
    r.fail = SIZE_MAX;
    r.fail_st = VIBOPT_OK;
    r.msg = msg;
    int spread = distributed(ex);
    size_t *mine = NULL;
    if (spread && !(mine = rank_items(ex->dist, n, &r.nitems)))
        r.fail = 0, r.fail_st = vo_set_error(msg, VIBOPT_ENOMEM, "out of memory");
    r.items = mine;
    if (r.fail == SIZE_MAX && (exec_jobs(ex) > 1 || tls_pool))
        run_on_pool(&r, exec_jobs(ex));
    else if (r.fail == SIZE_MAX) { /* serial: no pool, no thread-local state */
        for (size_t k = 0; k < r.nitems && r.fail == SIZE_MAX; k++) {
            size_t i = mine ? mine[k] : k;
            tls_depth++;
            vibopt_status st = fn(ctx, i, 0, rows + i * width, msg);
            tls_depth--;
            if (st != VIBOPT_OK)
                r.fail = i, r.fail_st = st;
            else if (done)
                done(ctx, i, rows + i * width);
        }
    }
    free(mine);
    if (spread)
        return gather(ex->dist, &r, msg);
    return r.fail_st;
}

vibopt_status vo_map(const vo_exec *ex, size_t n, size_t width, vo_item_fn fn, void *ctx,
                     double *rows, char *msg)
{
    return vo_map_notify(ex, n, width, fn, NULL, ctx, rows, msg);
}

vibopt_status vo_exec_agree(const vo_exec *ex, vibopt_status st, char *msg)
{
    if (!ex || !ex->dist || ex->dist->size <= 1 || vo_exec_nested())
        return st;
    const vibopt_distributor *d = ex->dist;
    size_t key = st == VIBOPT_OK ? SIZE_MAX : (size_t)d->rank;
    int s = (int)st;
    if (st == VIBOPT_OK)
        msg[0] = '\0';
    if (d->agree(d->ctx, &key, &s, msg, VO_ERRMSG_MAX) != 0)
        return vo_set_error(msg, VIBOPT_EIO, "MPI: the ranks could not exchange their status");
    return key == SIZE_MAX ? VIBOPT_OK : (vibopt_status)s;
}
