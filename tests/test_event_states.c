/* test_event_states.c: drive events at their own operating points (contract 11.1, 11.2):
 * each event starts from its start equilibrium and runs on the system linearised at its
 * operating point (the dynamic rates at that state's lowest mode), so that an event of a
 * file with several states gives, bit for bit, what a file naming only that state gives;
 * the optimiser's event constraints follow the same rule. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/analysis.h"
#include "vibopt/objective.h"
#include "solve/analysis_impl.h"
#include "solve/event.h"

/* A block on four mounts, three curved, one with dynamic rates (the events' dynamic
 * increments and viscous loss depend on the state's f1), an engine crank axis along y. */
#define MODEL                                                                                 \
    "vibopt: 1\n"                                                                             \
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"                                 \
    "bodies:\n"                                                                               \
    "  - {name: block, mass: 96.5 kg, cog: [12, -8, 40],\n"                                   \
    "     inertia: {Ixx: 3.1, Iyy: 4.2, Izz: 3.7, Ixy: 0.11, Ixz: -0.2, Iyz: 0.07}}\n"        \
    "mounts:\n"                                                                               \
    "  - {name: fl, body: block, position: [210, 180, -20], stiffness: [90, 80, 170],\n"      \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]},\n"             \
    "     damping: [0.1, 0.1, 0.3], dynamic: {ratio: 1.3, loss_factor: 0.12},\n"              \
    "     travel: {u: [-8, 8], v: [-8, 8], w: [-11, 11]}}\n"                                  \
    "  - {name: fr, body: block, position: [210, -180, -20], stiffness: [90, 80, 170],\n"     \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]},\n"             \
    "     damping: [0.1, 0.1, 0.3], travel: {u: [-8, 8], v: [-8, 8], w: [-11, 11]}}\n"        \
    "  - {name: rl, body: block, position: [-230, 170, -10], stiffness: [110, 70, 150],\n"    \
    "     curves: {w: [[-10, -2300], [-6, -900], [0, 0], [6, 900], [10, 1900]]},\n"           \
    "     damping: [0.1, 0.1, 0.3], travel: {u: [-8, 8], v: [-8, 8], w: [-12, 12]}}\n"        \
    "  - {name: rr, body: block, position: [-230, -170, -10], stiffness: [110, 70, 150],\n"   \
    "     damping: [0.1, 0.1, 0.3]}\n"                                                        \
    "loads:\n"                                                                                \
    "  - {name: weight, gravity: true}\n"                                                     \
    "  - {name: push, gravity: true, body: block, force: [1500 N, 0, -1400 N],\n"             \
    "     moment: [0, 35 N*m, 0]}\n"                                                          \
    "engine: {body: block, crank_axis: y, cylinders: 4, strokes: 4,\n"                        \
    "         idle: [750 rpm, 850 rpm], orders: [firing]}\n"

/* KEYS: the event's own operating_point / start keys ("": none written) */
#define TIP(KEYS)                                                                             \
    "  - {name: tip, body: block, duration: 0.3 s" KEYS ",\n"                                 \
    "     crank_torque: [[0 s, 0 N*m], [0.04 s, 60 N*m], [0.3 s, 60 N*m]]}\n"
#define DROP(KEYS)                                                                            \
    "  - {name: drop, body: block, duration: 0.3 s" KEYS ",\n"                                \
    "     crank_torque: [[0 s, 0 N*m], [0.03 s, -45 N*m]]}\n"
#define KEY(KEYS)                                                                             \
    "  - {name: key, body: block, order: 2, duration: 0.3 s" KEYS ",\n"                       \
    "     speed: [[0 s, 0 rpm], [0.15 s, 500 rpm], [0.3 s, 700 rpm]], crank_torque: 15 N*m}\n"

static vibopt_problem *load(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load_string(p, text, strlen(text), "evstates.problem") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static vibopt_analysis *analyse(const vibopt_problem *p)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    if (vibopt_analysis_run(a, p) != VIBOPT_OK)
        fail_msg("analysis: %s", vibopt_analysis_errmsg(a));
    return a;
}

