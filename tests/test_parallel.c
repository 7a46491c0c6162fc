/* test_parallel.c: vo_map (core/parallel.c): the same rows and the same failure for every
 * thread count, nested maps sharing the threads, and the distributor protocol with three
 * in-process "ranks" (threads standing in for MPI processes). */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>
#include "core/error.h"
#include "core/parallel.h"
#include "vibopt.h"

#define N 41
#define W 3

typedef struct items {
    int workers;              /* vo_exec_workers where the map was called */
    int bad_worker;           /* set when an item saw a worker index out of range */
    size_t fail_a, fail_b;    /* items that fail (SIZE_MAX: none) */
} items;

/* A row that depends on i alone, some work so that the threads overlap. */
static vibopt_status item(void *ctx, size_t i, int w, double *row, char *msg)
{
    items *c = ctx;
    if (w < 0 || w >= c->workers)
        c->bad_worker = 1;
    double s = 0;
    for (int k = 1; k < 20000; k++)
        s += sin(2.385 * (double)i + 1e-3 * k) / k;
    row[0] = (double)i;
    row[1] = s;
    row[2] = exp(-0.137 * (double)i);
    if (i == c->fail_a || i == c->fail_b)
        return vo_set_error(msg, i == c->fail_a ? VIBOPT_ENUMERIC : VIBOPT_EIO,
                            "item %zu failed", i);
    return VIBOPT_OK;
}

static void map_rows(int jobs, double *rows, size_t fa, size_t fb, vibopt_status *st,
                     char *msg)
{
    vo_exec ex = {jobs, NULL};
    items c = {vo_exec_workers(&ex), 0, fa, fb};
    assert_int_equal(c.workers, jobs);
    *st = vo_map(&ex, N, W, item, &c, rows, msg);
    assert_int_equal(c.bad_worker, 0);
}

static void map_should_give_the_same_rows_for_every_thread_count(void **state)
{
    (void)state;
    double ref[N * W], rows[N * W];
    char msg[VO_ERRMSG_MAX] = "";
    vibopt_status st;
    map_rows(1, ref, SIZE_MAX, SIZE_MAX, &st, msg);
    assert_int_equal(st, VIBOPT_OK);
    for (int jobs = 2; jobs <= 9; jobs += 7) {
        memset(rows, 0, sizeof rows);
        map_rows(jobs, rows, SIZE_MAX, SIZE_MAX, &st, msg);
        assert_int_equal(st, VIBOPT_OK);
        assert_memory_equal(ref, rows, sizeof rows);
    }
    assert_int_equal(vo_exec_nested(), 0);
}

static void map_should_report_the_lowest_failing_item_whatever_the_schedule(void **state)
{
    (void)state;
    double rows[N * W];
    for (int jobs = 1; jobs <= 7; jobs += 3) {
        char msg[VO_ERRMSG_MAX] = "";
        vibopt_status st;
        map_rows(jobs, rows, 17, 6, &st, msg); /* 6 (EIO) is lower than 17 (ENUMERIC) */
        assert_int_equal(st, VIBOPT_EIO);
        assert_string_equal(msg, "item 6 failed");
        for (size_t i = 0; i <= 6; i++) /* the rows up to the failure are kept */
            assert_true(rows[i * W] == (double)i);
    }
}

/* An outer item runs an inner map (a study variant's multistart inside the study). */
typedef struct outer {
    int workers;
    int bad;
    double inner[5][N * W];
} outer;

static vibopt_status outer_item(void *ctx, size_t i, int w, double *row, char *msg)
{
    outer *o = ctx;
    vo_exec serial = {1, NULL};
    items c = {vo_exec_workers(&serial), 0, SIZE_MAX, SIZE_MAX};
    if (w >= o->workers || c.workers != o->workers || !vo_exec_nested())
        o->bad = 1; /* a nested map shares the outer map's threads */
    vibopt_status st = vo_map(&serial, N, W, item, &c, o->inner[i], msg);
    if (c.bad_worker)
        o->bad = 1;
    row[0] = o->inner[i][(N - 1) * W + 1];
    return st;
}

