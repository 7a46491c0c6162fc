/* test_harmonic_point.c: the in-line per-point path of small harmonic sweeps (assembly, LU,
 * solve, mount outputs done by hand on the real and imaginary parts; for one body unrolled,
 * partly on pairs of doubles, dynamic rates included) held to the C99 complex code it
 * replaced, reproduced here as it was. */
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
#include "vibopt/assemble.h"
#include "vibopt/harmonic.h"
#include "solve/assemble_impl.h"
#include "solve/harmonic_impl.h"
#include "solve/small_lu.h"   /* VO_CMPLX */
#include "fixture.h"

/* With GCC 12's complex lowering and libgcc's __divdc3 (the toolchain the library's hand
 * arithmetic mirrors) the two paths agree bit for bit, signed zeros included (a DOF the load
 * does not move has phase 0, -0 or pi by them); elsewhere to rounding. */
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#define BITWISE 1
#else
#define BITWISE 0
#endif

static void same(double got, double want, const char *what, size_t i)
{
    int ok = BITWISE ? memcmp(&got, &want, sizeof got) == 0 || (isnan(got) && isnan(want))
                     : fabs(got - want) <= 1e-12 * fabs(want) + 1e-300 ||
                           (isnan(got) && isnan(want));
    if (!ok) {
        print_error("%s at point %zu: got %a want %a\n", what, i, got, want);
        fail();
    }
}

/* Phases: where the build links glibc's vector atan2 (VO_HAVE_MVEC, solve/harmonic_phases.c)
 * the library takes them two at a time from it, within 2 ulp of carg and on the same side
 * of every axis (the sign bit kept: 0, -0 and pi stay apart); otherwise as same(). */
static void same_phase(double got, double want, size_t i)
{
#if defined(VO_HAVE_MVEC)
    int64_t g, w;
    memcpy(&g, &got, sizeof g);
    memcpy(&w, &want, sizeof w);
    if ((isnan(got) && isnan(want)) || (signbit(got) == signbit(want) && llabs(g - w) <= 2))
        return;
    print_error("phase at point %zu: got %a want %a (more than 2 ulp)\n", i, got, want);
    fail();
#else
    same(got, want, "phase", i);
#endif
}

/* ---- the replaced code, as it was (C99 complex) -------------------------------------- */

static int old_lu(double complex *A, size_t n, int *piv, double complex *dinv)
{
    for (size_t k = 0; k < n; k++) {
        size_t p = k;
        double best = 0;
        for (size_t i = k; i < n; i++) {
            double a = fabs(creal(A[k * n + i])) + fabs(cimag(A[k * n + i]));
            if (a > best) {
                best = a;
                p = i;
            }
        }
        piv[k] = (int)p;
        if (best == 0)
            return 1;
        if (p != k)
            for (size_t j = 0; j < n; j++) {
                double complex t = A[j * n + k];
                A[j * n + k] = A[j * n + p];
                A[j * n + p] = t;
            }
        double complex inv = dinv[k] = 1.0 / A[k * n + k];
        for (size_t i = k + 1; i < n; i++)
            A[k * n + i] *= inv;
        for (size_t j = k + 1; j < n; j++) {
            double complex akj = A[j * n + k];
            if (akj == 0)
                continue;
            for (size_t i = k + 1; i < n; i++)
                A[j * n + i] -= A[k * n + i] * akj;
        }
    }
    return 0;
}

static void old_solve(const double complex *A, size_t n, const int *piv,
                      const double complex *dinv, double complex *b)
{
    for (size_t k = 0; k < n; k++) {
        size_t p = (size_t)piv[k];
        double complex t = b[k];
        b[k] = b[p];
        b[p] = t;
    }
    for (size_t k = 0; k < n; k++)
        for (size_t i = k + 1; i < n; i++)
            b[i] -= A[k * n + i] * b[k];
    for (size_t k = n; k-- > 0;) {
        double complex s = b[k];
        for (size_t j = k + 1; j < n; j++)
            s -= A[j * n + k] * b[j];
        b[k] = s * dinv[k];
    }
}

static double mag(double complex z)
{
    return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z));
}

