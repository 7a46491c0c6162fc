/* test_law.c: mount-axis force-deflection laws (model/law.c) and how the reader fills them:
 * tables, snubbers, scaling by the rate, curves from catalogue parts, crank_torque and
 * operating_point (README 'Force-deflection curves', 'Static load cases'). */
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

static void near(double got, double want, double rel, const char *what)
{
    double tol = rel * fmax(fabs(want), 1.0);
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g", what, got, want);
}

/* The contract's example table (6.1), in SI: slope 230 N/mm on both sides of 0. */
static double tab_d[] = {-0.012, -0.008, 0.0, 0.006, 0.009};
static double tab_f[] = {-3300, -1840, 0, 1380, 4000};

static vo_law table_law(void)
{
    vo_law L = {VO_LAW_TABLE, 5, tab_d, tab_f, 0, 0, 0, 230e3, 0, 0};
    return L;
}

static vo_law snubber_law(void)
{
    vo_law L = {VO_LAW_SNUBBER, 0, NULL, NULL, -0.007, 0.0065, 1.5e6, 1.1e5, 0, 0};
    return L;
}

static void law_should_give_hand_values_for_each_kind(void **state)
{
    (void)state;
    double t;
    vo_law lin = {VO_LAW_LINEAR, 0, NULL, NULL, 0, 0, 0, 2.385e5, 0, 0};
    near(vo_law_force(&lin, 2.385e5, 0.0042, &t), 2.385e5 * 0.0042, 1e-15, "linear f");
    near(t, 2.385e5, 1e-15, "linear tangent");

    vo_law tab = table_law();
    near(vo_law_force(&tab, 230e3, 0.003, &t), 690, 1e-12, "table inside the first segment");
    near(t, 230e3, 1e-12, "its slope");
    /* 1380 + (4000 - 1380) / 0.003 * 0.0015 */
    near(vo_law_force(&tab, 230e3, 0.0075, &t), 2690, 1e-12, "table, stiff stage");
    near(t, 2620 / 0.003, 1e-12, "its slope");
    near(vo_law_force(&tab, 230e3, -0.010, &t), -2570, 1e-12, "table, rebound");
    near(t, 1460 / 0.004, 1e-12, "its slope");
    /* beyond the ends the end segments continue */
    near(vo_law_force(&tab, 230e3, 0.012, &t), 4000 + 2620 / 0.003 * 0.003, 1e-12, "above");
    near(vo_law_force(&tab, 230e3, -0.015, &t), -3300 - 1460 / 0.004 * 0.003, 1e-12, "below");
    near(vo_law_force(&tab, 230e3, 0.0, &t), 0, 1e-15, "table at 0");
    near(t, 230e3, 1e-12, "the slope at 0 is the mean of its two segments");

    vo_law sn = snubber_law();
    near(vo_law_force(&sn, 1.1e5, 0.005, &t), 550, 1e-12, "snubber inside the gap");
    near(t, 1.1e5, 1e-15, "its rate");
    near(vo_law_force(&sn, 1.1e5, 0.0105, &t), 1155 + 1.5e6 * 0.004, 1e-12, "snubber, jounce");
    near(t, 1.1e5 + 1.5e6, 1e-15, "its rate beyond the gap");
    near(vo_law_force(&sn, 1.1e5, -0.009, &t), -990 - 1.5e6 * 0.002, 1e-12, "snubber, rebound");
    near(t, 1.61e6, 1e-15, "its rate beyond the gap");
}

/* The tangent is the derivative of the force: a central difference away from the kinks. */
static void check_tangent(const vo_law *L, double k, const double *kinks, size_t nk)
{
    const double h = 1e-7;
    for (double d = -0.0149; d < 0.015; d += 0.00037) {
        int near_kink = 0;
        for (size_t i = 0; i < nk; i++)
            near_kink |= fabs(d - kinks[i]) < 2 * h;
        if (near_kink)
            continue;
        double t, fd = (vo_law_force(L, k, d + h, NULL) - vo_law_force(L, k, d - h, NULL)) / (2 * h);
        vo_law_force(L, k, d, &t);
        near(t, fd, 1e-6, "tangent against a central difference");
    }
}

