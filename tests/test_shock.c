/* test_shock.c: shock peaks against closed forms and an independent direct integration. */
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
#include <unistd.h>
#include <lapacke.h>
#include "vibopt/assemble.h"
#include "vibopt/shock.h"
#include "vibopt/objective.h"
#include "solve/assemble_impl.h"
#include "output/csv.h"
#include "output/results_impl.h"
#include "output/summary.h"
#include "fixture.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define G0 9.80665

static void assert_rel(double got, double want, double rtol, const char *what)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= rtol)) {
        print_error("%s: got %.10g want %.10g (rel err %.3g > %.3g)\n", what, got, want, err,
                    rtol);
        fail();
    }
}

/* One body whose vertical mode is decoupled: 4 equal mounts symmetric about the COG in
 * the COG plane. kz per mount; total vertical stiffness 4 kz. */
static vibopt_problem *sdof_problem(double kz, double zeta)
{
    vibopt_problem *p = fx_problem(1, 4);
    double m = 250;
    fx_body(p, 0, "engine", m, 0.1, -0.05, 0.3, 45, 80, 110);
    for (size_t i = 0; i < 4; i++) {
        double pos[3] = {0.1 + (i & 1 ? 0.25 : -0.25), -0.05 + (i & 2 ? 0.2 : -0.2), 0.3};
        double k[3] = {150e3, 170e3, kz};
        double cz = 2 * zeta * sqrt(4 * kz * m) / 4;
        double c[3] = {0, 0, cz};
        fx_mount(p, i, i == 0 ? "front-left" : i == 1 ? "front-right" : i == 2 ? "rear-left"
                                                                             : "rear-right",
                 0, VO_GROUND, pos, k, c);
    }
    return p;
}

typedef struct run {
    vibopt_system *s;
    vibopt_shock *w;
} run;

static run run_all(vibopt_problem *p)
{
    run r;
    r.s = vibopt_system_create(p);
    assert_non_null(r.s);
    assert_int_equal(vibopt_system_run(r.s, p), VIBOPT_OK);
    r.w = vibopt_shock_create(p);
    assert_non_null(r.w);
    vibopt_status st = vibopt_shock_plan(r.w, p, r.s);
    if (st != VIBOPT_OK)
        print_error("plan: %s\n", vibopt_shock_errmsg(r.w));
    assert_int_equal(st, VIBOPT_OK);
    for (size_t i = 0; i < p->nshocks; i++)
        assert_int_equal(vibopt_shock_run(r.w, p, i), VIBOPT_OK);
    return r;
}

static void run_free(run *r)
{
    vibopt_shock_free(r->w);
    vibopt_system_free(r->s);
}

/* Undamped SDOF, base half-sine a = P sin(W t) on [0, T], relative z'' + w^2 z = -a:
 *   z = -P / (w^2 - W^2) (sin W t - (W / w) sin w t)         for t <= T (W != w)
 *   z = -P / (2 w^2) (sin w t - w t cos w t)                  for W == w
 * then free vibration of amplitude sqrt(z(T)^2 + (z'(T) / w)^2). Forced-era peak by dense
 * evaluation of the closed form. */
static double halfsine_z(double P, double W, double w, double t, double *zd)
{
    if (fabs(W - w) < 1e-12 * w) {
        *zd = -P / (2 * w * w) * (w * cos(w * t) - w * cos(w * t) + w * w * t * sin(w * t));
        return -P / (2 * w * w) * (sin(w * t) - w * t * cos(w * t));
    }
    double f = -P / (w * w - W * W);
    *zd = f * (W * cos(W * t) - W * cos(w * t));
    return f * (sin(W * t) - W / w * sin(w * t));
}

static double halfsine_peak(double P, double T, double w, double *tpk)
{
    double W = M_PI / T, best = 0, zd;
    *tpk = 0;
    size_t N = 400000;
    for (size_t i = 1; i <= N; i++) {
        double t = T * (double)i / (double)N, z = fabs(halfsine_z(P, W, w, t, &zd));
        if (z > best) {
            best = z;
            *tpk = t;
        }
    }
    double zT = halfsine_z(P, W, w, T, &zd);
    double res = sqrt(zT * zT + zd * zd / (w * w));
    if (res > best) {
        /* first crest of zT cos w(t-T) + zd/w sin w(t-T) */
        double ph = atan2(zd / w, zT);
        double tau = ph >= 0 ? ph / w : (ph + M_PI) / w;
        best = res;
        *tpk = T + tau;
    }
    return best;
}

