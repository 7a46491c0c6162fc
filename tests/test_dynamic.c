/* test_dynamic.c: frequency-dependent rates (contract 6.4): the hydromount's closed form, a
 * mode's fixed point against a scalar root, ratio 1 against the static modes, the harmonic
 * against a direct complex solve, the shock's view, and the reader's three forms. */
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
#include <lapacke.h>
#include "vibopt/assemble.h"
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/shock.h"
#include "vibopt/static.h"
#include "solve/assemble_impl.h"
#include "solve/modal_dynamic.h"
#include "model/dynamic.h"
#include "design/objective_impl.h"
#include "design/robust.h"
#include "vibopt/tra.h"
#include "fixture.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define DEG (M_PI / 180)

static void assert_rel(double got, double want, double rtol, const char *what)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= rtol)) {
        print_error("%s: got %.15g want %.15g (rel err %.3g > %.3g)\n", what, got, want, err,
                    rtol);
        fail();
    }
}

/* Independent of model/dynamic.c: the one-pole form as the contract writes it. */
static double complex hydro_g(double r, double fc, double f)
{
    double complex s = I * f / fc;
    return 1 + (r - 1) * s / (1 + s);
}

/* ---- the hydromount's loss angle ------------------------------------------------------ */

static void hydro_loss_angle_should_peak_at_f_peak_with_phi_max(void **state)
{
    (void)state;
    const double fp = 11.0, phi = 40 * DEG;
    vo_dyn d = {0};
    vo_dyn_hydro_set(&d, fp, phi);
    /* the defining relations */
    assert_rel((d.r - 1) / (2 * sqrt(d.r)), tan(phi), 1e-14, "tan(phi_max)");
    assert_rel(d.fc, fp * sqrt(d.r), 1e-14, "fc");
    /* scan 0.1 .. 100 Hz on a fine logarithmic grid */
    double best = -1, fbest = 0;
    const size_t N = 200000;
    for (size_t i = 0; i <= N; i++) {
        double f = 0.1 * pow(1000.0, (double)i / (double)N), re, im;
        vo_dyn_g(&d, f, &re, &im);
        double complex g = hydro_g(d.r, d.fc, f);
        assert_rel(re, creal(g), 1e-13, "Re g");
        assert_rel(im, cimag(g), 1e-13, "Im g");
        double a = atan2(im, re);
        if (a > best) {
            best = a;
            fbest = f;
        }
    }
    /* the grid's step is 3.5e-5 relative: the peak lies within a step of f_peak */
    assert_rel(fbest, fp, 4e-5, "frequency of the largest loss angle");
    assert_true(best <= phi + 1e-13);
    assert_rel(best, phi, 1e-8, "largest loss angle");
    double re, im, loss;
    vo_dyn_g(&d, fp, &re, &im);
    assert_rel(atan2(im, re), phi, 1e-13, "loss angle at f_peak");
    vo_dyn_factor(&d, fp, NULL, &loss);
    assert_rel(loss, tan(phi), 1e-13, "loss factor at f_peak");
    /* static at 0 Hz, r times stiffer far above fc */
    vo_dyn_g(&d, 0, &re, &im);
    assert_true(re == 1 && im == 0);
    vo_dyn_g(&d, 1e9, &re, &im);
    assert_rel(re, d.r, 1e-12, "high-frequency ratio");
}

static void table_should_interpolate_and_hold_its_ends(void **state)
{
    (void)state;
    double rows[6] = {5, 1.15, 0.08, 50, 1.40, 0.12};
    vo_dyn d = {.kind = VO_DYN_TABLE, .nrows = 2, .rows = rows};
    double s, l;
    vo_dyn_factor(&d, 2, &s, &l);
    assert_true(s == 1.15 && l == 0.08);
    vo_dyn_factor(&d, 80, &s, &l);
    assert_true(s == 1.40 && l == 0.12);
    vo_dyn_factor(&d, 23, &s, &l);   /* 40 % of the way */
    assert_rel(s, 1.15 + 0.4 * 0.25, 1e-14, "table ratio");
    assert_rel(l, 0.08 + 0.4 * 0.04, 1e-14, "table loss");
}

/* ---- modes ------------------------------------------------------------------------------ */

/* One body on four equal mounts in its COG plane, symmetric: the vertical mode is on its own
 * (only the w axes move in it), f_z = sqrt(4 kz Re g(f_z) / m) / 2 pi. */
static vibopt_problem *vertical_sdof(double kz, double f_peak, double phi)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "engine", 187.3, 0.01, -0.02, 0.1, 31, 55, 72);
    for (size_t i = 0; i < 4; i++) {
        double pos[3] = {0.01 + (i & 1 ? 0.3 : -0.3), -0.02 + (i & 2 ? 0.18 : -0.18), 0.1};
        fx_mount(p, i, i == 0 ? "a" : i == 1 ? "b" : i == 2 ? "c" : "d", 0, VO_GROUND, pos,
                 FX_V3(120e3, 140e3, kz), FX_V3(40, 40, 60));
        p->mounts[i].dynamic = 1;
        vo_dyn_hydro_set(&p->mounts[i].dyn[2], f_peak, phi);
    }
    return p;
}

