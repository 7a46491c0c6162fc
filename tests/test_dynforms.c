/* test_dynforms.c: the mount as a supplier specifies it (contract 10.1 to 10.3): the
 * inertia-track hydromount against its closed form and an SDOF response, a measured table
 * [frequency, storage_rate, loss_angle] against its [frequency, ratio, loss_factor]
 * equivalent, amplitude lists (log-amplitude interpolation; modes at the first entry or at
 * dynamic_amplitude.modes, shocks at the last or at dynamic_amplitude.shock) and the
 * reader's new keys. */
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
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/shock.h"
#include "model/dynamic.h"
#include "solve/harmonic_ampl.h"
#include "solve/harmonic_impl.h"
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

/* Independent of model/dynamic.c: the track model as the contract writes it, in complex
 * arithmetic. */
static double complex track_g(double ft, double zeta, double fn, double r, double f)
{
    double x = f / ft, b = fn / ft, rho = (1 - r * b * b) / (1 - b * b);
    double complex q = 2 * I * zeta * x;
    return rho + (r - rho) * (b * b - x * x + q) / (1 - x * x + q);
}

/* ---- the problems ---------------------------------------------------------------------- */

/* One 100 kg body on four equal mounts in its COG plane (symmetric: a vertical force at the
 * COG moves it vertically only, every w axis by the same deflection), viscous damping on u
 * and v only;
 * every mount gets the same dynamic: form, then the tail's top-level text. */
static const char *sdof_fmt =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: e, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}\n"
    "mounts:\n"
    "  - {name: m1, position: [200, 150, 0], stiffness: [100, 100, 250], damping: [300, 300, 0], dynamic: %s}\n"
    "  - {name: m2, position: [200, -150, 0], stiffness: [100, 100, 250], damping: [300, 300, 0], dynamic: %s}\n"
    "  - {name: m3, position: [-200, 150, 0], stiffness: [100, 100, 250], damping: [300, 300, 0], dynamic: %s}\n"
    "  - {name: m4, position: [-200, -150, 0], stiffness: [100, 100, 250], damping: [300, 300, 0], dynamic: %s}\n"
    "%s";

#define KW 250e3   /* N/m: every mount's w rate */
#define MASS 100.0

/* text (len bytes) loaded as name, the reader's message printed where it fails */
static vibopt_problem *load_text(const char *text, size_t len, const char *name)
{
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, len, name);
    if (st != VIBOPT_OK)
        print_error("%s\n", vibopt_errmsg(p));
    assert_int_equal(st, VIBOPT_OK);
    return p;
}

static vibopt_problem *load_sdof(const char *dyn, const char *tail)
{
    char text[8192];
    snprintf(text, sizeof text, sdof_fmt, dyn, dyn, dyn, dyn, tail);
    return load_text(text, strlen(text), "dyn.problem");
}

static const char *harmonic_tail =
    "harmonics:\n"
    "  - {name: h, body: e, force: [0, 0, 100 N], range: [2 Hz, 80 Hz], points: 120}\n";

/* the mode whose KED is mostly z (DOF 2) */
static size_t bounce_mode(const vibopt_modes *r)
{
    size_t best = 0;
    for (size_t m = 0; m < r->n; m++)
        if (r->ked[m * r->n + 2] > r->ked[best * r->n + 2])
            best = m;
    return best;
}

static double bounce_hz(vibopt_problem *p)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_MODES), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *r = vibopt_analysis_modes(a);
    double f = r->freq_hz[bounce_mode(r)];
    vibopt_analysis_free(a);
    return f;
}

/* the scalar bounce fixed point f = sqrt(4 KW Re g(f) / m) / 2 pi, g given, by bisection */
static double bounce_fixed_point(double (*re_g)(double f, const void *arg), const void *arg)
{
    double lo = 0.01, hi = 200;
    for (int it = 0; it < 200; it++) {
        double f = 0.5 * (lo + hi);
        if (sqrt(4 * KW * re_g(f, arg) / MASS) / (2 * M_PI) - f > 0)
            lo = f;
        else
            hi = f;
    }
    return 0.5 * (lo + hi);
}

/* ---- 10.3: the inertia track ----------------------------------------------------------- */

static void track_should_follow_its_closed_form_from_1_to_r(void **state)
{
    (void)state;
    const double ft = 11, zeta = 0.01, fn = 7, r = 2.2;
    vo_dyn d = {0};
    vo_dyn_track_set(&d, ft, zeta, fn, r);
    assert_int_equal(d.kind, VO_DYN_TRACK);
    assert_rel(d.b, fn / ft, 1e-15, "b");
    assert_rel(d.rho, (1 - r * (fn / ft) * (fn / ft)) / (1 - (fn / ft) * (fn / ft)), 1e-15,
               "rho");
    double re, im;
    vo_dyn_g(&d, 0, &re, &im);
    assert_true(re == 1 && im == 0);   /* g(0) = 1 exactly */
    vo_dyn_g(&d, 1e7, &re, &im);
    assert_rel(re, r, 1e-10, "g(inf) = r");
    assert_true(fabs(im) < 1e-6);
    /* every point of a fine grid against the complex closed form; the smallest |g| */
    double gmin = INFINITY, fmin = 0;
    for (size_t i = 0; i <= 20000; i++) {
        double f = 0.1 * pow(1000.0, (double)i / 20000.0);
        vo_dyn_g(&d, f, &re, &im);
        double complex g = track_g(ft, zeta, fn, r, f);
        assert_rel(re, creal(g), 1e-12, "Re g");
        assert_rel(im, cimag(g), 1e-11, "Im g");
        assert_true(im >= 0);   /* a passive mount: the loss angle is never negative */
        if (cabs(g) < gmin) {
            gmin = cabs(g);
            fmin = f;
        }
    }
    /* The notch: with rho as the contract defines it, rho (1 - x^2) + (r - rho)(b^2 - x^2)
     * = 1 - r x^2, so g = (1 - r x^2 + 2 i zeta r x) / (1 - x^2 + 2 i zeta x): for small zeta
     * the dip of |g| sits at x = 1 / sqrt(r), f = ft / sqrt(r) (7.42 Hz here, near the
     * written fn = 7 Hz; see notes/dynforms.md), far below the static rate. */
    assert_rel(fmin, ft / sqrt(r), 2e-3, "the notch");
    assert_true(gmin < 0.1);
    /* and the dynamic stiffening far above the track: the contract's r, not the one-pole's */
    vo_dyn_g(&d, 100, &re, &im);
    assert_rel(re, r, 0.02, "storage ratio at 100 Hz");
}

/* The SDOF response with the track form on every w axis against (K* - w^2 m) X = F in a
 * scalar complex solve written here. */
static void track_sdof_response_should_match_a_scalar_complex_solve(void **state)
{
    (void)state;
    const char *form = "{w: {hydro: {track_frequency: 11 Hz, track_damping: 0.3, "
                       "notch_frequency: 7 Hz, high_frequency_ratio: 2.2}}}";
    vibopt_problem *p = load_sdof(form, harmonic_tail);
    const vo_dyn *d = &p->mounts[0].dyn[2];
    assert_int_equal(d->kind, VO_DYN_TRACK);
    assert_true(d->ft == 11 && d->zeta == 0.3 && d->fn == 7 && d->r == 2.2);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], om = 2 * M_PI * f;
        double complex X = 100 / (4 * KW * track_g(11, 0.3, 7, 2.2, f) - om * om * MASS);
        assert_rel(r->amplitude[i * 6 + 2], cabs(X), 1e-9, "vertical amplitude");
        assert_rel(r->deflection[(i * 4 + 0) * 3 + 2], cabs(X), 1e-9, "w deflection");
        assert_rel(r->force[(i * 4 + 1) * 3 + 2], cabs(KW * track_g(11, 0.3, 7, 2.2, f) * X),
                   1e-9, "w force");
    }
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* ---- 10.1: measured tables ------------------------------------------------------------- */

