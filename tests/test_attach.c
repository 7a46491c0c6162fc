/* test_attach.c: attachment compliance (contract 10.6): the series pair against closed
 * forms and independent solves written here: the series SDOF's mode and static deflection
 * (and the pair's split), isolation_db with dynamic forms on both sides, a harmonic response
 * against a complex SDOF (also with an amplitude-dependent axis in series), a curved mount
 * in series against a scalar root, a shock against an RK4 on the linear series pair; shocks
 * on pairs with damping or dynamic rates (the node between mount and attachment a state)
 * against RK4s of the 3-state system and the rigid-attachment limit; a catalogue part's
 * attachment (modes, the optimiser's design). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/analysis.h"
#include "vibopt/assemble.h"
#include "vibopt/harmonic.h"
#include "vibopt/modal.h"
#include "vibopt/objective.h"
#include "vibopt/optimize.h"
#include "vibopt/shock.h"
#include "vibopt/static.h"
#include "solve/assemble_impl.h"
#include "solve/harmonic_impl.h"
#include <lapacke.h>
#include "model/problem_impl.h"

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

/* Four equal mounts in the COG's plane, at the corners of a square: the vertical bounce
 * (z) is a decoupled SDOF of mass M on 4 series pairs. MOUNT is the rest of each mount. */
#define MASS 100.0
static const char *four_mounts(char *buf, size_t len, const char *mount, const char *extra)
{
    static const char *const pos[4] = {"[100, 100, 0]", "[-100, 100, 0]", "[100, -100, 0]",
                                       "[-100, -100, 0]"};
    int w = snprintf(buf, len, "vibopt: 1\nunits: {length: mm, stiffness: N/mm, damping: "
                               "N*s/mm}\nbodies:\n  - {name: b, mass: 100 kg, cog: [0, 0, 0], "
                               "inertia: {Ixx: 10, Iyy: 10, Izz: 10}}\nmounts:\n");
    for (int i = 0; i < 4; i++)
        w += snprintf(buf + w, len - (size_t)w, "  - {name: m%d, position: %s, %s}\n", i,
                      pos[i], mount);
    snprintf(buf + w, len - (size_t)w, "loads:\n  - {name: weight, gravity: true}\n%s", extra);
    return buf;
}

static vibopt_problem *load(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "attach.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    return p;
}

static vibopt_analysis *analyse(const vibopt_problem *p)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    vibopt_status st = vibopt_analysis_run(a, p);
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_analysis_errmsg(a));
    assert_int_equal(st, VIBOPT_OK);
    return a;
}

/* the mode whose shape is mostly z (DOF 2) */
static double bounce_hz(const vibopt_modes *m)
{
    for (size_t r = 0; r < m->n; r++)
        if (m->dominant[r] == 2)
            return m->freq_hz[r];
    fail();
    return 0;
}

static void series_sdof_should_have_the_series_rate_mode_and_static_deflection(void **state)
{
    (void)state;
    char buf[4096];
    const double km = 100e3, kb = 400e3, ke = km * kb / (km + kb);
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "attachment: {stiffness: [400, 400, 400]}", ""));
    vibopt_analysis *a = analyse(p);
    assert_rel(bounce_hz(vibopt_analysis_modes(a)), sqrt(4 * ke / MASS) / (2 * M_PI), 1e-10,
               "bounce = sqrt(4 k_eff / m) / 2 pi");
    const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), 0);
    double F = MASS * 9.80665 / 4;
    assert_rel(c->mounts[0].deflection[2], -F / ke, 1e-12, "pair deflection m g / (4 k_eff)");
    assert_rel(c->mounts[0].force[2], F, 1e-12, "pair force m g / 4");
    assert_rel(c->mounts[0].tangent_stiffness[2], ke, 1e-12, "pair tangent");
    double dm, f = vo_attach_force(&p->mounts[0], 2, -F / ke, NULL, &dm);
    assert_rel(dm, -F / km, 1e-12, "the mount's share d_m = F / k_m");
    assert_rel(-F / ke - dm, -F / kb, 1e-12, "the attachment's share d_b = F / k_b");
    assert_rel(f, -F, 1e-12, "force of the split");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* independent of model/: the hydro one-pole and a two-row table, as the contract writes them */
static double complex hydro_g(double fp, double phi, double f)
{
    double t = tan(phi), s = t + sqrt(t * t + 1), r = s * s, fc = fp * s;
    double complex x = I * f / fc;
    return 1 + (r - 1) * x / (1 + x);
}

static double complex table_g(double f)
{
    double x = f <= 5 ? 0 : f >= 50 ? 1 : (f - 5) / 45;
    double ratio = 1.1 + x * (1.5 - 1.1), eta = 0.02 + x * (0.08 - 0.02);
    return ratio * (1 + I * eta);
}

#define DYN_MOUNT "stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2], " \
                  "dynamic: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 35 deg}}, " \
                  "attachment: {stiffness: [400, 400, 400], damping: [0.5, 0.5, 0.5], " \
                  "dynamic: {table: [[5 Hz, 1.1, 0.02], [50 Hz, 1.5, 0.08]]}}"

static double complex zm_of(double f)
{
    return 100e3 * hydro_g(11, 35 * M_PI / 180, f) + I * 2 * M_PI * f * 200;
}

static double complex zb_of(double f)
{
    return 400e3 * table_g(f) + I * 2 * M_PI * f * 500;
}

static void isolation_db_should_be_20_log10_of_one_plus_kb_over_km(void **state)
{
    (void)state;
    char buf[4096];
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, DYN_MOUNT, ""));
    const double fs[5] = {0.5, 5, 11.3, 27.4, 80};
    for (int i = 0; i < 5; i++)
        for (int a = 0; a < 3; a++)
            assert_rel(vo_attach_isolation_db(&p->mounts[1], a, fs[i]),
                       20 * log10(cabs(1 + zb_of(fs[i]) / zm_of(fs[i]))), 1e-12,
                       "isolation_db");
    vibopt_problem_free(p);
}

