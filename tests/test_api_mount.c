/* test_api_mount.c: the mount quantities of contract section 10 through the public C API only,
 * against closed forms written here: a link's bodies, mounts, positions and rod axis (10.5),
 * the rotational rates' moments (10.4), the series pair's static tangent and isolation_db per
 * grid point (10.6), an amplitude axis' amplitude per grid point as the one its rate and force
 * belong to (10.2), and a mount axis' storage rate and loss angle at a frequency (10.7,
 * vibopt_analysis_mount_rate); tests/python/test_mount_api.py checks the same numbers against
 * the vibopt command's results.json and CSVs. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <string.h>
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/problem.h"
#include "vibopt/static.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void assert_rel(double got, double want, double rtol, const char *what)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= rtol)) {
        print_error("%s: got %.15g want %.15g (rel err %.3g > %.3g)\n", what, got, want, err,
                    rtol);
        fail();
    }
}

static void assert_abs(double got, double want, double atol, const char *what)
{
    if (!(fabs(got - want) <= atol)) {
        print_error("%s: got %.15g want %.15g (> %.3g apart)\n", what, got, want, atol);
        fail();
    }
}

static vibopt_problem *load_file(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load(p, path) != VIBOPT_OK) {
        print_error("%s: %s\n", path, vibopt_errmsg(p));
        fail();
    }
    return p;
}

static vibopt_analysis *analyse(const vibopt_problem *p)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    if (vibopt_analysis_run(a, p) != VIBOPT_OK) {
        print_error("%s\n", vibopt_analysis_errmsg(a));
        fail();
    }
    return a;
}

static size_t find(const vibopt_problem *p, vibopt_item what, const char *name)
{
    size_t i = vibopt_problem_find(p, what, name);
    assert_true(i != VIBOPT_NOT_FOUND);
    return i;
}

static void get3(const vibopt_problem *p, const char *key, double v[3])
{
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(p, key, v, 3, &n), VIBOPT_OK);
    assert_int_equal(n, 3);
}

/* R = Rz(c) Ry(b) Rx(a) (libvibopt(3): the local axes are its columns), row-major */
static void rotation(const double o[3], double R[9])
{
    double ca = cos(o[0]), sa = sin(o[0]), cb = cos(o[1]), sb = sin(o[1]), cc = cos(o[2]),
           sc = sin(o[2]);
    double r[9] = {cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa,
                   sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa,
                   -sb,     cb * sa,                cb * ca};
    memcpy(R, r, sizeof r);
}

/* ---- 10.5 and 10.4: the torque rod of fwd-pendulum.problem ------------------------------ */

/* The link torque-rod: its body (mass, COG at the midpoint, the slender-rod inertia), its
 * mounts torque-rod.from (rod body to the powertrain) and torque-rod.to (rod body to the
 * ground) at the file's eyes, local u along the rod from -> to; every mount's moment in every
 * load case is -k_r T^T (theta_body - theta_to) from the static rotations. */