static void storage_table_should_match_its_ratio_equivalent(void **state)
{
    (void)state;
    /* storage_rate = ratio k_s (k_s = 250 N/mm on w, 100 on u, v) and tan(loss_angle) =
     * loss_factor; a constant angle, so that the two coincide between the rows too */
    const double phi = 9 * DEG, eta = tan(phi);
    char ratio_form[512];
    snprintf(ratio_form, sizeof ratio_form,
             "{w: {table: [[5 Hz, 1.2, %.17g], [100 Hz, 1.6, %.17g]]}}", eta, eta);
    vibopt_problem *p = load_sdof("{w: {table: {columns: [frequency, storage_rate, loss_angle], "
                                  "rows: [[5 Hz, 300 N/mm, 9 deg], [100 Hz, 400 N/mm, 9 deg]]}}}",
                                  harmonic_tail);
    vibopt_problem *q = load_sdof(ratio_form, harmonic_tail);
    const vo_dyn *d = &p->mounts[2].dyn[2];
    assert_int_equal(d->kind, VO_DYN_TABLE);
    assert_true(d->storage == 1 && d->angle == 1);
    assert_rel(d->rows[1], 1.2, 1e-15, "storage 300 N/mm / 250 N/mm");
    assert_rel(d->rows[2], phi, 1e-15, "angle");
    for (double f = 1; f < 150; f *= 1.37) {
        double re, im, re2, im2;
        vo_dyn_g(d, f, &re, &im);
        vo_dyn_g(&q->mounts[2].dyn[2], f, &re2, &im2);
        assert_rel(re, re2, 1e-15, "Re g");
        assert_rel(im, im2, 1e-14, "Im g");
    }
    assert_rel(bounce_hz(p), bounce_hz(q), 1e-12, "bounce");
    vibopt_system *sp = vibopt_system_create(p), *sq = vibopt_system_create(q);
    vibopt_harmonic *wp = vibopt_harmonic_create(p), *wq = vibopt_harmonic_create(q);
    assert_int_equal(vibopt_system_run(sp, p), VIBOPT_OK);
    assert_int_equal(vibopt_system_run(sq, q), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(wp, p, sp, 0), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(wq, q, sq, 0), VIBOPT_OK);
    const vibopt_harmonic_result *rp = vibopt_harmonic_get(wp, 0), *rq = vibopt_harmonic_get(wq, 0);
    assert_int_equal(rp->npoints, rq->npoints);
    for (size_t i = 0; i < rp->npoints; i++)
        assert_rel(rp->amplitude[i * 6 + 2], rq->amplitude[i * 6 + 2], 1e-12, "amplitude");
    vibopt_harmonic_free(wp);
    vibopt_harmonic_free(wq);
    vibopt_system_free(sp);
    vibopt_system_free(sq);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

/* The loss angle column is interpolated as an angle (contract 10.1: each column linear in
 * frequency), not as its tangent. */
static void loss_angle_should_interpolate_as_an_angle(void **state)
{
    (void)state;
    double rows[6] = {10, 1.0, 10 * DEG, 30, 2.0, 40 * DEG};
    vo_dyn d = {.kind = VO_DYN_TABLE, .nrows = 2, .rows = rows, .angle = 1};
    double re, im;
    vo_dyn_g(&d, 20, &re, &im);
    assert_rel(re, 1.5, 1e-15, "storage ratio half way");
    assert_rel(atan2(im, re), 25 * DEG, 1e-14, "loss angle half way");
    vo_dyn_g(&d, 3, &re, &im);
    assert_rel(atan2(im, re), 10 * DEG, 1e-14, "held below");
    vo_dyn_g(&d, 300, &re, &im);
    assert_rel(re, 2.0, 1e-15, "held above");
}

/* ---- 10.2: amplitude lists ------------------------------------------------------------- */

static double re_const(double f, const void *arg)
{
    (void)f;
    return *(const double *)arg;
}

static const char *ampl_form = "{w: {amplitudes: [{amplitude: 0.1 mm, ratio: 1.05, "
                               "loss_factor: 0.04}, {amplitude: 1 mm, ratio: 1.6, "
                               "loss_factor: 0.3}]}}";

static void amplitude_list_should_interpolate_in_log_amplitude(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, "");
    const vo_dyn *d = &p->mounts[0].dyn[2];
    assert_int_equal(d->kind, VO_DYN_AMPL);
    assert_int_equal(d->nampl, 2);
    assert_rel(d->ampl[0], 1e-4, 1e-15, "first amplitude");
    assert_rel(d->ampl[1], 1e-3, 1e-15, "last amplitude");
    assert_true(d->a_modes == d->ampl[0] && d->a_shock == d->ampl[1]);
    assert_int_equal(p->mounts[0].dyn[0].kind, VO_DYN_NONE);
    double re, im;
    /* sqrt(0.1 mm * 1 mm) is half way in log(amplitude) */
    vo_dyn_g_amp(d, 30, sqrt(1e-4 * 1e-3), &re, &im);
    assert_rel(re, 0.5 * (1.05 + 1.6), 1e-14, "Re g half way");
    assert_rel(im, 0.5 * (1.05 * 0.04 + 1.6 * 0.3), 1e-14, "Im g half way");
    vo_dyn_g_amp(d, 30, 1e-4 * pow(10, 0.25), &re, &im);
    assert_rel(re, 1.05 + 0.25 * (1.6 - 1.05), 1e-14, "Re g a quarter of the way");
    vo_dyn_g_amp(d, 30, 1e-6, &re, &im);   /* the ends hold */
    assert_true(re == 1.05 && im == 1.05 * 0.04);
    vo_dyn_g_amp(d, 30, 1, &re, &im);
    assert_true(re == 1.6 && im == 1.6 * 0.3);
    vo_dyn_g(d, 30, &re, &im);   /* vo_dyn_g: at the modes' amplitude, the first entry */
    assert_true(re == 1.05);
    /* the copy owns its own amplitudes and entries */
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    const vo_dyn *e = &c->mounts[0].dyn[2];
    assert_ptr_not_equal(e->ampl, d->ampl);
    assert_ptr_not_equal(e->entry, d->entry);
    assert_true(e->nampl == 2 && e->ampl[1] == d->ampl[1] && e->entry[1].ratio == 1.6);
    vibopt_problem_free(c);
    vibopt_problem_free(p);
}

/* Modes use the first entry; dynamic_amplitude: {modes: A} picks another amplitude. */
static void modes_should_use_the_first_entry_or_the_chosen_amplitude(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, "");
    double want = 1.05;
    assert_rel(bounce_hz(p), bounce_fixed_point(re_const, &want), 1e-9, "first entry");
    vibopt_problem_free(p);
    p = load_sdof(ampl_form, "dynamic_amplitude: {modes: 0.31622776601683794 mm}\n");
    assert_rel(p->mounts[3].dyn[2].a_modes, 3.1622776601683794e-4, 1e-15, "a_modes");
    want = 0.5 * (1.05 + 1.6);
    assert_rel(bounce_hz(p), bounce_fixed_point(re_const, &want), 1e-9, "chosen amplitude");
    vibopt_problem_free(p);
}

/* dynamic_amplitude reaches the catalogue parts' amplitude lists too: a mount the optimiser
 * gives such a part takes the chosen amplitudes, not the part's first and last entries. */
static void chosen_amplitudes_should_reach_the_catalogue_parts(void **state)
{
    (void)state;
    char tail[1024];
    snprintf(tail, sizeof tail,
             "dynamic_amplitude: {modes: 0.3 mm, shock: 0.5 mm}\n"
             "design:\n"
             "  variables: [{name: s, mounts: [m1], param: stiffness.scale, min: 0.5, max: 2}]\n"
             "  catalogue:\n"
             "    - {part: P1, stiffness: [100 N/mm, 100 N/mm, 250 N/mm], dynamic: %s}\n"
             "  objective: {decoupling: 1}\n", ampl_form);
    vibopt_problem *p = load_sdof("{ratio: 1.1}", tail);
    const vo_dyn *d = &p->design.parts[0].dyn[2];
    assert_int_equal(d->kind, VO_DYN_AMPL);
    assert_rel(d->a_modes, 3e-4, 1e-15, "the part's modes amplitude");
    assert_rel(d->a_shock, 5e-4, 1e-15, "the part's shock amplitude");
    vo_mount m = p->mounts[0];
    vo_mount_take_part(&m, &p->design.parts[0]);
    assert_true(m.dyn[2].a_modes == d->a_modes && m.dyn[2].a_shock == d->a_shock);
    vibopt_problem_free(p);
}

/* Shocks take the last entry (dynamic_amplitude: {shock: A} another): the shock's mounts at
 * k Re g(f1, A) with c += Im g(f1, A) k / (2 pi f1). */
