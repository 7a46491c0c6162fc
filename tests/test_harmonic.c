/* test_harmonic.c: frequency response against SDOF closed forms, reciprocity and outputs. */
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
#include "vibopt/harmonic.h"
#include "solve/harmonic_impl.h"
#include "output/csv.h"
#include "output/results_impl.h"
#include "output/summary.h"
#include "fixture.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void assert_rel(double got, double want, double rtol, const char *what)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= rtol)) {
        print_error("%s: got %.12g want %.12g (rel err %.3g > %.3g)\n", what, got, want, err,
                    rtol);
        fail();
    }
}

/* Vertical mode decoupled: 4 equal mounts symmetric about the COG in its plane; total
 * vertical stiffness 4 kz, damping ratio zeta (viscous), loss factor eta. With zeta > 0 the
 * lateral axes get a little viscous damping too (the x, y and yaw modes, which the vertical
 * load does not move, are on the grid: undamped they would be refused). */
static vibopt_problem *sdof(double kz, double zeta, double eta)
{
    vibopt_problem *p = fx_problem(1, 4);
    double m = 187.3;
    fx_body(p, 0, "engine", m, -0.03, 0.02, 0.25, 31, 55, 72);
    for (size_t i = 0; i < 4; i++) {
        double pos[3] = {-0.03 + (i & 1 ? 0.3 : -0.3), 0.02 + (i & 2 ? 0.18 : -0.18), 0.25};
        double cl = zeta > 0 ? 41.7 : 0;
        double k[3] = {120e3, 140e3, kz}, c[3] = {cl, cl, 2 * zeta * sqrt(4 * kz * m) / 4};
        fx_mount(p, i, i == 0 ? "front-left" : i == 1 ? "front-right" : i == 2 ? "rear-left"
                                                                             : "rear-right",
                 0, VO_GROUND, pos, k, c);
        p->mounts[i].eta = eta;
    }
    return p;
}

typedef struct run {
    vibopt_system *s;
    vibopt_harmonic *w;
} run;

static run run_all(vibopt_problem *p)
{
    run r;
    r.s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(r.s, p), VIBOPT_OK);
    r.w = vibopt_harmonic_create(p);
    assert_non_null(r.w);
    for (size_t i = 0; i < p->nharmonics; i++) {
        vibopt_status st = vibopt_harmonic_run(r.w, p, r.s, i);
        if (st != VIBOPT_OK)
            print_error("run: %s\n", vibopt_harmonic_errmsg(r.w));
        assert_int_equal(st, VIBOPT_OK);
    }
    return r;
}

static void run_free(run *r)
{
    vibopt_harmonic_free(r->w);
    vibopt_system_free(r->s);
}

