/* test_problem_api.c: the problem, analysis and optimiser API a program uses from code
 * (counts, names, labels, mount parameters, copies, analysis selection, optimiser settings),
 * through the public headers only. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "vibopt.h"
#include "model/problem_impl.h" /* the travel limits the setter fills */

#define ENGINE "../problems/engine.problem"
#define RTOL 1e-12

static vibopt_problem *load(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static void assert_close(double got, double want)
{
    if (!(fabs(got - want) <= RTOL * fabs(want) + 1e-15))
        fail_msg("got %.17g, wanted %.17g", got, want);
}

static void counts_and_names_should_follow_the_file(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    static const char *const mounts[] = {"front-left", "front-right", "rear-left", "rear-right"};
    assert_int_equal(vibopt_problem_count(p, VIBOPT_BODIES), 1);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_MOUNTS), 4);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_LOADS), 1);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_SHOCKS), 1);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_HARMONICS), 1);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_VARIABLES), 8);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_NITEMS), 0);
    assert_string_equal(vibopt_problem_item_name(p, VIBOPT_BODIES, 0), "engine");
    for (size_t i = 0; i < 4; i++) {
        assert_string_equal(vibopt_problem_item_name(p, VIBOPT_MOUNTS, i), mounts[i]);
        assert_int_equal(vibopt_problem_find(p, VIBOPT_MOUNTS, mounts[i]), i);
    }
    assert_string_equal(vibopt_problem_item_name(p, VIBOPT_LOADS, 0), "weight");
    assert_string_equal(vibopt_problem_item_name(p, VIBOPT_SHOCKS, 0), "vertical-shock");
    assert_string_equal(vibopt_problem_item_name(p, VIBOPT_HARMONICS, 0), "unbalance");
    assert_string_equal(vibopt_problem_item_name(p, VIBOPT_VARIABLES, 7), "rear-stiffness");
    assert_null(vibopt_problem_item_name(p, VIBOPT_MOUNTS, 4));
    assert_null(vibopt_problem_item_name(p, VIBOPT_NITEMS, 0));
    assert_int_equal(vibopt_problem_find(p, VIBOPT_MOUNTS, "front"), VIBOPT_NOT_FOUND);
    assert_int_equal(vibopt_problem_find(p, VIBOPT_BODIES, NULL), VIBOPT_NOT_FOUND);
    vibopt_problem_free(p);
}

static void dof_labels_should_name_the_body_and_the_axis(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    static const char *const want[] = {"engine.x",  "engine.y",  "engine.z",
                                       "engine.rx", "engine.ry", "engine.rz"};
    char buf[32];
    assert_int_equal(vibopt_problem_dofs(p), 6);
    for (size_t k = 0; k < 6; k++) {
        assert_int_equal(vibopt_problem_dof_label(p, k, buf, sizeof buf), strlen(want[k]));
        assert_string_equal(buf, want[k]);
    }
    /* truncated like snprintf: the full length comes back */
    assert_int_equal(vibopt_problem_dof_label(p, 5, buf, 4), 9);
    assert_string_equal(buf, "eng");
    assert_int_equal(vibopt_problem_dof_label(p, 6, buf, sizeof buf), 0);
    assert_string_equal(buf, "");
    vibopt_problem_free(p);
}

static void mount_get_should_give_si_values(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE); /* written in mm, N/mm, N s/mm */
    size_t fl = vibopt_problem_find(p, VIBOPT_MOUNTS, "front-left");
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_X), 0.220);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_Y), 0.180);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_Z), -0.060);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_C), 0.0);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_KU), 150e3);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_KW), 300e3);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_CW), 600.0);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_LOSS_FACTOR), 0.0);
    assert_close(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_TRAVEL_W), 0.006);
    assert_true(isnan(vibopt_problem_mount_get(p, 4, VIBOPT_MOUNT_X)));
    assert_true(isnan(vibopt_problem_mount_get(p, fl, VIBOPT_MOUNT_NPARAMS)));
    assert_string_equal(vibopt_mount_param_name(VIBOPT_MOUNT_KW), "stiffness.w");
    assert_null(vibopt_mount_param_name(VIBOPT_MOUNT_NPARAMS));
    vibopt_problem_free(p);
}

