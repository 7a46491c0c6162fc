/* test_orders.c: engine-order sweeps (order + speed, crank torque) against the frequency
 * sweep, closed forms of a decoupled body and hand computations of the isolation term; the
 * reader's keys and the outputs' speed columns and peak forces in dB. */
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
#include "output/results_impl.h"
#include "output/summary.h"
#include "fixture.h"

/* The roll body: 200 kg, J = diag(10, 12, 8), COG at the origin, four equal mounts at
 * (+-A, +-B, 0) in the COG plane with local axes along the global ones and loss factor ETA:
 * every DOF is decoupled, and a moment about x (the crank axis) rolls the body about x alone,
 * each mount deflecting along w by alpha y (its u and v forces are zero). */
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

/* Speeds in rev/s (rpm / 60) as the reader stores them. */
#define N0 (240.0 / 60)
#define N1 (1000.0 / 60)

static vibopt_problem *roll_body(double scale)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "pt", MASS, 0, 0, 0, IXX, IYY, IZZ);
    for (size_t i = 0; i < 4; i++) {
        double x = i & 1 ? A : -A, y = i & 2 ? B : -B;
        fx_mount(p, i, i == 0 ? "rl" : i == 1 ? "fl" : i == 2 ? "rr" : "fr", 0, VO_GROUND,
                 FX_V3(x, y, 0), FX_V3(scale * KX, scale * KY, scale * KZ), NULL);
        p->mounts[i].eta = ETA;
    }
    p->engine.crank_axis[0] = 1;
    p->engine.crank_axis[1] = p->engine.crank_axis[2] = 0;
    return p;
}

/* An order sweep as the reader leaves it: range = order * speed. */
static vo_harmonic *add_order(vibopt_problem *p, const char *name, double order, double n0,
                              double n1, size_t points)
{
    vo_harmonic *h = fx_add_harmonic(p, name, 0, order * n0, order * n1, points);
    h->is_order = 1;
    h->order = order;
    h->speed[0] = n0;
    h->speed[1] = n1;
    return h;
}

/* A crank torque table (rev/s, N m) of n rows on h. */
static void set_crank(vo_harmonic *h, size_t n, const double *speed, const double *torque)
{
    h->ncrank = n;
    h->crank_speed = malloc(n * sizeof(double));
    h->crank_torque = malloc(n * sizeof(double));
    memcpy(h->crank_speed, speed, n * sizeof(double));
    memcpy(h->crank_torque, torque, n * sizeof(double));
}

/* The six natural frequencies of the roll body (Hz) with its stiffness scaled by s. */
static void roll_body_natural(double s, double fn[6])
{
    double k[6] = {4 * KX, 4 * KY, 4 * KZ, 4 * KZ * B * B, 4 * KZ * A * A,
                   4 * (KX * B * B + KY * A * A)};
    double in[6] = {MASS, MASS, MASS, IXX, IYY, IZZ};
    for (int d = 0; d < 6; d++)
        fn[d] = sqrt(s * k[d] / in[d]) / (2 * VO_PI);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The hand grid of an order sweep of the roll body: engine speeds (rev/s), equally spaced
 * plus the speeds f_n / order of the natural frequencies inside; returns the count. */
static size_t hand_speeds(double s, double order, double n0, double n1, size_t points,
                          double *out)
{
    double fn[6];
    size_t n = 0;
    roll_body_natural(s, fn);
    for (size_t i = 0; i < points; i++)
        out[n++] = n0 + (n1 - n0) * (double)i / (double)(points - 1);
    for (int d = 0; d < 6; d++)
        if (fn[d] / order >= n0 && fn[d] / order <= n1)
            out[n++] = fn[d] / order;
    qsort(out, n, sizeof out[0], cmp_double);
    return n;
}

/* The test's own piecewise-linear crank torque: rows (rev/s, N m), constant outside. */
static double hand_torque(size_t n, const double *sp, const double *tq, double x)
{
    if (x <= sp[0])
        return tq[0];
    for (size_t i = 1; i < n; i++)
        if (x <= sp[i])
            return tq[i - 1] + (tq[i] - tq[i - 1]) * (x - sp[i - 1]) / (sp[i] - sp[i - 1]);
    return tq[n - 1];
}

typedef struct sweep {
    vibopt_system *s;
    vibopt_harmonic *w;
} sweep;

static const vibopt_harmonic_result *run_sweep(sweep *sw, const vibopt_problem *p, size_t idx)
{
    if (!sw->s) {
        sw->s = vibopt_system_create(p);
        assert_int_equal(vibopt_system_run(sw->s, p), VIBOPT_OK);
        sw->w = vibopt_harmonic_create(p);
        assert_non_null(sw->w);
    }
    vibopt_status st = vibopt_harmonic_run(sw->w, p, sw->s, idx);
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_harmonic_errmsg(sw->w));
    assert_int_equal(st, VIBOPT_OK);
    return vibopt_harmonic_get(sw->w, idx);
}

