/* test_rotational.c: rotational rates of a mount (contract 10.4) against hand-built matrices
 * and closed forms, in the assembly, statics (linear and Newton), modes, harmonics and shocks,
 * and in the optimiser's analytic frequency gradient. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/static.h"
#include "vibopt/modal.h"
#include "vibopt/harmonic.h"
#include "vibopt/shock.h"
#include "vibopt/analysis.h"
#include "vibopt/objective.h"
#include "model/problem_impl.h"

#define PI 3.14159265358979323846

static vibopt_problem *load_text(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "rot.problem");
    if (st != VIBOPT_OK)
        fail_msg("status %d: %s", (int)st, vibopt_errmsg(p));
    return p;
}

static void near(double got, double want, double rtol, double atol, const char *what)
{
    if (!(fabs(got - want) <= atol + rtol * fabs(want)))
        fail_msg("%s: got %.17g, want %.17g", what, got, want);
}

/* Two bodies, a body-to-body bushing with rotational rates at an offset orientation and a
 * body-to-ground one. */
static const char two_bodies[] =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: a, mass: 60, cog: [0.1, 0.05, 0.3], inertia: {Ixx: 4.5, Iyy: 8, Izz: 11}}\n"
    "  - {name: b, mass: 25, cog: [-0.2, 0, -0.1], inertia: {Ixx: 1.3, Iyy: 1.5, Izz: 1.7}}\n"
    "mounts:\n"
    "  - {name: ab, body: a, to: b, position: [0.25, -0.15, 0.12],\n"
    "     orientation: [11.5 deg, -23 deg, 51.6 deg], stiffness: [1.1e5, 2.3e5, 3.7e5],\n"
    "     damping: [120, 250, 410], rotational_stiffness: [1830, 2470 N*m/rad, 3.12 N*m/deg],\n"
    "     rotational_damping: [2.3, 4.1 N*m*s/rad, 6.7]}\n"
    "  - {name: g, body: b, position: [-0.3, 0.2, -0.2], stiffness: [4e5, 5e5, 6e5],\n"
    "     orientation: [0, 17 deg, -8 deg], rotational_stiffness: [950, 0, 1210],\n"
    "     rotational_damping: [0, 1.9, 0]}\n";

/* The same without the rotational rates. */
static vibopt_problem *strip_rotational(const vibopt_problem *p)
{
    vibopt_problem *q = vibopt_problem_copy(p);
    assert_non_null(q);
    for (size_t i = 0; i < q->nmounts; i++) {
        memset(q->mounts[i].kr, 0, sizeof q->mounts[i].kr);
        memset(q->mounts[i].cr, 0, sizeof q->mounts[i].cr);
        q->mounts[i].rotational = 0;
    }
    return q;
}

/* Hand: E_r^T T diag(k) T^T E_r, E_r = [0 I] on the body and [0 -I] on the other end. */
static void hand_rotational(const vibopt_problem *p, int damping, double *A, size_t n)
{
    memset(A, 0, n * n * sizeof *A);
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        const double *k = damping ? mt->cr : mt->kr;
        double T[9], Kp[9];
        vo_rotation(mt->orient, T);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                Kp[3 * a + b] = 0;
                for (int j = 0; j < 3; j++)
                    Kp[3 * a + b] += T[3 * a + j] * k[j] * T[3 * b + j];
            }
        size_t ends[2] = {mt->body, mt->to};
        double sg[2] = {1, -1};
        for (int e1 = 0; e1 < 2; e1++)
            for (int e2 = 0; e2 < 2; e2++) {
                if (ends[e1] == VO_GROUND || ends[e2] == VO_GROUND)
                    continue;
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++)
                        A[(6 * ends[e2] + 3 + (size_t)b) * n + 6 * ends[e1] + 3 + (size_t)a] +=
                            sg[e1] * sg[e2] * Kp[3 * a + b];
            }
    }
}

