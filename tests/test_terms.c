/* test_terms.c: the objective terms' descriptor table (design/term_impl.h, vibopt/terms.h): every
 * term has its key, label, unit, axis label, reference and evaluator, and the reader's messages
 * list every term. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt.h"
#include "design/term_impl.h"
#include "model/terms_impl.h"
#include "study/study_impl.h"

static const char base_text[] =
    "vibopt: 1\n"
    "bodies: [{name: b, mass: 100, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]\n"
    "mounts:\n"
    "  - {name: m1, body: b, position: [0.3, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m2, body: b, position: [0.3, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m3, body: b, position: [-0.3, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m4, body: b, position: [-0.3, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "loads: [{name: weight, gravity: true}]\n";

/* the message of loading base_text + more, which must fail */
static void load_error(const char *more, char *msg, size_t cap)
{
    char text[4096];
    snprintf(text, sizeof text, "%s%s", base_text, more);
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "mem.problem"),
                     VIBOPT_EINPUT);
    snprintf(msg, cap, "%s", vibopt_errmsg(p));
    vibopt_problem_free(p);
}

/* key as a whole item of the list "(a, b, c)" in msg */
static int lists(const char *msg, const char *key)
{
    for (const char *s = msg; (s = strstr(s, key)) != NULL; s++) {
        char after = s[strlen(key)];
        int before = (s > msg && (s[-1] == '(' || s[-1] == ' '));
        if (before && (after == ',' || after == ')'))
            return 1;
    }
    return 0;
}

static void unknown_term_message_should_list_all_eight_terms(void **state)
{
    (void)state;
    char msg[1024];
    load_error("study:\n  variants: [{name: a}]\n  pareto: {x: decoupling, y: nonsense}\n", msg,
               sizeof msg);
    assert_non_null(strstr(msg, "study.pareto.y: unknown objective term 'nonsense'"));
    assert_int_equal(VIBOPT_NTERMS, 8);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        if (!lists(msg, vibopt_term_name(t)))
            fail_msg("'%s' is not in the message: %s", vibopt_term_name(t), msg);
}

static void every_term_should_have_its_row_and_its_file(void **state)
{
    (void)state;
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        const vo_term_desc *d = &vo_terms[t];
        char axis[256];
        assert_int_equal(d->id, t);
        assert_string_equal(d->key, vibopt_term_name(t));
        assert_true(strlen(d->key) > 0);
        if (!(d->label && strlen(d->label) > 0 && d->unit && strlen(d->unit) > 0))
            fail_msg("%s: no label or unit", d->key);
        assert_string_equal(vibopt_term_label(t), d->label);
        assert_string_equal(vibopt_term_unit(t), d->unit);
        snprintf(axis, sizeof axis, "%s (%s)", d->label, d->unit);
        assert_string_equal(vo_pareto_axis_label(t), axis);
        assert_non_null(d->impl);
        assert_non_null(d->impl->eval);
        if (!(d->impl->reference && strlen(d->impl->reference) > 0))
            fail_msg("%s: no reference", d->key);
        assert_true(d->option == vo_term_option(t) ||
                    (d->option && vo_term_option(t) && !strcmp(d->option, vo_term_option(t))));
    }
    assert_string_equal(vibopt_term_label(VIBOPT_NTERMS), "");
    assert_string_equal(vibopt_term_unit(-1), "");
    assert_string_equal(vo_pareto_axis_label(VIBOPT_NTERMS), "");
}

/* a term's row names the one option key it takes: any other key is refused, the message
 * listing weight and that key */
static void a_term_should_take_the_option_key_of_its_row(void **state)
{
    (void)state;
    char msg[1024], text[512];
    for (int t = 0; t < VIBOPT_NTERMS; t++) {
        snprintf(text, sizeof text, "design:\n  variables:\n    - {name: x, mounts: [m1],"
                 " param: position.x, min: 0.1, max: 0.5}\n  objective:\n"
                 "    %s: {weight: 1, bogus: 2}\n", vibopt_term_name(t));
        load_error(text, msg, sizeof msg);
        if (!strstr(msg, "bogus") || (vo_terms[t].option && !strstr(msg, vo_terms[t].option)))
            fail_msg("%s: %s", vibopt_term_name(t), msg);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(unknown_term_message_should_list_all_eight_terms),
        cmocka_unit_test(every_term_should_have_its_row_and_its_file),
        cmocka_unit_test(a_term_should_take_the_option_key_of_its_row),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