static void sweep_free(sweep *sw)
{
    vibopt_harmonic_free(sw->w);
    vibopt_system_free(sw->s);
}

/* ---- the grid and the load ------------------------------------------------------------ */

static void order_sweep_should_equal_the_frequency_sweep_at_order_times_speed(void **state)
{
    (void)state;
    /* an asymmetric layout (the engine fixture) under a fixed force and moment: the order
     * sweep over [n0, n1] is the frequency sweep over [order n0, order n1] point by point */
    vibopt_problem *p = fx_engine(0);
    double order = 2.5, n0 = 4.1, n1 = 15.3;
    fx_add_harmonic(p, "freq", 0, order * n0, order * n1, 37);
    add_order(p, "ord", order, n0, n1, 37);   /* (moves the array: index it afterwards) */
    for (vo_harmonic *h = p->harmonics; h < p->harmonics + 2; h++) {
        memcpy(h->force, FX_V3(3.2, 0, 41.5), sizeof h->force);
        memcpy(h->moment, FX_V3(5.1, 12.7, -7.3), sizeof h->moment);
    }
    sweep sw = {0};
    const vibopt_harmonic_result *rf = run_sweep(&sw, p, 0), *ro = run_sweep(&sw, p, 1);
    assert_int_equal(rf->is_order, 0);
    assert_null(rf->speed);
    assert_int_equal(ro->is_order, 1);
    assert_non_null(ro->speed);
    assert_int_equal(ro->npoints, rf->npoints);
    assert_int_equal(ro->nnatural, rf->nnatural);
    assert_true(ro->nnatural > 0);   /* a resonance lies inside: the test covers it */
    double amax = 0, fmaxv = 0;
    for (size_t i = 0; i < rf->npoints * rf->n; i++)
        amax = fmax(amax, rf->amplitude[i]);
    for (size_t i = 0; i < rf->npoints * 3 * rf->nmounts; i++)
        fmaxv = fmax(fmaxv, rf->force[i]);
    for (size_t i = 0; i < rf->npoints; i++) {
        assert_true(fabs(ro->freq_hz[i] - rf->freq_hz[i]) <= 1e-12 * rf->freq_hz[i]);
        assert_true(fabs(order * ro->speed[i] - ro->freq_hz[i]) <= 1e-12 * ro->freq_hz[i]);
        for (size_t k = 0; k < rf->n; k++)
            assert_true(fabs(ro->amplitude[i * rf->n + k] - rf->amplitude[i * rf->n + k]) <=
                        1e-9 * amax);
        for (size_t k = 0; k < 3 * rf->nmounts; k++)
            assert_true(fabs(ro->force[i * 3 * rf->nmounts + k] -
                             rf->force[i * 3 * rf->nmounts + k]) <= 1e-9 * fmaxv);
    }
    sweep_free(&sw);
    vibopt_problem_free(p);
}