/* the bounce SDOF's complex response to a vertical force F0: X = F0 / (4 z_eff - w^2 M) */
static void harmonic_should_match_a_complex_sdof(void **state)
{
    (void)state;
    char buf[4096];
    const char *h = "harmonics:\n  - {name: h, body: b, force: [0, 0, 100 N], range: [1 Hz, "
                    "60 Hz], points: 57}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, DYN_MOUNT, h));
    vibopt_analysis *a = analyse(p);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    assert_non_null(r->isolation_db);
    double lo = INFINITY;
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], om = 2 * M_PI * f;
        double complex zm = zm_of(f), zb = zb_of(f), ze = zm * zb / (zm + zb);
        double complex X = 100 / (4 * ze - om * om * MASS);
        assert_rel(r->amplitude[i * 6 + 2], cabs(X), 1e-9, "z amplitude");
        assert_rel(r->force[(i * 4 + 0) * 3 + 2], cabs(ze * X), 1e-9, "pair force");
        double iso = 20 * log10(cabs(1 + zb / zm));
        assert_rel(r->isolation_db[(i * 4 + 3) * 3 + 2], iso, 1e-12, "isolation_db at a point");
        lo = fmin(lo, iso);
    }
    assert_rel(vo_attach_isolation_min(r->isolation_db, r->npoints, 4, 3, 2), lo, 1e-15,
               "isolation_db minimum");
    size_t counts[3];   /* the side-by-side lanes took points, where the processor has them */
    vo_harmonic_lane_counts(vibopt_analysis_harmonic(a), counts);
    if (vo_harmonic_lanes_here() > 1)
        assert_true(counts[1] + counts[2] > 0);
    /* every point alone gives the lanes' numbers bit for bit */
    vibopt_harmonic *one = vibopt_harmonic_create(p);
    vo_harmonic_set_lanes(one, 1);
    assert_int_equal(vo_harmonic_run_nat(one, p, vibopt_analysis_system(a), 0,
                                         vibopt_analysis_modes(a)->freq_hz), VIBOPT_OK);
    const vibopt_harmonic_result *r1 = vibopt_harmonic_get(one, 0);
    assert_int_equal(r1->npoints, r->npoints);
    assert_memory_equal(r1->freq_hz, r->freq_hz, r->npoints * sizeof(double));
    assert_memory_equal(r1->amplitude, r->amplitude, r->npoints * 6 * sizeof(double));
    assert_memory_equal(r1->force, r->force, r->npoints * 12 * sizeof(double));
    vibopt_harmonic_free(one);
    /* the frequency-consistent bounce: f = sqrt(4 Re(series of k g(f) and kb gb(f)) / M) / 2 pi */
    double fb = bounce_hz(vibopt_analysis_modes(a));
    double complex gm = 100e3 * hydro_g(11, 35 * M_PI / 180, fb), gb = 400e3 * table_g(fb);
    assert_rel(fb, sqrt(4 * creal(gm * gb / (gm + gb)) / MASS) / (2 * M_PI), 1e-9,
               "frequency-consistent bounce of the series pair");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* An amplitude-dependent w (contract 10.2) in series with an attachment: entries at 0.01 mm
 * and 1 mm, Re g and Im g linear in log(amplitude) between them, the ends held; the mount's
 * damping and the attachment's in the pair. */
#define AMPL_MOUNT "stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2], dynamic: {w: " \
                   "{amplitudes: [{amplitude: 0.01 mm, ratio: 1.6, loss_factor: 0.05}, " \
                   "{amplitude: 1 mm, ratio: 1.1, loss_factor: 0.2}]}}, attachment: " \
                   "{stiffness: [400, 400, 400], damping: [0.5, 0.5, 0.5]}"

static double complex ampl_zm(double f, double A)
{
    double lo = log(0.01e-3), hi = log(1e-3), u = fmin(fmax(log(A), lo), hi);
    double t = (u - lo) / (hi - lo);
    double complex g = (1 - t) * 1.6 * (1 + 0.05 * I) + t * 1.1 * (1 + 0.2 * I);
    return 100e3 * g + I * 2 * M_PI * f * 200;
}

/* The bounce SDOF on four such pairs: at every grid point the solver's converged amplitude
 * A of w is a fixed point of the series SDOF written here, |F0 / (4 z_eff(A) - w^2 M)| = A,
 * with z_eff(A) = z_m(A) z_b / (z_m(A) + z_b); its force and isolation_db are the pair's at A.
 * (Before: the fixed point took the mount's k g(f, A) alone, the attachment left out, and
 * isolation_db the first entry's rate.) */
static void amplitude_axis_in_series_should_match_a_series_fixed_point(void **state)
{
    (void)state;
    char buf[4096];
    const char *h = "harmonics:\n  - {name: h, body: b, force: [0, 0, 200 N], range: [2 Hz, "
                    "30 Hz], points: 29}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, AMPL_MOUNT, h));
    vibopt_analysis *a = analyse(p);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    assert_non_null(r->isolation_db);
    int inside = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        /* the rate at the mount's own amplitude A, its share of the pair's |X| */
        double f = r->freq_hz[i], om = 2 * M_PI * f, A = r->own_deflection[(i * 4 + 0) * 3 + 2];
        double complex zm = ampl_zm(f, A), zb = 400e3 + I * 2 * M_PI * f * 500;
        double complex ze = zm * zb / (zm + zb), X = 200 / (4 * ze - om * om * MASS);
        assert_rel(A, cabs(X * zb / (zm + zb)), 1e-7, "the converged amplitude is the series SDOF's");
        assert_rel(r->deflection[(i * 4 + 0) * 3 + 2], cabs(X), 1e-7, "pair deflection");
        assert_rel(r->amplitude[i * 6 + 2], cabs(X), 1e-7, "z amplitude");
        assert_rel(r->force[(i * 4 + 1) * 3 + 2], cabs(ze * X), 1e-7, "pair force");
        assert_rel(r->isolation_db[(i * 4 + 2) * 3 + 2], 20 * log10(cabs(1 + zb / zm)), 1e-7,
                   "isolation_db at the converged amplitude");
        inside += A > 0.02e-3 && A < 0.9e-3;   /* between the entries: the rate moved */
    }
    assert_true(inside > 5);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* the snubber law of the contract, inverted by bisection: f(d) = F */
