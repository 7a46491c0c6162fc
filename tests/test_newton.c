/* test_newton.c: nonlinear statics (solve/newton.c, solve/static.c) and the operating point
 * (solve/operating.c, contract 6.2) against closed forms and independent routes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include "vibopt.h"
#include "vibopt/results.h"
#include "vibopt/summary.h"
#include "fixture.h"
#include "solve/internal.h"
#include "solve/newton.h"
#include "solve/operating.h"
#include "solve/static_impl.h"
#include "solve/analysis_impl.h"
#include "design/objective_impl.h"

static int near(double a, double b, double rtol, double atol)
{
    return fabs(a - b) <= atol + rtol * fabs(b);
}

/* Axis a of mount m as a snubber: linear at k[a] inside [lo, hi], + rate beyond. */
static void snubber(vibopt_problem *p, size_t m, int a, double lo, double hi, double rate)
{
    vo_law *L = &p->mounts[m].law[a];
    L->kind = VO_LAW_SNUBBER;
    L->gap_lo = lo;
    L->gap_hi = hi;
    L->rate = rate;
    L->k_ref = p->mounts[m].k[a];
    p->mounts[m].nonlinear = 1;
}

/* Axis a of mount m as a table through n [d, f] points (copied; the problem frees them). */
static void table(vibopt_problem *p, size_t m, int a, size_t n, const double *d, const double *f)
{
    vo_law *L = &p->mounts[m].law[a];
    L->kind = VO_LAW_TABLE;
    L->npts = n;
    L->d = malloc(n * sizeof(double));
    L->f = malloc(n * sizeof(double));
    memcpy(L->d, d, n * sizeof(double));
    memcpy(L->f, f, n * sizeof(double));
    L->k_ref = p->mounts[m].k[a];
    p->mounts[m].nonlinear = 1;
}

static void limits(vibopt_problem *p, size_t m, double lo, double hi)
{
    vo_mount *mt = &p->mounts[m];
    mt->has_travel = 1;
    for (int a = 0; a < 3; a++) {
        mt->limits.lo[a] = lo;
        mt->limits.hi[a] = hi;
        mt->travel[a] = fmin(-lo, hi);
    }
}

/* Every load case of p by vibopt_static_run; the workspace is returned (caller frees). */
static vibopt_static *solve(const vibopt_problem *p, vibopt_status want)
{
    vibopt_system *s = vibopt_system_create(p);
    assert_non_null(s);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_static *w = vibopt_static_create(p);
    assert_non_null(w);
    vibopt_status st = vibopt_static_run(w, p, s);
    if (st != want)
        fprintf(stderr, "static: %s\n", vibopt_static_errmsg(w));
    assert_int_equal(st, want);
    vibopt_system_free(s);
    return w;
}

/* The prism (1000 kg, four mounts in the COG plane) and a fifth mount at the COG that
 * acts along z only, its w axis snubbered: the weight drives it beyond the rebound gap. */
static const double KS = 5.0e4, RS = 4.7e5, LO = -0.003, HI = 0.004;