static size_t dominant_mode(const vibopt_modes *r, size_t dof)
{
    size_t best = 0;
    for (size_t m = 0; m < r->n; m++)
        if (r->ked[m * r->n + dof] > r->ked[best * r->n + dof])
            best = m;
    return best;
}

static void mode_should_sit_at_the_analytic_fixed_point(void **state)
{
    (void)state;
    const double kz = 231e3, m = 187.3, fp = 9.7, phi = 37 * DEG;
    vibopt_problem *p = vertical_sdof(kz, fp, phi);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_MODES), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *r = vibopt_analysis_modes(a);
    assert_int_equal(r->dynamic, 1);
    size_t z = dominant_mode(r, 2);
    assert_true(r->ked[z * r->n + 2] > 1 - 1e-9);
    /* the scalar equation, solved by bisection here */
    double t = tan(phi), s = t + sqrt(t * t + 1), rr = s * s, fc = fp * s;
    double lo = 0, hi = 10 * sqrt(rr) * sqrt(4 * kz / m) / (2 * M_PI);
    for (int it = 0; it < 200; it++) {
        double f = 0.5 * (lo + hi);
        double h = sqrt(4 * kz * creal(hydro_g(rr, fc, f)) / m) / (2 * M_PI) - f;
        if (h > 0)
            lo = f;
        else
            hi = f;
    }
    double f_fixed = 0.5 * (lo + hi), f_static = sqrt(4 * kz / m) / (2 * M_PI);
    assert_rel(r->freq_hz[z], f_fixed, 1e-9, "vertical fixed point");
    assert_rel(r->static_rate_hz[z], f_static, 1e-12, "vertical on static rates");
    assert_true(r->freq_hz[z] > 1.05 * f_static);   /* the hydromount does stiffen it */
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* Modes of p with every axis at g = 1, by the given form, against p without dynamic. */
static void check_unit_ratio(vo_dyn_kind kind)
{
    vibopt_problem *p = fx_engine(0), *q = fx_engine(0);
    double rows[6] = {5, 1, 0, 50, 1, 0};
    for (size_t i = 0; i < p->nmounts; i++) {
        p->mounts[i].dynamic = 1;
        for (int ax = 0; ax < 3; ax++) {
            vo_dyn *d = &p->mounts[i].dyn[ax];
            d->kind = kind;
            d->ratio = 1;
            if (kind == VO_DYN_TABLE) {
                d->nrows = 2;
                d->rows = malloc(sizeof rows);
                memcpy(d->rows, rows, sizeof rows);
            }
        }
    }
    vibopt_analysis *a = vibopt_analysis_create(p), *b = vibopt_analysis_create(q);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(b, q), VIBOPT_OK);
    const vibopt_modes *ra = vibopt_analysis_modes(a), *rb = vibopt_analysis_modes(b);
    size_t n = ra->n;
    assert_int_equal(ra->dynamic, 1);
    assert_int_equal(rb->dynamic, 0);
    assert_memory_equal(ra->freq_hz, rb->freq_hz, n * sizeof(double));
    assert_memory_equal(ra->static_rate_hz, rb->freq_hz, n * sizeof(double));
    assert_memory_equal(ra->phi, rb->phi, n * n * sizeof(double));
    assert_memory_equal(ra->shape, rb->shape, n * n * sizeof(double));
    assert_memory_equal(ra->ked, rb->ked, n * n * sizeof(double));
    assert_memory_equal(ra->dominant, rb->dominant, n * sizeof(size_t));
    /* statics never use dynamic rates */
    const vibopt_static_case *sa = vibopt_static_get(vibopt_analysis_static(a), 0);
    const vibopt_static_case *sb = vibopt_static_get(vibopt_analysis_static(b), 0);
    assert_memory_equal(sa->q, sb->q, n * sizeof(double));
    vibopt_analysis_free(a);
    vibopt_analysis_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

static void ratio_one_should_give_the_static_modes_exactly(void **state)
{
    (void)state;
    check_unit_ratio(VO_DYN_CONST);   /* the one-solve path */
    check_unit_ratio(VO_DYN_TABLE);   /* the fixed-point path */
}

static void statics_should_ignore_dynamic_rates(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(0), *q = fx_engine(0);
    for (size_t i = 0; i < p->nmounts; i++) {
        p->mounts[i].dynamic = 1;
        p->mounts[i].dyn[2].kind = VO_DYN_CONST;
        p->mounts[i].dyn[2].ratio = 1.4;
        p->mounts[i].dyn[2].eta = 0.1;
    }
    vibopt_analysis *a = vibopt_analysis_create(p), *b = vibopt_analysis_create(q);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(b, q), VIBOPT_OK);
    const vibopt_static_case *sa = vibopt_static_get(vibopt_analysis_static(a), 0);
    const vibopt_static_case *sb = vibopt_static_get(vibopt_analysis_static(b), 0);
    assert_memory_equal(sa->q, sb->q, 6 * sizeof(double));
    /* while the modes do: the constant ratio scales every w rate */
    assert_true(vibopt_analysis_modes(a)->freq_hz[5] > vibopt_analysis_modes(b)->freq_hz[5]);
    vibopt_analysis_free(a);
    vibopt_analysis_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* ---- the fast path against the reference path ------------------------------------------ */