static void check_sdof(double zeta, double eta, int unbalance)
{
    double kz = 263e3, m = 187.3, K = 4 * kz, wn = sqrt(K / m), fn = wn / (2 * M_PI);
    vibopt_problem *p = sdof(kz, zeta, eta);
    vo_harmonic *h = fx_add_harmonic(p, "h", 0, 0.3 * fn, 2.9 * fn, 137);
    double F0 = 321.5, A0 = 0.0173, A1 = 0.0411;
    if (unbalance) {
        h->kind = VO_HARM_UNBALANCE;
        h->unbalance[0] = A0;
        h->unbalance[1] = A1;
        h->dir[2] = -1;
    } else {
        h->force[2] = F0;
    }
    run r = run_all(p);
    const vibopt_harmonic_result *res = vibopt_harmonic_get(r.w, 0);
    assert_true(res->valid);
    assert_true(!res->is_order && isnan(res->order) && !res->speed); /* no order: not 0 */
    assert_int_equal(res->npoints, 137 + res->nnatural);   /* no coincidences here */
    int found = 0;
    for (size_t i = 0; i < res->npoints; i++) {
        double f = res->freq_hz[i], rr = f / fn;
        if (i)
            assert_true(f > res->freq_hz[i - 1]);
        found |= fabs(f - fn) < 1e-9 * fn;
        double F = unbalance ? (A0 + (A1 - A0) * (f - h->range[0]) / (h->range[1] - h->range[0])) *
                                   pow(2 * M_PI * f, 2)
                             : F0;
        double loss = eta > 0 ? eta : 2 * zeta * rr;
        double den = sqrt(pow(1 - rr * rr, 2) + loss * loss);
        assert_rel(res->amplitude[i * 6 + 2], F / K / den, 1e-9, "SDOF amplitude");
        assert_rel(res->deflection[(i * 4 + 1) * 3 + 2], F / K / den, 1e-9, "mount w");
        double tr = sqrt(1 + loss * loss) / den;
        assert_rel(res->total_transmissibility[i], tr, 1e-9, "transmissibility");
        assert_rel(res->transmissibility[i * 4 + 3], tr / 4, 1e-9, "mount transmissibility");
        assert_rel(res->force[(i * 4 + 0) * 3 + 2], tr * F / 4, 1e-9, "mount force");
        assert_true(res->amplitude[i * 6 + 0] < 1e-12 * res->amplitude[i * 6 + 2]);
    }
    assert_true(found);
    /* the peak of z: near resonance, on the grid */
    assert_true(fabs(res->peaks[2].frequency_hz - fn) < 0.05 * fn);
    run_free(&r);
    vibopt_problem_free(p);
}

static void harmonic_should_match_sdof_viscous_force(void **state)
{
    (void)state;
    check_sdof(0.073, 0, 0);
}

static void harmonic_should_match_sdof_hysteretic_force(void **state)
{
    (void)state;
    check_sdof(0, 0.21, 0);
}

static void harmonic_should_match_sdof_varying_unbalance(void **state)
{
    (void)state;
    check_sdof(0.041, 0, 1);
}

static vibopt_problem *coupled(void)
{
    vibopt_problem *p = fx_problem(2, 6);
    fx_body(p, 0, "engine", 183.5, 0.02, 0.01, 0.11, 21.3, 34.7, 29.1);
    p->bodies[0].J[1] = p->bodies[0].J[3] = -1.7;
    fx_body(p, 1, "gearbox", 61.2, 0.45, -0.03, 0.05, 3.1, 4.4, 2.9);
    const double pos[6][3] = {{0.23, 0.19, -0.07}, {0.21, -0.17, -0.05}, {-0.24, 0.02, 0.03},
                              {0.61, 0.12, -0.02}, {0.35, 0.0, 0.1}, {0.63, -0.16, 0.04}};
    const double k[6][3] = {{152e3, 133e3, 301e3}, {141e3, 161e3, 287e3}, {97e3, 88e3, 210e3},
                            {61e3, 55e3, 120e3}, {400e3, 350e3, 500e3}, {50e3, 45e3, 90e3}};
    const double c[6][3] = {{310, 280, 950}, {120, 90, 300}, {800, 60, 1200},
                            {40, 210, 90}, {150, 700, 80}, {60, 30, 20}};
    const size_t body[6] = {0, 0, 0, 1, 0, 1};
    for (size_t i = 0; i < 6; i++) {
        char nm[8];
        snprintf(nm, sizeof nm, "m%zu", i);
        fx_mount(p, i, nm, body[i], VO_GROUND, pos[i], k[i], c[i]);
        p->mounts[i].eta = 0.03 * (double)i;
        p->mounts[i].orient[i % 3] = 0.1 + 0.07 * (double)i;
    }
    p->mounts[4].to = 1;
    return p;
}