static void natural_frequency_speeds_should_be_in_the_grid(void **state)
{
    (void)state;
    vibopt_problem *p = roll_body(1);
    double order = 2, fn[6];
    vo_harmonic *h = add_order(p, "idle", order, N0, N1, 30);
    h->moment[0] = 100;
    roll_body_natural(1, fn);
    sweep sw = {0};
    const vibopt_harmonic_result *r = run_sweep(&sw, p, 0);
    size_t inside = 0;
    for (int d = 0; d < 6; d++) {
        double ns = fn[d] / order;
        if (!(ns >= N0 && ns <= N1))
            continue;
        inside++;
        int found = 0;
        for (size_t i = 0; i < r->npoints; i++)
            if (fabs(r->speed[i] - ns) <= 1e-9 * ns) {
                found = 1;
                /* the point's frequency is the natural frequency itself */
                assert_true(fabs(r->freq_hz[i] - fn[d]) <= 1e-9 * fn[d]);
            }
        assert_true(found);
    }
    assert_int_equal(inside, 5);   /* 8-33 Hz holds every mode but x (7.1 Hz) */
    assert_int_equal(r->nnatural, inside);
    assert_int_equal(r->npoints, 30 + inside);
    for (size_t j = 0; j < 30; j++) {
        double ns = N0 + (N1 - N0) * (double)j / 29.0;
        int found = 0;
        for (size_t i = 0; i < r->npoints; i++)
            found |= fabs(r->speed[i] - ns) <= 1e-12 * ns;
        assert_true(found);
    }
    for (size_t i = 1; i < r->npoints; i++)
        assert_true(r->speed[i] > r->speed[i - 1]);
    sweep_free(&sw);
    vibopt_problem_free(p);
}

static void crank_torque_table_should_interpolate_linearly_in_rpm(void **state)
{
    (void)state;
    vo_harmonic h = {0};
    double sp[3] = {600.0 / 60, 800.0 / 60, 1000.0 / 60}, tq[3] = {140, 100, 95};
    h.ncrank = 3;
    h.crank_speed = sp;
    h.crank_torque = tq;
    assert_true(fabs(vo_harmonic_crank_torque(&h, 700.0 / 60) - 120) < 1e-12);
    assert_true(fabs(vo_harmonic_crank_torque(&h, 900.0 / 60) - 97.5) < 1e-12);
    assert_true(vo_harmonic_crank_torque(&h, 800.0 / 60) == 100);
    assert_true(vo_harmonic_crank_torque(&h, 500.0 / 60) == 140);   /* constant outside */
    assert_true(vo_harmonic_crank_torque(&h, 1200.0 / 60) == 95);
    h.ncrank = 1;
    assert_true(vo_harmonic_crank_torque(&h, 2000.0 / 60) == 140);   /* a constant */
    h.ncrank = 0;
    assert_true(vo_harmonic_crank_torque(&h, 700.0 / 60) == 0);
}

static void unbalance_should_scale_with_omega_squared(void **state)
{
    (void)state;
    /* along z the roll body is one DOF: z = A w^2 / (4 kz (1 + i eta) - w^2 m), w = 2 pi
     * order n; A varies linearly over the speed range when given as [A0, A1] */
    vibopt_problem *p = roll_body(1);
    double order = 2, A0 = 0.0052, A1 = 0.0078;
    vo_harmonic *h = add_order(p, "free-2nd", order, 800.0 / 60, 6000.0 / 60, 25);
    h->kind = VO_HARM_UNBALANCE;
    h->unbalance[0] = A0;
    h->unbalance[1] = A1;
    h->dir[2] = 1;
    sweep sw = {0};
    const vibopt_harmonic_result *r = run_sweep(&sw, p, 0);
    for (size_t i = 0; i < r->npoints; i++) {
        double n = r->speed[i], om = 2 * VO_PI * order * n;
        double Ai = A0 + (A1 - A0) * (n - h->speed[0]) / (h->speed[1] - h->speed[0]);
        double F = Ai * om * om;
        assert_true(fabs(r->applied[i] - F) <= 1e-12 * F);
        double complex z = F / (4 * KZ * (1 + I * ETA) - om * om * MASS);
        double got = r->amplitude[i * 6 + 2];
        assert_true(fabs(got - cabs(z)) <= 1e-9 * cabs(z));
        assert_true(r->amplitude[i * 6 + 0] == 0 && r->amplitude[i * 6 + 3] == 0);
    }
    /* doubling the speed quadruples the force */
    assert_true(fabs(r->applied[r->npoints - 1] / r->applied[0] -
                     (A1 / A0) * (6000.0 / 800) * (6000.0 / 800)) < 1e-9);
    sweep_free(&sw);
    vibopt_problem_free(p);
}

