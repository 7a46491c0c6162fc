/* test_states.c: the operating states of a design (solve/states.c, contract 11.1): one
 * equilibrium per distinct load case the analyses name, none as the problem as written,
 * and the reader's per-analysis operating_point keys. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "model/problem_impl.h"
#include "solve/states.h"

/* A block on three curved mounts; two load cases that put the curves at different rates. */
#define MODEL                                                                              \
    "vibopt: 1\n"                                                                          \
    "units: {length: mm, stiffness: N/mm}\n"                                               \
    "bodies:\n"                                                                            \
    "  - {name: b, mass: 82.5 kg, cog: [5, 3, 20], inertia: {Ixx: 2.1, Iyy: 2.9, Izz: 3.3}}\n" \
    "mounts:\n"                                                                            \
    "  - {name: m1, body: b, position: [200, 150, 0], stiffness: [80, 80, 170],\n"         \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]}}\n"          \
    "  - {name: m2, body: b, position: [200, -150, 0], stiffness: [80, 80, 170],\n"        \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]}}\n"          \
    "  - {name: m3, body: b, position: [-220, 0, 10], stiffness: [90, 90, 170],\n"         \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]}}\n"          \
    "loads:\n"                                                                             \
    "  - {name: weight, gravity: true}\n"                                                  \
    "  - {name: push, gravity: true, body: b, force: [300 N, 0, -1500 N]}\n"

#define SHOCK(OP)                                                                          \
    "  - {name: s" OP ", pulse: half-sine, peak: 3 g, duration: 10 ms, direction: z"       \
    ", operating_point: " OP "}\n"

static vibopt_problem *load(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load_string(p, text, strlen(text), "states.problem") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static void states_should_hold_each_named_state_once_the_modes_first(void **state)
{
    (void)state;
    vibopt_problem *p = load(MODEL "operating_point: weight\n"
                                   "modes: {operating_point: push}\n"
                                   "shocks:\n" SHOCK("push") SHOCK("none") SHOCK("weight"));
    assert_int_equal(vo_state_of(p, &p->modes_op), 1);
    assert_int_equal(vo_state_of(p, &p->shocks[1].op), VO_NONE);
    vo_states *s = vo_states_create(p);
    assert_non_null(s);
    assert_int_equal(vo_states_count(s), 3);   /* push (modes), weight (top), none */
    assert_int_equal(vo_states_at(s, 0)->load, 1);
    assert_int_equal(vo_states_index(s, 0), 1);
    assert_int_equal(vo_states_index(s, VO_NONE), 2);
    assert_null(vo_states_get(s, 0));          /* nothing solved yet */
    /* an event's start (another analysis kind) adds a state once */
    assert_int_equal(vo_states_add(s, p, 1), VIBOPT_OK);
    assert_int_equal(vo_states_count(s), 3);
    vo_states_free(s);
    vibopt_problem_free(p);
}

/* Each state's equilibrium and view are those of a problem whose one operating point it
 * is, bit for bit; none is the problem as written (laws kept, q absent). */
static void states_should_match_the_single_operating_point(void **state)
{
    (void)state;
    vibopt_problem *p = load(MODEL "operating_point: weight\n"
                                   "shocks:\n" SHOCK("push") SHOCK("none"));
    vo_states *s = vo_states_create(p);
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_states_run(s, p, 0, msg, sizeof msg), VIBOPT_OK);
    for (size_t lc = 0; lc < 2; lc++) {
        vibopt_problem *one = load(MODEL);
        one->operating_point = lc;
        vo_operating *op = vo_operating_create(one);
        assert_int_equal(vo_operating_run(op, one, 0, msg, sizeof msg), VIBOPT_OK);
        const vo_state *x = vo_states_get(s, lc);
        assert_non_null(x);
        assert_int_equal(x->load, lc);
        assert_memory_equal(x->q, vo_operating_q(op), 6 * sizeof(double));
        for (size_t m = 0; m < 3; m++)
            assert_memory_equal(x->view->mounts[m].k, vo_operating_view(op)->mounts[m].k,
                                sizeof x->view->mounts[m].k);
        assert_int_equal(x->view->operating_point, lc);
        vo_operating_free(op);
        vibopt_problem_free(one);
    }
    const vo_state *w = vo_states_get(s, 0), *pu = vo_states_get(s, 1);
    if (!(fabs(w->view->mounts[0].k[2] - pu->view->mounts[0].k[2]) > 1e3))
        fail_msg("the two load cases sit on the same segment: %g and %g N/m",
                 w->view->mounts[0].k[2], pu->view->mounts[0].k[2]);
    const vo_state *none = vo_states_get(s, VO_NONE);
    assert_non_null(none);
    assert_null(none->q);
    assert_int_equal(none->view->operating_point, VO_NONE);
    assert_int_equal(none->view->mounts[0].law[2].kind, VO_LAW_TABLE);
    assert_true(none->view->mounts[0].k[2] == p->mounts[0].k[2]);
    vo_states_free(s);
    vibopt_problem_free(p);
}

/* Without any operating point, none is the design itself (no copy). */
static void states_without_operating_point_should_run_on_the_design(void **state)
{
    (void)state;
    vibopt_problem *p = load(MODEL "shocks:\n" SHOCK("push"));
    vo_states *s = vo_states_create(p);
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_states_count(s), 2);
    assert_int_equal(vo_states_run(s, p, 0, msg, sizeof msg), VIBOPT_OK);
    assert_ptr_equal(vo_states_get(s, VO_NONE)->view, p);
    assert_non_null(vo_states_get(s, 1)->q);
    vo_states_free(s);
    vibopt_problem_free(p);
}

/* An analysis without its own key follows the top-level operating point, also when a
 * program changes it after reading. */
static void default_state_should_follow_the_top_level_operating_point(void **state)
{
    (void)state;
    vibopt_problem *p = load(MODEL "shocks:\n"
                                   "  - {name: plain, pulse: half-sine, peak: 3 g, "
                                   "duration: 10 ms, direction: z}\n");
    assert_int_equal(vo_state_of(p, &p->shocks[0].op), VO_NONE);
    assert_int_equal(vo_state_of(p, &p->modes_op), VO_NONE);
    p->operating_point = 1;
    assert_int_equal(vo_state_of(p, &p->shocks[0].op), 1);
    assert_int_equal(vo_state_of(p, &p->modes_op), 1);
    assert_false(vo_problem_has_states(p));
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(states_should_hold_each_named_state_once_the_modes_first),
        cmocka_unit_test(states_should_match_the_single_operating_point),
        cmocka_unit_test(states_without_operating_point_should_run_on_the_design),
        cmocka_unit_test(default_state_should_follow_the_top_level_operating_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
