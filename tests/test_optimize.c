/* test_optimize.c: the NLopt optimiser on problems with known optima and failure modes. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/optimize.h"
#include "vibopt/objective.h"
#include "vibopt/modal.h"
#include "vibopt/summary.h"
#include "output/results_impl.h"
#include "design/check_text.h"
#include "fixture.h"

static int near(double a, double b, double atol, double rtol)
{
    return fabs(a - b) <= atol + rtol * fabs(b);
}

static vibopt_optimizer *run(const vibopt_problem *p, vibopt_status want)
{
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    vibopt_status st = vibopt_optimize_run(h);
    if (st != want)
        fail_msg("status %d (want %d): %s", st, want, vibopt_optimize_errmsg(h));
    return h;
}

/* Every variable and every moved mount coordinate inside its bounds. */
static void assert_within_bounds(const vibopt_problem *p, const vibopt_optimizer *h)
{
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    const vibopt_problem *d = vibopt_optimize_continuous_design(h);
    for (size_t i = 0; i < r->nvars; i++) {
        const vo_variable *v = &p->design.vars[i];
        assert_true(r->vars[i].continuous >= v->min && r->vars[i].continuous <= v->max);
        if (v->param > VO_PARAM_POS_Z)
            continue;
        assert_true(r->vars[i].final >= v->min && r->vars[i].final <= v->max);
        for (size_t j = 0; j < v->nmounts; j++) {
            double val = d->mounts[v->mounts[j]].pos[v->param] * v->signs[j];
            assert_true(val >= v->min - 1e-15 && val <= v->max + 1e-15);
        }
    }
}

/* Block on mounts below its COG with unequal front/rear arms; the z and x variables can
 * reach the COG plane and a symmetric layout: full decoupling. */