static double snub(double d)
{
    const double k = 100e3, lo = -2e-3, hi = 2e-3, rate = 900e3;
    return k * d + rate * fmax(0, d - hi) + rate * fmin(0, d - lo);
}

static void curved_mount_in_series_should_match_a_scalar_solve(void **state)
{
    (void)state;
    char buf[4096];
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "curves: {w: {snubber: {gap: [-2, 2], rate: 900}}}, "
                                         "attachment: {stiffness: [400, 400, 400]}", ""));
    /* a heavier body: 3 g on it takes every mount into its snubber */
    p->bodies[0].mass = 300;
    vibopt_analysis *a = analyse(p);
    const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), 0);
    double F = -300 * 9.80665 / 4, x0 = -1, x1 = 0;   /* the mount's force -F at d_m */
    for (int it = 0; it < 200; it++) {
        double x = 0.5 * (x0 + x1);
        if (snub(x) < F)
            x0 = x;
        else
            x1 = x;
    }
    double dm = 0.5 * (x0 + x1), d = dm + F / 400e3;
    assert_true(dm < -2e-3);   /* in the snubber */
    assert_rel(c->mounts[2].deflection[2], d, 1e-9, "pair deflection");
    assert_rel(c->mounts[2].force[2], -F, 1e-9, "pair force");
    double t = 1000e3, kb = 400e3;
    assert_rel(c->mounts[2].tangent_stiffness[2], t * kb / (t + kb), 1e-12, "series tangent");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* the vertical force of one series pair of a snubber mount (k, gap g, rate) and kb at the
 * pair's deflection d, in closed form: inside the gap F = k kb / (k + kb) d, beyond it the
 * mount's deflection x solves k x + rate (x - g) = kb (d - x) (and the mirror image) */
static double pair_force(double d)
{
    const double k = 100e3, kb = 400e3, g = 2e-3, rate = 900e3;
    double knee = g * (k + kb) / kb;
    if (fabs(d) <= knee)
        return k * kb / (k + kb) * d;
    double s = d > 0 ? 1 : -1, x = (kb * fabs(d) + rate * g) / (k + rate + kb);
    return s * kb * (fabs(d) - x);
}

/* z'' = -(4 / M) F(z) - a(t) (base input, z relative to the ground), from rest; the
 * half-sine pulse a(t) = A sin(pi t / T) for t < T; F a series pair's force at z */
static double rk4_peak_of(double (*F)(double), double A, double T, double t_end)
{
    const size_t N = 400000;
    double h = t_end / (double)N, z = 0, v = 0, peak = 0;
    for (size_t i = 0; i < N; i++) {
        double t = (double)i * h;
#define ACC(tt, zz) (-4 / MASS * F(zz) - ((tt) < T ? A * sin(M_PI * (tt) / T) : 0))
        double k1z = v, k1v = ACC(t, z);
        double k2z = v + 0.5 * h * k1v, k2v = ACC(t + 0.5 * h, z + 0.5 * h * k1z);
        double k3z = v + 0.5 * h * k2v, k3v = ACC(t + 0.5 * h, z + 0.5 * h * k2z);
        double k4z = v + h * k3v, k4v = ACC(t + h, z + h * k3z);
#undef ACC
        z += h / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        peak = fmax(peak, fabs(z));
    }
    return peak;
}

/* the linear series pair's force: 100 and 400 N/mm in series */
static double linear_pair(double d) { return 80e3 * d; }