/* The bench's model (tests/bench/bench.c, dyn_setup): every axis ratio 1.3 / loss 0.1, a
 * hydromount on the front mounts' w axes. */
static vibopt_problem *bench_dynamic(void)
{
    vibopt_problem *p = fx_engine(0);
    for (size_t i = 0; i < p->nmounts; i++) {
        vo_mount *m = &p->mounts[i];
        m->dynamic = 1;
        for (int a = 0; a < 3; a++) {
            m->dyn[a].kind = VO_DYN_CONST;
            m->dyn[a].ratio = 1.3;
            m->dyn[a].eta = 0.1;
        }
        if (m->pos[0] > 0)
            vo_dyn_hydro_set(&m->dyn[2], 11, 40 * DEG);
    }
    return p;
}

/* A deterministic generator for the random models (no libc rand: the same on every host). */
static double lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static double between(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * lcg(s); }

/* One axis' random form: none, a constant ratio, a table of 2-3 rows or a hydromount. */
static void random_form(vo_dyn *d, uint64_t *s)
{
    int kind = (int)(4 * lcg(s));
    if (kind == 1) {
        d->kind = VO_DYN_CONST;
        d->ratio = between(s, 1.05, 1.6);
        d->eta = between(s, 0, 0.2);
    } else if (kind == 2) {
        d->kind = VO_DYN_TABLE;
        d->nrows = 2 + (size_t)(2 * lcg(s));
        d->rows = malloc(3 * d->nrows * sizeof(double));
        double f = between(s, 1, 6), ratio = between(s, 1, 1.3);
        for (size_t k = 0; k < d->nrows; k++) {
            d->rows[3 * k] = f;
            d->rows[3 * k + 1] = ratio;
            d->rows[3 * k + 2] = between(s, 0, 0.2);
            f += between(s, 3, 30);
            ratio += between(s, 0, 0.4);
        }
    } else if (kind == 3) {
        vo_dyn_hydro_set(d, between(s, 4, 25), between(s, 10, 60) * DEG);
    }
}

/* nb bodies in a chain (body 0 on 4 ground mounts, each further body on 3 mounts to the one
 * before), random masses, inertias, positions, orientations, rates and forms. */
static vibopt_problem *random_dynamic(uint64_t seed, size_t nb)
{
    uint64_t s = seed;
    size_t nm = 4 + 3 * (nb - 1);
    vibopt_problem *p = fx_problem(nb, nm);
    for (size_t b = 0; b < nb; b++)
        fx_body(p, b, b ? "sub" : "engine", between(&s, 20, 300), between(&s, -0.05, 0.05),
                between(&s, -0.05, 0.05), 0.3 * (double)b + between(&s, -0.05, 0.05),
                between(&s, 2, 60), between(&s, 2, 80), between(&s, 2, 110));
    for (size_t i = 0; i < nm; i++) {
        size_t body = i < 4 ? 0 : 1 + (i - 4) / 3, to = i < 4 ? VO_GROUND : body - 1;
        double pos[3] = {between(&s, -0.4, 0.4), between(&s, -0.3, 0.3),
                         0.3 * (double)body - 0.15 + between(&s, -0.05, 0.05)};
        double k[3] = {between(&s, 5e4, 4e5), between(&s, 5e4, 4e5), between(&s, 1e5, 8e5)};
        fx_mount(p, i, "m", body, to, pos, k, NULL);
        vo_mount *m = &p->mounts[i];
        for (int a = 0; a < 3; a++)
            m->orient[a] = between(&s, -0.6, 0.6);
        m->dynamic = 1;
        for (int a = 0; a < 3; a++)
            random_form(&m->dyn[a], &s);
    }
    return p;
}

static double col_max(const double *x, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(x[i]));
    return m;
}

/* The modes of p by the fast path and by the reference path: frequencies to 1e-10 relative,
 * vectors (each column against its largest entry) to 1e-8, labels alike. A run that fell
 * back must equal the reference bit for bit. Returns 1 when the fast path took p. */
