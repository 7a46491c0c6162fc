/* test_harmonic_modal.c: the modal-superposition sweep against the direct complex LU. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include <lapacke.h>
#include "vibopt/harmonic.h"
#include "vibopt/objective.h"
#include "solve/harmonic_impl.h"
#include "solve/harmonic_modal.h"
#include "solve/assemble_impl.h"
#include "fixture.h"

/* A stack of nb bodies (different inertias, a product of inertia), body i on body i-1 by
 * four damped mounts (body 0 on the ground), as tests/bench's chains; eta on every mount. */
static vibopt_problem *chain(size_t nb, double eta, double damping)
{
    static const double px[4] = {-0.32, 0.28, -0.32, 0.28}, py[4] = {-0.2, -0.2, 0.2, 0.2};
    vibopt_problem *p = fx_problem(nb, 4 * nb);
    for (size_t i = 0; i < nb; i++) {
        char name[64];
        snprintf(name, sizeof name, "b%zu", i);
        fx_body(p, i, name, 40 + 3.1 * (double)i, 0.01 * (double)i, 0, 0.5 * (double)i,
                1.2 + 0.07 * (double)i, 2.1, 2.6 - 0.05 * (double)i);
        p->bodies[i].J[1] = p->bodies[i].J[3] = 0.05;
        for (int k = 0; k < 4; k++) {
            size_t m = 4 * i + (size_t)k;
            double k3[3] = {2e5 * (1 + 0.1 * k), 2.4e5, 4e5 - 1e4 * (double)i};
            double c3[3] = {150 * damping, 170 * damping, 300 * damping * (1 + 0.2 * k)};
            snprintf(name, sizeof name, "m%zu-%d", i, k);
            fx_mount(p, m, name, i, i ? i - 1 : VO_GROUND,
                     FX_V3(px[k], py[k], 0.5 * (double)i - 0.25), k3, c3);
            p->mounts[m].eta = eta;
        }
    }
    return p;
}

static vibopt_system *assemble(const vibopt_problem *p)
{
    vibopt_system *s = vibopt_system_create(p);
    assert_non_null(s);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    return s;
}

/* The direct solve of (K + i Kh - om^2 M + i om C) X = F, by zgesv. */
static void direct(const vibopt_system *s, double om, const double *F, double complex *X)
{
    size_t n = s->n;
    double complex *Z = malloc(n * n * sizeof *Z);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    assert_non_null(Z);
    assert_non_null(ipiv);
    for (size_t i = 0; i < n * n; i++)
        Z[i] = s->K[i] - om * om * s->M[i] + I * (s->Kh[i] + om * s->C[i]);
    for (size_t i = 0; i < n; i++)
        X[i] = F[i];
    assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, Z, (lapack_int)n, ipiv,
                                   X, (lapack_int)n), 0);
    free(Z);
    free(ipiv);
}

/* max |X - Xref| / max |Xref| */
static double rel_diff(size_t n, const double complex *X, const double complex *Xr)
{
    double e = 0, b = 0;
    for (size_t i = 0; i < n; i++) {
        e = fmax(e, cabs(X[i] - Xr[i]));
        b = fmax(b, cabs(Xr[i]));
    }
    return e / b;
}

