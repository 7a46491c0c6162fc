/* test_args.c: every exported function refuses NULL, out-of-range and non-finite arguments
 * with its documented result (include/vibopt.h, "Arguments"). The NULL calls are generated
 * from the shared libraries' export list (tests/tools/null_calls.py, build/tests/null_calls.inc),
 * so a new function is covered; each runs in a child process so a crash names its function. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "vibopt.h"

#define PROBLEM "problems/study-engine.problem"

typedef struct null_call {
    const char *name;   /* the exported function */
    const char *what;   /* which arguments are NULL, or why there is no call */
    int (*call)(void);  /* 1 when the result is the documented one; NULL: cannot be called */
} null_call;

/* --- valid arguments for the calls that set one argument NULL ----------------------------- */
typedef struct factory {
    const char *type;
    void *value;
} factory;

static factory values[32];
static size_t nvalues;
static char text_buf[256] = "x";
static double doubles[4096];
static int ints[64];
static size_t sizes[64];
static unsigned uints[64];
static vibopt_tra tra;
static vibopt_optimize_cfg opt_cfg;
static vibopt_pipeline_cfg pipe_cfg;
static vibopt_report_cfg report_cfg;
static vibopt_study_cfg study_cfg;
static vibopt_study_result study_result;
static vibopt_run run;

static void add(const char *type, void *value)
{
    assert_non_null(value);
    assert_true(nvalues < sizeof values / sizeof values[0]);
    values[nvalues].type = type;
    values[nvalues++].value = value;
}

/* A valid value of a pointer argument's base type; the test fails for an unknown type. */
static void *V(const char *type)
{
    for (size_t i = 0; i < nvalues; i++)
        if (strcmp(values[i].type, type) == 0)
            return values[i].value;
    fprintf(stderr, "test_args: no valid value of type %s (add one to make_values)\n", type);
    _exit(3);
}

static void make_values(void)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, PROBLEM), VIBOPT_OK);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_modal *m = vibopt_modal_create(s);
    assert_int_equal(vibopt_modal_run(m, s), VIBOPT_OK);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    vibopt_optimizer *o = vibopt_optimize_create(p, NULL);
    add("vibopt_problem", p);
    add("vibopt_system", s);
    add("vibopt_modal", m);
    add("vibopt_modes", (void *)vibopt_modal_get(m));
    add("vibopt_analysis", a);
    add("vibopt_static", vibopt_static_create(p));
    add("vibopt_shock", vibopt_shock_create(p));
    add("vibopt_harmonic", vibopt_harmonic_create(p));
    add("vibopt_objective", vibopt_objective_create(p));
    add("vibopt_optimizer", o);
    add("vibopt_optimize_result", (void *)vibopt_optimize_get(o));
    add("vibopt_pipeline", vibopt_pipeline_create(p, NULL));
    add("vibopt_study", vibopt_study_create(p, NULL));
    add("vibopt_doe", vibopt_doe_create(p));
    add("vibopt_montecarlo", vibopt_montecarlo_create(p, NULL));
    run = (vibopt_run){.problem = p, .final_design = p, .final = a, .feasible = 1};
    add("vibopt_run", &run);
    add("vibopt_study_result", &study_result);
    add("vibopt_tra", &tra);
    add("vibopt_optimize_cfg", &opt_cfg);
    add("vibopt_pipeline_cfg", &pipe_cfg);
    add("vibopt_report_cfg", &report_cfg);
    add("vibopt_study_cfg", &study_cfg);
    add("char", text_buf);
    add("double", doubles);
    add("int", ints);
    add("size_t", sizes);
    add("unsigned", uints);
    add("FILE", fopen("/dev/null", "w"));
}

#include "null_calls.inc"

#define NCALLS (sizeof null_calls / sizeof null_calls[0])
#define NEXPORTS (sizeof null_exports / sizeof null_exports[0])

/* Runs one call in a child: 0 when it gave the documented result, else why not. */
static const char *run_child(const null_call *c, int *sig)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        static const int sigs[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
        for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
            signal(sigs[i], SIG_DFL); /* cmocka's handlers would go on after a crash */
        _exit(c->call() ? 0 : 1);
    }
    int ws = 0;
    if (pid < 0 || waitpid(pid, &ws, 0) != pid)
        return "fork failed";
    if (WIFSIGNALED(ws)) {
        *sig = WTERMSIG(ws);
        return "crashed";
    }
    if (WEXITSTATUS(ws) == 1)
        return "returned other than the documented result";
    return WEXITSTATUS(ws) == 0 ? NULL : "failed (ASan, a missing test value)";
}