static void check_halfsine(double T_over_period)
{
    double kz = 300e3, m = 250, w = sqrt(4 * kz / m), P = 10 * G0;
    double T = T_over_period * 2 * M_PI / w;
    vibopt_problem *p = sdof_problem(kz, 0);
    vo_shock *sh = fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, P, T, 0, 0, 1, 0);
    sh->t_end = T + 3 * 2 * M_PI / w;
    run r = run_all(p);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    assert_true(res->valid);
    double tpk, want = halfsine_peak(P, T, w, &tpk);
    assert_rel(res->bodies[0].peak_translation[2], want, 1e-8, "body z peak");
    for (size_t i = 0; i < 4; i++)
        assert_rel(res->mounts[i].peak_deflection[2], want, 1e-8, "mount w peak");
    /* undamped free vibration repeats its crest every period: any of them may be reported */
    double Tn = 2 * M_PI / w, dtp = res->bodies[0].time_of_translation[2] - tpk;
    if (tpk > T)
        dtp = fmod(fabs(dtp) + 0.25 * Tn, 0.5 * Tn) - 0.25 * Tn;   /* crests of |z| */
    if (!(fabs(dtp) < 1e-5 * Tn))
        print_error("time of peak %.9g want %.9g (+k Tn %.9g)\n", res->bodies[0].time_of_translation[2], tpk, Tn);
    assert_true(fabs(dtp) < 1e-5 * Tn);
    /* decoupled: no lateral or rotational response */
    assert_true(res->bodies[0].peak_translation[0] < 1e-9 * want);
    assert_true(res->bodies[0].peak_rotation[0] < 1e-8 * want);
    run_free(&r);
    vibopt_problem_free(p);
}

static void shock_should_match_undamped_halfsine_short_pulse(void **state)
{
    (void)state;
    check_halfsine(0.2);    /* residual era peak */
}

static void shock_should_match_undamped_halfsine_long_pulse(void **state)
{
    (void)state;
    check_halfsine(2.37);   /* forced era peak */
}

static void shock_should_not_divide_by_zero_at_pulse_resonance(void **state)
{
    (void)state;
    check_halfsine(0.5);    /* W == w exactly: undamped resonance with the pulse */
}

static void shock_should_give_twice_static_for_long_rectangular_pulse(void **state)
{
    (void)state;
    double kz = 300e3, m = 250, w = sqrt(4 * kz / m), P = 7.3 * G0;
    vibopt_problem *p = sdof_problem(kz, 0);
    fx_add_shock(p, "rect", VO_PULSE_RECTANGULAR, P, 2.2 * 2 * M_PI / w, 0, 0, -1, 0);
    run r = run_all(p);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    assert_rel(res->mounts[0].peak_deflection[2], 2 * P / (w * w), 1e-6, "2a/w^2");
    /* first maximum of a/w^2 (1 - cos w t) at t = pi / w */
    assert_true(fabs(res->mounts[0].time_of_peak[2] - M_PI / w) < 1e-4 / w);
    run_free(&r);
    vibopt_problem_free(p);
}

static void shock_should_match_damped_sdof_step_response(void **state)
{
    (void)state;
    /* damped step (long rectangle): peak 1 + exp(-zeta pi / sqrt(1 - zeta^2)) times a/w^2 */
    double kz = 250e3, m = 250, w = sqrt(4 * kz / m), P = 3.1 * G0, zeta = 0.137;
    vibopt_problem *p = sdof_problem(kz, zeta);
    fx_add_shock(p, "step", VO_PULSE_RECTANGULAR, P, 5 * 2 * M_PI / w, 0, 0, 1, 1);
    run r = run_all(p);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    double want = P / (w * w) * (1 + exp(-zeta * M_PI / sqrt(1 - zeta * zeta)));
    assert_rel(res->bodies[0].peak_translation[2], want, 1e-6, "damped overshoot");
    assert_rel(res->bodies[0].time_of_translation[2], M_PI / (w * sqrt(1 - zeta * zeta)), 1e-5,
               "time of overshoot");
    run_free(&r);
    vibopt_problem_free(p);
}

/* ---- coupled, non-proportionally damped: independent RK4 on the second-order form ---- */

static vibopt_problem *coupled_problem(void)
{
    vibopt_problem *p = fx_problem(2, 6);
    fx_body(p, 0, "engine", 183.5, 0.02, 0.01, 0.11, 21.3, 34.7, 29.1);
    p->bodies[0].J[1] = p->bodies[0].J[3] = -1.7;   /* a product of inertia */
    fx_body(p, 1, "gearbox", 61.2, 0.45, -0.03, 0.05, 3.1, 4.4, 2.9);
    const double pos[5][3] = {{0.23, 0.19, -0.07}, {0.21, -0.17, -0.05}, {-0.24, 0.02, 0.03},
                              {0.61, 0.12, -0.02}, {0.35, 0.0, 0.1}};
    const double k[5][3] = {{152e3, 133e3, 301e3}, {141e3, 161e3, 287e3}, {97e3, 88e3, 210e3},
                            {61e3, 55e3, 120e3}, {400e3, 350e3, 500e3}};
    const double c[5][3] = {{310, 280, 950}, {120, 90, 300}, {800, 60, 1200},
                            {40, 210, 90}, {150, 700, 80}};
    for (size_t i = 0; i < 5; i++)
        fx_mount(p, i, i == 4 ? "coupling" : i == 3 ? "gb" : i == 0 ? "fl" : i == 1 ? "fr" : "rr",
                 i == 3 ? 1 : 0, VO_GROUND, pos[i], k[i], c[i]);
    p->mounts[4].to = 1;   /* body to body */
    const double pos6[3] = {0.63, -0.16, 0.04}, k6[3] = {50e3, 45e3, 90e3}, c6[3] = {60, 30, 20};
    fx_mount(p, 5, "gb2", 1, VO_GROUND, pos6, k6, c6);
    p->mounts[0].orient[0] = 0.21;
    p->mounts[1].orient[1] = -0.33;
    p->mounts[2].orient[2] = 0.52;
    p->mounts[3].orient[0] = 0.1;
    p->mounts[3].orient[2] = -0.4;
    return p;
}

