/* test_event.c: drive events (contract 11.2) against closed forms, against integrators
 * written here (RK4, no library code in the loop) and against the static solution. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/analysis.h"
#include "vibopt/assemble.h"
#include "vibopt/static.h"
#include "vibopt/optimize.h"
#include "vibopt/objective.h"
#include "solve/analysis_impl.h"
#include "solve/event.h"

#define PI 3.14159265358979323846

static void assert_close(double got, double want, double tol, const char *what, size_t k)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s [%zu]: got %.12g want %.12g (diff %.3g > %.3g)\n", what, k, got, want,
                    fabs(got - want), tol);
        fail();
    }
}

static vibopt_problem *load(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "event.problem");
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

/* ---- a symmetric block whose pitch (ry) decouples -------------------------------------- */

/* Four mounts at (+-A, +-B, 0) around the COG: a pitch theta deflects their w axes by
 * -+A theta only, so I theta'' + 4 cw A^2 theta' + 4 A f(A theta) = M(t) (f odd). */
#define A 0.25
#define IYY 6.3
#define KW 240e3

static char *block_text(const char *mount_extra, const char *events)
{
    static char buf[8192];
    snprintf(buf, sizeof buf,
             "vibopt: 1\n"
             "bodies:\n"
             "  - {name: pt, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 4.1, Iyy: 6.3, Izz: 7.7}}\n"
             "mounts:\n"
             "  - {name: m1, body: pt, position: [0.25, 0.18, 0], stiffness: [120e3, 110e3, 240e3]%s}\n"
             "  - {name: m2, body: pt, position: [0.25, -0.18, 0], stiffness: [120e3, 110e3, 240e3]%s}\n"
             "  - {name: m3, body: pt, position: [-0.25, 0.18, 0], stiffness: [120e3, 110e3, 240e3]%s}\n"
             "  - {name: m4, body: pt, position: [-0.25, -0.18, 0], stiffness: [120e3, 110e3, 240e3]%s}\n"
             "engine: {cylinders: 4, crank_axis: y}\n"
             "%s",
             mount_extra, mount_extra, mount_extra, mount_extra, events);
    return buf;
}

/* Undamped pitch under M = R t up to T1, then held: theta = (R/K)(t - sin(w t)/w) minus
 * the same delayed by T1. */
static double ramp_theta(double t, double R, double T1)
{
    double K = 4 * KW * A * A, w = sqrt(K / IYY);
    double th = R / K * (t - sin(w * t) / w);
    if (t > T1)
        th -= R / K * ((t - T1) - sin(w * (t - T1)) / w);
    return th;
}

