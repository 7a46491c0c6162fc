/* test_units.c: unit suffixes to SI, default units, and rejection of wrong or bad numbers. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include "model/units.h"

#define PI 3.14159265358979323846
#define LBF (0.45359237 * 9.80665)

static void assert_rel(double got, double want, const char *what)
{
    double tol = 1e-12 * fmax(fabs(want), 1e-300);
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g", what, got, want);
}

static double parse_ok(const vo_units *u, vo_quantity q, const char *text)
{
    char err[VO_UNITS_ERR_MAX] = "";
    double v = NAN;
    vibopt_status st = vo_units_parse(u, q, text, strlen(text), &v, err);
    if (st != VIBOPT_OK)
        fail_msg("'%s' as %s: unexpected error: %s", text, vo_quantity_name(q), err);
    return v;
}

static void parse_bad(const vo_units *u, vo_quantity q, const char *text, const char *expect)
{
    char err[VO_UNITS_ERR_MAX] = "";
    double v = 12.5;
    vibopt_status st = vo_units_parse(u, q, text, strlen(text), &v, err);
    if (st != VIBOPT_EINPUT)
        fail_msg("'%s' as %s: expected VIBOPT_EINPUT, got %d (value %g)", text,
                 vo_quantity_name(q), (int)st, v);
    assert_true(v == 12.5);
    if (expect && !strstr(err, expect))
        fail_msg("'%s': message '%s' lacks '%s'", text, err, expect);
}

typedef struct conv {
    vo_quantity q;
    const char *text;
    double si;
} conv;

static const conv conversions[] = {
    {VO_Q_LENGTH, "2.385 m", 2.385},
    {VO_Q_LENGTH, "238.5 mm", 0.2385},
    {VO_Q_LENGTH, "23.85 cm", 0.2385},
    {VO_Q_LENGTH, "2.385 in", 2.385 * 0.0254},
    {VO_Q_LENGTH, "-60mm", -0.06},
    {VO_Q_MASS, "250 kg", 250},
    {VO_Q_MASS, "10 g", 0.01},
    {VO_Q_MASS, "551.2 lb", 551.2 * 0.45359237},
    {VO_Q_FORCE, "1.25 N", 1.25},
    {VO_Q_FORCE, "3.5 kN", 3500},
    {VO_Q_FORCE, "7 lbf", 7 * LBF},
    {VO_Q_MOMENT, "320 N*m", 320},
    {VO_Q_MOMENT, "320 N m", 320},
    {VO_Q_MOMENT, "320 N·m", 320},
    {VO_Q_MOMENT, "1.5 kN*m", 1500},
    {VO_Q_MOMENT, "85 lbf*in", 85 * LBF * 0.0254},
    {VO_Q_MOMENT, "1e3 N*m", 1000},
    {VO_Q_STIFFNESS, "10000 N/m", 10000},
    {VO_Q_STIFFNESS, "150 N/mm", 150000},
    {VO_Q_STIFFNESS, "150 kN/m", 150000},
    {VO_Q_STIFFNESS, "0.3 kN/mm", 300000},
    {VO_Q_STIFFNESS, "850 lbf/in", 850 * LBF / 0.0254},
    {VO_Q_ROT_STIFFNESS, "4200 N*m/rad", 4200},
    {VO_Q_ROT_STIFFNESS, "73.3 N*m/deg", 73.3 * 180 / PI},
    {VO_Q_DAMPING, "300 N*s/m", 300},
    {VO_Q_DAMPING, "0.3 N*s/mm", 300},
    {VO_Q_DAMPING, "0.3 N s/mm", 300},
    {VO_Q_DAMPING, "450 N s/m", 450},
    {VO_Q_INERTIA, "45 kg*m^2", 45},
    {VO_Q_INERTIA, "45 kg m^2", 45},
    {VO_Q_INERTIA, "45 kg m²", 45},
    {VO_Q_INERTIA, "45e6 kg*mm^2", 45},
    {VO_Q_ACCELERATION, "9.80665 m/s^2", 9.80665},
    {VO_Q_ACCELERATION, "10 g", 98.0665},
    {VO_Q_ACCELERATION, "-9.80665", -9.80665},
    {VO_Q_TIME, "1 s", 1},
    {VO_Q_TIME, "10 ms", 0.01},
    {VO_Q_FREQUENCY, "8.63 Hz", 8.63},
    {VO_Q_FREQUENCY, "750 rpm", 12.5},
    {VO_Q_FREQUENCY, "60 CPM", 1},
    {VO_Q_FREQUENCY, "2092 CPM", 2092.0 / 60},
    {VO_Q_FREQUENCY, "6.2831853071795862 rad/s", 6.2831853071795862 / (2 * PI)},
    {VO_Q_ANGLE, "12 deg", 12 * PI / 180},
    {VO_Q_ANGLE, "12", 12 * PI / 180},
    {VO_Q_ANGLE, "0.25 rad", 0.25},
    {VO_Q_PERCENT, "15%", 0.15},
    {VO_Q_NONE, "12%", 0.12},         /* a dimensionless number may be a percent */
    {VO_Q_NONE, "0.12", 0.12},
    {VO_Q_MOMENT, "320 Nm", 320},
    {VO_Q_MOMENT, "320 N.m", 320},
    {VO_Q_MOMENT, "320 N m", 320},
    {VO_Q_MOMENT, "2.87 kNm", 2870},
    {VO_Q_MOMENT, "2.87 kN.m", 2870},
    {VO_Q_MOMENT, "1500 Nmm", 1.5},
    {VO_Q_ROT_STIFFNESS, "400 Nm/rad", 400},
    {VO_Q_PERCENT, "85 %", 0.85},
    {VO_Q_PERCENT, "0.85", 0.85},
    {VO_Q_UNBALANCE, "0.2533 kg*m", 0.2533},
    {VO_Q_UNBALANCE, "0.2533 kg m", 0.2533},
    {VO_Q_UNBALANCE, "253.3 kg*mm", 0.2533},
    {VO_Q_UNBALANCE, "2533 g*mm", 0.002533},
    {VO_Q_NONE, "2.385", 2.385},
    {VO_Q_NONE, "+1", 1},
    {VO_Q_NONE, "-.5e-3", -0.0005},
    {VO_Q_LENGTH, "  4.5 mm  ", 0.0045},
};