static void law_tangent_should_equal_a_central_difference(void **state)
{
    (void)state;
    vo_law tab = table_law(), sn = snubber_law();
    check_tangent(&tab, 230e3, tab_d, 5);
    check_tangent(&tab, 1.37 * 230e3, tab_d, 5);
    const double gaps[] = {-0.007, 0.0065};
    check_tangent(&sn, 1.1e5, gaps, 2);
    check_tangent(&sn, 0.62 * 1.1e5, gaps, 2);
}

/* A design variable moves the rate: the whole curve's forces scale by k / k_ref. */
static void law_should_scale_by_the_rate_over_k_ref(void **state)
{
    (void)state;
    vo_law tab = table_law(), sn = snubber_law();
    const double s = 1.73;
    for (double d = -0.014; d < 0.014; d += 0.0013) {
        double t0, t1;
        double f0 = vo_law_force(&tab, 230e3, d, &t0), f1 = vo_law_force(&tab, s * 230e3, d, &t1);
        near(f1, s * f0, 1e-12, "table force scaled");
        near(t1, s * t0, 1e-12, "table tangent scaled");
        f0 = vo_law_force(&sn, 1.1e5, d, &t0);
        f1 = vo_law_force(&sn, s * 1.1e5, d, &t1);
        near(f1, s * f0, 1e-12, "snubber force scaled");
        near(t1, s * t0, 1e-12, "snubber tangent scaled");
    }
}

static void law_slope0_should_be_the_mean_of_the_segments_at_zero(void **state)
{
    (void)state;
    double d[] = {-0.01, 0.0, 0.004, 0.008}, f[] = {-1500, 0, 900, 3000};
    vo_law L = {VO_LAW_TABLE, 4, d, f, 0, 0, 0, 187.5e3, 0, 0};
    near(vo_law_slope0(&L), 0.5 * (150e3 + 225e3), 1e-12, "mean of 150 and 225 N/mm");
    /* 0 as the first point: only one segment meets there */
    double d2[] = {0.0, 0.005, 0.01}, f2[] = {0, 600, 2000};
    vo_law L2 = {VO_LAW_TABLE, 3, d2, f2, 0, 0, 0, 120e3, 0, 0};
    near(vo_law_slope0(&L2), 120e3, 1e-12, "end point 0");
    vo_law sn = snubber_law();
    near(vo_law_slope0(&sn), 1.1e5, 0, "a snubber's slope at 0 is its rate");
}

/* ---- the reader ------------------------------------------------------------------------- */

static vibopt_problem *load_text(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "curves.problem");
    if (st != VIBOPT_OK)
        fail_msg("status %d: %s", (int)st, vibopt_errmsg(p));
    return p;
}

static const char curves_text[] =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: engine, mass: 250 kg, cog: [0, 0, 0], inertia: {Ixx: 45, Iyy: 80, Izz: 110}}\n"
    "  - {name: sub, mass: 40 kg, cog: [0, 0, -300], inertia: {Ixx: 4, Iyy: 5, Izz: 6}}\n"
    "mounts:\n"
    "  - name: m1\n"
    "    position: [220, 180, -60]\n"
    "    to: sub\n"
    "    body: engine\n"
    "    stiffness: [110, 70, 230]\n"
    "    curves:\n"
    "      w: [[-12, -3.3 kN], [-8, -1840], [0, 0], [0.006 m, 1380], [9, 4000 N]]\n"
    "      u: {snubber: {gap: [-7, 6.5], rate: 1500}}\n"
    "    travel: {u: [-8, 8], v: [-7, 7], w: [-12, 9]}\n"
    "  - {name: m2, body: engine, to: sub, position: [220, -180, -60], part: P1}\n"
    "  - {name: m3, body: engine, to: sub, position: [-260, 0, -40], part: P1,\n"
    "     stiffness: [150, 150, 600]}\n"
    "  - {name: s1, body: sub, position: [300, 300, -300], stiffness: [500, 500, 900]}\n"
    "  - {name: s2, body: sub, position: [300, -300, -300], stiffness: [500, 500, 900]}\n"
    "  - {name: s3, body: sub, position: [-300, 0, -300], stiffness: [500, 500, 900]}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "  - {name: wot, gravity: true, crank_torque: 2870 N*m}\n"
    "  - {name: rev, body: sub, moment: [10, 0, 0], crank_torque: -1500}\n"
    "operating_point: wot\n"
    "engine: {cylinders: 4, crank_axis: [0, -1, 0], body: engine}\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k1, mount: m1, param: stiffness.scale, min: 0.5, max: 2}\n"
    "  catalogue:\n"
    "    - part: P1\n"
    "      stiffness: [150, 150, 300]\n"
    "      curves: {w: [[-8, -2600], [0, 0], [6, 1650], [9, 6000]]}\n"
    "      travel: {w: [-10, 8]}\n"
    "  objective:\n"
    "    decoupling: {weight: 1}\n";