static int check_fast_path(vibopt_problem *p)
{
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_modal *wf = vibopt_modal_create(s), *we = vibopt_modal_create(s);
    vo_modal_dyn *df = vo_modal_dyn_create(p, s), *de = vo_modal_dyn_create(p, s);
    assert_true(wf && we && df && de);
    vo_modal_dyn_set_exact(de, 1);
    assert_int_equal(vo_modal_dyn_run(df, wf, p, s), VIBOPT_OK);
    assert_int_equal(vo_modal_dyn_run(de, we, p, s), VIBOPT_OK);
    assert_int_equal(vo_modal_dyn_fallbacks(de), 1);
    int fast = vo_modal_dyn_fallbacks(df) == 0;
    const vibopt_modes *rf = vibopt_modal_get(wf), *re = vibopt_modal_get(we);
    size_t n = rf->n;
    assert_int_equal(rf->dynamic, 1);
    assert_memory_equal(rf->static_rate_hz, re->static_rate_hz, n * sizeof(double));
    if (!fast) {
        assert_memory_equal(rf->freq_hz, re->freq_hz, n * sizeof(double));
        assert_memory_equal(rf->phi, re->phi, n * n * sizeof(double));
    }
    for (size_t r = 0; r < n; r++) {
        assert_rel(rf->freq_hz[r], re->freq_hz[r], 1e-10, "fast path's frequency");
        const double *a = rf->phi + r * n, *b = re->phi + r * n;
        double scale = col_max(b, n);
        for (size_t i = 0; i < n; i++)
            if (!(fabs(a[i] - b[i]) <= 1e-8 * scale)) {
                print_error("mode %zu dof %zu: %.15g against %.15g\n", r, i, a[i], b[i]);
                fail();
            }
        assert_int_equal(rf->dominant[r], re->dominant[r]);
        /* phi^T M phi = 1, M block-diagonal by body */
        double mm = 0;
        for (size_t i = 0; i < n; i++)
            for (size_t k = 6 * (i / 6); k < 6 * (i / 6) + 6; k++)
                mm += a[i] * s->M[k * n + i] * a[k];
        assert_rel(mm, 1, 1e-12, "phi^T M phi");
    }
    vo_modal_dyn_free(df);
    vo_modal_dyn_free(de);
    vibopt_modal_free(wf);
    vibopt_modal_free(we);
    vibopt_system_free(s);
    return fast;
}

static void fast_path_should_match_the_reference_on_the_bench_model(void **state)
{
    (void)state;
    vibopt_problem *p = bench_dynamic();
    assert_int_equal(check_fast_path(p), 1);   /* and it is the fast path that ran */
    vibopt_problem_free(p);
}

static void fast_path_should_match_the_reference_on_random_models(void **state)
{
    (void)state;
    size_t runs = 0, fast = 0;
    for (size_t nb = 1; nb <= 3; nb++)
        for (uint64_t seed = 1; seed <= 40; seed++) {
            vibopt_problem *p = random_dynamic(seed * 7919 + nb, nb);
            int any = 0;
            for (size_t i = 0; i < p->nmounts; i++)
                for (int a = 0; a < 3; a++)
                    any |= vo_dyn_depends_on_f(&p->mounts[i].dyn[a]);
            if (any) {   /* else the one-solve path runs, not a fixed point */
                runs++;
                fast += (size_t)check_fast_path(p);
            }
            vibopt_problem_free(p);
        }
    /* the test holds the fast path, not only its fallback */
    assert_true(runs >= 100 && fast >= runs * 9 / 10);
}

/* A symmetric body on a square of equal mounts: its lateral and rocking pairs are
 * degenerate, so the fast path declines and the reference path's one basis per pair runs. */
static void degenerate_pair_should_take_the_reference_path(void **state)
{
    (void)state;
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "cube", 120, 0, 0, 0, 9, 9, 14);
    for (size_t i = 0; i < 4; i++) {
        double pos[3] = {i & 1 ? 0.2 : -0.2, i & 2 ? 0.2 : -0.2, -0.05};
        fx_mount(p, i, "m", 0, VO_GROUND, pos, FX_V3(1.5e5, 1.5e5, 3e5), NULL);
        p->mounts[i].dynamic = 1;
        for (int a = 0; a < 2; a++) {
            p->mounts[i].dyn[a].kind = VO_DYN_CONST;
            p->mounts[i].dyn[a].ratio = 1.25;
        }
        vo_dyn_hydro_set(&p->mounts[i].dyn[2], 9, 35 * DEG);
    }
    assert_int_equal(check_fast_path(p), 0);
    vibopt_problem_free(p);
}

/* ---- harmonic ---------------------------------------------------------------------------- */

/* The engine with a hydromount on one mount's w, a table on another's v and a constant
 * ratio on a third's u; the fourth stays plain with a loss factor. */
static vibopt_problem *mixed_engine(void)
{
    vibopt_problem *p = fx_engine(1);
    vo_mount *m = p->mounts;
    m[0].dynamic = 1;
    vo_dyn_hydro_set(&m[0].dyn[2], 11, 40 * DEG);
    m[1].dynamic = 1;
    m[1].dyn[1].kind = VO_DYN_TABLE;
    m[1].dyn[1].nrows = 2;
    m[1].dyn[1].rows = malloc(6 * sizeof(double));
    const double rows[6] = {5, 1.15, 0.08, 50, 1.40, 0.12};
    memcpy(m[1].dyn[1].rows, rows, sizeof rows);
    m[2].dynamic = 1;
    m[2].dyn[0].kind = VO_DYN_CONST;
    m[2].dyn[0].ratio = 1.3;
    m[2].dyn[0].eta = 0.1;
    m[3].eta = 0.07;
    return p;
}

