/* test_modal.c: natural frequencies, KED and shapes against closed forms and invariants. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <cblas.h>
#include "vibopt/modal.h"
#include "solve/modal_impl.h"
#include "fixture.h"

static const double TWO_PI = 2 * VO_PI;

static void solve(const vibopt_problem *p, vibopt_system **s, vibopt_modal **w)
{
    *s = vibopt_system_create(p);
    assert_non_null(*s);
    assert_int_equal(vibopt_system_run(*s, p), VIBOPT_OK);
    *w = vibopt_modal_create(*s);
    assert_non_null(*w);
    assert_int_equal(vibopt_modal_run(*w, *s), VIBOPT_OK);
}

static int near(double a, double b, double rtol) { return fabs(a - b) <= rtol * fabs(b); }

static void modal_should_match_prism_closed_form(void **state)
{
    (void)state;
    vibopt_problem *p = fx_prism();
    vibopt_system *s;
    vibopt_modal *w;
    solve(p, &s, &w);
    const vibopt_modes *r = vibopt_modal_get(w);
    /* no dynamic rates: no static-rate frequencies (NaN, not 0 Hz) */
    assert_false(r->dynamic);
    for (size_t m = 0; m < 6; m++)
        assert_true(isnan(r->static_rate_hz[m]));
    /* handbook 8.3.1: decoupled, sum k / m and sum r^2 k / I */
    double expect[6] = {sqrt(40000.0 / 1000), sqrt(80000.0 / 1000), sqrt(120000.0 / 1000),
                        sqrt(4 * 4 * 30000.0 / 10), sqrt(4 * 1 * 30000.0 / 20),
                        sqrt(4 * (10000.0 * 4 + 20000.0 * 1) / 30)};
    for (size_t d = 0; d < 6; d++) {
        int found = 0;
        for (size_t m = 0; m < 6; m++)
            if (r->dominant[m] == d) {
                found = 1;
                assert_true(near(r->freq_hz[m], expect[d] / TWO_PI, 1e-9));
                assert_true(r->decoupling[m] > 1 - 1e-12);
                assert_true(fabs(r->shape[m * 6 + d] - 1.0) < 1e-15);
            }
        assert_true(found);
    }
    /* the published table, to its printed precision */
    const double pub[6] = {1.01, 1.42, 1.74, 12.33, 14.24, 34.87};
    for (size_t m = 0; m < 6; m++)
        assert_true(fabs(r->freq_hz[m] - pub[m]) < 0.006);
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* An engine-like body with products of inertia and tilted, offset mounts: fully coupled. */
static vibopt_problem *coupled(void)
{
    vibopt_problem *p = fx_with_weight(fx_problem(1, 4));
    fx_body(p, 0, "engine", 250, 0.012, -0.021, 0.043, 45, 80, 110);
    p->bodies[0].J[1] = p->bodies[0].J[3] = -3.1;
    p->bodies[0].J[2] = p->bodies[0].J[6] = 2.2;
    p->bodies[0].J[5] = p->bodies[0].J[7] = -1.3;
    const double pos[4][3] = {{0.22, 0.18, -0.06}, {0.23, -0.17, -0.05},
                              {-0.26, 0.2, -0.04}, {-0.25, -0.21, 0.01}};
    const char *names[4] = {"fl", "fr", "rl", "rr"};
    for (size_t i = 0; i < 4; i++) {
        fx_mount(p, i, names[i], 0, VO_GROUND, pos[i],
                 FX_V3(150000 + 1000.0 * (double)i, 150000, 300000 - 7000.0 * (double)i), NULL);
        p->mounts[i].orient[0] = 0.1 * (double)i;
        p->mounts[i].orient[1] = -0.2 + 0.05 * (double)i;
        p->mounts[i].orient[2] = 0.3;
    }
    return p;
}