/* A rejected value leaves the mount as it was and says what was wrong on the problem. */
static void expect_rejected(vibopt_problem *p, size_t m, vibopt_mount_param what, double v,
                            const char *words)
{
    double before = vibopt_problem_mount_get(p, m, what);
    assert_int_equal(vibopt_problem_mount_set(p, m, what, v), VIBOPT_EARG);
    if (!strstr(vibopt_errmsg(p), words))
        fail_msg("message '%s' lacks '%s'", vibopt_errmsg(p), words);
    if (m < vibopt_problem_count(p, VIBOPT_MOUNTS) && what < VIBOPT_MOUNT_NPARAMS)
        assert_true(vibopt_problem_mount_get(p, m, what) == before);
}

static void mount_set_should_check_values_as_the_file_does(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    size_t rl = vibopt_problem_find(p, VIBOPT_MOUNTS, "rear-left");
    expect_rejected(p, rl, VIBOPT_MOUNT_KW, NAN, "stiffness.w: expected a finite number");
    expect_rejected(p, rl, VIBOPT_MOUNT_A, INFINITY, "orientation.a: expected a finite");
    expect_rejected(p, rl, VIBOPT_MOUNT_KU, -1.5e3, "stiffness.u: expected a value >= 0");
    expect_rejected(p, rl, VIBOPT_MOUNT_CV, -2.5, "damping.v: expected a value >= 0");
    expect_rejected(p, rl, VIBOPT_MOUNT_LOSS_FACTOR, -0.1, "loss_factor");
    expect_rejected(p, rl, VIBOPT_MOUNT_TRAVEL_U, 0.0, "travel.u: expected a travel > 0");
    expect_rejected(p, 9, VIBOPT_MOUNT_X, 0.1, "mount index 9 out of range");
    expect_rejected(p, rl, VIBOPT_MOUNT_NPARAMS, 0.1, "unknown mount parameter");
    /* two stiffnesses may be zero, not all three */
    assert_int_equal(vibopt_problem_mount_set(p, rl, VIBOPT_MOUNT_KU, 0), VIBOPT_OK);
    assert_int_equal(vibopt_problem_mount_set(p, rl, VIBOPT_MOUNT_KV, 0), VIBOPT_OK);
    expect_rejected(p, rl, VIBOPT_MOUNT_KW, 0, "must not all be zero");
    /* a value accepted clears the message and holds */
    assert_int_equal(vibopt_problem_mount_set(p, rl, VIBOPT_MOUNT_CW, 812.5), VIBOPT_OK);
    assert_string_equal(vibopt_errmsg(p), "");
    assert_close(vibopt_problem_mount_get(p, rl, VIBOPT_MOUNT_CW), 812.5);
    assert_int_equal(vibopt_problem_mount_set(p, rl, VIBOPT_MOUNT_TRAVEL_V, 0.0123), VIBOPT_OK);
    assert_close(vibopt_problem_mount_get(p, rl, VIBOPT_MOUNT_TRAVEL_V), 0.0123);
    /* the travel set from code is what the travel shares are measured against, both sides */
    const vo_travel *lim = &p->mounts[rl].limits;
    assert_close(lim->lo[1], -0.0123);
    assert_close(lim->hi[1], 0.0123);
    int has = 0;
    assert_close(vo_travel_used(lim, 1, -0.00615, &has), -0.5);
    assert_true(has);
    vibopt_problem_free(p);
}

/* rear-y drives rear-left.y with sign +1 and rear-right.y with -1 within [150, 240] mm: a
 * mount setter moves that mount only (issue 26: front-left's x moved front-right's), the
 * variable itself moves both (vibopt_problem_variable_set). */
