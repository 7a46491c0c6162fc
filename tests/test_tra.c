/* test_tra.c: the torque roll axis (solve/tra.c, problem-format 7.3) against closed forms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt.h"
#include "fixture.h"

static int near(double a, double b, double rtol, double atol)
{
    return fabs(a - b) <= atol + rtol * fabs(b);
}

/* A body of 163.7 kg with a diagonal inertia, its COG off the origin, on four equal mounts at
 * cog + (+-a, +-b, h): with h = 0 roll about x is decoupled from every other DOF; with h != 0
 * it couples with the lateral translation y only (the x and y mirror symmetries cancel the
 * rest), a two-DOF problem solved in closed form below. */
static const double MASS = 163.7, JXX = 7.35, JYY = 11.2, JZZ = 13.9;
static const double CX = 0.083, CY = -0.041, CZ = 0.127;
static const double A = 0.237, B = 0.183, KX = 138e3, KY = 171e3, KZ = 286e3;

static vibopt_problem *layout(double h)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "pt", MASS, CX, CY, CZ, JXX, JYY, JZZ);
    const double s[4][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
    const char *names[4] = {"fl", "fr", "rl", "rr"};
    for (size_t i = 0; i < 4; i++)
        fx_mount(p, i, names[i], 0, VO_GROUND,
                 FX_V3(CX + s[i][0] * A, CY + s[i][1] * B, CZ + h), FX_V3(KX, KY, KZ), NULL);
    p->engine.present = 1;
    p->engine.crank_axis[0] = 1;
    return p;
}

/* The TRA of p through the library's own modal solve. */
static void compute(const vibopt_problem *p, vibopt_tra *t)
{
    vibopt_system *s = vibopt_system_create(p);
    assert_non_null(s);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_modal *w = vibopt_modal_create(s);
    assert_non_null(w);
    assert_int_equal(vibopt_modal_run(w, s), VIBOPT_OK);
    assert_int_equal(vibopt_tra_compute(p, p->engine.body, vibopt_modal_get(w), t), VIBOPT_OK);
    vibopt_modal_free(w);
    vibopt_system_free(s);
}

static void tra_should_be_crank_axis_and_decoupled_for_a_symmetric_layout(void **state)
{
    (void)state;
    vibopt_problem *p = layout(0);
    vibopt_tra t;
    compute(p, &t);
    /* diagonal J: J^-1 x is x, exactly */
    assert_true(t.direction[0] == 1 && t.direction[1] == 0 && t.direction[2] == 0);
    assert_true(t.angle_to_crank == 0);
    assert_true(near(t.torque_decoupling, 1, 1e-12, 0));
    assert_true(t.axis_offset < 1e-12);
    assert_true(t.roll_mode_angle < 1e-9);
    /* the roll mode is the pure roll: sqrt(4 kz b^2 / Jxx) / 2 pi */
    assert_true(near(t.roll_mode_frequency_hz, sqrt(4 * KZ * B * B / JXX) / (2 * VO_PI), 1e-10, 0));
    for (int i = 0; i < 3; i++)
        assert_true(near(t.axis_point[i], p->bodies[0].cog[i], 0, 1e-12));
    vibopt_problem_free(p);
}

/* J x = e by Gaussian elimination with partial pivoting (independent of the adjugate). */
static void gauss3(const double J[9], const double e[3], double x[3])
{
    double a[3][4];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            a[i][j] = J[3 * i + j];
        a[i][3] = e[i];
    }
    for (int c = 0; c < 3; c++) {
        int piv = c;
        for (int i = c + 1; i < 3; i++)
            if (fabs(a[i][c]) > fabs(a[piv][c]))
                piv = i;
        for (int j = 0; j < 4; j++) {
            double tmp = a[c][j];
            a[c][j] = a[piv][j];
            a[piv][j] = tmp;
        }
        for (int i = c + 1; i < 3; i++) {
            double f = a[i][c] / a[c][c];
            for (int j = c; j < 4; j++)
                a[i][j] -= f * a[c][j];
        }
    }
    for (int i = 2; i >= 0; i--) {
        double v = a[i][3];
        for (int j = i + 1; j < 3; j++)
            v -= a[i][j] * x[j];
        x[i] = v / a[i][i];
    }
}

static void tra_should_be_inverse_inertia_times_crank_axis_for_a_tilted_tensor(void **state)
{
    (void)state;
    vibopt_problem *p = layout(0.043);
    double *J = p->bodies[0].J; /* products of inertia of a transverse powertrain */
    J[1] = J[3] = -0.82;
    J[2] = J[6] = 1.37;
    J[5] = J[7] = -0.56;
    /* crank along -y, slightly tilted: the direction is signed towards it all the same */
    double e[3] = {0.05, -0.99, 0.03}, n = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    for (int i = 0; i < 3; i++)
        p->engine.crank_axis[i] = e[i] / n;
    vibopt_tra t;
    compute(p, &t);
    double x[3];
    gauss3(J, p->engine.crank_axis, x);
    double nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), c = 0;
    for (int i = 0; i < 3; i++) {
        assert_true(near(t.direction[i], x[i] / nx, 0, 1e-13));
        c += t.direction[i] * p->engine.crank_axis[i];
    }
    assert_true(c > 0);
    assert_true(near(t.angle_to_crank, acos(c), 1e-12, 1e-15));
    assert_true(t.angle_to_crank > 0.05); /* the products of inertia do tilt it */
    assert_true(t.torque_decoupling > 0 && t.torque_decoupling <= 1);
    vibopt_problem_free(p);
}

