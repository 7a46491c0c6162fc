/* test_run.c: the run pipeline: an analysis into a staged directory, a short optimisation
 * written directly, a foreign or badly named directory refused, a stop request, --check. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>
#include "vibopt.h"

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

static char tmp[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmp, sizeof tmp, "/tmp/vibopt-test-run-XXXXXX");
    return mkdtemp(tmp) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    return system(cmd) == 0 ? 0 : -1;
}

static int exists(const char *dir, const char *file)
{
    char path[600];
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", dir, file);
    return stat(path, &sb) == 0 && sb.st_size > 0;
}

static vibopt_problem *load(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static vibopt_pipeline_cfg cfg_in(const char *dir, const char *subdir, int staged)
{
    vibopt_pipeline_cfg c = {0};
    c.dir = dir;
    c.subdir = subdir;
    c.command_line = "test_run";
    c.no_plots = 1;
    c.stage_output = staged;
    return c;
}

static void pipeline_should_analyse_into_a_staged_directory_and_replace_its_own(void **state)
{
    (void)state;
    vibopt_problem *p = load("problems/soft-x.problem");
    vibopt_pipeline_cfg c = cfg_in(tmp, "soft", 1);
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_non_null(h);
    assert_null(vibopt_pipeline_get(h));
    for (int round = 0; round < 2; round++) { /* the second replaces the first's results */
        assert_int_equal(vibopt_pipeline_run(h), VIBOPT_OK);
        char want[300];
        snprintf(want, sizeof want, "%s/soft", tmp);
        assert_string_equal(vibopt_pipeline_dir(h), want);
        assert_true(exists(want, "results.json"));
        assert_true(exists(want, "report.html"));
        assert_true(exists(want, "report.md"));
        const vibopt_run *r = vibopt_pipeline_get(h);
        assert_non_null(r);
        assert_null(r->opt);
        assert_null(r->initial);
        assert_ptr_equal(r->final_design, p);
        assert_int_equal(r->feasible, 1);
        /* the body is nearly free along x: the analysis warns */
        assert_true(vibopt_pipeline_warning_count(h) > 0);
        assert_non_null(vibopt_pipeline_warning(h, 0));
        assert_null(vibopt_pipeline_warning(h, vibopt_pipeline_warning_count(h)));
        assert_int_equal(vibopt_pipeline_interrupted(h), 0);
        assert_string_equal(vibopt_pipeline_errmsg(h), "");
    }
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

static void pipeline_should_refuse_a_directory_vibopt_did_not_write(void **state)
{
    (void)state;
    char dir[300], keep[320];
    snprintf(dir, sizeof dir, "%s/precious", tmp);
    snprintf(keep, sizeof keep, "%s/thesis.tex", dir);
    assert_int_equal(mkdir(dir, 0777), 0);
    FILE *f = fopen(keep, "w");
    assert_non_null(f);
    fputs("years of work\n", f);
    fclose(f);
    vibopt_problem *p = load("problems/soft-x.problem");
    vibopt_pipeline_cfg c = cfg_in(dir, NULL, 1);
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_EARG);
    assert_true(strlen(vibopt_pipeline_errmsg(h)) > 0);
    assert_true(exists(dir, "thesis.tex"));
    assert_false(exists(dir, "results.json"));
    vibopt_pipeline_free(h);
    /* a results name that is not a plain component is refused too */
    c = cfg_in(tmp, "../escape", 1);
    h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_EARG);
    assert_string_equal(vibopt_pipeline_dir(h), "");
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

static size_t progress_calls;
static void count_progress(void *user, size_t evaluations, double best)
{
    (void)user;
    (void)evaluations;
    (void)best;
    progress_calls++;
}

static void pipeline_should_optimise_a_short_design_and_write_directly(void **state)
{
    (void)state;
    char dir[300];
    snprintf(dir, sizeof dir, "%s/variants/short", tmp);
    vibopt_problem *p = load("problems/study-engine.problem"); /* max_evaluations: 120 */
    vibopt_pipeline_cfg c = cfg_in(dir, NULL, 0);
    c.progress = count_progress;
    c.progress_every = 10;
    progress_calls = 0;
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    vibopt_status st = vibopt_pipeline_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    const vibopt_run *r = vibopt_pipeline_get(h);
    assert_non_null(r);
    assert_non_null(r->opt);
    assert_non_null(r->initial);
    assert_true(r->final_design != p);
    assert_int_equal(r->feasible, st == VIBOPT_OK);
    assert_true(r->opt->evaluations > 0);
    assert_true(progress_calls > 0);
    assert_int_equal(vibopt_pipeline_interrupted(h), 0);
    const char *files[] = {"results.json", "report.html", "report.md", "shock-bump.csv",
                           "harmonic-unbalance.csv", "mounts.csv"};
    for (size_t i = 0; i < sizeof files / sizeof *files; i++)
        assert_true(exists(dir, files[i]));
    vibopt_pipeline_free(h);

    /* analyze_only: the design as written, no optimiser */
    c = cfg_in(dir, NULL, 0);
    c.analyze_only = 1;
    h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_OK);
    assert_null(vibopt_pipeline_get(h)->opt);
    assert_ptr_equal(vibopt_pipeline_get(h)->final_design, p);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

