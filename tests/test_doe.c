/* test_doe.c: the design of experiments (contract 12.2): every row is the single evaluation
 * of its design, the points of each method, the best point, the main effects, the same bits
 * on any thread count. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/doe.h"
#include "vibopt/analysis.h"
#include "vibopt/objective.h"
#include "design/robust.h"
#include "model/problem_impl.h"

static const char *const base =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: engine, mass: 250 kg, cog: [0, 0, 0], inertia: {Ixx: 45, Iyy: 80, Izz: 110}}\n"
    "mounts:\n"
    "  - {name: m1, body: engine, position: [0.2, 0.2, -0.05], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m2, body: engine, position: [0.2, -0.2, -0.05], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m3, body: engine, position: [-0.25, 0, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k1, mounts: [m1, m2], param: stiffness.scale, min: 0.5, max: 2}\n"
    "    - {name: x3, mounts: [m3], param: position.x, min: -0.35, max: -0.15}\n"
    "  objective:\n"
    "    decoupling: {weight: 1}\n"
    "    tilt: {weight: 0.5, load: weight}\n"
    "  constraints:\n"
    "    frequency: {min: 1 Hz}\n"
    "    static_deflection: {load: weight, max: 5 mm}\n";

static vibopt_problem *load(const char *doe)
{
    char text[4096];
    snprintf(text, sizeof text, "%s%s\n", base, doe);
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "doe.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    return p;
}

static const vibopt_doe_result *run(vibopt_doe **d, const vibopt_problem *p, int jobs)
{
    *d = vibopt_doe_create(p);
    assert_non_null(*d);
    vibopt_status st = vibopt_doe_run(*d, jobs);
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_doe_errmsg(*d));
    assert_int_equal(st, VIBOPT_OK);
    return vibopt_doe_get(*d);
}

static void doe_rows_should_equal_single_evaluations(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: lhs, samples: 12, seed: 3}");
    vibopt_doe *d;
    const vibopt_doe_result *r = run(&d, p, 2);
    assert_int_equal(r->npoints, 12);
    vibopt_objective *o = vibopt_objective_create(p);
    double vals[256];
    assert_true(r->nmetrics <= 256);
    for (size_t i = 0; i < r->npoints; i++) {
        char msg[512];
        assert_int_equal(vibopt_objective_run(o, r->x + i * r->nvars), VIBOPT_OK);
        assert_int_equal(vo_robust_metric_row(p, o, vals, msg), VIBOPT_OK);
        /* the same code path: the same bits */
        assert_memory_equal(vals, r->values + i * r->nmetrics, r->nmetrics * sizeof *vals);
        const vibopt_objective_result *res = vibopt_objective_get(o);
        assert_int_equal(res->feasible, r->feasible[i]);
        assert_memory_equal(&res->objective, &r->objective[i], sizeof(double));
        /* and the plain analysis of that design agrees on the frequencies */
        const vibopt_problem *q = vibopt_objective_design(o);
        vibopt_analysis *a = vibopt_analysis_create(q);
        assert_int_equal(vibopt_analysis_run(a, q), VIBOPT_OK);
        const vibopt_modes *m = vibopt_analysis_modes(a);
        for (size_t k = 0; k < 6; k++) {
            assert_string_equal(r->metrics[2 * k].name + strlen("modeN"), ".frequency_hz");
            assert_true(fabs(m->freq_hz[k] - r->values[i * r->nmetrics + 2 * k]) <=
                        1e-9 * m->freq_hz[k]);
        }
        vibopt_analysis_free(a);
    }
    vibopt_objective_free(o);
    vibopt_doe_free(d);
    vibopt_problem_free(p);
}

static void doe_metrics_should_carry_the_contract_names(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: sobol, samples: 4}");
    vibopt_doe *d;
    const vibopt_doe_result *r = run(&d, p, 1);
    static const char *const want[] = {
        "mode1.frequency_hz", "mode1.decoupling", "mode6.decoupling",
        "static.weight.max_deflection", "constraint.frequency.min",
        "constraint.static_deflection.weight.max"};
    for (size_t w = 0; w < sizeof want / sizeof want[0]; w++) {
        int found = 0;
        for (size_t m = 0; m < r->nmetrics; m++)
            found |= strcmp(r->metrics[m].name, want[w]) == 0;
        if (!found)
            print_error("no metric %s\n", want[w]);
        assert_true(found);
    }
    vibopt_doe_free(d);
    vibopt_problem_free(p);
}