static void reader_should_store_curves_in_si(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(curves_text);
    const vo_mount *m = &p->mounts[0];
    assert_true(m->nonlinear);
    const vo_law *w = &m->law[2], *u = &m->law[0];
    assert_int_equal(w->kind, VO_LAW_TABLE);
    assert_int_equal(w->npts, 5);
    const double d[] = {-0.012, -0.008, 0, 0.006, 0.009}, f[] = {-3300, -1840, 0, 1380, 4000};
    for (size_t i = 0; i < 5; i++) {
        near(w->d[i], d[i], 1e-15, "table deflection in m");
        near(w->f[i], f[i], 1e-15, "table force in N");
    }
    near(w->k_ref, 230e3, 1e-15, "k_ref is the stiffness as written");
    assert_int_equal(w->line, 13);
    assert_int_equal(w->col, 7);
    assert_int_equal(u->kind, VO_LAW_SNUBBER);
    near(u->gap_lo, -0.007, 1e-15, "gap_lo");
    near(u->gap_hi, 0.0065, 1e-15, "gap_hi");
    near(u->rate, 1.5e6, 1e-15, "snubber rate in N/m");
    near(u->k_ref, 110e3, 1e-15, "snubber k_ref");
    assert_int_equal(m->law[1].kind, VO_LAW_LINEAR);
    near(m->limits.lo[2], -0.012, 1e-15, "rebound limit w");
    near(m->limits.hi[2], 0.009, 1e-15, "jounce limit w");
    near(m->travel[1], 0.007, 1e-15, "symmetric travel v");
    /* the other mounts of the engine: linear unless a part gives curves */
    assert_false(p->mounts[3].nonlinear);
    vibopt_problem_free(p);
}

static void reader_should_give_mounts_their_parts_curves(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(curves_text);
    const vo_part *q = &p->design.parts[0];
    assert_true(q->has_curves);
    near(q->law[2].k_ref, 300e3, 1e-15, "the part's curve k_ref is the part's rate");
    const vo_mount *m2 = &p->mounts[1], *m3 = &p->mounts[2];
    assert_true(m2->nonlinear);
    assert_int_equal(m2->law[2].kind, VO_LAW_TABLE);
    assert_true(m2->law[2].d != q->law[2].d); /* a copy the mount owns */
    near(m2->law[2].f[3], 6000, 0, "the part's table");
    near(m2->limits.lo[2], -0.010, 1e-15, "the part's travel");
    /* m3 writes its own rate: the part's curve is scaled by 600 / 300 */
    double t;
    near(vo_law_force(&m3->law[2], m3->k[2], 0.009, &t), 12000, 1e-12, "scaled part curve");
    near(vo_law_force(&m3->law[2], m3->k[2], 0.0, &t), 0, 0, "through 0");
    near(t, 600e3, 1e-12, "slope at 0 is the mount's rate");
    vibopt_problem_free(p);
}

static void reader_should_add_crank_torque_about_the_crank_axis(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(curves_text);
    const vo_load *wot = &p->loads[1], *rev = &p->loads[2];
    near(wot->crank_torque, 2870, 0, "crank_torque as written");
    assert_int_equal(wot->body, 0); /* the engine block's body */
    near(wot->moment[0], 0, 0, "mx");
    near(wot->moment[1], -2870, 1e-15, "about the crank axis -y");
    near(wot->moment[2], 0, 0, "mz");
    assert_int_equal(rev->body, 1);
    near(rev->moment[0], 10, 1e-15, "moment as written");
    near(rev->moment[1], 1500, 1e-15, "plus the crank torque");
    assert_int_equal(p->operating_point, 1);
    assert_int_equal(p->operating_point_loc.line, 26);
    vibopt_problem_free(p);
}

