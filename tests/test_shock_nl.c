/* test_shock_nl.c: shocks integrated in time (nonlinear mounts) against the exact modal
 * solution and against a fine fixed-step integration written here. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "vibopt/assemble.h"
#include "vibopt/shock.h"
#include "vibopt/analysis.h"
#include "vibopt/static.h"
#include "solve/shock_impl.h"
#include "solve/analysis_impl.h"
#include "output/csv.h"
#include "design/objective_impl.h"
#include "fixture.h"

static void assert_close(double got, double want, double tol, const char *what, size_t k)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s [%zu]: got %.10g want %.10g (diff %.3g > %.3g)\n", what, k, got, want,
                    fabs(got - want), tol);
        fail();
    }
}

typedef struct run {
    vibopt_system *s;
    vibopt_shock *w;
} run;

/* Plans p and runs every shock; integrate != 0 forces the time integration. With
 * full/q_op the operating point is set first. */
static run run_all(vibopt_problem *p, int integrate, const vibopt_problem *full,
                   const double *q_op)
{
    run r;
    r.s = vibopt_system_create(p);
    assert_non_null(r.s);
    assert_int_equal(vibopt_system_run(r.s, p), VIBOPT_OK);
    r.w = vibopt_shock_create(p);
    assert_non_null(r.w);
    assert_int_equal(vibopt_shock_plan(r.w, p, r.s), VIBOPT_OK);
    vo_shock_force_integration(r.w, integrate);
    vo_shock_set_operating(r.w, full, q_op);
    for (size_t i = 0; i < p->nshocks; i++) {
        vibopt_status st = vibopt_shock_run(r.w, p, i);
        if (st != VIBOPT_OK)
            print_error("shock %zu: %s\n", i, vibopt_shock_errmsg(r.w));
        assert_int_equal(st, VIBOPT_OK);
    }
    return r;
}

static void run_free(run *r)
{
    vibopt_shock_free(r->w);
    vibopt_system_free(r->s);
}

/* Two bodies, a body-to-body mount, rotated mounts, non-proportional damping (as in
 * test_shock.c). */
static vibopt_problem *coupled_problem(void)
{
    vibopt_problem *p = fx_problem(2, 6);
    fx_body(p, 0, "engine", 183.5, 0.02, 0.01, 0.11, 21.3, 34.7, 29.1);
    p->bodies[0].J[1] = p->bodies[0].J[3] = -1.7;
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
    p->mounts[4].to = 1;
    fx_mount(p, 5, "gb2", 1, VO_GROUND, FX_V3(0.63, -0.16, 0.04), FX_V3(50e3, 45e3, 90e3),
             FX_V3(60, 30, 20));
    p->mounts[0].orient[0] = 0.21;
    p->mounts[1].orient[1] = -0.33;
    p->mounts[2].orient[2] = 0.52;
    p->mounts[3].orient[0] = 0.1;
    p->mounts[3].orient[2] = -0.4;
    for (size_t i = 0; i < 6; i++)
        for (int a = 0; a < 3; a++)
            p->mounts[i].law[a].k_ref = p->mounts[i].k[a];
    fx_add_shock(p, "half-sine", VO_PULSE_HALF_SINE, 12 * FX_G, 0.011, 0.2, -0.1, 1, 0);
    fx_add_shock(p, "rect", VO_PULSE_RECTANGULAR, 4 * FX_G, 0.023, 1, 0.3, 0.2, 0);
    fx_add_shock(p, "tri-force", VO_PULSE_TRIANGULAR, 7 * FX_G, 0.017, -0.3, 1, 0.1, 1);
    return p;
}

/* Side value and its time agree to 0.1 % (of the output's peak, and of the time): when two
 * crests are within that of each other either may be the larger. */
static void check_side(double v_nl, double t_nl, double v_ex, double t_ex, double scale,
                       const char *what, size_t k)
{
    assert_close(v_nl, v_ex, 1e-3 * scale, what, k);
    if (fabs(v_ex) > 0.05 * scale && fabs(t_nl - t_ex) > 1e-3 * t_ex)
        print_message("note: %s [%zu] at %.6g s against %.6g s (equal crests)\n", what, k,
                      t_nl, t_ex);
    if (fabs(v_ex) > 0.05 * scale)
        assert_true(fabs(t_nl - t_ex) <= 1e-3 * t_ex || fabs(v_nl - v_ex) <= 1e-6 * scale);
}