/* The test's own k*(f) of mount m's axis a (closed forms, not model/dynamic.c). */
static double complex test_rate(const vo_mount *m, int a, double f)
{
    const vo_dyn *d = &m->dyn[a];
    if (d->kind == VO_DYN_HYDRO) {
        double t = tan(d->phi_max), s = t + sqrt(t * t + 1);
        return m->k[a] * hydro_g(s * s, d->f_peak * s, f);
    }
    if (d->kind == VO_DYN_CONST)
        return m->k[a] * d->ratio * (1 + I * d->eta);
    if (d->kind == VO_DYN_TABLE) {
        const double *R = d->rows;
        double x = f <= R[0] ? 0 : f >= R[3] ? 1 : (f - R[0]) / (R[3] - R[0]);
        double ratio = R[1] + x * (R[4] - R[1]), eta = R[2] + x * (R[5] - R[2]);
        return m->k[a] * ratio * (1 + I * eta);
    }
    return m->k[a] * (1 + I * m->eta);
}

static void harmonic_should_match_a_direct_complex_solve(void **state)
{
    (void)state;
    vibopt_problem *p = mixed_engine();
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    const vo_harmonic *h = &p->harmonics[0];
    size_t pts[4] = {3, 77, 150, 280};
    for (int t = 0; t < 4; t++) {
        size_t i = pts[t];
        double f = r->freq_hz[i], om = 2 * M_PI * f;
        double complex Z[36] = {0}, X[6] = {0};
        for (size_t k = 0; k < 36; k++)
            Z[k] = -om * om * s->M[k];
        for (size_t j = 0; j < p->nmounts; j++) {
            const vo_mount *m = &p->mounts[j];
            double Gb[18], Gt[18];
            vo_mount_map(p, m, Gb, Gt, NULL);
            for (int a = 0; a < 3; a++) {
                double complex z = test_rate(m, a, f) + I * om * m->c[a];
                for (int c = 0; c < 6; c++)
                    for (int rr = 0; rr < 6; rr++)
                        Z[c * 6 + rr] += z * Gb[6 * a + rr] * Gb[6 * a + c];
            }
        }
        double A = h->unbalance[0] * om * om;
        X[2] = A;   /* the unbalance along z at the COG */
        lapack_int ipiv[6];
        assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, 6, 1, Z, 6, ipiv, X, 6), 0);
        for (size_t k = 0; k < 6; k++) {
            double want = cabs(X[k]);
            double got = r->amplitude[i * 6 + k];
            if (want > 1e-12 * cabs(X[2]))
                assert_rel(got, want, 1e-9, "amplitude against zgesv");
        }
        /* mount 0's transmitted w force: k*(f) + i w c times its deflection */
        double Gb[18], Gt[18];
        vo_mount_map(p, &p->mounts[0], Gb, Gt, NULL);
        double complex dw = 0;
        for (int c = 0; c < 6; c++)
            dw += Gb[12 + c] * X[c];
        double complex fw = (test_rate(&p->mounts[0], 2, f) + I * om * p->mounts[0].c[2]) * dw;
        assert_rel(r->force[(i * p->nmounts + 0) * 3 + 2], cabs(fw), 1e-9, "mount force");
    }
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* ---- shock ------------------------------------------------------------------------------ */