static void link_should_read_through_the_api_as_the_file_gives_it(void **state)
{
    (void)state;
    vibopt_problem *p = load_file("../problems/fwd-pendulum.problem");
    size_t rod = find(p, VIBOPT_BODIES, "torque-rod"), pt = find(p, VIBOPT_BODIES, "powertrain");
    size_t mf = find(p, VIBOPT_MOUNTS, "torque-rod.from"), mt = find(p, VIBOPT_MOUNTS, "torque-rod.to");
    size_t body = 0, to = 0;
    assert_int_equal(vibopt_problem_mount_bodies(p, mf, &body, &to), VIBOPT_OK);
    assert_true(body == rod && to == pt);
    assert_int_equal(vibopt_problem_mount_bodies(p, mt, &body, &to), VIBOPT_OK);
    assert_true(body == rod && to == VIBOPT_NOT_FOUND);
    assert_int_equal(vibopt_problem_mount_bodies(p, 0, &body, &to), VIBOPT_OK);
    assert_true(body == pt && to == VIBOPT_NOT_FOUND);
    assert_int_equal(vibopt_problem_mount_bodies(p, 4, &body, &to), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "mount 4 of 4"));

    const double from[3] = {-0.330, 0.060, -0.270}, end[3] = {-0.510, 0.060, -0.290};
    double L = 0, u[3];
    for (int k = 0; k < 3; k++)
        L += (end[k] - from[k]) * (end[k] - from[k]);
    L = sqrt(L);
    for (int k = 0; k < 3; k++)
        u[k] = (end[k] - from[k]) / L;
    const size_t eyes[2] = {mf, mt};
    for (int e = 0; e < 2; e++) {
        const double *at = e ? end : from;
        double o[3], R[9];
        for (int k = 0; k < 3; k++) {
            assert_rel(vibopt_problem_mount_get(p, eyes[e], (vibopt_mount_param)(VIBOPT_MOUNT_X + k)),
                       at[k], 1e-15, "eye position");
            o[k] = vibopt_problem_mount_get(p, eyes[e], (vibopt_mount_param)(VIBOPT_MOUNT_A + k));
        }
        rotation(o, R);
        for (int k = 0; k < 3; k++)
            assert_abs(R[3 * k], u[k], 1e-15, "local u along the rod, from -> to");
    }
    double m = 0, c[3], J[9];
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(p, "bodies[torque-rod].mass", &m, 1, &n), VIBOPT_OK);
    assert_rel(m, 1.3, 1e-15, "rod mass");
    get3(p, "bodies[torque-rod].cog", c);
    for (int k = 0; k < 3; k++)
        assert_abs(c[k], 0.5 * (from[k] + end[k]), 1e-15, "COG at the midpoint");
    assert_int_equal(vibopt_problem_get(p, "bodies[torque-rod].inertia", J, 9, &n), VIBOPT_OK);
    double It = m * L * L / 12, Ia = m * 0.01 * 0.01 / 2;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            assert_abs(J[3 * i + j], It * ((i == j) - u[i] * u[j]) + Ia * u[i] * u[j], 1e-15,
                       "slender-rod inertia m L^2 / 12 across, m r^2 / 2 along");

    vibopt_analysis *a = analyse(p);
    const vibopt_static *w = vibopt_analysis_static(a);
    size_t nm = vibopt_problem_count(p, VIBOPT_MOUNTS), moved = 0;
    for (size_t i = 0; i < vibopt_problem_count(p, VIBOPT_LOADS); i++) {
        const vibopt_static_case *sc = vibopt_static_get(w, i);
        for (size_t q = 0; q < nm; q++) {
            char key[96];
            double kr[3], o[3], R[9], dth[3];
            snprintf(key, sizeof key, "mounts[%zu].rotational_stiffness", q);
            get3(p, key, kr);
            assert_int_equal(vibopt_problem_mount_bodies(p, q, &body, &to), VIBOPT_OK);
            for (int k = 0; k < 3; k++) {
                o[k] = vibopt_problem_mount_get(p, q, (vibopt_mount_param)(VIBOPT_MOUNT_A + k));
                dth[k] = sc->bodies[body].rotation[k] -
                         (to == VIBOPT_NOT_FOUND ? 0 : sc->bodies[to].rotation[k]);
            }
            rotation(o, R);
            for (int k = 0; k < 3; k++) {
                double local = R[k] * dth[0] + R[3 + k] * dth[1] + R[6 + k] * dth[2];
                assert_abs(sc->mounts[q].moment[k], -kr[k] * local,
                           1e-12 * fmax(1, fabs(kr[k] * local)), "moment -k_r T^T dtheta");
                moved += sc->mounts[q].moment[k] != 0;
            }
        }
    }
    assert_true(moved > 0);   /* the link's bushings carry moments */
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* ---- 10.2, 10.6, 10.7 on one small problem ---------------------------------------------- */

/* m1: an amplitude list on w (0.01 mm: ratio 1.6, loss 0.05; 1 mm: ratio 1.1, loss 0.2) in
 * series with an attachment; m2: an amplitude list ending in an inertia-track hydromount; m3:
 * a loss factor and rotational rates; m4: a measured table (storage rate, loss angle). */