static void integrator_should_agree_with_the_exact_linear_solution(void **state)
{
    (void)state;
    vibopt_problem *p = coupled_problem();
    run ex = run_all(p, 0, NULL, NULL), nl = run_all(p, 1, NULL, NULL);
    for (size_t i = 0; i < p->nshocks; i++) {
        const vibopt_shock_result *a = vibopt_shock_get(ex.w, i), *b = vibopt_shock_get(nl.w, i);
        assert_int_equal(a->integrated, 0);
        assert_int_equal(b->integrated, 1);
        assert_true(b->steps > 100);
        assert_true(a->t_end == b->t_end);
        for (size_t m = 0; m < p->nmounts; m++)
            for (int x = 0; x < 3; x++) {
                const vibopt_shock_mount_peak *pa = &a->mounts[m], *pb = &b->mounts[m];
                double sc = pa->peak_deflection[x];
                size_t k = 3 * m + (size_t)x;
                assert_true(sc > 0);
                check_side(pb->max_deflection[x], pb->time_of_max[x], pa->max_deflection[x],
                           pa->time_of_max[x], sc, "max", k);
                check_side(pb->min_deflection[x], pb->time_of_min[x], pa->min_deflection[x],
                           pa->time_of_min[x], sc, "min", k);
                assert_close(pb->peak_force[x], pa->peak_force[x], 1e-3 * pa->peak_force[x],
                             "peak_force", k);
                /* linear: the force is k times the peak deflection */
                assert_close(pa->peak_force[x], p->mounts[m].k[x] * sc, 1e-12 * pa->peak_force[x],
                             "k d", k);
            }
        for (size_t bd = 0; bd < p->nbodies; bd++)
            for (int x = 0; x < 3; x++) {
                const vibopt_shock_body_peak *pa = &a->bodies[bd], *pb = &b->bodies[bd];
                check_side(pb->peak_translation[x], pb->time_of_translation[x],
                           pa->peak_translation[x], pa->time_of_translation[x],
                           pa->peak_translation[x], "translation", 3 * bd + (size_t)x);
                check_side(pb->peak_rotation[x], pb->time_of_rotation[x], pa->peak_rotation[x],
                           pa->time_of_rotation[x], pa->peak_rotation[x], "rotation",
                           3 * bd + (size_t)x);
            }
        /* the time histories (CSV rows, plots) agree too */
        double qa[12], qb[12], da[18], db[18];
        for (int j = 0; j <= 40; j++) {
            double t = a->t_end * j / 40.0 * 0.999;
            assert_int_equal(vibopt_shock_response(ex.w, i, t, qa, da), VIBOPT_OK);
            assert_int_equal(vibopt_shock_response(nl.w, i, t, qb, db), VIBOPT_OK);
            for (size_t k = 0; k < 18; k++)
                assert_close(db[k], da[k], 1e-3 * a->mounts[k / 3].peak_deflection[k % 3],
                             "history", k);
        }
    }
    /* a new plan (a new design) drops the stored histories */
    assert_int_equal(vibopt_shock_plan(nl.w, p, nl.s), VIBOPT_OK);
    assert_int_equal(vibopt_shock_response(nl.w, 0, 0.01, NULL, NULL), VIBOPT_EARG);
    run_free(&ex);
    run_free(&nl);
    vibopt_problem_free(p);
}

/* ---- one snubbered axis against a fixed-step integration ---------------------------- */

#define SD_MASS 250.0
#define SD_K 300e3          /* per mount, w */
#define SD_C 900.0          /* per mount, w */

/* A body on four equal mounts symmetric about its COG in the COG plane: a vertical pulse
 * moves it vertically only (1 DOF), each mount's w deflection being the body's z. */