static void reader_should_default_the_crank_axis_to_x(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(
        "vibopt: 1\n"
        "bodies: [{name: e, mass: 100, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]\n"
        "mounts:\n"
        "  - {name: a, position: [0.2, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
        "  - {name: b, position: [0.2, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
        "  - {name: c, position: [-0.2, 0, 0], stiffness: [1e5, 1e5, 2e5]}\n"
        "loads: [{name: t, crank_torque: 320 N*m}]\n"
        "engine: {cylinders: 4}\n");   /* a crank torque needs one (contract part three) */
    near(p->loads[0].moment[0], 320, 0, "about x");
    near(p->loads[0].moment[1], 0, 0, "y");
    assert_int_equal(p->loads[0].body, 0);
    assert_int_equal(p->operating_point, VO_NONE);
    assert_false(p->mounts[0].nonlinear);
    vibopt_problem_free(p);
}

static void copy_should_own_its_curves(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(curves_text);
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_true(c->mounts[0].law[2].d != p->mounts[0].law[2].d);
    assert_true(c->design.parts[0].law[2].f != p->design.parts[0].law[2].f);
    assert_int_equal(c->operating_point, 1);
    vibopt_problem_free(p); /* the copy must not read the original's tables (ASan) */
    near(vo_law_force(&c->mounts[0].law[2], 230e3, 0.0075, NULL), 2690, 1e-12, "copy's table");
    near(c->design.parts[0].law[2].f[3], 6000, 0, "copy's part table");
    vibopt_problem_free(c);
}

/* Setting a rate from code scales the curve: its slope at 0 is the new rate. */
static void mount_set_should_keep_the_curve_consistent(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(curves_text);
    double t;
    size_t m = 1; /* no design variable drives m2's rates */
    assert_int_equal(vibopt_problem_mount_set(p, m, VIBOPT_MOUNT_KW, 450e3), VIBOPT_OK);
    vo_law_force(&p->mounts[m].law[2], p->mounts[m].k[2], 0.0, &t);
    near(t, 450e3, 1e-12, "slope at 0 after the set");
    near(vo_law_force(&p->mounts[m].law[2], p->mounts[m].k[2], 0.009, NULL), 9000, 1e-12,
         "the table scaled by 1.5");
    assert_int_equal(vibopt_problem_mount_set(p, m, VIBOPT_MOUNT_KW, 0), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "force-deflection curve"));
    vibopt_problem_free(p);
}

/* Choosing a part on a working copy of a mount: its rates, travel and curves (shared). */
static void taking_a_part_should_replace_rates_travel_and_curves(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(curves_text);
    vo_mount m = p->mounts[0]; /* a working copy: frees nothing */
    const vo_part *q = &p->design.parts[0];
    vo_mount_take_part(&m, q);
    near(m.k[2], 300e3, 0, "the part's rate");
    assert_true(m.law[2].d == q->law[2].d);
    assert_int_equal(m.law[0].kind, VO_LAW_LINEAR); /* the part has no snubber on u */
    assert_true(m.nonlinear);
    near(m.limits.hi[2], 0.008, 1e-15, "the part's travel");
    assert_string_equal(m.part, "P1");
    vo_mount lin = p->mounts[3]; /* a linear mount taking a part without curves keeps none */
    vo_part plain = *q;
    plain.has_curves = 0;
    vo_mount_take_part(&lin, &plain);
    assert_false(lin.nonlinear);
    vibopt_problem_free(p);
}