static void shock_should_run_at_f1_storage_rates_with_viscous_loss(void **state)
{
    (void)state;
    const double ratio = 1.3, eta = 0.2;
    vibopt_problem *p = fx_engine(1), *q = fx_engine(1);
    for (size_t i = 0; i < p->nmounts; i++) {
        p->mounts[i].dynamic = 1;
        for (int a = 0; a < 3; a++) {
            p->mounts[i].dyn[a].kind = VO_DYN_CONST;
            p->mounts[i].dyn[a].ratio = ratio;
            p->mounts[i].dyn[a].eta = eta;
            q->mounts[i].k[a] *= ratio;
        }
    }
    vibopt_analysis *a = vibopt_analysis_create(p), *b = vibopt_analysis_create(q);
    assert_int_equal(vibopt_analysis_select(b, VIBOPT_ANALYSIS_MODES), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(b, q), VIBOPT_OK);
    /* the constant ratio's modes are the scaled model's; f1 gives q's damping by hand */
    double f1 = vibopt_analysis_modes(b)->freq_hz[0];
    for (size_t i = 0; i < q->nmounts; i++)
        for (int ax = 0; ax < 3; ax++)
            q->mounts[i].c[ax] += eta * q->mounts[i].k[ax] / (2 * M_PI * f1);
    assert_int_equal(vibopt_analysis_select(b, VIBOPT_ANALYSIS_ALL), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(b, q), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    assert_rel(vibopt_analysis_modes(a)->freq_hz[0], f1, 1e-13, "f1");
    const vibopt_shock_result *sa = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    const vibopt_shock_result *sb = vibopt_shock_get(vibopt_analysis_shock(b), 0);
    for (size_t i = 0; i < p->nmounts; i++)
        for (int ax = 0; ax < 3; ax++)
            if (sb->mounts[i].peak_deflection[ax] > 1e-9)
                assert_rel(sa->mounts[i].peak_deflection[ax], sb->mounts[i].peak_deflection[ax],
                           1e-10, "shock peak");
    /* and the design itself keeps its rates and damping */
    assert_true(p->mounts[0].k[2] == 300e3 && p->mounts[0].c[2] == 600);
    vibopt_analysis_free(a);
    vibopt_analysis_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* ---- the objective ---------------------------------------------------------------------- */

/* The optimiser's evaluation of the design as written sees the analysis' modes and shocks. */
static void objective_should_follow_dynamic_rates(void **state)
{
    (void)state;
    vibopt_problem *p = mixed_engine();
    fx_engine_design(p);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *ro = vibopt_modal_get(o->modal), *ra = vibopt_analysis_modes(a);
    assert_int_equal(ro->dynamic, 1);
    for (size_t r = 0; r < ra->n; r++)
        assert_rel(ro->freq_hz[r], ra->freq_hz[r], 1e-14, "objective's mode");
    const vibopt_shock_result *sr = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    for (size_t m = 0; m < p->nmounts; m++)
        for (int ax = 0; ax < 3; ax++)
            if (sr->mounts[m].peak_deflection[ax] > 1e-9)
                assert_rel(o->shock_ratio[3 * m + (size_t)ax] * p->mounts[m].travel[ax],
                           sr->mounts[m].peak_deflection[ax], 1e-12, "objective's shock");
    vibopt_analysis_free(a);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* ---- rates at an operating point (contract part three: k*(f) = k_t g(f) everywhere) ------- */

/* The contract's example: a 100 kg block on four mounts sitting in their snubbers under its
 * weight (k 150 N/mm, 850 N/mm more past 0.4 mm: tangent 1000 N/mm, 0.185 mm past the gap),
 * every axis with ratio 1.4. Symmetric, mounts in the COG plane: bounce is a pure z mode,
 * roll (about the crank axis x) a pure alpha mode. */
static const char *snubbed_block =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: block, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 3, Iyy: 12, Izz: 9}}\n"
    "mounts:\n"
    "%s"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "operating_point: weight\n"
    "engine: {body: block, cylinders: 4, strokes: 4, crank_axis: x}\n"
    "harmonics:\n"
    "  - {name: sweep, body: block, force: [0, 0, 100 N], range: [20 Hz, 60 Hz], points: 5}\n"
    "%s";

static vibopt_problem *load_snubbed_block(const char *tail)
{
    char mounts[2048] = "", text[4096];
    for (int i = 0; i < 4; i++) {
        char one[400];
        snprintf(one, sizeof one,
                 "  - name: m%d\n"
                 "    position: [%d, %d, 0]\n"
                 "    stiffness: [120, 120, 150]\n"
                 "    curves: {w: {snubber: {gap: [-0.4, 0.4], rate: 850}}}\n"
                 "    dynamic: {ratio: 1.4, loss_factor: 0.1}\n",
                 i + 1, i & 1 ? 250 : -250, i & 2 ? 150 : -150);
        strcat(mounts, one);
    }
    snprintf(text, sizeof text, snubbed_block, mounts, tail);
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "snub.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    return p;
}

/* f = sqrt(1.4 k / I) / 2 pi of a decoupled DOF with static stiffness k at the tangent rates */
static double hz_of(double k, double inertia) { return sqrt(1.4 * k / inertia) / (2 * M_PI); }
#define BOUNCE_HZ hz_of(4e6, 100)                 /* 37.66 Hz, the contract's number */
#define ROLL_HZ hz_of(4e6 * 0.15 * 0.15, 3)       /* w axes at y = +-150 mm */

/* The mode whose energy is mostly in DOF dof (0-5). */
static size_t mode_in(const vibopt_modes *m, size_t dof)
{
    for (size_t r = 0; r < m->n; r++)
        if (m->dominant[r] == dof && m->decoupling[r] > 0.999)
            return r;
    fail_msg("no mode in DOF %zu", dof);
    return 0;
}

static void operating_point_modes_should_use_k_t_g(void **state)
{
    (void)state;
    assert_rel(BOUNCE_HZ, 37.66, 2e-4, "the contract's example");
    vibopt_problem *p = load_snubbed_block("");
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    vibopt_status st = vibopt_analysis_run(a, p);
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_analysis_errmsg(a));
    assert_int_equal(st, VIBOPT_OK);
    /* the modes table (and with it KED, labels, bands, the frequency map and the Campbell
     * diagram, which all read these modes) */
    const vibopt_modes *m = vibopt_analysis_modes(a);
    assert_int_equal(m->dynamic, 1);
    size_t rz = mode_in(m, 2), rx = mode_in(m, 3);
    assert_rel(m->freq_hz[rz], BOUNCE_HZ, 1e-9, "bounce at k_t g");
    assert_rel(m->static_rate_hz[rz], sqrt(4e6 / 100) / (2 * M_PI), 1e-9, "static-rate bounce");
    assert_rel(m->freq_hz[rx], ROLL_HZ, 1e-9, "roll at k_t g");
    /* the TRA block's roll mode */
    const vibopt_tra *t = vibopt_analysis_tra(a);
    assert_non_null(t);
    assert_int_equal(t->roll_mode, rx + 1); /* 1-based */
    assert_rel(t->roll_mode_frequency_hz, ROLL_HZ, 1e-9, "TRA roll-mode frequency");
    /* the natural frequencies the harmonic grid holds */
    const vibopt_harmonic_result *h = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    int on_grid = 0;
    for (size_t i = 0; i < h->nnatural; i++)
        on_grid |= fabs(h->natural_hz[i] - BOUNCE_HZ) <= 1e-9 * BOUNCE_HZ;
    assert_true(on_grid);
    int point = 0;
    for (size_t i = 0; i < h->npoints; i++)
        point |= fabs(h->freq_hz[i] - BOUNCE_HZ) <= 1e-9 * BOUNCE_HZ;
    assert_true(point);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* The optimiser's evaluation and the Monte Carlo (a scatter of 1e-9 of the rates) see the
 * same 37.66 Hz as the analysis. */
static void operating_point_objective_and_monte_carlo_should_use_k_t_g(void **state)
{
    (void)state;
    vibopt_problem *p = load_snubbed_block(
        "design:\n"
        "  variables:\n"
        "    - {name: s, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.5, max: 2}\n"
        "  objective: {decoupling: {weight: 1}}\n"
        "  constraints: {frequency: {min: 5 Hz}}\n"
        "tolerances: {stiffness: 1e-7%, distribution: normal}\n"
        "robust: {samples: 3, seed: 5}\n");
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_modes *m = vibopt_modal_get(o->modal);
    size_t rz = mode_in(m, 2);
    assert_rel(m->freq_hz[rz], BOUNCE_HZ, 1e-9, "the objective's bounce");
    vibopt_robustness *r = NULL;
    char msg[VO_ERRMSG_MAX] = "";
    vibopt_status st = vo_robust_analyse(p, p, NULL, &r, msg);
    if (st != VIBOPT_OK)
        print_error("%s\n", msg);
    assert_int_equal(st, VIBOPT_OK);
    char name[32];
    snprintf(name, sizeof name, "mode%zu.frequency_hz", rz + 1);
    int seen = 0;
    for (size_t k = 0; k < r->nmetrics; k++)
        if (strcmp(r->metrics[k].name, name) == 0) {
            seen = 1;
            assert_rel(r->metrics[k].mean, BOUNCE_HZ, 1e-8, "the Monte Carlo's bounce");
        }
    assert_true(seen);
    vibopt_robustness_free(r);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

/* ---- the reader ------------------------------------------------------------------------- */

static const char *head =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: e, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}\n"
    "mounts:\n"
    "  - {name: m1, position: [200, 150, 0], stiffness: [100, 100, 200]}\n"
    "  - {name: m2, position: [200, -150, 0], stiffness: [100, 100, 200]}\n"
    "  - name: m3\n"
    "    position: [-200, 0, 0]\n"
    "    stiffness: [100, 100, 200]\n";

static vibopt_problem *load_with(const char *dynamic_line)
{
    char text[2048];
    snprintf(text, sizeof text, "%s    dynamic: %s\n", head, dynamic_line);
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "dyn.problem");
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    return p;
}