/* Maxwell-Betti: X_x under a moment about y equals X_ry under a force along x (complex). */
static void harmonic_dynamic_compliance_should_be_reciprocal(void **state)
{
    (void)state;
    vibopt_problem *p = coupled();
    vo_harmonic *a = fx_add_harmonic(p, "fx", 0, 1, 40, 57);
    a->force[0] = 1;
    a->has_at = 1;
    memcpy(a->at, p->bodies[0].cog, sizeof a->at);
    vo_harmonic *b = fx_add_harmonic(p, "my", 0, 1, 40, 57);
    b->moment[1] = 1;
    vo_harmonic *c = fx_add_harmonic(p, "fz-gearbox", 1, 1, 40, 57);
    c->force[2] = 1;
    run r = run_all(p);
    const vibopt_harmonic_result *ra = vibopt_harmonic_get(r.w, 0),
                                 *rb = vibopt_harmonic_get(r.w, 1),
                                 *rc = vibopt_harmonic_get(r.w, 2);
    assert_int_equal(ra->npoints, rb->npoints);
    for (size_t i = 0; i < ra->npoints; i++) {
        size_t n = ra->n;
        double complex xa = ra->amplitude[i * n + 4] * cexp(I * ra->phase[i * n + 4]);
        double complex xb = rb->amplitude[i * n + 0] * cexp(I * rb->phase[i * n + 0]);
        assert_true(cabs(xa - xb) <= 1e-9 * cabs(xa));
        /* engine.z under a gearbox force vs gearbox.z under an engine force: via fx / fz */
        double complex xc = rc->amplitude[i * n + 0] * cexp(I * rc->phase[i * n + 0]);
        double complex xd = ra->amplitude[i * n + 8] * cexp(I * ra->phase[i * n + 8]);
        assert_true(cabs(xc - xd) <= 1e-9 * cabs(xc));
    }
    run_free(&r);
    vibopt_problem_free(p);
}

/* Three bodies (18 DOFs, above the in-line LU's size) in a chain: engine on gearbox on
 * subframe on the ground; damped = 0 leaves out every damping and loss factor. */
static vibopt_problem *chain3(int damped)
{
    vibopt_problem *p = fx_problem(3, 9);
    fx_body(p, 0, "engine", 183.5, 0.02, 0.01, 0.11, 21.3, 34.7, 29.1);
    fx_body(p, 1, "gearbox", 61.2, 0.45, -0.03, 0.05, 3.1, 4.4, 2.9);
    fx_body(p, 2, "subframe", 38.7, 0.1, 0.0, -0.2, 2.2, 1.3, 3.4);
    for (size_t i = 0; i < 9; i++) {
        double pos[3] = {0.3 * cos(0.7 * (double)i), 0.25 * sin(0.7 * (double)i),
                         -0.1 + 0.03 * (double)i};
        double k[3] = {1.1e5 + 9e3 * (double)i, 0.9e5 + 5e3 * (double)i, 2.1e5};
        double c[3] = {120 + 30.0 * (double)i, 80, 410 - 20.0 * (double)i};
        if (!damped)
            c[0] = c[1] = c[2] = 0;
        char nm[8];
        snprintf(nm, sizeof nm, "m%zu", i);
        fx_mount(p, i, nm, i / 3, VO_GROUND, pos, k, c);
        p->mounts[i].eta = damped ? 0.02 * (double)(i % 4) : 0;
        p->mounts[i].orient[i % 3] = 0.2;
        if (i / 3 < 2)
            p->mounts[i].to = i / 3 + 1; /* engine on gearbox on subframe on the ground */
    }
    return p;
}

/* chain3 (the module's LAPACK path) against the same system solved in the test by another
 * route: the real 2n x 2n form [[Re A, -Im A], [Im A, Re A]] with dgesv. */