/* A mount axis' complex rate at f as the library writes it (solve/harmonic.c axis_rate). */
static double complex rate_of(const vo_mount *mt, size_t a, double f)
{
    if (mt->dyn[a].kind == VO_DYN_NONE)
        return mt->k[a] * (1 + I * mt->eta);
    double re, im;
    vo_dyn_g(&mt->dyn[a], f, &re, &im);
    return mt->k[a] * (re + I * im);
}

/* Z += (rate at f - k) v v^T for every dynamic axis of p's mounts (one body: v is row a of
 * Gb), as the code before the one-body path did it: the frequency-independent axes into
 * the real base Kd, Khd first (once per sweep), then the frequency-dependent ones into the
 * complex Z, each entry (z v_c) v_r. */
static void dynamic_base(const vibopt_problem *p, const double *G, size_t n, double *Kd,
                         double *Khd)
{
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        for (size_t a = 0; mt->dynamic && a < 3; a++) {
            if (mt->dyn[a].kind == VO_DYN_NONE || vo_dyn_depends_on_f(&mt->dyn[a]))
                continue;
            const double *v = G + 36 * m + 6 * a;
            double complex z = rate_of(mt, a, 0) - mt->k[a];
            for (size_t c = 0; c < 6; c++)
                for (size_t r = 0; r < 6; r++) {
                    Kd[c * n + r] += creal(z) * v[c] * v[r];
                    Khd[c * n + r] += cimag(z) * v[c] * v[r];
                }
        }
    }
}

static void dynamic_axes(const vibopt_problem *p, const double *G, size_t n, double f,
                         double complex *Z)
{
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        for (size_t a = 0; mt->dynamic && a < 3; a++) {
            if (!vo_dyn_depends_on_f(&mt->dyn[a]))
                continue;
            const double *v = G + 36 * m + 6 * a;
            double complex z = rate_of(mt, a, f) - mt->k[a];
            for (size_t c = 0; c < 6; c++) {
                double zi = cimag(z) * v[c];
                double complex zc = VO_CMPLX(creal(z) * v[c] + 0.0 * zi, zi);
                for (size_t r = 0; r < 6; r++)
                    Z[c * n + r] += zc * v[r];
            }
        }
    }
}

/* One grid point of the direct path as it was: X, then every mount's deflection and force
 * and the total ground force, checked against the stored row i of r. */
static void check_point(const vibopt_problem *p, const vibopt_system *s,
                        const vibopt_harmonic_result *r, size_t i, const double *P, double *G,
                        double *T, const double *Kd, const double *Khd)
{
    size_t n = s->n;
    double f = r->freq_hz[i], om = 2 * VO_PI * f, om2 = om * om;
    double complex Z[144], X[12], dinv[12];
    int piv[12];
    for (size_t k = 0; k < n * n; k++) {
        double re = Kd[k] - om2 * s->M[k], im = Khd[k] + om * s->C[k];
        Z[k] = re + I * im;
    }
    dynamic_axes(p, G, n, f, Z);
    double scale, torque, applied;
    vo_harmonic_excitation(&p->harmonics[0], f, 0, &scale, &torque, &applied);
    for (size_t k = 0; k < n; k++)
        X[k] = 1.0 * (scale * P[k]);
    assert_int_equal(old_lu(Z, n, piv, dinv), 0);
    old_solve(Z, n, piv, dinv, X);
    for (size_t k = 0; k < n; k++) {
        same(r->amplitude[i * n + k], mag(X[k]), "amplitude", i);
        same_phase(r->phase[i * n + k], carg(X[k]), i);
    }
    double complex tot[3] = {0, 0, 0};
    for (size_t m = 0; m < p->nmounts; m++) {
        const vo_mount *mt = &p->mounts[m];
        const double *Gb = G + 36 * m, *Gt = Gb + 18, *Tm = T + 9 * m;
        double complex d[3], fl[3];
        double fm = 0;
        for (size_t a = 0; a < 3; a++) {
            double complex v = 0;
            for (size_t j = 0; j < 6; j++)
                v += Gb[6 * a + j] * X[6 * mt->body + j];
            if (mt->to != VO_GROUND)
                for (size_t j = 0; j < 6; j++)
                    v += Gt[6 * a + j] * X[6 * mt->to + j];
            d[a] = v;
            fl[a] = (rate_of(mt, a, f) + I * om * mt->c[a]) * v;
            same(r->deflection[(i * p->nmounts + m) * 3 + a], mag(d[a]), "deflection", i);
            same(r->force[(i * p->nmounts + m) * 3 + a], mag(fl[a]), "force", i);
            fm += creal(fl[a] * conj(fl[a]));
        }
        same(r->transmissibility[i * p->nmounts + m], applied > 0 ? sqrt(fm) / applied : NAN,
             "mount transmissibility", i);
        if (mt->to == VO_GROUND)
            for (size_t a = 0; a < 3; a++)
                tot[a] += Tm[3 * a] * fl[0] + Tm[3 * a + 1] * fl[1] + Tm[3 * a + 2] * fl[2];
    }
    double g = sqrt(creal(tot[0] * conj(tot[0]) + tot[1] * conj(tot[1]) + tot[2] * conj(tot[2])));
    same(r->total_transmissibility[i], applied > 0 ? g / applied : NAN, "transmissibility", i);
}