typedef struct rk_sys {
    size_t n;
    double *MiK, *MiC, *Mig;   /* M^-1 K, M^-1 C (column-major), M^-1 g */
} rk_sys;

static double pulse_accel(const vo_shock *sh, double t)
{
    double T = sh->duration, P = sh->peak;
    if (sh->pulse == VO_PULSE_TABLE) {
        const double *tt = sh->table_t, *aa = sh->table_a;
        if (t < tt[0] || t > tt[sh->ntable - 1])
            return 0;
        for (size_t i = 0; i + 1 < sh->ntable; i++)
            if (t <= tt[i + 1])
                return aa[i] + (aa[i + 1] - aa[i]) * (t - tt[i]) / (tt[i + 1] - tt[i]);
        return 0;
    }
    if (t > T || t < 0)
        return 0;
    switch (sh->pulse) {
    case VO_PULSE_HALF_SINE: return P * sin(M_PI * t / T);
    case VO_PULSE_RECTANGULAR: return P;
    case VO_PULSE_TRIANGULAR: return t < T / 2 ? 2 * P * t / T : 2 * P * (T - t) / T;
    case VO_PULSE_SAWTOOTH: return P * t / T;
    default: return 0;
    }
}

static void rk_rhs(const rk_sys *rs, const vo_shock *sh, double t, const double *z, double *dz)
{
    size_t n = rs->n;
    double a = pulse_accel(sh, t);
    for (size_t i = 0; i < n; i++) {
        dz[i] = z[n + i];
        double s = rs->Mig[i] * a;
        for (size_t j = 0; j < n; j++)
            s -= rs->MiK[j * n + i] * z[j] + rs->MiC[j * n + i] * z[n + j];
        dz[n + i] = s;
    }
}