static void assemble_should_add_hand_built_rotational_rates(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(two_bodies);
    near(p->mounts[0].kr[2], 3.12 * 180 / PI, 1e-15, 0, "N*m/deg read as N*m/rad");
    vibopt_problem *q = strip_rotational(p);
    vibopt_system *s = vibopt_system_create(p), *s0 = vibopt_system_create(q);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_system_run(s0, q), VIBOPT_OK);
    size_t n = s->n;
    double Kr[144], Cr[144], big = 0;
    hand_rotational(p, 0, Kr, n);
    hand_rotational(p, 1, Cr, n);
    for (size_t i = 0; i < n * n; i++)
        big = fmax(big, fabs(s->K[i]));
    for (size_t i = 0; i < n * n; i++) {
        near(s->K[i] - s0->K[i], Kr[i], 0, 1e-14 * big, "K - K(no rotational rates)");
        near(s->C[i] - s0->C[i], Cr[i], 1e-12, 1e-12, "C - C(no rotational rates)");
        near(s->Kh[i], s0->Kh[i], 0, 0, "no loss factor on the rotational rates");
    }
    /* not zero: the test could not pass without them */
    assert_true(fabs(Kr[(6 + 3) * n + 3]) > 100);
    vibopt_system_free(s);
    vibopt_system_free(s0);
    vibopt_problem_free(q);
    vibopt_problem_free(p);
}

/* A 20 kg body held at its COG by translational springs and a bushing with rotational
 * rates only about turned axes: a moment M rotates it by T diag(1/kr) T^T M, and the
 * bushing's moment is -T^T M. With a curve on a translational axis the same (Newton). */
static const char torque_fmt[] =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: block, mass: 20, cog: [0.1, -0.2, 0.05], inertia: {Ixx: 0.7, Iyy: 0.9, Izz: 1.1}}\n"
    "mounts:\n"
    "  - {name: centre, position: [0.1, -0.2, 0.05], stiffness: [2e5, 3e5, 4e5]%s}\n"
    "  - {name: twist, position: [0.1, -0.2, 0.05], stiffness: [0, 0, 1e-9],\n"
    "     orientation: [20 deg, -35 deg, 70 deg], rotational_stiffness: [1500, 2600, 3900]}\n"
    "loads:\n"
    "  - {name: torque, body: block, moment: [120, -75, 48]}\n";

static void check_torque(const char *curve)
{
    char text[2048];
    snprintf(text, sizeof text, torque_fmt, curve);
    vibopt_problem *p = load_text(text);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_static *w = vibopt_static_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_static_run(w, p, s), VIBOPT_OK);
    const vibopt_static_case *c = vibopt_static_get(w, 0);
    const vo_mount *tw = &p->mounts[1];
    double T[9], M[3] = {120, -75, 48}, ml[3], want[3] = {0, 0, 0};
    vo_rotation(tw->orient, T);
    for (int j = 0; j < 3; j++)
        ml[j] = T[0 * 3 + j] * M[0] + T[1 * 3 + j] * M[1] + T[2 * 3 + j] * M[2];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            want[i] += T[3 * i + j] * ml[j] / tw->kr[j];
    /* the twist mount's 1e-9 N/m couples translation and rotation by ~1e-13 rad */
    for (int i = 0; i < 3; i++) {
        near(c->q[3 + (size_t)i], want[i], 1e-9, 1e-15, "rotation = T diag(1/kr) T^T M");
        near(c->q[(size_t)i], 0, 0, 1e-12, "no translation");
        near(c->mounts[1].moment[i], -ml[i], 1e-9, 1e-9, "bushing moment -T^T M");
        near(c->mounts[0].moment[i], 0, 0, 0, "no moment without rotational rates");
    }
    vibopt_static_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void static_torque_should_twist_by_the_rotational_rates_only(void **state)
{
    (void)state;
    check_torque("");
    /* a nonlinear axis: Newton's path through the internal forces */
    check_torque(", curves: {w: [[-0.1, -3.6e4], [0, 0], [0.1, 4.4e4]]}");
}

/* A body on one bushing at its COG, principal axes along the global ones: the rotational
 * modes are sqrt(k_r / I) about each axis, the translational sqrt(k / m). */