static void nested_maps_should_share_the_threads_and_keep_their_rows(void **state)
{
    (void)state;
    double ref[N * W];
    char msg[VO_ERRMSG_MAX] = "";
    vibopt_status st;
    map_rows(1, ref, SIZE_MAX, SIZE_MAX, &st, msg);
    static outer o;
    for (int jobs = 1; jobs <= 4; jobs += 3) {
        memset(&o, 0, sizeof o);
        vo_exec ex = {jobs, NULL};
        o.workers = vo_exec_workers(&ex);
        double rows[5];
        assert_int_equal(vo_map(&ex, 5, 1, outer_item, &o, rows, msg), VIBOPT_OK);
        assert_int_equal(o.bad, 0);
        for (int i = 0; i < 5; i++)
            assert_memory_equal(o.inner[i], ref, sizeof ref);
    }
}

/* ---- a caller out of items lends its thread ---- */

#define LEND_ITEMS 24
typedef struct lend {
    pthread_mutex_t lock;
    int active, most;                     /* items running at once, the most seen */
    pthread_t who[LEND_ITEMS];            /* the thread of each inner item */
} lend;

static vibopt_status lend_inner(void *ctx, size_t i, int w, double *row, char *msg)
{
    lend *l = ctx;
    (void)w;
    (void)msg;
    pthread_mutex_lock(&l->lock);
    l->who[i] = pthread_self();
    if (++l->active > l->most)
        l->most = l->active;
    pthread_mutex_unlock(&l->lock);
    struct timespec ms = {0, 5000000};
    nanosleep(&ms, NULL);
    pthread_mutex_lock(&l->lock);
    l->active--;
    pthread_mutex_unlock(&l->lock);
    row[0] = (double)i;
    return VIBOPT_OK;
}

/* Item 0 is short (the map's caller takes it), item 1 a nested map of many short items
 * (the helper takes it): once the caller has no item left its thread must serve the nested
 * map, and never more than jobs items run at once. */
static vibopt_status lend_outer(void *ctx, size_t i, int w, double *row, char *msg)
{
    lend *l = ctx;
    (void)w;
    row[0] = 0;
    if (i == 0) { /* long enough for the helper to have taken item 1 */
        struct timespec t = {0, 20000000};
        nanosleep(&t, NULL);
        return VIBOPT_OK;
    }
    double rows[LEND_ITEMS];
    return vo_map(NULL, LEND_ITEMS, 1, lend_inner, l, rows, msg);
}

static void a_caller_out_of_items_should_lend_its_thread_to_a_nested_map(void **state)
{
    (void)state;
    static lend l;
    memset(&l, 0, sizeof l);
    pthread_mutex_init(&l.lock, NULL);
    vo_exec ex = {2, NULL};
    double rows[2];
    char msg[VO_ERRMSG_MAX] = "";
    assert_int_equal(vo_map(&ex, 2, 1, lend_outer, &l, rows, msg), VIBOPT_OK);
    int threads = 1;
    for (int i = 1; i < LEND_ITEMS; i++)
        if (!pthread_equal(l.who[i], l.who[0]))
            threads = 2;
    assert_int_equal(threads, 2);
    assert_int_equal(l.most, 2);
    pthread_mutex_destroy(&l.lock);
}

/* ---- a token that comes back goes to a running map at once ---- */

typedef struct prompt {
    pthread_mutex_t lock;
    int first_running;                    /* inner item 0 (the long one) is under way */
    int overlapped;                       /* another inner item started meanwhile */
} prompt;

static vibopt_status prompt_inner(void *ctx, size_t i, int w, double *row, char *msg)
{
    prompt *c = ctx;
    (void)w;
    (void)msg;
    pthread_mutex_lock(&c->lock);
    if (i == 0)
        c->first_running = 1;
    else if (c->first_running)
        c->overlapped = 1;
    pthread_mutex_unlock(&c->lock);
    struct timespec t = {0, i == 0 ? 300000000 : 5000000};
    nanosleep(&t, NULL);
    pthread_mutex_lock(&c->lock);
    if (i == 0)
        c->first_running = 0;
    pthread_mutex_unlock(&c->lock);
    row[0] = (double)i;
    return VIBOPT_OK;
}

/* Item 1's nested map starts while no token is free, on its long first item; when the
 * caller ends item 0 its thread must take the nested map's next item then, not once the
 * long item is over (a study's last variant inside its first long multistart run). */
