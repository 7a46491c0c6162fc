/* test_objective_states.c: the design objective, its constraints and the tolerance Monte
 * Carlo evaluate each shock and harmonic at its own operating point (contract 11.1), as
 * vibopt_analysis_run does: the objective's values for a design are those computed from the
 * analysis of that design, and each equals the value of a file naming only that state. */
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
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "design/objective_impl.h"
#include "design/robust.h"
#include "model/tolerance.h"

/* A block on four mounts, three curved (tables on w, snubbers on u) and one with dynamic
 * rates, so that the two load cases' tangent rates, the frequency-consistent modes and the
 * shocks' start all differ from state to state (as tests/cli/opstates.sh). */
#define MODEL                                                                                 \
    "vibopt: 1\n"                                                                             \
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"                                 \
    "bodies:\n"                                                                               \
    "  - {name: block, mass: 96.5 kg, cog: [12, -8, 40],\n"                                   \
    "     inertia: {Ixx: 3.1, Iyy: 4.2, Izz: 3.7, Ixy: 0.11, Ixz: -0.2, Iyz: 0.07}}\n"        \
    "mounts:\n"                                                                               \
    "  - {name: fl, body: block, position: [210, 180, -20], stiffness: [90, 80, 170],\n"      \
    "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]],\n"              \
    "              u: {snubber: {gap: [-3, 3], rate: 700}}},\n"                               \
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
    "     moment: [0, 35 N*m, 0]}\n"

/* OP(x): the analysis' own operating_point key ("" : none written) */
#define BUMP(OP)                                                                              \
    "  - {name: bump, pulse: half-sine, peak: 6 g, duration: 11 ms, direction: z" OP "}\n"
#define KICK(OP)                                                                              \
    "  - {name: kick, pulse: half-sine, peak: 3 g, duration: 20 ms, direction: [0.8, 0, -0.6]," \
    " t_end: 0.25 s" OP "}\n"
#define JOLT(OP)                                                                              \
    "  - {name: jolt, pulse: rectangular, peak: 2 g, duration: 8 ms, direction: y,"           \
    " input: force, t_end: 0.2 s" OP "}\n"
#define SHAKE(OP)                                                                             \
    "  - {name: shake, body: block, unbalance: 0.012 kg*m, direction: z,"                     \
    " range: [2 Hz, 40 Hz], points: 120" OP "}\n"
#define SWAY(OP)                                                                              \
    "  - {name: sway, body: block, force: [0, 30 N, 0], range: [3 Hz, 30 Hz], points: 90" OP "}\n"
#define AT(S) ", operating_point: " S

#define VARIABLES                                                                             \
    "design:\n"                                                                               \
    "  variables:\n"                                                                          \
    "    - {name: rear-k, mounts: [rr], param: stiffness.scale, min: 0.7, max: 1.4}\n"        \
    "    - {name: front-x, mounts: [fl, fr], param: position.x, min: 180, max: 240}\n"

/* The multi-state file: the modes at weight; bump and shake at push, kick and sway at none,
 * jolt at the modes' (the top level's) state. */
#define MULTI                                                                                 \
    MODEL "operating_point: weight\n"                                                         \
          "shocks:\n" BUMP(AT("push")) KICK(AT("none")) JOLT("")                              \
          "harmonics:\n" SHAKE(AT("push")) SWAY(AT("none")) VARIABLES                         \
          "  objective: {shock_deflection: {weight: 1}, transmissibility: {weight: 1},\n"     \
          "              isolation: {weight: 1, harmonic: shake}}\n"                          \
          "  constraints:\n"                                                                  \
          "    travel: {shocks: [bump, kick], max: 100%}\n"                                   \
          "    transmitted_force: {harmonic: sway, max: 40 N}\n"