/* Peaks by RK4 with step h, every step sampled (plus a parabola through the top three). */
static void rk_peaks(const vibopt_problem *p, const vibopt_system *s, size_t si, double h,
                     double t_end, double *peak)
{
    size_t n = s->n, no = n + 3 * p->nmounts;
    rk_sys rs = {n, malloc(n * n * sizeof(double)), malloc(n * n * sizeof(double)),
                 malloc(n * sizeof(double))};
    double *Mf = malloc(n * n * sizeof(double));
    memcpy(Mf, s->M, n * n * sizeof(double));
    memcpy(rs.MiK, s->K, n * n * sizeof(double));
    memcpy(rs.MiC, s->C, n * n * sizeof(double));
    const vo_shock *sh = &p->shocks[si];
    for (size_t b = 0; b < p->nbodies; b++)
        for (size_t a = 0; a < 6; a++)
            rs.Mig[6 * b + a] = a < 3 ? (sh->input_force ? 1 : -1) * p->bodies[b].mass * sh->dir[a] : 0;
    lapack_int ln = (lapack_int)n;
    assert_int_equal(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', ln, Mf, ln), 0);
    LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', ln, ln, Mf, ln, rs.MiK, ln);
    LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', ln, ln, Mf, ln, rs.MiC, ln);
    LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', ln, 1, Mf, ln, rs.Mig, ln);
    double *z = calloc(2 * n, sizeof(double)), *k1 = malloc(2 * n * sizeof(double)),
           *k2 = malloc(2 * n * sizeof(double)), *k3 = malloc(2 * n * sizeof(double)),
           *k4 = malloc(2 * n * sizeof(double)), *zt = malloc(2 * n * sizeof(double));
    double *prev2 = calloc(no, sizeof(double)), *prev = calloc(no, sizeof(double)),
           *cur = calloc(no, sizeof(double));
    for (size_t k = 0; k < no; k++)
        peak[k] = 0;
    size_t steps = (size_t)ceil(t_end / h);
    h = t_end / (double)steps;
    for (size_t it = 0; it < steps; it++) {
        double t = (double)it * h;
        rk_rhs(&rs, sh, t, z, k1);
        for (size_t i = 0; i < 2 * n; i++) zt[i] = z[i] + 0.5 * h * k1[i];
        rk_rhs(&rs, sh, t + 0.5 * h, zt, k2);
        for (size_t i = 0; i < 2 * n; i++) zt[i] = z[i] + 0.5 * h * k2[i];
        rk_rhs(&rs, sh, t + 0.5 * h, zt, k3);
        for (size_t i = 0; i < 2 * n; i++) zt[i] = z[i] + h * k3[i];
        rk_rhs(&rs, sh, t + h, zt, k4);
        for (size_t i = 0; i < 2 * n; i++)
            z[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        for (size_t k = 0; k < n; k++)
            cur[k] = z[k];
        for (size_t m = 0; m < p->nmounts; m++)
            vo_mount_local(p, &p->mounts[m], z, cur + n + 3 * m);
        for (size_t k = 0; k < no; k++) {
            double a0 = fabs(prev2[k]), a1 = fabs(prev[k]), a2 = fabs(cur[k]);
            if (it >= 2 && a1 >= a0 && a1 >= a2) {
                double den = a0 - 2 * a1 + a2;
                double v = den != 0 ? a1 - 0.125 * (a2 - a0) * (a2 - a0) / den : a1;
                peak[k] = fmax(peak[k], v);
            }
            peak[k] = fmax(peak[k], a2);
            prev2[k] = prev[k];
            prev[k] = cur[k];
        }
    }
    free(rs.MiK); free(rs.MiC); free(rs.Mig); free(Mf);
    free(z); free(k1); free(k2); free(k3); free(k4); free(zt);
    free(prev2); free(prev); free(cur);
}

static void check_against_rk4(vibopt_problem *p, double rtol)
{
    run r = run_all(p);
    size_t n = r.s->n, no = n + 3 * p->nmounts;
    double *peak = malloc(no * sizeof(double));
    for (size_t si = 0; si < p->nshocks; si++) {
        const vibopt_shock_result *res = vibopt_shock_get(r.w, si);
        rk_peaks(p, r.s, si, 2e-5, res->t_end, peak);
        double scale = 0;
        for (size_t k = 0; k < no; k++)
            scale = fmax(scale, peak[k]);
        for (size_t b = 0; b < p->nbodies; b++)
            for (size_t a = 0; a < 3; a++) {
                double wt = peak[6 * b + a], wr = peak[6 * b + 3 + a];
                if (wt > 1e-3 * scale)
                    assert_rel(res->bodies[b].peak_translation[a], wt, rtol, "translation");
                if (wr > 1e-3 * scale)
                    assert_rel(res->bodies[b].peak_rotation[a], wr, rtol, "rotation");
            }
        for (size_t m = 0; m < p->nmounts; m++)
            for (size_t a = 0; a < 3; a++) {
                double want = peak[n + 3 * m + a];
                if (want > 1e-3 * scale)
                    assert_rel(res->mounts[m].peak_deflection[a], want, rtol, "mount");
            }
    }
    free(peak);
    run_free(&r);
}

static void shock_should_match_direct_integration_with_nonproportional_damping(void **state)
{
    (void)state;
    vibopt_problem *p = coupled_problem();
    fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, 12 * G0, 0.011, 0.3, -0.2, 1, 0);
    fx_add_shock(p, "tri", VO_PULSE_TRIANGULAR, 8 * G0, 0.031, 1, 0.4, 0.1, 0);
    fx_add_shock(p, "saw", VO_PULSE_SAWTOOTH, 15 * G0, 0.018, 0, 1, 0, 1);
    vo_shock *rc = fx_add_shock(p, "rect", VO_PULSE_RECTANGULAR, 4 * G0, 0.2, -0.5, 0, 1, 0);
    rc->t_end = 0.6;
    check_against_rk4(p, 1e-3);
    vibopt_problem_free(p);
}

static void shock_should_match_direct_integration_when_overdamped(void **state)
{
    (void)state;
    vibopt_problem *p = coupled_problem();
    for (size_t m = 0; m < p->nmounts; m++)
        for (int a = 0; a < 3; a++)
            p->mounts[m].c[a] *= 25.0 + 3.0 * (double)m;   /* some modes overdamped */
    fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, 12 * G0, 0.011, 0.3, -0.2, 1, 0);
    vo_shock *rc = fx_add_shock(p, "rect", VO_PULSE_RECTANGULAR, 4 * G0, 0.05, 1, 0, 0.2, 1);
    rc->t_end = 0.4;
    check_against_rk4(p, 1e-3);
    vibopt_problem_free(p);
}

static void shock_should_match_direct_integration_for_a_table(void **state)
{
    (void)state;
    vibopt_problem *p = coupled_problem();
    vo_shock *sh = fx_add_shock(p, "rec", VO_PULSE_TABLE, 0, 0, 0.2, 0.1, -1, 0);
    double tt[7] = {0.002, 0.004, 0.0071, 0.0112, 0.015, 0.0193, 0.025};
    double aa[7] = {0, 45, 130, -20, 60, 10, 0};
    sh->ntable = 7;
    sh->table_t = malloc(sizeof tt);
    sh->table_a = malloc(sizeof aa);
    memcpy(sh->table_t, tt, sizeof tt);
    memcpy(sh->table_a, aa, sizeof aa);
    sh->duration = tt[6];
    check_against_rk4(p, 1e-3);
    vibopt_problem_free(p);
}

static void shock_table_should_equal_analytic_triangle(void **state)
{
    (void)state;
    vibopt_problem *p = coupled_problem();
    fx_add_shock(p, "tri", VO_PULSE_TRIANGULAR, 9 * G0, 0.02, 0.1, 0.3, 1, 0);
    vo_shock *sh = fx_add_shock(p, "tab", VO_PULSE_TABLE, 0, 0.02, 0.1, 0.3, 1, 0);
    sh->ntable = 3;
    sh->table_t = malloc(3 * sizeof(double));
    sh->table_a = malloc(3 * sizeof(double));
    sh->table_t[0] = 0, sh->table_t[1] = 0.01, sh->table_t[2] = 0.02;
    sh->table_a[0] = 0, sh->table_a[1] = 9 * G0, sh->table_a[2] = 0;
    p->shocks[0].t_end = sh->t_end = 0.8;
    run r = run_all(p);
    const vibopt_shock_result *a = vibopt_shock_get(r.w, 0), *b = vibopt_shock_get(r.w, 1);
    for (size_t m = 0; m < p->nmounts; m++)
        for (int k = 0; k < 3; k++)
            assert_rel(b->mounts[m].peak_deflection[k], a->mounts[m].peak_deflection[k], 1e-4,
                       "table vs triangle");
    run_free(&r);
    vibopt_problem_free(p);
}