static void shock_rates_should_use_the_last_entry_or_the_chosen_amplitude(void **state)
{
    (void)state;
    const char *tails[2] = {"", "dynamic_amplitude: {shock: 0.1 mm}\n"};
    const double ratio[2] = {1.6, 1.05}, eta[2] = {0.3, 0.04};
    for (int t = 0; t < 2; t++) {
        vibopt_problem *p = load_sdof(ampl_form, tails[t]);
        vo_mount m[4];
        memcpy(m, p->mounts, sizeof m);
        const double f1 = 13.7;
        vo_dyn_shock_rates(m, 4, f1);
        for (int i = 0; i < 4; i++) {
            assert_rel(m[i].k[2], KW * ratio[t], 1e-15, "shock storage rate");
            assert_rel(m[i].c[2], ratio[t] * eta[t] * KW / (2 * M_PI * f1), 1e-14,
                       "shock viscous loss");
            assert_true(m[i].k[0] == 100e3 && m[i].c[0] == 300);
        }
        vibopt_problem_free(p);
    }
    /* and the whole shock analysis runs on them: the same peaks as a plain ratio 1.6 mount
     * whose loss is the last entry's, with f1 from the first entry's modes */
    const char *shock = "shocks:\n  - {name: bump, pulse: half-sine, peak: 5 g, duration: 10 ms, "
                        "direction: z}\n";
    vibopt_problem *p = load_sdof(ampl_form, shock);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_ALL), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    const vibopt_modes *mr = vibopt_analysis_modes(a);
    double first = 1.05, f1 = mr->freq_hz[0];
    assert_rel(mr->freq_hz[bounce_mode(mr)], bounce_fixed_point(re_const, &first), 1e-9,
               "bounce at the first entry");
    /* the SDOF under a half-sine base pulse at k' = 4 KW 1.6, c = 4 * 1.6 * 0.3 KW / 2 pi f1 */
    const vibopt_shock_result *sr = vibopt_shock_get(vibopt_analysis_shock(a), 0);
    assert_non_null(sr);
    double peak = sr->mounts[0].peak_deflection[2];
    /* the linear SDOF by a fine explicit integration here */
    double k = 4 * KW * 1.6, c = 4 * KW * 1.6 * 0.3 / (2 * M_PI * f1), x = 0, v = 0, best = 0;
    const double T = 0.01, A = 5 * 9.80665, dt = 1e-6;
    for (double tt = 0; tt < 0.5; tt += dt) {
        double ab = tt < T ? A * sin(M_PI * tt / T) : 0;
        /* relative coordinate: m x'' + c x' + k x = -m a_base */
        double acc = (-MASS * ab - c * v - k * x) / MASS;
        v += acc * dt;
        x += v * dt;
        if (fabs(x) > best)
            best = fabs(x);
    }
    assert_rel(peak, best, 2e-3, "shock peak deflection against an SDOF integration");
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* ---- the fixed point's iteration on maps written here ------------------------------- */

/* d_q(A) = c_q - s (A_q - 1e-4): a linear map whose slope -s makes the plain iteration
 * diverge for s > 1 (1.5: the error grows by 1.5 a step); the fixed point is
 * A_q = (c_q + s 1e-4) / (1 + s). */
typedef struct lin_map {
    double s, c[4], last[4];
    int calls;
} lin_map;

static vibopt_status lin_solve(void *ctx, const double *A, const double *lnA, double *d)
{
    (void)lnA;
    lin_map *m = ctx;
    m->calls++;
    memcpy(m->last, A, sizeof m->last);
    for (int q = 0; q < 4; q++)
        d[q] = m->c[q] - m->s * (A[q] - 1e-4);
    return VIBOPT_OK;
}

static void fixed_point_should_converge_where_the_plain_iteration_diverges(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, "");
    vo_hampl *h = vo_hampl_create(p);
    assert_non_null(h);
    assert_int_equal(vo_hampl_count(h), 4);
    assert_int_equal(vo_hampl_axis(h, 1), 3 * 1 + 2);
    char msg[512] = "";
    lin_map m = {1.5, {2e-4, 1.5e-4, 2.5e-4, 1.8e-4}, {0}, 0};
    assert_int_equal(vo_hampl_solve(h, p, "h", 10, lin_solve, &m, msg, sizeof msg), VIBOPT_OK);
    /* the last call's amplitudes are the answer: their map agrees with them to 1e-8 */
    const double A[4] = {(2e-4 + 1.5e-4) / 2.5, (1.5e-4 + 1.5e-4) / 2.5,
                         (2.5e-4 + 1.5e-4) / 2.5, (1.8e-4 + 1.5e-4) / 2.5};
    assert_true(m.calls <= 12);   /* plain, then secant steps in log A */
    assert_int_equal(vo_hampl_iterations(h), m.calls);
    for (int q = 0; q < 4; q++)
        assert_rel(m.last[q], A[q], 1e-8, "the last solve at the root");
    /* too few solves: the numerical failure names harmonic, frequency, mount and axis */
    vo_hampl_set_maxit(h, 2);
    m.calls = 0;
    assert_int_equal(vo_hampl_solve(h, p, "idle", 25.5, lin_solve, &m, msg, sizeof msg),
                     VIBOPT_ENUMERIC);
    assert_int_equal(m.calls, 2);
    if (!strstr(msg, "the amplitude-dependent rates of harmonic idle do not converge at 25.5 Hz: "
                     "mount m"))
        fail_msg("message: %s", msg);
    assert_non_null(strstr(msg, ", axis w: its rate taken at"));
    assert_non_null(strstr(msg, "after 2 solves"));
    vo_hampl_free(h);
    vibopt_problem_free(p);
}

/* lin_solve with its Jacobian, d log d_q / d log A_q = -s A_q / d_q (diagonal), a
 * singular solve on demand, and the first call's amplitudes */
typedef struct lin_next {
    lin_map m;
    int fail;   /* call number fail (1 the first) is VIBOPT_ESINGULAR; 0 none */
    double first[4];
} lin_next;

static vibopt_status lin_next_solve(void *ctx, const double *A, const double *lnA, double *d)
{
    lin_next *c = ctx;
    if (c->m.calls == 0)
        memcpy(c->first, A, sizeof c->first);
    if (c->fail && c->m.calls + 1 == c->fail) {
        c->m.calls++;
        return VIBOPT_ESINGULAR;
    }
    return lin_solve(&c->m, A, lnA, d);
}

static void lin_next_jac(void *ctx, const size_t *S, size_t m, const double *lnA, double *J)
{
    const lin_next *c = ctx;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++) {
            size_t q = S[i];
            double A = exp(lnA[q]), d = c->m.c[q] - c->m.s * (A - 1e-4);
            J[i * m + j] = i == j ? -c->m.s * A / d : 0;
        }
}

/* Newton from the first entries on the linear map: every point starts at the first
 * entries' amplitudes (0.1 mm), whatever came before, and reaches its root to 1e-8 in fewer
 * solves than the plain iteration; a point solved again takes the same solves; a singular
 * solve at a Newton iterate's rates falls back to the plain iteration (more solves, the
 * same root); Newton off is the plain iteration itself. */
static void newton_should_start_at_the_first_entries_and_fall_back_when_singular(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, "");
    vo_hampl *h = vo_hampl_create(p);
    assert_non_null(h);
    char msg[512] = "";
    lin_next c = {{1.5, {2e-4, 1.5e-4, 2.5e-4, 1.8e-4}, {0}, 0}, 0, {0}};
    int calls[6], plain[6];
    for (int k = 0; k < 6; k++) {
        for (int q = 0; q < 4; q++)   /* the next grid point: the map moves a little */
            c.m.c[q] *= k == 3 ? 1 / 1.01 : 1.01;   /* the fourth point is the second again */
        for (int on = 0; on < 2; on++) {
            vo_hampl_set_newton(h, on);
            c.fail = on && k == 4 ? 2 : 0;   /* the first Newton step's solve */
            c.m.calls = 0;
            assert_int_equal(vo_hampl_solve_newton(h, p, "h", 10 + k, lin_next_solve,
                                                   lin_next_jac, NULL, &c, msg, sizeof msg),
                             VIBOPT_OK);
            (on ? calls : plain)[k] = c.m.calls;
            assert_int_equal(vo_hampl_iterations(h), c.m.calls);
            for (int q = 0; q < 4; q++) {
                assert_rel(c.first[q], 1e-4, 1e-15, "from the first entries");
                assert_rel(c.m.last[q], (c.m.c[q] + 1.5e-4) / 2.5, 1e-8,
                           "the last solve at the root");
            }
        }
    }
    for (int k = 0; k < 6; k++)
        if (k != 4 && !(calls[k] <= 6 && calls[k] < plain[k]))
            fail_msg("point %d: %d solves by Newton, %d by the plain iteration", k, calls[k],
                     plain[k]);
    assert_int_equal(calls[3], calls[1]);   /* nothing kept from the points before */
    assert_int_equal(calls[4], 2 + plain[4]);   /* singular: the plain iteration after */
    size_t solves, points;
    vo_hampl_totals(h, &solves, &points);
    assert_int_equal(points, 12);
    vo_hampl_free(h);
    vibopt_problem_free(p);
}