static void harmonic_should_match_real_form_solve_above_twelve_dofs(void **state)
{
    (void)state;
    vibopt_problem *p = chain3(1);
    vo_harmonic *h = fx_add_harmonic(p, "shaker", 0, 2, 60, 23);
    h->force[0] = 37;
    h->force[2] = 110;
    h->moment[1] = 12;
    run r = run_all(p);
    const vibopt_harmonic_result *x = vibopt_harmonic_get(r.w, 0);
    size_t n = 18, n2 = 36;
    double *A = malloc(n2 * n2 * sizeof(double)), *b = malloc(n2 * sizeof(double));
    lapack_int *ipiv = malloc(n2 * sizeof(lapack_int));
    for (size_t pt = 0; pt < x->npoints; pt++) {
        double om = 2 * M_PI * x->freq_hz[pt];
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                double re = r.s->K[j * n + i] - om * om * r.s->M[j * n + i];
                double im = r.s->Kh[j * n + i] + om * r.s->C[j * n + i];
                A[j * n2 + i] = re;
                A[(j + n) * n2 + i + n] = re;
                A[(j + n) * n2 + i] = -im;
                A[j * n2 + i + n] = im;
            }
        memset(b, 0, n2 * sizeof(double));
        b[0] = 37;
        b[2] = 110;
        b[4] = 12;
        assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n2, 1, A, (lapack_int)n2,
                                       ipiv, b, (lapack_int)n2), 0);
        for (size_t k = 0; k < n; k++) {
            double amp = hypot(b[k], b[k + n]);
            assert_true(fabs(x->amplitude[pt * n + k] - amp) <= 1e-9 * fmax(amp, 1e-12));
        }
    }
    free(A);
    free(b);
    free(ipiv);
    run_free(&r);
    vibopt_problem_free(p);
}

static void harmonic_grid_should_hold_natural_frequencies_once(void **state)
{
    (void)state;
    vibopt_problem *p = coupled();
    vo_harmonic *h = fx_add_harmonic(p, "fx", 0, 2, 30, 29);   /* integer Hz steps */
    h->force[0] = 10;
    run r = run_all(p);
    const vibopt_harmonic_result *res = vibopt_harmonic_get(r.w, 0);
    assert_true(res->nnatural > 2);
    assert_int_equal(res->npoints, 29 + res->nnatural);
    for (size_t i = 1; i < res->npoints; i++)
        assert_true(res->freq_hz[i] > res->freq_hz[i - 1]);
    for (size_t k = 0; k < res->nnatural; k++) {
        int found = 0;
        for (size_t i = 0; i < res->npoints; i++)
            found |= res->freq_hz[i] == res->natural_hz[k];
        assert_true(found);
    }
    /* a natural frequency coinciding with a grid point is not duplicated */
    h->range[0] = res->natural_hz[0];
    h->range[1] = res->natural_hz[0] + 5;
    h->points = 11;
    assert_int_equal(vibopt_harmonic_run(r.w, p, r.s, 0), VIBOPT_OK);
    for (size_t i = 1; i < res->npoints; i++)
        assert_true(res->freq_hz[i] > res->freq_hz[i - 1] * (1 + 1e-12));
    assert_true(res->freq_hz[0] == h->range[0]);
    run_free(&r);
    vibopt_problem_free(p);
}

/* Issue 21 item 1: a range whose equally spaced points overflow ((x1 - x0) i = inf) made
 * the merge read past nat[] and write past the grid. Whatever the numbers, the merge stays
 * inside both: at most points + nn entries, nothing beyond them touched. */
static void harmonic_grid_should_stay_inside_its_arrays_whatever_the_range(void **state)
{
    (void)state;
    enum { NN = 6, PTS = 100, CAP = PTS + NN, GUARD = 64 };
    const double nat[NN] = {0.7, 1.1, 2.3, 4.5, 9.1, 17.3};
    const double tops[] = {1e308, 2e306, 1e307, INFINITY, NAN};
    for (size_t t = 0; t < sizeof tops / sizeof tops[0]; t++)
        for (int order = 0; order < 2; order++) {
            vo_harmonic h;
            memset(&h, 0, sizeof h);
            h.points = PTS;
            h.is_order = order;
            h.order = order ? 2 : 0;
            double *x = order ? h.speed : h.range;
            x[0] = order ? 10 : 0.5;
            x[1] = tops[t];
            double f[CAP + GUARD], sp[CAP + GUARD], nat_out[NN + GUARD];
            for (size_t i = 0; i < CAP + GUARD; i++)
                f[i] = sp[i] = -1234.5;
            for (size_t i = 0; i < NN + GUARD; i++)
                nat_out[i] = -1234.5;
            size_t nnat = 99, np = vo_harmonic_grid(&h, nat, NN, f, sp, &nnat, nat_out);
            assert_true(np <= CAP);
            assert_true(nnat <= NN);
            for (size_t i = CAP; i < CAP + GUARD; i++)
                assert_true(f[i] == -1234.5 && sp[i] == -1234.5);
            for (size_t i = NN; i < NN + GUARD; i++)
                assert_true(nat_out[i] == -1234.5);
        }
}