static const char *small_problem =
    "vibopt: 1\nname: ampl-attach\nunits: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"
    "bodies:\n  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 10, Izz: 10}}\n"
    "mounts:\n"
    "  - {name: m1, position: [100, 100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, "
    "0.2], dynamic: {w: {amplitudes: [{amplitude: 0.01 mm, ratio: 1.6, loss_factor: 0.05}, "
    "{amplitude: 1 mm, ratio: 1.1, loss_factor: 0.2}]}}, attachment: {stiffness: [400, 400, "
    "400], damping: [0.5, 0.5, 0.5]}}\n"
    "  - {name: m2, position: [-100, 100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, "
    "0.2], dynamic: {w: {amplitudes: [{amplitude: 0.01 mm, ratio: 1.6, loss_factor: 0.05}, "
    "{amplitude: 1 mm, hydro: {track_frequency: 11 Hz, track_damping: 0.3, notch_frequency: "
    "7 Hz, high_frequency_ratio: 2.2}}]}}}\n"
    "  - {name: m3, position: [100, -100, 0], stiffness: [100, 100, 100], loss_factor: 0.1, "
    "rotational_stiffness: [10, 20, 30]}\n"
    "  - {name: m4, position: [-100, -100, 0], stiffness: [100, 100, 100], dynamic: {table: "
    "{columns: [frequency, storage_rate, loss_angle], rows: [[5 Hz, 90 N/mm, 4 deg], [20 Hz, "
    "110 N/mm, 9 deg], [100 Hz, 150 N/mm, 14 deg]]}}}\n"
    "loads:\n  - {name: weight, gravity: true}\n"
    "  - {name: push, gravity: true, body: b, force: [100 N, 50 N, 0], moment: [5 N*m, 0, "
    "3 N*m]}\n"
    "harmonics:\n  - {name: h, body: b, force: [0, 0, 200 N], moment: [0, 10 N*m, 0], range: "
    "[2 Hz, 30 Hz], points: 29}\n"
    "spec_frequencies: [10 Hz, 25 Hz, 100 Hz]\n";

static vibopt_problem *load_small(void)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load_string(p, small_problem, strlen(small_problem), "ampl.problem") !=
        VIBOPT_OK) {
        print_error("%s\n", vibopt_errmsg(p));
        fail();
    }
    return p;
}

/* g of an amplitude list of two entries g1 (at 0.01 mm) and g2 (at 1 mm) at amplitude A: Re
 * and Im linear in log(A), the ends held */
static double complex ampl_g(double complex g1, double complex g2, double A)
{
    double lo = log(1e-5), hi = log(1e-3), t = (fmin(fmax(log(A), lo), hi) - lo) / (hi - lo);
    return (1 - t) * g1 + t * g2;
}

/* the inertia-track form of contract 10.3 */
static double complex track_g(double f)
{
    double ft = 11, zeta = 0.3, b = 7.0 / 11, r = 2.2, x = f / ft;
    double rho = (1 - r * b * b) / (1 - b * b);
    return rho + (r - rho) * (b * b - x * x + 2 * I * zeta * x) / (1 - x * x + 2 * I * zeta * x);
}

static double complex series(double complex a, double complex b) { return a * b / (a + b); }

/* Per grid point: each amplitude axis' deflection amplitude A is the one its rate belongs to
 * (the force is |z(f, A)| A, z its rate at A with its damping, in series with m1's
 * attachment); isolation_db is 20 log10 |1 + zb / zm| on every axis of m1 (at A on w) and
 * NaN on the mounts without an attachment; the static tangent of m1 is the series pair's. */