/* ---- the amplitude fixed point of a harmonic response -------------------------------- */

/* the two entries' g of the SDOF's amplitude list at 0.1 mm and 1 mm: ampl_form's unless a
 * test sets others (and puts these back) */
static double complex ampl_g0 = 1.05 * (1 + 0.04 * I), ampl_g1 = 1.6 * (1 + 0.3 * I);

/* the list's g at amplitude A, written here: Re and Im of the two constant entries linear
 * in log(A) between 0.1 mm and 1 mm, held outside */
static double complex ampl_g(double A)
{
    double t = log(A / 1e-4) / log(10.0);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return ampl_g0 + t * (ampl_g1 - ampl_g0);
}

/* the SDOF's response amplitude at f for the rates at amplitude A, minus A */
static double sdof_residual(double f, double F, double A)
{
    double om = 2 * M_PI * f;
    return F / cabs(4 * KW * ampl_g(A) - om * om * MASS) - A;
}

/* every root of sdof_residual on (1e-7, 1) m by a log scan and bisection; their count */
static size_t sdof_roots(double f, double F, double *roots, size_t max)
{
    size_t n = 0;
    double a = 1e-7, ha = sdof_residual(f, F, a);
    for (int k = 1; k <= 3000; k++) {
        double b = 1e-7 * pow(1e7, k / 3000.0), hb = sdof_residual(f, F, b);
        if ((ha > 0) != (hb > 0) && n < max) {
            double lo = a, hi = b;
            for (int it = 0; it < 200; it++) {
                double mid = sqrt(lo * hi);
                if ((sdof_residual(f, F, mid) > 0) == (ha > 0))
                    lo = mid;
                else
                    hi = mid;
            }
            roots[n++] = sqrt(lo * hi);
        }
        a = b;
        ha = hb;
    }
    return n;
}

static const char *ampl_tail =
    "harmonics:\n"
    "  - {name: h, body: e, force: [0, 0, 250 N], range: [2 Hz, 60 Hz], points: 300}\n";

/* Every grid point's w amplitude against the scalar fixed point of the SDOF written here:
 * |d| = F / |4 k g(f, |d|) - w^2 m|, the rate at the amplitude it gives. */
static void harmonic_should_sit_at_the_scalar_amplitude_fixed_point(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, ampl_tail);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    size_t spanned = 0;
    double lo = INFINITY, hi = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], A = r->deflection[(i * 4 + 0) * 3 + 2];
        double roots[8];
        size_t nr = sdof_roots(f, 250, roots, 8);
        assert_true(nr >= 1);
        /* the response is a root of the scalar equation (the one, where it is unique) */
        size_t best = 0;
        for (size_t k = 1; k < nr; k++)
            if (fabs(roots[k] - A) < fabs(roots[best] - A))
                best = k;
        assert_rel(A, roots[best], 1e-7, "the SDOF's amplitude fixed point");
        for (size_t mnt = 1; mnt < 4; mnt++)
            assert_rel(r->deflection[(i * 4 + mnt) * 3 + 2], A, 1e-9, "every mount alike");
        /* and the force is the rate at that amplitude times it */
        assert_rel(r->force[(i * 4 + 0) * 3 + 2], cabs(KW * ampl_g(A)) * A, 1e-7, "w force");
        spanned += A > 1.2e-4 && A < 0.8e-3;
        lo = fmin(lo, A);
        hi = fmax(hi, A);
    }
    /* the sweep does reach between the entries, where the rate moves with the amplitude */
    assert_true(spanned > 20);
    assert_true(lo < 1e-4 && hi > 1e-4);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* The objective's harmonic terms take the same fixed point: the peak transmissibility
 * without stored results is the stored sweep's. */
static void objective_terms_should_use_the_same_fixed_point(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, ampl_tail);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    double best = 0;
    for (size_t i = 0; i < r->npoints; i++)
        best = fmax(best, r->total_transmissibility[i]);
    double peak, fpk;
    assert_int_equal(vo_harmonic_peak_transmissibility(w, p, s, 0, &peak, &fpk), VIBOPT_OK);
    assert_rel(peak, best, 1e-14, "peak transmissibility");
    assert_rel(peak, r->peak_transmissibility, 1e-14, "the result's peak");
    size_t counts[3];
    vo_harmonic_lane_counts(w, counts);
    assert_true(counts[1] == 0 && counts[2] == 0);   /* every point alone */
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* One workspace run on problems whose amplitude lists differ from those it was made from
 * (the optimiser's catalogue stage gives mounts parts with other lists, or with lists where
 * the mounts had none) answers as a workspace made from each: every point at its own fixed
 * point, each mount's w deflection the same. */
static void harmonic_should_follow_the_amplitude_lists_of_the_problem_it_runs_on(void **state)
{
    (void)state;
    const char *forms[4] = {"{w: {ratio: 1.05, loss_factor: 0.04}}", ampl_form,
                            "{w: {amplitudes: [{amplitude: 0.05 mm, ratio: 1.0, "
                            "loss_factor: 0.02}, {amplitude: 0.2 mm, ratio: 1.2, "
                            "loss_factor: 0.1}, {amplitude: 2 mm, ratio: 1.9, "
                            "loss_factor: 0.45}]}}",
                            "{w: {ratio: 1.05, loss_factor: 0.04}}"};
    vibopt_problem *p0 = load_sdof(forms[0], ampl_tail);
    vibopt_system *s0 = vibopt_system_create(p0);
    vibopt_harmonic *w = vibopt_harmonic_create(p0);   /* made without amplitude axes */
    assert_non_null(w);
    for (int k = 1; k < 4; k++) {
        vibopt_problem *p = load_sdof(forms[k], ampl_tail);
        vibopt_system *s = vibopt_system_create(p);
        vibopt_harmonic *fresh = vibopt_harmonic_create(p);
        assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
        assert_int_equal(vibopt_harmonic_run(fresh, p, s, 0), VIBOPT_OK);
        assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
        const vibopt_harmonic_result *a = vibopt_harmonic_get(w, 0);
        const vibopt_harmonic_result *b = vibopt_harmonic_get(fresh, 0);
        assert_int_equal(a->npoints, b->npoints);
        for (size_t i = 0; i < a->npoints; i++)
            assert_rel(a->deflection[(i * 4 + 0) * 3 + 2], b->deflection[(i * 4 + 0) * 3 + 2],
                       1e-12, "w deflection as a workspace made from the problem");
        vibopt_harmonic_free(fresh);
        vibopt_system_free(s);
        vibopt_problem_free(p);
    }
    vibopt_harmonic_free(w);
    vibopt_system_free(s0);
    vibopt_problem_free(p0);
}

/* The SDOF with every mount on an attachment (kb along w): each amplitude axis' rate is the
 * series pair's, zm zb / (zm + zb), zm = KW g(A) at the pair's |d| (the mount's deflection
 * across the pair, as everywhere). An amplitude list whose two entries are equal answers as
 * its constant form; a real one sits at the scalar fixed point |F / (4 z(A) - w^2 m)| = A
 * (bisection here); isolation_db is 20 log10 |1 + kb / zm(A)| at that A. */