/* ---- isolation under a crank torque: the roll mode by hand ------------------------------ */

static const double TSP[3] = {N0, 600.0 / 60, N1}, TTQ[3] = {140, 100, 95};

static vibopt_problem *idle_problem(void)
{
    vibopt_problem *p = roll_body(1);
    vo_harmonic *h = add_order(p, "idle-2nd", 2, N0, N1, 30);
    set_crank(h, 3, TSP, TTQ);
    fx_var(p, "k", VO_PARAM_K_SCALE, 0.2, 5, 4, (size_t)0, 1.0, (size_t)1, 1.0, (size_t)2, 1.0,
           (size_t)3, 1.0);
    fx_term(p, VIBOPT_TERM_ISOLATION, 1);
    return p;
}

/* By hand for stiffness scale s: at each grid speed n the roll alpha = T(n) / (4 s kz B^2
 * (1 + i eta) - w^2 Ixx), w = 2 pi 2 n; each mount's w force is s kz (1 + i eta) alpha (+-B).
 * Returns the rms over the grid of the sum over mounts of |F|^2 and the peak |F|. */
static double hand_roll(double s, double *peak)
{
    double sp[64];
    size_t n = hand_speeds(s, 2, N0, N1, 30, sp);
    double kr = 4 * s * KZ * B * B, sum = 0;
    *peak = 0;
    for (size_t i = 0; i < n; i++) {
        double om = 2 * VO_PI * 2 * sp[i];
        double complex al = hand_torque(3, TSP, TTQ, sp[i]) / (kr * (1 + I * ETA) - om * om * IXX);
        double F = s * KZ * sqrt(1 + ETA * ETA) * cabs(al) * B;
        sum += 4 * F * F;
        *peak = fmax(*peak, F);
    }
    return sqrt(sum / (double)n);
}

static void isolation_under_crank_torque_should_match_the_roll_mode_by_hand(void **state)
{
    (void)state;
    vibopt_problem *p = idle_problem();
    sweep sw = {0};
    const vibopt_harmonic_result *r = run_sweep(&sw, p, 0);
    double peak, want = hand_roll(1, &peak), rms = 0, pk[12];
    assert_int_equal(vo_harmonic_ground_forces_nat(sw.w, p, sw.s, 0, NULL, &rms, pk),
                     VIBOPT_OK);
    if (!(fabs(rms - want) <= 1e-9 * want))
        print_error("rms %.12g, by hand %.12g\n", rms, want);
    assert_true(fabs(rms - want) <= 1e-9 * want);
    for (size_t m = 0; m < 4; m++) {
        assert_true(fabs(r->mounts[m].peak_force[2] - peak) <= 1e-9 * peak);
        assert_true(fabs(pk[3 * m + 2] - peak) <= 1e-9 * peak);
        assert_true(r->mounts[m].peak_force[0] <= 1e-9 * peak);   /* roll alone */
        assert_true(r->mounts[m].peak_force[1] <= 1e-9 * peak);
    }
    assert_true(isnan(r->peak_transmissibility));   /* a moment: no transmissibility */
    /* the term: the stiffened design's rms over the design as written */
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    double s = 2.3;
    assert_int_equal(vibopt_objective_run(o, &s), VIBOPT_OK);
    double j = vibopt_objective_get(o)->terms[VIBOPT_TERM_ISOLATION], pk2;
    double jw = hand_roll(s, &pk2) / want;
    if (!(fabs(j - jw) <= 1e-9 * jw))
        print_error("isolation %.12g, by hand %.12g\n", j, jw);
    assert_true(fabs(j - jw) <= 1e-9 * jw);
    vibopt_objective_free(o);
    sweep_free(&sw);
    vibopt_problem_free(p);
}