static void units_should_convert_every_unit_to_si(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof conversions / sizeof conversions[0]; i++) {
        const conv *cv = &conversions[i];
        assert_rel(parse_ok(NULL, cv->q, cv->text), cv->si, cv->text);
    }
}

static void units_should_read_bare_numbers_as_si_except_angles(void **state)
{
    vo_units u;
    (void)state;
    vo_units_init(&u);
    assert_rel(parse_ok(&u, VO_Q_LENGTH, "0.22"), 0.22, "length");
    assert_rel(parse_ok(&u, VO_Q_STIFFNESS, "150000"), 150000, "stiffness");
    assert_rel(parse_ok(&u, VO_Q_FREQUENCY, "12.09"), 12.09, "frequency");
    assert_rel(parse_ok(&u, VO_Q_ANGLE, "90"), PI / 2, "angle in degrees");
    assert_rel(parse_ok(&u, VO_Q_TIME, "0.01"), 0.01, "time");
}

static void units_should_apply_the_default_unit_block(void **state)
{
    vo_units u;
    char err[VO_UNITS_ERR_MAX];
    (void)state;
    vo_units_init(&u);
    assert_int_equal(vo_units_set_default(&u, VO_Q_LENGTH, "mm", 2, err), VIBOPT_OK);
    assert_int_equal(vo_units_set_default(&u, VO_Q_STIFFNESS, "N/mm", 4, err), VIBOPT_OK);
    assert_int_equal(vo_units_set_default(&u, VO_Q_DAMPING, "N s/mm", 6, err), VIBOPT_OK);
    assert_int_equal(vo_units_set_default(&u, VO_Q_ANGLE, "rad", 3, err), VIBOPT_OK);
    assert_int_equal(vo_units_set_default(&u, VO_Q_FREQUENCY, "rpm", 3, err), VIBOPT_OK);
    assert_rel(parse_ok(&u, VO_Q_LENGTH, "220"), 0.22, "length mm");
    assert_rel(parse_ok(&u, VO_Q_LENGTH, "2 m"), 2, "explicit unit wins");
    assert_rel(parse_ok(&u, VO_Q_STIFFNESS, "150"), 150000, "stiffness N/mm");
    assert_rel(parse_ok(&u, VO_Q_DAMPING, "0.6"), 600, "damping N s/mm");
    assert_rel(parse_ok(&u, VO_Q_ANGLE, "0.5"), 0.5, "angle rad");
    assert_rel(parse_ok(&u, VO_Q_FREQUENCY, "750"), 12.5, "frequency rpm");
    assert_rel(parse_ok(&u, VO_Q_MASS, "250"), 250, "untouched mass");
    assert_string_equal(u.name[VO_Q_DAMPING], "N*s/mm");
}

static void units_should_reject_a_default_of_the_wrong_quantity(void **state)
{
    vo_units u;
    char err[VO_UNITS_ERR_MAX] = "";
    (void)state;
    vo_units_init(&u);
    assert_int_equal(vo_units_set_default(&u, VO_Q_STIFFNESS, "mm", 2, err), VIBOPT_EINPUT);
    assert_non_null(strstr(err, "stiffness"));
    assert_int_equal(vo_units_set_default(&u, VO_Q_LENGTH, "furlong", 7, err), VIBOPT_EINPUT);
    assert_rel(u.scale[VO_Q_LENGTH], 1.0, "default untouched");
}

