/* test_correlate.c: correlation with measured modes (contract 12.3): MAC, pairing by MAC and
 * by frequency order, frequency errors, bad arguments, and the pipeline's block. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/correlate.h"
#include "vibopt/analysis.h"
#include "fixture.h"

static void mac_of_a_mode_with_itself_should_be_one(void **state)
{
    (void)state;
    const double a[6] = {0.3, -1, 0.2, 0.05, 0, 0.7};
    double b[6];
    for (int k = 0; k < 6; k++)
        b[k] = -2.5 * a[k]; /* scale and sign do not matter */
    assert_true(fabs(vibopt_mac(a, a, 6) - 1) < 1e-15);
    assert_true(fabs(vibopt_mac(a, b, 6) - 1) < 1e-15);
}

static void mac_of_orthogonal_modes_should_be_zero(void **state)
{
    (void)state;
    const double a[6] = {1, 1, 0, 0, 2, 0}, b[6] = {1, -1, 3, 0, 0, 0};
    assert_true(vibopt_mac(a, b, 6) == 0);
    const double c[6] = {1, 0, 0, 0, 0, 0}, d[6] = {1, 1, 0, 0, 0, 0};
    assert_true(fabs(vibopt_mac(c, d, 6) - 0.5) < 1e-15);
    const double z[6] = {0};
    assert_true(isnan(vibopt_mac(a, z, 6))); /* no MAC: not available */
    assert_true(isnan(vibopt_mac(NULL, a, 6)));
}