static void harmonic_should_put_an_amplitude_axis_in_series_with_its_attachment(void **state)
{
    (void)state;
    const double kb = 400e3;
    const char *att = "attachment: {stiffness: [1000 N/mm, 1000 N/mm, 400 N/mm]}";
    char forms[2][512], tail[256];
    snprintf(forms[0], sizeof forms[0], "{w: {ratio: 1.05, loss_factor: 0.04}}, %s", att);
    snprintf(forms[1], sizeof forms[1], "{w: {amplitudes: [{amplitude: 0.1 mm, ratio: 1.05, "
             "loss_factor: 0.04}, {amplitude: 1 mm, ratio: 1.05, loss_factor: 0.04}]}}, %s", att);
    snprintf(tail, sizeof tail, "%s", ampl_tail);
    vibopt_harmonic_result const *res[2];
    vibopt_problem *p[3];
    vibopt_system *s[3];
    vibopt_harmonic *w[3];
    for (int k = 0; k < 2; k++) {
        p[k] = load_sdof(forms[k], tail);
        s[k] = vibopt_system_create(p[k]);
        w[k] = vibopt_harmonic_create(p[k]);
        assert_int_equal(vibopt_system_run(s[k], p[k]), VIBOPT_OK);
        assert_int_equal(vibopt_harmonic_run(w[k], p[k], s[k], 0), VIBOPT_OK);
        res[k] = vibopt_harmonic_get(w[k], 0);
    }
    assert_int_equal(res[0]->npoints, res[1]->npoints);
    for (size_t i = 0; i < res[0]->npoints; i++) {
        assert_rel(res[1]->deflection[(i * 4 + 0) * 3 + 2], res[0]->deflection[(i * 4 + 0) * 3 + 2],
                   1e-12, "equal entries: the constant form's deflection");
        assert_rel(res[1]->isolation_db[(i * 4 + 0) * 3 + 2],
                   res[0]->isolation_db[(i * 4 + 0) * 3 + 2], 1e-12, "and its isolation_db");
    }
    /* a real list: the scalar fixed point of the pair, its rate at the mount's own share of
     * the pair's deflection (the rubber's amplitude) */
    char form[512];
    snprintf(form, sizeof form, "%s, %s", ampl_form, att);
    p[2] = load_sdof(form, tail);
    s[2] = vibopt_system_create(p[2]);
    w[2] = vibopt_harmonic_create(p[2]);
    assert_int_equal(vibopt_system_run(s[2], p[2]), VIBOPT_OK);
    assert_int_equal(vibopt_harmonic_run(w[2], p[2], s[2], 0), VIBOPT_OK);
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w[2], 0);
    size_t inside = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], om = 2 * M_PI * f, lo = log(1e-7), hi = log(1e-1);
        for (int it = 0; it < 200; it++) {   /* |d(A)| - A changes sign once here */
            double A = exp(0.5 * (lo + hi));
            double complex zm = KW * ampl_g(A), z = zm * kb / (zm + kb);
            if (250 / cabs(4 * z - om * om * MASS) * cabs(kb / (zm + kb)) > A)
                lo = 0.5 * (lo + hi);
            else
                hi = 0.5 * (lo + hi);
        }
        double A = exp(0.5 * (lo + hi));
        double complex zm = KW * ampl_g(A), z = zm * kb / (zm + kb);
        assert_rel(r->own_deflection[(i * 4 + 0) * 3 + 2], A, 1e-7, "the pair's fixed point");
        assert_rel(r->deflection[(i * 4 + 0) * 3 + 2], 250 / cabs(4 * z - om * om * MASS), 1e-7,
                   "the pair's deflection at it");
        assert_rel(r->isolation_db[(i * 4 + 0) * 3 + 2],
                   20 * log10(cabs(1 + kb / (KW * ampl_g(A)))), 1e-7, "isolation_db at A");
        inside += A > 1.1e-4 && A < 0.9e-3;
    }
    assert_true(inside > 10);   /* the rate does move with the amplitude there */
    size_t solves, points;   /* Newton's steps on the pair's exact Jacobian: a few a point */
    vo_harmonic_ampl_totals(w[2], &solves, &points);
    assert_true(solves < 6 * points);
    for (int k = 0; k < 3; k++) {
        vibopt_harmonic_free(w[k]);
        vibopt_system_free(s[k]);
        vibopt_problem_free(p[k]);
    }
}

/* Not converging: VIBOPT_ENUMERIC naming harmonic, frequency, mount and axis. */
static void harmonic_should_fail_naming_the_axis_that_does_not_converge(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(ampl_form, ampl_tail);
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vo_harmonic_set_ampl_maxit(w, 3);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_ENUMERIC);
    const char *msg = vibopt_harmonic_errmsg(w);
    if (!strstr(msg, "the amplitude-dependent rates of harmonic h do not converge at 2 Hz: mount "
                     "m1, axis w: its rate taken at"))
        fail_msg("message: %s", msg);
    assert_non_null(strstr(msg, "after 3 solves"));
    assert_int_equal(vibopt_harmonic_get(w, 0)->valid, 0);
    /* the default converges, in a few solves a point */
    vo_harmonic_set_ampl_maxit(w, VO_HAMPL_MAXIT);
    assert_int_equal(vibopt_harmonic_run(w, p, s, 0), VIBOPT_OK);
    assert_true(vo_harmonic_ampl_iterations(w) >= 1 && vo_harmonic_ampl_iterations(w) < 30);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* ampl_form's SDOF with rates that stiffen 2.5 times from 0.1 mm to 1 mm and 100 N: from
 * 22.2 Hz to 24.5 Hz (11 of the grid's points) the scalar equation has three roots (the
 * small-amplitude branch, the resonant one the hardening carries above its resonance, one
 * between). Every point's
 * answer is the fixed point reached from its first entries: the default's deflections are
 * the plain iteration's to 1e-7 at every point, each a root of the scalar equation. (A start
 * from the sweep's previous points, which the ascending sweep carries up the resonant
 * branch, lands on another there: 0.48 mm against 0.13 mm.) */
static void newton_should_take_the_fixed_point_from_the_first_entries_where_there_are_three(
    void **state)
{
    (void)state;
    static const char *form = "{w: {amplitudes: [{amplitude: 0.1 mm, ratio: 1.0, loss_factor: "
                              "0.05}, {amplitude: 1 mm, ratio: 2.5, loss_factor: 0.1}]}}";
    vibopt_problem *p = load_sdof(form, "harmonics:\n  - {name: h, body: e, force: [0, 0, "
                                        "100 N], range: [10 Hz, 40 Hz], points: 300}\n");
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w[2] = {vibopt_harmonic_create(p), vibopt_harmonic_create(p)};
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    vo_harmonic_set_ampl_newton(w[0], 0);
    for (int k = 0; k < 2; k++)
        if (vibopt_harmonic_run(w[k], p, s, 0) != VIBOPT_OK)
            fail_msg("%s", vibopt_harmonic_errmsg(w[k]));
    const vibopt_harmonic_result *a = vibopt_harmonic_get(w[0], 0);
    const vibopt_harmonic_result *b = vibopt_harmonic_get(w[1], 0);
    assert_int_equal(a->npoints, b->npoints);
    size_t three = 0;
    ampl_g0 = 1.0 * (1 + 0.05 * I);
    ampl_g1 = 2.5 * (1 + 0.1 * I);
    for (size_t i = 0; i < a->npoints; i++) {
        double f = a->freq_hz[i], A = b->deflection[(i * 4 + 0) * 3 + 2], roots[8];
        for (size_t mnt = 0; mnt < 4; mnt++) {
            double dn = b->deflection[(i * 4 + mnt) * 3 + 2];
            double dp = a->deflection[(i * 4 + mnt) * 3 + 2];
            if (!(fabs(dn - dp) <= 1e-7 * dp))
                fail_msg("%.6g Hz, mount %zu: %.17g by Newton against %.17g by the plain "
                         "iteration", f, mnt, dn, dp);
        }
        size_t nr = sdof_roots(f, 100, roots, 8), best = 0;
        assert_true(nr >= 1);
        for (size_t k = 1; k < nr; k++)
            if (fabs(roots[k] - A) < fabs(roots[best] - A))
                best = k;
        assert_rel(A, roots[best], 1e-7, "a root of the scalar equation");
        three += nr >= 3;
    }
    ampl_g0 = 1.05 * (1 + 0.04 * I);
    ampl_g1 = 1.6 * (1 + 0.3 * I);
    assert_true(three >= 8);   /* the case does hold three fixed points (11) */
    vibopt_harmonic_free(w[0]);
    vibopt_harmonic_free(w[1]);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* the strongly softening list of tests/cli/dynforms.sh (ratio 5 at 0.001 mm to 0.2 at
 * 10 mm), with a loss factor at the first entry, on the SDOF under 1000 N: |d| - A at f
 * for the rates at amplitude A (written here: Re and Im linear in log A, held outside) */
static const char *soft_form = "{w: {amplitudes: [{amplitude: 0.001 mm, ratio: 5, loss_factor: "
                               "0.05}, {amplitude: 10 mm, ratio: 0.2, loss_factor: 0.01}]}}";

static double soft_residual(double f, double A)
{
    double complex g0 = 5 * (1 + 0.05 * I), g1 = 0.2 * (1 + 0.01 * I);
    double t = log(A / 1e-6) / log(1e4), om = 2 * M_PI * f;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return 1000 / cabs(4 * KW * (g0 + t * (g1 - g0)) - om * om * MASS) - A;
}

/* every root of soft_residual on (1e-7, 1) m by a log scan and bisection; their count */
static size_t soft_roots(double f, double *roots, size_t max)
{
    size_t n = 0;
    double a = 1e-7, ha = soft_residual(f, a);
    for (int k = 1; k <= 6000; k++) {
        double b = 1e-7 * pow(1e7, k / 6000.0), hb = soft_residual(f, b);
        if ((ha > 0) != (hb > 0) && n < max) {
            double lo = a, hi = b;
            for (int it = 0; it < 200; it++) {
                double mid = sqrt(lo * hi);
                if ((soft_residual(f, mid) > 0) == (ha > 0))
                    lo = mid;
                else
                    hi = mid;
            }
            roots[n++] = sqrt(lo * hi);
        }
        a = b;
        ha = hb;
    }
    return n;
}

/* Where Newton from the first entries and the plain iteration both fail although the fixed
 * point exists (and is unique: the scalar equation has one root, the rates softened 25
 * times carry the response past the resonance to 6.86 mm at 11.71 Hz; both did fail there,
 * VIBOPT_ENUMERIC), the continuation in the load from zero reaches it: every point's w
 * deflection is the root (to 1e-7, the fixed point's own 1e-8 and the bisection's), every
 * mount alike, and the rate is that of its own amplitude (the force). The continuation is
 * the fallback only: it did run (more solves than Newton's 12 and the plain 100). */
static void continuation_should_reach_the_fixed_point_where_both_iterations_fail(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof(soft_form, "harmonics:\n  - {name: h, body: e, force: [0, 0, "
                                             "1000 N], range: [11.71 Hz, 12.71 Hz], points: "
                                             "11}\n");
    vibopt_system *s = vibopt_system_create(p);
    vibopt_harmonic *w = vibopt_harmonic_create(p);
    assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
    if (vibopt_harmonic_run(w, p, s, 0) != VIBOPT_OK)
        fail_msg("%s", vibopt_harmonic_errmsg(w));
    const vibopt_harmonic_result *r = vibopt_harmonic_get(w, 0);
    assert_int_equal(r->npoints, 11);
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], A = r->deflection[(i * 4 + 0) * 3 + 2], roots[8];
        size_t nr = soft_roots(f, roots, 8);
        if (nr != 1)
            fail_msg("%.6g Hz: %zu roots", f, nr);
        assert_rel(A, roots[0], 1e-7, "the SDOF's amplitude fixed point");
        assert_true(A > 5e-3);   /* softened past the resonance */
        for (size_t mnt = 1; mnt < 4; mnt++)
            assert_rel(r->deflection[(i * 4 + mnt) * 3 + 2], A, 1e-9, "every mount alike");
        double t = log(A / 1e-6) / log(1e4);
        double complex g = 5 * (1 + 0.05 * I) + t * (0.2 * (1 + 0.01 * I) - 5 * (1 + 0.05 * I));
        assert_rel(r->force[(i * 4 + 0) * 3 + 2], cabs(KW * g) * A, 1e-7, "w force");
    }
    size_t solves, points;
    vo_harmonic_ampl_totals(w, &solves, &points);
    assert_int_equal(points, 11);
    assert_true(solves > VO_HAMPL_MAXIT + 12);
    vibopt_harmonic_free(w);
    vibopt_system_free(s);
    vibopt_problem_free(p);
}

