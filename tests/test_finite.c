/* test_finite.c: the finiteness check of a run's outputs before any file is written
 * (output/finite.c, issue 21 item 4), on planted non-finite values and documented absences. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt.h"
#include "vibopt/results.h"
#include "fixture.h"
#include "output/finite.h"

typedef struct planted {
    vibopt_problem *p;
    vibopt_analysis *a;
    vibopt_run run;
    char err[1024];
} planted;

/* The engine with its weight case, shock and unbalance sweep analysed, as a run. */
static void analysed(planted *t)
{
    t->p = fx_engine(1);
    t->a = vibopt_analysis_create(t->p);
    assert_non_null(t->a);
    assert_int_equal(vibopt_analysis_run(t->a, t->p), VIBOPT_OK);
    vibopt_run run = {t->p, t->p, t->a, NULL, NULL, 1, NULL, 1, NULL, NULL, NULL};
    t->run = run;
}

static void done(planted *t)
{
    vibopt_analysis_free(t->a);
    vibopt_problem_free(t->p);
}

/* *x = bad must be refused with a message holding want; then x is restored and the run
 * passes again. */
static void refused(planted *t, double *x, double bad, const char *want)
{
    double keep = *x;
    *x = bad;
    t->err[0] = '\0';
    assert_int_equal(vo_finite_check_run(&t->run, t->err, sizeof t->err), VIBOPT_ENUMERIC);
    if (!strstr(t->err, want) || !strstr(t->err, "is not finite")) {
        print_error("message '%s' lacks '%s'\n", t->err, want);
        fail();
    }
    *x = keep;
    assert_int_equal(vo_finite_check_run(&t->run, t->err, sizeof t->err), VIBOPT_OK);
}

static void finite_check_should_pass_a_sound_run(void **state)
{
    (void)state;
    planted t;
    analysed(&t);
    assert_int_equal(vo_finite_check_run(&t.run, t.err, sizeof t.err), VIBOPT_OK);
    done(&t);
}

static void finite_check_should_refuse_each_planted_value_naming_the_analysis(void **state)
{
    (void)state;
    planted t;
    analysed(&t);
    vibopt_static_case *c = (vibopt_static_case *)vibopt_static_get(vibopt_analysis_static(t.a), 0);
    refused(&t, &c->q[2], INFINITY, "load case 'weight'");
    refused(&t, &c->mounts[1].force[2], NAN, "load case 'weight': mount front-right");
    refused(&t, &c->bodies[0].tilt, INFINITY, "load case 'weight'");
    vibopt_modes *m = (vibopt_modes *)vibopt_analysis_modes(t.a);
    refused(&t, &m->freq_hz[3], NAN, "modes: the frequency of mode 4");
    refused(&t, &m->ked[2 * 6 + 4], NAN, "modes: the kinetic energy of mode 3");
    refused(&t, &m->decoupling[5], -INFINITY, "modes: the decoupling of mode 6");
    vibopt_tra *tra = (vibopt_tra *)vibopt_analysis_tra(t.a);
    refused(&t, &tra->roll_mode_angle, NAN, "torque roll axis");
    vibopt_shock_result *s = (vibopt_shock_result *)vibopt_shock_get(vibopt_analysis_shock(t.a), 0);
    refused(&t, &s->mounts[2].peak_force[1], INFINITY, "shock 'vertical-shock': mount rear-left");
    vibopt_harmonic_result *h =
        (vibopt_harmonic_result *)vibopt_harmonic_get(vibopt_analysis_harmonic(t.a), 0);
    refused(&t, &h->force[7 * 3 * 4 + 3 * 3 + 2], INFINITY,
            "harmonic 'unbalance': mount rear-right's deflection or force");
    refused(&t, &h->amplitude[11 * 6 + 2], NAN, "harmonic 'unbalance': engine.z");
    refused(&t, &h->transmissibility[5 * 4 + 0], NAN, "harmonic 'unbalance': mount front-left");
    refused(&t, &h->mounts[1].peak_force[0], INFINITY, "excitation: unbalance");
    /* with an optimisation, the design as given is named */
    t.run.initial = t.a;
    refused(&t, &c->q[0], NAN, "design as given: load case 'weight'");
    done(&t);
}

static void finite_check_should_accept_the_documented_absences(void **state)
{
    (void)state;
    planted t;
    analysed(&t);
    /* a transmissibility where no force is applied (a pure moment), a travel side without a
     * limit, a term the objective does not use: NaN by design, null in results.json */
    vibopt_harmonic_result *h =
        (vibopt_harmonic_result *)vibopt_harmonic_get(vibopt_analysis_harmonic(t.a), 0);
    double applied = h->applied[4];
    h->applied[4] = 0;
    h->transmissibility[4 * 4 + 1] = NAN;
    h->total_transmissibility[4] = NAN;
    vibopt_static_case *c = (vibopt_static_case *)vibopt_static_get(vibopt_analysis_static(t.a), 0);
    c->mounts[0].travel_used[1] = NAN;
    assert_int_equal(vo_finite_check_run(&t.run, t.err, sizeof t.err), VIBOPT_OK);
    /* but not where a force is applied */
    h->applied[4] = applied;
    assert_int_equal(vo_finite_check_run(&t.run, t.err, sizeof t.err), VIBOPT_ENUMERIC);
    done(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(finite_check_should_pass_a_sound_run),
        cmocka_unit_test(finite_check_should_refuse_each_planted_value_naming_the_analysis),
        cmocka_unit_test(finite_check_should_accept_the_documented_absences),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