static void shock_peaks_should_not_move_with_t_end_or_step(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    p->shocks[0].dir[0] = 0.6, p->shocks[0].dir[1] = 0, p->shocks[0].dir[2] = 0.8;
    run r = run_all(p);
    vibopt_shock_result a = *vibopt_shock_get(r.w, 0);
    vibopt_shock_mount_peak ma[4];
    memcpy(ma, a.mounts, sizeof ma);
    p->shocks[0].t_end = 1.7 * a.t_end;
    p->shocks[0].dt = a.dt_output / 3.1;
    assert_int_equal(vibopt_shock_run(r.w, p, 0), VIBOPT_OK);
    const vibopt_shock_result *b = vibopt_shock_get(r.w, 0);
    for (size_t m = 0; m < 4; m++)
        for (int k = 0; k < 3; k++)
            if (ma[m].peak_deflection[k] > 1e-6)
                assert_rel(b->mounts[m].peak_deflection[k], ma[m].peak_deflection[k], 5e-3,
                           "t_end change");
    run_free(&r);
    vibopt_problem_free(p);
}

/* Undamped: total energy is conserved after the pulse (response from vibopt_shock_response,
 * velocity by central differences of the exact displacement). */
static void shock_undamped_energy_should_be_conserved_after_pulse(void **state)
{
    (void)state;
    vibopt_problem *p = coupled_problem();
    for (size_t m = 0; m < p->nmounts; m++)
        memset(p->mounts[m].c, 0, sizeof p->mounts[m].c);
    fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, 10 * G0, 0.013, 0.2, 0.7, 0.5, 0);
    run r = run_all(p);
    size_t n = r.s->n;
    double *q = malloc(n * sizeof(double)), *qa = malloc(n * sizeof(double)),
           *qb = malloc(n * sizeof(double)), *v = malloc(n * sizeof(double));
    double E0 = -1, hh = 1e-6;
    for (int i = 0; i < 6; i++) {
        double t = 0.02 + 0.137 * i;
        assert_int_equal(vibopt_shock_response(r.w, 0, t, q, NULL), VIBOPT_OK);
        vibopt_shock_response(r.w, 0, t - hh, qa, NULL);
        vibopt_shock_response(r.w, 0, t + hh, qb, NULL);
        for (size_t k = 0; k < n; k++)
            v[k] = (qb[k] - qa[k]) / (2 * hh);
        double E = 0;
        for (size_t a = 0; a < n; a++)
            for (size_t b = 0; b < n; b++)
                E += 0.5 * (v[a] * r.s->M[b * n + a] * v[b] + q[a] * r.s->K[b * n + a] * q[b]);
        if (E0 < 0)
            E0 = E;
        assert_rel(E, E0, 1e-6, "energy");
    }
    free(q); free(qa); free(qb); free(v);
    run_free(&r);
    vibopt_problem_free(p);
}

static void shock_should_report_singular_stiffness(void **state)
{
    (void)state;
    vibopt_problem *p = sdof_problem(300e3, 0.05);
    for (size_t m = 0; m < 4; m++)
        p->mounts[m].k[0] = 0;   /* nothing holds x */
    fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, 10 * G0, 0.01, 0, 0, 1, 0);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_shock *w = vibopt_shock_create(p);
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_ESINGULAR);
    assert_true(strlen(vibopt_shock_errmsg(w)) > 0);
    assert_int_equal(vibopt_shock_run(w, p, 0), VIBOPT_EARG);
    vibopt_shock_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* A stiff bushing and a window of 10^6 s: the scan would need some 10^9 steps; it must
 * refuse with a message instead of running for hours. */
static void shock_should_refuse_a_scan_of_unbounded_work(void **state)
{
    (void)state;
    vibopt_problem *p = sdof_problem(300e3, 0.05);
    p->mounts[0].k[2] = 3e7;
    vo_shock *sh = fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, 10 * G0, 0.01, 0, 0, 1, 0);
    sh->t_end = 1e6;
    vibopt_system *s = vibopt_system_create(p);
    vibopt_system_run(s, p);
    vibopt_shock *w = vibopt_shock_create(p);
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_OK);
    assert_int_equal(vibopt_shock_run(w, p, 0), VIBOPT_ENUMERIC);
    assert_non_null(strstr(vibopt_shock_errmsg(w), "scan steps"));
    vibopt_shock_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* results.json's entry of shock idx, as text (malloc'd). */
static char *shock_json_text(const vibopt_problem *p, const vibopt_shock *w, size_t idx)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vo_json j;
    vo_json_init(&j, f, 0);
    vo_json_array_begin(&j, NULL);
    vo_results_shock_json(&j, p, w, idx);
    vo_json_array_end(&j);
    fclose(f);
    return buf;
}