static vibopt_problem *load(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load_string(p, text, strlen(text), "ostates.problem") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static int near(double a, double b, double rtol)
{
    return fabs(a - b) <= rtol * fmax(fabs(a), fabs(b));
}

static void expect_near(const char *what, double got, double want)
{
    if (!near(got, want, 1e-12) || !isfinite(got))
        fail_msg("%s: objective %.17g, analysis %.17g (rel %.3g)", what, got, want,
                 fabs(got - want) / fmax(fabs(want), 1e-300));
}

/* The analysis of design d (its own workspace). */
static vibopt_analysis *analyse(const vibopt_problem *d)
{
    vibopt_analysis *a = vibopt_analysis_create(d);
    assert_non_null(a);
    if (vibopt_analysis_run(a, d) != VIBOPT_OK)
        fail_msg("analysis: %s", vibopt_analysis_errmsg(a));
    return a;
}

/* From an analysis: the shock_deflection ratio (peak / travel, 10 mm without) and the
 * largest |travel used| of shock s. */
static void shock_values(const vibopt_analysis *a, const vibopt_problem *d, size_t s,
                         double *ratio, double *travel)
{
    const vibopt_shock_result *r = vibopt_shock_get(vibopt_analysis_shock(a), s);
    assert_non_null(r);
    *ratio = *travel = 0;
    for (size_t m = 0; m < d->nmounts; m++)
        for (int x = 0; x < 3; x++) {
            const vo_mount *mt = &d->mounts[m];
            int has = mt->has_travel && mt->travel[x] > 0;
            *ratio = fmax(*ratio, r->mounts[m].peak_deflection[x] /
                                      (has ? mt->travel[x] : VO_DEFAULT_TRAVEL));
            if (has)
                *travel = fmax(*travel, fabs(r->mounts[m].peak_travel_used[x]));
        }
}

/* From an analysis: harmonic h's rms ground force (the isolation term's) and the largest
 * ground mount axis force. */
static void ground_values(const vibopt_analysis *a, const vibopt_problem *d, size_t h,
                          double *rms, double *peak)
{
    const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), h);
    assert_non_null(r);
    double s = 0;
    *peak = 0;
    for (size_t i = 0; i < r->npoints; i++)
        for (size_t m = 0; m < d->nmounts; m++)
            for (size_t x = 0; d->mounts[m].to == VO_GROUND && x < 3; x++) {
                double f = r->force[i * 3 * d->nmounts + 3 * m + x];
                s += f * f;
            }
    for (size_t m = 0; m < d->nmounts; m++)
        for (size_t x = 0; d->mounts[m].to == VO_GROUND && x < 3; x++)
            *peak = fmax(*peak, r->mounts[m].peak_force[x]);
    *rms = sqrt(s / (double)r->npoints);
}

static const vibopt_check *check_named(const vibopt_objective_result *r, const char *name)
{
    for (size_t k = 0; k < r->nchecks; k++)
        if (!strcmp(r->checks[k].name, name))
            return &r->checks[k];
    fail_msg("no check %s", name);
    return NULL;
}

/* (1) The objective's terms and constraint values of a design equal those computed from
 * vibopt_analysis_run's results for the same design, with the modes at the top-level state
 * and, in a second file, at another. */
static void objective_should_equal_the_analysis_at_each_state(void **state)
{
    (void)state;
    const char *files[] = {MULTI, MULTI "modes: {operating_point: push}\n"};
    const double xs[][2] = {{1.0, 0.21}, {1.3, 0.19}};
    for (size_t f = 0; f < 2; f++) {
        vibopt_problem *p = load(files[f]);
        vibopt_objective *o = vibopt_objective_create(p);
        assert_non_null(o);
        /* the design as written: the isolation term's reference */
        vibopt_analysis *a0 = analyse(p);
        double ref, pk;
        ground_values(a0, p, 0, &ref, &pk);
        for (size_t i = 0; i < 2; i++) {
            if (vibopt_objective_run(o, xs[i]) != VIBOPT_OK)
                fail_msg("objective: %s", vibopt_objective_errmsg(o));
            const vibopt_objective_result *r = vibopt_objective_get(o);
            const vibopt_problem *d = vibopt_objective_design(o);
            vibopt_analysis *a = analyse(d);
            double ratio = 0, travel = 0, rt, tt, tmax = 0, rms, force, rms_sway;
            for (size_t s = 0; s < 3; s++) {
                shock_values(a, d, s, &rt, &tt);
                ratio = fmax(ratio, rt);
                travel = s < 2 ? fmax(travel, tt) : travel;
            }
            for (size_t h = 0; h < 2; h++)
                tmax = fmax(tmax, vibopt_harmonic_get(vibopt_analysis_harmonic(a), h)
                                      ->peak_transmissibility);
            ground_values(a, d, 0, &rms, &pk);
            ground_values(a, d, 1, &rms_sway, &force);
            expect_near("shock_deflection", r->terms[VIBOPT_TERM_SHOCK_DEFLECTION], ratio);
            expect_near("transmissibility", r->terms[VIBOPT_TERM_TRANSMISSIBILITY], tmax);
            expect_near("isolation", r->terms[VIBOPT_TERM_ISOLATION], rms / ref);
            expect_near("travel", check_named(r, "travel")->value, travel);
            expect_near("transmitted_force", check_named(r, "transmitted_force")->value, force);
            vibopt_analysis_free(a);
        }
        vibopt_analysis_free(a0);
        vibopt_objective_free(o);
        vibopt_problem_free(p);
    }
}

/* (2) Each term of a shock or harmonic at its own state equals the term of a file naming
 * only that state as its top-level operating point; the states differ (else no test). */