static void static_should_match_the_closed_form_of_a_single_snubbered_axis(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    p->mounts = realloc(p->mounts, 5 * sizeof *p->mounts);
    memset(&p->mounts[4], 0, sizeof p->mounts[4]);
    p->nmounts = 5;
    fx_mount(p, 4, "snub", 0, VO_GROUND, FX_V3(0, 0, 0), FX_V3(0, 0, KS), NULL);
    snubber(p, 4, 2, LO, HI, RS);
    vibopt_static *w = solve(p, VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    /* sum of z forces: 4 kz w + KS w + RS (w - LO) = -m g, beyond the gap */
    double W = 1000 * FX_G, wz = (-W + RS * LO) / (4 * 30000 + KS + RS);
    assert_true(wz < LO);
    assert_true(near(c->q[2], wz, 1e-12, 0));
    for (size_t k = 0; k < 6; k++)
        if (k != 2)
            assert_true(fabs(c->q[k]) <= 1e-14);
    const vibopt_static_mount *sm = &c->mounts[4];
    assert_true(near(sm->deflection[2], wz, 1e-12, 0));
    assert_true(near(sm->force[2], -(KS * wz + RS * (wz - LO)), 1e-12, 0));
    assert_true(sm->tangent_stiffness[2] == KS + RS);
    assert_true(c->mounts[0].tangent_stiffness[2] == 30000);
    assert_true(c->mounts[0].force[2] == -30000 * c->mounts[0].deflection[2]);
    assert_true(c->iterations >= 1);
    vibopt_static_free(w);
    vibopt_problem_free(p);
}

/* Four equal mounts of the prism, snubbered on w (two by the snubber form, two by the
 * equivalent table): each carries a quarter of the weight, by hand
 * w = (-W/4 + r lo) / (k + r); nothing tilts. */
static vibopt_problem *snubbered_prism(void)
{
    vibopt_problem *p = fx_prism();
    const double lo = -0.002, hi = 0.002, r = 1e6, k = 30000;
    const double d[5] = {-0.02, lo, 0, hi, 0.02};
    const double f[5] = {k * -0.02 + r * (-0.02 - lo), k * lo, 0, k * hi,
                         k * 0.02 + r * (0.02 - hi)};
    for (size_t m = 0; m < 4; m++) {
        if (m < 2)
            snubber(p, m, 2, lo, hi, r);
        else
            table(p, m, 2, 5, d, f);
        limits(p, m, -0.005, 0.006);
    }
    return p;
}

static void four_snubbered_mounts_should_each_carry_a_quarter_of_the_weight(void **state)
{
    (void)state;
    vibopt_problem *p = snubbered_prism();
    vibopt_static *w = solve(p, VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    double wz = (-1000 * FX_G / 4 - 1e6 * 0.002) / (30000 + 1e6);
    assert_true(near(c->bodies[0].translation[2], wz, 1e-12, 0));
    assert_true(c->bodies[0].tilt <= 1e-13);
    for (size_t m = 0; m < 4; m++) {
        const vibopt_static_mount *r = &c->mounts[m];
        assert_true(near(r->deflection[2], wz, 1e-12, 0));
        assert_true(near(r->force[2], 1000 * FX_G / 4, 1e-12, 0));
        assert_true(near(r->tangent_stiffness[2], 30000 + 1e6, 1e-12, 0));
        assert_true(r->tangent_stiffness[0] == 10000 && r->tangent_stiffness[1] == 20000);
        /* travel on the nonlinear deflection: rebound side, negative */
        assert_true(near(r->travel_used[2], wz / 0.005, 1e-12, 0));
    }
    vibopt_static_free(w);
    /* a side without a limit: no share of travel, NaN (libvibopt(3), CONVENTIONS), not 0 */
    p->mounts[0].limits.lo[2] = 0;
    w = solve(p, VIBOPT_OK);
    c = vibopt_static_get(w, 0);
    assert_true(isnan(c->mounts[0].travel_used[2]));
    assert_true(near(c->mounts[1].travel_used[2], c->mounts[1].deflection[2] / 0.005, 1e-12, 0));
    vibopt_static_free(w);
    vibopt_problem_free(p);
}

static void newton_from_a_converged_point_should_take_no_step(void **state)
{
    (void)state;
    vibopt_problem *p = snubbered_prism();
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_static *w = vibopt_static_create(p);
    vo_static_set_warm(w, 1);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    assert_true(c->iterations >= 2);
    double q2 = c->q[2];
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    assert_int_equal(c->iterations, 0);
    assert_true(c->q[2] == q2);
    /* without the warm start every run begins again at q = 0 */
    vo_static_set_warm(w, 0);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    assert_true(c->iterations >= 2);
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* A design evaluation solves its operating point first, warm-started: the same design
 * again takes no Newton step, neither at the operating point nor in the load cases. */
static void objective_should_warm_start_the_operating_point(void **state)
{
    (void)state;
    vibopt_problem *p = snubbered_prism();
    p->operating_point = 0;
    fx_var(p, "scale", VO_PARAM_K_SCALE, 0.5, 2, 4, (size_t)0, 1.0, (size_t)1, 1.0, (size_t)2,
           1.0, (size_t)3, 1.0);
    fx_term(p, VIBOPT_TERM_DECOUPLING, 1);
    fx_term(p, VIBOPT_TERM_TILT, 1);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    double x[1] = {1.3};
    assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
    assert_true(vo_operating_iterations(o->op) >= 2);
    assert_true(vibopt_static_get(o->stat, 0)->iterations >= 2);
    /* the modes ran on the linearised view: its w rates are k + r, scaled */
    assert_true(near(o->lin->mounts[0].k[2], 1.3 * (30000 + 1e6), 1e-12, 0));
    assert_true(o->lin->mounts[0].law[2].kind == VO_LAW_LINEAR && !o->lin->mounts[0].nonlinear);
    assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
    assert_int_equal(vo_operating_iterations(o->op), 0);
    assert_int_equal(vibopt_static_get(o->stat, 0)->iterations, 0);
    /* a neighbouring design starts next to its solution */
    x[0] = 1.3 * (1 + 1e-6);
    assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
    assert_true(vo_operating_iterations(o->op) <= 2);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* Two bodies, rotated mounts, one between the bodies; snubbers and a table on several axes. */
static vibopt_problem *two_bodies(void)
{
    vibopt_problem *p = fx_with_weight(fx_problem(2, 6));
    fx_body(p, 0, "engine", 187.3, 0.05, -0.02, 0.31, 9.7, 14.2, 16.9);
    fx_body(p, 1, "subframe", 41.9, -0.11, 0.03, 0.07, 2.1, 3.3, 4.4);
    fx_mount(p, 0, "a", 0, 1, FX_V3(0.27, 0.19, 0.22), FX_V3(1.7e5, 1.3e5, 2.9e5), NULL);
    fx_mount(p, 1, "b", 0, 1, FX_V3(0.24, -0.21, 0.25), FX_V3(1.5e5, 1.1e5, 3.1e5), NULL);
    fx_mount(p, 2, "c", 0, 1, FX_V3(-0.29, 0.02, 0.27), FX_V3(0.9e5, 1.9e5, 2.2e5), NULL);
    fx_mount(p, 3, "d", 1, VO_GROUND, FX_V3(0.31, 0.01, 0.02), FX_V3(4.1e5, 3.7e5, 6.3e5), NULL);
    fx_mount(p, 4, "e", 1, VO_GROUND, FX_V3(-0.33, 0.04, 0.03), FX_V3(3.9e5, 4.4e5, 5.8e5), NULL);
    fx_mount(p, 5, "f", 1, VO_GROUND, FX_V3(0.02, 0.29, 0.05), FX_V3(2.9e5, 3.4e5, 4.8e5), NULL);
    const double ori[6][3] = {{0.21, -0.13, 0.37}, {-0.17, 0.29, -0.41}, {0.08, 0.11, 1.2},
                              {0.3, -0.2, 0.1}, {-0.05, 0.36, -0.7}, {0.4, 0.1, -0.3}};
    for (size_t m = 0; m < 6; m++)
        memcpy(p->mounts[m].orient, ori[m], sizeof ori[m]);
    snubber(p, 0, 2, -0.0021, 0.0018, 2.3e6);
    snubber(p, 1, 0, -0.0004, 0.0003, 9.1e5);
    snubber(p, 3, 2, -0.0011, 0.0012, 3.7e6);
    const double d[6] = {-0.01, -0.003, -0.001, 0, 0.002, 0.008};
    const double k = 2.2e5, f[6] = {-0.01 * k * 6, -0.003 * k * 2, -0.001 * k, 0, 0.002 * k * 1.4,
                                    0.002 * k * 1.4 + 0.006 * k * 5};
    p->mounts[2].k[2] = 0.5 * (k + 1.4 * k);   /* the table's mean slope at 0 */
    table(p, 2, 2, 6, d, f);
    /* a push and a torque besides the weight */
    p->loads[0].body = 0;
    memcpy(p->loads[0].force, FX_V3(850, -420, -1300), 3 * sizeof(double));
    memcpy(p->loads[0].moment, FX_V3(310, 170, -90), 3 * sizeof(double));
    return p;
}

static void tangent_stiffness_should_equal_a_central_difference_of_the_internal_force(void **state)
{
    (void)state;
    vibopt_problem *p = two_bodies();
    vibopt_static *w = solve(p, VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    size_t n = 12;
    double Kt[144], fint[12], fp[12], fm[12], q[12], big = 0;
    vo_internal_force(p, c->q, fint, Kt, NULL, NULL);
    /* the equilibrium: fint = F to the criterion */
    double rn = 0, fn = 0;
    for (size_t i = 0; i < n; i++) {
        rn += (fint[i] - c->f[i]) * (fint[i] - c->f[i]);
        fn += c->f[i] * c->f[i];
    }
    assert_true(sqrt(rn) <= 1e-10 * sqrt(fn));
    /* some axes must sit beyond their gaps, or the test checks linear springs only */
    int beyond = 0;
    for (size_t m = 0; m < 6; m++)
        for (int a = 0; a < 3; a++)
            beyond += c->mounts[m].tangent_stiffness[a] != p->mounts[m].k[a];
    assert_true(beyond >= 2);
    for (size_t i = 0; i < n * n; i++)
        big = fmax(big, fabs(Kt[i]));
    for (size_t j = 0; j < n; j++) {
        double h = j % 6 < 3 ? 1e-8 : 1e-8 / 0.3;
        memcpy(q, c->q, sizeof q);
        q[j] += h;
        vo_internal_force(p, q, fp, NULL, NULL, NULL);
        q[j] -= 2 * h;
        vo_internal_force(p, q, fm, NULL, NULL, NULL);
        for (size_t i = 0; i < n; i++)
            assert_true(near(Kt[j * n + i], (fp[i] - fm[i]) / (2 * h), 0, 1e-6 * big));
    }
    /* and each axis' rate is its law's slope there */
    for (size_t m = 0; m < 6; m++)
        for (int a = 0; a < 3; a++) {
            const vo_mount *mt = &p->mounts[m];
            double d0 = c->mounts[m].deflection[a], h = 1e-9;
            double s = (vo_law_force(&mt->law[a], mt->k[a], d0 + h, NULL) -
                        vo_law_force(&mt->law[a], mt->k[a], d0 - h, NULL)) / (2 * h);
            assert_true(near(c->mounts[m].tangent_stiffness[a], s, 1e-6, 0));
        }
    vibopt_static_free(w);
    vibopt_problem_free(p);
}

static void a_linear_model_should_give_the_linear_solution_through_newton(void **state)
{
    (void)state;
    vibopt_problem *p = two_bodies();
    for (size_t m = 0; m < 6; m++) { /* linear again */
        for (int a = 0; a < 3; a++)
            vo_law_free(&p->mounts[m].law[a]);
        memset(p->mounts[m].law, 0, sizeof p->mounts[m].law);
        p->mounts[m].nonlinear = 0;
    }
    p->mounts[2].k[2] = 2.2e5;
    vibopt_static *lin = solve(p, VIBOPT_OK);
    const vibopt_static_case *cl = vibopt_static_get(lin, 0);
    assert_int_equal(cl->iterations, 0);
    /* Newton itself on the linear model */
    vo_newton *nw = vo_newton_create(p);
    double q[12] = {0}, qmax = 0;
    size_t it;
    char msg[256];
    assert_int_equal(vo_newton_solve(nw, p, cl->f, q, &it, msg, sizeof msg), VIBOPT_OK);
    for (size_t i = 0; i < 12; i++)
        qmax = fmax(qmax, fabs(cl->q[i]));
    for (size_t i = 0; i < 12; i++)
        assert_true(near(q[i], cl->q[i], 0, 1e-12 * qmax));
    /* and the nonlinear path of vibopt_static_run: snubbers whose gaps are never reached */
    for (size_t m = 0; m < 6; m++)
        for (int a = 0; a < 3; a++)
            snubber(p, m, a, -1, 1, 1e9);
    vibopt_static *nl = solve(p, VIBOPT_OK);
    const vibopt_static_case *cn = vibopt_static_get(nl, 0);
    assert_true(cn->iterations >= 1);
    for (size_t i = 0; i < 12; i++)
        assert_true(near(cn->q[i], cl->q[i], 0, 1e-12 * qmax));
    for (size_t m = 0; m < 6; m++)
        for (int a = 0; a < 3; a++) {
            assert_true(cn->mounts[m].tangent_stiffness[a] == p->mounts[m].k[a]);
            assert_true(near(cn->mounts[m].force[a], cl->mounts[m].force[a], 1e-10, 1e-9));
        }
    vo_newton_free(nw);
    vibopt_static_free(nl);
    vibopt_static_free(lin);
    vibopt_problem_free(p);
}

/* Tables increase strictly and continue their end segments, so every load has an
 * equilibrium: the failure is provoked by allowing one Newton step per load step, which
 * the kink of the gap defeats. */
static void a_load_case_that_does_not_converge_should_be_enumeric_naming_it(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    p->mounts = realloc(p->mounts, 5 * sizeof *p->mounts);
    memset(&p->mounts[4], 0, sizeof p->mounts[4]);
    p->nmounts = 5;
    fx_mount(p, 4, "snub", 0, VO_GROUND, FX_V3(0, 0, 0), FX_V3(0, 0, KS), NULL);
    snubber(p, 4, 2, LO, HI, RS);
    free(p->loads[0].name);
    p->loads[0].name = fx_strdup("full-throttle");
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_static *w = vibopt_static_create(p);
    vo_static_set_max_iter(w, 1);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_ENUMERIC);
    assert_non_null(strstr(vibopt_static_errmsg(w), "load case 'full-throttle'"));
    assert_non_null(strstr(vibopt_static_errmsg(w), "did not converge"));
    /* with the default budget the same case converges */
    vo_static_set_max_iter(w, 0);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The snubbered prism with its load case replaced by a force of fz (N) at the COG. */
static vibopt_problem *pushed_prism(double fz)
{
    vibopt_problem *p = snubbered_prism();
    vo_load *l = &p->loads[0];
    free(l->name);
    l->name = fx_strdup("push");
    l->gravity = 0;
    l->body = 0;
    l->force[2] = fz;
    return p;
}

/* Issue 21 item 3: above ~1.3e154 N ||F||^2 overflowed, the criterion `rn <= 1e-10 * inf`
 * accepted q = 0 "in 0 Newton steps", and the operating point's modes ran at the unloaded
 * rates. Each mount carries a quarter, beyond its gap: w = (-F/4 + r lo) / (k + r). */
static void a_load_beyond_1e154_newtons_should_be_solved_not_accepted_at_zero(void **state)
{
    (void)state;
    const double F = 1.4e154;
    vibopt_problem *p = pushed_prism(-F);
    vibopt_static *w = solve(p, VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    double wz = (-F / 4 - 1e6 * 0.002) / (30000 + 1e6);
    assert_true(c->iterations >= 1);
    assert_true(near(c->q[2], wz, 1e-10, 0));
    for (size_t m = 0; m < 4; m++)
        assert_true(near(c->mounts[m].force[2], F / 4, 1e-10, 0));
    /* the operating point linearises at the loaded tangent rates */
    p->operating_point = 0;
    vo_operating *op = vo_operating_create(p);
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_operating_run(op, p, 0, msg, sizeof msg), VIBOPT_OK);
    assert_true(near(vo_operating_q(op)[2], wz, 1e-10, 0));
    for (size_t m = 0; m < 4; m++)
        assert_true(near(vo_operating_view(op)->mounts[m].k[2], 30000 + 1e6, 1e-12, 0));
    vo_operating_free(op);
    vibopt_static_free(w);
    vibopt_problem_free(p);
}

/* Finite inputs whose response overflows: refused naming the load case, never a quiet
 * zero or inf (nonlinear and linear mounts alike). */
static void a_load_whose_response_overflows_should_be_enumeric_naming_the_case(void **state)
{
    (void)state;
    vibopt_problem *p = pushed_prism(-1e160);   /* |q| ~ 2.5e154 m */
    vibopt_static *w = solve(p, VIBOPT_ENUMERIC);
    assert_non_null(strstr(vibopt_static_errmsg(w), "load case 'push'"));
    assert_non_null(strstr(vibopt_static_errmsg(w), "cannot be represented"));
    vibopt_static_free(w);
    vibopt_problem_free(p);
    for (int linear = 0; linear < 2; linear++) {
        p = linear ? fx_prism() : snubbered_prism();
        p->gravity[2] = -1e308;   /* m g = inf */
        w = solve(p, VIBOPT_ENUMERIC);
        assert_non_null(strstr(vibopt_static_errmsg(w), "load case 'weight'"));
        assert_non_null(strstr(vibopt_static_errmsg(w), "not finite"));
        vibopt_static_free(w);
        vibopt_problem_free(p);
    }
}

/* A progressive table at the prism's COG (in rebound, kinks at -0.5 mm * 1.5^j, the slope
 * 1.6 times steeper past each): the equilibrium is the root of the scalar equation
 * 4 kz w + f(w) = -m g, found here by bisection. */
static void load_stepping_should_reach_the_equilibrium_when_newton_stalls(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    p->mounts = realloc(p->mounts, 5 * sizeof *p->mounts);
    memset(&p->mounts[4], 0, sizeof p->mounts[4]);
    p->nmounts = 5;
    const double k = 4.0e4;
    fx_mount(p, 4, "progressive", 0, VO_GROUND, FX_V3(0, 0, 0), FX_V3(0, 0, k), NULL);
    /* NK kinks in rebound at -0.5 mm * 1.5^j, the slope growing by 1.6 at each */
    enum { NK = 12 };
    double d[NK + 2], f[NK + 2], slope = k;
    d[NK] = 0;
    f[NK] = 0;
    d[NK + 1] = 0.01;
    f[NK + 1] = k * 0.01;
    for (int j = NK - 1; j >= 0; j--) {
        d[j] = -0.0005 * pow(1.5, NK - 1 - j);
        f[j] = f[j + 1] + slope * (d[j] - d[j + 1]);
        slope *= 1.6;
    }
    table(p, 4, 2, NK + 2, d, f);
    const vo_law *L = &p->mounts[4].law[2];
    double lo = d[0], hi = 0, W = 1000 * FX_G;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (4 * 30000 * mid + vo_law_force(L, k, mid, NULL) + W > 0)
            hi = mid;
        else
            lo = mid;
    }
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_static *w = vibopt_static_create(p);
    /* the full load needs three Newton steps; with two allowed it stalls and the load
     * steps (4 of them) get there */
    vo_static_set_max_iter(w, 2);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    assert_true(c->iterations > 3);
    assert_true(near(c->q[2], 0.5 * (lo + hi), 1e-12, 0));
    assert_true(c->mounts[4].tangent_stiffness[2] > 16 * k); /* beyond several kinks */
    vo_static_set_max_iter(w, 0);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    assert_true(c->iterations <= 3);
    assert_true(near(c->q[2], 0.5 * (lo + hi), 1e-12, 0));
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The engine on four mounts, snubbered on w with the front gaps inside the static
 * deflection and the rear ones outside, a lateral table at one mount; operating point the
 * weight; a vertical shock with travel limits. */
static vibopt_problem *engine_op(void)
{
    vibopt_problem *p = fx_engine(1);
    for (size_t m = 0; m < 4; m++) {
        double lo = m < 2 ? -0.0015 : -0.004;
        snubber(p, m, 2, lo, 0.003, 2.0e6);
        limits(p, m, -0.005, 0.004);
    }
    const double d[4] = {-0.01, 0, 0.001, 0.01}, k = 150e3;
    const double f[4] = {-0.01 * k, 0, 0.001 * k, 0.001 * k + 0.009 * k * 3};
    table(p, 0, 1, 4, d, f);
    p->mounts[0].law[1].k_ref = k; /* slope at 0: (k + k) / 2 */
    p->operating_point = 0;
    return p;
}

static void modes_at_the_operating_point_should_be_those_of_the_linearised_problem(void **state)
{
    (void)state;
    vibopt_problem *p = engine_op();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), 0);
    /* by hand: each w axis beyond its rebound gap is at k + r, inside at k */
    vibopt_problem *h = fx_engine(1);
    for (size_t m = 0; m < 4; m++) {
        limits(h, m, -0.005, 0.004);
        double dw = c->mounts[m].deflection[2];
        double lo = m < 2 ? -0.0015 : -0.004;
        h->mounts[m].k[2] = dw < lo ? 300e3 + 2.0e6 : 300e3;
    }
    assert_true(c->mounts[0].deflection[2] < -0.0015 && c->mounts[3].deflection[2] > -0.004);
    double dv = c->mounts[0].deflection[1];
    h->mounts[0].k[1] = dv > 0.001 ? 3 * 150e3 : 150e3;
    vibopt_analysis *ah = vibopt_analysis_create(h);
    assert_int_equal(vibopt_analysis_run(ah, h), VIBOPT_OK);
    const vibopt_modes *m1 = vibopt_analysis_modes(a), *m2 = vibopt_analysis_modes(ah);
    for (size_t r = 0; r < 6; r++)
        assert_true(near(m1->freq_hz[r], m2->freq_hz[r], 1e-10, 0));
    /* the modes differ from those at zero deflection (or the test proves nothing) */
    p->operating_point = VO_NONE;
    vibopt_analysis *a0 = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a0, p), VIBOPT_OK);
    assert_false(near(vibopt_analysis_modes(a0)->freq_hz[5], m1->freq_hz[5], 1e-3, 0));
    /* the statics keep the full problem either way */
    const vibopt_static_case *c0 = vibopt_static_get(vibopt_analysis_static(a0), 0);
    for (size_t i = 0; i < 6; i++)
        assert_true(c0->q[i] == c->q[i]);
    /* the centre of stiffness is the linearised one */
    for (int i = 0; i < 3; i++)
        assert_true(near(vibopt_analysis_stiffness_centre(a, 0)->position[i],
                         vibopt_analysis_stiffness_centre(ah, 0)->position[i], 1e-9, 1e-12));
    /* the shock obeys the curves from the operating point (integrated, contract 6.3) and its
     * travel is that of the total deflection: static + dynamic */
    const vibopt_shock_result *s1 = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    const vibopt_shock_result *s2 = vibopt_shock_get(vibopt_analysis_shock(ah), 0);
    assert_true(s1->integrated && !s2->integrated);
    double umax = 0;
    for (size_t m = 0; m < 4; m++) {
        const vibopt_shock_mount_peak *q1 = &s1->mounts[m], *q2 = &s2->mounts[m];
        double d0 = c->mounts[m].deflection[2];
        assert_true(near(q1->total_max[2], d0 + q1->max_deflection[2], 1e-12, 1e-15));
        assert_true(near(q1->total_min[2], d0 + q1->min_deflection[2], 1e-12, 1e-15));
        double up = q1->total_max[2] / 0.004;
        double dn = q1->total_min[2] / 0.005;
        double want = fabs(dn) > fabs(up) ? dn : up;
        assert_true(near(q1->peak_travel_used[2], want, 1e-8, 1e-12));
        assert_false(near(q1->peak_travel_used[2], q2->peak_travel_used[2], 1e-3, 0));
        for (int ax = 0; ax < 3; ax++)
            umax = fmax(umax, fabs(q1->peak_travel_used[ax]));
    }
    assert_true(near(s1->max_travel_used, umax, 1e-15, 0));
    vibopt_analysis_free(a0);
    vibopt_analysis_free(ah);
    vibopt_analysis_free(a);
    vibopt_problem_free(h);
    vibopt_problem_free(p);
}

/* results.json and the console of an analysis, as text (malloc'd). */
static char *run_text(const vibopt_problem *p, const vibopt_analysis *a, int json)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vibopt_run run = {p, p, a, NULL, NULL, 1, NULL, 1, NULL, NULL, NULL};
    if (json)
        vibopt_results_fprint(&run, f);
    else
        vibopt_summary_fprint(&run, f);
    fclose(f);
    return buf;
}