static vibopt_status prompt_outer(void *ctx, size_t i, int w, double *row, char *msg)
{
    (void)w;
    row[0] = 0;
    if (i == 0) {
        struct timespec t = {0, 30000000};
        nanosleep(&t, NULL);
        return VIBOPT_OK;
    }
    double rows[3];
    return vo_map(NULL, 3, 1, prompt_inner, ctx, rows, msg);
}

static void a_returned_token_should_go_to_a_running_map_at_once(void **state)
{
    (void)state;
    static prompt c;
    memset(&c, 0, sizeof c);
    pthread_mutex_init(&c.lock, NULL);
    vo_exec ex = {2, NULL};
    double rows[2];
    char msg[VO_ERRMSG_MAX] = "";
    assert_int_equal(vo_map(&ex, 2, 1, prompt_outer, &c, rows, msg), VIBOPT_OK);
    assert_int_equal(c.overlapped, 1);
    pthread_mutex_destroy(&c.lock);
}

/* ---- three ranks in one process: each a thread with its own distributor ---- */

#define RANKS 3
typedef struct fake_world {
    pthread_barrier_t bar;
    double rows[N * W];
    size_t key[RANKS];
    int status[RANKS];
    char msg[RANKS][VO_ERRMSG_MAX];
} fake_world;

typedef struct fake_rank {
    fake_world *world;
    int rank;
    vibopt_distributor d;
    double rows[N * W];
    vibopt_status st;
    char msg[VO_ERRMSG_MAX];
    size_t fa, fb;
} fake_rank;

static int fake_allgather(void *ctx, double *rows, size_t n, size_t width)
{
    fake_rank *r = ctx;
    fake_world *wd = r->world;
    for (size_t i = (size_t)r->rank; i < n; i += RANKS)
        memcpy(wd->rows + i * width, rows + i * width, width * sizeof *rows);
    pthread_barrier_wait(&wd->bar);
    memcpy(rows, wd->rows, n * width * sizeof *rows);
    pthread_barrier_wait(&wd->bar);
    return 0;
}

static int fake_agree(void *ctx, size_t *key, int *status, char *msg, size_t cap)
{
    fake_rank *r = ctx;
    fake_world *wd = r->world;
    wd->key[r->rank] = *key;
    wd->status[r->rank] = *status;
    snprintf(wd->msg[r->rank], sizeof wd->msg[r->rank], "%s", msg);
    pthread_barrier_wait(&wd->bar);
    int best = 0;
    for (int k = 1; k < RANKS; k++)
        if (wd->key[k] < wd->key[best])
            best = k;
    *key = wd->key[best];
    if (*key != SIZE_MAX) {
        *status = wd->status[best];
        snprintf(msg, cap, "%s", wd->msg[best]);
    }
    pthread_barrier_wait(&wd->bar);
    return 0;
}

static void *fake_main(void *arg)
{
    fake_rank *r = arg;
    vo_exec ex = {2, &r->d};
    items c = {vo_exec_workers(&ex), 0, r->fa, r->fb};
    r->st = vo_map(&ex, N, W, item, &c, r->rows, r->msg);
    return NULL;
}

static void run_ranks(fake_rank *rk, size_t fa, size_t fb)
{
    static fake_world wd;
    memset(&wd, 0, sizeof wd);
    pthread_barrier_init(&wd.bar, NULL, RANKS);
    pthread_t t[RANKS];
    for (int k = 0; k < RANKS; k++) {
        memset(&rk[k], 0, sizeof rk[k]);
        rk[k].world = &wd;
        rk[k].rank = k;
        rk[k].fa = fa;
        rk[k].fb = fb;
        vibopt_distributor d = {&rk[k], k, RANKS, fake_allgather, fake_agree};
        rk[k].d = d;
        pthread_create(&t[k], NULL, fake_main, &rk[k]);
    }
    for (int k = 0; k < RANKS; k++)
        pthread_join(t[k], NULL);
    pthread_barrier_destroy(&wd.bar);
}