static void reader_should_take_the_constant_form(void **state)
{
    (void)state;
    vibopt_problem *p = load_with("{ratio: 1.3, loss_factor: 10%}");
    const vo_mount *m = &p->mounts[2];
    assert_int_equal(m->dynamic, 1);
    assert_int_equal(p->mounts[0].dynamic, 0);
    for (int a = 0; a < 3; a++) {
        assert_int_equal(m->dyn[a].kind, VO_DYN_CONST);
        assert_rel(m->dyn[a].ratio, 1.3, 1e-15, "ratio");
        assert_rel(m->dyn[a].eta, 0.1, 1e-15, "loss factor");
    }
    assert_true(m->dyn[0].line == 11 && m->dyn[0].col > 0);
    /* the API keeps the file's rule: no loss_factor beside dynamic rates */
    assert_int_equal(vibopt_problem_mount_set(p, 2, VIBOPT_MOUNT_LOSS_FACTOR, 0.1), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "dynamic rates"));
    assert_int_equal(vibopt_problem_mount_set(p, 0, VIBOPT_MOUNT_LOSS_FACTOR, 0.1), VIBOPT_OK);
    vibopt_problem_free(p);
}

static void reader_should_take_the_table_form(void **state)
{
    (void)state;
    vibopt_problem *p = load_with("{table: [[5 Hz, 1.15, 0.08], [3000 rpm, 1.40, 0.12]]}");
    const vo_mount *m = &p->mounts[2];
    for (int a = 0; a < 3; a++) {
        const vo_dyn *d = &m->dyn[a];
        assert_int_equal(d->kind, VO_DYN_TABLE);
        assert_int_equal(d->nrows, 2);
        assert_rel(d->rows[0], 5, 1e-15, "f0");
        assert_rel(d->rows[3], 50, 1e-15, "f1 from rpm");
        assert_rel(d->rows[4], 1.40, 1e-15, "ratio1");
        assert_rel(d->rows[5], 0.12, 1e-15, "eta1");
    }
    assert_ptr_not_equal(m->dyn[0].rows, m->dyn[1].rows);   /* each axis owns its rows */
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_ptr_not_equal(c->mounts[2].dyn[2].rows, m->dyn[2].rows);
    assert_memory_equal(c->mounts[2].dyn[2].rows, m->dyn[2].rows, 6 * sizeof(double));
    vibopt_problem_free(c);
    vibopt_problem_free(p);
}