static void mount_set_should_move_that_mount_only(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    size_t rl = vibopt_problem_find(p, VIBOPT_MOUNTS, "rear-left");
    size_t rr = vibopt_problem_find(p, VIBOPT_MOUNTS, "rear-right");
    double y_rl = vibopt_problem_mount_get(p, rl, VIBOPT_MOUNT_Y);
    assert_int_equal(vibopt_problem_mount_set(p, rr, VIBOPT_MOUNT_Y, -0.2175), VIBOPT_OK);
    assert_true(vibopt_problem_mount_get(p, rl, VIBOPT_MOUNT_Y) == y_rl);
    assert_close(vibopt_problem_mount_get(p, rr, VIBOPT_MOUNT_Y), -0.2175);
    /* the named link moves both, mirror image included, and the optimiser starts there */
    assert_int_equal(vibopt_problem_variable_set(p, 4, 0.2175), VIBOPT_OK);
    assert_true(vibopt_problem_variable_get(p, 4) == 0.2175);
    assert_close(vibopt_problem_mount_get(p, rl, VIBOPT_MOUNT_Y), 0.2175);
    assert_close(vibopt_problem_mount_get(p, rr, VIBOPT_MOUNT_Y), -0.2175);
    assert_int_equal(vibopt_problem_variable_set(p, 4, 0.3), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "'rear-y'"));
    assert_true(vibopt_problem_variable_get(p, 4) == 0.2175);
    assert_true(isnan(vibopt_problem_variable_get(p, 8)));
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_close(vibopt_objective_initial(o)[4], 0.2175);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static double lowest_hz(const vibopt_problem *p)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    double f = vibopt_analysis_modes(a)->freq_hz[0];
    vibopt_analysis_free(a);
    return f;
}

static void copy_should_be_independent_of_the_original(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    double f0 = lowest_hz(p);
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_close(lowest_hz(c), f0);
    assert_string_equal(vibopt_problem_name(c), "engine");
    for (size_t k = 0; k < VIBOPT_MOUNT_NPARAMS; k++)
        for (size_t m = 0; m < 4; m++)
            assert_true(vibopt_problem_mount_get(c, m, (vibopt_mount_param)k) ==
                        vibopt_problem_mount_get(p, m, (vibopt_mount_param)k));
    /* changing the copy leaves the original as it was, and the other way round; four times
     * every stiffness is twice every frequency */
    for (size_t m = 0; m < 4; m++) {
        assert_int_equal(vibopt_problem_mount_set(c, m, VIBOPT_MOUNT_KU, 6e5), VIBOPT_OK);
        assert_int_equal(vibopt_problem_mount_set(c, m, VIBOPT_MOUNT_KV, 6e5), VIBOPT_OK);
        assert_int_equal(vibopt_problem_mount_set(c, m, VIBOPT_MOUNT_KW, 1.2e6), VIBOPT_OK);
    }
    assert_true(fabs(lowest_hz(c) - 2 * f0) <= 1e-9 * f0);
    assert_close(lowest_hz(p), f0);
    assert_int_equal(vibopt_problem_mount_set(p, 0, VIBOPT_MOUNT_KW, 2.0e5), VIBOPT_OK);
    assert_close(vibopt_problem_mount_get(c, 0, VIBOPT_MOUNT_KW), 1.2e6);
    /* the copy outlives the original: its names, design and catalogue are its own */
    vibopt_problem_free(p);
    assert_string_equal(vibopt_problem_item_name(c, VIBOPT_MOUNTS, 3), "rear-right");
    assert_string_equal(vibopt_problem_item_name(c, VIBOPT_VARIABLES, 0), "front-x");
    vibopt_optimizer *h = vibopt_optimize_create(c, NULL);
    assert_non_null(h);
    vibopt_optimize_set_max_evaluations(h, 60);
    vibopt_status st = vibopt_optimize_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    /* an optimiser's design is read-only, its copy is not */
    vibopt_problem *d = vibopt_problem_copy(vibopt_optimize_design(h));
    assert_non_null(d);
    vibopt_optimize_free(h);
    assert_int_equal(vibopt_problem_mount_set(d, 1, VIBOPT_MOUNT_KW, 3.3e5), VIBOPT_OK);
    assert_true(lowest_hz(d) > 0);
    vibopt_problem_free(d);
    vibopt_problem_free(c);
}