static void modes_should_be_sqrt_kr_over_inertia(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(
        "vibopt: 1\n"
        "bodies:\n"
        "  - {name: block, mass: 12.5, cog: [0, 0, 0], inertia: {Ixx: 0.21, Iyy: 0.34, Izz: 0.47}}\n"
        "mounts:\n"
        "  - {name: bush, position: [0, 0, 0], stiffness: [1.9e5, 2.6e5, 3.3e5],\n"
        "     rotational_stiffness: [410, 1230, 2980]}\n");
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_modal *w = vibopt_modal_create(s);
    assert_int_equal(vibopt_modal_run(w, s), VIBOPT_OK);
    const vibopt_modes *md = vibopt_modal_get(w);
    double want[6] = {sqrt(410 / 0.21), sqrt(1230 / 0.34), sqrt(2980 / 0.47),
                      sqrt(1.9e5 / 12.5), sqrt(2.6e5 / 12.5), sqrt(3.3e5 / 12.5)};
    for (int i = 0; i < 6; i++)
        want[i] /= 2 * PI;
    for (int i = 0; i < 6; i++) /* ascending: all six are apart */
        for (int j = i + 1; j < 6; j++)
            if (want[j] < want[i]) {
                double t = want[i];
                want[i] = want[j];
                want[j] = t;
            }
    for (size_t r = 0; r < 6; r++)
        near(md->freq_hz[r], want[r], 1e-10, 0, "f = sqrt(k/I) / 2 pi");
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The same body on a rubber bushing (ratio 1.5): the frequency-consistent modes stiffen
 * the translational rates only; the rotational modes stay sqrt(k_r / I). */
static void dynamic_modes_should_leave_the_rotational_rates_static(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(
        "vibopt: 1\n"
        "bodies:\n"
        "  - {name: block, mass: 12.5, cog: [0, 0, 0], inertia: {Ixx: 0.21, Iyy: 0.34, Izz: 0.47}}\n"
        "mounts:\n"
        "  - {name: bush, position: [0, 0, 0], stiffness: [1.9e5, 2.6e5, 3.3e5],\n"
        "     rotational_stiffness: [410, 1230, 2980], dynamic: {ratio: 1.5, loss_factor: 0.1}}\n");
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *md = vibopt_analysis_modes(a);
    assert_int_equal(md->dynamic, 1);
    double want[6] = {sqrt(410 / 0.21), sqrt(1230 / 0.34), sqrt(2980 / 0.47),
                      sqrt(1.5 * 1.9e5 / 12.5), sqrt(1.5 * 2.6e5 / 12.5),
                      sqrt(1.5 * 3.3e5 / 12.5)};
    for (int i = 0; i < 6; i++) /* already ascending */
        near(md->freq_hz[i], want[i] / (2 * PI), 1e-9, 0, "f at k_t g(f) and k_r");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* A moment sweep about x on that body: rx = M / (kr - w^2 I + i w cr), the single DOF. */
static void harmonic_should_follow_the_torsional_oscillator(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(
        "vibopt: 1\n"
        "bodies:\n"
        "  - {name: block, mass: 12.5, cog: [0, 0, 0], inertia: {Ixx: 0.21, Iyy: 0.34, Izz: 0.47}}\n"
        "mounts:\n"
        "  - {name: bush, position: [0, 0, 0], stiffness: [1.9e5, 2.6e5, 3.3e5],\n"
        "     damping: [50, 50, 50], rotational_stiffness: [410, 1230, 2980],\n"
        "     rotational_damping: [0.83, 1.1, 1.7]}\n"
        "harmonics:\n"
        "  - {name: roll, body: block, moment: [7.5, 0, 0], range: [2 Hz, 40 Hz], points: 25}\n");
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    for (size_t i = 0; i < r->npoints; i++) {
        double om = 2 * PI * r->freq_hz[i];
        double complex z = 410 - om * om * 0.21 + I * om * 0.83;
        near(r->amplitude[i * r->n + 3], 7.5 / cabs(z), 1e-9, 0, "|rx| of the oscillator");
        near(r->amplitude[i * r->n + 4], 0, 0, 1e-15, "no ry");
    }
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* A chain of four bodies tied by bushings with rotational rates (24 DOFs: the harmonic's
 * modal superposition): X against a direct complex solve of K - w^2 M + i w C built from
 * the hand-built rotational parts added to the system without them. */
static const char chain[] =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: b0, mass: 30, cog: [0, 0, 0], inertia: {Ixx: 1.1, Iyy: 1.4, Izz: 1.9}}\n"
    "  - {name: b1, mass: 20, cog: [0.5, 0.1, 0], inertia: {Ixx: 0.8, Iyy: 1.2, Izz: 1.3}}\n"
    "  - {name: b2, mass: 25, cog: [1.0, -0.1, 0.1], inertia: {Ixx: 0.9, Iyy: 1.0, Izz: 1.5}}\n"
    "  - {name: b3, mass: 15, cog: [1.5, 0, -0.1], inertia: {Ixx: 0.5, Iyy: 0.7, Izz: 0.9}}\n"
    "mounts:\n"
    "  - {name: g0, body: b0, position: [0, 0.2, -0.1], stiffness: [2e5, 2e5, 3e5],\n"
    "     rotational_stiffness: [800, 900, 700], rotational_damping: [1, 1.5, 2]}\n"
    "  - {name: g3, body: b3, position: [1.6, 0, -0.2], stiffness: [1e5, 1.5e5, 2e5],\n"
    "     damping: [50, 60, 70], rotational_stiffness: [300, 350, 400]}\n"
    "  - {name: c01, body: b0, to: b1, position: [0.25, 0, 0], stiffness: [3e5, 2e5, 2e5],\n"
    "     orientation: [10 deg, 20 deg, 30 deg], rotational_stiffness: [1200, 800, 600],\n"
    "     rotational_damping: [0.9, 0.7, 0.5]}\n"
    "  - {name: c12, body: b1, to: b2, position: [0.75, 0, 0.05], stiffness: [2.5e5, 2e5, 1.5e5],\n"
    "     damping: [40, 40, 40], rotational_stiffness: [500, 1500, 900]}\n"
    "  - {name: c23, body: b2, to: b3, position: [1.25, -0.05, 0], stiffness: [2e5, 2e5, 2e5],\n"
    "     orientation: [0, -15 deg, 40 deg], rotational_stiffness: [700, 400, 1100],\n"
    "     rotational_damping: [1.2, 0.4, 0.8]}\n"
    "harmonics:\n"
    "  - {name: shake, body: b1, force: [30, 10, 50], moment: [4, -3, 2], range: [3 Hz, 60 Hz],\n"
    "     points: 30}\n";

/* Solve A X = F (n x n complex, column-major; A overwritten) by Gaussian elimination. */
static void csolve(double complex *A, double complex *F, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        size_t pv = k;
        for (size_t i = k + 1; i < n; i++)
            if (cabs(A[k * n + i]) > cabs(A[k * n + pv]))
                pv = i;
        for (size_t j = 0; j < n; j++) {
            double complex t = A[j * n + k];
            A[j * n + k] = A[j * n + pv];
            A[j * n + pv] = t;
        }
        double complex t = F[k];
        F[k] = F[pv];
        F[pv] = t;
        for (size_t i = k + 1; i < n; i++) {
            double complex f = A[k * n + i] / A[k * n + k];
            for (size_t j = k; j < n; j++)
                A[j * n + i] -= f * A[j * n + k];
            F[i] -= f * F[k];
        }
    }
    for (size_t k = n; k-- > 0;) {
        for (size_t j = k + 1; j < n; j++)
            F[k] -= A[j * n + k] * F[j];
        F[k] /= A[k * n + k];
    }
}

static void harmonic_modal_path_should_see_the_rotational_rates(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(chain);
    vibopt_problem *q = strip_rotational(p);
    vibopt_system *s = vibopt_system_create(p), *s0 = vibopt_system_create(q);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_system_run(s0, q), VIBOPT_OK);
    size_t n = s->n;
    assert_true(n > 12); /* above harmonic.c's SMALL_N: the modal superposition */
    double *Kr = malloc(n * n * sizeof *Kr), *Cr = malloc(n * n * sizeof *Cr);
    double complex *A = malloc(n * n * sizeof *A), *F = malloc(n * sizeof *F);
    hand_rotational(p, 0, Kr, n);
    hand_rotational(p, 1, Cr, n);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    const double f0[6] = {30, 10, 50, 4, -3, 2};
    for (size_t i = 0; i < r->npoints; i++) {
        double om = 2 * PI * r->freq_hz[i];
        for (size_t e = 0; e < n * n; e++)
            A[e] = s0->K[e] + Kr[e] - om * om * s0->M[e] + I * om * (s0->C[e] + Cr[e]);
        for (size_t k = 0; k < n; k++)
            F[k] = k >= 6 && k < 12 ? f0[k - 6] : 0;
        csolve(A, F, n);
        double big = 0;
        for (size_t k = 0; k < n; k++)
            big = fmax(big, cabs(F[k]));
        for (size_t k = 0; k < n; k++)
            near(r->amplitude[i * n + k], cabs(F[k]), 1e-7, 1e-9 * big, "|X| against Z^-1 F");
    }
    free(Kr);
    free(Cr);
    free(A);
    free(F);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_system_free(s0);
    vibopt_problem_free(q);
    vibopt_problem_free(p);
}