static void transmitted_force_should_bound_the_crank_torque_peak(void **state)
{
    (void)state;
    vibopt_problem *p = idle_problem();
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_TRANSMITTED_FORCE);
    c->harmonic = 0;
    c->has_max = 1;
    c->max = 60;
    vibopt_objective *o = vibopt_objective_create(p);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *r = vibopt_objective_get(o);
    double peak;
    hand_roll(1, &peak);
    const vibopt_check *ck = &r->checks[r->nchecks - 1];
    assert_string_equal(ck->name, "transmitted_force");
    assert_true(fabs(ck->value - peak) <= 1e-9 * peak);
    assert_int_equal(ck->satisfied, peak <= 60);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* ---- outputs ------------------------------------------------------------------------------ */

static char *harmonic_json_text(const vibopt_problem *p, const vibopt_harmonic *w, size_t idx)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vo_json j;
    vo_json_init(&j, f, 0);
    vo_json_array_begin(&j, NULL);
    vo_results_harmonic_json(&j, p, w, idx);
    vo_json_array_end(&j);
    fclose(f);
    return buf;
}

/* The number after key's "[null, null, " in s (the w element of a vector). */
static double third_after(const char *s, const char *key)
{
    const char *q = strstr(s, key);
    assert_non_null(q);
    q = strchr(q, '[');
    assert_non_null(q);
    if (strncmp(q, "[null, null, ", 13) != 0)
        print_error("%.80s\n", q);
    assert_int_equal(strncmp(q, "[null, null, ", 13), 0);
    return strtod(q + 13, NULL);
}

static void peak_force_and_db_should_match_one_mount_by_hand(void **state)
{
    (void)state;
    /* one mount at the COG: z is one DOF, F_w = |kz (1 + i eta) z|, z = F / (kz (1 + i eta)
     * - w^2 m); u and v pass nothing (null dB); the grid holds f_z, where the peak is
     * F sqrt(1 + eta^2) / eta */
    double m = 50, kz = 4e5, eta = 0.05, F = 100, order = 2;
    vibopt_problem *p = fx_problem(1, 1);
    fx_body(p, 0, "b", m, 0, 0, 0, 1, 1, 1);
    fx_mount(p, 0, "only", 0, VO_GROUND, FX_V3(0, 0, 0), FX_V3(1e5, 2e5, kz), NULL);
    p->mounts[0].eta = eta;
    vo_harmonic *h = add_order(p, "shake", order, 60.0 / 60, 900.0 / 60, 60);
    h->force[2] = F;
    sweep sw = {0};
    const vibopt_harmonic_result *r = run_sweep(&sw, p, 0);
    double fz = sqrt(kz / m) / (2 * VO_PI), want = F * sqrt(1 + eta * eta) / eta;
    assert_true(fabs(r->mounts[0].peak_force[2] - want) <= 1e-9 * want);
    assert_true(fabs(r->mounts[0].frequency_of_force[2] - fz) <= 1e-9 * fz);
    assert_true(r->mounts[0].peak_force[0] == 0 && r->mounts[0].peak_force[1] == 0);
    char *js = harmonic_json_text(p, sw.w, 0);
    double db = third_after(js, "\"peak_force_db\"");
    assert_true(fabs(db - 20 * log10(want)) < 1e-7);
    assert_true(fabs(db - 66.0314) < 1e-3);   /* 2002.5 N, written out */
    double ns = third_after(js, "\"speed_of_force\"");
    assert_true(fabs(ns - fz / order) < 1e-8 * fz);
    assert_non_null(strstr(js, "\"order\":2,"));
    free(js);
    /* the console: rpm and dB */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    vo_summary_harmonic(f, p, sw.w, 0);
    fclose(f);
    assert_non_null(strstr(buf, "(order 2, 60-900 rpm = 2-30 Hz, 63 points)"));
    char line[96];
    snprintf(line, sizeof line, "- (none), - (none), %.1f dB at %.0f rpm", 20 * log10(want),
             60 * fz / order);
    if (!strstr(buf, line))
        print_error("%s\nwanted: %s\n", buf, line);
    assert_non_null(strstr(buf, line));
    free(buf);
    /* a frequency sweep writes peak_force_db too, and no speeds */
    vibopt_problem_free(p);
    sweep_free(&sw);
    p = fx_problem(1, 1);
    fx_body(p, 0, "b", m, 0, 0, 0, 1, 1, 1);
    fx_mount(p, 0, "only", 0, VO_GROUND, FX_V3(0, 0, 0), FX_V3(1e5, 2e5, kz), NULL);
    p->mounts[0].eta = eta;
    h = fx_add_harmonic(p, "shake", 0, 2, 30, 60);
    h->force[2] = F;
    memset(&sw, 0, sizeof sw);
    run_sweep(&sw, p, 0);
    js = harmonic_json_text(p, sw.w, 0);
    assert_true(fabs(third_after(js, "\"peak_force_db\"") - 20 * log10(want)) < 1e-7);
    assert_null(strstr(js, "speed"));
    free(js);
    sweep_free(&sw);
    vibopt_problem_free(p);
}