static void shock_should_match_an_rk4_on_the_linear_series_pair(void **state)
{
    (void)state;
    char buf[4096];
    const char *s = "shocks:\n  - {name: bump, pulse: half-sine, peak: 5 g, duration: 12 ms, "
                    "direction: z, input: base, t_end: 0.3 s}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "attachment: {stiffness: [400, 400, 400]}", s));
    vibopt_analysis *a = analyse(p);
    const vibopt_shock_result *r = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    double ke = 80e3, peak = rk4_peak_of(linear_pair, 5 * 9.80665, 0.012, 0.3);
    assert_rel(r->mounts[0].peak_deflection[2], peak, 1e-3, "peak pair deflection vs RK4");
    assert_rel(r->mounts[0].peak_force[2], ke * peak, 1e-3, "peak pair force k_eff d");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* A damped mount on a near-rigid attachment (kb = 1e8 km) integrates with its node as a
 * state and gives the shock of the same mount without attachment (the exact modal path): the
 * pair's compliance shifts the peaks by about km / kb. */
static void damped_pair_on_a_rigid_attachment_should_match_the_mount_alone(void **state)
{
    (void)state;
    char buf[4096];
    const char *s = "shocks:\n  - {name: bump, pulse: half-sine, peak: 5 g, duration: 12 ms, "
                    "direction: z, input: base, t_end: 0.3 s}\n";
    const char *mount = "stiffness: [100, 100, 100], damping: [0.3, 0.3, 0.3]";
    char rigid[256];
    snprintf(rigid, sizeof rigid, "%s, attachment: {stiffness: [1e10, 1e10, 1e10]}", mount);
    vibopt_problem *p0 = load(four_mounts(buf, sizeof buf, mount, s));
    vibopt_problem *p1 = load(four_mounts(buf, sizeof buf, rigid, s));
    vibopt_analysis *a0 = analyse(p0), *a1 = analyse(p1);
    const vibopt_shock_result *r0 = vibopt_shock_get(vibopt_analysis_shock(a0), 0);
    const vibopt_shock_result *r1 = vibopt_shock_get(vibopt_analysis_shock(a1), 0);
    assert_int_equal(r0->integrated, 0);
    assert_int_equal(r1->integrated, 1);   /* the node is a state */
    const vibopt_shock_mount_peak *m0 = &r0->mounts[0], *m1 = &r1->mounts[0];
    assert_rel(m1->max_deflection[2], m0->max_deflection[2], 1e-6, "largest deflection");
    assert_rel(m1->min_deflection[2], m0->min_deflection[2], 1e-6, "most negative deflection");
    assert_rel(m1->time_of_max[2], m0->time_of_max[2], 1e-6, "time of the largest");
    assert_rel(m1->peak_force[2], m0->peak_force[2], 1e-6, "peak force");
    assert_rel(r1->bodies[0].peak_translation[2], r0->bodies[0].peak_translation[2], 1e-6,
               "body's peak z");
    vibopt_analysis_free(a0);
    vibopt_analysis_free(a1);
    vibopt_problem_free(p0);
    vibopt_problem_free(p1);
}

/* The bounce of the four damped series pairs written here as a 3-state system: z the pair's
 * deflection (the body relative to the base), v = z', x the mount's own deflection (the
 * node), per pair (cm + cb) x' = kb (z - x) + cb v - km x, the pair's force f = km x + cm x',
 * M v' = -4 f - M a(t). Classical RK4 at h = 1 us (the node's time constant
 * (cm + cb) / (km + kb) is about 1 ms); out: z at the times ts and the extremes of z. */
typedef struct pair {
    double km, kb, cm, cb;
} pair;
#define PAIR_KM 100e3
#define PAIR_KB 400e3
static void pair_rk4_rhs(const pair *P, double t, const double y[3], double A, double T,
                         double dy[3])
{
    double c = P->cm + P->cb;
    double xd = (P->kb * (y[0] - y[2]) + P->cb * y[1] - P->km * y[2]) / c;
    double f = P->km * y[2] + P->cm * xd;
    dy[0] = y[1];
    dy[1] = -4 * f / MASS - (t < T ? A * sin(M_PI * t / T) : 0);
    dy[2] = xd;
}

static void pair_rk4(const pair *P, double A, double T, double t_end, const double *ts,
                     size_t nt, double *zs, double *zmax, double *zmin)
{
    const size_t N = 300000;
    double h = t_end / (double)N, y[3] = {0, 0, 0}, k[4][3], yt[3];
    size_t it = 0;
    *zmax = *zmin = 0;
    for (size_t i = 0; i < N; i++) {
        double t = (double)i * h;
        while (it < nt && fabs(ts[it] - t) < 0.5 * h)
            zs[it++] = y[0];
        pair_rk4_rhs(P, t, y, A, T, k[0]);
        for (int j = 0; j < 3; j++)
            yt[j] = y[j] + 0.5 * h * k[0][j];
        pair_rk4_rhs(P, t + 0.5 * h, yt, A, T, k[1]);
        for (int j = 0; j < 3; j++)
            yt[j] = y[j] + 0.5 * h * k[1][j];
        pair_rk4_rhs(P, t + 0.5 * h, yt, A, T, k[2]);
        for (int j = 0; j < 3; j++)
            yt[j] = y[j] + h * k[2][j];
        pair_rk4_rhs(P, t + h, yt, A, T, k[3]);
        for (int j = 0; j < 3; j++)
            y[j] += h / 6 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
        *zmax = fmax(*zmax, y[0]);
        *zmin = fmin(*zmin, y[0]);
    }
}

/* the bounce shock of the four mounts MOUNT against pair_rk4 of P: the pair's extremes, and
 * z at four times, to 1e-6 */
static void compare_pair_shock(const char *mount, const pair *P)
{
    char buf[4096];
    const char *s = "shocks:\n  - {name: bump, pulse: half-sine, peak: 5 g, duration: 12 ms, "
                    "direction: z, input: base, t_end: 0.3 s, step: 1 ms}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, mount, s));
    vibopt_analysis *a = analyse(p);
    const vibopt_shock *w = vibopt_analysis_shock(a);
    const vibopt_shock_result *r = vibopt_shock_get(w, 0);
    assert_int_equal(r->integrated, 1);
    const double ts[4] = {0.01, 0.03, 0.08, 0.2};
    double zs[4], zmax, zmin;
    pair_rk4(P, 5 * 9.80665, 0.012, 0.3, ts, 4, zs, &zmax, &zmin);
    assert_true(zmin < -1e-3 && zmax > 1e-4);   /* it swings both ways */
    assert_rel(r->mounts[0].max_deflection[2], zmax, 1e-6, "largest pair deflection vs RK4");
    assert_rel(r->mounts[0].min_deflection[2], zmin, 1e-6, "most negative vs RK4");
    for (int i = 0; i < 4; i++) {
        double q[6], d[12];
        assert_int_equal(vibopt_shock_response(w, 0, ts[i], q, d), VIBOPT_OK);
        double err = fabs(d[2] - zs[i]) / -zmin;
        if (!(err <= 1e-6)) {
            print_error("z(%g s): got %.12g want %.12g\n", ts[i], d[2], zs[i]);
            fail();
        }
    }
    /* the force of the outputs: the pair's elastic law (dashpots left out), here linear */
    double ke = P->km * P->kb / (P->km + P->kb);
    assert_rel(r->mounts[0].peak_force[2], ke * -zmin, 1e-6, "peak force k_e |d|");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void damped_series_pair_shock_should_match_an_rk4_with_the_node_as_a_state(void **state)
{
    (void)state;
    const pair P = {PAIR_KM, PAIR_KB, 300, 200};
    compare_pair_shock("stiffness: [100, 100, 100], damping: [0.3, 0.3, 0.3], attachment: "
                       "{stiffness: [400, 400, 400], damping: [0.2, 0.2, 0.2]}", &P);
}

/* The shock rule on a dynamic mount in series (contract part three, 6.4): the mount at
 * k Re g(f1) = 1.3 k with the viscous Im g(f1) k / (2 pi f1) = 0.13 k / (2 pi f1), the
 * attachment at its own storage rate kb Re gb(f1) = 1.1 kb with 0.055 kb / (2 pi f1), f1
 * the lowest frequency-consistent mode: the rocking of the square block,
 * I w^2 = 4 ke' (100 mm)^2 with ke' the modes' storage rate of the pair, the real part of the
 * series of 1.3 k (1 + 0.1 i) and 1.1 kb (1 + 0.05 i) (contract 10.6). */
static void dynamic_series_pair_shock_should_follow_the_shock_rule(void **state)
{
    (void)state;
    double km = 1.3 * PAIR_KM, kb = 1.1 * PAIR_KB;
    double complex zm = km * (1 + 0.1 * I), zb = kb * (1 + 0.05 * I);
    double ke = creal(zm * zb / (zm + zb)), f1 = sqrt(4 * ke * 0.01 / 10) / (2 * M_PI);
    const pair P = {km, kb, 0.1 * km / (2 * M_PI * f1), 0.05 * kb / (2 * M_PI * f1)};
    char buf[4096];
    const char *mount = "stiffness: [100, 100, 100], dynamic: {ratio: 1.3, loss_factor: 0.1}, "
                        "attachment: {stiffness: [400, 400, 400], dynamic: {ratio: 1.1, "
                        "loss_factor: 0.05}}";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, mount, ""));
    vibopt_analysis *a = analyse(p);
    assert_rel(vibopt_analysis_modes(a)->freq_hz[0], f1, 1e-9, "f1: the rocking");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
    compare_pair_shock(mount, &P);
}