static void harmonic_fast_transmissibility_should_equal_full_sweep(void **state)
{
    (void)state;
    vibopt_problem *p = coupled();
    vo_harmonic *h = fx_add_harmonic(p, "unb", 0, 0.5, 35, 300);
    h->kind = VO_HARM_UNBALANCE;
    h->unbalance[0] = 0.02;
    h->unbalance[1] = 0.05;
    h->dir[0] = 0.6;
    h->dir[2] = 0.8;
    h->has_at = 1;
    h->at[0] = 0.1;
    h->at[1] = -0.05;
    h->at[2] = 0.2;
    run r = run_all(p);
    const vibopt_harmonic_result *res = vibopt_harmonic_get(r.w, 0);
    double peak = 0, f = 0;
    assert_int_equal(vo_harmonic_peak_transmissibility(r.w, p, r.s, 0, &peak, &f), VIBOPT_OK);
    assert_rel(peak, res->peak_transmissibility, 1e-12, "fast peak");
    assert_rel(f, res->frequency_of_peak_transmissibility, 1e-12, "fast frequency");
    assert_true(peak > 1);   /* a resonance amplifies */
    /* a pure moment applies no force: no transmissibility */
    h->kind = VO_HARM_FORCE;
    h->moment[2] = 5;
    assert_int_equal(vo_harmonic_peak_transmissibility(r.w, p, r.s, 0, &peak, &f), VIBOPT_EINPUT);
    run_free(&r);
    vibopt_problem_free(p);
}

/* An undamped resonance on the grid (the grid holds every natural frequency in the range):
 * the dynamic stiffness is singular there and what an LU gives is rounding error times
 * 1 / rcond. Every sweep refuses it, naming the frequency and the mode; a little loss
 * factor makes the same body acceptable, at the SDOF closed form. */