static void reader_should_take_the_per_axis_hydro_form(void **state)
{
    (void)state;
    vibopt_problem *p = load_with(
        "{w: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 40 deg}}, u: {ratio: 1.25}}");
    const vo_mount *m = &p->mounts[2];
    assert_int_equal(m->dyn[0].kind, VO_DYN_CONST);
    assert_rel(m->dyn[0].ratio, 1.25, 1e-15, "u ratio");
    assert_true(m->dyn[0].eta == 0);
    assert_int_equal(m->dyn[1].kind, VO_DYN_NONE);
    assert_int_equal(m->dyn[2].kind, VO_DYN_HYDRO);
    assert_rel(m->dyn[2].f_peak, 11, 1e-15, "f_peak");
    assert_rel(m->dyn[2].phi_max, 40 * DEG, 1e-15, "phi_max");
    assert_rel((m->dyn[2].r - 1) / (2 * sqrt(m->dyn[2].r)), tan(40 * DEG), 1e-14, "r");
    assert_rel(m->dyn[2].fc, 11 * sqrt(m->dyn[2].r), 1e-14, "fc");
    vibopt_problem_free(p);
}

static void reader_should_refuse_dynamic_with_loss_factor(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "%s    loss_factor: 0.1\n    dynamic: {ratio: 1.2}\n", head);
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "dyn.problem"),
                     VIBOPT_EINPUT);
    assert_non_null(strstr(vibopt_errmsg(p), "dyn.problem:12:5: mounts[2].dynamic: give either"));
    vibopt_problem_free(p);
}

/* A one-pole hydromount's r follows from its peak loss angle: the reader warns when r > 3
 * (40 deg: 4.6, 50 deg: 7.5), naming the mount and the form's place, and not at 25 deg
 * (r = 2.46). */
static void reader_should_warn_of_a_large_one_pole_ratio(void **state)
{
    (void)state;
    static const struct {
        const char *form, *want;
    } cases[] = {
        {"{w: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 40 deg}}}",
         "dyn.problem:11:19: mounts[2].dynamic: the one-pole hydromount of axis w (peak loss "
         "angle 40 deg at 11 Hz) implies a high-frequency ratio r = 4.6 (above 3)"},
        {"{hydro: {peak_frequency: 9 Hz, peak_loss_angle: 50 deg}}",
         "mounts[2].dynamic: the one-pole hydromount of every axis (peak loss angle 50 deg at "
         "9 Hz) implies a high-frequency ratio r = 7.5 (above 3)"},
        {"{w: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 25 deg}}}", NULL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        vibopt_problem *p = load_with(cases[i].form);
        size_t n = vibopt_problem_warning_count(p);
        assert_int_equal(n, cases[i].want ? 1 : 0);
        if (cases[i].want && !strstr(vibopt_problem_warning(p, 0), cases[i].want))
            fail_msg("warning '%s' lacks '%s'", vibopt_problem_warning(p, 0), cases[i].want);
        vibopt_problem_free(p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hydro_loss_angle_should_peak_at_f_peak_with_phi_max),
        cmocka_unit_test(table_should_interpolate_and_hold_its_ends),
        cmocka_unit_test(mode_should_sit_at_the_analytic_fixed_point),
        cmocka_unit_test(ratio_one_should_give_the_static_modes_exactly),
        cmocka_unit_test(statics_should_ignore_dynamic_rates),
        cmocka_unit_test(fast_path_should_match_the_reference_on_the_bench_model),
        cmocka_unit_test(fast_path_should_match_the_reference_on_random_models),
        cmocka_unit_test(degenerate_pair_should_take_the_reference_path),
        cmocka_unit_test(harmonic_should_match_a_direct_complex_solve),
        cmocka_unit_test(shock_should_run_at_f1_storage_rates_with_viscous_loss),
        cmocka_unit_test(objective_should_follow_dynamic_rates),
        cmocka_unit_test(operating_point_modes_should_use_k_t_g),
        cmocka_unit_test(operating_point_objective_and_monte_carlo_should_use_k_t_g),
        cmocka_unit_test(reader_should_take_the_constant_form),
        cmocka_unit_test(reader_should_take_the_table_form),
        cmocka_unit_test(reader_should_take_the_per_axis_hydro_form),
        cmocka_unit_test(reader_should_refuse_dynamic_with_loss_factor),
        cmocka_unit_test(reader_should_warn_of_a_large_one_pole_ratio),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