static vibopt_pipeline *stopping;
static int stop_taken;
static void stop_on_first_report(void *user, size_t evaluations, double best)
{
    (void)user;
    (void)evaluations;
    (void)best;
    if (!stop_taken)
        stop_taken = vibopt_pipeline_request_stop(stopping);
}

static void pipeline_should_write_the_best_design_when_stopped(void **state)
{
    (void)state;
    char dir[300];
    snprintf(dir, sizeof dir, "%s/stopped", tmp);
    vibopt_problem *p = load("problems/study-engine.problem");
    vibopt_pipeline_cfg c = cfg_in(dir, NULL, 1);
    c.progress = stop_on_first_report;
    c.progress_every = 5;
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_request_stop(h), 0); /* nothing runs yet: ignored */
    stopping = h;
    stop_taken = 0;
    vibopt_status st = vibopt_pipeline_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    assert_int_equal(stop_taken, 1);
    assert_int_equal(vibopt_pipeline_interrupted(h), 1);
    assert_true(vibopt_pipeline_get(h)->opt->evaluations < 120);
    assert_true(exists(dir, "results.json")); /* the best design so far is written */
    assert_int_equal(vibopt_pipeline_request_stop(h), 0);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

static void pipeline_check_should_name_a_bad_algorithm(void **state)
{
    (void)state;
    vibopt_problem *p = load("problems/opt-bad-algorithm.problem");
    vibopt_pipeline *h = vibopt_pipeline_create(p, NULL);
    assert_int_equal(vibopt_pipeline_check(h), VIBOPT_EINPUT);
    assert_non_null(strstr(vibopt_pipeline_errmsg(h), "design.optimizer.algorithm"));
    /* without a directory the pipeline checks but does not run */
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_EINPUT);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
    p = load("problems/soft-x.problem");
    h = vibopt_pipeline_create(p, NULL);
    assert_int_equal(vibopt_pipeline_check(h), VIBOPT_OK);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_EARG);
    assert_null(vibopt_pipeline_get(h));        /* refused before computing */
    vibopt_pipeline_free(h);
    /* a cfg without a directory: a run in memory, computed and not written */
    vibopt_pipeline_cfg mem = {0};
    mem.no_plots = 1;
    h = vibopt_pipeline_create(p, &mem);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_OK);
    assert_non_null(vibopt_pipeline_get(h));
    assert_non_null(vibopt_pipeline_get(h)->final);
    assert_string_equal(vibopt_pipeline_dir(h), "");
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
    assert_null(vibopt_pipeline_create(NULL, NULL));
    vibopt_pipeline_free(NULL);
}

/* Refusals come before any computing: the run does not exist afterwards. */
static void expect_refused(const vibopt_problem *p, vibopt_pipeline_cfg c, const char *what)
{
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_EARG);
    assert_null(vibopt_pipeline_get(h));
    if (!strstr(vibopt_pipeline_errmsg(h), what))
        fail_msg("message '%s' lacks '%s'", vibopt_pipeline_errmsg(h), what);
    vibopt_pipeline_free(h);
}

static void pipeline_should_refuse_an_unusable_directory_before_computing(void **state)
{
    (void)state;
    char dir[300], link[320], file[320];
    vibopt_problem *p = load("problems/soft-x.problem");
    expect_refused(p, cfg_in("", NULL, 1), "empty directory name");
    expect_refused(p, cfg_in("", "soft", 1), "empty directory name");
    snprintf(dir, sizeof dir, "%s/.", tmp);
    expect_refused(p, cfg_in(dir, NULL, 1), "must end in a name");
    snprintf(dir, sizeof dir, "%s/..", tmp);
    expect_refused(p, cfg_in(dir, NULL, 1), "must end in a name");
    expect_refused(p, cfg_in("/", NULL, 1), "must end in a name");
    vibopt_pipeline_cfg none = {0};
    none.stage_output = 1;
    expect_refused(p, none, "no results directory given");
    /* the input file inside the results directory */
    snprintf(dir, sizeof dir, "%s/holds-input", tmp);
    vibopt_pipeline_cfg c = cfg_in(dir, NULL, 1);
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_OK);
    vibopt_pipeline_free(h);
    snprintf(file, sizeof file, "%s/in.problem", dir);
    FILE *f = fopen(file, "w");
    assert_non_null(f);
    fputs("vibopt: 1\n", f);
    fclose(f);
    c.problem_path = file;
    expect_refused(p, c, "holds the input file");
    assert_true(exists(dir, "in.problem"));
    /* --resume with a link in the study: refused, naming it */
    unlink(file);
    snprintf(link, sizeof link, "%s/study", dir);
    assert_int_equal(symlink(tmp, link), 0);
    c = cfg_in(dir, NULL, 1);
    c.keep_study = 1;
    expect_refused(p, c, "study: a symbolic link");
    vibopt_problem_free(p);
}