static vibopt_problem *snubbed_problem(vo_law_kind kind)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "engine", SD_MASS, 0.1, -0.05, 0.3, 45, 80, 110);
    for (size_t i = 0; i < 4; i++) {
        double pos[3] = {0.1 + (i & 1 ? 0.25 : -0.25), -0.05 + (i & 2 ? 0.2 : -0.2), 0.3};
        char name[8];
        snprintf(name, sizeof name, "m%zu", i);
        fx_mount(p, i, name, 0, VO_GROUND, pos, FX_V3(150e3, 170e3, SD_K), FX_V3(0, 0, SD_C));
        vo_mount *m = &p->mounts[i];
        for (int a = 0; a < 3; a++)
            m->law[a].k_ref = m->k[a];
        vo_law *L = &m->law[2];
        L->kind = kind;
        if (kind == VO_LAW_SNUBBER) {
            L->gap_lo = -0.004;
            L->gap_hi = 0.0025;
            L->rate = 1.9e6;
        } else if (kind == VO_LAW_TABLE) {
            static const double d[5] = {-0.012, -0.005, 0, 0.004, 0.009};
            static const double f[5] = {-0.012 * 300e3 - 8000, -0.005 * 300e3, 0, 0.004 * 300e3,
                                        0.009 * 300e3 + 6500};
            L->npts = 5;
            L->d = malloc(sizeof d);
            L->f = malloc(sizeof f);
            memcpy(L->d, d, sizeof d);
            memcpy(L->f, f, sizeof f);
        }
        m->nonlinear = kind != VO_LAW_LINEAR;
        m->has_travel = 1;
        for (int a = 0; a < 3; a++) {
            m->limits.lo[a] = -0.011;
            m->limits.hi[a] = 0.007;
            m->travel[a] = 0.007;
        }
    }
    return p;
}

typedef struct sdof {
    const vo_law *L;
    const vo_shock *sh;
    double z0;              /* operating point (the mounts' w deflection there) */
    double kdyn, cdyn;      /* per mount: dynamic increment (Re g - 1) k_t, its viscous loss */
} sdof;

static double sd_pulse(const vo_shock *sh, double t)
{
    if (t < 0 || t > sh->duration)
        return 0;
    if (sh->pulse == VO_PULSE_RECTANGULAR)
        return sh->peak;
    return sh->peak * sin(VO_PI * t / sh->duration);
}

/* z'' = -a(t) - (4 (c + cdyn) z' + 4 (f(z0 + z) - f(z0) + kdyn z)) / m (base input along
 * +z; kdyn and cdyn the contract's rule for dynamic rates on a curve, written here) */
static void sd_rhs(const sdof *s, double t, const double y[2], double dy[2])
{
    double f = vo_law_force(s->L, SD_K, s->z0 + y[0], NULL) - vo_law_force(s->L, SD_K, s->z0, NULL);
    dy[0] = y[1];
    dy[1] = -sd_pulse(s->sh, t) - 4 * ((SD_C + s->cdyn) * y[1] + f + s->kdyn * y[0]) / SD_MASS;
}

/* Classical RK4 with step h (the pulse's end falls on a step), keeping the extremes of z:
 * the crest between samples from the parabola through the three samples around it. */
static void sd_rk4(const sdof *s, double t_end, double h, double *zmax, double *tmax,
                   double *zmin, double *tmin)
{
    double y[2] = {0, 0}, zp = 0, zpp = 0, t = 0;
    *zmax = *zmin = *tmax = *tmin = 0;
    size_t nsteps = (size_t)llround(t_end / h);
    for (size_t i = 0; i < nsteps; i++) {
        double k1[2], k2[2], k3[2], k4[2], yt[2];
        sd_rhs(s, t, y, k1);
        for (int j = 0; j < 2; j++)
            yt[j] = y[j] + 0.5 * h * k1[j];
        sd_rhs(s, t + 0.5 * h, yt, k2);
        for (int j = 0; j < 2; j++)
            yt[j] = y[j] + 0.5 * h * k2[j];
        sd_rhs(s, t + 0.5 * h, yt, k3);
        for (int j = 0; j < 2; j++)
            yt[j] = y[j] + h * k3[j];
        sd_rhs(s, t + h, yt, k4);
        for (int j = 0; j < 2; j++)
            y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
        t = (double)(i + 1) * h;
        if (i >= 1 && ((zp >= zpp && zp >= y[0]) || (zp <= zpp && zp <= y[0]))) {
            double den = zpp - 2 * zp + y[0];
            double off = den != 0 ? 0.5 * (zpp - y[0]) / den : 0;
            double v = zp - 0.25 * (zpp - y[0]) * off, tv = t - h + off * h;
            if (v > *zmax) {
                *zmax = v;
                *tmax = tv;
            }
            if (v < *zmin) {
                *zmin = v;
                *tmin = tv;
            }
        }
        zpp = zp;
        zp = y[0];
    }
}