static void amplitude_axes_and_isolation_should_match_closed_forms(void **state)
{
    (void)state;
    vibopt_problem *p = load_small();
    vibopt_analysis *a = analyse(p);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    assert_non_null(r);
    assert_true(r->valid && r->isolation_db && r->nmounts == 4);
    const double complex g1 = 1.6 * (1 + 0.05 * I), g2 = 1.1 * (1 + 0.2 * I);
    int between = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], w = 2 * M_PI * f;
        const double *d = r->deflection + 12 * i, *F = r->force + 12 * i;
        const double *db = r->isolation_db + 12 * i, *own = r->own_deflection + 12 * i;
        /* m1's rate at its own amplitude, its share of the pair's deflection d[2] */
        double A1 = own[2], A2 = own[5];
        assert_rel(A2, d[5], 1e-15, "no attachment: the mount's own deflection");
        for (int k = 0; k < 12; k++)
            assert_true(k == 2 || k == 5 ? isfinite(own[k]) : isnan(own[k]));
        between += A1 > 1e-5 && A1 < 1e-3;
        /* the force is solved with the rate of the previous iterate: 1e-8 in A (10.2) */
        double complex zb = 400e3 + I * w * 500;
        double complex zm1 = 100e3 * ampl_g(g1, g2, A1) + I * w * 200;
        assert_rel(A1, d[2] * cabs(zb / (zm1 + zb)), 5e-8, "m1.w: its share of the pair's");
        assert_rel(F[2], cabs(series(zm1, zb)) * d[2], 5e-8, "m1.w force at its amplitude");
        double complex zm2 = 100e3 * ampl_g(g1, track_g(f), A2) + I * w * 200;
        assert_rel(F[5], cabs(zm2) * A2, 5e-8, "m2.w force at its amplitude");
        assert_rel(db[2], 20 * log10(cabs(1 + zb / zm1)), 1e-12, "m1.w isolation_db at A");
        for (int k = 0; k < 2; k++)
            assert_rel(db[k], 20 * log10(cabs(1 + zb / (100e3 + I * w * 200))), 1e-12,
                       "m1 u v isolation_db");
        for (int k = 3; k < 12; k++)
            assert_true(isnan(db[k]));
    }
    assert_true(between > 0);   /* the log interpolation is exercised, not only an end */
    const vibopt_static *st = vibopt_analysis_static(a);
    for (size_t i = 0; i < 2; i++)
        for (int k = 0; k < 3; k++) {
            assert_rel(vibopt_static_get(st, i)->mounts[0].tangent_stiffness[k], 80e3, 1e-12,
                       "series pair's tangent 100 * 400 / 500 N/mm");
            assert_rel(vibopt_static_get(st, i)->mounts[1].tangent_stiffness[k], 100e3, 1e-12,
                       "a mount without attachment: its own");
        }
    /* m3's moment under the push: -k_r theta (local = global axes) */
    const vibopt_static_case *push = vibopt_static_get(st, 1);
    double kr[3];
    get3(p, "mounts[m3].rotational_stiffness", kr);
    for (int k = 0; k < 3; k++) {
        assert_rel(kr[k], 10.0 * (k + 1), 1e-15, "N*m/rad as written");
        assert_rel(push->mounts[2].moment[k], -kr[k] * push->bodies[0].rotation[k], 1e-12,
                   "m3 moment");
    }
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* vibopt_analysis_mount_rate: k_t g(f) about the operating point's tangent (linear here:
 * k), the mount's own without its attachment, an amplitude list at its first entry (the
 * modes' amplitude), a table
 * linear in frequency and held outside, k (1 + i eta) without a dynamic form. */
static void mount_rate_should_be_the_mount_model_at_a_frequency(void **state)
{
    (void)state;
    vibopt_problem *p = load_small();
    vibopt_analysis *a = analyse(p);
    double k = 0, phi = 0, deg = M_PI / 180;
    struct { size_t m; int axis; double f, k, phi; } want[] = {
        {3, 2, 10, 90e3 + 20e3 * 5 / 15, (4 + 5.0 * 5 / 15) * deg},
        {3, 0, 60, 110e3 + 40e3 * 40 / 80, (9 + 5.0 * 40 / 80) * deg},
        {3, 1, 2, 90e3, 4 * deg},
        {3, 2, 300, 150e3, 14 * deg},
        {2, 0, 25, 100e3, atan(0.1)},
        {1, 2, 25, 160e3, atan(0.05)},
        {1, 0, 25, 100e3, 0},
        {0, 2, 100, 160e3, atan(0.05)},
        {0, 1, 100, 100e3, 0},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        assert_int_equal(vibopt_analysis_mount_rate(a, want[i].m, want[i].axis, want[i].f, &k,
                                                    &phi), VIBOPT_OK);
        assert_rel(k, want[i].k, 1e-14, "storage rate");
        assert_abs(phi, want[i].phi, 1e-15, "loss angle");
    }
    /* bad arguments: VIBOPT_EARG with the message on the analysis */
    assert_int_equal(vibopt_analysis_mount_rate(a, 4, 0, 10, &k, &phi), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_analysis_errmsg(a), "mount 4 of 4"));
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 3, 10, &k, &phi), VIBOPT_EARG);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, -1, 10, &k, &phi), VIBOPT_EARG);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 0, -1, &k, &phi), VIBOPT_EARG);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 0, NAN, &k, &phi), VIBOPT_EARG);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 0, INFINITY, &k, &phi), VIBOPT_EARG);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 0, 2e7, &k, &phi), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_analysis_errmsg(a), "2e+07 Hz"));
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 0, 0, &k, &phi), VIBOPT_OK);
    assert_rel(k, 100e3, 1e-15, "the static rate at 0 Hz");
    /* a run without the shock analysis has no operating point's tangents */
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_MODES), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 0, 10, &k, &phi), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_analysis_errmsg(a), "shock analysis"));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* An amplitude list's rate is the modes' amplitude's: dynamic_amplitude: {modes: 0.1 mm} is
 * half way between the entries at 0.01 mm and 1 mm in log(amplitude). */