/* the design block with isolation_db {harmonic: h, min: MIN} on the SDOF with a loss factor */
static vibopt_problem *iso_design(double min)
{
    char buf[4096], extra[1024];
    snprintf(extra, sizeof extra,
             "harmonics:\n  - {name: h, body: b, force: [0, 0, 100 N], range: [1 Hz, 30 Hz], "
             "points: 30}\ndesign:\n  variables:\n    - {name: ks, mounts: [m0, m1, m2, m3], "
             "param: stiffness.scale, min: 0.3, max: 2}\n  objective:\n    decoupling: "
             "{weight: 1}\n  constraints:\n    isolation_db: {harmonic: h, min: %g}\n", min);
    return load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], loss_factor: 0.1, "
                            "attachment: {stiffness: [400, 400, 400]}", extra));
}

/* with k* = k (1 + i 0.1) and kb real, |1 + kb / k*| is the same at every frequency */
static void isolation_db_constraint_should_be_active_below_and_inactive_above(void **state)
{
    (void)state;
    double want = 20 * log10(cabs(1 + 4 / (1 + 0.1 * I)));   /* 13.94 dB */
    const double mins[2] = {10, 20};
    for (int t = 0; t < 2; t++) {
        vibopt_problem *p = iso_design(mins[t]);
        vibopt_objective *o = vibopt_objective_create(p);
        assert_non_null(o);
        assert_int_equal(vibopt_objective_run(o, vibopt_objective_initial(o)), VIBOPT_OK);
        const vibopt_objective_result *r = vibopt_objective_get(o);
        assert_int_equal(r->nchecks, 1);
        assert_string_equal(r->checks[0].name, "isolation_db");
        assert_rel(r->checks[0].value, want, 1e-12, "smallest isolation_db");
        assert_int_equal(r->checks[0].satisfied, t == 0);
        assert_int_equal(r->feasible, t == 0);
        assert_int_equal(r->ng, 12);
        for (size_t i = 0; i < r->ng; i++)
            assert_rel(r->g[i], (mins[t] - want) / mins[t], 1e-12, "scaled g");
        /* a softer mount isolates more: at scale 0.3, 20 log10 |1 + 4 / (0.3 (1 + 0.1 i))| */
        double x = 0.3;
        assert_int_equal(vibopt_objective_run(o, &x), VIBOPT_OK);
        assert_rel(vibopt_objective_get(o)->checks[0].value,
                   20 * log10(cabs(1 + 4 / (0.3 * (1 + 0.1 * I)))), 1e-12, "softer mount");
        assert_int_equal(vibopt_objective_get(o)->checks[0].satisfied, 1);
        vibopt_objective_free(o);
        vibopt_problem_free(p);
    }
}

/* the integrated shock (CVODE) on a snubber in series with its attachment against the RK4
 * of the closed-form pair law; the pulse takes the pair past its knee */
static void curved_shock_should_match_an_rk4_on_the_series_law(void **state)
{
    (void)state;
    char buf[4096];
    const char *s = "shocks:\n  - {name: bump, pulse: half-sine, peak: 10 g, duration: 12 ms, "
                    "direction: z, input: base, t_end: 0.3 s}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "curves: {w: {snubber: {gap: [-2, 2], rate: 900}}}, "
                                         "attachment: {stiffness: [400, 400, 400]}", s));
    vibopt_analysis *a = analyse(p);
    const vibopt_shock_result *r = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    assert_int_equal(r->integrated, 1);
    double peak = rk4_peak_of(pair_force, 10 * 9.80665, 0.012, 0.3);
    assert_true(peak > 2.5e-3);   /* past the knee g (k + kb) / kb */
    assert_rel(r->mounts[0].peak_deflection[2], peak, 1e-3, "peak pair deflection vs RK4");
    assert_rel(r->mounts[0].peak_force[2], fabs(pair_force(peak)), 2e-3, "peak pair force");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* the snubber pair's force with the shock rule's dynamic increment on the mount (ratio 1.3,
 * no loss: the pair has no damping, its node is algebraic): the mount's law plus
 * 0.3 k x (k_t = k at the unloaded state, inside the gap) in series with kb, in closed form */
static double pair_force_dyn(double d)
{
    const double k = 100e3, kb = 400e3, g = 2e-3, rate = 900e3, kd = 0.3 * k;
    double knee = g * (k + kd + kb) / kb;
    if (fabs(d) <= knee)
        return (k + kd) * kb / (k + kd + kb) * d;
    double s = d > 0 ? 1 : -1, x = (kb * fabs(d) + rate * g) / (k + kd + rate + kb);
    return s * kb * (fabs(d) - x);
}

/* a curved mount with a lossless dynamic rate in series (an algebraic node) against RK4 on
 * the closed-form pair law */