/* Every list of the format (two bodies, a catalogue, a table shock, harmonics, an engine
 * block): the copy analyses alike, and still after the original is gone. */
static void copy_should_carry_every_part_of_the_format(void **state)
{
    (void)state;
    static const char *const files[] = {"problems/full.problem", "../problems/prism.problem",
                                        "../problems/engine-subframe.problem"};
    for (size_t f = 0; f < sizeof files / sizeof *files; f++) {
        vibopt_problem *p = load(files[f]);
        vibopt_analysis *a = vibopt_analysis_create(p);
        assert_non_null(a);
        vibopt_status st = vibopt_analysis_run(a, p);
        vibopt_problem *c = vibopt_problem_copy(p);
        assert_non_null(c);
        for (int k = 0; k < VIBOPT_NITEMS; k++)
            assert_int_equal(vibopt_problem_count(c, (vibopt_item)k),
                             vibopt_problem_count(p, (vibopt_item)k));
        double f0 = st == VIBOPT_OK ? vibopt_analysis_modes(a)->freq_hz[0] : 0;
        vibopt_analysis_free(a);
        vibopt_problem_free(p);
        a = vibopt_analysis_create(c);
        assert_non_null(a);
        assert_int_equal(vibopt_analysis_run(a, c), st);
        if (st == VIBOPT_OK)
            assert_close(vibopt_analysis_modes(a)->freq_hz[0], f0);
        vibopt_analysis_free(a);
        vibopt_problem_free(c);
    }
}

static void copy_should_keep_the_study(void **state)
{
    (void)state;
    vibopt_problem *p = load("problems/study-engine.problem");
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_int_equal(vibopt_problem_has_study(c), 1);
    vibopt_problem_free(p);
    assert_int_equal(vibopt_problem_has_study(c), 1);
    vibopt_problem_free(c);
    assert_null(vibopt_problem_copy(NULL));
}