static void check_sdof(vo_law_kind kind, vo_pulse pulse, double peak, double dur, double z0)
{
    vibopt_problem *p = snubbed_problem(kind);
    vo_shock *sh = fx_add_shock(p, "bump", pulse, peak, dur, 0, 0, 1, 0);
    sh->t_end = 0.25;
    double q_op[6] = {0, 0, z0, 0, 0, 0};
    run r = run_all(p, 0, p, z0 != 0 ? q_op : NULL);
    const vibopt_shock_result *res = vibopt_shock_get(r.w, 0);
    assert_int_equal(res->integrated, 1);
    sdof s = {&p->mounts[0].law[2], sh, z0, 0, 0};
    double zmax, tmax, zmin, tmin;
    sd_rk4(&s, sh->t_end, 2e-6, &zmax, &tmax, &zmin, &tmin);
    /* the gap is really crossed: the snubber or the table's stiff end takes part */
    assert_true(z0 + zmax > 0.0025 || z0 + zmin < -0.005);
    double sc = fmax(zmax, -zmin);
    for (size_t m = 0; m < 4; m++) {
        const vibopt_shock_mount_peak *mp = &res->mounts[m];
        assert_close(mp->max_deflection[2], zmax, 1e-3 * sc, "zmax", m);
        assert_close(mp->min_deflection[2], zmin, 1e-3 * sc, "zmin", m);
        assert_close(mp->time_of_max[2], tmax, 1e-3 * tmax, "tmax", m);
        assert_close(mp->time_of_min[2], tmin, 1e-3 * tmin, "tmin", m);
        /* the transverse axes do not move (symmetry) */
        assert_true(mp->peak_deflection[0] < 1e-6 * sc && mp->peak_deflection[1] < 1e-6 * sc);
        /* total deflection and the law at its extremes */
        double hi = z0 + mp->max_deflection[2], lo = z0 + mp->min_deflection[2];
        assert_close(mp->total_max[2], hi, 1e-15, "total_max", m);
        assert_close(mp->total_min[2], lo, 1e-15, "total_min", m);
        const vo_law *L = &p->mounts[m].law[2];
        double f = fmax(fabs(vo_law_force(L, SD_K, hi, NULL)), fabs(vo_law_force(L, SD_K, lo, NULL)));
        assert_close(mp->peak_force[2], f, 1e-12 * f, "peak_force", m);
        double want_f = fmax(fabs(vo_law_force(L, SD_K, z0 + zmax, NULL)),
                             fabs(vo_law_force(L, SD_K, z0 + zmin, NULL)));
        assert_close(mp->peak_force[2], want_f, 1e-3 * want_f, "peak_force vs RK4", m);
        double used = hi / 0.007 >= -lo / 0.011 ? hi / 0.007 : lo / 0.011;
        assert_close(mp->peak_travel_used[2], used, 1e-12, "peak_travel_used", m);
    }
    run_free(&r);
    vibopt_problem_free(p);
}

static void snubbered_axis_should_match_fixed_step_integration(void **state)
{
    (void)state;
    check_sdof(VO_LAW_SNUBBER, VO_PULSE_HALF_SINE, 9 * FX_G, 0.012, 0);
}

static void table_axis_should_match_fixed_step_integration_under_a_rectangular_pulse(void **state)
{
    (void)state;
    check_sdof(VO_LAW_TABLE, VO_PULSE_RECTANGULAR, 4 * FX_G, 0.02, 0);
}

static void snubbered_axis_should_start_from_the_operating_point(void **state)
{
    (void)state;
    /* preloaded 2 mm into jounce: the snubber's jounce gap is 0.5 mm away */
    check_sdof(VO_LAW_SNUBBER, VO_PULSE_HALF_SINE, 5 * FX_G, 0.012, 0.002);
}