/* The console summary of shock idx, as text (malloc'd). */
static char *shock_summary_text(const vibopt_problem *p, const vibopt_shock *w, size_t idx)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vo_summary_shock(f, p, w, idx);
    fclose(f);
    return buf;
}

static void shock_should_write_csv_json_and_summary(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    run r = run_all(p);
    char dir[] = "/tmp/vibopt-shock-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[VO_ERRMSG_MAX] = "";
    assert_int_equal(vo_csv_write_shock(p, r.w, 0, dir, err), VIBOPT_OK);
    char path[512];
    snprintf(path, sizeof path, "%s/shock-vertical-shock.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "t,engine.x,engine.y,engine.z,engine.rx"));
    assert_non_null(strstr(line, "front-left.u,front-left.v,front-left.w"));
    size_t rows = 0;
    double maxw = 0, t = 0, vals[19];
    while (fgets(line, sizeof line, f)) {
        char *s = line;
        for (int k = 0; k < 19; k++)
            vals[k] = strtod(s, &s), s += (*s == ',');
        t = vals[0];
        maxw = fmax(maxw, fabs(vals[9]));   /* front-left.w */
        rows++;
    }
    fclose(f);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    assert_true(rows > 50 && rows <= 20001);
    assert_rel(t, res->t_end, 1e-8, "last row at t_end");
    /* sampled history never exceeds the refined peak, and comes close to it */
    assert_true(maxw <= res->mounts[0].peak_deflection[2] * (1 + 1e-9));
    assert_true(maxw >= 0.97 * res->mounts[0].peak_deflection[2]);
    remove(path);
    rmdir(dir);

    char *buf = shock_json_text(p, r.w, 0);
    assert_non_null(strstr(buf, "\"name\":\"vertical-shock\""));
    assert_non_null(strstr(buf, "\"csv\":\"shock-vertical-shock.csv\""));
    assert_non_null(strstr(buf, "\"peak_deflection\":["));
    assert_non_null(strstr(buf, "\"utilisation\":["));
    assert_non_null(strstr(buf, "\"peak_rotation\":["));
    free(buf);
    buf = shock_summary_text(p, r.w, 0);
    assert_non_null(strstr(buf, "front-left"));
    assert_non_null(strstr(buf, "travel used"));
    free(buf);
    run_free(&r);
    vibopt_problem_free(p);
}

/* Every shock keeps its own response: sampling shock 0 after shock 1 has run gives the
 * numbers it gave right after its own run (the CSV writer samples every shock after the
 * analysis has run them all); a new plan drops them, and an unrun shock is refused. */
static void shock_response_should_stay_available_for_every_shock(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_add_shock(p, "side-kick", VO_PULSE_TRIANGULAR, 4.7 * G0, 0.023, 0.31, 0.95, 0, 0);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_shock *w = vibopt_shock_create(p);
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_OK);
    assert_int_equal(vibopt_shock_response(w, 0, 0.0137, NULL, NULL), VIBOPT_EARG);
    char err[VO_ERRMSG_MAX] = "";
    assert_int_equal(vo_csv_write_shock(p, w, 0, "/tmp", err), VIBOPT_EARG);
    double q0[6], d0[12], q1[6], d1[12];
    assert_int_equal(vibopt_shock_run(w, p, 0), VIBOPT_OK);
    assert_int_equal(vibopt_shock_response(w, 0, 0.0137, q0, d0), VIBOPT_OK);
    assert_int_equal(vibopt_shock_run(w, p, 1), VIBOPT_OK);
    assert_int_equal(vibopt_shock_response(w, 0, 0.0137, q1, d1), VIBOPT_OK);
    for (int k = 0; k < 6; k++)
        assert_true(q1[k] == q0[k]);
    for (int k = 0; k < 12; k++)
        assert_true(d1[k] == d0[k]);
    assert_true(fabs(q0[2]) > 1e-5);   /* the vertical shock moves z */
    assert_int_equal(vibopt_shock_response(w, 1, 0.0137, q1, NULL), VIBOPT_OK);
    assert_true(fabs(q1[1]) > 1e-5);   /* the side kick moves y */
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_OK);
    assert_int_equal(vibopt_shock_response(w, 0, 0.0137, q1, NULL), VIBOPT_EARG);
    vibopt_shock_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* A shock beyond the travel is marked FAIL on the console, results.json names the share
 * peak_travel_used (contract 6.3), and the CSV holds every mount's elastic force -k d. */