static vibopt_problem *decouplable(void)
{
    vibopt_problem *p = fx_block(0.27, 0.36, 0.23, -0.07);
    fx_var(p, "front-x", VO_PARAM_POS_X, 0.2, 0.4, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_var(p, "rear-x", VO_PARAM_POS_X, -0.4, -0.2, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    fx_var(p, "z", VO_PARAM_POS_Z, -0.1, 0.05, 4, (size_t)0, 1.0, (size_t)1, 1.0, (size_t)2, 1.0,
            (size_t)3, 1.0);
    fx_term(p, VIBOPT_TERM_DECOUPLING, 1);
    fx_optimizer(p, "auto", 3000, 4, 7);
    return p;
}

static void optimize_should_reach_full_decoupling(void **state)
{
    (void)state;
    vibopt_problem *p = decouplable();
    vibopt_optimizer *h = run(p, VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_true(r->initial.terms[VIBOPT_TERM_DECOUPLING] > 0.02);
    assert_true(r->final.terms[VIBOPT_TERM_DECOUPLING] <= 0.01); /* mean >= 0.99 */
    assert_string_equal(r->algorithm, "LN_BOBYQA");               /* auto, no constraints */
    assert_within_bounds(p, h);
    /* the optimised design really has that decoupling */
    const vibopt_problem *d = vibopt_optimize_design(h);
    vibopt_system *s = vibopt_system_create(d);
    vibopt_system_run(s, d);
    vibopt_modal *w = vibopt_modal_create(s);
    vibopt_modal_run(w, s);
    const vibopt_modes *m = vibopt_modal_get(w);
    double mean = 0;
    for (size_t r2 = 0; r2 < 6; r2++)
        mean += m->decoupling[r2] / 6;
    assert_true(mean >= 0.99);
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* The block's six modes span 4.49-6.45 Hz; the window [6, 9.5] Hz needs a stiffness factor
 * of about 1.8 to 2.2 (f grows with its square root). */
static vibopt_problem *windowed(double fmin, double fmax)
{
    vibopt_problem *p = fx_block(0.3, 0.3, 0.23, -0.02);
    fx_var(p, "scale", VO_PARAM_K_SCALE, 0.5, 10, 4, (size_t)0, 1.0, (size_t)1, 1.0, (size_t)2,
            1.0, (size_t)3, 1.0);
    fx_var(p, "x", VO_PARAM_POS_X, 0.2, 0.4, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_term(p, VIBOPT_TERM_CENTER_OF_STIFFNESS, 1);
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_FREQUENCY);
    assert_non_null(c);
    c->has_min = c->has_max = 1;
    c->min = fmin;
    c->max = fmax;
    fx_optimizer(p, "auto", 2000, 3, 3);
    return p;
}

static void optimize_should_end_inside_the_frequency_window(void **state)
{
    (void)state;
    const char *algs[] = {"auto", "LD_SLSQP", "LD_MMA", "LN_BOBYQA", "LD_LBFGS", "GN_ISRES"};
    for (size_t a = 0; a < sizeof algs / sizeof *algs; a++) {
        vibopt_problem *p = windowed(6, 9.5);
        fx_optimizer(p, algs[a], a == 5 ? 6000 : 2000, 3, 3);
        vibopt_optimizer *h = run(p, VIBOPT_OK);
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        assert_false(r->initial.feasible);
        assert_true(r->feasible);
        assert_true(r->final.checks[0].value >= 6 - 1e-5 && r->final.checks[1].value <= 9.5 + 1e-5);
        assert_true(r->vars[0].final > 1.7 && r->vars[0].final < 2.3);
        assert_within_bounds(p, h);
        if (a == 3)
            assert_string_equal(r->algorithm, "AUGLAG+LN_BOBYQA"); /* wrapped for constraints */
        if (a == 0)
            assert_string_equal(r->algorithm, "LN_COBYLA");
        vibopt_optimize_free(h);
        vibopt_problem_free(p);
    }
}

static void bounds_should_never_be_violated(void **state)
{
    (void)state;
    const char *algs[] = {"LN_COBYLA", "LD_SLSQP", "LD_MMA", "LN_SBPLX", "GN_DIRECT_L"};
    for (size_t a = 0; a < sizeof algs / sizeof *algs; a++) {
        vibopt_problem *p = fx_engine(0);
        fx_engine_design(p);
        fx_optimizer(p, algs[a], 3000, 2, 5);
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        vibopt_status st = vibopt_optimize_run(h);
        assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
        assert_within_bounds(p, h);
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        for (size_t i = 0; i < r->nvars; i++)
            assert_true(r->vars[i].final >= r->vars[i].min && r->vars[i].final <= r->vars[i].max);
        vibopt_optimize_free(h);
        vibopt_problem_free(p);
    }
}

static void infeasible_problem_should_be_reported_as_infeasible(void **state)
{
    (void)state;
    vibopt_problem *p = windowed(6, 9.5);
    p->design.vars[0].max = 1.5; /* too soft for 6 Hz */
    vibopt_optimizer *h = run(p, VIBOPT_EINFEASIBLE);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_false(r->feasible);
    assert_false(r->final.checks[0].satisfied);
    assert_non_null(strstr(vibopt_optimize_errmsg(h), "frequency min"));
    /* the least infeasible design: the stiffest */
    assert_true(r->vars[0].final > 1.49);
    assert_non_null(vibopt_optimize_design(h));
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void same_seed_should_give_identical_results(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_engine_design(p);
    fx_optimizer(p, "auto", 4000, 4, 11);
    vibopt_optimizer *a = run(p, VIBOPT_OK), *b = run(p, VIBOPT_OK);
    const vibopt_optimize_result *ra = vibopt_optimize_get(a);
    const vibopt_optimize_result *rb = vibopt_optimize_get(b);
    assert_int_equal(ra->evaluations, rb->evaluations);
    assert_memory_equal(&ra->final.objective, &rb->final.objective, sizeof(double));
    for (size_t i = 0; i < ra->nvars; i++)
        assert_memory_equal(&ra->vars[i].final, &rb->vars[i].final, sizeof(double));
    assert_int_equal(ra->nhistory, rb->nhistory);
    assert_memory_equal(ra->history, rb->history, ra->nhistory * sizeof *ra->history);
    /* and a different seed moves the starts */
    fx_optimizer(p, "auto", 4000, 4, 12);
    vibopt_optimizer *c = run(p, VIBOPT_OK);
    assert_true(vibopt_optimize_get(c)->evaluations != ra->evaluations ||
                vibopt_optimize_get(c)->final.objective != ra->final.objective);
    vibopt_optimize_free(a);
    vibopt_optimize_free(b);
    vibopt_optimize_free(c);
    vibopt_problem_free(p);
}

static void unknown_algorithm_should_name_file_line_column_and_the_choices(void **state)
{
    (void)state;
    vibopt_problem *p = windowed(6, 9.5);
    fx_optimizer(p, "LN_COBYLAA", 100, 0, 1);
    vibopt_optimizer *h = run(p, VIBOPT_EINPUT);
    const char *msg = vibopt_optimize_errmsg(h);
    assert_true(strncmp(msg, "test.problem:41:5: design.optimizer.algorithm: ", 47) == 0);
    assert_non_null(strstr(msg, "'LN_COBYLAA'"));
    assert_non_null(strstr(msg, "LN_COBYLA,"));
    assert_non_null(strstr(msg, "LD_SLSQP"));
    assert_null(vibopt_optimize_design(h));
    vibopt_optimize_free(h);
    /* names are case-insensitive and may carry NLopt's prefix */
    fx_optimizer(p, "nlopt_ln_cobyla", 500, 0, 1);
    h = run(p, VIBOPT_OK);
    assert_string_equal(vibopt_optimize_get(h)->algorithm, "LN_COBYLA");
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void unknown_algorithm_in_a_file_should_point_at_its_line(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, "problems/opt-bad-algorithm.problem") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_int_equal(vibopt_optimize_check(h), VIBOPT_EINPUT);
    const char *want = "problems/opt-bad-algorithm.problem:25:5: design.optimizer.algorithm: "
                       "unknown algorithm 'LN_COBYLAA'";
    assert_true(strncmp(vibopt_optimize_errmsg(h), want, strlen(want)) == 0);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_EINPUT);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void fixed_variables_should_stay_put(void **state)
{
    (void)state;
    vibopt_problem *p = windowed(6, 9.5);
    p->design.vars[1].min = p->design.vars[1].max = 0.3; /* equal bounds: fixed */
    vibopt_optimizer *h = run(p, VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_true(r->vars[1].fixed);
    assert_true(r->vars[1].final == 0.3);
    assert_true(vibopt_optimize_design(h)->mounts[0].pos[0] == 0.3);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void add_part(vibopt_problem *p, const char *name, double kxy, double travel_w)
{
    vo_design *d = &p->design;
    d->parts = realloc(d->parts, (d->nparts + 1) * sizeof *d->parts);
    vo_part *q = &d->parts[d->nparts++];
    memset(q, 0, sizeof *q);
    q->name = fx_strdup(name);
    q->k[0] = q->k[1] = kxy;
    q->k[2] = 2 * kxy;
    q->travel[0] = q->travel[1] = 0.009;
    q->travel[2] = travel_w;
    for (int a = 0; a < 3; a++) { /* symmetric, as travel: [9, 9, w] reads */
        q->limits.lo[a] = -q->travel[a];
        q->limits.hi[a] = q->travel[a];
    }
    q->has_travel = 1;
}

static void catalogue_should_snap_to_parts_and_keep_the_continuous_design(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_engine_design(p);
    const double k[6] = {100e3, 150e3, 200e3, 250e3, 300e3, 350e3};
    const char *names[6] = {"EM-100", "EM-150", "EM-200", "EM-250", "EM-300", "EM-350"};
    for (int i = 0; i < 6; i++)
        add_part(p, names[i], k[i], 0.006);
    fx_optimizer(p, "auto", 8000, 6, 1);
    vibopt_optimizer *h = run(p, VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    const vibopt_problem *d = vibopt_optimize_design(h), *c = vibopt_optimize_continuous_design(h);
    assert_true(r->has_catalogue && r->feasible);
    assert_true(r->catalogue_tried >= 1 && r->catalogue_failed == 0);
    for (size_t m = 0; m < 4; m++) {
        assert_non_null(d->mounts[m].part);
        assert_string_equal(r->parts[m], d->mounts[m].part);
        assert_null(c->mounts[m].part);
        int found = 0;
        for (int i = 0; i < 6; i++)
            found |= d->mounts[m].k[0] == k[i] && d->mounts[m].k[2] == 2 * k[i] &&
                     !strcmp(d->mounts[m].part, names[i]);
        assert_true(found);
    }
    /* mirror pairs share a part */
    assert_string_equal(d->mounts[0].part, d->mounts[1].part);
    assert_string_equal(d->mounts[2].part, d->mounts[3].part);
    /* the reported factor is the part's over the stiffness as written */
    assert_true(near(r->vars[6].final, d->mounts[0].k[0] / 150e3, 0, 1e-12));
    assert_true(r->final.objective < r->initial.objective);
    assert_within_bounds(p, h);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

typedef struct stopper {
    vibopt_optimizer *h;
    size_t calls, last_evals;
} stopper;

static void stop_soon(void *user, size_t evals, double best)
{
    stopper *s = user;
    (void)best;
    s->calls++;
    s->last_evals = evals;
    if (evals >= 300)
        vibopt_optimize_request_stop(s->h);
}

static void stop_request_should_keep_the_best_design_so_far(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_engine_design(p);
    fx_optimizer(p, "auto", 100000, 50, 1);
    stopper s = {NULL, 0, 0};
    vibopt_optimize_cfg cfg = {stop_soon, &s, 100, 0, NULL};
    vibopt_optimizer *h = vibopt_optimize_create(p, &cfg);
    s.h = h;
    vibopt_status st = vibopt_optimize_run(h);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    assert_true(r->interrupted);
    assert_string_equal(r->stop_reason, "interrupted");
    assert_true(r->evaluations < 1000);
    assert_true(s.calls >= 3);
    assert_true(r->final.objective <= r->initial.objective || r->feasible);
    assert_non_null(vibopt_optimize_design(h));
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void engine_design_should_become_feasible_and_better(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_engine_design(p);
    vibopt_optimizer *h = run(p, VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_false(r->initial.feasible);
    assert_true(r->feasible);
    assert_true(r->final.objective < 0.75 * r->initial.objective);
    assert_true(r->final.terms[VIBOPT_TERM_CENTER_OF_STIFFNESS] <
                r->initial.terms[VIBOPT_TERM_CENTER_OF_STIFFNESS]);
    assert_int_equal(r->runs, 17);
    /* the history is monotone once feasible */
    for (size_t i = 1; i < r->nhistory; i++)
        if (r->history[i - 1].feasible)
            assert_true(r->history[i].objective <= r->history[i - 1].objective);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* Every combination of parts fails to evaluate (the one part has no rate along x and y:
 * the block is unrestrained): the catalogue stage kept the continuous optimum, said nothing
 * and reported no parts, exit 0. It is a numerical failure that says why. */
/* four mounts on a block whose catalogue holds FLAT, a part with no rate along x and y (a
 * design with it on every mount is unrestrained), then any more parts, then FLAT_TAIL */
#define FLAT_BLOCK \
        "vibopt: 1\n" \
        "units: {length: mm, stiffness: N/mm}\n" \
        "bodies:\n" \
        "  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 12, Izz: 14}}\n" \
        "mounts:\n" \
        "  - {name: m1, position: [200, 150, 0], stiffness: [50, 50, 100]}\n" \
        "  - {name: m2, position: [200, -150, 0], stiffness: [50, 50, 100]}\n" \
        "  - {name: m3, position: [-200, 150, 0], stiffness: [50, 50, 100]}\n" \
        "  - {name: m4, position: [-200, -150, 0], stiffness: [50, 50, 100]}\n" \
        "loads:\n" \
        "  - {name: weight, gravity: true}\n" \
        "design:\n" \
        "  variables:\n" \
        "    - {name: k, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.5, max: 8}\n" \
        "    - {name: x, mounts: [m1, m2], param: position.x, min: 150 mm, max: 250 mm}\n" \
        "  catalogue:\n" \
        "    - {part: FLAT, stiffness: [0, 0, 100]}\n"

#define FLAT_TAIL \
        "  objective:\n" \
        "    decoupling: {weight: 1}\n" \
        "  optimizer: {max_evaluations: 200, starts: 1}\n"

/* One of the group's two nearest parts fails to evaluate (no rate along x and y): the stage
 * dropped it and said nothing; it is counted (results.json catalogue_failed, the report). */
static void catalogue_should_count_the_combinations_it_drops(void **state)
{
    (void)state;
    static const char text[] =
        FLAT_BLOCK
        "    - {part: ROUND, stiffness: [60, 60, 120]}\n"
        FLAT_TAIL;
    for (int jobs = 1; jobs <= 2; jobs++) {
        vibopt_problem *p = vibopt_problem_create();
        assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "two.problem"),
                         VIBOPT_OK);
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        assert_non_null(h);
        assert_int_equal(vibopt_optimize_set_jobs(h, jobs), VIBOPT_OK);
        assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        assert_true(r->has_catalogue);
        if (r->catalogue_tried != 2 || r->catalogue_failed != 1)
            fail_msg("jobs %d: %zu combinations, %zu failed", jobs, r->catalogue_tried,
                     r->catalogue_failed);
        for (size_t m = 0; m < 4; m++)
            assert_string_equal(r->parts[m], "ROUND");
        vibopt_optimize_free(h);
        vibopt_problem_free(p);
    }
}

static void catalogue_whose_every_combination_fails_should_say_so(void **state)
{
    (void)state;
    static const char text[] =
        FLAT_BLOCK FLAT_TAIL;
    for (int jobs = 1; jobs <= 2; jobs++) {
        vibopt_problem *p = vibopt_problem_create();
        assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "flat.problem"),
                         VIBOPT_OK);
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        assert_non_null(h);
        assert_int_equal(vibopt_optimize_set_jobs(h, jobs), VIBOPT_OK);
        assert_int_equal(vibopt_optimize_run(h), VIBOPT_ENUMERIC);
        const char *msg = vibopt_optimize_errmsg(h);
        if (!strstr(msg, "catalogue: no combination of parts could be evaluated") ||
            !strstr(msg, "unrestrained"))
            fail_msg("jobs %d: %s", jobs, msg);
        vibopt_optimize_free(h);
        vibopt_problem_free(p);
    }
}

static void engine_problem_file_should_optimise_to_a_feasible_catalogue_design(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, "../problems/engine.problem") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    vibopt_optimizer *h = run(p, VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_true(r->has_catalogue && r->feasible && !r->initial.feasible);
    assert_true(r->final.objective < 0.75 * r->initial.objective);
    assert_int_equal(r->starts, 16);
    /* JSON: the spec's keys */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vo_json j;
    vo_json_init(&j, f, 0);
    vo_json_object_begin(&j, NULL);
    vo_results_optimize_json(&j, p, r, r->feasible);
    vo_json_object_end(&j);
    fclose(f);
    const char *keys[] = {"\"optimization\":{\"algorithm\":\"LN_COBYLA\"", "\"evaluations\":",
                          "\"objective_initial\":", "\"objective_final\":", "\"terms\":{",
                          "\"terms_initial\":{", "\"constraints\":[{\"name\":\"frequency\"",
                          "\"variables\":[{\"name\":\"front-x\",\"initial\":0.22", "\"limit\":",
                          "\"satisfied\":true", "\"stop_reason\":", "\"feasible\":true",
                          "\"seed\":1", "\"starts\":16", "\"tra\":{", "\"continuous\":{",
                          "\"part\":\"EM-"};
    for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
        if (!strstr(buf, keys[k]))
            fail_msg("results.json lacks %s", keys[k]);
    free(buf);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

static void summary_should_list_variables_terms_and_constraints(void **state)
{
    (void)state;
    vibopt_problem *p = windowed(6, 9.5);
    vibopt_optimizer *h = run(p, VIBOPT_OK);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vibopt_optimize_summary(f, p, vibopt_optimize_get(h));
    fclose(f);
    assert_non_null(strstr(buf, "scale"));
    assert_non_null(strstr(buf, "center_of_stiffness"));
    assert_non_null(strstr(buf, "frequency         min"));
    assert_non_null(strstr(buf, "FAIL -> pass"));
    assert_non_null(strstr(buf, "result: feasible"));
    free(buf);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* max_evaluations is a hard cap on everything the optimisation evaluates, whatever the
 * algorithm (derivative-free, gradient, global) and with a catalogue stage after it. */
static void max_evaluations_should_never_be_exceeded(void **state)
{
    (void)state;
    const char *algs[] = {"auto", "LN_COBYLA", "LD_SLSQP", "GN_ISRES"};
    const size_t budgets[] = {10, 37};
    for (size_t a = 0; a < 4; a++)
        for (size_t b = 0; b < 2; b++) {
            vibopt_problem *p = windowed(6, 9.5);
            fx_optimizer(p, algs[a], budgets[b], 16, 3);
            vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
            assert_non_null(h);
            vibopt_optimize_run(h);
            const vibopt_optimize_result *r = vibopt_optimize_get(h);
            if (r->evaluations == 0 || r->evaluations > budgets[b])
                fail_msg("%s, max_evaluations %zu: %zu evaluations", algs[a], budgets[b],
                         r->evaluations);
            vibopt_optimize_free(h);
            vibopt_problem_free(p);
        }
    vibopt_problem *p = fx_engine(1);
    fx_engine_design(p);
    add_part(p, "EM-150", 150e3, 0.006);
    add_part(p, "EM-300", 300e3, 0.006);
    fx_optimizer(p, "auto", 10, 16, 1);
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    vibopt_optimize_run(h);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_true(r->has_catalogue && r->evaluations > 0 && r->evaluations <= 10);
    assert_string_equal(r->stop_reason, "maximum evaluations reached");
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* A check as a person reads it: its subject, the file's units, percent for shares, Hz for
 * frequencies and band depths. */
static void check_text_should_use_the_file_units_and_name_the_subject(void **state)
{
    (void)state;
    vibopt_problem *p = windowed(6, 9.5);
    p->units.scale[VO_Q_LENGTH] = 1e-3;
    p->units.name[VO_Q_LENGTH] = "mm";
    char buf[256];
    vibopt_check c = {VIBOPT_CONS_STATIC_DEFLECTION, "static_deflection", "max", "weight",
                      0.0222, 0.008, 0};
    vo_check_text(p, &c, buf, sizeof buf);
    assert_string_equal(buf, "static_deflection (weight) max: 22.2 mm (limit 8 mm)");
    vibopt_check d = {VIBOPT_CONS_DECOUPLING, "decoupling", "min", NULL, 0.793, 0.85, 0};
    vo_check_text(p, &d, buf, sizeof buf);
    assert_string_equal(buf, "decoupling min: 79.3% (limit 85%)");
    vibopt_check t = {VIBOPT_CONS_TILT, "tilt", "max", "weight", 0.5 * VO_PI / 180, 0, 0};
    vo_check_text(p, &t, buf, sizeof buf);
    assert_string_equal(buf, "tilt (weight) max: 0.5 deg (limit 0 deg)");
    vibopt_check b = {VIBOPT_CONS_BANDS, "bands", "max", NULL, 0.7266, 0, 0};
    vo_check_text(p, &b, buf, sizeof buf);
    assert_string_equal(buf, "bands max: 0.7266 Hz (limit 0 Hz)");
    /* the optimiser's infeasible message reads the same way */
    p->design.vars[0].max = 1.5;
    vibopt_optimizer *h = run(p, VIBOPT_EINFEASIBLE);
    assert_non_null(strstr(vibopt_optimize_errmsg(h), " Hz (limit 6 Hz)"));
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* A gradient-based run at a design that evaluates but whose finite-difference gradient does
 * not (here the amplitude fixed point of a mount that softens strongly to 0.3 mm and
 * stiffens again beyond fails at a difference step, by all three ways of the fixed point; the
 * list that only softened, ratio 5 to 0.8, converges since the continuation in the load):
 * the run ends there and says so; it is not "converged" (NLopt handed
 * a zero gradient took the design for a stationary point), whatever the threads. */
static void gradient_that_cannot_be_computed_should_end_the_run_saying_so(void **state)
{
    (void)state;
    static const char *text =
        "vibopt: 1\n"
        "name: gradfail\n"
        "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"
        "bodies:\n"
        "  - {name: engine, mass: 250 kg, cog: [0, 0, 0], inertia: {Ixx: 45, Iyy: 80, Izz: 110, "
        "Ixy: 0, Ixz: 0, Iyz: 0}}\n"
        "mounts:\n"
        "  - {name: fl, body: engine, position: [220, 180, -60], stiffness: [150, 150, 300], "
        "damping: [0.3, 0.3, 0.6], dynamic: &soft {w: {amplitudes: [{amplitude: 0.001 mm, "
        "ratio: 5}, {amplitude: 0.3 mm, ratio: 0.6, loss_factor: 0.05}, {amplitude: 10 mm, "
        "ratio: 2}]}}}\n"
        "  - {name: fr, body: engine, position: [220, -180, -60], stiffness: [150, 150, 300], "
        "damping: [0.3, 0.3, 0.6], dynamic: *soft}\n"
        "  - {name: rl, body: engine, position: [-260, 200, -40], stiffness: [150, 150, 300], "
        "damping: [0.3, 0.3, 0.6], dynamic: *soft}\n"
        "  - {name: rr, body: engine, position: [-260, -200, -40], stiffness: [150, 150, 300], "
        "damping: [0.3, 0.3, 0.6], dynamic: *soft}\n"
        "loads:\n"
        "  - {name: weight, gravity: true}\n"
        "harmonics:\n"
        "  - {name: unbalance, body: engine, unbalance: 0.2533 kg*m, direction: z, range: "
        "[0.5 Hz, 15 Hz], points: 300}\n"
        "design:\n"
        "  variables:\n"
        "    - {name: front-k, mounts: [fl, fr], param: stiffness.scale, min: 0.6, max: 2.4}\n"
        "    - {name: rear-k, mounts: [rl, rr], param: stiffness.scale, min: 0.6, max: 2.4}\n"
        "  objective: {transmissibility: {weight: 1, harmonic: unbalance}}\n"
        "  optimizer: {algorithm: LD_SLSQP, max_evaluations: 200, starts: 1, seed: 1}\n";
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "gradfail.problem"),
                     VIBOPT_OK);
    /* the premise: the design as written evaluates, its gradient does not */
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    double df[2], dg[1];
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    assert_int_equal(vibopt_objective_gradient(o, vibopt_objective_initial(o), NULL, df, dg),
                     VIBOPT_ENUMERIC);
    if (!strstr(vibopt_objective_errmsg(o), "do not converge"))
        fail_msg("%s", vibopt_objective_errmsg(o));
    vibopt_objective_free(o);
    for (int jobs = 1; jobs <= 2; jobs++) {
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        assert_non_null(h);
        assert_int_equal(vibopt_optimize_set_jobs(h, jobs), VIBOPT_OK);
        assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        if (strcmp(r->stop_reason, "stopped at a design whose gradient could not be computed "
                                   "(a difference step failed numerically)") != 0)
            fail_msg("jobs %d: stop reason '%s'", jobs, r->stop_reason);
        assert_int_equal(r->runs, 2);
        vibopt_optimize_free(h);
    }
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(optimize_should_reach_full_decoupling),
        cmocka_unit_test(optimize_should_end_inside_the_frequency_window),
        cmocka_unit_test(bounds_should_never_be_violated),
        cmocka_unit_test(infeasible_problem_should_be_reported_as_infeasible),
        cmocka_unit_test(same_seed_should_give_identical_results),
        cmocka_unit_test(unknown_algorithm_should_name_file_line_column_and_the_choices),
        cmocka_unit_test(unknown_algorithm_in_a_file_should_point_at_its_line),
        cmocka_unit_test(fixed_variables_should_stay_put),
        cmocka_unit_test(catalogue_should_snap_to_parts_and_keep_the_continuous_design),
        cmocka_unit_test(stop_request_should_keep_the_best_design_so_far),
        cmocka_unit_test(engine_design_should_become_feasible_and_better),
        cmocka_unit_test(catalogue_whose_every_combination_fails_should_say_so),
        cmocka_unit_test(catalogue_should_count_the_combinations_it_drops),
        cmocka_unit_test(engine_problem_file_should_optimise_to_a_feasible_catalogue_design),
        cmocka_unit_test(summary_should_list_variables_terms_and_constraints),
        cmocka_unit_test(max_evaluations_should_never_be_exceeded),
        cmocka_unit_test(check_text_should_use_the_file_units_and_name_the_subject),
        cmocka_unit_test(gradient_that_cannot_be_computed_should_end_the_run_saying_so),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