/* engine.problem (300 points, unbalance to 15 Hz) with every axis of every mount an
 * amplitude list that softens strongly across a resonance, read from the file with the
 * dynamic: line added after each mount's travel: */
static vibopt_problem *load_engine_with(const char *form)
{
    FILE *f = fopen("../problems/engine.problem", "r");
    assert_non_null(f);
    static char text[65536];
    size_t len = 0;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        len += (size_t)snprintf(text + len, sizeof text - len, "%s", line);
        if (strstr(line, "travel: [9, 9, 6]"))
            len += (size_t)snprintf(text + len, sizeof text - len, "    dynamic: %s\n", form);
        assert_true(len < sizeof text - 1024);
    }
    fclose(f);
    return load_text(text, len, "engine-ampl.problem");
}

/* Where the plain iteration diverges and a mixing that restarts at every growth stalls
 * (these two did, at 10.05 Hz the second): every point converges, each rate belonging to
 * its own |d| (the CSV's amplitude) to 1e-8 as the fixed point's check says. */
static void harmonic_should_converge_on_strongly_softening_rates(void **state)
{
    (void)state;
    static const char *forms[] = {
        "{amplitudes: [{amplitude: 0.01 mm, ratio: 3.0, loss_factor: 0.05}, {amplitude: 0.1 mm, "
        "ratio: 1.5, loss_factor: 0.2}, {amplitude: 1 mm, ratio: 0.6, loss_factor: 0.4}]}",
        "{amplitudes: [{amplitude: 0.05 mm, ratio: 1.05, loss_factor: 0.04}, {amplitude: 0.3 mm, "
        "hydro: {track_frequency: 8 Hz, track_damping: 0.1, notch_frequency: 5 Hz, "
        "high_frequency_ratio: 2.5}}, {amplitude: 2 mm, ratio: 2.5, loss_factor: 0.6}]}",
    };
    for (size_t c = 0; c < 2; c++) {
        vibopt_problem *p = load_engine_with(forms[c]);
        vibopt_system *s = vibopt_system_create(p);
        vibopt_harmonic *w = vibopt_harmonic_create(p);
        assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
        vibopt_status st = vibopt_harmonic_run(w, p, s, 0);
        if (st != VIBOPT_OK)
            fail_msg("form %zu: %s", c, vibopt_harmonic_errmsg(w));
        size_t solves, points;
        vo_harmonic_ampl_totals(w, &solves, &points);
        assert_int_equal(points, vibopt_harmonic_get(w, 0)->npoints);
        assert_true(solves < 20 * points);
        vibopt_harmonic_free(w);
        vibopt_system_free(s);
        vibopt_problem_free(p);
    }
}

/* three bodies (18 DOFs: the LAPACK path), mounts between bodies, every axis by amplitude */
static const char *three_fmt =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"
    "bodies:\n"
    "  - {name: e, mass: 250 kg, cog: [0, 0, 350], inertia: {Ixx: 14.5, Iyy: 22, Izz: 19.5}}\n"
    "  - {name: g, mass: 60 kg, cog: [0, 400, 300], inertia: {Ixx: 2, Iyy: 1.5, Izz: 2.5}}\n"
    "  - {name: s, mass: 40 kg, cog: [0, 0, 120], inertia: {Ixx: 3.2, Iyy: 1.6, Izz: 4.5}}\n"
    "mounts:\n"
    "  - {name: ga, body: g, to: e, position: [100, 380, 320], stiffness: [800, 600, 900], "
    "damping: [0.3, 0.3, 0.3], dynamic: %s}\n"
    "  - {name: gb, body: g, to: s, position: [0, 450, 200], stiffness: [300, 300, 400], "
    "damping: [0.3, 0.3, 0.3], dynamic: %s}\n"
    "  - {name: el, body: e, to: s, position: [150, 330, 420], stiffness: [180, 120, 260], "
    "damping: [0.25, 0.2, 0.4], dynamic: %s}\n"
    "  - {name: er, body: e, to: s, position: [150, -330, 420], stiffness: [180, 120, 260], "
    "damping: [0.25, 0.2, 0.4], dynamic: %s}\n"
    "  - {name: ex, body: e, to: s, position: [-280, 0, 180], stiffness: [600, 120, 120], "
    "damping: [0.5, 0.15, 0.15]}\n"
    "  - {name: s1, body: s, position: [400, 500, 100], stiffness: [900, 900, 1500], "
    "damping: [0.8, 0.8, 1.2]}\n"
    "  - {name: s2, body: s, position: [400, -500, 100], stiffness: [900, 900, 1500], "
    "damping: [0.8, 0.8, 1.2]}\n"
    "  - {name: s3, body: s, position: [-400, 500, 100], stiffness: [900, 900, 1500], "
    "damping: [0.8, 0.8, 1.2]}\n"
    "  - {name: s4, body: s, position: [-400, -500, 100], stiffness: [900, 900, 1500], "
    "damping: [0.8, 0.8, 1.2]}\n"
    "harmonics:\n"
    "  - {name: h, body: e, unbalance: 0.2533 kg*m, direction: z, range: [0.5 Hz, 15 Hz], "
    "points: 300}\n";

static vibopt_problem *load_three(const char *form)
{
    static char text[8192];
    snprintf(text, sizeof text, three_fmt, form, form, form, form);
    return load_text(text, strlen(text), "three.problem");
}

/* The default (each point's fixed point from its first entries by Newton's steps on exact
 * updates of one factorisation) lands on the fixed point the plain iteration from the first
 * entries finds, every mount axis' |d| within the fixed point's 1e-8 (to 1e-7 here: two
 * answers each within 1e-8 of the root), in fewer solves a point; the engine sweep with
 * every axis by amplitude, the strongly softening rates of the test above, and three bodies
 * with mounts between them (18 DOFs, the LAPACK path). */