/* 1 when event i of a and event j of b agree bit for bit (peaks, times, starts, rows). */
static int same_event(const vibopt_analysis *a, size_t i, const vibopt_analysis *b, size_t j,
                      size_t nm, size_t nb, char *why, size_t len)
{
    const vo_event_result *x = vo_events_get(a->events, i), *y = vo_events_get(b->events, j);
    if (!x || !y || !x->valid || !y->valid)
        return snprintf(why, len, "not run"), 0;
    if (x->steps != y->steps || x->max_travel_used != y->max_travel_used)
        return snprintf(why, len, "steps %zu vs %zu, travel %.17g vs %.17g", x->steps, y->steps,
                        x->max_travel_used, y->max_travel_used), 0;
    if (memcmp(x->mounts, y->mounts, nm * sizeof *x->mounts) ||
        memcmp(x->bodies, y->bodies, nb * sizeof *x->bodies))
        return snprintf(why, len, "mount or body peaks differ (first force %.17g vs %.17g)",
                        x->mounts[0].peak_force[2], y->mounts[0].peak_force[2]), 0;
    size_t nr = vo_events_nrows(a->events, i), w = 1 + 6 * nb + 6 * nm;
    if (nr != vo_events_nrows(b->events, j) || nr == 0)
        return snprintf(why, len, "%zu vs %zu rows", nr, vo_events_nrows(b->events, j)), 0;
    double *r1 = malloc(2 * w * sizeof *r1);
    int same = 1;
    for (size_t r = 0; r1 && same && r < nr; r += 7) {
        vo_events_row(a->events, i, r, r1);
        vo_events_row(b->events, j, r, r1 + w);
        same = !memcmp(r1, r1 + w, w * sizeof *r1);
    }
    free(r1);
    if (!same)
        snprintf(why, len, "the time histories differ");
    return same;
}