static void selected_analyses_should_skip_shock_and_harmonic(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_valid(a), 0);
    assert_int_equal(vibopt_analysis_modes(a)->valid, 0);
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_MODES | VIBOPT_ANALYSIS_STATIC),
                     VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_valid(a), VIBOPT_ANALYSIS_MODES | VIBOPT_ANALYSIS_STATIC);
    assert_int_equal(vibopt_analysis_modes(a)->valid, 2);
    /* the shock was never integrated */
    assert_int_equal(vibopt_shock_get(vibopt_analysis_shock(a), 0)->valid, 0);
    double f_modal = vibopt_analysis_modes(a)->freq_hz[0];
    /* static alone: no modes */
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_STATIC), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_valid(a), VIBOPT_ANALYSIS_STATIC);
    /* a harmonic sweep needs the modes, so selecting it selects them */
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_HARMONIC), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_valid(a), VIBOPT_ANALYSIS_HARMONIC | VIBOPT_ANALYSIS_MODES);
    /* 0 is everything, as by default */
    assert_int_equal(vibopt_analysis_select(a, 0), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_valid(a), VIBOPT_ANALYSIS_ALL);
    assert_int_equal(vibopt_shock_get(vibopt_analysis_shock(a), 0)->valid, 1);
    assert_close(vibopt_analysis_modes(a)->freq_hz[0], f_modal);
    assert_int_equal(vibopt_analysis_select(a, 16), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_analysis_errmsg(a), "unknown analysis bits 0x10"));
    assert_int_equal(vibopt_analysis_valid(a), VIBOPT_ANALYSIS_ALL);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void a_failed_run_should_leave_nothing_valid(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    /* one mount with stiffness along u only: the engine is free in several DOFs */
    vibopt_problem *c = vibopt_problem_copy(p);
    for (size_t m = 0; m < 4; m++) {
        assert_int_equal(vibopt_problem_mount_set(c, m, VIBOPT_MOUNT_KV, 0), VIBOPT_OK);
        assert_int_equal(vibopt_problem_mount_set(c, m, VIBOPT_MOUNT_KW, 0), VIBOPT_OK);
    }
    assert_int_equal(vibopt_analysis_run(a, c), VIBOPT_ESINGULAR);
    assert_int_equal(vibopt_analysis_valid(a), 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(c);
    vibopt_problem_free(p);
}

/* The file names an algorithm NLopt lacks and asks for 2 starts; code overrides both. */
static void optimiser_settings_from_code_should_override_the_file(void **state)
{
    (void)state;
    vibopt_problem *p = load("problems/opt-bad-algorithm.problem");
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_get(h)->valid, 0);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_EINPUT);
    assert_int_equal(vibopt_optimize_get(h)->valid, 0);
    assert_null(vibopt_optimize_design(h));
    assert_int_equal(vibopt_optimize_set_algorithm(h, "LN_NOSUCH"), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_optimize_errmsg(h), "unknown algorithm 'LN_NOSUCH'"));
    assert_int_equal(vibopt_optimize_set_algorithm(h, NULL), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_max_evaluations(h, 0), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_starts(h, 2000000), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_max_time(h, -1), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_max_time(h, NAN), VIBOPT_EARG);
    assert_int_equal(vibopt_optimize_set_algorithm(h, "ln_cobyla"), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_max_evaluations(h, 60), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_starts(h, 0), VIBOPT_OK);
    assert_int_equal(vibopt_optimize_set_max_time(h, 0), VIBOPT_OK);
    vibopt_optimize_set_seed(h, 4093);
    vibopt_status st = vibopt_optimize_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_int_equal(r->valid, 1);
    assert_string_equal(r->algorithm, "LN_COBYLA");
    assert_string_equal(r->requested, "ln_cobyla");
    assert_int_equal(r->starts, 0);
    assert_int_equal(r->runs, 1);
    assert_int_equal(r->seed, 4093);
    /* the budget, plus the initial, continuous and final evaluations */
    assert_true(r->evaluations <= 60 + 3);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void a_larger_budget_should_be_used_when_needed(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    size_t ev[2];
    for (int i = 0; i < 2; i++) {
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        assert_non_null(h);
        assert_int_equal(vibopt_optimize_set_algorithm(h, "LN_COBYLA"), VIBOPT_OK);
        assert_int_equal(vibopt_optimize_set_starts(h, 0), VIBOPT_OK);
        assert_int_equal(vibopt_optimize_set_max_evaluations(h, i ? 400 : 50), VIBOPT_OK);
        vibopt_optimize_run(h);
        ev[i] = vibopt_optimize_get(h)->evaluations;
        vibopt_optimize_free(h);
    }
    assert_true(ev[1] > ev[0]);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(counts_and_names_should_follow_the_file),
        cmocka_unit_test(dof_labels_should_name_the_body_and_the_axis),
        cmocka_unit_test(mount_get_should_give_si_values),
        cmocka_unit_test(mount_set_should_check_values_as_the_file_does),
        cmocka_unit_test(mount_set_should_move_that_mount_only),
        cmocka_unit_test(copy_should_be_independent_of_the_original),
        cmocka_unit_test(copy_should_carry_every_part_of_the_format),
        cmocka_unit_test(copy_should_keep_the_study),
        cmocka_unit_test(selected_analyses_should_skip_shock_and_harmonic),
        cmocka_unit_test(a_failed_run_should_leave_nothing_valid),
        cmocka_unit_test(optimiser_settings_from_code_should_override_the_file),
        cmocka_unit_test(a_larger_budget_should_be_used_when_needed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
