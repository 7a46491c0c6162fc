/* test_isolation.c: the isolation term (rms ground-mount force over the design as written)
 * and the transmitted_force constraint against hand computations, and the outputs of an
 * excitation without a force (no NaN). */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "vibopt/objective.h"
#include "vibopt/harmonic.h"
#include "solve/harmonic_impl.h"
#include "design/objective_impl.h"
#include "output/csv.h"
#include "output/summary.h"
#include "fixture.h"

/* The torque body: 200 kg, J = diag(10, 12, 8), COG at the origin, four equal mounts at
 * (+-A, +-B, 0) in the COG plane with local axes along the global ones, loss factor ETA and
 * no viscous damping: every DOF is decoupled, and a moment about z turns the body about z
 * alone (the mounts' x forces cancel pairwise, their lever arm in z is zero). */
#define MASS 200.0
#define IXX 10.0
#define IYY 12.0
#define IZZ 8.0
#define A 0.3
#define B 0.2
#define KX 1.0e5
#define KY 1.5e5
#define KZ 2.0e5
#define ETA 0.1
#define TORQUE 100.0

static vibopt_problem *torque_body(double f0, double f1, size_t points)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "pt", MASS, 0, 0, 0, IXX, IYY, IZZ);
    for (size_t i = 0; i < 4; i++) {
        double x = i & 1 ? A : -A, y = i & 2 ? B : -B;
        fx_mount(p, i, i == 0 ? "rl" : i == 1 ? "fl" : i == 2 ? "rr" : "fr", 0, VO_GROUND,
                 FX_V3(x, y, 0), FX_V3(KX, KY, KZ), NULL);
        p->mounts[i].eta = ETA;
    }
    vo_harmonic *h = fx_add_harmonic(p, "idle", 0, f0, f1, points);
    h->moment[2] = TORQUE;
    fx_var(p, "k", VO_PARAM_K_SCALE, 0.2, 5, 4, (size_t)0, 1.0, (size_t)1, 1.0, (size_t)2, 1.0,
           (size_t)3, 1.0);
    fx_term(p, VIBOPT_TERM_ISOLATION, 1);
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* By hand, for the mounts' stiffness scaled by s: the grid is the equally spaced points plus
 * the undamped natural frequencies inside the range (the six decoupled ones below). At
 * each point the yaw theta = T / (k_t (1 + i eta) - w^2 Izz) with k_t = 4 s (kx B^2 +
 * ky A^2); mount j deflects u = -theta y_j, v = theta x_j, so the sum over the four mounts
 * of |F|^2 is 4 s^2 |1 + i eta|^2 |theta|^2 (kx^2 B^2 + ky^2 A^2). Returns the rms (N). */
static double hand_rms(double s, double f0, double f1, size_t points)
{
    double k2[6] = {4 * KX, 4 * KY, 4 * KZ, 4 * KZ * B * B, 4 * KZ * A * A,
                    4 * (KX * B * B + KY * A * A)};
    double in[6] = {MASS, MASS, MASS, IXX, IYY, IZZ};
    double grid[64];
    size_t n = 0;
    for (size_t i = 0; i < points; i++)
        grid[n++] = f0 + (f1 - f0) * (double)i / (double)(points - 1);
    for (int d = 0; d < 6; d++) {
        double fn = sqrt(s * k2[d] / in[d]) / (2 * VO_PI);
        if (fn >= f0 && fn <= f1)
            grid[n++] = fn;
    }
    qsort(grid, n, sizeof grid[0], cmp_double);
    double kt = s * k2[5], sum = 0;
    for (size_t i = 0; i < n; i++) {
        double om = 2 * VO_PI * grid[i];
        double complex theta = TORQUE / (kt * (1 + I * ETA) - om * om * IZZ);
        double t2 = creal(theta * conj(theta));
        sum += 4 * s * s * (1 + ETA * ETA) * t2 * (KX * KX * B * B + KY * KY * A * A);
    }
    return sqrt(sum / (double)n);
}

static double iso_at(vibopt_objective *o, double s)
{
    assert_int_equal(vibopt_objective_run(o, &s), VIBOPT_OK);
    return vibopt_objective_get(o)->terms[VIBOPT_TERM_ISOLATION];
}