static void curved_dynamic_pair_shock_should_match_an_rk4_on_the_series_law(void **state)
{
    (void)state;
    char buf[4096];
    const char *s = "shocks:\n  - {name: bump, pulse: half-sine, peak: 10 g, duration: 12 ms, "
                    "direction: z, input: base, t_end: 0.3 s}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "curves: {w: {snubber: {gap: [-2, 2], rate: 900}}}, "
                                         "dynamic: {ratio: 1.3, loss_factor: 0}, "
                                         "attachment: {stiffness: [400, 400, 400]}", s));
    vibopt_analysis *a = analyse(p);
    const vibopt_shock_result *r = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    assert_int_equal(r->integrated, 1);
    double peak = rk4_peak_of(pair_force_dyn, 10 * 9.80665, 0.012, 0.3);
    assert_true(peak > 2.5e-3);   /* past the knee */
    assert_rel(r->mounts[0].peak_deflection[2], peak, 1e-6, "peak pair deflection vs RK4");
    assert_rel(r->mounts[0].peak_force[2], fabs(pair_force_dyn(peak)), 1e-6, "peak pair force");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* an attachment's storage_rate table is divided by the attachment's own rate: g_b = K'/k_b
 * (1 + i tan phi), seen in isolation_db at a row's frequency */
static void attachment_storage_table_should_divide_by_its_own_rate(void **state)
{
    (void)state;
    char buf[4096];
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "attachment: {stiffness: [400, 400, 400], dynamic: "
                                         "{table: {columns: [frequency, storage_rate, "
                                         "loss_angle], rows: [[5 Hz, 420 N/mm, 2 deg], "
                                         "[20 Hz, 480 N/mm, 4 deg]]}}}", ""));
    double want = 20 * log10(cabs(1 + 480e3 * (1 + I * tan(4 * M_PI / 180)) / 100e3));
    assert_rel(vo_attach_isolation_db(&p->mounts[0], 2, 20), want, 1e-12, "isolation_db");
    vibopt_problem_free(p);
}

/* the centre of stiffness of mounts with attachments is that of mounts of the series rates
 * (an attachment on two of the four, so that the centre moves off the middle) */
static void centre_of_stiffness_should_use_the_series_rates(void **state)
{
    (void)state;
    const char *head = "vibopt: 1\nunits: {length: mm, stiffness: N/mm}\nbodies:\n  - {name: b, "
                       "mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 10, Izz: 10}}\n"
                       "mounts:\n";
    const char *att = "  - {name: a1, position: [100, 100, -20], orientation: [0, 10, 0], "
                      "stiffness: [100, 150, 200], attachment: {stiffness: [400, 300, 200]}}\n"
                      "  - {name: a2, position: [-100, 100, -20], stiffness: [100, 150, 200], "
                      "attachment: {stiffness: [400, 300, 200]}}\n";
    const char *eff = "  - {name: a1, position: [100, 100, -20], orientation: [0, 10, 0], "
                      "stiffness: [80, 100, 100]}\n  - {name: a2, position: [-100, 100, -20], "
                      "stiffness: [80, 100, 100]}\n";
    const char *rest = "  - {name: b1, position: [100, -100, -20], stiffness: [100, 150, 200]}\n"
                       "  - {name: b2, position: [-100, -100, -20], stiffness: [100, 150, 200]}\n";
    char t1[2048], t2[2048];
    snprintf(t1, sizeof t1, "%s%s%s", head, att, rest);
    snprintf(t2, sizeof t2, "%s%s%s", head, eff, rest);
    vibopt_problem *p1 = load(t1), *p2 = load(t2);
    double c1[3], c2[3];
    assert_int_equal(vibopt_center_of_stiffness(p1, 0, c1), VIBOPT_OK);
    assert_int_equal(vibopt_center_of_stiffness(p2, 0, c2), VIBOPT_OK);
    assert_true(fabs(c2[1]) > 1e-3);   /* off the middle */
    for (int j = 0; j < 3; j++)
        assert_rel(c1[j], c2[j], 1e-12, "centre of stiffness");
    vibopt_problem_free(p1);
    vibopt_problem_free(p2);
}

/* at an operating point the kink warning measures the mount's own deflection: each mount
 * carries k g = 200 N at d_m = 2 mm (its snubber gap), the pair's deflection is 2.5 mm */
static void kink_warning_should_measure_the_mount_share_of_the_pair(void **state)
{
    (void)state;
    char buf[4096];
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "curves: {w: {snubber: {gap: [-2, 2], rate: 900}}}, "
                                         "attachment: {stiffness: [400, 400, 400]}",
                                         "operating_point: weight\n"));
    p->bodies[0].mass = 4 * 200 / 9.80665 * 1.0001;   /* just past the gap */
    vibopt_analysis *a = analyse(p);
    size_t nw = vibopt_analysis_warning_count(a);
    assert_int_equal(nw, 4);
    assert_non_null(strstr(vibopt_analysis_warning(a, 0), "snubber gap"));
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* nb bodies in a chain, each on two ground mounts, and a mount from each body to the next,
 * every mount with a damped attachment; the harmonic (points of it) against a direct complex
 * solve written here: Z = -w^2 M + sum of z_eff(f) g g^T over the mount axes */