static void csv_should_have_speed_rpm_for_order_sweeps_only(void **state)
{
    (void)state;
    vibopt_problem *p = idle_problem();
    vo_harmonic *h = fx_add_harmonic(p, "freq", 0, 8, 33, 10);
    h->moment[0] = 100;
    sweep sw = {0};
    const vibopt_harmonic_result *r = run_sweep(&sw, p, 0);
    run_sweep(&sw, p, 1);
    char dir[] = "/tmp/vibopt-orders-XXXXXX", err[VO_ERRMSG_MAX] = "", path[512], line[8192];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(vo_csv_write_harmonic(p, sw.w, 0, dir, err), VIBOPT_OK);
    assert_int_equal(vo_csv_write_harmonic(p, sw.w, 1, dir, err), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/harmonic-idle-2nd.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_int_equal(strncmp(line, "frequency_hz,speed_rpm,pt.x.amplitude", 37), 0);
    size_t rows = 0;
    while (fgets(line, sizeof line, f)) {
        double fr = strtod(line, NULL), rpm = strtod(strchr(line, ',') + 1, NULL);
        assert_true(fabs(rpm - 60 * r->speed[rows]) <= 1e-6 * rpm);
        assert_true(fabs(fr - 2 * rpm / 60) <= 1e-6 * fr);
        assert_null(strstr(line, "nan"));
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, r->npoints);
    remove(path);
    snprintf(path, sizeof path, "%s/harmonic-freq.csv", dir);
    f = fopen(path, "r");
    assert_non_null(fgets(line, sizeof line, f));
    assert_int_equal(strncmp(line, "frequency_hz,pt.x.amplitude", 27), 0);
    fclose(f);
    remove(path);
    rmdir(dir);
    sweep_free(&sw);
    vibopt_problem_free(p);
}

/* ---- the reader ----------------------------------------------------------------------------- */

static const char *const problem_text =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: pt, mass: 160 kg, cog: [0, 0, 0], inertia: {Ixx: 6.5, Iyy: 4.8, Izz: 6.0}}\n"
    "mounts:\n"
    "  - {name: m1, body: pt, position: [0, 0.3, 0.08], stiffness: [1.2e5, 0.9e5, 1.8e5],"
    " damping: [200, 200, 400]}\n"
    "  - {name: m2, body: pt, position: [0, -0.3, 0.09], stiffness: [1.2e5, 0.9e5, 1.8e5],"
    " damping: [200, 200, 400]}\n"
    "  - {name: m3, body: pt, position: [-0.25, 0, -0.12], stiffness: [1.5e5, 0.4e5, 0.4e5],"
    " damping: [300, 100, 100]}\n"
    "engine: {cylinders: 4, crank_axis: y}\n"
    "harmonics:\n"
    "  - name: idle-2nd\n"
    "    order: 2\n"
    "    speed: [600 rpm, 1000 rpm]\n"
    "    points: 41\n"
    "    crank_torque: [[600 rpm, 140 N*m], [800 rpm, 0.11 kN*m], [1000 rpm, 95 N*m]]\n"
    "  - name: free-force-2nd\n"
    "    order: 2\n"
    "    speed: [800 rpm, 6000 rpm]\n"
    "    unbalance: 0.0052 kg*m\n"
    "    direction: [0.17, 0, 0.985]\n"
    "  - name: half\n"
    "    order: 0.5\n"
    "    speed: [600 rpm, 1200 rpm]\n"
    "    crank_torque: 30 N*m\n"
    "    moment: [0, 0, 5 N*m]\n"
    "  - name: plain\n"
    "    range: [5 Hz, 40 Hz]\n"
    "    crank_torque: 50 N*m\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k, mounts: [m3], param: stiffness.scale, min: 0.5, max: 2}\n"
    "  objective:\n"
    "    isolation: {harmonic: idle-2nd}\n"
    "    transmissibility: {harmonic: free-force-2nd}\n"
    "  constraints:\n"
    "    transmitted_force: {harmonic: idle-2nd, max: 60 N}\n";