static void modal_should_satisfy_orthogonality_and_ked_sums(void **state)
{
    (void)state;
    vibopt_problem *p = coupled();
    vibopt_system *s;
    vibopt_modal *w;
    solve(p, &s, &w);
    const vibopt_modes *r = vibopt_modal_get(w);
    size_t n = 6;
    for (size_t a = 0; a < n; a++) {
        double ksum = 0;
        for (size_t k = 0; k < n; k++)
            ksum += r->ked[a * n + k];
        assert_true(fabs(ksum - 1) < 1e-12);
        for (size_t b = 0; b < n; b++) {
            double pk = 0, pm = 0;
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++) {
                    pk += r->phi[a * n + i] * s->K[j * n + i] * r->phi[b * n + j];
                    pm += r->phi[a * n + i] * s->M[j * n + i] * r->phi[b * n + j];
                }
            double ek = a == b ? r->omega2[a] : 0, em = a == b ? 1 : 0;
            assert_true(fabs(pk - ek) <= 1e-9 * r->omega2[n - 1]);
            assert_true(fabs(pm - em) <= 1e-12);
        }
        if (a > 0)
            assert_true(r->omega2[a] >= r->omega2[a - 1]);
    }
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* Rotate point x about the origin by T (row-major). */
static void rot(const double T[9], double v[3])
{
    double o[3];
    for (int i = 0; i < 3; i++)
        o[i] = T[i * 3] * v[0] + T[i * 3 + 1] * v[1] + T[i * 3 + 2] * v[2];
    memcpy(v, o, sizeof o);
}

static void modal_should_be_invariant_under_rigid_motion_of_the_model(void **state)
{
    (void)state;
    vibopt_problem *p = coupled(), *q = coupled();
    const double abc[3] = {0.37, -0.81, 1.23}, shift[3] = {1.5, -2.25, 0.7};
    double R[9];
    vo_rotation(abc, R);
    rot(R, q->bodies[0].cog);
    for (int i = 0; i < 3; i++)
        q->bodies[0].cog[i] += shift[i];
    double J[9] = {0};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                for (int l = 0; l < 3; l++)
                    J[i * 3 + j] += R[i * 3 + k] * p->bodies[0].J[k * 3 + l] * R[j * 3 + l];
    memcpy(q->bodies[0].J, J, sizeof J);
    for (size_t m = 0; m < q->nmounts; m++) {
        vo_mount *mt = &q->mounts[m];
        rot(R, mt->pos);
        for (int i = 0; i < 3; i++)
            mt->pos[i] += shift[i];
        /* new local axes R T: recover its Euler angles of T = Rz Ry Rx */
        double T[9], RT[9] = {0};
        vo_rotation(p->mounts[m].orient, T);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 3; k++)
                    RT[i * 3 + j] += R[i * 3 + k] * T[k * 3 + j];
        mt->orient[1] = asin(-RT[6]);
        mt->orient[0] = atan2(RT[7], RT[8]);
        mt->orient[2] = atan2(RT[3], RT[0]);
    }
    vibopt_system *s1, *s2;
    vibopt_modal *w1, *w2;
    solve(p, &s1, &w1);
    solve(q, &s2, &w2);
    const vibopt_modes *a = vibopt_modal_get(w1), *b = vibopt_modal_get(w2);
    for (size_t r = 0; r < 6; r++)
        assert_true(near(b->freq_hz[r], a->freq_hz[r], 1e-10));
    vibopt_modal_free(w1);
    vibopt_modal_free(w2);
    vibopt_system_free(s1);
    vibopt_system_free(s2);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* A cube on eight identical isotropic mounts at its corners: x and y translation are
 * exactly repeated, as are rx and ry; labels must still come out clean and finite. */