/* h != 0: the (y, rx) pair K = [[4 ky, -4 ky h], [-4 ky h, 4 (ky h^2 + kz b^2)]],
 * M = diag(m, Jxx). In y = M^1/2 q the eigenvectors are (r, lambda - p) of
 * [[p, r], [r, s]]; q = M^-1/2 y is then mass-normalised, eta = theta_x = y2 / sqrt(Jxx), and
 * the roll axis lies at cog + theta x u / theta^2 = cog + (0, 0, u_y / theta_x). */
static void tra_offset_should_match_the_two_dof_closed_form(void **state)
{
    (void)state;
    const double h = -0.061;
    vibopt_problem *p = layout(h);
    vibopt_tra t;
    compute(p, &t);
    double kyy = 4 * KY, kyr = -4 * KY * h, krr = 4 * (KY * h * h + KZ * B * B);
    double pp = kyy / MASS, r = kyr / sqrt(MASS * JXX), s = krr / JXX;
    double best = -1, off = 0, dz = 0, lam_roll = 0;
    for (int sign = -1; sign <= 1; sign += 2) {
        double lam = 0.5 * (pp + s) + sign * sqrt(0.25 * (pp - s) * (pp - s) + r * r);
        double y1 = r, y2 = lam - pp, ny = sqrt(y1 * y1 + y2 * y2);
        y1 /= ny;
        y2 /= ny;
        if (y2 * y2 > best) {
            best = y2 * y2;
            double uy = y1 / sqrt(MASS), th = y2 / sqrt(JXX);
            off = fabs(uy / th);
            dz = uy / th;
            lam_roll = lam;
        }
    }
    assert_true(off > 0.01); /* a real offset, not a rounding residue */
    assert_true(near(t.axis_offset, off, 1e-9, 0));
    assert_true(near(t.torque_decoupling, best, 1e-9, 0)); /* sum of y2^2 over the pair is 1 */
    assert_true(near(t.roll_mode_frequency_hz, sqrt(lam_roll) / (2 * VO_PI), 1e-10, 0));
    assert_true(near(t.axis_point[0], CX, 0, 1e-12) && near(t.axis_point[1], CY, 0, 1e-12));
    assert_true(near(t.axis_point[2], CZ + dz, 1e-9, 1e-12));
    /* the roll mode still turns about x: the axis is parallel to the TRA, only displaced */
    assert_true(t.roll_mode_angle < 1e-9);
    vibopt_problem_free(p);
}