/* A base shock along x on a body whose bushings sit below its COG: the pitch the rotational
 * rates resist, by the exact modal path and by CVODE (a curve that is a straight line makes
 * the mount "nonlinear"), the two agreeing; without the rotational rates the pitch differs. */
static const char shock_fmt[] =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: box, mass: 40, cog: [0, 0, 0.15], inertia: {Ixx: 1.2, Iyy: 1.6, Izz: 2.1}}\n"
    "mounts:\n"
    "  - {name: front, position: [0.2, 0, 0], stiffness: [8e4, 8e4, 1.2e5], damping: [60, 60, 90],\n"
    "     rotational_stiffness: [%s], rotational_damping: [1.5, 2.5, 1.5]%s}\n"
    "  - {name: rear, position: [-0.2, 0.05, 0], stiffness: [8e4, 8e4, 1.2e5], damping: [60, 60, 90],\n"
    "     orientation: [0, 0, 25 deg], rotational_stiffness: [%s]}\n"
    "  - {name: side, position: [0, 0.3, 0], stiffness: [5e4, 5e4, 6e4], damping: [30, 30, 40]}\n"
    "shocks:\n"
    "  - {name: kick, pulse: half-sine, peak: 8 g, duration: 8 ms, direction: [1, 0, 0.3]}\n";