static void reader_should_store_order_sweeps_in_si(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, problem_text, strlen(problem_text),
                                                  "orders.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    assert_int_equal(p->nharmonics, 4);
    const vo_harmonic *h = &p->harmonics[0];
    assert_true(h->is_order && h->order == 2);
    assert_true(fabs(h->speed[0] - 10) < 1e-12 && fabs(h->speed[1] - 1000.0 / 60) < 1e-12);
    assert_true(fabs(h->range[0] - 20) < 1e-12 && fabs(h->range[1] - 2000.0 / 60) < 1e-12);
    assert_int_equal(h->points, 41);
    assert_int_equal(h->ncrank, 3);
    assert_true(fabs(h->crank_speed[1] - 800.0 / 60) < 1e-12);
    assert_true(fabs(h->crank_torque[1] - 110) < 1e-9);
    assert_int_equal(h->kind, VO_HARM_FORCE);
    assert_true(h->force[0] == 0 && h->moment[1] == 0);   /* the torque is not a moment: */
    assert_true(fabs(p->engine.crank_axis[1] - 1) < 1e-15);   /* it is about crank_axis */
    h = &p->harmonics[1];
    assert_true(h->is_order && h->kind == VO_HARM_UNBALANCE && h->ncrank == 0);
    assert_true(fabs(h->unbalance[0] - 0.0052) < 1e-15);
    assert_true(fabs(h->dir[0] * h->dir[0] + h->dir[2] * h->dir[2] - 1) < 1e-12);
    assert_int_equal(h->points, 200);
    h = &p->harmonics[2];
    assert_true(h->order == 0.5 && h->ncrank == 1 && h->crank_torque[0] == 30);
    assert_true(fabs(h->moment[2] - 5) < 1e-12 && fabs(h->range[0] - 5) < 1e-12);
    h = &p->harmonics[3];
    assert_true(!h->is_order && h->ncrank == 1 && h->range[0] == 5);
    /* a copy carries the table */
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_true(c->harmonics[0].crank_torque != p->harmonics[0].crank_torque);
    assert_true(c->harmonics[0].crank_torque[2] == 95);
    vibopt_problem_free(c);
    /* the whole run's objective evaluates: isolation 1 at the design as written */
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    assert_true(vibopt_objective_get(o)->terms[VIBOPT_TERM_ISOLATION] == 1.0);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* Speeds without a unit are Hz (revolutions per second): [600, 1000] is a plausibility
 * warning that names the key, as engine.idle's is; with rpm there is none. */
static void reader_should_warn_of_bare_speeds(void **state)
{
    (void)state;
    const char *head = "vibopt: 1\n"
                       "bodies: [{name: pt, mass: 160, cog: [0, 0, 0], inertia: {Ixx: 6.5, "
                       "Iyy: 4.8, Izz: 6}}]\n"
                       "mounts:\n"
                       "  - {name: a, body: pt, position: [0.2, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
                       "  - {name: b, body: pt, position: [0.2, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
                       "  - {name: c, body: pt, position: [-0.2, 0, 0.1], stiffness: [1e5, 1e5, 2e5]}\n"
                       "harmonics:\n";
    const char *item[2] = {"  - {name: h, order: 2, speed: [600, 1000], crank_torque: 10}\n",
                            "  - {name: h, order: 2, speed: [600 rpm, 1000 rpm], crank_torque: 10}\n"};
    for (int i = 0; i < 2; i++) {
        char text[1024];
        /* an order sweep needs an engine block (contract part three) */
        snprintf(text, sizeof text, "%s%sengine: {cylinders: 4}\n", head, item[i]);
        vibopt_problem *p = vibopt_problem_create();
        assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "w.problem"),
                         VIBOPT_OK);
        int found = 0;
        for (size_t k = 0; k < vibopt_problem_warning_count(p); k++)
            found |= strstr(vibopt_problem_warning(p, k),
                            "harmonics[0].speed: up to 1000 Hz (60000 rpm): bare speeds are "
                            "Hz") != NULL;
        assert_int_equal(found, i == 0);
        vibopt_problem_free(p);
    }
}

