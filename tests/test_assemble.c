/* test_assemble.c: assembly against hand-built matrices; static deflection; centre of stiffness. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include "vibopt/static.h"
#include "fixture.h"

/* Hand version of the handbook's E = [I, R(r)] (eq. 8.11 onward), row-major 3x6. */
static void hand_E(const double r[3], double E[18])
{
    const double R[9] = {0, r[2], -r[1], -r[2], 0, r[0], r[1], -r[0], 0};
    memset(E, 0, 18 * sizeof(double));
    for (int i = 0; i < 3; i++) {
        E[i * 6 + i] = 1;
        for (int j = 0; j < 3; j++)
            E[i * 6 + 3 + j] = R[i * 3 + j];
    }
}

static void assemble_should_match_hand_built_body_to_body_matrix(void **state)
{
    (void)state;
    vibopt_problem *p = fx_with_weight(fx_problem(2, 2));
    fx_body(p, 0, "engine", 250, 0.1, 0.05, 0.3, 45, 80, 110);
    fx_body(p, 1, "frame", 40, -0.2, 0.0, -0.1, 3, 5, 7);
    fx_mount(p, 0, "link", 0, 1, FX_V3(0.25, -0.15, 0.12), FX_V3(1.1e5, 2.3e5, 3.7e5), NULL);
    p->mounts[0].orient[0] = 0.2;
    p->mounts[0].orient[1] = -0.4;
    p->mounts[0].orient[2] = 0.9;
    p->mounts[0].c[0] = 120;
    p->mounts[0].c[1] = 250;
    p->mounts[0].c[2] = 410;
    fx_mount(p, 1, "ground", 1, VO_GROUND, FX_V3(-0.3, 0.2, -0.2), FX_V3(4e5, 5e5, 6e5), NULL);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    /* Hand: K = sum_p E^T T k T^T E with E = [E_b, -E_c] (spans 12 DOFs) */
    double Kh[144] = {0}, Ch[144] = {0};
    for (size_t m = 0; m < 2; m++) {
        const vo_mount *mt = &p->mounts[m];
        double T[9], Kp[9], Cp[9], E[36] = {0}, Eb[18], rb[3];
        vo_rotation(mt->orient, T);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                Kp[a * 3 + b] = Cp[a * 3 + b] = 0;
                for (int k = 0; k < 3; k++) {
                    Kp[a * 3 + b] += T[a * 3 + k] * mt->k[k] * T[b * 3 + k];
                    Cp[a * 3 + b] += T[a * 3 + k] * mt->c[k] * T[b * 3 + k];
                }
            }
        for (int i = 0; i < 3; i++)
            rb[i] = mt->pos[i] - p->bodies[mt->body].cog[i];
        hand_E(rb, Eb);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 6; j++)
                E[i * 12 + 6 * (int)mt->body + j] = Eb[i * 6 + j];
        if (mt->to != VO_GROUND) {
            for (int i = 0; i < 3; i++)
                rb[i] = mt->pos[i] - p->bodies[mt->to].cog[i];
            hand_E(rb, Eb);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 6; j++)
                    E[i * 12 + 6 * (int)mt->to + j] = -Eb[i * 6 + j];
        }
        for (int a = 0; a < 12; a++)
            for (int b = 0; b < 12; b++)
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) {
                        Kh[a * 12 + b] += E[i * 12 + a] * Kp[i * 3 + j] * E[j * 12 + b];
                        Ch[a * 12 + b] += E[i * 12 + a] * Cp[i * 3 + j] * E[j * 12 + b];
                    }
    }
    for (size_t a = 0; a < 12; a++)
        for (size_t b = 0; b < 12; b++) {
            assert_true(fabs(s->K[b * 12 + a] - Kh[a * 12 + b]) <= 1e-9 * 6e5);
            assert_true(fabs(s->C[b * 12 + a] - Ch[a * 12 + b]) <= 1e-9 * 410);
            assert_true(s->K[b * 12 + a] == s->K[a * 12 + b]);
        }
    assert_true(s->M[0] == 250 && s->M[6 * 12 + 6] == 40 && s->M[11 * 12 + 11] == 7);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void static_should_match_hand_calculation_for_symmetric_prism(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    /* second case: a 1234 N m moment about x (decoupled roll: rx = Mx / (4 y^2 kz)) */
    p->nloads = 2;
    p->loads = realloc(p->loads, 2 * sizeof *p->loads);
    memset(&p->loads[1], 0, sizeof p->loads[1]);
    p->loads[1].name = fx_strdup("roll");
    p->loads[1].body = 0;
    p->loads[1].moment[0] = 1234;
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_static *w = vibopt_static_create(p);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    double dz = -1000 * 9.80665 / (4 * 30000.0);
    assert_true(fabs(c->bodies[0].translation[2] - dz) < 1e-12);
    assert_true(fabs(c->bodies[0].translation[0]) < 1e-14 && c->bodies[0].tilt < 1e-14);
    assert_false(c->bodies[0].has_center_of_rotation);
    for (size_t m = 0; m < 4; m++) {
        assert_true(fabs(c->mounts[m].deflection[2] - dz) < 1e-12);
        assert_true(fabs(c->mounts[m].force[2] - 1000 * 9.80665 / 4) < 1e-9);
    }
    c = vibopt_static_get(w, 1);
    double rx = 1234 / (4 * 4 * 30000.0);
    assert_true(fabs(c->bodies[0].rotation[0] - rx) < 1e-15);
    assert_true(fabs(c->bodies[0].tilt - rx) < 1e-15);
    /* mount at y = +2 moves by +2 rx (d = alpha x r: z component = rx * y) */
    assert_true(fabs(c->mounts[0].deflection[2] - 2 * rx) < 1e-14);
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void static_should_name_free_dofs_of_unrestrained_body(void **state)
{
    (void)state;
    vibopt_problem *p = fx_with_weight(fx_problem(1, 1));
    fx_body(p, 0, "loose", 10, 0, 0, 0, 1, 1, 1);
    fx_mount(p, 0, "only", 0, VO_GROUND, FX_V3(0, 0, 0), FX_V3(1e4, 1e4, 1e4), NULL);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_static *w = vibopt_static_create(p);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_ESINGULAR);
    const char *msg = vibopt_static_errmsg(w);
    assert_non_null(strstr(msg, "loose.rx"));
    assert_non_null(strstr(msg, "loose.rz"));
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* One mount off the COG, turned: the null space's basis mixes the rotations, yet each free
 * DOF is named once (the "pt.rz, pt.rx, pt.rx"). */
static void static_should_name_each_free_dof_once(void **state)
{
    (void)state;
    vibopt_problem *p = fx_with_weight(fx_problem(1, 1));
    fx_body(p, 0, "pt", 150, 0, 0, 0, 8, 10, 12);
    fx_mount(p, 0, "only", 0, VO_GROUND, FX_V3(0.5, 0, 0), FX_V3(1.8e5, 1.5e5, 3.2e5), NULL);
    p->mounts[0].orient[0] = 45 * VO_PI / 180;
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_static *w = vibopt_static_create(p);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_ESINGULAR);
    const char *msg = vibopt_static_errmsg(w);
    const char *dofs[3] = {"pt.rx", "pt.ry", "pt.rz"};
    for (int d = 0; d < 3; d++) {
        const char *at = strstr(msg, dofs[d]);
        assert_non_null(at);
        assert_null(strstr(at + 1, dofs[d]));
    }
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void static_should_refuse_nearly_singular_stiffness(void **state)
{
    (void)state;
    /* one real mount and two of 1e-9 N/m: K is positive definite, its rotations so weakly
     * held that the deflections would be astronomical (rcond far below 1e-12) */
    vibopt_problem *p = fx_with_weight(fx_problem(1, 3));
    fx_body(p, 0, "pt", 150, 0, 0, 0, 8, 10, 12);
    const double pos[3][3] = {{0.12, 0.035, -0.08}, {-0.4, 0.2, 0.1}, {0.3, -0.5, 0.2}};
    const double real[3] = {1.8e5, 1.5e5, 3.2e5}, weak[3] = {1e-9, 1e-9, 1e-9};
    fx_mount(p, 0, "only", 0, VO_GROUND, pos[0], real, NULL);
    fx_mount(p, 1, "weak-1", 0, VO_GROUND, pos[1], weak, NULL);
    fx_mount(p, 2, "weak-2", 0, VO_GROUND, pos[2], weak, NULL);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_static *w = vibopt_static_create(p);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_ESINGULAR);
    const char *msg = vibopt_static_errmsg(w);
    assert_non_null(strstr(msg, "nearly singular"));
    assert_non_null(strstr(msg, "pt.r"));
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The prism pushed along x by 1000 N with a moment mz about z. */
static const vibopt_static_body *prism_push(double mz, vibopt_static **w, vibopt_system **s,
                                            vibopt_problem **p)
{
    *p = fx_prism();
    (*p)->loads[0].gravity = 0;
    (*p)->loads[0].body = 0;
    (*p)->loads[0].force[0] = 1000;
    (*p)->loads[0].moment[2] = mz;
    *s = vibopt_system_create(*p);
    vibopt_system_run(*s, *p);
    *w = vibopt_static_create(*p);
    assert_int_equal(vibopt_static_run(*w, *p, *s), VIBOPT_OK);
    return &vibopt_static_get(*w, 0)->bodies[0];
}

static void center_of_rotation_should_be_absent_when_farther_than_1000_L(void **state)
{
    (void)state;
    vibopt_static *w;
    vibopt_system *s;
    vibopt_problem *p;
    /* tx = 1000 / (4 kx) = 0.025 m; k_rz = 4 (kx y^2 + ky x^2) = 240000 N m/rad */
    const vibopt_static_body *b = prism_push(100, &w, &s, &p);
    double tx = 0.025, rz = 100 / 240000.0;
    assert_true(fabs(b->translation[0] - tx) < 1e-12 && fabs(b->rotation[2] - rz) < 1e-15);
    assert_true(b->has_center_of_rotation);
    assert_true(fabs(b->center_of_rotation[1] - tx / rz) < 1e-9); /* 60 m < 1000 L */
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
    /* a rotation of 4e-18 rad puts the point 6e15 m away: a pure translation */
    b = prism_push(1e-12, &w, &s, &p);
    assert_true(b->rotation[2] > 0);
    assert_false(b->has_center_of_rotation);
    /* none: NaN, not a point at the origin (libvibopt(3), CONVENTIONS) */
    assert_true(isnan(b->center_of_rotation[0]) && isnan(b->center_of_rotation[1]) &&
                isnan(b->center_of_rotation[2]));
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void center_of_stiffness_should_be_weighted_centroid_for_equal_ratios(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    double c[3];
    assert_int_equal(vibopt_center_of_stiffness(p, 0, c), VIBOPT_OK);
    assert_true(fabs(c[0]) < 1e-12 && fabs(c[1]) < 1e-12 && fabs(c[2]) < 1e-12);
    /* scale mounts 1 and 2 by 3 (same ratios): centroid weighted by the scale */
    const double f[4] = {3, 3, 1, 1};
    double sx = 0, sy = 0, sz = 0, sw = 0;
    for (size_t m = 0; m < 4; m++) {
        for (int k = 0; k < 3; k++)
            p->mounts[m].k[k] *= f[m];
        p->mounts[m].pos[2] = 0.1 * (double)m;
        sx += f[m] * p->mounts[m].pos[0];
        sy += f[m] * p->mounts[m].pos[1];
        sz += f[m] * p->mounts[m].pos[2];
        sw += f[m];
    }
    assert_int_equal(vibopt_center_of_stiffness(p, 0, c), VIBOPT_OK);
    assert_true(fabs(c[0] - sx / sw) < 1e-12);
    assert_true(fabs(c[1] - sy / sw) < 1e-12);
    assert_true(fabs(c[2] - sz / sw) < 1e-12);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(assemble_should_match_hand_built_body_to_body_matrix),
        cmocka_unit_test(static_should_match_hand_calculation_for_symmetric_prism),
        cmocka_unit_test(static_should_name_free_dofs_of_unrestrained_body),
        cmocka_unit_test(static_should_name_each_free_dof_once),
        cmocka_unit_test(static_should_refuse_nearly_singular_stiffness),
        cmocka_unit_test(center_of_rotation_should_be_absent_when_farther_than_1000_L),
        cmocka_unit_test(center_of_stiffness_should_be_weighted_centroid_for_equal_ratios),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