static double shock_pitch(const char *kr, const char *curve, int *integrated)
{
    char text[2048];
    snprintf(text, sizeof text, shock_fmt, kr, curve, kr);
    vibopt_problem *p = load_text(text);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_shock *w = vibopt_shock_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_OK);
    if (vibopt_shock_run(w, p, 0) != VIBOPT_OK)
        fail_msg("%s", vibopt_shock_errmsg(w));
    const vibopt_shock_result *r = vibopt_shock_get(w, 0);
    double pitch = r->bodies[0].peak_rotation[1];
    *integrated = r->integrated;
    vibopt_shock_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
    return pitch;
}

static void shock_paths_should_agree_with_rotational_rates(void **state)
{
    (void)state;
    int lin, nl, none;
    double a = shock_pitch("2500, 4200, 1800", "", &lin);
    double b = shock_pitch("2500, 4200, 1800", ", curves: {u: [[-1, -8e4], [0, 0], [1, 8e4]]}",
                           &nl);
    double c = shock_pitch("0, 0, 0", "", &none);
    assert_int_equal(lin, 0);
    assert_int_equal(nl, 1);
    near(b, a, 1e-5, 0, "CVODE's pitch against the exact modal one");
    if (!(fabs(c - a) > 0.05 * a))
        fail_msg("the rotational rates change the pitch: %g with, %g without", a, c);
}

/* A catalogue part's rotational rates (contract 10.4, 10.8 of part three): a mount naming
 * the part takes them, unless it gives its own; the optimiser's choice of the part gives
 * them too (vo_mount_take_part). The block's modes are then sqrt(k_r / I). */
/* The frequency constraint's analytic rows (phi^T dK/dx phi) against central differences
 * of the constraint for an orientation variable of a mount whose rotational rates dominate
 * the pitch and roll: Kr turns with the mount. (Before: the mode energy left the rotational
 * springs out, the highest mode's row had the wrong sign.) */
