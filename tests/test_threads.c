/* test_threads.c: the library and the caller's threads (libvibopt(3), THREAD SAFETY): every
 * public call that runs BLAS or LAPACK leaves the caller's OpenBLAS thread count as it found
 * it; two threads running analyses and objective evaluations on distinct handles over one
 * problem get the same bits as one thread alone. */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include <cblas.h>
#include <lapacke.h>
#include "vibopt.h"

/* The library's 3 x 3 eigenvalue calls (the readers' and the inertia setter's checks) come
 * here first (the test links the static library, so this definition is the one they call):
 * it notes the OpenBLAS thread count each call runs on, then solves as LAPACKE would. */
static int dsyev_calls, dsyev_max_threads;
lapack_int LAPACKE_dsyev(int layout, char jobz, char uplo, lapack_int n, double *a,
                         lapack_int lda, double *w)
{
    double work[256];
    int t = openblas_get_num_threads();
    dsyev_calls++;
    dsyev_max_threads = t > dsyev_max_threads ? t : dsyev_max_threads;
    if (n > 64)
        return -4;
    return LAPACKE_dsyev_work(layout, jobz, uplo, n, a, lda, w, work, 256);
}

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

static vibopt_problem *load(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

/* The caller's count, 2 (a threaded BLAS of the caller's own), after each call. */
#define STILL_TWO(what)                                                                       \
    do {                                                                                      \
        int n_ = openblas_get_num_threads();                                                  \
        if (n_ != 2)                                                                          \
            fail_msg("after %s: OpenBLAS on %d threads, the caller set 2", (what), n_);      \
    } while (0)

static void every_call_should_restore_the_callers_blas_threads(void **state)
{
    (void)state;
    openblas_set_num_threads(2);
    if (openblas_get_num_threads() != 2)
        skip(); /* an OpenBLAS that cannot run two threads here */
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "../problems/engine.problem"), VIBOPT_OK);
    STILL_TWO("vibopt_problem_load");
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    STILL_TWO("vibopt_analysis_create");
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    STILL_TWO("vibopt_analysis_run");
    vibopt_system *s = vibopt_system_create(p);
    STILL_TWO("vibopt_system_create");
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    STILL_TWO("vibopt_system_run");
    double c[3];
    assert_int_equal(vibopt_center_of_stiffness(p, 0, c), VIBOPT_OK);
    STILL_TWO("vibopt_center_of_stiffness");
    vibopt_modal *m = vibopt_modal_create(s);
    STILL_TWO("vibopt_modal_create");
    assert_int_equal(vibopt_modal_run(m, s), VIBOPT_OK);
    STILL_TWO("vibopt_modal_run");
    vibopt_tra tra;
    assert_int_equal(vibopt_tra_compute(p, 0, vibopt_modal_get(m), &tra), VIBOPT_OK);
    STILL_TWO("vibopt_tra_compute");
    vibopt_static *st = vibopt_static_create(p);
    STILL_TWO("vibopt_static_create");
    assert_int_equal(vibopt_static_run(st, p, s), VIBOPT_OK);
    STILL_TWO("vibopt_static_run");
    vibopt_objective *o = vibopt_objective_create(p);
    STILL_TWO("vibopt_objective_create");
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    STILL_TWO("vibopt_objective_run");
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    STILL_TWO("vibopt_optimize_create");
    assert_int_equal(vibopt_optimize_set_max_evaluations(h, 30), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_starts(h, 1), VIBOPT_OK);
    vibopt_status os = vibopt_optimize_run(h);
    assert_true(os == VIBOPT_OK || os == VIBOPT_EINFEASIBLE);
    STILL_TWO("vibopt_optimize_run");
    vibopt_sensitivity *sn = vibopt_sensitivity_create(p, NULL);
    STILL_TWO("vibopt_sensitivity_create");
    assert_int_equal(vibopt_sensitivity_run(sn), VIBOPT_OK);
    STILL_TWO("vibopt_sensitivity_run");
    vibopt_doe *d = vibopt_doe_create(p);
    assert_int_equal(vibopt_doe_set(d, "lhs", 4, 1), VIBOPT_OK);
    assert_int_equal(vibopt_doe_run(d, 2), VIBOPT_OK);
    STILL_TWO("vibopt_doe_run");
    vibopt_problem *rb = load("problems/robust-bands.problem");
    vibopt_montecarlo *mc = vibopt_montecarlo_create(rb, NULL);
    assert_int_equal(vibopt_montecarlo_run(mc, 2), VIBOPT_OK);
    STILL_TWO("vibopt_montecarlo_run");
    /* the full run (optimise, analyse, Monte Carlo, write) and its writers */
    char dir[] = "/tmp/vibopt-test-threads-XXXXXX";
    assert_non_null(mkdtemp(dir));
    vibopt_pipeline_cfg cfg = {0};
    cfg.dir = dir;
    cfg.no_plots = 1;
    cfg.summary_only = 1;
    vibopt_pipeline *pl = vibopt_pipeline_create(rb, &cfg);
    vibopt_status ps = vibopt_pipeline_run(pl);
    assert_true(ps == VIBOPT_OK || ps == VIBOPT_EINFEASIBLE);
    STILL_TWO("vibopt_pipeline_run");
    FILE *null = fopen("/dev/null", "w");
    vibopt_results_fprint(vibopt_pipeline_get(pl), null);
    STILL_TWO("vibopt_results_fprint");
    vibopt_summary_fprint(vibopt_pipeline_get(pl), null);
    STILL_TWO("vibopt_summary_fprint");
    fclose(null);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    vibopt_pipeline_free(pl);
    vibopt_montecarlo_free(mc);
    vibopt_problem_free(rb);
    vibopt_doe_free(d);
    vibopt_sensitivity_free(sn);
    vibopt_optimize_free(h);
    vibopt_objective_free(o);
    vibopt_static_free(st);
    vibopt_modal_free(m);
    vibopt_system_free(s);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    /* and the caller's 1 stays 1 */
    openblas_set_num_threads(1);
    p = load("../problems/engine.problem");
    a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(openblas_get_num_threads(), 1);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* Inside the library LAPACK runs on one OpenBLAS thread, whatever the caller set: the reader's
 * inertia check and vibopt_problem_set's (which ran on the caller's 2 without a guard). */