static void expect_same(const char *multi, size_t i, const char *single, size_t j)
{
    vibopt_problem *p = load(multi), *q = load(single);
    vibopt_analysis *a = analyse(p), *b = analyse(q);
    char why[256];
    if (!same_event(a, i, b, j, p->nmounts, p->nbodies, why, sizeof why))
        fail_msg("event %s: %s", p->events[i].name, why);
    vibopt_analysis_free(a);
    vibopt_analysis_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* Three events of one file at three states (push, none from push, weight) each equal the
 * event of a file whose only state is theirs. */
static void each_event_should_equal_its_single_state_file(void **state)
{
    (void)state;
    const char *multi = MODEL "operating_point: weight\nevents:\n"
                              TIP(", operating_point: push")
                              KEY(", operating_point: none, start: push") DROP("");
    expect_same(multi, 0, MODEL "operating_point: push\nevents:\n" TIP(""), 0);
    expect_same(multi, 1, MODEL "events:\n" KEY(", start: push"), 0);
    expect_same(multi, 2, MODEL "operating_point: weight\nevents:\n" DROP(""), 0);
    /* the modes elsewhere change nothing of an event */
    expect_same(MODEL "operating_point: weight\nmodes: {operating_point: push}\nevents:\n"
                      DROP(""), 0, MODEL "operating_point: weight\nevents:\n" DROP(""), 0);
}

/* Two events with different start states (and operating points) in one file each equal
 * their single-state files, and the state matters: the same start linearised at another
 * state gives another result (what the events did before: the top-level state's system). */
static void two_starts_should_each_equal_their_files(void **state)
{
    (void)state;
    const char *multi = MODEL "events:\n"
                              TIP(", operating_point: push") TIP(", operating_point: weight");
    /* the two events share a name in no file: rename the second */
    char *m2 = malloc(strlen(multi) + 1);
    assert_non_null(m2);
    strcpy(m2, multi);
    char *second = strstr(strstr(m2, "name: tip") + 1, "name: tip");
    assert_non_null(second);
    memcpy(second, "name: tq2", 9);
    expect_same(m2, 0, MODEL "operating_point: push\nevents:\n" TIP(""), 0);
    expect_same(m2, 1, MODEL "operating_point: weight\nevents:\n" TIP(""), 0);
    free(m2);
    vibopt_problem *p = load(MODEL "operating_point: push\nevents:\n" TIP(""));
    vibopt_problem *q = load(MODEL "operating_point: weight\nevents:\n" TIP(", start: push"));
    vibopt_analysis *a = analyse(p), *b = analyse(q);
    double f1 = vo_events_get(a->events, 0)->mounts[0].peak_force[2];
    double f2 = vo_events_get(b->events, 0)->mounts[0].peak_force[2];
    if (!(fabs(f1 - f2) > 1e-6 * fabs(f1)))
        fail_msg("from push, linearised at push or at weight: %.17g and %.17g N: no test", f1,
                 f2);
    vibopt_analysis_free(a);
    vibopt_analysis_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* Two events of one state group with different starts, on a damped series pair with a
 * curved mount (each event's node has its own operating share and dynamic increment): each
 * equals its single-event file, the time-history rows included (they are read after both
 * runs, so they must not take the last run's node). */
#define ATTACHED(EVENTS)                                                                      \
    "vibopt: 1\n"                                                                             \
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"                                 \
    "bodies:\n"                                                                               \
    "  - {name: block, mass: 96.5 kg, cog: [12, -8, 40],\n"                                   \
    "     inertia: {Ixx: 3.1, Iyy: 4.2, Izz: 3.7, Ixy: 0.11, Ixz: -0.2, Iyz: 0.07}}\n"        \
    "mounts:\n"                                                                               \
    "  - {name: fl, body: block, position: [210, 180, -20], stiffness: [90, 80, 170],\n"      \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]},\n"             \
    "     damping: [0.1, 0.1, 0.3], dynamic: {ratio: 1.3, loss_factor: 0.12},\n"              \
    "     attachment: {stiffness: [900, 900, 1400], damping: [0.05, 0.05, 0.05]}}\n"          \
    "  - {name: fr, body: block, position: [210, -180, -20], stiffness: [90, 80, 170]}\n"     \
    "  - {name: rl, body: block, position: [-230, 170, -10], stiffness: [110, 70, 150]}\n"    \
    "  - {name: rr, body: block, position: [-230, -170, -10], stiffness: [110, 70, 150]}\n"   \
    "loads:\n"                                                                                \
    "  - {name: weight, gravity: true}\n"                                                     \
    "  - {name: push, gravity: true, body: block, force: [1500 N, 0, -1400 N],\n"             \
    "     moment: [0, 35 N*m, 0]}\n"                                                          \
    "engine: {body: block, crank_axis: y, cylinders: 4, strokes: 4,\n"                        \
    "         idle: [750 rpm, 850 rpm], orders: [firing]}\n"                                  \
    "operating_point: weight\nevents:\n" EVENTS

static void attached_events_should_keep_their_own_nodes(void **state)
{
    (void)state;
    const char *multi = ATTACHED(TIP(", start: push") DROP(", start: weight"));
    expect_same(multi, 0, ATTACHED(TIP(", start: push")), 0);
    expect_same(multi, 1, ATTACHED(DROP(", start: weight")), 0);
}

/* The optimiser's travel and transmitted_force constraints on an event at its own state
 * (the modes at another) are the analysis' of the same design. */
static void event_constraints_should_equal_the_analysis(void **state)
{
    (void)state;
    vibopt_problem *p = load(MODEL "operating_point: weight\nevents:\n"
                                   TIP(", operating_point: push")
                             "design:\n  variables:\n"
                             "    - {name: rear-k, mounts: [rr], param: stiffness.scale, "
                             "min: 0.7, max: 1.4}\n"
                             "  objective: {decoupling: {weight: 1}}\n"
                             "  constraints:\n"
                             "    travel: {events: [tip], max: 100%}\n"
                             "    transmitted_force: {events: [tip], max: 2000 N}\n");
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    const double x = 1.2;
    if (vibopt_objective_run(o, &x) != VIBOPT_OK)
        fail_msg("%s", vibopt_objective_errmsg(o));
    const vibopt_objective_result *r = vibopt_objective_get(o);
    const vibopt_problem *d = vibopt_objective_design(o);
    vibopt_analysis *a = analyse(d);
    const vo_event_result *e = vo_events_get(a->events, 0);
    double travel = 0, force = 0;
    for (size_t m = 0; m < d->nmounts; m++)
        for (int k = 0; k < 3; k++) {
            if (e->mounts[m].has_travel[k])
                travel = fmax(travel, fabs(e->mounts[m].peak_travel_used[k]));
            force = fmax(force, e->mounts[m].peak_force[k]);
        }
    double got_t = NAN, got_f = NAN;
    for (size_t k = 0; k < r->nchecks; k++) {
        if (!strcmp(r->checks[k].name, "travel"))
            got_t = r->checks[k].value;
        if (!strcmp(r->checks[k].name, "transmitted_force"))
            got_f = r->checks[k].value;
    }
    if (!(fabs(got_t - travel) <= 1e-12 * travel) || !(fabs(got_f - force) <= 1e-12 * force))
        fail_msg("travel %.17g vs %.17g, force %.17g vs %.17g", got_t, travel, got_f, force);
    assert_true(travel > 0.05 && force > 10);
    vibopt_analysis_free(a);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_event_should_equal_its_single_state_file),
        cmocka_unit_test(two_starts_should_each_equal_their_files),
        cmocka_unit_test(attached_events_should_keep_their_own_nodes),
        cmocka_unit_test(event_constraints_should_equal_the_analysis),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