/* The refusals name FILE:LINE:COLUMN and the key (tests/bad/order-*.problem has one file
 * each; these check a few of them in the API too). */
static void reader_should_refuse_bad_order_sweeps(void **state)
{
    (void)state;
    static const struct {
        const char *harmonic, *want;
    } bad[] = {
        {"  - {name: h, order: -1, speed: [600 rpm, 900 rpm], crank_torque: 10}\n",
         "x.problem:6:22: harmonics[0].order: must be positive"},
        {"  - {name: h, order: 2, speed: [900 rpm, 600 rpm], crank_torque: 10}\n",
         "harmonics[0].speed: expected [lo, hi] with lo < hi, got [900, 600] rpm"},
        {"  - {name: h, order: 2, range: [1, 9], speed: [600 rpm, 900 rpm], crank_torque: 10}\n",
         "harmonics[0].speed: give either range"},
        {"  - {name: h, speed: [600 rpm, 900 rpm], crank_torque: 10}\n",
         "harmonics[0].speed: needs order"},
        {"  - {name: h, order: 2, speed: [600 rpm, 900 rpm],"
         " crank_torque: [[700 rpm, 10], [650 rpm, 12]]}\n",
         "harmonics[0].crank_torque[1]: speeds must increase from row to row: 650 rpm after "
         "700 rpm"},
        {"  - {name: h, order: 2, speed: [600 rpm, 900 rpm]}\n",
         "harmonics[0]: missing required key 'unbalance' (or 'force'/'moment'/'crank_torque')"},
    };
    const char *head = "vibopt: 1\n"
                       "bodies: [{name: pt, mass: 10, cog: [0, 0, 0], inertia: {Ixx: 1, Iyy: 1, Izz: 1}}]\n"
                       "mounts: [{name: m, body: pt, position: [0, 0, 0], stiffness: [1, 1, 1]}]\n"
                       "engine: {cylinders: 4}\n"
                       "harmonics:\n";
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[1024];
        snprintf(text, sizeof text, "%s%s", head, bad[i].harmonic);
        vibopt_problem *p = vibopt_problem_create();
        assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "x.problem"),
                         VIBOPT_EINPUT);
        if (!strstr(vibopt_errmsg(p), bad[i].want))
            print_error("got: %s\nwanted: %s\n", vibopt_errmsg(p), bad[i].want);
        assert_non_null(strstr(vibopt_errmsg(p), bad[i].want));
        vibopt_problem_free(p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(order_sweep_should_equal_the_frequency_sweep_at_order_times_speed),
        cmocka_unit_test(natural_frequency_speeds_should_be_in_the_grid),
        cmocka_unit_test(crank_torque_table_should_interpolate_linearly_in_rpm),
        cmocka_unit_test(unbalance_should_scale_with_omega_squared),
        cmocka_unit_test(isolation_under_crank_torque_should_match_the_roll_mode_by_hand),
        cmocka_unit_test(transmitted_force_should_bound_the_crank_torque_peak),
        cmocka_unit_test(peak_force_and_db_should_match_one_mount_by_hand),
        cmocka_unit_test(csv_should_have_speed_rpm_for_order_sweeps_only),
        cmocka_unit_test(reader_should_store_order_sweeps_in_si),
        cmocka_unit_test(reader_should_warn_of_bare_speeds),
        cmocka_unit_test(reader_should_refuse_bad_order_sweeps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