static void newton_should_find_the_same_fixed_point_in_fewer_solves(void **state)
{
    (void)state;
    static const char *forms[] = {
        "{amplitudes: [{amplitude: 0.05 mm, ratio: 1.05, loss_factor: 0.04}, {amplitude: 1 mm, "
        "ratio: 1.3, loss_factor: 0.1}]}",
        "{amplitudes: [{amplitude: 0.01 mm, ratio: 3.0, loss_factor: 0.05}, {amplitude: 0.1 mm, "
        "ratio: 1.5, loss_factor: 0.2}, {amplitude: 1 mm, ratio: 0.6, loss_factor: 0.4}]}",
    };
    for (size_t c = 0; c < 3; c++) {
        vibopt_problem *p = c < 2 ? load_engine_with(forms[c]) : load_three(forms[0]);
        vibopt_system *s = vibopt_system_create(p);
        vibopt_harmonic *w[2] = {vibopt_harmonic_create(p), vibopt_harmonic_create(p)};
        assert_int_equal(vibopt_system_run(s, p), VIBOPT_OK);
        vo_harmonic_set_ampl_newton(w[0], 0);
        double spp[2];
        for (int k = 0; k < 2; k++) {
            if (vibopt_harmonic_run(w[k], p, s, 0) != VIBOPT_OK)
                fail_msg("form %zu: %s", c, vibopt_harmonic_errmsg(w[k]));
            size_t solves, points;
            vo_harmonic_ampl_totals(w[k], &solves, &points);
            spp[k] = (double)solves / (double)points;
        }
        const vibopt_harmonic_result *a = vibopt_harmonic_get(w[0], 0);
        const vibopt_harmonic_result *b = vibopt_harmonic_get(w[1], 0);
        assert_int_equal(a->npoints, b->npoints);
        for (size_t i = 0; i < a->npoints * p->nmounts * 3; i++) {
            double big = 0;
            for (size_t j = i - i % 3; j < i - i % 3 + 3; j++)
                big = fmax(big, a->deflection[j]);
            if (!(fabs(a->deflection[i] - b->deflection[i]) <= 1e-7 * big))
                fail_msg("form %zu, entry %zu: %.17g by Newton against %.17g by the plain "
                         "iteration", c, i, b->deflection[i], a->deflection[i]);
        }
        print_message("form %zu: %.2f solves a point by Newton, %.2f by the plain iteration\n",
                      c, spp[1], spp[0]);
        if (!(spp[1] < (c == 1 ? 0.9 : 0.8) * spp[0]))
            fail_msg("form %zu: %.2f solves a point by Newton, %.2f by the plain iteration", c,
                     spp[1], spp[0]);
        vibopt_harmonic_free(w[0]);
        vibopt_harmonic_free(w[1]);
        vibopt_system_free(s);
        vibopt_problem_free(p);
    }
}

/* ---- the reader ------------------------------------------------------------------------ */

static void reader_should_take_every_axis_storage_rate_per_axis(void **state)
{
    (void)state;
    /* one table for every axis: each axis' ratio is the storage rate over its own stiffness */
    vibopt_problem *p = load_sdof("{table: {columns: [frequency, storage_rate, loss_factor], "
                                  "rows: [[10 Hz, 500 N/mm, 0.1]]}}", "");
    const vo_mount *m = &p->mounts[1];
    assert_rel(m->dyn[0].rows[1], 5.0, 1e-15, "u: 500 / 100");
    assert_rel(m->dyn[2].rows[1], 2.0, 1e-15, "w: 500 / 250");
    assert_true(m->dyn[2].angle == 0 && m->dyn[2].rows[2] == 0.1);
    assert_ptr_not_equal(m->dyn[0].rows, m->dyn[1].rows);
    vibopt_problem_free(p);
    /* columns left out: the part-two columns */
    p = load_sdof("{table: {rows: [[10 Hz, 1.3, 0.1]]}}", "");
    assert_true(p->mounts[0].dyn[1].rows[1] == 1.3 && p->mounts[0].dyn[1].storage == 0);
    vibopt_problem_free(p);
}

/* The one-pole form's r > 3 warning holds inside an amplitude list too, once per entry
 * written (a list given to every axis is one). */
static void reader_should_warn_of_a_large_one_pole_ratio_in_an_entry(void **state)
{
    (void)state;
    vibopt_problem *p = load_sdof("{amplitudes: [{amplitude: 0.1 mm, ratio: 1.05}, "
                                  "{amplitude: 1 mm, hydro: {peak_frequency: 9 Hz, "
                                  "peak_loss_angle: 50 deg}}]}", "");
    assert_int_equal(vibopt_problem_warning_count(p), 4);   /* one per mount */
    const char *w = vibopt_problem_warning(p, 0);
    if (!strstr(w, "mounts[0].dynamic: the one-pole hydromount of every axis, amplitude entry "
                   "1 (peak loss angle 50 deg at 9 Hz) implies a high-frequency ratio r = 7.5"))
        fail_msg("warning: %s", w);
    vibopt_problem_free(p);
    p = load_sdof("{w: {amplitudes: [{amplitude: 0.1 mm, hydro: {peak_frequency: 9 Hz, "
                  "peak_loss_angle: 25 deg}}]}}", "");
    assert_int_equal(vibopt_problem_warning_count(p), 0);
    vibopt_problem_free(p);
}

/* The one-pole warning (contract 10.3) covers every form a mount may run on: an
 * attachment's, and a catalogue part's the optimiser may give a mount (once: a mount that
 * names the part is warned of it, the part then not again). */
static void reader_should_warn_of_a_large_one_pole_ratio_of_a_part_or_an_attachment(
    void **state)
{
    (void)state;
    static const char *text =
        "vibopt: 1\n"
        "units: {length: mm, stiffness: N/mm}\n"
        "bodies:\n"
        "  - {name: e, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}\n"
        "mounts:\n"
        "  - {name: m1, position: [200, 150, 0], stiffness: [100, 100, 250], attachment: "
        "{stiffness: [2000, 2000, 2000], dynamic: {w: {hydro: {peak_frequency: 11 Hz, "
        "peak_loss_angle: 45 deg}}}}}\n"
        "  - {name: m2, position: [200, -150, 0], stiffness: [100, 100, 250], part: P2}\n"
        "  - {name: m3, position: [-200, 150, 0], stiffness: [100, 100, 250]}\n"
        "  - {name: m4, position: [-200, -150, 0], stiffness: [100, 100, 250]}\n"
        "design:\n"
        "  variables: [{name: s, mounts: [m1], param: stiffness.scale, min: 0.5, max: 2}]\n"
        "  catalogue:\n"
        "    - {part: P1, stiffness: [100 N/mm, 100 N/mm, 250 N/mm], dynamic: {w: {hydro: "
        "{peak_frequency: 11 Hz, peak_loss_angle: 50 deg}}}}\n"
        "    - {part: P2, stiffness: [100 N/mm, 100 N/mm, 250 N/mm], dynamic: {w: {hydro: "
        "{peak_frequency: 12 Hz, peak_loss_angle: 55 deg}}}}\n"
        "  objective: {decoupling: 1}\n";
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "w.problem"),
                     VIBOPT_OK);
    const char *want[3] = {"mounts[0].attachment.dynamic: the one-pole hydromount of axis w "
                           "(peak loss angle 45 deg at 11 Hz) implies a high-frequency ratio "
                           "r = 5.8",
                           "mounts[1].dynamic: the one-pole hydromount of axis w (peak loss "
                           "angle 55 deg at 12 Hz) implies a high-frequency ratio r = 10",
                           "design.catalogue[0].dynamic: the one-pole hydromount of axis w "
                           "(peak loss angle 50 deg at 11 Hz) implies a high-frequency ratio "
                           "r = 7.5"};
    size_t n = vibopt_problem_warning_count(p);
    for (size_t i = 0; n != 3 && i < n; i++)
        print_message("warning %zu: %s\n", i, vibopt_problem_warning(p, i));
    assert_int_equal(n, 3);
    for (size_t i = 0; i < 3; i++)
        if (!strstr(vibopt_problem_warning(p, i), want[i]))
            fail_msg("warning %zu: %s", i, vibopt_problem_warning(p, i));
    vibopt_problem_free(p);
}

/* ---- 10.3: the inertia track's negative storage band ------------------------------------ */

/* The track form's storage ratio is negative over a band when the track damping is light;
 * the reader warns with the band and the least ratio, which must be where a fine scan of the
 * contract's g (track_g, written here) finds them, and is silent where the scan finds no
 * negative Re g. */