static void chain_should_match_a_direct_complex_solve(size_t nb, size_t points)
{
    char text[8192];
    int w = snprintf(text, sizeof text, "vibopt: 1\nunits: {length: mm, stiffness: N/mm, damping: "
                                        "N*s/mm}\nbodies:\n");
    for (size_t b = 0; b < nb; b++)
        w += snprintf(text + w, sizeof text - (size_t)w, "  - {name: b%zu, mass: %g kg, cog: "
                      "[%zu, 0, 0], inertia: {Ixx: 2.1, Iyy: 3.3, Izz: 4.2, Ixy: 0.1}}\n", b,
                      20.0 + 7.0 * (double)b, 500 * b);
    w += snprintf(text + w, sizeof text - (size_t)w, "mounts:\n");
    for (size_t b = 0; b < nb; b++) {
        for (int s2 = -1; s2 <= 1; s2 += 2)
            w += snprintf(text + w, sizeof text - (size_t)w,
                          "  - {name: g%zu%c, body: b%zu, position: [%zu, %d, -50], orientation: "
                          "[5, -8, 12], stiffness: [60, 80, 120], damping: [0.1, 0.1, 0.2], "
                          "dynamic: {ratio: 1.2, loss_factor: 0.1}, attachment: {stiffness: "
                          "[300, 500, 700], damping: [0.3, 0.2, 0.1], dynamic: {hydro: "
                          "{peak_frequency: 9 Hz, peak_loss_angle: 20 deg}}}}\n",
                          b, s2 < 0 ? 'r' : 'l', b, 500 * b + 40, 150 * s2);
        if (b + 1 < nb)
            w += snprintf(text + w, sizeof text - (size_t)w,
                          "  - {name: c%zu, body: b%zu, to: b%zu, position: [%zu, 0, 30], "
                          "stiffness: [200, 150, 100], loss_factor: 0.15, attachment: {stiffness: "
                          "[900, 800, 700]}}\n", b, b, b + 1, 500 * b + 250);
    }
    snprintf(text + w, sizeof text - (size_t)w,
             "harmonics:\n  - {name: h, body: b0, force: [10 N, 20 N, 100 N], moment: [0, 3 N*m, "
             "0], range: [2 Hz, 40 Hz], points: %zu}\n", points);
    vibopt_problem *p = load(text);
    vibopt_analysis *a = analyse(p);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    const vibopt_system *sys = vibopt_analysis_system(a);
    size_t n = 6 * nb, probe[4] = {1, points / 3, points / 2 + 1, r->npoints - 2};
    double complex *Z = malloc(n * n * sizeof *Z), *X = malloc(n * sizeof *X);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    for (int t = 0; t < 4; t++) {
        size_t i = probe[t];
        double f = r->freq_hz[i], om = 2 * M_PI * f;
        for (size_t k = 0; k < n * n; k++)
            Z[k] = -om * om * sys->M[k];
        for (size_t j = 0; j < p->nmounts; j++) {
            const vo_mount *m = &p->mounts[j];
            double Gb[18], Gt[18], g[108] = {0};
            vo_mount_map(p, m, Gb, Gt, NULL);
            for (int ax = 0; ax < 3; ax++) {
                double complex zm = m->dyn[ax].kind != VO_DYN_NONE
                                        ? m->k[ax] * 1.2 * (1 + 0.1 * I)
                                        : m->k[ax] * (1 + 0.15 * I);
                zm += I * om * m->c[ax];
                double complex gb = 1, zb;
                if (m->att.dynamic)
                    gb = hydro_g(9, 20 * M_PI / 180, f);
                zb = m->att.k[ax] * gb + I * om * m->att.c[ax];
                double complex ze = zm * zb / (zm + zb);
                for (size_t c = 0; c < n; c++)
                    g[c] = 0;
                for (size_t c = 0; c < 6; c++) {
                    g[6 * m->body + c] += Gb[6 * ax + (int)c];
                    if (m->to != VO_GROUND)
                        g[6 * m->to + c] += Gt[6 * ax + (int)c];
                }
                for (size_t c = 0; c < n; c++)
                    for (size_t rr = 0; rr < n; rr++)
                        Z[c * n + rr] += ze * g[rr] * g[c];
            }
        }
        for (size_t k = 0; k < n; k++)
            X[k] = 0;
        X[0] = 10, X[1] = 20, X[2] = 100, X[4] = 3;
        assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, Z, (lapack_int)n,
                                       ipiv, X, (lapack_int)n), 0);
        for (size_t k = 0; k < n; k++)
            assert_rel(r->amplitude[i * n + k], cabs(X[k]), 1e-8, "chain DOF amplitude");
    }
    free(Z);
    free(X);
    free(ipiv);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* two bodies (n = 12: the small systems' lanes) and three (n = 18, 210 points: where the
 * modal superposition would take a sweep without attachments) */
static void harmonic_of_body_to_body_attachments_should_match_a_direct_solve(void **state)
{
    (void)state;
    chain_should_match_a_direct_complex_solve(2, 61);
    chain_should_match_a_direct_complex_solve(3, 210);
}

/* the library's setter keeps the reader's rules: no zero rate on an attached mount; damping
 * in series with an attachment is taken also when the problem has shocks (the pair's node) */
static void mount_set_should_keep_the_attachment_rules(void **state)
{
    (void)state;
    char buf[4096];
    const char *s = "shocks:\n  - {name: bump, pulse: half-sine, peak: 5 g, duration: 12 ms, "
                    "direction: z}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [100, 100, 100], "
                                         "attachment: {stiffness: [400, 400, 400]}", s));
    assert_int_equal(vibopt_problem_mount_set(p, 1, VIBOPT_MOUNT_KV, 0), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "attachment"));
    assert_int_equal(vibopt_problem_mount_set(p, 1, VIBOPT_MOUNT_CW, 300), VIBOPT_OK);
    assert_true(vibopt_problem_mount_get(p, 1, VIBOPT_MOUNT_CW) == 300);
    assert_int_equal(vibopt_problem_mount_set(p, 1, VIBOPT_MOUNT_KV, 120e3), VIBOPT_OK);
    vibopt_problem_free(p);
}

/* the analytic rows of a frequency constraint (phi^T dK/dx phi) differentiate the series
 * rates: against a central difference of the constraint taken here */
static void frequency_gradient_should_differentiate_the_series_rates(void **state)
{
    (void)state;
    const char *text =
        "vibopt: 1\nunits: {length: mm, stiffness: N/mm}\nbodies:\n  - {name: b, mass: 100 kg, "
        "cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 14, Izz: 18}}\nmounts:\n"
        "  - {name: m0, position: [100, 100, -30], stiffness: [100, 150, 200], attachment: "
        "{stiffness: [400, 300, 500]}}\n"
        "  - {name: m1, position: [-100, 100, -30], stiffness: [100, 150, 200], attachment: "
        "{stiffness: [400, 300, 500]}}\n"
        "  - {name: m2, position: [100, -120, -30], stiffness: [100, 150, 200]}\n"
        "  - {name: m3, position: [-100, -120, -30], stiffness: [100, 150, 200]}\n"
        "design:\n  variables:\n    - {name: ks, mounts: [m0, m1], param: stiffness.scale, "
        "min: 0.3, max: 3}\n  objective:\n    decoupling: {weight: 1}\n  constraints:\n"
        "    frequency: {min: 20 Hz}\n";
    vibopt_problem *p = load(text);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_ng(o), 1);
    double x = 1.3, h = 1e-5, gp, gm, dg;
    assert_int_equal(vibopt_objective_run(o, (double[]){x + h}), VIBOPT_OK);
    gp = vibopt_objective_get(o)->g[0];
    assert_int_equal(vibopt_objective_run(o, (double[]){x - h}), VIBOPT_OK);
    gm = vibopt_objective_get(o)->g[0];
    assert_int_equal(vibopt_objective_gradient(o, &x, NULL, NULL, &dg), VIBOPT_OK);
    assert_rel(dg, (gp - gm) / (2 * h), 1e-6, "d(frequency constraint)/d(stiffness scale)");
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* the frequency-consistent modes of two problems, equal to 1e-12 */
static void assert_same_modes(const vibopt_problem *p0, const vibopt_problem *p1)
{
    vibopt_analysis *a0 = analyse(p0), *a1 = analyse(p1);
    const vibopt_modes *m0 = vibopt_analysis_modes(a0), *m1 = vibopt_analysis_modes(a1);
    assert_int_equal(m0->n, m1->n);
    for (size_t r = 0; r < m0->n; r++)
        assert_rel(m1->freq_hz[r], m0->freq_hz[r], 1e-12, "mode");
    vibopt_analysis_free(a0);
    vibopt_analysis_free(a1);
}