static void event_should_match_the_closed_form_ramp_response_undamped(void **state)
{
    (void)state;
    const double M1 = 837.5, T1 = 0.043;
    vibopt_problem *p = load(block_text("", "events:\n"
                                            "  - {name: ramp, crank_torque: [[0 s, 0 N*m], "
                                            "[0.043 s, 837.5 N*m]], duration: 0.4 s}\n"));
    vibopt_analysis *a = analyse(p);
    const vo_event_result *r = vo_events_get(a->events, 0);
    assert_non_null(r);
    assert_true(r->valid);
    double R = M1 / T1, peak = 0;
    for (double t = 0; t <= 0.4; t += 1e-6)
        peak = fmax(peak, fabs(ramp_theta(t, R, T1)));
    size_t nr = vo_events_nrows(a->events, 0);
    assert_int_equal(nr, 401);
    double row[1 + 6 + 24], err = 0;
    for (size_t i = 0; i < nr; i++) {
        vo_events_row(a->events, 0, i, row);
        err = fmax(err, fabs(row[1 + 4] - ramp_theta(row[0], R, T1)));
        for (size_t k = 1; k <= 6; k++)
            if (k != 5)
                assert_close(row[k], 0, 1e-9 * peak, "decoupled DOF", k);
    }
    assert_close(err, 0, 1e-6 * peak, "rows against the closed form", 0);
    assert_close(r->bodies[0].peak_rotation[1], peak, 1e-6 * peak, "peak pitch", 0);
    /* no damping: each mount's w force is KW A |theta| at the peak */
    for (size_t m = 0; m < 4; m++) {
        assert_close(r->mounts[m].peak_force[2], KW * A * peak, 1e-6 * KW * A * peak,
                     "peak force w", m);
        assert_close(r->mounts[m].peak_force[0], 0, 1e-6, "peak force u", m);
    }
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* ---- RK4 on the single pitch DOF -------------------------------------------------------- */

typedef struct pitch {
    double cw;                 /* damping of each mount's w axis, N s/m */
    double gap, rate;          /* symmetric snubber on w (rate 0: linear) */
    double M0;                 /* the start load's moment */
    const double *tt, *mm;     /* event table (time, moment) */
    size_t nt;
} pitch;

static double law(const pitch *s, double d)
{
    double f = KW * d;
    if (s->rate > 0)
        f += s->rate * (fmax(0, d - s->gap) + fmin(0, d + s->gap));
    return f;
}

static double table_at(const pitch *s, double t)
{
    if (t <= s->tt[0])
        return s->mm[0];
    for (size_t i = 1; i < s->nt; i++)
        if (t <= s->tt[i])
            return s->mm[i - 1] + (s->mm[i] - s->mm[i - 1]) * (t - s->tt[i - 1]) /
                                      (s->tt[i] - s->tt[i - 1]);
    return s->mm[s->nt - 1];
}

static double accel(const pitch *s, double t, double th, double om)
{
    return (s->M0 + table_at(s, t) - 4 * A * law(s, A * th) - 4 * s->cw * A * A * om) / IYY;
}

/* theta and theta' over [0, T] with step h from theta_s at rest; every stride-th sample
 * into th[], om[] (the output times). */
static void rk4(const pitch *s, double ths, double T, double h, size_t stride, double *th,
                double *om, size_t nout)
{
    double x = ths, v = 0, t = 0;
    size_t steps = (size_t)llround(T / h), k = 0;
    th[k] = x, om[k] = v, k++;
    for (size_t i = 1; i <= steps; i++) {
        double k1x = v, k1v = accel(s, t, x, v);
        double k2x = v + 0.5 * h * k1v, k2v = accel(s, t + 0.5 * h, x + 0.5 * h * k1x, k2x);
        double k3x = v + 0.5 * h * k2v, k3v = accel(s, t + 0.5 * h, x + 0.5 * h * k2x, k3x);
        double k4x = v + h * k3v, k4v = accel(s, t + h, x + h * k3x, k4x);
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        t = (double)i * h;
        if (i % stride == 0 && k < nout)
            th[k] = x, om[k] = v, k++;
    }
}

/* The peak of |y| sampled every h: the parabola through the largest sample and its
 * neighbours. */
static double parabola_peak(const double *y, size_t n)
{
    size_t k = 0;
    for (size_t i = 1; i < n; i++)
        if (fabs(y[i]) > fabs(y[k]))
            k = i;
    if (k == 0 || k + 1 >= n)
        return fabs(y[k]);
    double a = fabs(y[k - 1]), b = fabs(y[k]), c = fabs(y[k + 1]), den = a - 2 * b + c;
    return den < 0 ? b - 0.125 * (a - c) * (a - c) / den : b;
}

/* Runs event 0 of text and the RK4 of s (start theta_s), compares every row's pitch and
 * the peaks to tol (relative to the largest motion). */
static void compare_pitch(const char *text, const pitch *s, double ths, double T, double tol)
{
    vibopt_problem *p = load(text);
    vibopt_analysis *a = analyse(p);
    const vo_event_result *r = vo_events_get(a->events, 0);
    const double h = 1e-5, dt = 1e-3;
    size_t stride = (size_t)llround(dt / h), nout = (size_t)llround(T / dt) + 1;
    size_t nfine = (size_t)llround(T / h) + 1;
    double *th = malloc(nout * sizeof *th), *om = malloc(nout * sizeof *om);
    double *fth = malloc(nfine * sizeof *fth), *fom = malloc(nfine * sizeof *fom);
    double *F = malloc(nfine * sizeof *F), *rel = malloc(nfine * sizeof *rel);
    assert_true(th && om && fth && fom && F && rel);
    rk4(s, ths, T, h, stride, th, om, nout);
    rk4(s, ths, T, h, 1, fth, fom, nfine);
    double amp = 0;
    for (size_t i = 0; i < nfine; i++) {
        rel[i] = fth[i] - ths;
        amp = fmax(amp, fabs(rel[i]));
        F[i] = law(s, A * fth[i]) + s->cw * A * fom[i];
    }
    assert_int_equal(vo_events_nrows(a->events, 0), nout);
    double row[1 + 6 + 24];
    for (size_t i = 0; i < nout; i++) {
        vo_events_row(a->events, 0, i, row);
        assert_close(row[1 + 4], th[i] - ths, tol * amp, "pitch row", i);
    }
    assert_close(r->bodies[0].peak_rotation[1], parabola_peak(rel, nfine), tol * amp,
                 "peak pitch", 0);
    double Fp = parabola_peak(F, nfine);
    for (size_t m = 0; m < 4; m++)
        assert_close(r->mounts[m].peak_force[2], Fp, tol * Fp, "peak force w", m);
    free(th), free(om), free(fth), free(fom), free(F), free(rel);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void event_should_match_rk4_damped_ramp(void **state)
{
    (void)state;
    const double tt[] = {0, 0.031, 0.2}, mm[] = {0, 612.5, -240};
    pitch s = {1350, 0, 0, 0, tt, mm, 3};
    compare_pitch(block_text(", damping: [0, 0, 1350]",
                             "events:\n  - {name: ramp, crank_torque: [[0 s, 0 N*m], "
                             "[0.031 s, 612.5 N*m], [0.2 s, -240 N*m]], duration: 0.5 s}\n"),
                  &s, 0, 0.5, 1e-6);
}

/* The damped ramp again with every mount on a near-rigid attachment (kb = 4e6 kw): the
 * damped series pair's node is a state of the integration, and the event's rows, peak pitch
 * and peak forces (elastic + damping, the pair's transmitted force) stay the RK4's. */
static void event_should_match_rk4_damped_ramp_through_a_rigid_attachment(void **state)
{
    (void)state;
    const double tt[] = {0, 0.031, 0.2}, mm[] = {0, 612.5, -240};
    pitch s = {1350, 0, 0, 0, tt, mm, 3};
    compare_pitch(block_text(", damping: [0, 0, 1350], attachment: {stiffness: [1e12, 1e12, "
                             "1e12]}",
                             "events:\n  - {name: ramp, crank_torque: [[0 s, 0 N*m], "
                             "[0.031 s, 612.5 N*m], [0.2 s, -240 N*m]], duration: 0.5 s}\n"),
                  &s, 0, 0.5, 1e-6);
}

/* The pitch on damped series pairs: each w axis a mount (KW, cm) in series with a soft
 * attachment (kb, cb), the node x of each pair (the mount's own deflection) a third state:
 * (cm + cb) x' = kb (A th - x) + cb A th' - KW x, the pair's transmitted force
 * f = KW x + cm x', I th'' = M(t) - 4 A f. RK4 at h = 1 us; the rows' pitch, the peak
 * pitch and the peak forces (dashpots included) to 1e-6. */
#define SP_KB 600e3
#define SP_CM 800.0
#define SP_CB 300.0
static void series_pitch_rhs(const pitch *s, double t, const double y[3], double dy[3],
                             double *f)
{
    double xd = (SP_KB * (A * y[0] - y[2]) + SP_CB * A * y[1] - KW * y[2]) / (SP_CM + SP_CB);
    *f = KW * y[2] + SP_CM * xd;
    dy[0] = y[1];
    dy[1] = (table_at(s, t) - 4 * A * *f) / IYY;
    dy[2] = xd;
}

static void event_on_damped_series_pairs_should_match_an_rk4_with_the_nodes(void **state)
{
    (void)state;
    const double tt[] = {0, 0.031, 0.2}, mm[] = {0, 612.5, -240}, T = 0.5, dt = 1e-3;
    pitch s = {0, 0, 0, 0, tt, mm, 3};
    const size_t N = 500000, stride = 1000, nout = 501;
    double h = T / (double)N, y[3] = {0, 0, 0}, k[4][3], yt[3], f, th[501], Fmax = 0, pk = 0;
    th[0] = 0;
    for (size_t i = 0; i < N; i++) {
        double t = (double)i * h;
        series_pitch_rhs(&s, t, y, k[0], &f);
        Fmax = fmax(Fmax, fabs(f));
        for (int j = 0; j < 3; j++)
            yt[j] = y[j] + 0.5 * h * k[0][j];
        series_pitch_rhs(&s, t + 0.5 * h, yt, k[1], &f);
        for (int j = 0; j < 3; j++)
            yt[j] = y[j] + 0.5 * h * k[1][j];
        series_pitch_rhs(&s, t + 0.5 * h, yt, k[2], &f);
        for (int j = 0; j < 3; j++)
            yt[j] = y[j] + h * k[2][j];
        series_pitch_rhs(&s, t + h, yt, k[3], &f);
        for (int j = 0; j < 3; j++)
            y[j] += h / 6 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
        pk = fmax(pk, fabs(y[0]));
        if ((i + 1) % stride == 0)
            th[(i + 1) / stride] = y[0];
    }
    vibopt_problem *p = load(block_text(", damping: [0, 0, 800 N*s/m], attachment: {stiffness: "
                                        "[1e6, 1e6, 600e3], damping: [0, 0, 300 N*s/m]}",
                                        "events:\n  - {name: ramp, crank_torque: [[0 s, 0 N*m], "
                                        "[0.031 s, 612.5 N*m], [0.2 s, -240 N*m]], duration: "
                                        "0.5 s}\n"));
    vibopt_analysis *a = analyse(p);
    const vo_event_result *r = vo_events_get(a->events, 0);
    assert_int_equal(vo_events_nrows(a->events, 0), nout);
    double row[1 + 6 + 24];
    for (size_t i = 0; i < nout; i += 10) {
        vo_events_row(a->events, 0, i, row);
        assert_close(row[0], (double)i * dt, 1e-12, "row time", i);
        assert_close(row[1 + 4], th[i], 1e-6 * pk, "pitch row", i);
    }
    assert_close(r->bodies[0].peak_rotation[1], pk, 1e-6 * pk, "peak pitch", 0);
    for (size_t m = 0; m < 4; m++)
        assert_close(r->mounts[m].peak_force[2], Fmax, 1e-6 * Fmax, "peak force w", m);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* An undamped mount on a soft attachment is the series rate ke = kw kb / (kw + kb): the
 * event's motion and forces equal those of mounts of rate ke without attachment (the force
 * is the pair's, not the mount's law at the pair's deflection). */
static void event_on_an_attached_mount_should_match_the_series_rate(void **state)
{
    (void)state;
    const char *ev = "events:\n  - {name: ramp, crank_torque: [[0 s, 0 N*m], [0.031 s, 612.5 "
                     "N*m], [0.2 s, -240 N*m]], duration: 0.3 s}\n";
    vibopt_problem *p1 = load(block_text(", attachment: {stiffness: [480e3, 440e3, 720e3]}", ev));
    vibopt_analysis *a1 = analyse(p1);
    const char *series = "vibopt: 1\nbodies:\n  - {name: pt, mass: 100 kg, cog: [0, 0, 0], "
                         "inertia: {Ixx: 4.1, Iyy: 6.3, Izz: 7.7}}\nmounts:\n";
    char buf[4096];
    int w = snprintf(buf, sizeof buf, "%s", series);
    const char *pos[4] = {"[0.25, 0.18, 0]", "[0.25, -0.18, 0]", "[-0.25, 0.18, 0]",
                          "[-0.25, -0.18, 0]"};
    for (int m = 0; m < 4; m++)   /* 120e3 | 480e3, 110e3 | 440e3, 240e3 | 720e3 */
        w += snprintf(buf + w, sizeof buf - (size_t)w, "  - {name: m%d, body: pt, position: %s, "
                      "stiffness: [96e3, 88e3, 180e3]}\n", m + 1, pos[m]);
    snprintf(buf + w, sizeof buf - (size_t)w, "engine: {cylinders: 4, crank_axis: y}\n%s", ev);
    vibopt_problem *p0 = load(buf);
    vibopt_analysis *a0 = analyse(p0);
    const vo_event_result *r0 = vo_events_get(a0->events, 0), *r1 = vo_events_get(a1->events, 0);
    double pk = r0->bodies[0].peak_rotation[1];
    assert_true(pk > 1e-4);
    assert_close(r1->bodies[0].peak_rotation[1], pk, 1e-6 * pk, "peak pitch", 0);
    for (size_t m = 0; m < 4; m++) {
        double F = r0->mounts[m].peak_force[2];
        assert_close(r1->mounts[m].peak_force[2], F, 1e-6 * F, "peak force w", m);
        assert_close(r1->mounts[m].total_max[2], r0->mounts[m].total_max[2],
                     1e-6 * r0->mounts[m].total_max[2], "largest pair deflection", m);
    }
    vibopt_analysis_free(a0);
    vibopt_analysis_free(a1);
    vibopt_problem_free(p0);
    vibopt_problem_free(p1);
}

/* theta_s of the start moment M0: 4 A f(A theta) = M0, by bisection. */
static double start_theta(const pitch *s)
{
    double lo = -1, hi = 1;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (4 * A * law(s, A * mid) > s->M0)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

static void event_should_match_rk4_in_the_snubbers_from_a_start_load(void **state)
{
    (void)state;
    const double tt[] = {0, 0.05, 0.3}, mm[] = {0, 930, 930};
    pitch s = {410, 1.5e-3, 600e3, 155, tt, mm, 3};
    double ths = start_theta(&s);
    assert_true(ths > 0);
    compare_pitch(block_text(", damping: [0, 0, 410], curves: {w: {snubber: {gap: [-1.5 mm, "
                             "1.5 mm], rate: 600e3}}}",
                             "loads:\n  - {name: pre, crank_torque: 155 N*m}\n"
                             "events:\n  - {name: tip-in, start: pre, crank_torque: [[0 s, "
                             "0 N*m], [0.05 s, 930 N*m], [0.3 s, 930 N*m]], duration: 0.4 s}\n"),
                  &s, ths, 0.4, 1e-5);
}

/* ---- an order event on a coupled linear model against RK4 of the full system ----------- */

static const char *const COUPLED =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: pt, mass: 143.5 kg, cog: [0.02, -0.03, 0.05],\n"
    "     inertia: {Ixx: 9.1, Iyy: 6.2, Izz: 8.4, Ixy: 0.41, Ixz: -0.73, Iyz: 0.22}}\n"
    "mounts:\n"
    "  - {name: m1, position: [0.21, -0.33, 0.14], orientation: [0, 0, 12 deg],\n"
    "     stiffness: [180e3, 130e3, 260e3], damping: [310, 260, 620]}\n"
    "  - {name: m2, position: [-0.05, 0.37, 0.11], orientation: [-20 deg, 0, 0],\n"
    "     stiffness: [150e3, 90e3, 210e3], damping: [150, 90, 300]}\n"
    "  - {name: m3, position: [-0.31, 0.06, -0.24], stiffness: [300e3, 40e3, 40e3],\n"
    "     damping: [600, 50, 50]}\n"
    "engine: {cylinders: 4, crank_axis: [0.1, 0.98, 0.05]}\n"
    "events:\n"
    "  - name: run-up\n"
    "    order: 2\n"
    "    speed: [[0 s, 0 rpm], [0.15 s, 250 rpm], [0.4 s, 850 rpm], [0.6 s, 750 rpm]]\n"
    "    crank_torque: [[0 rpm, 60 N*m], [250 rpm, 180 N*m], [850 rpm, 110 N*m]]\n"
    "    duration: 0.6 s\n";

static double lin_table(const double *x, const double *y, size_t n, double at)
{
    if (at <= x[0])
        return y[0];
    for (size_t i = 1; i < n; i++)
        if (at <= x[i])
            return y[i - 1] + (y[i] - y[i - 1]) * (at - x[i - 1]) / (x[i] - x[i - 1]);
    return y[n - 1];
}

typedef struct full {
    size_t n;
    const double *Minv, *K, *C, *e;   /* column-major n x n; e the unit crank moment */
} full;

/* s = [q (n), v (n), phi]: q' = v, v' = M^-1 (e T(rpm) sin(2 phi) - C v - K q),
 * phi' = 2 pi rpm / 60 (the crank angle integrated here, not in closed form). */
static void deriv(const full *F, double t, const double *s, double *ds, double *tmp)
{
    static const double st[] = {0, 0.15, 0.4, 0.6}, sn[] = {0, 250, 850, 750};
    static const double tr[] = {0, 250, 850}, tm[] = {60, 180, 110};
    size_t n = F->n;
    double rpm = lin_table(st, sn, 4, t), M = lin_table(tr, tm, 3, rpm) * sin(2 * s[2 * n]);
    for (size_t i = 0; i < n; i++) {
        double r = F->e[i] * M;
        for (size_t j = 0; j < n; j++)
            r -= F->C[j * n + i] * s[n + j] + F->K[j * n + i] * s[j];
        tmp[i] = r;
    }
    for (size_t i = 0; i < n; i++) {
        double a = 0;
        for (size_t j = 0; j < n; j++)
            a += F->Minv[j * n + i] * tmp[j];
        ds[i] = s[n + i];
        ds[n + i] = a;
    }
    ds[2 * n] = 2 * PI * rpm / 60;
}

/* M^-1 by Gauss-Jordan (n = 6). */
static void invert(const double *M, double *Mi, size_t n)
{
    double a[6][12];
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < 2 * n; j++)
            a[i][j] = j < n ? M[j * n + i] : (j - n == i);
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(a[r][c]) > fabs(a[piv][c]))
                piv = r;
        for (size_t j = 0; j < 2 * n; j++) {
            double x = a[c][j];
            a[c][j] = a[piv][j], a[piv][j] = x;
        }
        double d = a[c][c];
        for (size_t j = 0; j < 2 * n; j++)
            a[c][j] /= d;
        for (size_t r = 0; r < n; r++)
            if (r != c) {
                double f = a[r][c];
                for (size_t j = 0; j < 2 * n; j++)
                    a[r][j] -= f * a[c][j];
            }
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            Mi[j * n + i] = a[i][n + j];
}

static void order_event_should_match_rk4_on_a_linear_model(void **state)
{
    (void)state;
    vibopt_problem *p = load(COUPLED);
    vibopt_analysis *a = analyse(p);
    const vibopt_system *sys = vibopt_analysis_system(a);
    size_t n = sys->n;
    assert_int_equal(n, 6);
    double Minv[36], e[6] = {0}, c[3] = {0.1, 0.98, 0.05}, cn = sqrt(0.01 + 0.9604 + 0.0025);
    invert(sys->M, Minv, n);
    for (size_t i = 0; i < 3; i++)
        e[3 + i] = c[i] / cn;
    full F = {n, Minv, sys->K, sys->C, e};
    const double h = 2e-6, T = 0.6;
    size_t steps = (size_t)llround(T / h), stride = (size_t)llround(1e-3 / h), nout = 601;
    double s[13] = {0}, k1[13], k2[13], k3[13], k4[13], tmp[13], y[13], tmp6[6];
    double *hist = malloc(nout * n * sizeof *hist);
    assert_non_null(hist);
    memcpy(hist, s, n * sizeof *s);
    for (size_t i = 1; i <= steps; i++) {
        double t = (double)(i - 1) * h;
        deriv(&F, t, s, k1, tmp6);
        for (size_t j = 0; j < 13; j++)
            y[j] = s[j] + 0.5 * h * k1[j];
        deriv(&F, t + 0.5 * h, y, k2, tmp6);
        for (size_t j = 0; j < 13; j++)
            y[j] = s[j] + 0.5 * h * k2[j];
        deriv(&F, t + 0.5 * h, y, k3, tmp6);
        for (size_t j = 0; j < 13; j++)
            y[j] = s[j] + h * k3[j];
        deriv(&F, t + h, y, k4, tmp6);
        for (size_t j = 0; j < 13; j++)
            s[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
        if (i % stride == 0)
            memcpy(hist + (i / stride) * n, s, n * sizeof *s);
    }
    (void)tmp;
    double amp[6] = {0}, row[1 + 6 + 18];
    for (size_t i = 0; i < nout; i++)
        for (size_t k = 0; k < n; k++)
            amp[k] = fmax(amp[k], fabs(hist[i * n + k]));
    assert_int_equal(vo_events_nrows(a->events, 0), nout);
    for (size_t i = 0; i < nout; i++) {
        vo_events_row(a->events, 0, i, row);
        for (size_t k = 0; k < n; k++)
            assert_close(row[1 + k], hist[i * n + k], 1e-6 * amp[k], "DOF row", i * n + k);
    }
    const vo_event_result *r = vo_events_get(a->events, 0);
    for (size_t k = 0; k < 3; k++) {
        assert_true(r->bodies[0].peak_translation[k] >= amp[k] * (1 - 1e-6));
        assert_true(r->bodies[0].peak_rotation[k] >= amp[3 + k] * (1 - 1e-6));
        assert_true(r->bodies[0].peak_rotation[k] <= amp[3 + k] * (1 + 1e-3));
    }
    free(hist);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* ---- a held torque settles at the static solution of the same load --------------------- */

static void constant_torque_event_should_settle_at_the_static_solution(void **state)
{
    (void)state;
    vibopt_problem *p = load(
        "vibopt: 1\n"
        "bodies:\n"
        "  - {name: pt, mass: 143.5 kg, cog: [0.02, -0.03, 0.05],\n"
        "     inertia: {Ixx: 9.1, Iyy: 6.2, Izz: 8.4, Ixy: 0.41, Ixz: -0.73, Iyz: 0.22}}\n"
        "mounts:\n"
        "  - {name: m1, position: [0.21, -0.33, 0.14], stiffness: [180e3, 130e3, 260e3],\n"
        "     damping: [3100, 2600, 6200], curves: {w: [[-0.012, -7600], [-0.004, -1040],\n"
        "     [0, 0], [0.004, 1040], [0.012, 5400]]}}\n"
        "  - {name: m2, position: [-0.05, 0.37, 0.11], orientation: [-20 deg, 0, 0],\n"
        "     stiffness: [150e3, 90e3, 210e3], damping: [1500, 900, 3000]}\n"
        "  - {name: m3, position: [-0.31, 0.06, -0.24], stiffness: [300e3, 40e3, 40e3],\n"
        "     damping: [6000, 500, 500], curves: {u: {snubber: {gap: [-0.003, 0.002], rate: 2e6}}}}\n"
        "engine: {cylinders: 4, crank_axis: y}\n"
        "loads:\n"
        "  - {name: idle, gravity: true, crank_torque: -310 N*m}\n"
        "  - {name: full, gravity: true, crank_torque: -1410 N*m}\n"
        "events:\n"
        "  - {name: held, start: idle, crank_torque: [[0 s, 0 N*m], [0.02 s, -1100 N*m]],\n"
        "     duration: 3 s, output_step: 10 ms}\n");
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    /* the shocks alone selected: the events' start equilibria are solved all the same */
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_SHOCK), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_true(vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_STATIC);
    const vibopt_static_case *s0 = vibopt_static_get(vibopt_analysis_static(a), 0);
    const vibopt_static_case *s1 = vibopt_static_get(vibopt_analysis_static(a), 1);
    size_t nr = vo_events_nrows(a->events, 0);
    assert_int_equal(nr, 301);
    double row[1 + 6 + 18], scale = 0;
    vo_events_row(a->events, 0, nr - 1, row);
    assert_close(row[0], 3, 1e-12, "last row's time", 0);
    for (size_t k = 0; k < 6; k++)
        scale = fmax(scale, fabs(s1->q[k] - s0->q[k]));
    assert_true(scale > 1e-4);
    for (size_t k = 0; k < 6; k++)
        assert_close(s0->q[k] + row[1 + k], s1->q[k], 1e-6 * scale, "settled DOF", k);
    /* the settled force of each mount is the static one of the full load */
    for (size_t m = 0; m < 3; m++)
        for (size_t ax = 0; ax < 3; ax++) {
            double fs = s1->mounts[m].force[ax], fe = row[1 + 6 + 9 + 3 * m + ax];
            assert_close(fe, fs, 1e-6 * fmax(1, fabs(fs)) + 1e-3, "settled force", 3 * m + ax);
        }
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* ---- the crank angle ------------------------------------------------------------------- */

static void crank_angle_should_be_the_exact_integral_of_the_speed(void **state)
{
    (void)state;
    vibopt_problem *p = load(COUPLED);
    const vo_event *e = &p->events[0];
    /* [0, 0.15]: 0 -> 250 rpm; [0.15, 0.4]: 250 -> 850; [0.4, 0.6]: 850 -> 750; then 750 */
    double rev015 = 0.5 * 250.0 / 60 * 0.15, rev04 = rev015 + 0.5 * (250.0 + 850.0) / 60 * 0.25;
    double rev06 = rev04 + 0.5 * (850.0 + 750.0) / 60 * 0.2, rev1 = rev06 + 750.0 / 60 * 0.4;
    assert_close(vo_event_angle(e, 0.15), 2 * PI * rev015, 1e-12, "theta(0.15)", 0);
    assert_close(vo_event_angle(e, 0.4), 2 * PI * rev04, 1e-12, "theta(0.4)", 0);
    assert_close(vo_event_angle(e, 0.6), 2 * PI * rev06, 1e-12, "theta(0.6)", 0);
    assert_close(vo_event_angle(e, 1.0), 2 * PI * rev1, 1e-11, "theta(1.0)", 0);
    double t = 0.27, n = 250 + 600 * (t - 0.15) / 0.25;
    double th = 2 * PI * (rev015 + 0.5 * (250.0 + n) / 60 * (t - 0.15));
    assert_close(vo_event_angle(e, t), th, 1e-12, "theta(0.27)", 0);
    double T = 180 + (110.0 - 180) * (n - 250) / 600;
    assert_close(vo_event_moment(e, t), T * sin(2 * th), 1e-9, "M(0.27)", 0);
    vibopt_problem_free(p);
}

/* ---- the optimiser holds a design to its tip-in travel -------------------------------- */

/* Softer mounts isolate the 2nd-order torque better (the isolation term falls with the
 * scale); the lightly damped ramp overshoots the static deflection, so the event's travel,
 * not a static load's, decides how soft the mounts may go. */
static const char *const OPT_EVENTS =
    "harmonics:\n"
    "  - {name: h2, body: pt, order: 2, speed: [1500 rpm, 3000 rpm], points: 21,\n"
    "     crank_torque: 50 N*m}\n"
    "events:\n"
    "  - {name: tip-in, crank_torque: [[0 s, 0 N*m], [0.02 s, 600 N*m]], duration: 0.4 s}\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.2, max: 2}\n"
    "  objective: {isolation: {harmonic: h2}}\n"
    "  optimizer: {starts: 2, max_evaluations: 300, seed: 3}\n";

static double event_travel(const vibopt_problem *p)
{
    vibopt_analysis *a = analyse(p);
    double u = vo_events_get(a->events, 0)->max_travel_used;
    vibopt_analysis_free(a);
    return u;
}

static void optimiser_should_hold_the_design_to_its_event_travel(void **state)
{
    (void)state;
    char text[8192], both[8400];
    snprintf(text, sizeof text, "%s%s", block_text(", damping: [200, 200, 300], travel: [10 mm, "
                                                   "10 mm, 4 mm]", ""), OPT_EVENTS);
    snprintf(both, sizeof both, "%s  constraints: {travel: {events: [tip-in], max: 100%%}}\n",
             text);
    /* without the constraint the softest design goes far past its travel */
    vibopt_problem *p = load(text);
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
    double free_travel = event_travel(vibopt_optimize_design(h));
    assert_true(free_travel > 1.5);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
    /* with it the optimum sits on the limit: active, and held */
    p = load(both);
    h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    assert_true(r->feasible);
    double u = event_travel(vibopt_optimize_design(h));
    assert_true(u <= 1 + 1e-4);
    assert_true(u > 0.99);
    /* and it is the event that binds: the held torque's static deflection A theta =
     * 600 / (4 s KW A) uses well under the 4 mm */
    double sc = r->vars[0].final, u_static = 600 / (4 * sc * KW * A) / 0.004;
    assert_true(sc > 0.2 + 1e-3 && u_static < 0.8 * u);
    assert_true(r->final.nchecks >= 1);
    assert_close(r->final.checks[0].value, u, 1e-9, "the check is the event's travel", 0);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* The objective's transmitted_force and travel checks over an event are the analysis'
 * peaks of the same design. */
static void constraints_should_read_the_event_peaks(void **state)
{
    (void)state;
    char text[8400];
    snprintf(text, sizeof text, "%s%s  constraints:\n"
             "    transmitted_force: {events: [tip-in], max: 2000 N}\n"
             "    travel: {events: [tip-in], max: 100%%}\n",
             block_text(", damping: [200, 200, 300], travel: [10 mm, 10 mm, 4 mm]", ""),
             OPT_EVENTS);
    vibopt_problem *p = load(text);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *res = vibopt_objective_get(o);
    vibopt_analysis *a = analyse(p);
    const vo_event_result *r = vo_events_get(a->events, 0);
    double fpk = 0;
    for (size_t m = 0; m < 4; m++)
        for (size_t ax = 0; ax < 3; ax++)
            fpk = fmax(fpk, r->mounts[m].peak_force[ax]);
    int seen = 0;
    for (size_t k = 0; k < res->nchecks; k++) {
        const vibopt_check *c = &res->checks[k];
        if (c->cons == VIBOPT_CONS_TRANSMITTED_FORCE) {
            assert_close(c->value, fpk, 1e-9 * fpk, "transmitted_force", k);
            assert_string_equal(c->subject, "tip-in");
            assert_int_equal(c->satisfied, fpk <= 2000);
            seen |= 1;
        } else if (c->cons == VIBOPT_CONS_TRAVEL) {
            assert_close(c->value, r->max_travel_used, 1e-12, "travel", k);
            seen |= 2;
        }
    }
    assert_int_equal(seen, 3);
    assert_true(fpk > 1000);   /* the force check is a real one: about 600 N*m / (2 A) */
    vibopt_analysis_free(a);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* start: default the event's operating_point, itself default the top-level one. */
static void start_should_default_to_the_operating_point(void **state)
{
    (void)state;
    vibopt_problem *p = load(block_text("",
        "loads:\n  - {name: weight, gravity: true}\n  - {name: pre, crank_torque: 155 N*m}\n"
        "operating_point: weight\n"
        "events:\n"
        "  - {name: a, crank_torque: [[0 s, 0 N*m], [0.1 s, 10 N*m]], duration: 0.2 s}\n"
        "  - {name: b, operating_point: pre, crank_torque: [[0 s, 1 N*m]], duration: 0.2 s}\n"
        "  - {name: c, start: none, crank_torque: [[0 s, 1 N*m]], duration: 0.2 s}\n"
        "  - {name: d, operating_point: none, start: pre, crank_torque: [[0 s, 1 N*m]],\n"
        "     duration: 0.2 s}\n"));
    assert_int_equal(p->nevents, 4);
    assert_int_equal(p->events[0].start, 0);
    assert_int_equal(p->events[0].op, 0);
    assert_int_equal(p->events[1].start, 1);
    assert_int_equal(p->events[1].op, 1);
    assert_true(p->events[2].start == VO_NONE && p->events[2].op == 0);
    assert_true(p->events[3].start == 1 && p->events[3].op == VO_NONE);
    assert_int_equal(p->events[0].body, 0);
    assert_close(p->events[0].step, 1e-3, 0, "default output_step", 0);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(event_should_match_the_closed_form_ramp_response_undamped),
        cmocka_unit_test(event_should_match_rk4_damped_ramp),
        cmocka_unit_test(event_should_match_rk4_damped_ramp_through_a_rigid_attachment),
        cmocka_unit_test(event_on_an_attached_mount_should_match_the_series_rate),
        cmocka_unit_test(event_on_damped_series_pairs_should_match_an_rk4_with_the_nodes),
        cmocka_unit_test(event_should_match_rk4_in_the_snubbers_from_a_start_load),
        cmocka_unit_test(order_event_should_match_rk4_on_a_linear_model),
        cmocka_unit_test(constant_torque_event_should_settle_at_the_static_solution),
        cmocka_unit_test(crank_angle_should_be_the_exact_integral_of_the_speed),
        cmocka_unit_test(optimiser_should_hold_the_design_to_its_event_travel),
        cmocka_unit_test(constraints_should_read_the_event_peaks),
        cmocka_unit_test(start_should_default_to_the_operating_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