static void isolation_should_be_one_for_the_design_as_written(void **state)
{
    (void)state;
    vibopt_problem *p = torque_body(1, 40, 40);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    assert_true(r->terms[VIBOPT_TERM_ISOLATION] == 1.0);   /* exactly */
    assert_true(r->objective == 1.0);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
    /* an unbalance (the engine fixture) too, with the other dynamic terms on */
    p = fx_engine(1);
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_ISOLATION, 1);
    fx_term(p, VIBOPT_TERM_TRANSMISSIBILITY, 1);
    o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    assert_true(vibopt_objective_get(o)->terms[VIBOPT_TERM_ISOLATION] == 1.0);
    double x = 0.25;
    assert_int_equal(vibopt_objective_run(o, &x), VIBOPT_OK);
    double moved = vibopt_objective_get(o)->terms[VIBOPT_TERM_ISOLATION];
    assert_true(isfinite(moved) && moved > 0 && moved != 1.0);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void isolation_should_match_the_hand_computed_mount_forces(void **state)
{
    (void)state;
    /* through every resonance (the natural frequencies join the grid) */
    vibopt_problem *p = torque_body(1, 40, 40);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    double rms = 0;
    assert_int_equal(vo_harmonic_ground_forces_nat(w, p, s, 0, NULL, &rms, NULL), VIBOPT_OK);
    double want = hand_rms(1, 1, 40, 40);
    assert_true(fabs(rms - want) <= 1e-9 * want);
    /* the term of a scaled design is the ratio of the two hand values */
    vibopt_objective *o = vibopt_objective_create(p);
    double j = iso_at(o, 2.0), jw = hand_rms(2, 1, 40, 40) / want;
    if (!(fabs(j - jw) <= 1e-9 * jw))
        print_error("isolation %.12g, by hand %.12g\n", j, jw);
    assert_true(fabs(j - jw) <= 1e-9 * jw);
    vibopt_objective_free(o);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void isolation_should_follow_the_physics_of_stiffer_mounts(void **state)
{
    (void)state;
    /* above every resonance (the yaw mode is at 14.9 Hz): the isolation range, where
     * stiffer mounts pass more force and softer ones less */
    vibopt_problem *p = torque_body(25, 40, 31);
    vibopt_objective *o = vibopt_objective_create(p);
    double soft = iso_at(o, 0.5), stiff = iso_at(o, 1.5), stiffer = iso_at(o, 3);
    assert_true(soft < 1 && 1 < stiff && stiff < stiffer);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
    /* far below the yaw resonance the body's inertia does not matter: the mounts pass the
     * torque itself, whatever their stiffness (quasi-static) */
    p = torque_body(0.01, 0.05, 5);
    o = vibopt_objective_create(p);
    double j = iso_at(o, 3);
    assert_true(fabs(j - 1) < 1e-5);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* transmitted_force: each ground mount axis' peak |force| over the grid, as the full sweep
 * reports it per mount, and the hand value of the yaw under the torque. */
static void transmitted_force_should_match_the_full_sweep(void **state)
{
    (void)state;
    vibopt_problem *p = torque_body(1, 40, 40);
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_TRANSMITTED_FORCE);
    c->harmonic = 0;
    c->has_max = 1;
    c->max = 60;
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    assert_int_equal(r->ng, 12);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *hr = vibopt_harmonic_get(w, 0);
    double worst = 0;
    for (size_t m = 0; m < 4; m++)
        for (size_t a = 0; a < 3; a++) {
            double f = hr->mounts[m].peak_force[a];
            assert_true(fabs(r->g[3 * m + a] - (f - 60) / 60) <= 1e-9);
            worst = fmax(worst, f);
        }
    /* the largest is the u force of a mount at the yaw resonance, kx B |1 + i eta| theta:
     * at the undamped natural frequency theta = T / (i eta k_t) */
    double kt = 4 * (KX * B * B + KY * A * A);
    double want = KX * B * sqrt(1 + ETA * ETA) * TORQUE / (ETA * kt);
    want = fmax(want, KY * A * sqrt(1 + ETA * ETA) * TORQUE / (ETA * kt));
    assert_true(fabs(worst - want) <= 1e-9 * want);
    const vibopt_check *ck = &r->checks[r->nchecks - 1];
    assert_string_equal(ck->name, "transmitted_force");
    assert_string_equal(ck->subject, "idle");
    assert_true(fabs(ck->value - worst) <= 1e-9 * worst);
    assert_int_equal(ck->satisfied, worst <= 60);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* The example file: the term and the constraint as read, and the run's values at the
 * design as written (isolation exactly 1). */
static void torque_idle_problem_should_read_and_evaluate(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load(p, "problems/torque-idle.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    const vo_design *d = &p->design;
    assert_true(d->terms[VIBOPT_TERM_ISOLATION].enabled);
    assert_int_equal(d->terms[VIBOPT_TERM_ISOLATION].harmonic, 0);
    const vo_constraint *c = vo_design_constraint(d, VIBOPT_CONS_TRANSMITTED_FORCE);
    assert_non_null(c);
    assert_int_equal(c->harmonic, 0);
    assert_true(c->has_max && fabs(c->max - 25) < 1e-12);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    assert_true(vibopt_objective_get(o)->terms[VIBOPT_TERM_ISOLATION] == 1.0);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* No NaN and no "nan" in what is written for an excitation without a force. */
static void pure_moment_outputs_should_state_the_absence(void **state)
{
    (void)state;
    vibopt_problem *p = torque_body(1, 40, 40);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    assert_true(isnan(r->peak_transmissibility)); /* the documented absence in the API */
    char dir[] = "/tmp/vibopt-iso-XXXXXX", err[VO_ERRMSG_MAX] = "", path[512];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(vo_csv_write_harmonic(p, w, 0, dir, err), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/harmonic-idle.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[8192];
    size_t rows = 0;
    assert_non_null(fgets(line, sizeof line, f));
    while (fgets(line, sizeof line, f)) {
        rows++;
        assert_null(strstr(line, "nan"));
        assert_null(strstr(line, "inf"));
        assert_non_null(strstr(line, ",,")); /* the transmissibility cells are empty */
    }
    fclose(f);
    assert_int_equal(rows, r->npoints);
    remove(path);
    rmdir(dir);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    vo_summary_harmonic(m, p, w, 0);
    fclose(m);
    assert_null(strstr(buf, "nan"));
    assert_non_null(strstr(buf, "peak transmissibility n/a (no applied force"));
    free(buf);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(isolation_should_be_one_for_the_design_as_written),
        cmocka_unit_test(isolation_should_match_the_hand_computed_mount_forces),
        cmocka_unit_test(isolation_should_follow_the_physics_of_stiffer_mounts),
        cmocka_unit_test(transmitted_force_should_match_the_full_sweep),
        cmocka_unit_test(torque_idle_problem_should_read_and_evaluate),
        cmocka_unit_test(pure_moment_outputs_should_state_the_absence),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