static void mount_rate_should_take_the_modes_amplitude(void **state)
{
    (void)state;
    char text[4096];
    snprintf(text, sizeof text, "%sdynamic_amplitude: {modes: 0.1 mm}\n", small_problem);
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "ampl.problem"), VIBOPT_OK);
    vibopt_analysis *a = analyse(p);
    double k, phi;
    double complex g = 0.5 * 1.6 * (1 + 0.05 * I) + 0.5 * track_g(25);
    assert_int_equal(vibopt_analysis_mount_rate(a, 1, 2, 25, &k, &phi), VIBOPT_OK);
    assert_rel(k, 100e3 * creal(g), 1e-14, "m2.w storage at 0.1 mm");
    assert_rel(phi, carg(g), 1e-14, "m2.w loss angle at 0.1 mm");
    g = 0.5 * 1.6 * (1 + 0.05 * I) + 0.5 * 1.1 * (1 + 0.2 * I);
    assert_int_equal(vibopt_analysis_mount_rate(a, 0, 2, 25, &k, &phi), VIBOPT_OK);
    assert_rel(k, 100e3 * creal(g), 1e-14, "m1.w storage at 0.1 mm");
    assert_rel(phi, carg(g), 1e-14, "m1.w loss angle at 0.1 mm");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* On a curved axis the tangent is the operating point's: the hydromount's w curve of
 * fwd-pendulum.problem, with the one-pole form g = 1 + (r - 1) x / (1 + x), x = i f / fc. */
static void mount_rate_should_take_the_operating_point_tangent(void **state)
{
    (void)state;
    vibopt_problem *p = load_file("../problems/fwd-pendulum.problem");
    vibopt_analysis *a = analyse(p);
    size_t m = find(p, VIBOPT_MOUNTS, "engine-hydromount");
    /* the weight's w deflection of the mount, on the table's segment [-4, 0] mm or [-8, -4] */
    const vibopt_static_mount *sm = &vibopt_static_get(vibopt_analysis_static(a), 0)->mounts[m];
    double d = sm->deflection[2] * 1e3;
    assert_true(d < 0 && d > -8);
    double kt = d > -4 ? 260e3 : (2600.0 - 1040) / 4 * 1e3;
    double t = tan(40 * M_PI / 180), s = t + sqrt(t * t + 1), r = s * s, fc = 11 * s;
    for (double f = 5; f <= 200; f *= 2) {
        double complex x = I * f / fc, g = 1 + (r - 1) * x / (1 + x);
        double k, phi;
        assert_int_equal(vibopt_analysis_mount_rate(a, m, 2, f, &k, &phi), VIBOPT_OK);
        assert_rel(k, kt * creal(g), 1e-12, "k_t Re g");
        assert_rel(phi, carg(g), 1e-12, "arg g");
    }
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(link_should_read_through_the_api_as_the_file_gives_it),
        cmocka_unit_test(amplitude_axes_and_isolation_should_match_closed_forms),
        cmocka_unit_test(mount_rate_should_be_the_mount_model_at_a_frequency),
        cmocka_unit_test(mount_rate_should_take_the_operating_point_tangent),
        cmocka_unit_test(mount_rate_should_take_the_modes_amplitude),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