static void factorial_should_take_every_level_equally_often(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: factorial, levels: 4}");
    vibopt_doe *d;
    const vibopt_doe_result *r = run(&d, p, 2);
    assert_int_equal(r->npoints, 16);
    assert_int_equal(r->nbins, 4);
    for (size_t v = 0; v < 2; v++) {
        const vo_variable *var = &p->design.vars[v];
        for (size_t l = 0; l < 4; l++) {
            double want = l == 3 ? var->max : var->min + (double)l * (var->max - var->min) / 3;
            size_t n = 0;
            double sum = 0;
            for (size_t i = 0; i < r->npoints; i++)
                if (r->x[i * 2 + v] == want) {
                    n++;
                    sum += r->values[i * r->nmetrics]; /* mode1.frequency_hz */
                }
            assert_int_equal(n, 4);
            assert_int_equal(r->bin_count[v * 4 + l], 4);
            assert_true(r->bin_x[v * 4 + l] == want);
            /* the main effect is the level's mean */
            assert_true(fabs(r->effect[(v * r->nmetrics + 0) * 4 + l] - sum / 4) <=
                        1e-12 * sum);
        }
    }
    vibopt_doe_free(d);
    vibopt_problem_free(p);
}

static void lhs_should_put_one_point_in_each_stratum(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: lhs, samples: 25, seed: 11}");
    vibopt_doe *d;
    const vibopt_doe_result *r = run(&d, p, 1);
    for (size_t v = 0; v < 2; v++) {
        int hit[25] = {0};
        for (size_t i = 0; i < 25; i++) {
            double t = (r->x[i * 2 + v] - r->lo[v]) / (r->hi[v] - r->lo[v]);
            assert_true(t >= 0 && t < 1);
            hit[(int)floor(t * 25)]++;
        }
        for (int s = 0; s < 25; s++)
            assert_int_equal(hit[s], 1);
    }
    vibopt_doe_free(d);
    vibopt_problem_free(p);
}

static void sobol_should_repeat_for_a_seed_and_move_with_it(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: sobol, samples: 16, seed: 5}");
    vibopt_problem *q = load("doe: {method: sobol, samples: 16, seed: 6}");
    vibopt_doe *a, *b, *c;
    const vibopt_doe_result *ra = run(&a, p, 1), *rb = run(&b, p, 3), *rc = run(&c, q, 1);
    assert_memory_equal(ra->x, rb->x, 32 * sizeof(double));
    assert_memory_equal(ra->values, rb->values, 16 * ra->nmetrics * sizeof(double));
    assert_memory_equal(ra->effect, rb->effect, 2 * ra->nmetrics * ra->nbins * sizeof(double));
    assert_true(memcmp(ra->x, rc->x, 32 * sizeof(double)) != 0);
    for (size_t i = 0; i < 32; i++)
        assert_true(ra->x[i] >= ra->lo[i % 2] && ra->x[i] <= ra->hi[i % 2]);
    vibopt_doe_free(a);
    vibopt_doe_free(b);
    vibopt_doe_free(c);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

static void best_should_be_the_lowest_feasible_objective(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: factorial, levels: 5}");
    vibopt_doe *d;
    const vibopt_doe_result *r = run(&d, p, 2);
    assert_true(r->has_objective);
    size_t best = (size_t)-1, nf = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        nf += (size_t)r->feasible[i];
        if (r->feasible[i] && (best == (size_t)-1 || r->objective[i] < r->objective[best]))
            best = i;
    }
    assert_int_equal(r->nfeasible, nf);
    if (!(nf > 0 && nf < r->npoints))
        print_error("feasible %zu of %zu\n", nf, r->npoints);
    assert_true(nf > 0 && nf < r->npoints); /* the box has both kinds */
    assert_int_equal(r->best, best);
    vibopt_doe_free(d);
    vibopt_problem_free(p);
}

/* From code: a problem without doe: gets doe:'s defaults, and vibopt_doe_set gives the same
 * bits as the doe: block of the same method, points and seed. */