static void frequency_gradient_should_turn_the_rotational_rates(void **state)
{
    (void)state;
    const char *text =
        "vibopt: 1\nunits: {length: mm, stiffness: N/mm}\nbodies:\n  - {name: b, mass: 100 kg, "
        "cog: [0, 0, 0], inertia: {Ixx: 1, Iyy: 1.4, Izz: 1.8}}\nmounts:\n"
        "  - {name: m0, position: [100, 100, -30], stiffness: [100, 150, 200], orientation: "
        "[10 deg, 20 deg, 5 deg], rotational_stiffness: [3000, 500, 8000]}\n"
        "  - {name: m1, position: [-100, 100, -30], stiffness: [100, 150, 200]}\n"
        "  - {name: m2, position: [100, -120, -30], stiffness: [100, 150, 200]}\n"
        "  - {name: m3, position: [-100, -120, -30], stiffness: [100, 150, 200]}\n"
        "design:\n  variables:\n    - {name: ob, mounts: [m0], param: orientation.b, min: -40 deg, "
        "max: 40 deg}\n  objective:\n    decoupling: {weight: 1}\n  constraints:\n"
        "    frequency: {min: 20 Hz, max: 200 Hz}\n";
    vibopt_problem *p = load_text(text);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_ng(o), 2);
    double x = 0.349, h = 1e-6, gp[2], gm[2], dg[2];
    assert_int_equal(vibopt_objective_run(o, (double[]){x + h}), VIBOPT_OK);
    memcpy(gp, vibopt_objective_get(o)->g, sizeof gp);
    assert_int_equal(vibopt_objective_run(o, (double[]){x - h}), VIBOPT_OK);
    memcpy(gm, vibopt_objective_get(o)->g, sizeof gm);
    assert_int_equal(vibopt_objective_gradient(o, &x, NULL, NULL, dg), VIBOPT_OK);
    for (int i = 0; i < 2; i++)
        near(dg[i], (gp[i] - gm[i]) / (2 * h), 1e-5, 1e-9, "d(frequency constraint)/d(b)");
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void catalogue_part_should_bring_its_rotational_rates(void **state)
{
    (void)state;
    static const char text[] =
        "vibopt: 1\n"
        "bodies:\n"
        "  - {name: block, mass: 12.5, cog: [0, 0, 0], inertia: {Ixx: 0.21, Iyy: 0.34, Izz: 0.47}}\n"
        "mounts:\n"
        "  - {name: bush, position: [0, 0, 0], part: R1}\n"
        "  - {name: own, position: [0.1, 0, 0], part: R1, rotational_stiffness: [7, 8, 9]}\n"
        "  - {name: plain, position: [0, 0.1, 0], stiffness: [1e5, 1e5, 1e5]}\n"
        "design:\n"
        "  variables:\n"
        "    - {name: x, mounts: [plain], param: position.x, min: -0.1, max: 0.1}\n"
        "  catalogue:\n"
        "    - {part: R1, stiffness: [1.9e5, 2.6e5, 3.3e5], rotational_stiffness: [410, 1230, 2980],\n"
        "       rotational_damping: [0.5, 0.25, 0.125]}\n"
        "  objective: {decoupling: {weight: 1}}\n";
    vibopt_problem *p = load_text(text);
    const vo_mount *m = &p->mounts[0];
    assert_true(m->rotational);
    near(m->kr[0], 410, 0, 0, "kr from the part");
    near(m->kr[2], 2980, 0, 0, "kr from the part");
    near(m->cr[1], 0.25, 0, 0, "cr from the part");
    near(p->mounts[1].kr[0], 7, 0, 0, "a mount's own kr wins");
    near(p->mounts[1].cr[0], 0, 0, 0, "... with its own (absent) damping");
    vo_mount plain = p->mounts[2];
    assert_false(plain.rotational);
    vo_mount_take_part(&plain, &p->design.parts[0]);
    assert_true(plain.rotational);
    near(plain.kr[1], 1230, 0, 0, "the optimiser's choice of the part");
    near(plain.cr[2], 0.125, 0, 0, "the optimiser's choice of the part");
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(assemble_should_add_hand_built_rotational_rates),
        cmocka_unit_test(static_torque_should_twist_by_the_rotational_rates_only),
        cmocka_unit_test(modes_should_be_sqrt_kr_over_inertia),
        cmocka_unit_test(catalogue_part_should_bring_its_rotational_rates),
        cmocka_unit_test(dynamic_modes_should_leave_the_rotational_rates_static),
        cmocka_unit_test(harmonic_should_follow_the_torsional_oscillator),
        cmocka_unit_test(harmonic_modal_path_should_see_the_rotational_rates),
        cmocka_unit_test(shock_paths_should_agree_with_rotational_rates),
        cmocka_unit_test(frequency_gradient_should_turn_the_rotational_rates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
