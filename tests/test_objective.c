/* test_objective.c: the objective terms and constraints against hand computations. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include "vibopt/objective.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "design/objective_impl.h"
#include "fixture.h"

#define DEG (VO_PI / 180)

static int near(double a, double b, double atol, double rtol)
{
    return fabs(a - b) <= atol + rtol * fabs(b);
}

/* The modes of the design as the objective left it. */
static const vibopt_modes *modes_of(vibopt_objective *o, vibopt_system **s, vibopt_modal **w)
{
    const vibopt_problem *d = vibopt_objective_design(o);
    *s = vibopt_system_create(d);
    assert_int_equal(vibopt_system_run(*s, d), VIBOPT_OK);
    *w = vibopt_modal_create(*s);
    assert_int_equal(vibopt_modal_run(*w, *s), VIBOPT_OK);
    return vibopt_modal_get(*w);
}

static void objective_should_be_zero_on_a_decoupled_layout(void **state)
{
    (void)state;
    vibopt_problem *p = fx_block(0.31, 0.31, 0.23, 0);
    fx_var(p, "x", VO_PARAM_POS_X, 0.2, 0.4, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_term(p, VIBOPT_TERM_DECOUPLING, 1);
    fx_term(p, VIBOPT_TERM_CENTER_OF_STIFFNESS, 0.5);
    fx_term(p, VIBOPT_TERM_TILT, 0.5);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    assert_true(r->terms[VIBOPT_TERM_DECOUPLING] < 1e-12);
    assert_true(r->terms[VIBOPT_TERM_CENTER_OF_STIFFNESS] < 1e-12);
    assert_true(r->terms[VIBOPT_TERM_TILT] < 1e-9);
    assert_true(r->tra.roll_mode_angle < 1e-9);
    assert_true(r->objective < 1e-9);
    assert_true(r->feasible);
    /* no shock and no sweep: their figures are not available, NaN (not 0) */
    assert_true(isnan(r->shock_ratio) && isnan(r->transmissibility_hz));
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void variables_should_move_linked_mounts_with_their_signs(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    fx_engine_design(p);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    double x[8] = {0.2385, 0.1712, -0.0331, -0.2218, 0.1904, -0.0617, 1.37, 0.83};
    assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
    const vibopt_problem *d = vibopt_objective_design(o);
    assert_true(d->mounts[0].pos[0] == 0.2385 && d->mounts[1].pos[0] == 0.2385);
    assert_true(d->mounts[0].pos[1] == 0.1712 && d->mounts[1].pos[1] == -0.1712);
    assert_true(d->mounts[2].pos[2] == -0.0617 && d->mounts[3].pos[2] == -0.0617);
    assert_true(d->mounts[3].pos[1] == -0.1904);
    assert_true(near(d->mounts[0].k[2], 1.37 * 300e3, 0, 1e-15));
    assert_true(near(d->mounts[3].k[0], 0.83 * 150e3, 0, 1e-15));
    /* the original problem is untouched */
    assert_true(p->mounts[0].pos[0] == 0.22 && p->mounts[0].k[2] == 300e3);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void center_of_stiffness_should_match_the_assembly_module(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    p->mounts[1].orient[0] = 0.35;
    p->mounts[2].orient[1] = -0.21;
    p->mounts[3].k[1] = 212e3;
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_CENTER_OF_STIFFNESS, 1);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    double c[3], cf[3];
    assert_int_equal(vibopt_center_of_stiffness(p, 0, c), VIBOPT_OK);
    assert_true(vo_center_of_stiffness_fast(p, 0, cf));
    double r2 = 0, d = 0;
    for (size_t m = 0; m < 4; m++)
        for (int a = 0; a < 3; a++)
            r2 += p->mounts[m].pos[a] * p->mounts[m].pos[a];
    for (int a = 0; a < 3; a++) {
        assert_true(near(cf[a], c[a], 1e-12, 1e-9));
        d += c[a] * c[a];
    }
    double want = sqrt(d) / sqrt(r2 / 4);
    assert_true(near(vibopt_objective_get(o)->terms[VIBOPT_TERM_CENTER_OF_STIFFNESS], want, 1e-14,
                     1e-9));
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void decoupling_term_should_follow_the_ked_definition(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_DECOUPLING, 1);
    const size_t dofs[2] = {2, 3};
    p->design.terms[VIBOPT_TERM_DECOUPLING].ndofs = 2;
    p->design.terms[VIBOPT_TERM_DECOUPLING].dofs = fx_dofs(2, dofs);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    vibopt_system *s;
    vibopt_modal *w;
    const vibopt_modes *m = modes_of(o, &s, &w);
    double sum = 0;
    for (size_t i = 0; i < 2; i++) {
        double best = 0;
        for (size_t r = 0; r < 6; r++)
            best = fmax(best, m->ked[r * 6 + dofs[i]]);
        sum += best;
    }
    const vibopt_objective_result *res = vibopt_objective_get(o);
    assert_true(near(res->terms[VIBOPT_TERM_DECOUPLING], 1 - sum / 2, 1e-12, 0));
    assert_true(res->terms[VIBOPT_TERM_DECOUPLING] > 1e-4); /* the layout is coupled */
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void frequency_placement_should_sum_squared_band_depths(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_FREQUENCY_PLACEMENT, 1);
    /* one order-1 band around the vertical mode, one avoid band around the lowest */
    p->engine.orders[0] = 1;
    p->engine.has_cruise = 0;
    p->engine.navoid = 1;
    p->engine.avoid = malloc(2 * sizeof(double));
    p->engine.avoid[0] = 3.1;
    p->engine.avoid[1] = 4.0;
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    vibopt_system *s;
    vibopt_modal *w;
    const vibopt_modes *m = modes_of(o, &s, &w);
    double bands[2][2] = {{12.5 * 0.85, 850.0 / 60 * 1.15}, {3.1, 4.0}}, want = 0;
    int inside = 0;
    for (size_t r = 0; r < 6; r++)
        for (int b = 0; b < 2; b++) {
            double f = m->freq_hz[r];
            if (f > bands[b][0] && f < bands[b][1]) {
                double d = fmin(f - bands[b][0], bands[b][1] - f) / f;
                want += d * d;
                inside++;
            }
        }
    assert_true(inside >= 2);
    assert_true(near(vibopt_objective_get(o)->terms[VIBOPT_TERM_FREQUENCY_PLACEMENT], want, 1e-15,
                     1e-12));
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void constraints_should_report_values_limits_and_scaled_g(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    fx_engine_design(p);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    /* frequency min, max; decoupling (2 DOFs); static (4 mounts); tilt */
    assert_int_equal(r->ng, 2 + 2 + 4 + 1);
    assert_int_equal(r->nchecks, 5);
    vibopt_system *s;
    vibopt_modal *w;
    const vibopt_modes *m = modes_of(o, &s, &w);
    const vibopt_check *c = r->checks;
    assert_string_equal(c[0].name, "frequency");
    assert_string_equal(c[0].bound, "min");
    assert_true(near(c[0].value, m->freq_hz[0], 0, 1e-12));
    assert_true(near(r->g[0], (5 - m->freq_hz[0]) / 5, 1e-15, 1e-12));
    assert_int_equal(c[0].satisfied, m->freq_hz[0] >= 5);
    assert_true(near(c[1].value, m->freq_hz[5], 0, 1e-12));
    assert_string_equal(c[2].name, "decoupling");
    assert_true(c[2].value > 0.85 && c[2].satisfied);
    /* static: weight on four mounts of 300 N/mm, about 2 mm each */
    assert_string_equal(c[3].name, "static_deflection");
    assert_true(c[3].value > 1.9e-3 && c[3].value < 2.4e-3);
    assert_true(near(c[3].limit, 0.005, 0, 1e-15));
    assert_string_equal(c[4].name, "tilt");
    assert_int_equal(r->feasible, m->freq_hz[0] >= 5);
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void shock_term_should_match_the_shock_module(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_engine_design(p);
    p->mounts[2].has_travel = 0; /* 10 mm default */
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_shock *w = vibopt_shock_create(p);
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_OK);
    assert_int_equal(vibopt_shock_run(w, p, 0), VIBOPT_OK);
    const vibopt_shock_result *sr = vibopt_shock_get(w, 0);
    double worst = 0;
    for (size_t m = 0; m < 4; m++)
        for (int a = 0; a < 3; a++) {
            double tr = p->mounts[m].has_travel ? p->mounts[m].travel[a] : 0.01;
            worst = fmax(worst, sr->mounts[m].peak_deflection[a] / tr);
        }
    assert_true(near(r->terms[VIBOPT_TERM_SHOCK_DEFLECTION], worst, 0, 1e-12));
    assert_true(worst > 1.0); /* the handbook: more than 6 mm vertical */
    const vibopt_check *c = &r->checks[r->nchecks - 1];
    assert_string_equal(c->name, "shock_deflection");
    assert_false(c->satisfied);
    vibopt_shock_free(w);
    vibopt_system_free(s);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void transmissibility_term_should_match_the_harmonic_module(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_TRANSMISSIBILITY, 1);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_harmonic *h = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_harmonic_run(h, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *hr = vibopt_harmonic_get(h, 0);
    assert_true(near(r->terms[VIBOPT_TERM_TRANSMISSIBILITY], hr->peak_transmissibility, 0, 1e-12));
    /* lightly damped: the peak at a resonance is well above 1 */
    assert_true(r->terms[VIBOPT_TERM_TRANSMISSIBILITY] > 2);
    assert_true(r->transmissibility_hz > 0.5 && r->transmissibility_hz < 15);
    vibopt_harmonic_free(h);
    vibopt_system_free(s);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void tra_should_be_inverse_inertia_times_crank_axis(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    double *J = p->bodies[0].J; /* products of inertia tilt the TRA away from x */
    J[1] = J[3] = -4.5;
    J[2] = J[6] = 6.0;
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_TRA_ALIGNMENT, 1);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_tra *t = &vibopt_objective_get(o)->tra;
    /* J t must be parallel to x */
    double Jt[3];
    for (int i = 0; i < 3; i++)
        Jt[i] = J[3 * i] * t->direction[0] + J[3 * i + 1] * t->direction[1] + J[3 * i + 2] * t->direction[2];
    assert_true(fabs(Jt[1]) < 1e-12 * fabs(Jt[0]) && fabs(Jt[2]) < 1e-12 * fabs(Jt[0]));
    assert_true(fabs(t->direction[1]) > 0.01);
    double c = fabs(t->direction[0] * t->mode_axis[0] + t->direction[1] * t->mode_axis[1] +
                    t->direction[2] * t->mode_axis[2]);
    assert_true(near(t->roll_mode_angle, acos(fmin(c, 1)), 1e-12, 0));
    /* the term adds the roll mode axis' offset from the COG per RMS mount distance */
    double L = vo_body_mount_rms(vibopt_objective_design(o), 0);
    assert_true(t->axis_offset > 0 && L > 0);
    assert_true(near(vibopt_objective_get(o)->terms[VIBOPT_TERM_TRA_ALIGNMENT],
                     t->roll_mode_angle / (10 * DEG) + t->axis_offset / L, 1e-15, 1e-12));
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* Central differences with a step 30 times the objective's, for comparison. */
static void check_gradient(vibopt_problem *p, const double *x, double rtol)
{
    vibopt_objective *o = vibopt_objective_create(p);
    size_t nv = vibopt_objective_nvars(o), ng = vibopt_objective_ng(o);
    double *df = calloc(nv, sizeof *df), *dg = calloc(nv * ng, sizeof *dg);
    double *gp = calloc(ng, sizeof *gp), *xs = calloc(nv, sizeof *xs);
    assert_int_equal(vibopt_objective_gradient(o, x, NULL, df, dg), VIBOPT_OK);
    for (size_t j = 0; j < nv; j++) {
        const vo_variable *v = &p->design.vars[j];
        double h = 3e-5 * (v->max - v->min);
        memcpy(xs, x, nv * sizeof *xs);
        xs[j] = x[j] + h;
        vibopt_objective_run(o, xs);
        double fp = vibopt_objective_get(o)->objective;
        memcpy(gp, vibopt_objective_get(o)->g, ng * sizeof *gp);
        xs[j] = x[j] - h;
        vibopt_objective_run(o, xs);
        const vibopt_objective_result *r = vibopt_objective_get(o);
        double fd = (fp - r->objective) / (2 * h);
        assert_true(near(df[j], fd, 1e-7, rtol));
        for (size_t i = 0; i < ng; i++) {
            double gd = (gp[i] - r->g[i]) / (2 * h);
            if (!near(dg[i * nv + j], gd, 1e-6, rtol))
                fail_msg("dg[%zu][%zu] = %.10g, finite differences %.10g", i, j,
                         dg[i * nv + j], gd);
        }
    }
    /* the objective is left at x */
    vibopt_objective_run(o, x);
    double f = vibopt_objective_get(o)->objective;
    vibopt_objective_gradient(o, x, NULL, df, NULL);
    assert_true(vibopt_objective_get(o)->objective == f);
    free(df);
    free(dg);
    free(gp);
    free(xs);
    vibopt_objective_free(o);
}

static void gradient_should_match_finite_differences(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    fx_engine_design(p);
    const double x[8] = {0.2385, 0.1712, -0.0331, -0.2218, 0.1904, -0.0617, 1.37, 0.83};
    check_gradient(p, x, 1e-4);
    vibopt_problem_free(p);
}

static void frequency_rows_should_be_the_eigenvalue_sensitivity(void **state)
{
    (void)state;
    /* orientations too: dK/dp of a rotated mount is not just a position derivative */
    vibopt_problem *p = fx_engine(0);
    fx_var(p, "tilt-a", VO_PARAM_ORI_A, -0.5, 0.5, 2, (size_t)0, 1.0, (size_t)1, -1.0);
    fx_var(p, "front-ku", VO_PARAM_K_U, 5e4, 4e5, 2, (size_t)0, 1.0, (size_t)1, 1.0);
    fx_var(p, "rear-z", VO_PARAM_POS_Z, -0.1, 0, 2, (size_t)2, 1.0, (size_t)3, 1.0);
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_FREQUENCY);
    assert_non_null(c);
    c->has_min = c->has_max = 1;
    c->min = 4.2;
    c->max = 13.7;
    const double x[3] = {0.31, 1.62e5, -0.047};
    vibopt_objective *o = vibopt_objective_create(p);
    double df[3], dg[6];
    assert_int_equal(vibopt_objective_gradient(o, x, NULL, df, dg), VIBOPT_OK);
    /* against a much finer independent difference of the frequencies themselves */
    for (size_t j = 0; j < 3; j++) {
        double xs[3] = {x[0], x[1], x[2]}, h = 1e-7 * (p->design.vars[j].max - p->design.vars[j].min);
        xs[j] = x[j] + h;
        vibopt_objective_run(o, xs);
        double lo_p = vibopt_objective_get(o)->checks[0].value;
        double hi_p = vibopt_objective_get(o)->checks[1].value;
        xs[j] = x[j] - h;
        vibopt_objective_run(o, xs);
        double lo_m = vibopt_objective_get(o)->checks[0].value;
        double hi_m = vibopt_objective_get(o)->checks[1].value;
        /* atol: the fine difference's own rounding, about 1e-15 f / h */
        assert_true(near(dg[0 * 3 + j], -(lo_p - lo_m) / (2 * h) / 4.2, 1e-8, 1e-5));
        if (!near(dg[1 * 3 + j], (hi_p - hi_m) / (2 * h) / 13.7, 1e-8, 1e-5))
            fail_msg("var %zu: analytic %.10g fd %.10g", j, dg[3 + j], (hi_p - hi_m) / (2 * h) / 13.7);
    }
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void failed_analysis_should_give_penalties_not_nan(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0);
    fx_engine_design(p);
    vibopt_objective *o = vibopt_objective_create(p);
    /* all four mounts on one point: rotations unrestrained, K singular */
    double x[8] = {0.2, 0.0, -0.05, 0.2, 0.0, -0.05, 1, 1};
    p->design.vars[1].min = p->design.vars[4].min = 0;
    vibopt_status st = vibopt_objective_run(o, x);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    assert_int_not_equal(st, VIBOPT_OK);
    assert_true(isfinite(r->objective) && r->objective >= 1e6);
    assert_false(r->feasible);
    assert_true(strlen(vibopt_objective_errmsg(o)) > 0);
    /* and it recovers */
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    assert_true(vibopt_objective_get(o)->objective < 1);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* tests/problems/constraint-lists.problem: two static_deflection constraints, travel
 * with a 2 mm rebound limit, and bands, against the hand values in the file's header. */
static void constraint_lists_travel_and_bands_should_match_hand_values(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "problems/constraint-lists.problem"), VIBOPT_OK);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    double w = 200 * 9.80665 / 4 / 200e3, u = 500.0 / 4 / 100e3;
    assert_int_equal(r->nchecks, 4);
    const vibopt_check *c = r->checks;
    assert_int_equal(c[0].cons, VIBOPT_CONS_STATIC_DEFLECTION);
    assert_string_equal(c[0].subject, "weight");
    assert_true(fabs(c[0].value - w) < 1e-12 && c[0].satisfied);
    assert_string_equal(c[1].subject, "push");
    assert_true(fabs(c[1].value - u) < 1e-12 && !c[1].satisfied && fabs(c[1].limit - 1e-3) < 1e-15);
    /* travel: fl's rebound limit of 2 mm under the weight is the worst, w / 2 mm */
    assert_int_equal(c[2].cons, VIBOPT_CONS_TRAVEL);
    assert_true(fabs(c[2].value - w / 2e-3) < 1e-9 && !c[2].satisfied);
    /* bands: the deepest of the modes in [9.5, 11] Hz, the vertical one (hand value) among
     * them */
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    double kz = 4 * 200e3, fz = sqrt(kz / 200) / (2 * VO_PI), deepest = 0, fz_found = 0;
    for (size_t i = 0; i < m->n; i++) {
        double f = m->freq_hz[i];
        if (f > 9.5 && f < 11)
            deepest = fmax(deepest, fmin(f - 9.5, 11 - f));
        fz_found = fabs(f - fz) < 1e-9 ? f : fz_found;
    }
    assert_true(fz_found > 0);
    assert_int_equal(c[3].cons, VIBOPT_CONS_BANDS);
    assert_true(c[3].limit == 0 && !c[3].satisfied);
    assert_true(fabs(c[3].value - deepest) < 1e-12 && deepest >= fmin(fz - 9.5, 11 - fz));
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(objective_should_be_zero_on_a_decoupled_layout),
        cmocka_unit_test(variables_should_move_linked_mounts_with_their_signs),
        cmocka_unit_test(center_of_stiffness_should_match_the_assembly_module),
        cmocka_unit_test(decoupling_term_should_follow_the_ked_definition),
        cmocka_unit_test(frequency_placement_should_sum_squared_band_depths),
        cmocka_unit_test(constraints_should_report_values_limits_and_scaled_g),
        cmocka_unit_test(shock_term_should_match_the_shock_module),
        cmocka_unit_test(transmissibility_term_should_match_the_harmonic_module),
        cmocka_unit_test(tra_should_be_inverse_inertia_times_crank_axis),
        cmocka_unit_test(gradient_should_match_finite_differences),
        cmocka_unit_test(frequency_rows_should_be_the_eigenvalue_sensitivity),
        cmocka_unit_test(failed_analysis_should_give_penalties_not_nan),
        cmocka_unit_test(constraint_lists_travel_and_bands_should_match_hand_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