static void lapack_inside_should_run_on_one_thread(void **state)
{
    (void)state;
    openblas_set_num_threads(2);
    if (openblas_get_num_threads() != 2)
        skip();
    dsyev_calls = dsyev_max_threads = 0;
    vibopt_problem *p = load("../problems/fwd-pendulum.problem");
    assert_true(dsyev_calls > 0);
    assert_int_equal(dsyev_max_threads, 1);
    double J[9];
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(p, "bodies[powertrain].inertia", J, 9, &n), VIBOPT_OK);
    J[0] *= 1.05;
    dsyev_calls = dsyev_max_threads = 0;
    assert_int_equal(vibopt_problem_set(p, "bodies[powertrain].inertia", J, 9), VIBOPT_OK);
    assert_int_equal(dsyev_calls, 1);
    assert_int_equal(dsyev_max_threads, 1);
    STILL_TWO("vibopt_problem_set");
    vibopt_problem_free(p);
    openblas_set_num_threads(1);
}

/* ---- distinct handles over one problem, two threads ----------------------------------- */

#define ROUNDS 12

typedef struct answer {
    size_t n, nq, ncases;
    double freq[64], phi[64 * 64], q[8 * 64], objective;
} answer;

/* One analysis and one objective evaluation of p on fresh handles, into out. */
static int answer_of(const vibopt_problem *p, answer *out)
{
    memset(out, 0, sizeof *out);
    vibopt_analysis *a = vibopt_analysis_create(p);
    vibopt_objective *o = vibopt_objective_create(p);
    int ok = a && o && vibopt_analysis_run(a, p) == VIBOPT_OK &&
             vibopt_objective_run(o, NULL) == VIBOPT_OK;
    if (ok) {
        const vibopt_modes *m = vibopt_analysis_modes(a);
        out->n = m->n;
        ok = m->n <= 64;
        for (size_t i = 0; ok && i < m->n; i++)
            out->freq[i] = m->freq_hz[i];
        for (size_t i = 0; ok && i < m->n * m->n; i++)
            out->phi[i] = m->phi[i];
        out->ncases = vibopt_problem_count(p, VIBOPT_LOADS);
        for (size_t c = 0; ok && c < out->ncases && c < 8; c++) {
            const vibopt_static_case *sc = vibopt_static_get(vibopt_analysis_static(a), c);
            for (size_t i = 0; i < m->n; i++)
                out->q[c * 64 + i] = sc->q[i];
        }
        out->objective = vibopt_objective_get(o)->objective;
    }
    vibopt_objective_free(o);
    vibopt_analysis_free(a);
    return ok;
}

typedef struct worker {
    const vibopt_problem *p;
    const answer *want;
    int same;       /* rounds that gave the same bits */
} worker;

static void *work(void *arg)
{
    worker *w = arg;
    answer *got = malloc(sizeof *got);
    for (int r = 0; got && r < ROUNDS; r++)
        w->same += answer_of(w->p, got) && memcmp(got, w->want, sizeof *got) == 0;
    free(got);
    return NULL;
}

static void distinct_handles_on_two_threads_should_give_the_same_bits(void **state)
{
    (void)state;
    /* a problem with shocks, harmonics and nonlinear mounts: the whole analysis */
    vibopt_problem *p = load("../problems/engine.problem");
    answer *want = malloc(sizeof *want);
    assert_true(answer_of(p, want));
    assert_true(want->n >= 6 && want->ncases >= 1);
    worker w[2] = {{p, want, 0}, {p, want, 0}};
    pthread_t t[2];
    for (int i = 0; i < 2; i++)
        assert_int_equal(pthread_create(&t[i], NULL, work, &w[i]), 0);
    for (int i = 0; i < 2; i++)
        assert_int_equal(pthread_join(t[i], NULL), 0);
    assert_int_equal(w[0].same, ROUNDS);
    assert_int_equal(w[1].same, ROUNDS);
    free(want);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_call_should_restore_the_callers_blas_threads),
        cmocka_unit_test(lapack_inside_should_run_on_one_thread),
        cmocka_unit_test(distinct_handles_on_two_threads_should_give_the_same_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