static void every_exported_function_should_refuse_null_arguments(void **state)
{
    (void)state;
    make_values();
    size_t bad = 0;
    for (size_t i = 0; i < NCALLS; i++) {
        const null_call *c = &null_calls[i];
        int sig = 0;
        const char *why = c->call ? run_child(c, &sig) : c->what;
        if (why) {
            print_error("%s (%s): %s%s%.0d\n", c->name, c->what, why, sig ? ", signal " : "",
                        sig);
            bad++;
        }
    }
    if (bad)
        fail_msg("%zu of %zu NULL-argument calls misbehaved", bad, NCALLS);
}

static int exported(const char *name)
{
    for (size_t i = 0; i < NEXPORTS; i++)
        if (strcmp(null_exports[i], name) == 0)
            return 1;
    return 0;
}

static int called(const char *name)
{
    for (size_t i = 0; i < NCALLS; i++)
        if (strcmp(null_calls[i].name, name) == 0 && null_calls[i].call)
            return 1;
    return 0;
}

/* The libraries as built now (not as the generator saw them) export exactly the functions
 * the test calls. */
static void the_calls_should_cover_the_export_list(void **state)
{
    (void)state;
    FILE *f = popen("nm -D --defined-only ../libvibopt.so ../libvibopt-report.so", "r");
    assert_non_null(f);
    char line[512], name[256], type[8];
    size_t n = 0, bad = 0;
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "%*s %7s %255s", type, name) != 2 || strcmp(type, "T") != 0 ||
            strncmp(name, "vibopt_", 7) != 0)
            continue;
        n++;
        if (!exported(name) || !called(name)) {
            print_error("%s: exported but not called (rebuild build/tests/null_calls.inc)\n",
                        name);
            bad++;
        }
    }
    assert_int_equal(pclose(f), 0);
    assert_int_equal(bad, 0);
    assert_int_equal(n, NEXPORTS);
}

/* --- out-of-range indices and non-finite values ------------------------------------------ */

static vibopt_problem *load(void)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, PROBLEM), VIBOPT_OK);
    return p;
}

static void indices_out_of_range_should_give_the_documented_result(void **state)
{
    (void)state;
    vibopt_problem *p = load();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    size_t big = 1000;
    double c[3];
    vibopt_tra t;
    assert_null(vibopt_analysis_stiffness_centre(a, big));
    assert_null(vibopt_analysis_warning(a, big));
    assert_null(vibopt_shock_get(vibopt_analysis_shock(a), big));
    assert_null(vibopt_harmonic_get(vibopt_analysis_harmonic(a), big));
    assert_null(vibopt_static_get(vibopt_analysis_static(a), big));
    assert_null(vibopt_problem_warning(p, big));
    assert_null(vibopt_problem_item_name(p, VIBOPT_MOUNTS, big));
    assert_null(vibopt_problem_item_name(p, (vibopt_item)99, 0));
    assert_int_equal(vibopt_problem_count(p, (vibopt_item)99), 0);
    assert_true(isnan(vibopt_problem_mount_get(p, big, VIBOPT_MOUNT_KU)));
    assert_true(isnan(vibopt_problem_mount_get(p, 0, (vibopt_mount_param)99)));
    assert_null(vibopt_mount_param_name((vibopt_mount_param)99));
    assert_string_equal(vibopt_term_name(99), "");
    assert_string_equal(vibopt_constraint_name(-1), "");
    assert_string_equal(vibopt_strerror((vibopt_status)99), "unknown status");
    assert_non_null(vibopt_pareto_status_text((vibopt_pareto_status)99));
    assert_int_equal(vibopt_center_of_stiffness(p, big, c), VIBOPT_EARG);
    assert_int_equal(vibopt_tra_compute(p, big, vibopt_analysis_modes(a), &t), VIBOPT_EARG);
    assert_int_equal(vibopt_problem_mount_set(p, big, VIBOPT_MOUNT_KU, 1e5), VIBOPT_EARG);
    assert_int_equal(vibopt_problem_dof_label(p, big, (char *)c, sizeof c), 0);
    const vibopt_shock *sh = vibopt_analysis_shock(a);
    assert_int_equal(vibopt_shock_response(sh, big, 0.01, NULL, NULL), VIBOPT_EARG);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* A run whose problem, design or analysis is missing is refused by every writer. */
static void a_run_with_a_part_missing_should_be_refused(void **state)
{
    (void)state;
    vibopt_problem *p = load();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    char err[256] = "";
    vibopt_report_cfg cfg = {.no_plots = 1, .errbuf = err, .errlen = sizeof err};
    FILE *out = fopen("/dev/null", "w");
    assert_non_null(out);
    const vibopt_run runs[] = {
        {.problem = NULL, .final_design = p, .final = a},
        {.problem = p, .final_design = NULL, .final = a},
        {.problem = p, .final_design = p, .final = NULL},
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        vibopt_results_fprint(&runs[i], out);
        vibopt_summary_fprint(&runs[i], out);
        if (!runs[i].final_design)
            continue; /* the report of a run without final_design shows the problem as given */
        assert_int_equal(vibopt_report_write(&runs[i], "/tmp/vibopt-test-args-never", &cfg),
                         VIBOPT_EARG);
    }
    assert_int_equal(access("/tmp/vibopt-test-args-never", F_OK), -1);
    fclose(out);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* A system of one problem run on a problem of another size is refused, not overrun. */
static void a_system_should_refuse_a_problem_of_another_size(void **state)
{
    (void)state;
    vibopt_problem *p = load(), *q = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(q, "problems/full.problem"), VIBOPT_OK);
    assert_true(vibopt_problem_dofs(q) != vibopt_problem_dofs(p));
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, q), VIBOPT_EARG);
    vibopt_system_free(s);
    vibopt_problem_free(q);
    vibopt_problem_free(p);
}