static void harmonic_should_refuse_an_undamped_resonance_on_the_grid(void **state)
{
    (void)state;
    double kz = 263e3, m = 187.3, K = 4 * kz, fn = sqrt(K / m) / (2 * M_PI), F0 = 321.5;
    vibopt_problem *p = sdof(kz, 0, 0);
    vo_harmonic *h = fx_add_harmonic(p, "h", 0, 0.9 * fn, 1.1 * fn, 41); /* z mode only */
    h->force[2] = F0;
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_non_null(w);
    char hz[32];
    snprintf(hz, sizeof hz, "at %.6g Hz", fn);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_ESINGULAR);
    const char *msg = vibopt_harmonic_errmsg(w);
    if (!strstr(msg, hz) || !strstr(msg, "mostly in engine.z") || !strstr(msg, "damping") ||
        !strstr(msg, "loss_factor")) {
        print_error("message: %s (wanted %s)\n", msg, hz);
        fail();
    }
    assert_false(vibopt_harmonic_get(w, 0)->valid);
    /* the objective's peak-only sweeps refuse it too */
    double peak = 0, f = 0, rms = 0, fpeak[12];
    assert_int_equal(vo_harmonic_peak_transmissibility(w, p, s, 0, &peak, &f), VIBOPT_ESINGULAR);
    assert_non_null(strstr(vibopt_harmonic_errmsg(w), hz));
    assert_int_equal(vo_harmonic_ground_forces_nat(w, p, s, 0, NULL, &rms, fpeak),
                     VIBOPT_ESINGULAR);
    assert_non_null(strstr(vibopt_harmonic_errmsg(w), hz));
    /* a little loss factor: accepted, |X| = F / (K eta) at resonance */
    double eta = 0.013;
    for (size_t i = 0; i < p->nmounts; i++)
        p->mounts[i].eta = eta;
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    assert_string_equal(vibopt_harmonic_errmsg(w), "");
    const vibopt_harmonic_result *res = vibopt_harmonic_get(w, 0);
    assert_true(res->valid);
    assert_int_equal(res->nnatural, 1);
    assert_rel(res->peaks[2].amplitude, F0 / (K * eta), 1e-9, "resonant amplitude");
    assert_rel(res->peaks[2].frequency_hz, fn, 1e-9, "resonant frequency");
    assert_int_equal(vo_harmonic_peak_transmissibility(w, p, s, 0, &peak, &f), VIBOPT_OK);
    assert_rel(peak, res->peak_transmissibility, 1e-12, "fast peak");
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The same refusal on the LAPACK path (zgetrf + zgecon) of a system above 12 DOFs. */
static void harmonic_should_refuse_an_undamped_resonance_above_twelve_dofs(void **state)
{
    (void)state;
    vibopt_problem *p = chain3(0);
    vo_harmonic *h = fx_add_harmonic(p, "shaker", 0, 2, 60, 23);
    h->force[0] = 37;
    vibopt_system *s = vibopt_system_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_ESINGULAR);
    const char *msg = vibopt_harmonic_errmsg(w);
    if (!strstr(msg, " Hz") || !strstr(msg, "undamped resonance of mode") ||
        !strstr(msg, "damping")) {
        print_error("message: %s\n", msg);
        fail();
    }
    double rms = 0;
    assert_int_equal(vo_harmonic_ground_forces_nat(w, p, s, 0, NULL, &rms, NULL),
                     VIBOPT_ESINGULAR);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