static void integration_failure_should_name_the_shock(void **state)
{
    (void)state;
    vibopt_problem *p = snubbed_problem(VO_LAW_SNUBBER);
    for (size_t m = 0; m < 4; m++)
        p->mounts[m].law[2].rate = NAN;   /* beyond the gap the force is not a number */
    fx_add_shock(p, "pothole", VO_PULSE_HALF_SINE, 9 * FX_G, 0.012, 0, 0, 1, 0);
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_shock *w = vibopt_shock_create(p);
    assert_int_equal(vibopt_shock_plan(w, p, s), VIBOPT_OK);
    vibopt_status st = vibopt_shock_run(w, p, 0);
    assert_int_equal(st, VIBOPT_ENUMERIC);
    assert_non_null(strstr(vibopt_shock_errmsg(w), "shock pothole"));
    assert_non_null(strstr(vibopt_shock_errmsg(w), "time integration failed"));
    assert_non_null(strstr(vibopt_shock_errmsg(w), "not a finite number"));
    assert_int_equal(vibopt_shock_get(w, 0)->valid, 0);
    vibopt_shock_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* ---- dynamic rates on a curved axis (contract part three) ------------------------------- */

#define DY_RATIO 1.4
#define DY_ETA 0.1
#define DY_PRELOAD 9200.0   /* N down in all: each w axis 0.5 mm past the -4 mm gap */

/* The snubbered body preloaded into its rebound snubber (tangent k_t = 2.2e6 N/m per w
 * axis) as its operating point, each w axis with ratio 1.4 and loss factor 0.1; the lowest
 * mode is yaw on the linear u and v axes (no dynamic rates there), so f1 is known by hand. */
static vibopt_problem *dynamic_snubbed(double peak, int with_op)
{
    vibopt_problem *p = fx_with_weight(snubbed_problem(VO_LAW_SNUBBER));
    p->gravity[2] = -FX_G;
    p->loads[0].body = 0;
    p->loads[0].force[2] = -(DY_PRELOAD - SD_MASS * FX_G);
    p->operating_point = with_op ? 0 : VO_NONE;
    for (size_t m = 0; m < 4; m++) {
        p->mounts[m].dynamic = 1;
        p->mounts[m].dyn[2].kind = VO_DYN_CONST;
        p->mounts[m].dyn[2].ratio = DY_RATIO;
        p->mounts[m].dyn[2].eta = DY_ETA;
    }
    /* base pulse downwards: the body lifts out of the snubber first */
    vo_shock *sh = fx_add_shock(p, "bump", VO_PULSE_HALF_SINE, peak, 0.010, 0, 0, -1, 0);
    sh->t_end = 0.25;
    return p;
}

/* The independent numbers: z_op past the gap, k_t, f1 (yaw: u at |y| = 0.2, v at |x| =
 * 0.25 from the COG), and the rule's increment and viscous damping per mount. */
static void dynamic_by_hand(int with_op, double *z0, double *kt, double *f1, double *kdyn,
                            double *cdyn)
{
    const double rate = 1.9e6, gap = -0.004;
    *z0 = with_op ? (-DY_PRELOAD / 4 + rate * gap) / (SD_K + rate) : 0;
    *kt = with_op ? SD_K + rate : SD_K;
    *f1 = sqrt(4 * (150e3 * 0.2 * 0.2 + 170e3 * 0.25 * 0.25) / 110) / (2 * VO_PI);
    *kdyn = (DY_RATIO - 1) * *kt;
    *cdyn = DY_RATIO * DY_ETA * *kt / (2 * VO_PI * *f1);
}

static const vibopt_shock_result *analyse(vibopt_analysis **a, const vibopt_problem *p)
{
    *a = vibopt_analysis_create(p);
    assert_non_null(*a);
    vibopt_status st = vibopt_analysis_run(*a, p);
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_analysis_errmsg(*a));
    assert_int_equal(st, VIBOPT_OK);
    return vibopt_shock_get(vibopt_analysis_shock(*a), 0);
}

/* A 10 g bump takes the axes out of the snubber and back: the integrated shock equals a
 * fixed-step integration of f(d) + (Re g - 1) k_t (d - d_op) + viscous Im g k_t / (2 pi f1). */
