/* test_operating.c: the operating point's warnings (contract part three, "Operating point at
 * a kink"): an axis parked within 1 % of its travel (at least 0.1 mm) of a table knot or a
 * snubber gap is named with its load case and the two one-sided tangent rates. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/analysis.h"
#include "vibopt/problem.h"

/* A 100 kg block on four mounts in its COG plane: each carries 245.17 N of its weight in w.
 * The mounts' w law and travel are the test's. */
static vibopt_problem *block(const char *law, const char *travel, int operating)
{
    char mounts[3000] = "", text[4096];
    for (int i = 0; i < 4; i++) {
        char one[600];
        snprintf(one, sizeof one,
                 "  - name: m%d\n"
                 "    position: [%d, %d, 0]\n"
                 "    stiffness: [120, 120, 150]\n"
                 "    curves: {w: %s}\n"
                 "%s",
                 i + 1, i & 1 ? 250 : -250, i & 2 ? 150 : -150, law, travel);
        strcat(mounts, one);
    }
    snprintf(text, sizeof text,
             "vibopt: 1\n"
             "units: {length: mm, stiffness: N/mm}\n"
             "bodies:\n"
             "  - {name: block, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 3, Iyy: 12, "
             "Izz: 9}}\n"
             "mounts:\n%s"
             "loads:\n"
             "  - {name: idle-drive, gravity: true}\n"
             "%s",
             mounts, operating ? "operating_point: idle-drive\n" : "");
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "kink.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    return p;
}

/* The analysis' warnings that contain text, counted (the first one into *first). */
static size_t warnings_with(const vibopt_problem *p, const char *text, const char **first,
                            vibopt_analysis **keep)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    size_t n = 0;
    *first = NULL;
    for (size_t i = 0; i < vibopt_analysis_warning_count(a); i++)
        if (strstr(vibopt_analysis_warning(a, i), text)) {
            if (!n)
                *first = vibopt_analysis_warning(a, i);
            n++;
        }
    *keep = a;
    return n;
}

#define SNUBBER "{snubber: {gap: [-0.4, 0.4], rate: 850}}"

/* The weight takes each w axis 0.185 mm past its 0.4 mm gap (tangent 1000 N/mm): inside
 * 1 % of a 20 mm travel (0.2 mm), outside 1 % of 10 mm (so 0.1 mm) and outside 0.1 mm
 * without travel. */
static void snubber_gap_should_warn_within_one_percent_of_travel(void **state)
{
    (void)state;
    const char *w;
    vibopt_analysis *a;
    vibopt_problem *p = block(SNUBBER, "    travel: {u: [-5, 5], v: [-5, 5], w: [-20, 20]}\n", 1);
    assert_int_equal(warnings_with(p, "operating point", &w, &a), 4);
    assert_non_null(strstr(w, "operating point 'idle-drive': mount m1 axis w sits 0.185 mm from "
                              "the snubber gap at -0.4 mm, where the tangent rate is 1000 N/mm "
                              "below and 150 N/mm above; the modes and responses use 1000 N/mm"));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);

    p = block(SNUBBER, "    travel: {u: [-5, 5], v: [-5, 5], w: [-10, 10]}\n", 1);
    assert_int_equal(warnings_with(p, "operating point", &w, &a), 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);

    p = block(SNUBBER, "", 1);
    assert_int_equal(warnings_with(p, "operating point", &w, &a), 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* A table whose knot at -1.6 mm carries 240 N: the weight's 245.17 N take the axis 0.028 mm
 * past it, into the 185.7 N/mm segment (150 N/mm above the knot). Without an operating point
 * nothing is linearised there, and nothing is said. */
static void table_knot_should_warn_with_both_rates(void **state)
{
    (void)state;
    const char *law = "[[-3, -500], [-1.6, -240], [0, 0], [2, 300]]", *w;
    vibopt_analysis *a;
    vibopt_problem *p = block(law, "", 1);
    assert_int_equal(warnings_with(p, "operating point", &w, &a), 4);
    assert_non_null(strstr(w, "mount m1 axis w sits 0.0278 mm from the curve's knot at -1.6 mm, "
                              "where the tangent rate is 185.7 N/mm below and 150 N/mm above; "
                              "the modes and responses use 185.7 N/mm"));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);

    p = block(law, "", 0);
    assert_int_equal(warnings_with(p, "operating point", &w, &a), 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(snubber_gap_should_warn_within_one_percent_of_travel),
        cmocka_unit_test(table_knot_should_warn_with_both_rates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