/* A catalogue part may carry attachment: (issue 23 item 8): a mount naming it and writing
 * none takes it, with its dynamic form, and gives the modes of the same mount with the
 * attachment written on it. */
#define PART_ATT "attachment: {stiffness: [400, 300, 500], damping: [0.1, 0.1, 0.1], " \
                 "dynamic: {ratio: 1.2, loss_factor: 0.08}}"
static void part_attachment_should_give_the_modes_of_the_written_attachment(void **state)
{
    (void)state;
    char buf[4096];
    const char *design = "design:\n  variables:\n    - {name: ks, mounts: [m0, m1, m2, m3], "
                         "param: stiffness.scale, min: 0.5, max: 2}\n  catalogue:\n"
                         "    - {part: EM-A, stiffness: [100, 120, 140], " PART_ATT "}\n"
                         "  objective:\n    decoupling: {weight: 1}\n";
    vibopt_problem *p0 = load(four_mounts(buf, sizeof buf, "stiffness: [100, 120, 140], "
                                          PART_ATT, design));
    vibopt_problem *p1 = load(four_mounts(buf, sizeof buf, "part: EM-A", design));
    assert_true(p1->mounts[2].att.present);
    assert_true(p1->mounts[2].att.dynamic);
    assert_rel(p1->mounts[2].att.k[1], 300e3, 1e-15, "the part's attachment rate");
    assert_same_modes(p0, p1);
    vibopt_problem_free(p0);
    vibopt_problem_free(p1);
}

/* The optimiser snapping mounts without attachment to a part with one gives them the part's
 * attachment: the design's bounce is that of the series pair. */
static void optimiser_should_take_the_part_attachment(void **state)
{
    (void)state;
    char buf[4096];
    const char *design = "design:\n  variables:\n    - {name: ks, mounts: [m0, m1, m2, m3], "
                         "param: stiffness.scale, min: 0.5, max: 2}\n  catalogue:\n"
                         "    - {part: EM-A, stiffness: [100, 100, 100], attachment: "
                         "{stiffness: [400, 400, 400]}}\n"
                         "  objective:\n    decoupling: {weight: 1}\n"
                         "  optimizer: {max_evaluations: 30, starts: 1}\n";
    vibopt_problem *p = load(four_mounts(buf, sizeof buf, "stiffness: [150, 150, 150]", design));
    assert_false(p->mounts[0].att.present);
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
    const vibopt_problem *d = vibopt_optimize_design(h);
    const double ke = 100e3 * 400e3 / 500e3;
    for (size_t m = 0; m < 4; m++) {
        assert_string_equal(d->mounts[m].part, "EM-A");
        assert_true(d->mounts[m].att.present);
        assert_rel(d->mounts[m].att.k[2], 400e3, 1e-15, "the part's attachment on the design");
    }
    vibopt_analysis *a = analyse(d);
    assert_rel(bounce_hz(vibopt_analysis_modes(a)), sqrt(4 * ke / MASS) / (2 * M_PI), 1e-10,
               "the design's bounce: the series pair of the part");
    vibopt_analysis_free(a);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(series_sdof_should_have_the_series_rate_mode_and_static_deflection),
        cmocka_unit_test(isolation_db_should_be_20_log10_of_one_plus_kb_over_km),
        cmocka_unit_test(harmonic_should_match_a_complex_sdof),
        cmocka_unit_test(amplitude_axis_in_series_should_match_a_series_fixed_point),
        cmocka_unit_test(curved_mount_in_series_should_match_a_scalar_solve),
        cmocka_unit_test(shock_should_match_an_rk4_on_the_linear_series_pair),
        cmocka_unit_test(damped_pair_on_a_rigid_attachment_should_match_the_mount_alone),
        cmocka_unit_test(damped_series_pair_shock_should_match_an_rk4_with_the_node_as_a_state),
        cmocka_unit_test(dynamic_series_pair_shock_should_follow_the_shock_rule),
        cmocka_unit_test(isolation_db_constraint_should_be_active_below_and_inactive_above),
        cmocka_unit_test(curved_shock_should_match_an_rk4_on_the_series_law),
        cmocka_unit_test(curved_dynamic_pair_shock_should_match_an_rk4_on_the_series_law),
        cmocka_unit_test(attachment_storage_table_should_divide_by_its_own_rate),
        cmocka_unit_test(centre_of_stiffness_should_use_the_series_rates),
        cmocka_unit_test(kink_warning_should_measure_the_mount_share_of_the_pair),
        cmocka_unit_test(harmonic_of_body_to_body_attachments_should_match_a_direct_solve),
        cmocka_unit_test(mount_set_should_keep_the_attachment_rules),
        cmocka_unit_test(frequency_gradient_should_differentiate_the_series_rates),
        cmocka_unit_test(part_attachment_should_give_the_modes_of_the_written_attachment),
        cmocka_unit_test(optimiser_should_take_the_part_attachment),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