static void outputs_should_name_the_operating_point_and_the_tangent_rates(void **state)
{
    (void)state;
    vibopt_problem *p = engine_op();
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), 0);
    char *js = run_text(p, a, 1), *con = run_text(p, a, 0), want[160];
    assert_non_null(strstr(js, "\"operating_point\": \"weight\""));
    /* front-left: its w axis beyond the gap, at k + r */
    snprintf(want, sizeof want, "\"tangent_stiffness\": [%.10g, %.10g, 2300000]",
             c->mounts[0].tangent_stiffness[0], c->mounts[0].tangent_stiffness[1]);
    assert_non_null(strstr(js, want));
    assert_non_null(strstr(con, "Operating point: load case weight"));
    assert_non_null(strstr(con, "Tangent rates u v w (N/m), nonlinear equilibrium in"));
    assert_non_null(strstr(con, "2300000"));
    free(js);
    free(con);
    /* without an operating point: null, and no tangent lines for a linear model */
    vibopt_problem *q = fx_engine(0);
    vibopt_analysis *b = vibopt_analysis_create(q);
    assert_int_equal(vibopt_analysis_run(b, q), VIBOPT_OK);
    js = run_text(q, b, 1);
    con = run_text(q, b, 0);
    assert_non_null(strstr(js, "\"operating_point\": null"));
    assert_non_null(strstr(js, "\"tangent_stiffness\": [150000, 150000, 300000]"));
    assert_null(strstr(con, "Operating point"));
    assert_null(strstr(con, "Tangent rates"));
    free(js);
    free(con);
    vibopt_analysis_free(b);
    vibopt_problem_free(q);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(static_should_match_the_closed_form_of_a_single_snubbered_axis),
        cmocka_unit_test(four_snubbered_mounts_should_each_carry_a_quarter_of_the_weight),
        cmocka_unit_test(newton_from_a_converged_point_should_take_no_step),
        cmocka_unit_test(objective_should_warm_start_the_operating_point),
        cmocka_unit_test(tangent_stiffness_should_equal_a_central_difference_of_the_internal_force),
        cmocka_unit_test(a_linear_model_should_give_the_linear_solution_through_newton),
        cmocka_unit_test(a_load_case_that_does_not_converge_should_be_enumeric_naming_it),
        cmocka_unit_test(load_stepping_should_reach_the_equilibrium_when_newton_stalls),
        cmocka_unit_test(a_load_beyond_1e154_newtons_should_be_solved_not_accepted_at_zero),
        cmocka_unit_test(a_load_whose_response_overflows_should_be_enumeric_naming_the_case),
        cmocka_unit_test(modes_at_the_operating_point_should_be_those_of_the_linearised_problem),
        cmocka_unit_test(outputs_should_name_the_operating_point_and_the_tangent_rates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