static void units_should_reject_a_unit_of_another_quantity(void **state)
{
    (void)state;
    parse_bad(NULL, VO_Q_STIFFNESS, "10 mm", "expected a stiffness");
    parse_bad(NULL, VO_Q_STIFFNESS, "10 mm", "length");
    parse_bad(NULL, VO_Q_LENGTH, "150 N/mm", "expected a length");
    parse_bad(NULL, VO_Q_FREQUENCY, "12 deg", "frequency");
    parse_bad(NULL, VO_Q_TIME, "10 Hz", "time");
    parse_bad(NULL, VO_Q_MASS, "10 m/s^2", "mass");
    parse_bad(NULL, VO_Q_NONE, "3 mm", "plain number");
    parse_bad(NULL, VO_Q_ANGLE, "15%", "angle");
}

static void units_should_reject_non_finite_and_malformed_numbers(void **state)
{
    (void)state;
    parse_bad(NULL, VO_Q_LENGTH, "nan", "finite");
    parse_bad(NULL, VO_Q_LENGTH, ".nan", "finite");
    parse_bad(NULL, VO_Q_LENGTH, "-.inf", "finite");
    parse_bad(NULL, VO_Q_LENGTH, "inf mm", NULL);
    parse_bad(NULL, VO_Q_LENGTH, "Infinity", "finite");
    parse_bad(NULL, VO_Q_LENGTH, "1e999", "out of range");
    parse_bad(NULL, VO_Q_LENGTH, "-1e400 mm", "out of range");
    parse_bad(NULL, VO_Q_STIFFNESS, "1e308 kN/mm", "out of range");
    parse_bad(NULL, VO_Q_LENGTH, "", "expected a number");
    parse_bad(NULL, VO_Q_LENGTH, "abc", "expected a number");
    parse_bad(NULL, VO_Q_LENGTH, "1.2.3", NULL);
    parse_bad(NULL, VO_Q_LENGTH, "0x10", NULL);
    parse_bad(NULL, VO_Q_LENGTH, "10 furlong", "unknown unit 'furlong'");
    parse_bad(NULL, VO_Q_LENGTH, "1,5 mm", NULL);
}

static void units_should_name_quantities_and_keys(void **state)
{
    (void)state;
    assert_int_equal(vo_quantity_from_key("length"), VO_Q_LENGTH);
    assert_int_equal(vo_quantity_from_key("rotational_stiffness"), VO_Q_ROT_STIFFNESS);
    assert_int_equal(vo_quantity_from_key("unbalance"), VO_Q_UNBALANCE);
    assert_int_equal(vo_quantity_from_key("percent"), VO_NQUANTITIES);
    assert_int_equal(vo_quantity_from_key("lenght"), VO_NQUANTITIES);
    assert_string_equal(vo_quantity_name(VO_Q_STIFFNESS), "stiffness");
    double v = 0;
    assert_true(vo_units_number(" 2.5e3 ", 7, &v));
    assert_rel(v, 2500, "number");
    assert_false(vo_units_number("2.5 mm", 6, &v));
    assert_true(vo_units_lookup(VO_Q_FREQUENCY, "CPM", 3, &v));
    assert_rel(v, 1.0 / 60, "CPM");
    assert_false(vo_units_lookup(VO_Q_FREQUENCY, "g", 1, &v));
}

/* Every quantity has its plausibility row: 1 SI unit passes, 1e300 does not (a quantity
 * added without its row once read a NULL unit and crashed the reader). */
static void units_should_have_plausibility_limits_for_every_quantity(void **state)
{
    (void)state;
    char why[256];
    for (int q = 0; q < VO_NQUANTITIES; q++) {
        why[0] = '\0';
        if (!vo_units_plausible((vo_quantity)q, NULL, 1.0, why, sizeof why))
            fail_msg("quantity %s: 1 refused: %s", vo_quantity_name((vo_quantity)q), why);
        assert_int_equal(vo_units_plausible((vo_quantity)q, NULL, 1e300, why, sizeof why), 0);
        assert_non_null(strstr(why, "implausibly large"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(units_should_convert_every_unit_to_si),
        cmocka_unit_test(units_should_read_bare_numbers_as_si_except_angles),
        cmocka_unit_test(units_should_apply_the_default_unit_block),
        cmocka_unit_test(units_should_reject_a_default_of_the_wrong_quantity),
        cmocka_unit_test(units_should_reject_a_unit_of_another_quantity),
        cmocka_unit_test(units_should_reject_non_finite_and_malformed_numbers),
        cmocka_unit_test(units_should_name_quantities_and_keys),
        cmocka_unit_test(units_should_have_plausibility_limits_for_every_quantity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