static void reader_should_warn_about_a_table_in_mm_read_as_m(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(
        "vibopt: 1\n"
        "bodies: [{name: e, mass: 100, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]\n"
        "mounts:\n"
        "  - {name: a, position: [0.2, 0.2, 0], stiffness: [1e5, 1e5, 230],\n"
        "     curves: {w: [[-12, -3300], [-8, -1840], [0, 0], [6, 1380], [9, 4000]]}}\n"
        "  - {name: b, position: [0.2, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
        "  - {name: c, position: [-0.2, 0, 0], stiffness: [1e5, 1e5, 2e5]}\n");
    int found = 0;
    for (size_t i = 0; i < vibopt_problem_warning_count(p); i++)
        found |= strstr(vibopt_problem_warning(p, i), "curves.problem:5:15: mounts[0].curves.w: "
                                                      "reaches 12 m") != NULL;
    if (!found)
        fail_msg("no warning about the table: %s", vibopt_problem_warning(p, 0));
    vibopt_problem_free(p);
}

static vibopt_problem *load_file(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s: %s", path, vibopt_errmsg(p));
    return p;
}

/* The examples' real mounts: what the files say reaches the model. */
static void examples_should_carry_their_curves(void **state)
{
    (void)state;
    vibopt_problem *p = load_file("../problems/fwd-pendulum.problem");
    /* the torque rod is a link: its subframe-eye bushing, u along the rod, carries the snubber */
    const vo_mount *rod = &p->mounts[3];
    assert_string_equal(rod->name, "torque-rod.to");
    assert_int_equal(rod->law[0].kind, VO_LAW_SNUBBER);
    near(rod->law[0].gap_lo, -0.006, 1e-15, "the rod snubs at 6 mm in pull (drive)");
    near(rod->law[0].gap_hi, 0.008, 1e-15, "and 8 mm in push (reverse)");
    assert_int_equal(p->mounts[0].law[2].kind, VO_LAW_TABLE);
    near(vo_law_slope0(&p->mounts[0].law[2]), p->mounts[0].k[2], 1e-2, "slope at 0");
    size_t wot = vibopt_problem_find(p, VIBOPT_LOADS, "wot-1st");
    assert_true(wot != VIBOPT_NOT_FOUND);
    near(p->loads[wot].moment[1], -2880, 1e-12, "crank torque about y");
    assert_int_equal(p->operating_point, 0);
    vibopt_problem_free(p);

    /* the study's real-mounts variant, read from its own text as the study reads it */
    p = load_file("../problems/engine-study.problem");
    const vo_variant *v = NULL;
    for (size_t i = 0; i < p->study->nvariants; i++)
        if (strcmp(p->study->variants[i].name, "real-mounts") == 0)
            v = &p->study->variants[i];
    assert_non_null(v);
    vibopt_problem *q = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(q, v->text, v->len, "real-mounts"), VIBOPT_OK);
    for (size_t m = 0; m < 4; m++) {
        assert_int_equal(q->mounts[m].law[2].kind, VO_LAW_TABLE);
        assert_int_equal(q->mounts[m].law[0].kind, VO_LAW_SNUBBER);
        near(q->mounts[m].limits.lo[2], -0.007, 1e-15, "rebound limit w");
    }
    assert_int_equal(q->nloads, 4);
    near(q->loads[1].moment[0], 900, 1e-12, "crank torque about x");
    assert_non_null(vo_design_constraint(&q->design, VIBOPT_CONS_TRAVEL));
    vibopt_problem_free(q);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(law_should_give_hand_values_for_each_kind),
        cmocka_unit_test(law_tangent_should_equal_a_central_difference),
        cmocka_unit_test(law_should_scale_by_the_rate_over_k_ref),
        cmocka_unit_test(law_slope0_should_be_the_mean_of_the_segments_at_zero),
        cmocka_unit_test(reader_should_store_curves_in_si),
        cmocka_unit_test(reader_should_give_mounts_their_parts_curves),
        cmocka_unit_test(reader_should_add_crank_torque_about_the_crank_axis),
        cmocka_unit_test(reader_should_default_the_crank_axis_to_x),
        cmocka_unit_test(copy_should_own_its_curves),
        cmocka_unit_test(mount_set_should_keep_the_curve_consistent),
        cmocka_unit_test(taking_a_part_should_replace_rates_travel_and_curves),
        cmocka_unit_test(reader_should_warn_about_a_table_in_mm_read_as_m),
        cmocka_unit_test(examples_should_carry_their_curves),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