static void modal_should_align_degenerate_modes_with_dof_axes(void **state)
{
    (void)state;
    vibopt_problem *p = fx_with_weight(fx_problem(1, 8));
    fx_body(p, 0, "cube", 100, 0, 0, 0, 8, 8, 8);
    for (size_t i = 0; i < 8; i++) {
        double x = (i & 1) ? 0.3 : -0.3, y = (i & 2) ? 0.3 : -0.3, z = (i & 4) ? 0.3 : -0.3;
        char nm[8] = {'m', (char)('0' + i), 0};
        fx_mount(p, i, nm, 0, VO_GROUND, FX_V3(x, y, z), FX_V3(5e4, 5e4, 5e4), NULL);
    }
    vibopt_system *s;
    vibopt_modal *w;
    solve(p, &s, &w);
    const vibopt_modes *r = vibopt_modal_get(w);
    assert_true(r->any_degenerate);
    int seen[6] = {0};
    for (size_t m = 0; m < 6; m++) {
        assert_true(isfinite(r->freq_hz[m]));
        assert_true(r->decoupling[m] > 0.999);
        seen[r->dominant[m]]++;
    }
    for (size_t d = 0; d < 6; d++)
        assert_int_equal(seen[d], 1);
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* nb identical prisms (1000 kg; 10, 20, 30 kg m^2), each on its own four mounts: each of
 * the six frequencies nb-fold degenerate. */
static vibopt_problem *identical_bodies(size_t nb)
{
    vibopt_problem *p = fx_problem(nb, 4 * nb);
    const double xy[4][2] = {{1, 2}, {1, -2}, {-1, 2}, {-1, -2}};
    for (size_t b = 0; b < nb; b++) {
        char name[32];
        snprintf(name, sizeof name, "body%zu", b);
        fx_body(p, b, name, 1000, 0, 0, 0, 10, 20, 30);
        for (size_t i = 0; i < 4; i++) {
            snprintf(name, sizeof name, "m%zu_%zu", b, i);
            fx_mount(p, 4 * b + i, name, b, VO_GROUND, FX_V3(xy[i][0], xy[i][1], 0),
                     FX_V3(10000, 20000, 30000), NULL);
        }
    }
    return p;
}

/* Every mode an eigenvector, ||K phi - w^2 M phi|| <= 1e-9 ||K||_1 ||phi||, phi^T M phi = I
 * to 1e-10, and (with_ked) each KED finite and summing to 1. Returns the modes that fail. */
static size_t check_modes(const vibopt_system *s, const vibopt_modes *r, int with_ked)
{
    size_t n = r->n, bad = 0;
    int ln = (int)n;
    double *KP = malloc(n * n * sizeof(double)), *MP = malloc(n * n * sizeof(double));
    double *G = malloc(n * n * sizeof(double)), knorm = 0;
    assert_true(KP && MP && G);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ln, ln, ln, 1, s->K, ln, r->phi, ln,
                0, KP, ln);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ln, ln, ln, 1, s->M, ln, r->phi, ln,
                0, MP, ln);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, ln, ln, ln, 1, r->phi, ln, MP, ln, 0,
                G, ln);
    for (size_t c = 0; c < n; c++) {
        double col = 0;
        for (size_t i = 0; i < n; i++)
            col += fabs(s->K[c * n + i]);
        knorm = fmax(knorm, col);
    }
    for (size_t c = 0; c < n; c++) {
        double res = 0, pn = 0, orth = 0, ksum = 0;
        int ked_ok = 1;
        for (size_t i = 0; i < n; i++) {
            double e = KP[c * n + i] - r->omega2[c] * MP[c * n + i];
            res += e * e;
            pn += r->phi[c * n + i] * r->phi[c * n + i];
            orth = fmax(orth, fabs(G[c * n + i] - (i == c ? 1 : 0)));
            if (with_ked) {
                ked_ok &= isfinite(r->ked[c * n + i]);
                ksum += r->ked[c * n + i];
            }
        }
        if (with_ked)
            ked_ok &= fabs(ksum - 1) <= 1e-10 && isfinite(r->decoupling[c]);
        if (!(sqrt(res) <= 1e-9 * knorm * sqrt(pn)) || !(orth <= 1e-10) || !ked_ok) {
            if (bad < 3)
                print_error("mode %zu: residual %.3g of ||K|| ||phi||, |phi^T M phi - I| %.3g, "
                            "KED sum %.6g\n", c + 1, sqrt(res) / (knorm * sqrt(pn)), orth, ksum);
            bad++;
        }
    }
    free(KP);
    free(MP);
    free(G);
    return bad;
}

static void check_identical_bodies(size_t nb)
{
    vibopt_problem *p = identical_bodies(nb);
    vibopt_system *s;
    vibopt_modal *w;
    solve(p, &s, &w);
    const vibopt_modes *r = vibopt_modal_get(w);
    assert_true(r->any_degenerate);
    size_t bad = check_modes(s, r, 1);
    if (bad)
        print_error("%zu bodies: %zu of %zu modes fail\n", nb, bad, r->n);
    assert_int_equal(bad, 0);
    /* the objective's fast route: frequencies and phi only */
    assert_int_equal(vo_modal_run_fast(w, s), VIBOPT_OK);
    assert_int_equal(check_modes(s, vibopt_modal_get(w), 0), 0);
    vibopt_modal_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* Issue 21 item 5: at 100 identical bodies 11 of 600 modes came back with a shape that was
 * no eigenvector and a NaN KED (clusters of more than 64 modes were aligned on 64 rows). */
static void modal_should_keep_every_mode_of_large_degenerate_clusters(void **state)
{
    (void)state;
    check_identical_bodies(100);
    check_identical_bodies(150);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(modal_should_match_prism_closed_form),
        cmocka_unit_test(modal_should_satisfy_orthogonality_and_ked_sums),
        cmocka_unit_test(modal_should_be_invariant_under_rigid_motion_of_the_model),
        cmocka_unit_test(modal_should_align_degenerate_modes_with_dof_axes),
        cmocka_unit_test(modal_should_keep_every_mode_of_large_degenerate_clusters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