static void sweep_should_equal_direct_solve(size_t nb, double damping)
{
    vibopt_problem *p = chain(nb, 0, damping);
    vibopt_system *s = assemble(p);
    size_t n = s->n;
    double *F = calloc(n, sizeof *F);
    double complex *X = malloc(n * sizeof *X), *Xr = malloc(n * sizeof *Xr);
    vo_hmodal *h = vo_hmodal_create(n);
    assert_non_null(h);
    /* a force and a moment on the top body, a force on the second */
    vo_point_load(p, nb - 1, FX_V3(0.1, 0.05, 0.5 * (double)nb), FX_V3(0.3, -0.2, 1),
                  FX_V3(0, 2.385, 0), F);
    vo_point_load(p, 1, FX_V3(0, 0, 0.5), FX_V3(1, 0, 0), FX_V3(0, 0, 0), F);
    vo_hmodal_new_sweep(h, F, 2 * VO_PI * 0.5, 2 * VO_PI * 60);
    double worst = 0;
    for (size_t i = 0; i < 1000; i++) {
        double f = 0.5 + 59.5 * (double)i / 999.0, om = 2 * VO_PI * f;
        assert_int_equal(vo_hmodal_point(h, s, om, 1.7, X), 1);
        direct(s, om, F, Xr);
        for (size_t k = 0; k < n; k++)
            Xr[k] *= 1.7;
        worst = fmax(worst, rel_diff(n, X, Xr));
    }
    print_message("%zu bodies, damping x%g: modal against direct %.3g\n", nb, damping, worst);
    if (!(worst <= 1e-9))
        fail_msg("%zu bodies: modal against direct %.3g", nb, worst);
    vo_hmodal_free(h);
    free(F);
    free(X);
    free(Xr);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void modal_sweep_should_equal_direct_solve_on_chains(void **state)
{
    (void)state;
    sweep_should_equal_direct_solve(3, 1.0);    /* 18 DOFs */
    sweep_should_equal_direct_solve(10, 1.0);   /* 60 DOFs */
    sweep_should_equal_direct_solve(10, 30.0);  /* heavily damped: some modes overdamped */
}

/* A 20-body chain (240 first-order states: LAPACK's multishift QR with deflation windows,
 * its rotations applied to the top rows of Q only) over an expected grid of 150 points,
 * superposed in blocks, with a point off the grid asked for in between (superposed alone):
 * each equal to the direct solve to 1e-9 and the block's points to the point-by-point
 * superposition to 1e-12. */
static void block_sweep_should_equal_direct_solve_in_and_out_of_order(void **state)
{
    (void)state;
    const size_t nb = 20, np = 150;
    vibopt_problem *p = chain(nb, 0, 1.0);
    vibopt_system *s = assemble(p);
    size_t n = s->n;
    double *F = calloc(n, sizeof *F), *grid = malloc(np * sizeof *grid);
    double complex *X = malloc(n * sizeof *X), *Xr = malloc(n * sizeof *Xr),
                   *Xs = malloc(n * sizeof *Xs);
    vo_hmodal *h = vo_hmodal_create(n), *single = vo_hmodal_create(n);
    assert_non_null(h);
    assert_non_null(single);
    vo_point_load(p, nb - 1, FX_V3(0.1, 0.05, 0.5 * (double)nb), FX_V3(0.3, -0.2, 1),
                  FX_V3(0, 2.385, 0), F);
    for (size_t i = 0; i < np; i++)
        grid[i] = 0.7 + 49.3 * (double)i / (double)(np - 1);
    vo_hmodal_new_sweep(h, F, 2 * VO_PI * grid[0], 2 * VO_PI * grid[np - 1]);
    vo_hmodal_expect(h, grid, np);
    vo_hmodal_new_sweep(single, F, 2 * VO_PI * grid[0], 2 * VO_PI * grid[np - 1]);
    double worst = 0, worst_single = 0;
    for (size_t i = 0; i <= np; i++) {
        /* after grid point 99, 23.85 Hz (not the next grid point) */
        double f = i < 100 ? grid[i] : i == 100 ? 23.85 : grid[i - 1], om = 2 * VO_PI * f;
        assert_int_equal(vo_hmodal_point(h, s, om, 1.0, X), 1);
        assert_int_equal(vo_hmodal_point(single, s, om, 1.0, Xs), 1);
        direct(s, om, F, Xr);
        worst = fmax(worst, rel_diff(n, X, Xr));
        worst_single = fmax(worst_single, rel_diff(n, X, Xs));
    }
    print_message("%zu bodies, blocks: against direct %.3g, against point by point %.3g\n", nb,
                  worst, worst_single);
    if (!(worst <= 1e-9) || !(worst_single <= 1e-12))
        fail_msg("blocks against direct %.3g, against point by point %.3g", worst,
                 worst_single);
    vo_hmodal_free(h);
    vo_hmodal_free(single);
    free(F);
    free(grid);
    free(X);
    free(Xr);
    free(Xs);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* Through vibopt_harmonic_run: a 400-point unbalance sweep (the modal path) against the
 * direct solve at every grid frequency, amplitudes and phases of every DOF. */
static void harmonic_run_should_use_the_modal_path_exactly(void **state)
{
    (void)state;
    vibopt_problem *p = chain(6, 0, 1.0);
    vo_harmonic *hc = fx_add_harmonic(p, "unbalance", 5, 1, 40, 400);
    hc->kind = VO_HARM_UNBALANCE;
    hc->unbalance[0] = hc->unbalance[1] = 0.002;
    hc->dir[2] = 1;
    vibopt_system *s = assemble(p);
    size_t n = s->n;
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_non_null(w);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    assert_non_null(r);
    assert_true(r->npoints >= 400);
    double *F = calloc(n, sizeof *F);
    double complex *Xr = malloc(n * sizeof *Xr);
    for (size_t i = 0; i < r->npoints; i++) {
        double om = 2 * VO_PI * r->freq_hz[i], big = 0;
        memset(F, 0, n * sizeof *F);
        vo_point_load(p, 5, p->bodies[5].cog, FX_V3(0, 0, 0.002 * om * om), FX_V3(0, 0, 0), F);
        direct(s, om, F, Xr);
        for (size_t k = 0; k < n; k++)
            big = fmax(big, cabs(Xr[k]));
        for (size_t k = 0; k < n; k++) {
            double complex x = r->amplitude[i * n + k] * cexp(I * r->phase[i * n + k]);
            assert_true(cabs(x - Xr[k]) <= 1e-9 * big);
        }
    }
    free(F);
    free(Xr);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void modal_path_should_refuse_what_it_cannot_represent(void **state)
{
    (void)state;
    double complex X[60];
    double F[60] = {0};
    F[59] = 1;
    /* hysteretic damping: i Kh is not a first-order term */
    vibopt_problem *p = chain(3, 0.05, 1.0);
    vibopt_system *s = assemble(p);
    vo_hmodal *h = vo_hmodal_create(s->n);
    vo_hmodal_new_sweep(h, F + 42, 2 * VO_PI, 2 * VO_PI * 40);
    assert_int_equal(vo_hmodal_point(h, s, 30.0, 1.0, X), 0);
    vibopt_system_free(s);
    vibopt_problem_free(p);
    /* an unrestrained chain (no ground mount): K singular, a double zero eigenvalue */
    p = chain(3, 0, 1.0);
    p->mounts[0].to = p->mounts[1].to = p->mounts[2].to = p->mounts[3].to = 1;
    p->mounts[0].body = p->mounts[1].body = p->mounts[2].body = p->mounts[3].body = 2;
    s = assemble(p);
    vo_hmodal_new_sweep(h, F + 42, 2 * VO_PI, 2 * VO_PI * 40);
    assert_int_equal(vo_hmodal_point(h, s, 30.0, 1.0, X), 0);
    vibopt_system_free(s);
    vibopt_problem_free(p);
    /* undamped: planned, but a point on a natural frequency goes to the direct path */
    p = chain(3, 0, 0.0);
    s = assemble(p);
    vo_hmodal_new_sweep(h, F + 42, 2 * VO_PI, 2 * VO_PI * 40);
    assert_int_equal(vo_hmodal_point(h, s, 30.0, 1.0, X), 1);
    double ev[18], *Kc = malloc(18 * 18 * sizeof *Kc), *Mc = malloc(18 * 18 * sizeof *Mc);
    memcpy(Kc, s->K, 18 * 18 * sizeof *Kc);
    memcpy(Mc, s->M, 18 * 18 * sizeof *Mc);
    assert_int_equal(LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'L', 18, Kc, 18, Mc, 18, ev), 0);
    assert_int_equal(vo_hmodal_point(h, s, sqrt(ev[4]), 1.0, X), 0);
    /* and no load pattern (a short sweep): nothing planned */
    vo_hmodal_new_sweep(h, NULL, 2 * VO_PI, 2 * VO_PI * 40);
    assert_int_equal(vo_hmodal_point(h, s, 30.0, 1.0, X), 0);
    free(Kc);
    free(Mc);
    vo_hmodal_free(h);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The transmissibility and isolation terms of one harmonic from one sweep: the same bits as
 * the two separate sweeps (each objective below runs only one of them). */
static void one_sweep_should_give_both_terms_bitwise(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    fx_var(p, "x", VO_PARAM_POS_X, 0.1, 0.3, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_ISOLATION, 1);
    fx_term(p, VIBOPT_TERM_TRANSMISSIBILITY, 1);
    vibopt_objective *both = vibopt_objective_create(p);
    p->design.terms[VIBOPT_TERM_ISOLATION].enabled = 0;
    vibopt_objective *tr = vibopt_objective_create(p);
    p->design.terms[VIBOPT_TERM_ISOLATION].enabled = 1;
    p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY].enabled = 0;
    vibopt_objective *iso = vibopt_objective_create(p);
    assert_non_null(both);
    assert_non_null(tr);
    assert_non_null(iso);
    for (int k = 0; k < 5; k++) {
        double x = 0.12 + 0.0385 * k;
        assert_int_equal(vibopt_objective_run(both, &x), VIBOPT_OK);
        assert_int_equal(vibopt_objective_run(tr, &x), VIBOPT_OK);
        assert_int_equal(vibopt_objective_run(iso, &x), VIBOPT_OK);
        const vibopt_objective_result *rb = vibopt_objective_get(both);
        assert_true(rb->terms[VIBOPT_TERM_TRANSMISSIBILITY] ==
                    vibopt_objective_get(tr)->terms[VIBOPT_TERM_TRANSMISSIBILITY]);
        double hb = rb->transmissibility_hz, ht = vibopt_objective_get(tr)->transmissibility_hz;
        assert_true(hb == ht || (isnan(hb) && isnan(ht))); /* NaN: no peak (a pure moment) */
        assert_true(rb->terms[VIBOPT_TERM_ISOLATION] ==
                    vibopt_objective_get(iso)->terms[VIBOPT_TERM_ISOLATION]);
    }
    vibopt_objective_free(both);
    vibopt_objective_free(tr);
    vibopt_objective_free(iso);
    /* and the harmonic module's combined sweep, per-mount peaks included */
    p->design.terms[VIBOPT_TERM_TRANSMISSIBILITY].enabled = 1;
    vibopt_system *s = assemble(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    double pk1, hz1, rms1, pk2, hz2, rms2, peak1[12], peak2[12];
    assert_int_equal(vo_harmonic_both_nat(w, p, s, 0, NULL, &pk1, &hz1, &rms1, peak1),
                     VIBOPT_OK);
    assert_int_equal(vo_harmonic_peak_transmissibility_nat(w, p, s, 0, NULL, &pk2, &hz2),
                     VIBOPT_OK);
    assert_int_equal(vo_harmonic_ground_forces_nat(w, p, s, 0, NULL, &rms2, peak2), VIBOPT_OK);
    assert_true(pk1 == pk2 && hz1 == hz2 && rms1 == rms2 && pk1 > 0);
    assert_memory_equal(peak1, peak2, sizeof peak1);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(modal_sweep_should_equal_direct_solve_on_chains),
        cmocka_unit_test(block_sweep_should_equal_direct_solve_in_and_out_of_order),
        cmocka_unit_test(harmonic_run_should_use_the_modal_path_exactly),
        cmocka_unit_test(modal_path_should_refuse_what_it_cannot_represent),
        cmocka_unit_test(one_sweep_should_give_both_terms_bitwise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