static void harmonic_should_write_csv_json_and_summary(void **state)
{
    (void)state;
    vibopt_problem *p = fx_engine(1);
    run r = run_all(p);
    char dir[] = "/tmp/vibopt-harm-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[VO_ERRMSG_MAX] = "";
    assert_int_equal(vo_csv_write_harmonic(p, r.w, 0, dir, err), VIBOPT_OK);
    char path[512], line[8192];
    snprintf(path, sizeof path, "%s/harmonic-unbalance.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "frequency_hz,engine.x.amplitude,engine.x.phase"));
    assert_non_null(strstr(line, "front-left.u,front-left.v,front-left.w,front-left.force_u"));
    assert_non_null(strstr(line, ",transmissibility\n"));
    size_t rows = 0;
    while (fgets(line, sizeof line, f))
        rows++;
    fclose(f);
    const vibopt_harmonic_result *res = vibopt_harmonic_get(r.w, 0);
    assert_int_equal(rows, res->npoints);
    remove(path);
    rmdir(dir);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    vo_json j;
    vo_json_init(&j, m, 0);
    vo_results_harmonic_json(&j, p, r.w, 0);
    fclose(m);
    assert_non_null(strstr(buf, "\"csv\":\"harmonic-unbalance.csv\""));
    assert_non_null(strstr(buf, "{\"dof\":\"engine.z\",\"frequency_hz\":"));
    assert_non_null(strstr(buf, "\"peak_transmissibility\":"));
    assert_non_null(strstr(buf, "\"frequency_of_peak\":["));
    free(buf);
    buf = NULL;
    m = open_memstream(&buf, &len);
    vo_summary_harmonic(m, p, r.w, 0);
    fclose(m);
    assert_non_null(strstr(buf, "engine.z"));
    assert_non_null(strstr(buf, "peak transmissibility"));
    free(buf);
    /* not run yet: refused */
    vibopt_harmonic *w2 = vibopt_harmonic_create(p);
    assert_int_equal(vo_csv_write_harmonic(p, w2, 0, "/tmp", err), VIBOPT_EARG);
    vibopt_harmonic_free(w2);
    run_free(&r);
    vibopt_problem_free(p);
}

/* The column of name in a CSV header line (-1 when absent). */
static int csv_column(const char *header, const char *name)
{
    int col = 0;
    size_t n = strlen(name);
    for (const char *c = header; *c; col++) {
        const char *e = strpbrk(c, ",\n");
        size_t len = e ? (size_t)(e - c) : strlen(c);
        if (len == n && !strncmp(c, name, n))
            return col;
        if (!e || *e == '\n')
            break;
        c = e + 1;
    }
    return -1;
}

static double csv_value(const char *row, int col)
{
    const char *c = row;
    for (int k = 0; k < col; k++)
        c = strchr(c, ',') + 1;
    return strtod(c, NULL);
}

/* Above the resonance an SDOF response only falls: the summary says the peak lies at the
 * range start; the CSV's mount force phase is the deflection's plus atan(eta) (a loss
 * factor alone: f = k (1 + i eta) d), and no cell is "-0". */
static void harmonic_summary_and_csv_should_tell_the_whole_story(void **state)
{
    (void)state;
    double kz = 263e3, m = 187.3, fn = sqrt(4 * kz / m) / (2 * M_PI), eta = 0.12;
    vibopt_problem *p = sdof(kz, 0, eta);
    vo_harmonic *h = fx_add_harmonic(p, "h", 0, 2 * fn, 4 * fn, 41);
    h->force[2] = 321.5;
    run r = run_all(p);
    char *buf = NULL;
    size_t len = 0;
    FILE *mf = open_memstream(&buf, &len);
    vo_summary_harmonic(mf, p, r.w, 0);
    fclose(mf);
    assert_non_null(strstr(buf, "engine.z"));
    assert_non_null(strstr(buf, "at the range start"));
    assert_non_null(strstr(buf, "(not excited)"));   /* engine.x: nothing pushes it */
    free(buf);
    char dir[] = "/tmp/vibopt-harm-XXXXXX", err[VO_ERRMSG_MAX] = "", path[512];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(vo_csv_write_harmonic(p, r.w, 0, dir, err), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/harmonic-h.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char header[16384], row[16384];
    assert_non_null(fgets(header, sizeof header, f));
    int cz = csv_column(header, "engine.z.phase"), cf = csv_column(header, "front-left.force_w.phase");
    assert_true(cz > 0 && cf > 0);
    size_t rows = 0;
    while (fgets(row, sizeof row, f)) {
        double d = csv_value(row, cf) - csv_value(row, cz) - atan(eta);
        d = remainder(d, 2 * M_PI);
        if (fabs(d) > 1e-6)
            fail_msg("row %zu: force phase off by %g rad", rows, d);
        assert_null(strstr(row, ",-0,"));
        rows++;
    }
    assert_true(rows > 40);
    fclose(f);
    remove(path);
    rmdir(dir);
    run_free(&r);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(harmonic_should_match_sdof_viscous_force),
        cmocka_unit_test(harmonic_should_match_sdof_hysteretic_force),
        cmocka_unit_test(harmonic_should_match_sdof_varying_unbalance),
        cmocka_unit_test(harmonic_dynamic_compliance_should_be_reciprocal),
        cmocka_unit_test(harmonic_should_match_real_form_solve_above_twelve_dofs),
        cmocka_unit_test(harmonic_grid_should_hold_natural_frequencies_once),
        cmocka_unit_test(harmonic_grid_should_stay_inside_its_arrays_whatever_the_range),
        cmocka_unit_test(harmonic_fast_transmissibility_should_equal_full_sweep),
        cmocka_unit_test(harmonic_should_refuse_an_undamped_resonance_on_the_grid),
        cmocka_unit_test(harmonic_should_refuse_an_undamped_resonance_above_twelve_dofs),
        cmocka_unit_test(harmonic_should_write_csv_json_and_summary),
        cmocka_unit_test(harmonic_summary_and_csv_should_tell_the_whole_story),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