static void objective_should_equal_the_single_state_file(void **state)
{
    (void)state;
    static const struct {
        const char *multi, *single;
        int term;
    } cases[] = {
        {MODEL "operating_point: weight\nshocks:\n" BUMP(AT("push")) VARIABLES
               "  objective: {shock_deflection: {weight: 1}}\n",
         MODEL "operating_point: push\nshocks:\n" BUMP("") VARIABLES
               "  objective: {shock_deflection: {weight: 1}}\n",
         VIBOPT_TERM_SHOCK_DEFLECTION},
        {MODEL "operating_point: push\nshocks:\n" KICK(AT("none")) VARIABLES
               "  objective: {shock_deflection: {weight: 1}}\n",
         MODEL "shocks:\n" KICK("") VARIABLES "  objective: {shock_deflection: {weight: 1}}\n",
         VIBOPT_TERM_SHOCK_DEFLECTION},
        {MODEL "operating_point: weight\nharmonics:\n" SHAKE(AT("push")) VARIABLES
               "  objective: {transmissibility: {weight: 1}}\n",
         MODEL "operating_point: push\nharmonics:\n" SHAKE("") VARIABLES
               "  objective: {transmissibility: {weight: 1}}\n",
         VIBOPT_TERM_TRANSMISSIBILITY},
        {MODEL "operating_point: weight\nmodes: {operating_point: none}\nharmonics:\n"
               SWAY(AT("push")) VARIABLES "  objective: {isolation: {weight: 1}}\n",
         MODEL "operating_point: push\nharmonics:\n" SWAY("") VARIABLES
               "  objective: {isolation: {weight: 1}}\n",
         VIBOPT_TERM_ISOLATION},
    };
    const double x[2] = {1.25, 0.2};
    double other = 0;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double v[2];
        for (int k = 0; k < 2; k++) {
            vibopt_problem *p = load(k ? cases[c].single : cases[c].multi);
            vibopt_objective *o = vibopt_objective_create(p);
            assert_non_null(o);
            if (vibopt_objective_run(o, x) != VIBOPT_OK)
                fail_msg("case %zu: %s", c, vibopt_objective_errmsg(o));
            v[k] = vibopt_objective_get(o)->terms[cases[c].term];
            vibopt_objective_free(o);
            vibopt_problem_free(p);
        }
        if (!near(v[0], v[1], 1e-12))
            fail_msg("case %zu: %.17g at its own state, %.17g in the single-state file", c,
                     v[0], v[1]);
        if (c == 0) {   /* bump at weight instead: another value */
            vibopt_problem *p = load(MODEL "operating_point: weight\nshocks:\n" BUMP("") VARIABLES
                                     "  objective: {shock_deflection: {weight: 1}}\n");
            vibopt_objective *o = vibopt_objective_create(p);
            assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
            other = vibopt_objective_get(o)->terms[VIBOPT_TERM_SHOCK_DEFLECTION];
            vibopt_objective_free(o);
            vibopt_problem_free(p);
            if (near(other, v[0], 1e-6))
                fail_msg("bump gives %.17g at weight and at push: no test", other);
        }
    }
}

/* (4) The tolerance Monte Carlo: the travel metric of a shock at its own state equals, for
 * the first sample points, that of an analysis of the perturbed design. */
static void monte_carlo_should_run_each_shock_at_its_state(void **state)
{
    (void)state;
    vibopt_problem *p = load(MULTI "tolerances: {stiffness: 15%, position: 2 mm, mass: 3%}\n"
                                   "robust: {samples: 6, seed: 4}\n");
    vibopt_robustness *r = NULL;
    char msg[VO_ERRMSG_MAX];
    if (vo_robust_analyse(p, p, NULL, &r, msg) != VIBOPT_OK)
        fail_msg("%s", msg);
    vo_sample smp;
    assert_int_equal(vo_sample_make(p, p->robust.samples, 0, 0, &smp), VIBOPT_OK);
    static const char *names[] = {"shock.bump.max_travel_used", "shock.kick.max_travel_used",
                                  "shock.jolt.max_travel_used"};
    for (size_t s = 0; s < 3; s++) {
        const vibopt_robust_metric *m = NULL;
        for (size_t k = 0; k < r->nmetrics; k++)
            if (!strcmp(r->metrics[k].name, names[s]))
                m = &r->metrics[k];
        assert_non_null(m);
        for (size_t i = 0; i < 3; i++) {
            const double *pt = vo_sample_point(&smp, i);
            vibopt_problem *sp = vo_tol_sample_problem(p, pt, 1);
            vibopt_problem *d = vo_problem_view(sp);
            assert_non_null(d);
            vo_tol_perturb_mounts(d->mounts, d->nmounts, pt);
            vibopt_analysis *a = analyse(d);
            double ratio, travel;
            shock_values(a, d, s, &ratio, &travel);
            if (!near(m->values[i], travel, 1e-12))
                fail_msg("%s, sample %zu: Monte Carlo %.17g, analysis %.17g", names[s], i + 1,
                         m->values[i], travel);
            vibopt_analysis_free(a);
            vibopt_problem_free(d);
            vo_tol_sample_problem_free(sp);
        }
        if (m->sd <= 0)
            fail_msg("%s does not scatter", names[s]);
    }
    vo_sample_free(&smp);
    vibopt_robustness_free(r);
    vibopt_problem_free(p);
}