static void doe_set_should_act_as_the_doe_block(void **state)
{
    (void)state;
    vibopt_problem *plain = load(""), *lhs = load("doe: {method: lhs, samples: 9, seed: 4}");
    vibopt_problem *fac = load("doe: {method: factorial, levels: 3}");
    vibopt_doe *d = vibopt_doe_create(plain), *a, *f;
    assert_non_null(d);
    assert_int_equal(vibopt_doe_run(d, 1), VIBOPT_OK);
    assert_string_equal(vibopt_doe_get(d)->method, "lhs");
    assert_int_equal(vibopt_doe_get(d)->npoints, 100);
    assert_int_equal(vibopt_doe_set(d, "lhs", 9, 4), VIBOPT_OK);
    assert_int_equal(vibopt_doe_run(d, 2), VIBOPT_OK);
    const vibopt_doe_result *r = vibopt_doe_get(d), *ra = run(&a, lhs, 1);
    assert_int_equal(r->npoints, 9);
    assert_int_equal(r->seed, 4);
    assert_memory_equal(r->x, ra->x, 9 * 2 * sizeof(double));
    assert_memory_equal(r->values, ra->values, 9 * ra->nmetrics * sizeof(double));
    assert_memory_equal(r->objective, ra->objective, 9 * sizeof(double));
    assert_int_equal(r->best, ra->best);
    assert_int_equal(vibopt_doe_set(d, "factorial", 3, 0), VIBOPT_OK);
    assert_int_equal(vibopt_doe_run(d, 1), VIBOPT_OK);
    const vibopt_doe_result *rf = run(&f, fac, 2);
    r = vibopt_doe_get(d);
    assert_int_equal(r->npoints, 9);
    assert_int_equal(r->levels, 3);
    assert_memory_equal(r->x, rf->x, 9 * 2 * sizeof(double));
    assert_memory_equal(r->values, rf->values, 9 * rf->nmetrics * sizeof(double));
    /* refused: the settings kept */
    assert_int_equal(vibopt_doe_set(d, "grid", 9, 1), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_doe_errmsg(d), "expected lhs, sobol or factorial"));
    assert_int_equal(vibopt_doe_set(d, "factorial", 1, 1), VIBOPT_EARG);
    assert_int_equal(vibopt_doe_set(d, "factorial", 1001, 1), VIBOPT_EARG);
    assert_int_equal(vibopt_doe_set(d, "lhs", 0, 1), VIBOPT_EARG);
    assert_int_equal(vibopt_doe_set(d, NULL, 5, 1), VIBOPT_EARG);
    assert_int_equal(vibopt_doe_set(NULL, "lhs", 5, 1), VIBOPT_EARG);
    assert_int_equal(vibopt_doe_run(d, 1), VIBOPT_OK);
    assert_string_equal(vibopt_doe_get(d)->method, "factorial");
    vibopt_doe_free(d);
    vibopt_doe_free(a);
    vibopt_doe_free(f);
    vibopt_problem_free(plain);
    vibopt_problem_free(lhs);
    vibopt_problem_free(fac);
}

/* An empty bin has no mean: NaN, not 0 (the convention of "not available"). */
static void empty_bin_effect_should_be_nan(void **state)
{
    (void)state;
    vibopt_problem *p = load("doe: {method: lhs, samples: 2, seed: 1}");
    vibopt_doe *d;
    const vibopt_doe_result *r = run(&d, p, 1);
    size_t empty = 0;
    for (size_t v = 0; v < r->nvars; v++)
        for (size_t b = 0; b < r->nbins; b++)
            if (!r->bin_count[v * r->nbins + b]) {
                empty++;
                assert_true(isnan(r->effect[(v * r->nmetrics) * r->nbins + b]));
            }
    assert_true(empty > 0); /* 2 points in 5 bins */
    vibopt_doe_free(d);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(doe_rows_should_equal_single_evaluations),
        cmocka_unit_test(doe_metrics_should_carry_the_contract_names),
        cmocka_unit_test(factorial_should_take_every_level_equally_often),
        cmocka_unit_test(lhs_should_put_one_point_in_each_stratum),
        cmocka_unit_test(sobol_should_repeat_for_a_seed_and_move_with_it),
        cmocka_unit_test(best_should_be_the_lowest_feasible_objective),
        cmocka_unit_test(doe_set_should_act_as_the_doe_block),
        cmocka_unit_test(empty_bin_effect_should_be_nan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