static void reader_should_warn_of_a_tracks_negative_storage_band(void **state)
{
    (void)state;
    static const double cases[][4] = {   /* ft, zeta, fn, r */
        {11, 0.05, 7, 2.2}, {8, 0.1, 5, 2.5}, {20, 0.02, 6, 4}, {11, 0.15, 7, 2.2},
        {11, 0.3, 7, 2.2}, {8, 0.2, 5, 2.5}, {10, 0.01, 5, 1}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double ft = cases[c][0], z = cases[c][1], fn = cases[c][2], r = cases[c][3];
        double lo = HUGE_VAL, hi = -HUGE_VAL, gmin = HUGE_VAL, fat = 0;
        for (long i = 1; i <= 3000000; i++) {   /* f to 3 ft in steps of 1e-6 ft */
            double f = 1e-6 * ft * (double)i, re = creal(track_g(ft, z, fn, r, f));
            if (re < 0) {
                lo = fmin(lo, f);
                hi = fmax(hi, f);
            }
            if (re < gmin) {
                gmin = re;
                fat = f;
            }
        }
        char form[256];
        snprintf(form, sizeof form, "{w: {hydro: {track_frequency: %g Hz, track_damping: %g, "
                 "notch_frequency: %g Hz, high_frequency_ratio: %g}}}", ft, z, fn, r);
        vibopt_problem *p = load_sdof(form, "");
        size_t n = vibopt_problem_warning_count(p);
        if (!(lo <= hi)) {   /* the scan found Re g >= 0 everywhere */
            if (n)
                fail_msg("case %zu: %s", c, vibopt_problem_warning(p, 0));
            vibopt_problem_free(p);
            continue;
        }
        assert_int_equal(n, 4);   /* one per mount */
        const char *w = vibopt_problem_warning(p, 0);
        char want[256];
        snprintf(want, sizeof want, "dyn.problem:6:107: mounts[0].dynamic: the inertia-track "
                 "hydromount of axis w (track_frequency %g Hz, track_damping %g, "
                 "high_frequency_ratio %g) has a negative storage rate from ", ft, z, r);
        const char *at = strstr(w, "negative storage rate from ");
        double band[2], g, f;
        if (!strstr(w, want) || !at ||
            sscanf(at, "negative storage rate from %lf Hz to %lf Hz, Re g down to %lf at %lf Hz",
                   &band[0], &band[1], &g, &f) != 4)
            fail_msg("case %zu: warning '%s' lacks '%s'", c, w, want);
        assert_rel(band[0], lo, 1e-3, "the band's lower edge");   /* printed to 4 digits */
        assert_rel(band[1], hi, 1e-3, "the band's upper edge");
        assert_rel(g, gmin, 1e-3, "the least storage ratio");
        assert_rel(f, fat, 1e-3, "its frequency");
        vibopt_problem_free(p);
    }
}

/* The track's warning covers every form a mount may run on, as the one-pole's: an
 * attachment's, an amplitude list's entry and a catalogue part's. */
static void reader_should_warn_of_a_tracks_negative_band_everywhere(void **state)
{
    (void)state;
    static const char *text =
        "vibopt: 1\n"
        "units: {length: mm, stiffness: N/mm}\n"
        "bodies:\n"
        "  - {name: e, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}\n"
        "mounts:\n"
        "  - {name: m1, position: [200, 150, 0], stiffness: [100, 100, 250], attachment: "
        "{stiffness: [2000, 2000, 2000], dynamic: {w: {hydro: {track_frequency: 11 Hz, "
        "track_damping: 0.05, notch_frequency: 7 Hz, high_frequency_ratio: 2.2}}}}}\n"
        "  - {name: m2, position: [200, -150, 0], stiffness: [100, 100, 250], dynamic: {w: "
        "{amplitudes: [{amplitude: 0.1 mm, ratio: 1.05}, {amplitude: 1 mm, hydro: "
        "{track_frequency: 8 Hz, track_damping: 0.1, notch_frequency: 5 Hz, "
        "high_frequency_ratio: 2.5}}]}}}\n"
        "  - {name: m3, position: [-200, 150, 0], stiffness: [100, 100, 250]}\n"
        "  - {name: m4, position: [-200, -150, 0], stiffness: [100, 100, 250]}\n"
        "design:\n"
        "  variables: [{name: s, mounts: [m1], param: stiffness.scale, min: 0.5, max: 2}]\n"
        "  catalogue:\n"
        "    - {part: P1, stiffness: [100 N/mm, 100 N/mm, 250 N/mm], dynamic: {hydro: "
        "{track_frequency: 20 Hz, track_damping: 0.02, notch_frequency: 6 Hz, "
        "high_frequency_ratio: 4}}}\n"
        "    - {part: P2, stiffness: [100 N/mm, 100 N/mm, 250 N/mm], dynamic: {hydro: "
        "{track_frequency: 20 Hz, track_damping: 0.3, notch_frequency: 6 Hz, "
        "high_frequency_ratio: 4}}}\n"
        "  objective: {decoupling: 1}\n";
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "w.problem"),
                     VIBOPT_OK);
    const char *want[3] = {
        "mounts[0].attachment.dynamic: the inertia-track hydromount of axis w (track_frequency "
        "11 Hz, track_damping 0.05, high_frequency_ratio 2.2) has a negative storage rate from "
        "7.486 Hz to 10.9 Hz, Re g down to -4.116 at 10.44 Hz",
        "mounts[1].dynamic: the inertia-track hydromount of axis w, amplitude entry 1 "
        "(track_frequency 8 Hz, track_damping 0.1, high_frequency_ratio 2.5) has a negative "
        "storage rate from ",
        "design.catalogue[0].dynamic: the inertia-track hydromount of every axis "
        "(track_frequency 20 Hz, track_damping 0.02, high_frequency_ratio 4) has a negative "
        "storage rate from "};
    size_t n = vibopt_problem_warning_count(p);
    for (size_t i = 0; n != 3 && i < n; i++)
        print_message("warning %zu: %s\n", i, vibopt_problem_warning(p, i));
    assert_int_equal(n, 3);
    for (size_t i = 0; i < 3; i++)
        if (!strstr(vibopt_problem_warning(p, i), want[i]))
            fail_msg("warning %zu: %s", i, vibopt_problem_warning(p, i));
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(track_should_follow_its_closed_form_from_1_to_r),
        cmocka_unit_test(track_sdof_response_should_match_a_scalar_complex_solve),
        cmocka_unit_test(storage_table_should_match_its_ratio_equivalent),
        cmocka_unit_test(loss_angle_should_interpolate_as_an_angle),
        cmocka_unit_test(amplitude_list_should_interpolate_in_log_amplitude),
        cmocka_unit_test(modes_should_use_the_first_entry_or_the_chosen_amplitude),
        cmocka_unit_test(chosen_amplitudes_should_reach_the_catalogue_parts),
        cmocka_unit_test(shock_rates_should_use_the_last_entry_or_the_chosen_amplitude),
        cmocka_unit_test(fixed_point_should_converge_where_the_plain_iteration_diverges),
        cmocka_unit_test(harmonic_should_sit_at_the_scalar_amplitude_fixed_point),
        cmocka_unit_test(objective_terms_should_use_the_same_fixed_point),
        cmocka_unit_test(harmonic_should_fail_naming_the_axis_that_does_not_converge),
        cmocka_unit_test(harmonic_should_follow_the_amplitude_lists_of_the_problem_it_runs_on),
        cmocka_unit_test(harmonic_should_put_an_amplitude_axis_in_series_with_its_attachment),
        cmocka_unit_test(harmonic_should_converge_on_strongly_softening_rates),
        cmocka_unit_test(newton_should_find_the_same_fixed_point_in_fewer_solves),
        cmocka_unit_test(newton_should_take_the_fixed_point_from_the_first_entries_where_there_are_three),
        cmocka_unit_test(newton_should_start_at_the_first_entries_and_fall_back_when_singular),
        cmocka_unit_test(continuation_should_reach_the_fixed_point_where_both_iterations_fail),
        cmocka_unit_test(reader_should_take_every_axis_storage_rate_per_axis),
        cmocka_unit_test(reader_should_warn_of_a_large_one_pole_ratio_in_an_entry),
        cmocka_unit_test(reader_should_warn_of_a_large_one_pole_ratio_of_a_part_or_an_attachment),
        cmocka_unit_test(reader_should_warn_of_a_tracks_negative_storage_band),
        cmocka_unit_test(reader_should_warn_of_a_tracks_negative_band_everywhere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