/* Each state is linearised once per evaluated design, however many terms, constraints and
 * Monte Carlo rows use it (the isolation reference counts one more at its state). */
static void each_state_should_run_once_per_design(void **state)
{
    (void)state;
    vibopt_problem *p = load(MULTI);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(o->nstates, 3);   /* weight (the modes'), push, none */
    const double x[2] = {1.1, 0.2};
    double ratio[12], travel[12];
    for (int i = 0; i < 3; i++) {
        assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
        for (size_t s = 0; s < 3; s++)   /* the Monte Carlo's rows read them again */
            assert_int_equal(vo_objective_shock_at(o, s, ratio, travel), VIBOPT_OK);
    }
    for (size_t i = 1; i < o->nstates; i++) {
        size_t want = 3 + (o->states[i].load == 1);   /* push: shake's isolation reference */
        if (o->states[i].runs != want)
            fail_msg("state %s: %zu runs for 3 designs", vo_state_name(p, o->states[i].load),
                     o->states[i].runs);
    }
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* The isolation_db constraint of a harmonic at its own state: the attached mount's rates
 * there and that state's natural frequencies on the grid, as the analysis' sweep. */
static char *with_attachment(const char *text)
{
    static const char *curve = "     curves: {w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], "
                               "[9, 2100]]},";
    char fr[256];   /* mount fr's curve line: the one followed by the damping line */
    snprintf(fr, sizeof fr, "%s\n     damping: [0.1, 0.1, 0.3], travel", curve);
    const char *at = strstr(text, fr);
    assert_non_null(at);
    size_t head = (size_t)(at - text) + strlen(curve);
    const char *ins = " attachment: {stiffness: [400, 400, 400]},";
    char *out = malloc(strlen(text) + strlen(ins) + 1);
    assert_non_null(out);
    memcpy(out, text, head);
    strcpy(out + head, ins);
    strcat(out, text + head);
    return out;
}

static double isolation_db_of(const char *harmonic_op, int from_analysis)
{
    char body[2048];
    snprintf(body, sizeof body, "%soperating_point: weight\nharmonics:\n"
             "  - {name: shake, body: block, unbalance: 0.012 kg*m, direction: z,"
             " range: [2 Hz, 40 Hz], points: 120%s}\n" VARIABLES
             "  objective: {decoupling: {weight: 1}}\n"
             "  constraints:\n    isolation_db: {harmonic: shake, min: 10}\n",
             MODEL, harmonic_op);
    char *text = with_attachment(body);
    vibopt_problem *p = load(text);
    free(text);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    const double x[2] = {1.2, 0.2};
    if (vibopt_objective_run(o, x) != VIBOPT_OK)
        fail_msg("%s", vibopt_objective_errmsg(o));
    double v = check_named(vibopt_objective_get(o), "isolation_db")->value;
    if (from_analysis) {
        const vibopt_problem *d = vibopt_objective_design(o);
        vibopt_analysis *a = analyse(d);
        const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
        assert_non_null(r->isolation_db);
        double lo = INFINITY;
        for (size_t i = 0; i < r->npoints; i++)
            for (size_t k = 0; k < 3; k++)   /* mount fr (1): the attached one */
                lo = fmin(lo, r->isolation_db[i * 3 * d->nmounts + 3 + k]);
        expect_near("isolation_db", v, lo);
        vibopt_analysis_free(a);
    }
    vibopt_objective_free(o);
    vibopt_problem_free(p);
    return v;
}

static void isolation_db_should_follow_the_harmonic_state(void **state)
{
    (void)state;
    double push = isolation_db_of(AT("push"), 1), weight = isolation_db_of("", 1);
    if (!(fabs(push - weight) > 1e-6 * fabs(weight)))
        fail_msg("isolation_db %.17g at push and %.17g at weight: no test", push, weight);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(objective_should_equal_the_analysis_at_each_state),
        cmocka_unit_test(objective_should_equal_the_single_state_file),
        cmocka_unit_test(monte_carlo_should_run_each_shock_at_its_state),
        cmocka_unit_test(each_state_should_run_once_per_design),
        cmocka_unit_test(isolation_db_should_follow_the_harmonic_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