static void ranks_should_all_get_every_row_and_the_lowest_failure(void **state)
{
    (void)state;
    double ref[N * W];
    char msg[VO_ERRMSG_MAX] = "";
    vibopt_status st;
    map_rows(1, ref, SIZE_MAX, SIZE_MAX, &st, msg);
    static fake_rank rk[RANKS];
    run_ranks(rk, SIZE_MAX, SIZE_MAX);
    for (int k = 0; k < RANKS; k++) {
        assert_int_equal(rk[k].st, VIBOPT_OK);
        assert_memory_equal(rk[k].rows, ref, sizeof ref);
    }
    run_ranks(rk, 9, 4); /* item 4 runs on rank 1, item 9 on rank 0 */
    for (int k = 0; k < RANKS; k++) {
        assert_int_equal(rk[k].st, VIBOPT_EIO);
        assert_string_equal(rk[k].msg, "item 4 failed");
    }
}

/* ---- the multistart: the same result for every thread count ---- */

/* parts[m]: the part chosen for mount m (names in p's catalogue, which outlives h) */
static void optimise(vibopt_problem *p, const char *alg, size_t budget, int jobs,
                     vibopt_optimize_result *out, vibopt_opt_point *hist, double *vars,
                     const char **parts)
{
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_set_algorithm(h, alg), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_max_evaluations(h, budget), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_starts(h, 9), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_jobs(h, jobs), VIBOPT_OK);
    vibopt_status st = vibopt_optimize_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    *out = *r;
    memcpy(hist, r->history, r->nhistory * sizeof *hist);
    for (size_t i = 0; i < r->nvars; i++)
        vars[i] = r->vars[i].final;
    assert_true(r->nmounts <= 16);
    for (size_t m = 0; m < r->nmounts; m++)
        parts[m] = r->parts[m];
    out->parts = NULL; /* freed with h */
    vibopt_optimize_free(h);
}

/* engine.problem has a catalogue: its part combinations go side by side as well */
static void multistart_and_catalogue_should_not_depend_on_the_thread_count(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "../problems/engine.problem"), VIBOPT_OK);
    /* a roomy budget; one so tight that the starts' shares interact (10 runs of at least
     * 50 evaluations in 420); a gradient method whose evaluations come in batches */
    const char *algs[] = {"auto", "auto", "LD_MMA"};
    size_t budgets[] = {2000, 420, 900};
    static vibopt_opt_point h1[VIBOPT_HISTORY_MAX], h2[VIBOPT_HISTORY_MAX];
    double v1[64], v2[64];
    const char *pa1[16], *pa2[16];
    for (int c = 0; c < 3; c++) {
        vibopt_optimize_result r1, r2;
        optimise(p, algs[c], budgets[c], 1, &r1, h1, v1, pa1);
        assert_true(r1.evaluations <= budgets[c] + 64); /* + the catalogue's re-checks */
        for (int jobs = 2; jobs <= 5; jobs += 3) {
            optimise(p, algs[c], budgets[c], jobs, &r2, h2, v2, pa2);
            assert_int_equal(r1.evaluations, r2.evaluations);
            assert_int_equal(r1.runs, r2.runs);
            assert_int_equal(r1.nhistory, r2.nhistory);
            assert_memory_equal(h1, h2, r1.nhistory * sizeof *h1);
            assert_memory_equal(v1, v2, r1.nvars * sizeof *v1);
            assert_memory_equal(&r1.final.objective, &r2.final.objective, sizeof(double));
            assert_string_equal(r1.stop_reason, r2.stop_reason);
            assert_true(r1.has_catalogue && r2.has_catalogue);
            for (size_t m = 0; m < r1.nmounts; m++) {
                assert_non_null(pa1[m]);
                assert_ptr_equal(pa1[m], pa2[m]);
            }
        }
    }
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(map_should_give_the_same_rows_for_every_thread_count),
        cmocka_unit_test(map_should_report_the_lowest_failing_item_whatever_the_schedule),
        cmocka_unit_test(nested_maps_should_share_the_threads_and_keep_their_rows),
        cmocka_unit_test(a_caller_out_of_items_should_lend_its_thread_to_a_nested_map),
        cmocka_unit_test(a_returned_token_should_go_to_a_running_map_at_once),
        cmocka_unit_test(ranks_should_all_get_every_row_and_the_lowest_failure),
        cmocka_unit_test(multistart_and_catalogue_should_not_depend_on_the_thread_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