static void non_finite_and_implausible_values_should_be_refused(void **state)
{
    (void)state;
    vibopt_problem *p = load();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_shock *sh = vibopt_analysis_shock(a);
    double q[64];
    assert_int_equal(vibopt_shock_response(sh, 0, 0.01, q, NULL), VIBOPT_OK);
    assert_int_equal(vibopt_shock_response(sh, 0, NAN, q, NULL), VIBOPT_EARG);
    assert_int_equal(vibopt_shock_response(sh, 0, INFINITY, q, NULL), VIBOPT_EARG);
    assert_int_equal(vibopt_shock_response(sh, 0, -1.0, q, NULL), VIBOPT_EARG);
    /* the setter applies the reader's limits: DBL_MAX rates, a mount 1e300 m out */
    static const struct {
        vibopt_mount_param what;
        double value;
        const char *text;
    } refused[] = {
        {VIBOPT_MOUNT_KU, DBL_MAX, "stiffness.u: 1.79769e+308 N/m is implausibly large"},
        {VIBOPT_MOUNT_CW, 1e300, "damping.w: 1e+300 N*s/m is implausibly large"},
        {VIBOPT_MOUNT_X, 1e300, "position.x: 1e+300 m is implausibly large"},
        {VIBOPT_MOUNT_LOSS_FACTOR, 1e308, "loss_factor: 1e+308 is implausibly large"},
        {VIBOPT_MOUNT_TRAVEL_W, 5e-324, "travel.w: 4.94066e-324 m is implausibly small"},
        {VIBOPT_MOUNT_A, NAN, "orientation.a: expected a finite number"},
    };
    double before = vibopt_problem_mount_get(p, 0, VIBOPT_MOUNT_KU);
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        assert_int_equal(vibopt_problem_mount_set(p, 0, refused[i].what, refused[i].value),
                         VIBOPT_EARG);
        if (!strstr(vibopt_errmsg(p), refused[i].text))
            fail_msg("%s: message '%s' lacks '%s'", vibopt_mount_param_name(refused[i].what),
                     vibopt_errmsg(p), refused[i].text);
    }
    assert_true(vibopt_problem_mount_get(p, 0, VIBOPT_MOUNT_KU) == before);
    assert_int_equal(vibopt_problem_mount_set(p, 0, VIBOPT_MOUNT_KU, 2.385e5), VIBOPT_OK);
    /* optimiser settings and design vectors */
    vibopt_optimizer *o = vibopt_optimize_create(p, NULL);
    assert_int_equal(vibopt_optimize_set_max_time(o, NAN), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_max_time(o, INFINITY), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_max_time(o, DBL_MAX), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_optimize_errmsg(o), "implausibly large"));
    assert_int_equal(vibopt_optimize_set_max_time(o, 3600), VIBOPT_OK);
    vibopt_objective *obj = vibopt_objective_create(p);
    size_t nv = vibopt_objective_nvars(obj);
    assert_true(nv > 0 && nv <= 64);
    memcpy(q, vibopt_objective_initial(obj), nv * sizeof q[0]);
    q[nv - 1] = NAN;
    assert_int_equal(vibopt_objective_run(obj, q), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_objective_errmsg(obj), "not finite"));
    assert_int_equal(vibopt_objective_gradient(obj, q, NULL, NULL, NULL), VIBOPT_EARG);
    vibopt_objective_free(obj);
    vibopt_optimize_free(o);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_exported_function_should_refuse_null_arguments),
        cmocka_unit_test(the_calls_should_cover_the_export_list),
        cmocka_unit_test(indices_out_of_range_should_give_the_documented_result),
        cmocka_unit_test(a_system_should_refuse_a_problem_of_another_size),
        cmocka_unit_test(a_run_with_a_part_missing_should_be_refused),
        cmocka_unit_test(non_finite_and_implausible_values_should_be_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