static void check_dynamic_sdof(int with_op, double peak)
{
    double z0, kt, f1, kdyn, cdyn;
    dynamic_by_hand(with_op, &z0, &kt, &f1, &kdyn, &cdyn);
    vibopt_problem *p = dynamic_snubbed(peak, with_op);
    vibopt_analysis *a;
    const vibopt_shock_result *res = analyse(&a, p);
    assert_int_equal(res->integrated, 1);
    assert_close(vibopt_analysis_modes(a)->freq_hz[0], f1, 1e-9 * f1, "f1", 0);
    vo_shock down = p->shocks[0];   /* sd_rhs takes the pulse along +z */
    down.peak = -down.peak;
    sdof s = {&p->mounts[0].law[2], &down, z0, kdyn, cdyn};
    double zmax, tmax, zmin, tmin;
    sd_rk4(&s, p->shocks[0].t_end, 2e-6, &zmax, &tmax, &zmin, &tmin);
    /* the law's kink is crossed: out of the snubber, or into one from the middle */
    assert_true(with_op ? z0 + zmax > -0.004 : zmax > 0.0025 || zmin < -0.004);
    double sc = fmax(zmax, -zmin);
    for (size_t m = 0; m < 4; m++) {
        const vibopt_shock_mount_peak *mp = &res->mounts[m];
        assert_close(mp->total_max[2] - mp->max_deflection[2], z0, 1e-12, "d_op", m);
        assert_close(mp->max_deflection[2], zmax, 1e-5 * sc, "zmax", m);
        assert_close(mp->min_deflection[2], zmin, 1e-5 * sc, "zmin", m);
        assert_close(mp->time_of_max[2], tmax, 1e-4 * tmax, "tmax", m);
        /* the elastic force includes the dynamic increment */
        const vo_law *L = &p->mounts[m].law[2];
        double f = fmax(fabs(vo_law_force(L, SD_K, z0 + zmax, NULL) + kdyn * zmax),
                        fabs(vo_law_force(L, SD_K, z0 + zmin, NULL) + kdyn * zmin));
        assert_close(mp->peak_force[2], f, 1e-4 * f, "peak_force", m);
    }
    /* the report runs the shock again on the design itself: the same response */
    vibopt_shock_mount_peak first = res->mounts[0];
    assert_int_equal(vibopt_shock_run(a->shock, p, 0), VIBOPT_OK);
    assert_true(res->mounts[0].max_deflection[2] == first.max_deflection[2] &&
                res->mounts[0].min_deflection[2] == first.min_deflection[2] &&
                res->mounts[0].peak_force[2] == first.peak_force[2]);
    /* the optimiser's evaluation of the design as written runs the same shock */
    fx_var(p, "k", VO_PARAM_K_SCALE, 0.5, 2.0, 4, (size_t)0, 1.0, (size_t)1, 1.0, (size_t)2,
           1.0, (size_t)3, 1.0);
    fx_term(p, VIBOPT_TERM_SHOCK_DEFLECTION, 1);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    for (size_t m = 0; m < 4; m++)
        assert_close(o->shock_ratio[3 * m + 2] * p->mounts[m].travel[2],
                     res->mounts[m].peak_deflection[2],
                     1e-12 * res->mounts[m].peak_deflection[2], "objective's shock", m);
    vibopt_objective_free(o);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

static void dynamic_rate_on_a_curve_should_match_fixed_step_integration(void **state)
{
    (void)state;
    check_dynamic_sdof(1, 10 * FX_G);
}

/* Without an operating point d_op = 0 and k_t is the slope at 0: the increment is
 * (Re g - 1) k d, not the whole curve scaled by Re g. */
static void dynamic_rate_on_a_curve_without_operating_point_should_match_too(void **state)
{
    (void)state;
    check_dynamic_sdof(0, 9 * FX_G);
}

/* A bump too small to leave the snubber's segment: the curved model is the linear k_t g(f1)
 * model, which the exact modal path solves on a twin with linear w axes at k_t. */
static void small_shock_on_a_curve_should_equal_the_linear_k_t_g_model(void **state)
{
    (void)state;
    double z0, kt, f1, kdyn, cdyn;
    dynamic_by_hand(1, &z0, &kt, &f1, &kdyn, &cdyn);
    vibopt_problem *p = dynamic_snubbed(0.02 * FX_G, 1);
    vibopt_problem *q = snubbed_problem(VO_LAW_LINEAR);
    for (size_t m = 0; m < 4; m++) {
        q->mounts[m].k[2] = q->mounts[m].law[2].k_ref = kt;
        q->mounts[m].dynamic = 1;
        q->mounts[m].dyn[2] = p->mounts[m].dyn[2];
    }
    vo_shock *sh = fx_add_shock(q, "bump", VO_PULSE_HALF_SINE, 0.02 * FX_G, 0.010, 0, 0, -1, 0);
    sh->t_end = 0.25;
    vibopt_analysis *a, *b;
    const vibopt_shock_result *rp = analyse(&a, p), *rq = analyse(&b, q);
    assert_int_equal(rp->integrated, 1);
    assert_int_equal(rq->integrated, 0);
    for (size_t m = 0; m < 4; m++) {
        const vibopt_shock_mount_peak *mp = &rp->mounts[m], *mq = &rq->mounts[m];
        double sc = mq->peak_deflection[2];
        assert_true(z0 + mp->max_deflection[2] < -0.004);   /* never out of the snubber */
        assert_close(mp->max_deflection[2], mq->max_deflection[2], 1e-5 * sc, "max", m);
        assert_close(mp->min_deflection[2], mq->min_deflection[2], 1e-5 * sc, "min", m);
        /* the force about the operating point is k_t Re g(f1) d */
        double f_op = vo_law_force(&p->mounts[m].law[2], SD_K, z0, NULL);
        double want = fmax(fabs(f_op + DY_RATIO * kt * mq->max_deflection[2]),
                           fabs(f_op + DY_RATIO * kt * mq->min_deflection[2]));
        assert_close(mp->peak_force[2], want, 1e-6 * want, "peak_force", m);
    }
    vibopt_analysis_free(a);
    vibopt_analysis_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* ---- the mount specification sheet ----------------------------------------------------- */

static size_t split(char *line, char **cells, size_t max)
{
    size_t n = 0;
    line[strcspn(line, "\n")] = '\0';
    for (char *c = line; n < max;) {
        cells[n++] = c;
        char *e = strchr(c, ',');
        if (!e)
            break;
        *e = '\0';
        c = e + 1;
    }
    return n;
}

/* A weight load case and a bump on the snubbered body, started from an operating point
 * 4.5 mm into rebound (beyond the snubber's gap): mounts.csv holds the rates, the law's tangent there, the static
 * forces as preload, the largest force over the case and the shock and both sides'
 * largest travel shares. */
#define X 18
static void mounts_csv_should_hold_the_specification_sheet(void **state)
{
    (void)state;
    vibopt_problem *p = fx_with_weight(snubbed_problem(VO_LAW_SNUBBER));
    p->gravity[2] = -FX_G;
    p->mounts[2].part = "EM-300";
    fx_add_shock(p, "bump", VO_PULSE_HALF_SINE, 25 * FX_G, 0.012, 0, 0, 1, 0);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    double q_op[6] = {0, 0, -0.0045, 0, 0, 0};
    vo_shock_set_operating(a->shock, p, q_op);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_shock_result *sr = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    const vibopt_static_case *sc = vibopt_static_get(vibopt_analysis_static(a), 0);
    assert_int_equal(sr->integrated, 1);
    char dir[] = "/tmp/vibopt-mounts-XXXXXX", err[VO_ERRMSG_MAX] = "", path[512];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(vo_csv_write_mounts(p, a, dir, err), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/mounts.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096], *c[64];
    assert_non_null(fgets(line, sizeof line, f));
    /* after the peak forces: 12 travel and gap sides, then at the one spec frequency (no
     * engine: 100 Hz) 3 storage rates and 3 loss angles (contract 10.7); X shifts by them */
    assert_int_equal(split(line, c, 64), 31 + 18);
    assert_string_equal(c[0], "mount");
    assert_string_equal(c[3], "x [m]");
    assert_string_equal(c[11], "k_w [N/m]");
    assert_string_equal(c[14], "tangent_w [N/m]");
    assert_string_equal(c[17], "weight.preload_w [N]");
    assert_string_equal(c[20], "peak_force_w [N]");
    /* the sides by the deflection's sign, and which one compresses (contract part three) */
    assert_string_equal(c[23], "travel_neg_w [m]");
    assert_string_equal(c[29], "gap_neg_w [m]");
    assert_string_equal(c[32], "gap_pos_w [m]");
    assert_string_equal(c[35], "storage_rate_w_100Hz [N/m]");
    assert_string_equal(c[38], "loss_angle_w_100Hz [rad]");
    assert_string_equal(c[23 + X], "travel_used_neg_w [1]");
    assert_string_equal(c[26 + X], "travel_used_pos_w [1]");
    assert_string_equal(c[29 + X], "compression_w");
    assert_string_equal(c[30 + X], "part");
    size_t rows = 0;
    while (fgets(line, sizeof line, f)) {
        size_t m = rows++;
        assert_int_equal(split(line, c, 64), 31 + X);
        assert_string_equal(c[0], p->mounts[m].name);
        assert_string_equal(c[2], "ground");
        assert_close(strtod(c[3], NULL), p->mounts[m].pos[0], 1e-12, "x", m);
        assert_close(strtod(c[11], NULL), SD_K, 1e-6, "k_w", m);
        /* beyond the rebound gap the tangent is the rate plus the snubber's; u is linear */
        assert_close(strtod(c[14], NULL), SD_K + 1.9e6, 1e-6, "tangent_w", m);
        assert_close(strtod(c[9], NULL), 150e3, 1e-6, "k_u", m);
        double pre = sc->mounts[m].force[2];
        assert_close(strtod(c[17], NULL), pre, 1e-8 * fabs(pre), "preload_w", m);
        assert_true(fabs(pre - SD_MASS * FX_G / 4) < 1e-6 * SD_MASS * FX_G);
        const vibopt_shock_mount_peak *mp = &sr->mounts[m];
        double pf = fmax(fabs(pre), mp->peak_force[2]);
        assert_close(strtod(c[20], NULL), pf, 1e-8 * pf, "peak_force_w", m);
        /* the shock from the operating point reaches both sides of w's travel */
        assert_true(mp->total_max[2] > 0 && mp->total_min[2] < 0);
        double jw = mp->total_max[2] / 0.007, rw = -mp->total_min[2] / 0.011;
        double ds = sc->mounts[m].deflection[2];
        if (ds < 0)
            rw = fmax(rw, -ds / 0.011);
        else
            jw = fmax(jw, ds / 0.007);
        assert_close(strtod(c[26 + X], NULL), jw, 1e-8, "travel_used_pos_w", m);
        assert_close(strtod(c[23 + X], NULL), rw, 1e-8, "travel_used_neg_w", m);
        assert_string_equal(c[27 + X], "");             /* u, v: no compression side */
        assert_string_equal(c[29 + X], "negative");     /* w: the default */
        assert_string_equal(c[30 + X], m == 2 ? "EM-300" : "");
        /* the sides as written, the snubber's gaps, and the rate at 100 Hz about the
         * tangent (no dynamic form: k_t, loss angle atan(eta)) */
        assert_close(strtod(c[23], NULL), -0.011, 1e-12, "travel_neg_w", m);
        assert_close(strtod(c[26], NULL), 0.007, 1e-12, "travel_pos_w", m);
        const vo_law *L = &p->mounts[m].law[2];
        assert_close(strtod(c[29], NULL), L->gap_lo, 1e-12, "gap_neg_w", m);
        assert_close(strtod(c[32], NULL), L->gap_hi, 1e-12, "gap_pos_w", m);
        assert_string_equal(c[27], "");                 /* u: no snubber, no gap */
        assert_close(strtod(c[35], NULL), SD_K + 1.9e6, 1e-8, "storage_rate_w_100Hz", m);
        assert_close(strtod(c[38], NULL), atan(p->mounts[m].eta), 1e-12, "loss_angle_w", m);
    }
    fclose(f);
    assert_int_equal(rows, 4);
    remove(path);
    rmdir(dir);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(integrator_should_agree_with_the_exact_linear_solution),
        cmocka_unit_test(snubbered_axis_should_match_fixed_step_integration),
        cmocka_unit_test(table_axis_should_match_fixed_step_integration_under_a_rectangular_pulse),
        cmocka_unit_test(snubbered_axis_should_start_from_the_operating_point),
        cmocka_unit_test(integration_failure_should_name_the_shock),
        cmocka_unit_test(mounts_csv_should_hold_the_specification_sheet),
        cmocka_unit_test(dynamic_rate_on_a_curve_should_match_fixed_step_integration),
        cmocka_unit_test(dynamic_rate_on_a_curve_without_operating_point_should_match_too),
        cmocka_unit_test(small_shock_on_a_curve_should_equal_the_linear_k_t_g_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