static void analysis_should_report_the_tra_only_with_an_engine_block(void **state)
{
    (void)state;
    vibopt_problem *p = layout(0.052);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_tra *t = vibopt_analysis_tra(a);
    assert_non_null(t);
    vibopt_tra direct;
    compute(p, &direct);
    assert_true(t->roll_mode == direct.roll_mode && t->axis_offset == direct.axis_offset);
    p->engine.present = 0;
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_null(vibopt_analysis_tra(a));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void tra_should_refuse_a_body_out_of_range(void **state)
{
    (void)state;
    vibopt_problem *p = layout(0);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_modal *w = vibopt_modal_create(s);
    assert_int_equal(vibopt_modal_run(w, s), VIBOPT_OK);
    vibopt_tra t;
    assert_int_equal(vibopt_tra_compute(p, 1, vibopt_modal_get(w), &t), VIBOPT_EARG);
    /* nothing computed: not available, never a quiet 0 (libvibopt(3), CONVENTIONS) */
    assert_true(isnan(t.axis_offset) && isnan(t.torque_decoupling));
    assert_true(isnan(t.roll_mode_frequency_hz) && isnan(t.roll_mode_angle));
    assert_true(isnan(t.direction[0]) && isnan(t.axis_point[2]) && isnan(t.mode_axis[1]));
    assert_int_equal(t.roll_mode, 0);
    assert_true(t.body == VIBOPT_NOT_FOUND);
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* Modes in which the body never rotates (hand-made: only n, phi and freq_hz are read): a
 * crank torque excites none, so there is no roll mode (0) and its figures are NaN; the TRA
 * itself (J^-1 e_c) still holds. */
static void no_roll_mode_should_be_stated_when_no_mode_rotates(void **state)
{
    (void)state;
    vibopt_problem *p = layout(0);
    double phi[36] = {0}, f[6] = {1, 2, 3, 4, 5, 6};
    for (int r = 0; r < 6; r++)
        phi[r * 6 + r % 3] = 1; /* translations only */
    vibopt_modes m;
    memset(&m, 0, sizeof m);
    m.n = 6;
    m.phi = phi;
    m.freq_hz = f;
    vibopt_tra t;
    assert_int_equal(vibopt_tra_compute(p, 0, &m, &t), VIBOPT_OK);
    assert_int_equal(t.roll_mode, 0);
    assert_true(isnan(t.roll_mode_frequency_hz) && isnan(t.torque_decoupling));
    assert_true(isnan(t.roll_mode_angle) && isnan(t.axis_offset) && isnan(t.mode_axis[0]));
    assert_true(t.body == 0 && fabs(t.direction[0] - 1) < 1e-12);
    vibopt_problem_free(p);
}

static const char two_bodies[] =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: sub, mass: 40, cog: [0, 0, 0], inertia: {Ixx: 2, Iyy: 3, Izz: 4}}\n"
    "  - {name: pt, mass: 160, cog: [0, 0, 0.3], inertia: {Ixx: 7, Iyy: 9, Izz: 11}}\n"
    "mounts:\n"
    "  - {name: a, body: sub, position: [0.3, 0.2, 0], stiffness: [2e5, 2e5, 4e5]}\n"
    "  - {name: b, body: sub, position: [-0.3, 0.2, 0], stiffness: [2e5, 2e5, 4e5]}\n"
    "  - {name: c, body: sub, position: [0, -0.25, 0], stiffness: [2e5, 2e5, 4e5]}\n"
    "  - {name: d, body: pt, to: sub, position: [0.2, 0.15, 0.25], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: e, body: pt, to: sub, position: [-0.2, 0.15, 0.25], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: f, body: pt, to: sub, position: [0, -0.2, 0.25], stiffness: [1e5, 1e5, 2e5]}\n"
    "engine: {cylinders: 4, crank_axis: y, body: %s}\n";

static void engine_body_should_name_the_powertrain(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, two_bodies, "pt");
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "two.problem"), VIBOPT_OK);
    assert_int_equal(p->engine.body, 1);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_tra(a)->body, 1);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    snprintf(text, sizeof text, two_bodies, "nope");
    p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "two.problem"),
                     VIBOPT_EINPUT);
    assert_non_null(strstr(vibopt_errmsg(p), "engine.body: unknown body"));
    vibopt_problem_free(p);
}

/* The roll mode is a 1-based mode number (libvibopt(3), CONVENTIONS): mode roll_mode is
 * freq_hz[roll_mode - 1], and results.json, the console summary and the report print that
 * number as it is. */
static void roll_mode_should_be_the_one_based_number_every_output_prints(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "../problems/engine.problem"), VIBOPT_OK);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_tra *t = vibopt_analysis_tra(a);
    const vibopt_modes *m = vibopt_analysis_modes(a);
    assert_non_null(t);
    assert_true(t->roll_mode >= 1 && t->roll_mode <= m->n);
    assert_true(t->roll_mode_frequency_hz == m->freq_hz[t->roll_mode - 1]);
    vibopt_run run = {p, p, a, NULL, NULL, 1, NULL, 1, NULL, NULL, NULL};
    char want[64], *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vibopt_results_fprint(&run, f);
    fclose(f);
    snprintf(want, sizeof want, "\"roll_mode\": %zu,", t->roll_mode);
    if (!strstr(buf, want))
        fail_msg("results.json lacks %s", want);
    free(buf);
    f = open_memstream(&buf, &len);
    vibopt_summary_fprint(&run, f);
    fclose(f);
    snprintf(want, sizeof want, "roll mode %zu (", t->roll_mode);
    if (!strstr(buf, want))
        fail_msg("the console summary lacks '%s'", want);
    free(buf);
    /* the report's TRA table: "N (F Hz)" */
    char dir[] = "/tmp/vibopt-test-tra-XXXXXX", path[64], cmd[96];
    assert_non_null(mkdtemp(dir));
    vibopt_report_cfg rc = {NULL, NULL, 1, NULL, 0, 0};
    assert_int_equal(vibopt_report_write(&run, dir, &rc), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/report.md", dir);
    f = fopen(path, "rb");
    assert_non_null(f);
    static char md[1 << 20];
    md[fread(md, 1, sizeof md - 1, f)] = '\0';
    fclose(f);
    snprintf(want, sizeof want, "| %zu (%.2f Hz) |", t->roll_mode, t->roll_mode_frequency_hz);
    if (!strstr(md, want))
        fail_msg("report.md lacks '%s'", want);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tra_should_be_crank_axis_and_decoupled_for_a_symmetric_layout),
        cmocka_unit_test(tra_should_be_inverse_inertia_times_crank_axis_for_a_tilted_tensor),
        cmocka_unit_test(tra_offset_should_match_the_two_dof_closed_form),
        cmocka_unit_test(analysis_should_report_the_tra_only_with_an_engine_block),
        cmocka_unit_test(tra_should_refuse_a_body_out_of_range),
        cmocka_unit_test(no_roll_mode_should_be_stated_when_no_mode_rotates),
        cmocka_unit_test(engine_body_should_name_the_powertrain),
        cmocka_unit_test(roll_mode_should_be_the_one_based_number_every_output_prints),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