/* A file that cannot be written (a file-size limit stands in for a full disk): VIBOPT_EIO,
 * the message names the file where it was to go, the previous results stay. */
static void pipeline_should_report_a_failed_write_as_eio_naming_the_file(void **state)
{
    (void)state;
    char dir[300], want[340], before[8192], after[8192];
    snprintf(dir, sizeof dir, "%s/full", tmp);
    vibopt_problem *p = load("problems/soft-x.problem");
    vibopt_pipeline_cfg c = cfg_in(dir, NULL, 1);
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_OK);
    snprintf(want, sizeof want, "%s/results.json", dir);
    FILE *f = fopen(want, "r");
    assert_non_null(f);
    size_t n0 = fread(before, 1, sizeof before, f);
    fclose(f);
    struct rlimit old, small = {2048, 2048};
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    small.rlim_max = old.rlim_max;
    void (*was)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &small), 0);
    vibopt_status st = vibopt_pipeline_run(h);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, was);
    assert_int_equal(st, VIBOPT_EIO);
    const char *msg = vibopt_pipeline_errmsg(h);
    snprintf(want, sizeof want, "%s/", dir);
    if (strncmp(msg, want, strlen(want)) != 0 || !strstr(msg, "write failed: File too large") ||
        strstr(msg, ".new."))
        fail_msg("message: %s", msg);
    snprintf(want, sizeof want, "%s/results.json", dir);
    f = fopen(want, "r");
    assert_non_null(f);
    size_t n1 = fread(after, 1, sizeof after, f);
    fclose(f);
    assert_true(n0 == n1 && memcmp(before, after, n0) == 0);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

/* The optimiser's design fails an analysis its objective did not need (an amplitude fixed
 * point that does not converge) where the design as written analyses: the run is a numerical
 * failure whose message says it is the optimised design's, and nothing is written. */
static void pipeline_should_name_the_optimised_design_when_its_analysis_fails(void **state)
{
    (void)state;
    vibopt_problem *p = load("problems/ampl-optimised-fails.problem");
    char dir[300];
    snprintf(dir, sizeof dir, "%s/written", tmp);
    vibopt_pipeline_cfg c = cfg_in(dir, NULL, 1);
    c.analyze_only = 1;   /* the design as written: fine */
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_OK);
    vibopt_pipeline_free(h);
    snprintf(dir, sizeof dir, "%s/optimised", tmp);
    c = cfg_in(dir, NULL, 1);
    h = vibopt_pipeline_create(p, &c);
    assert_int_equal(vibopt_pipeline_run(h), VIBOPT_ENUMERIC);
    const char *msg = vibopt_pipeline_errmsg(h);
    const char *head = "finfail: optimised design: harmonic 'unbalance': the amplitude-dependent "
                       "rates of harmonic unbalance do not converge at ";
    if (strncmp(msg, head, strlen(head)) != 0 ||
        !strstr(msg, "mount ") || !strstr(msg, "axis w"))
        fail_msg("message: %s", msg);
    struct stat sb;
    assert_int_not_equal(stat(dir, &sb), 0);   /* nothing written */
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pipeline_should_analyse_into_a_staged_directory_and_replace_its_own),
        cmocka_unit_test(pipeline_should_refuse_a_directory_vibopt_did_not_write),
        cmocka_unit_test(pipeline_should_optimise_a_short_design_and_write_directly),
        cmocka_unit_test(pipeline_should_write_the_best_design_when_stopped),
        cmocka_unit_test(pipeline_check_should_name_a_bad_algorithm),
        cmocka_unit_test(pipeline_should_refuse_an_unusable_directory_before_computing),
        cmocka_unit_test(pipeline_should_report_a_failed_write_as_eio_naming_the_file),
        cmocka_unit_test(pipeline_should_name_the_optimised_design_when_its_analysis_fails),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