/* The computed modes of the prism, the measured ones the same shapes in another order. */
static void pairing_should_find_permuted_measured_modes(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *m = vibopt_analysis_modes(a);
    size_t n = m->n;
    const size_t perm[4] = {4, 1, 5, 0};
    double hz[4], shape[4 * 6];
    assert_int_equal(n, 6);
    for (size_t i = 0; i < 4; i++) {
        hz[i] = 1.1 * m->freq_hz[perm[i]];
        for (size_t k = 0; k < n; k++)
            shape[i * n + k] = 3 * m->shape[perm[i] * n + k] + 1e-3 * (double)k;
    }
    vibopt_correlation *c = NULL;
    char msg[256];
    c = vibopt_correlate(n, 4, hz, shape, n, m->freq_hz, m->shape, msg, sizeof msg);
    assert_non_null(c);
    assert_true(c->has_shapes);
    for (size_t i = 0; i < 4; i++) {
        assert_int_equal(c->pair[i], perm[i] + 1); /* 1-based */
        assert_true(c->pair_mac[i] > 0.99);
        assert_true(fabs(c->error_pct[i] - 100 * (1 / 1.1 - 1)) < 1e-9);
        assert_true(c->computed_hz[i] == m->freq_hz[perm[i]]);
        for (size_t j = 0; j < n; j++) /* the matrix is the MAC of each pair of shapes */
            assert_true(fabs(c->mac[i * n + j] -
                             vibopt_mac(shape + i * n, m->shape + j * n, n)) < 1e-15);
    }
    vibopt_correlation_free(c);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void pairing_should_take_the_largest_mac_first(void **state)
{
    (void)state;
    /* measured 0 is close to computed 0 (MAC 0.8) but measured 1 is computed 0 itself: the
     * greedy pairing gives computed 0 to measured 1 and measured 0 gets computed 1 */
    const double calc_hz[2] = {5, 8};
    const double calc[2 * 2] = {1, 0, 0, 1};
    const double meas_hz[2] = {5, 5.2};
    const double meas[2 * 2] = {1, 0.5, 1, 0};
    vibopt_correlation *c = NULL;
    char msg[256];
    c = vibopt_correlate(2, 2, meas_hz, meas, 2, calc_hz, calc, msg, sizeof msg);
    assert_non_null(c);
    assert_int_equal(c->pair[1], 1);
    assert_int_equal(c->pair[0], 2);
    assert_true(fabs(c->pair_mac[0] - 0.2) < 1e-15);
    assert_true(fabs(c->error_pct[0] - 100 * (8 - 5) / 5.0) < 1e-12);
    vibopt_correlation_free(c);
}

static void frequency_only_should_pair_in_frequency_order(void **state)
{
    (void)state;
    const double calc_hz[4] = {4, 6, 9, 12};
    const double meas_hz[3] = {9.5, 4.2, 6.6};
    vibopt_correlation *c = NULL;
    char msg[256];
    c = vibopt_correlate(6, 3, meas_hz, NULL, 4, calc_hz, NULL, msg, sizeof msg);
    assert_non_null(c);
    assert_false(c->has_shapes);
    assert_null(c->mac);
    assert_int_equal(c->pair[0], 3);
    assert_int_equal(c->pair[1], 1);
    assert_int_equal(c->pair[2], 2);
    assert_true(fabs(c->error_pct[0] - 100 * (9 - 9.5) / 9.5) < 1e-12);
    assert_true(fabs(c->error_pct[1] - 100 * (4 - 4.2) / 4.2) < 1e-12);
    vibopt_correlation_free(c);
}

static void correlate_should_refuse_bad_arguments(void **state)
{
    (void)state;
    const double hz[2] = {4, 6}, bad[1] = {-1}, zero[2] = {0, 0}, calc[4] = {1, 0, 0, 1};
    char msg[256];
    /* more measured than computed modes */
    assert_null(vibopt_correlate(2, 3, hz, NULL, 2, hz, NULL, msg, sizeof msg));
    assert_null(vibopt_correlate(2, 1, bad, NULL, 2, hz, NULL, msg, sizeof msg));
    assert_non_null(strstr(msg, "not positive"));
    assert_null(vibopt_correlate(2, 1, hz, zero, 2, hz, calc, msg, sizeof msg));
    assert_non_null(strstr(msg, "all zero"));
    assert_null(vibopt_correlate(2, 1, hz, NULL, 2, NULL, NULL, NULL, 0));
}

/* measured: read in file units, kept by a copy (deep: both free cleanly). */
static void measured_modes_should_be_read_and_copied(void **state)
{
    (void)state;
    static const char text[] =
        "vibopt: 1\n"
        "units: {frequency: Hz}\n"
        "bodies:\n"
        "  - {name: b, mass: 10 kg, cog: [0, 0, 0], inertia: {Ixx: 1, Iyy: 1, Izz: 1}}\n"
        "mounts:\n"
        "  - {name: m1, body: b, position: [0.1, 0.1, 0], stiffness: [1e4, 1e4, 1e4]}\n"
        "  - {name: m2, body: b, position: [-0.1, 0.1, 0], stiffness: [1e4, 1e4, 1e4]}\n"
        "  - {name: m3, body: b, position: [0, -0.1, 0], stiffness: [1e4, 1e4, 1e4]}\n"
        "measured:\n"
        "  modes:\n"
        "    - {frequency: 360 cpm, shape: [0, 0, 1, 0, 0, 0]}\n"
        "    - {frequency: 8 Hz, shape: [1, 0, 0, 0, 0.5, 0]}\n";
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "m.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    assert_int_equal(p->measured.nmodes, 2);
    assert_true(p->measured.has_shapes);
    assert_true(fabs(p->measured.modes[0].freq_hz - 6) < 1e-12);
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_int_equal(c->measured.nmodes, 2);
    assert_true(c->measured.modes[1].shape != p->measured.modes[1].shape);
    assert_memory_equal(c->measured.modes[1].shape, p->measured.modes[1].shape,
                        6 * sizeof(double));
    vibopt_problem_free(p);
    vibopt_problem_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mac_of_a_mode_with_itself_should_be_one),
        cmocka_unit_test(mac_of_orthogonal_modes_should_be_zero),
        cmocka_unit_test(pairing_should_find_permuted_measured_modes),
        cmocka_unit_test(pairing_should_take_the_largest_mac_first),
        cmocka_unit_test(frequency_only_should_pair_in_frequency_order),
        cmocka_unit_test(correlate_should_refuse_bad_arguments),
        cmocka_unit_test(measured_modes_should_be_read_and_copied),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