/* ---- designs ------------------------------------------------------------------------- */

static uint64_t rng = 0x9e3779b97f4a7c15u;
static double uniform(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* The engine's design as written (symmetric: half its DOFs exactly at rest), then designs
 * turned, moved and damped at random: some axes undamped, a loss factor or none, and damping
 * a millionth of the usual (where the in-line bound on the condition number fails and the
 * Hager-Higham estimate decides, at the natural frequencies on the grid). */
static void perturb(vibopt_problem *p, int trial)
{
    if (trial == 0)
        return;
    for (size_t m = 0; m < p->nmounts; m++) {
        vo_mount *mt = &p->mounts[m];
        for (int a = 0; a < 3; a++) {
            if (trial % 2) {
                mt->pos[a] += 0.04 * (uniform() - 0.5);
                mt->orient[a] = 0.5 * (uniform() - 0.5);
            }
            mt->k[a] *= 0.5 + 1.5 * uniform();
            mt->c[a] *= uniform() < 0.25 ? 0 : 2 * uniform();
            if (trial % 5 == 4)
                mt->c[a] *= 1e-6;
        }
        mt->eta = trial % 3 == 2 ? 0.12 * uniform() * (trial % 5 == 4 ? 1e-6 : 1) : 0;
    }
}

/* Dynamic rates on every mount (the reader sets eta 0 on such a mount): trial 0 as the
 * bench (a hydromount on the front mounts' w axes, ratio 1.3 and loss factor 0.1 on every
 * other axis), later trials a random form per axis (none, constant or hydromount). */
static void dynamic_rates(vibopt_problem *p, int trial)
{
    for (size_t m = 0; m < p->nmounts; m++) {
        vo_mount *mt = &p->mounts[m];
        mt->dynamic = 1;
        mt->eta = 0;
        for (int a = 0; a < 3; a++) {
            double u = trial ? uniform() : (a == 2 && mt->pos[0] > 0 ? 0.9 : 0.5);
            mt->dyn[a].kind = u < 0.15 ? VO_DYN_NONE : VO_DYN_CONST;
            mt->dyn[a].ratio = trial ? 1 + 0.6 * uniform() : 1.3;
            mt->dyn[a].eta = trial ? 0.2 * uniform() : 0.1;
            if (u > 0.65)
                vo_dyn_hydro_set(&mt->dyn[a], trial ? 6 + 20 * uniform() : 11,
                                 (trial ? 15 + 50 * uniform() : 40) * VO_PI / 180);
        }
    }
}

/* Trial `trial` of p0 (perturbed; dynamic rates when asked), assembled, and its harmonic
 * workspace; free_trial frees the three. */
static void make_trial(const vibopt_problem *p0, int trial, int dynamic, vibopt_problem **p,
                       vibopt_system **s, vibopt_harmonic **w)
{
    *p = vibopt_problem_copy(p0);
    assert_non_null(*p);
    perturb(*p, trial);
    if (dynamic)
        dynamic_rates(*p, trial);
    *s = vibopt_system_create(*p);
    *w = vibopt_harmonic_create(*p);
    assert_true(*s && *w);
    assert_int_equal(vibopt_system_run(*s, *p), VIBOPT_OK);
}

static void free_trial(vibopt_problem *p, vibopt_system *s, vibopt_harmonic *w)
{
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void compare_designs(vibopt_problem *p0, int trials, int dynamic)
{
    size_t n = 6 * p0->nbodies;
    double P[12], Pc[12], Kd[144], Khd[144], *G = malloc(36 * p0->nmounts * sizeof *G);
    double *T = malloc(9 * p0->nmounts * sizeof *T);
    assert_true(n <= 12 && G && T);
    for (int trial = 0; trial < trials; trial++) {
        vibopt_problem *p;
        vibopt_system *s;
        vibopt_harmonic *w;
        make_trial(p0, trial, dynamic, &p, &s, &w);
        vibopt_status st = vibopt_harmonic_run(w, p, s, 0);
        if (st != VIBOPT_OK) {   /* an undamped mode on the grid: refused, as it was */
            assert_int_equal(st, VIBOPT_ESINGULAR);
        } else {
            const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
            for (size_t m = 0; m < p->nmounts; m++)
                vo_mount_map(p, &p->mounts[m], G + 36 * m, G + 36 * m + 18, T + 9 * m);
            vo_harmonic_patterns(p, &p->harmonics[0], P, Pc);
            memcpy(Kd, s->K, n * n * sizeof *Kd);
            memcpy(Khd, s->Kh, n * n * sizeof *Khd);
            if (vo_problem_has_dynamic(p))
                dynamic_base(p, G, n, Kd, Khd);
            for (size_t i = 0; i < r->npoints; i++)
                check_point(p, s, r, i, P, G, T, Kd, Khd);
        }
        free_trial(p, s, w);
    }
    free(G);
    free(T);
}

static void harmonic_points_should_equal_the_complex_code_on_one_body(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    compare_designs(p, 30, 0);
    vibopt_problem_free(p);
}

/* The same with dynamic rates (the one-body path's unrolled assembly of the
 * frequency-dependent axes): the bench's hydromounts and rubber, then loss angles, peaks,
 * ratios and the axes that carry which form drawn at random. */
static void harmonic_points_should_equal_the_complex_code_with_dynamic_rates(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    compare_designs(p, 30, 1);
    vibopt_problem_free(p);
}

/* Two bodies (12 DOFs, the in-line path's largest): mounts between them, a force load. */
static vibopt_problem *two_body_problem(void)
{
    vibopt_problem *p = fx_problem(2, 6);
    fx_body(p, 0, "engine", 183.5, 0.02, 0.01, 0.11, 21.3, 34.7, 29.1);
    fx_body(p, 1, "subframe", 38.7, 0.1, 0.0, -0.2, 2.2, 1.3, 3.4);
    for (size_t i = 0; i < 6; i++) {
        double pos[3] = {0.3 * cos(1.1 * (double)i), 0.25 * sin(1.1 * (double)i),
                         -0.1 + 0.03 * (double)i};
        char nm[8];
        snprintf(nm, sizeof nm, "m%zu", i);
        fx_mount(p, i, nm, i < 3 ? 0 : 1, i < 3 ? 1 : VO_GROUND, pos,
                 FX_V3(1.1e5 + 9e3 * (double)i, 0.9e5, 2.1e5), FX_V3(120, 80, 410));
    }
    vo_harmonic *h = fx_add_harmonic(p, "shaker", 0, 1, 40, 120);
    h->force[0] = 37.5;
    h->force[2] = -12.25;
    h->moment[1] = 3.5;
    return p;
}

static void harmonic_points_should_equal_the_complex_code_on_two_bodies(void **state)
{
    (void)state;
    vibopt_problem *p = two_body_problem();
    compare_designs(p, 30, 0);
    vibopt_problem_free(p);
}

/* Dynamic rates without any loss or damping: the undamped modes on the grid are refused
 * (the exact ||Z||_1 for the estimate is rebuilt from the dynamic axes), and a little loss
 * on the rubber lets the same sweep through. */
static void harmonic_should_refuse_undamped_dynamic_rates(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    for (size_t m = 0; m < p->nmounts; m++) {
        vo_mount *mt = &p->mounts[m];
        mt->dynamic = 1;
        for (int a = 0; a < 3; a++) {
            mt->c[a] = 0;
            mt->dyn[a].kind = VO_DYN_CONST;
            mt->dyn[a].ratio = 1;
            mt->dyn[a].eta = 0;
        }
    }
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_ESINGULAR);
    assert_non_null(strstr(vibopt_harmonic_errmsg(w), "undamped resonance of mode"));
    for (size_t m = 0; m < p->nmounts; m++)
        for (int a = 0; a < 3; a++)
            p->mounts[m].dyn[a].eta = 0.01;
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* ---- two points side by side (solve/harmonic_lanes2.c) against one by one ------------------- */

static void same_array(const double *a, const double *b, size_t n, const char *what)
{
    if (n && memcmp(a, b, n * sizeof *a) != 0) {
        for (size_t i = 0; i < n; i++)
            if (memcmp(a + i, b + i, sizeof *a) != 0)
                print_error("%s[%zu]: side by side %a alone %a\n", what, i, a[i], b[i]);
        fail();
    }
}

typedef struct sweep_copy {
    vibopt_status st, st_tr, st_gf, st_both;
    size_t np;
    double *rows;   /* every per-point array of the result, one after another */
    double tr[2], gf, both[4], peak[3 * 8], peak_both[3 * 8];
} sweep_copy;

/* Every driver of case 0 on w (pairs as set), its outputs kept in c. */
static void run_all(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s,
                    sweep_copy *c)
{
    assert_true(p->nmounts <= 8);
    c->st = vibopt_harmonic_run(w, p, s, 0);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    size_t np = c->np = c->st == VIBOPT_OK ? r->npoints : 0, n = r->n, nm = r->nmounts;
    size_t len[8] = {np, np, np * n, np * n, 3 * np * nm, 3 * np * nm, np * nm, np};
    const double *src[8] = {r->freq_hz,    r->applied,    r->amplitude,
                            r->phase,      r->deflection, r->force,
                            r->transmissibility, r->total_transmissibility};
    size_t tot = 0;
    for (int k = 0; k < 8; k++)
        tot += len[k];
    c->rows = malloc((tot ? tot : 1) * sizeof *c->rows);
    assert_non_null(c->rows);
    for (int k = 0, at = 0; k < 8; at += (int)len[k], k++)
        memcpy(c->rows + at, src[k], len[k] * sizeof *c->rows);
    c->st_tr = vo_harmonic_peak_transmissibility(w, p, s, 0, &c->tr[0], &c->tr[1]);
    c->st_gf = vo_harmonic_ground_forces_nat(w, p, s, 0, NULL, &c->gf, c->peak);
    c->st_both = vo_harmonic_both_nat(w, p, s, 0, NULL, &c->both[0], &c->both[1], &c->both[2],
                                      c->peak_both);
}

/* The same statuses and every number bit for bit */
static void same_sweeps(const sweep_copy *a, const sweep_copy *b, size_t n, size_t nm)
{
    assert_int_equal(a->st, b->st);
    assert_int_equal(a->np, b->np);
    same_array(a->rows, b->rows, a->np * (3 + 2 * n + 7 * nm), "sweep");
    assert_int_equal(a->st_tr, b->st_tr);
    assert_int_equal(a->st_gf, b->st_gf);
    assert_int_equal(a->st_both, b->st_both);
    if (a->st_tr == VIBOPT_OK)
        same_array(a->tr, b->tr, 2, "peak transmissibility");
    if (a->st_gf == VIBOPT_OK) {
        same_array(&a->gf, &b->gf, 1, "rms ground force");
        same_array(a->peak, b->peak, 3 * nm, "peak ground force");
    }
    if (a->st_both == VIBOPT_OK) {
        same_array(a->both, b->both, 3, "both");
        same_array(a->peak_both, b->peak_both, 3 * nm, "both peaks");
    }
}

/* run_all with at most `lanes` points side by side, adding how many points it solved alone,
 * in pairs and in fours to counts */
static void run_lanes(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s,
                      size_t lanes, sweep_copy *c, size_t counts[3])
{
    size_t c0[3], c1[3];
    vo_harmonic_set_lanes(w, lanes);
    vo_harmonic_lane_counts(w, c0);
    run_all(w, p, s, c);
    vo_harmonic_lane_counts(w, c1);
    for (int k = 0; k < 3; k++)
        counts[k] += c1[k] - c0[k];
}

/* Each design's sweeps with points in fours (where the processor has AVX2), in pairs and
 * alone: the same statuses and every number bit for bit. c4 and c2 count the points the
 * runs of at most four and of at most two solved alone, in pairs and in fours. */
static void compare_lanes(vibopt_problem *p0, int trials, int dynamic, size_t c4[3],
                          size_t c2[3])
{
    size_t c1[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++)
        c4[k] = c2[k] = 0;
    for (int trial = 0; trial < trials; trial++) {
        vibopt_problem *p;
        vibopt_system *s;
        vibopt_harmonic *w;
        make_trial(p0, trial, dynamic, &p, &s, &w);
        sweep_copy a4, a2, b;
        run_lanes(w, p, s, 4, &a4, c4);
        run_lanes(w, p, s, 2, &a2, c2);
        run_lanes(w, p, s, 1, &b, c1);
        assert_int_equal(c1[1] + c1[2], 0);   /* one at a time: nothing side by side */
        assert_int_equal(c2[2], 0);
        same_sweeps(&a4, &b, s->n, p->nmounts);
        same_sweeps(&a2, &b, s->n, p->nmounts);
        free(a4.rows);
        free(a2.rows);
        free(b.rows);
        free_trial(p, s, w);
    }
}

/* One body, stored and dynamic rates: most points go in fours (in pairs with at most two),
 * and the sweeps are the one-by-one sweeps bit for bit, every driver's. */
static void points_side_by_side_should_equal_points_alone_on_one_body(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    size_t c4[3], c2[3];
    for (int dynamic = 0; dynamic < 2; dynamic++) {
        compare_lanes(p, 30, dynamic, c4, c2);
        if (vo_harmonic_lanes_here() >= 2)
            assert_true(c2[1] > 4 * c2[0]);
        if (vo_harmonic_lanes_here() == 4)
            assert_true(c4[2] > 4 * (c4[0] + c4[1]) && c4[1] > 0);
    }
    vibopt_problem_free(p);
}

/* An order sweep with a crank-torque table and a 2nd-order force, on one body with dynamic
 * rates: the load differs from point to point in each lane. */
static void points_side_by_side_should_equal_points_alone_on_an_order_sweep(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    vo_harmonic *h = &p->harmonics[0];
    double n0 = 10, n1 = 60, sp[3] = {10, 30, 60}, tq[3] = {40, 110, 60};
    h->is_order = 1;
    h->order = 2;
    h->speed[0] = n0;
    h->speed[1] = n1;
    h->range[0] = 2 * n0;
    h->range[1] = 2 * n1;
    h->ncrank = 3;
    h->crank_speed = malloc(sizeof sp);
    h->crank_torque = malloc(sizeof tq);
    assert_true(h->crank_speed && h->crank_torque);
    memcpy(h->crank_speed, sp, sizeof sp);
    memcpy(h->crank_torque, tq, sizeof tq);
    size_t c4[3], c2[3];
    compare_lanes(p, 20, 1, c4, c2);
    if (vo_harmonic_lanes_here() >= 2)
        assert_true(c2[1] > 4 * c2[0]);
    if (vo_harmonic_lanes_here() == 4)
        assert_true(c4[2] > 4 * (c4[0] + c4[1]));
    vibopt_problem_free(p);
}

/* Two bodies (n = 12, mounts between them): the general-n lanes. Undamped designs and their
 * refusals included (perturb's trials), so groups that give up are exercised too. */
static void points_side_by_side_should_equal_points_alone_on_two_bodies(void **state)
{
    (void)state;
    vibopt_problem *p = two_body_problem();
    size_t c4[3], c2[3];
    for (int dynamic = 0; dynamic < 2; dynamic++) {
        compare_lanes(p, 30, dynamic, c4, c2);
        assert_true(dynamic || c2[0] > 0);   /* some refused or parted */
        if (vo_harmonic_lanes_here() >= 2)
            assert_true(c2[1] > 0);
        if (vo_harmonic_lanes_here() == 4)
            assert_true(c4[2] > 0);
    }
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(harmonic_points_should_equal_the_complex_code_on_one_body),
        cmocka_unit_test(harmonic_points_should_equal_the_complex_code_with_dynamic_rates),
        cmocka_unit_test(harmonic_points_should_equal_the_complex_code_on_two_bodies),
        cmocka_unit_test(harmonic_should_refuse_undamped_dynamic_rates),
        cmocka_unit_test(points_side_by_side_should_equal_points_alone_on_one_body),
        cmocka_unit_test(points_side_by_side_should_equal_points_alone_on_an_order_sweep),
        cmocka_unit_test(points_side_by_side_should_equal_points_alone_on_two_bodies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