static void shock_outputs_should_mark_travel_and_hold_mount_forces(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    run r = run_all(p);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    assert_true(res->mounts[0].utilisation[2] > 1);   /* 10 g on 6 mm: beyond the travel */
    char *buf = shock_summary_text(p, r.w, 0);
    assert_non_null(strstr(buf, "FAIL (exceeds travel)"));
    free(buf);
    buf = shock_json_text(p, r.w, 0);
    assert_non_null(strstr(buf, "\"peak_travel_used\":["));
    free(buf);
    char dir[] = "/tmp/vibopt-shock-XXXXXX", err[VO_ERRMSG_MAX] = "", path[512];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(vo_csv_write_shock(p, r.w, 0, dir, err), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/shock-vertical-shock.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[8192];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "rear-right.w,front-left.force_u,front-left.force_v,front-left.force_w"));
    size_t rows = 0;
    while (fgets(line, sizeof line, f)) {
        double v[31];
        char *s = line;
        for (int k = 0; k < 31; k++)
            v[k] = strtod(s, &s), s += (*s == ',');
        /* front-left.w is column 9, its force_w column 21 */
        assert_true(fabs(v[21] + 300e3 * v[9]) <= 1e-6 * fmax(1, fabs(v[21])));
        rows++;
    }
    assert_true(rows > 50);
    fclose(f);
    remove(path);
    rmdir(dir);
    run_free(&r);
    vibopt_problem_free(p);
}

/* ---- both sides of the travel --------------------------------------------------------- */

/* Signed extremes of the undamped half-sine response (halfsine_z): the forced era by dense
 * evaluation of the closed form, then free vibration of amplitude A, which reaches +A and
 * -A within every period after the pulse. */
static void halfsine_extremes(double P, double T, double w, double *zmax, double *zmin)
{
    double W = M_PI / T, zd;
    *zmax = 0;
    *zmin = 0;
    size_t N = 400000;
    for (size_t i = 1; i <= N; i++) {
        double z = halfsine_z(P, W, w, T * (double)i / (double)N, &zd);
        *zmax = fmax(*zmax, z);
        *zmin = fmin(*zmin, z);
    }
    double zT = halfsine_z(P, W, w, T, &zd), A = sqrt(zT * zT + zd * zd / (w * w));
    *zmax = fmax(*zmax, A);
    *zmin = fmin(*zmin, -A);
}

static void set_travel(vo_mount *mt, int a, double lo, double hi)
{
    mt->has_travel = 1;
    mt->limits.lo[a] = lo;
    mt->limits.hi[a] = hi;
    mt->travel[a] = fmin(-lo, hi);
}

/* A long half-sine base pulse (2.37 periods) on the decoupled vertical SDOF: the response
 * dips to its largest swing during the pulse (rebound, about -23 mm) and overshoots the
 * other way only in the free vibration after it (jounce, about +3.6 mm). Mount 0 has a
 * short jounce limit (its jounce share wins although the peak is on rebound), mount 1 a
 * short rebound limit (its rebound share wins), mounts 2 and 3 no travel. */
static vibopt_problem *asymmetric_travel_problem(double *zmax, double *zmin)
{
    double kz = 300e3, m = 250, w = sqrt(4 * kz / m), P = 10 * G0;
    double T = 2.37 * 2 * M_PI / w;
    vibopt_problem *p = sdof_problem(kz, 0);
    vo_shock *sh = fx_add_shock(p, "hs", VO_PULSE_HALF_SINE, P, T, 0, 0, 1, 0);
    sh->t_end = T + 3 * 2 * M_PI / w;
    halfsine_extremes(P, T, w, zmax, zmin);
    set_travel(&p->mounts[0], 2, 2 * *zmin, 1.25 * *zmax);     /* -50 %, +80 % */
    set_travel(&p->mounts[1], 2, 1.5 * *zmin, 10 * *zmax);     /* -66.7 %, +10 % */
    return p;
}

static void shock_should_keep_both_sides_and_the_share_of_the_side_reached(void **state)
{
    (void)state;
    double zmax, zmin;
    vibopt_problem *p = asymmetric_travel_problem(&zmax, &zmin);
    assert_true(zmax > 0 && -zmin > 5 * zmax);   /* strongly one-sided */
    run r = run_all(p);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    for (size_t i = 0; i < 4; i++) {
        const vibopt_shock_mount_peak *mp = &res->mounts[i];
        assert_rel(mp->max_deflection[2], zmax, 1e-8, "max w");
        assert_rel(mp->min_deflection[2], zmin, 1e-8, "min w");
        assert_rel(mp->peak_deflection[2], -zmin, 1e-8, "peak w is the rebound side");
        assert_true(mp->time_of_peak[2] == mp->time_of_min[2]);
        /* the reported times are where the exact response takes those values */
        double d[12];
        assert_int_equal(vibopt_shock_response(r.w, 0, mp->time_of_max[2], NULL, d), VIBOPT_OK);
        assert_rel(d[3 * i + 2], zmax, 1e-8, "response at time_of_max");
        assert_int_equal(vibopt_shock_response(r.w, 0, mp->time_of_min[2], NULL, d), VIBOPT_OK);
        assert_rel(d[3 * i + 2], zmin, 1e-8, "response at time_of_min");
        assert_true(mp->time_of_min[2] < p->shocks[0].duration);   /* during the pulse */
        assert_true(mp->time_of_max[2] > p->shocks[0].duration);   /* in the free vibration */
    }
    const vibopt_shock_mount_peak *m0 = &res->mounts[0], *m1 = &res->mounts[1];
    assert_rel(m0->peak_travel_used[2], 0.8, 1e-8, "jounce share wins");
    assert_rel(m1->peak_travel_used[2], -1 / 1.5, 1e-8, "rebound share wins (negative)");
    /* utilisation keeps its meaning, the peak over the smaller limit: 23 mm / 4.5 mm */
    assert_rel(m0->utilisation[2], -zmin / (1.25 * zmax), 1e-8, "utilisation");
    assert_true(m0->utilisation[2] > 5 * m0->peak_travel_used[2]);
    /* no u limit, no travel: not available, NaN (libvibopt(3), CONVENTIONS) */
    assert_true(isnan(m0->peak_travel_used[0]) && isnan(m0->utilisation[0]));
    assert_true(isnan(res->mounts[2].peak_travel_used[2]) && !res->mounts[2].has_travel);
    assert_rel(res->max_travel_used, 0.8, 1e-8, "max_travel_used");
    /* results.json: the signed share, null for an axis without limits */
    char *buf = shock_json_text(p, r.w, 0);
    const char *m1j = strstr(buf, "\"name\":\"front-right\"");
    assert_non_null(m1j);
    const char *ptu = strstr(m1j, "\"peak_travel_used\":[null, null, -0.66666");
    if (!ptu)
        print_error("%s\n", m1j);
    assert_non_null(ptu);
    assert_non_null(strstr(buf, "\"min_deflection\":["));
    free(buf);
    /* the console: the extreme total deflection, its force and the share of its side
     * (one instant, contract part three), the other side's larger share named after it;
     * FAIL only beyond 100 % */
    buf = shock_summary_text(p, r.w, 0);
    assert_non_null(strstr(buf, "travel used       -       -  -50.0% compression; w on the "
                                "extension side 80.0%"));
    assert_non_null(strstr(buf, "travel used       -       -  -66.7% compression\n"));
    assert_null(strstr(buf, "FAIL"));
    free(buf);
    run_free(&r);
    vibopt_problem_free(p);
}

/* The travel constraint checks the share of the side reached (0.8 here, within 90 %); the
 * shock_deflection constraint keeps the peak over the smaller limit (10 mm without one). */
static void travel_constraint_should_use_the_share_of_the_side_reached(void **state)
{
    (void)state;
    double zmax, zmin;
    vibopt_problem *p = asymmetric_travel_problem(&zmax, &zmin);
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_TRAVEL);
    c->has_max = 1;
    c->max = 0.9;
    c->nshocks = 1;
    c->shocks = calloc(1, sizeof *c->shocks);
    c = vo_design_add_constraint(&p->design, VIBOPT_CONS_SHOCK_DEFLECTION);
    c->has_max = 1;
    c->max = 1.0;
    c->shock = 0;
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    assert_int_equal(r->nchecks, 2);   /* the constraints in kind order */
    assert_int_equal(r->checks[0].cons, VIBOPT_CONS_SHOCK_DEFLECTION);
    assert_rel(r->checks[0].value, -zmin / (1.25 * zmax), 1e-8, "shock_deflection check");
    assert_false(r->checks[0].satisfied);
    assert_int_equal(r->checks[1].cons, VIBOPT_CONS_TRAVEL);
    assert_rel(r->checks[1].value, 0.8, 1e-8, "travel check");
    assert_true(r->checks[1].satisfied);
    /* the travel rows (last): mount 0 w at 0.8 / 0.9 - 1, mount 1 w at (2/3) / 0.9 - 1,
     * axes without a limit -1 */
    size_t g0 = r->ng - 3 * 4;
    assert_rel(r->g[g0 + 2], 0.8 / 0.9 - 1, 1e-8, "mount 0 w row");
    assert_rel(r->g[g0 + 5], (1 / 1.5) / 0.9 - 1, 1e-8, "mount 1 w row");
    assert_true(r->g[g0 + 0] == -1 && r->g[g0 + 8] == -1);
    assert_false(r->feasible);   /* the shock_deflection constraint fails */
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shock_should_match_undamped_halfsine_short_pulse),
        cmocka_unit_test(shock_should_match_undamped_halfsine_long_pulse),
        cmocka_unit_test(shock_should_not_divide_by_zero_at_pulse_resonance),
        cmocka_unit_test(shock_should_give_twice_static_for_long_rectangular_pulse),
        cmocka_unit_test(shock_should_match_damped_sdof_step_response),
        cmocka_unit_test(shock_should_match_direct_integration_with_nonproportional_damping),
        cmocka_unit_test(shock_should_match_direct_integration_when_overdamped),
        cmocka_unit_test(shock_should_match_direct_integration_for_a_table),
        cmocka_unit_test(shock_table_should_equal_analytic_triangle),
        cmocka_unit_test(shock_peaks_should_not_move_with_t_end_or_step),
        cmocka_unit_test(shock_undamped_energy_should_be_conserved_after_pulse),
        cmocka_unit_test(shock_should_report_singular_stiffness),
        cmocka_unit_test(shock_should_refuse_a_scan_of_unbounded_work),
        cmocka_unit_test(shock_should_write_csv_json_and_summary),
        cmocka_unit_test(shock_outputs_should_mark_travel_and_hold_mount_forces),
        cmocka_unit_test(shock_response_should_stay_available_for_every_shock),
        cmocka_unit_test(shock_should_keep_both_sides_and_the_share_of_the_side_reached),
        cmocka_unit_test(travel_constraint_should_use_the_share_of_the_side_reached),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
