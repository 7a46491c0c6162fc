/* test_spec.c: the mount as a supplier specifies it in the deliverables (contract 10.7): an
 * axis' k* against the closed forms, the idle firing and spec frequencies, the report's
 * per-axis texts and rate plot series, mounts.csv's new columns, and a catalogue part's
 * dynamic: taken with the part. */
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
#include "vibopt.h"
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/modal.h"
#include "vibopt/optimize.h"
#include "model/problem_impl.h"
#include "model/spec.h"
#include "output/csv.h"
#include "report/report_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define DEG (M_PI / 180)

/* Fontconfig and cairo keep process-wide caches that LeakSanitizer reports at exit. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

static void assert_rel(double got, double want, double rtol, const char *what)
{
    if (!(fabs(got - want) <= rtol * fabs(want)))
        fail_msg("%s: got %.15g, want %.15g (rtol %g)", what, got, want, rtol);
}

static vibopt_problem *load_text(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "spec.problem");
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

/* One-pole hydromount g(f) written out from f_peak and phi_max alone (contract 6.4):
 * tan(phi) = (r - 1) / (2 sqrt r) solved for r, fc = f_peak sqrt r. */
static void hydro_closed(double fp, double phi, double f, double *re, double *im)
{
    double t = tan(phi), s = t + sqrt(t * t + 1); /* sqrt r: s^2 - 2 t s - 1 = 0 */
    double r = s * s, x = f / (fp * s);
    *re = 1 + (r - 1) * x * x / (1 + x * x);
    *im = (r - 1) * x / (1 + x * x);
}

/* ---- an axis' complex rate -------------------------------------------------------------- */

static void axis_rate_should_match_the_closed_forms(void **state)
{
    (void)state;
    vo_mount m;
    memset(&m, 0, sizeof m);
    const double kt = 2.385e5;
    /* constant: |k*| = k_t ratio sqrt(1 + eta^2), angle atan(eta), at every f */
    m.dyn[0].kind = VO_DYN_CONST;
    m.dyn[0].ratio = 1.37;
    m.dyn[0].eta = 0.113;
    vo_dyn_hydro_set(&m.dyn[2], 11.3, 38.5 * DEG);
    m.dyn[2].kind = VO_DYN_HYDRO;
    m.eta = 0.0; /* a dynamic mount has no loss_factor: v is then real */
    const double f[] = {3.1, 11.3, 25, 100, 412.7};
    for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
        vo_axis_rate r;
        vo_axis_rate_at(&m, 0, kt, f[i], &r);
        assert_rel(r.storage, kt * 1.37, 1e-14, "constant storage");
        assert_rel(r.mag, kt * 1.37 * sqrt(1 + 0.113 * 0.113), 1e-14, "constant |k*|");
        assert_rel(r.angle, atan(0.113), 1e-14, "constant loss angle");
        vo_axis_rate_at(&m, 1, kt, f[i], &r);
        assert_rel(r.storage, kt, 1e-15, "no form: the tangent rate");
        assert_true(r.angle == 0);
        double gr, gi;
        hydro_closed(11.3, 38.5 * DEG, f[i], &gr, &gi);
        vo_axis_rate_at(&m, 2, kt, f[i], &r);
        assert_rel(r.storage, kt * gr, 1e-12, "hydro storage");
        assert_rel(r.mag, kt * hypot(gr, gi), 1e-12, "hydro |k*|");
        assert_rel(r.angle, atan2(gi, gr), 1e-12, "hydro loss angle");
    }
    /* the hydromount's loss angle peaks at f_peak with phi_max */
    vo_axis_rate r;
    vo_axis_rate_at(&m, 2, kt, 11.3, &r);
    assert_rel(r.angle, 38.5 * DEG, 1e-12, "phi_max at f_peak");
    /* a mount without dynamic: k (1 + i eta) */
    memset(&m, 0, sizeof m);
    m.eta = 0.085;
    vo_axis_rate_at(&m, 2, kt, 40, &r);
    assert_rel(r.storage, kt, 1e-15, "loss factor storage");
    assert_rel(r.angle, atan(0.085), 1e-14, "loss factor angle");
    /* no rate, no angle */
    vo_axis_rate_at(&m, 2, 0, 40, &r);
    assert_true(r.storage == 0 && isnan(r.angle));
}

/* ---- idle firing and spec frequencies --------------------------------------------------- */

static const char *block =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: block, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 3, Iyy: 12, Izz: 9}}\n"
    "mounts:\n"
    "  - {name: m1, position: [-250, -150, 0], damping: [80, 80, 80], %s}\n"
    "  - {name: m2, position: [250, -150, 0], damping: [80, 80, 80], %s}\n"
    "  - {name: m3, position: [-250, 150, 0], damping: [80, 80, 80], %s}\n"
    "  - {name: m4, position: [250, 150, 0], damping: [80, 80, 80], %s}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "harmonics:\n"
    "  - {name: sweep, body: block, force: [0, 0, 100 N], range: [4 Hz, 60 Hz], points: 9}\n"
    "%s";

#define K120 "stiffness: [120, 120, 150]"

/* The block on four mounts, each with the flow-mapping keys mount (stiffness included). */
static vibopt_problem *load_block(const char *mount, const char *tail)
{
    char text[8192];
    snprintf(text, sizeof text, block, mount, mount, mount, mount, tail);
    return load_text(text);
}

static void spec_frequencies_should_default_to_idle_firing_and_100_hz(void **state)
{
    (void)state;
    double fs[VO_SPEC_MAX], fi = -1;
    /* no engine: no idle firing frequency, 100 Hz alone */
    vibopt_problem *p = load_block(K120, "");
    assert_int_equal(vo_idle_firing_hz(p, &fi), 0);
    assert_true(fi == -1);
    assert_int_equal(vo_spec_frequencies(p, fs), 1);
    assert_true(fs[0] == 100);
    vibopt_problem_free(p);
    /* 6 cylinders, 4 strokes, idle 740-900 rpm: 3 x 740 / 60 = 37 Hz */
    p = load_block(K120, "engine: {body: block, cylinders: 6, idle: [740 rpm, 900 rpm]}\n");
    assert_int_equal(vo_idle_firing_hz(p, &fi), 1);
    assert_rel(fi, 37, 1e-14, "idle firing");
    assert_int_equal(vo_spec_frequencies(p, fs), 2);
    assert_rel(fs[0], 37, 1e-14, "default's first");
    assert_true(fs[1] == 100);
    vibopt_problem_free(p);
    /* an engine without idle speed has none either */
    p = load_block(K120, "engine: {body: block, cylinders: 4, cruise: [2000 rpm, 3000 rpm]}\n");
    assert_int_equal(vo_idle_firing_hz(p, &fi), 0);
    vibopt_problem_free(p);
    /* as written, in the file's units */
    p = load_block(K120, "spec_frequencies: [10 Hz, 1500 rpm, 100 Hz]\n");
    assert_int_equal(vo_spec_frequencies(p, fs), 3);
    assert_true(fs[0] == 10 && fs[1] == 25 && fs[2] == 100);
    vibopt_problem_free(p);
}

/* ---- the report's per-axis texts and the rate plot's numbers ---------------------------- */

static void report_texts_should_name_each_law_and_form_with_its_values(void **state)
{
    (void)state;
    vibopt_problem *p = load_block(K120, "");
    char buf[VO_DOC_CELL];
    vo_law L;
    memset(&L, 0, sizeof L);
    vo_rep_law_text(buf, sizeof buf, p, &L);
    assert_string_equal(buf, "linear");
    L.kind = VO_LAW_SNUBBER;
    L.gap_lo = -0.0042;
    L.gap_hi = 0.0065;
    L.rate = 1.9e6;
    vo_rep_law_text(buf, sizeof buf, p, &L);
    assert_string_equal(buf, "snubber: gaps -4.2 mm / 6.5 mm, rate 1900 N/mm");
    L.kind = VO_LAW_TABLE;
    L.npts = 5;
    vo_rep_law_text(buf, sizeof buf, p, &L);
    assert_string_equal(buf, "table, 5 knots (listed below)");
    vo_dyn d;
    memset(&d, 0, sizeof d);
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "none (static rate)");
    d.kind = VO_DYN_CONST;
    d.ratio = 1.3;
    d.eta = 0.1;
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "constant: ratio 1.3, loss factor 0.1");
    /* the derived values r and fc of the one-pole form */
    vo_dyn_hydro_set(&d, 11, 40 * DEG);
    d.kind = VO_DYN_HYDRO;
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "one-pole hydro: peak 11 Hz at 40 deg; r = 4.599, fc = 23.59 Hz");
    double rows[6] = {5, 1.15, 0.08, 50, 1.4, 0.12};
    d.kind = VO_DYN_TABLE;
    d.rows = rows;
    d.nrows = 2;
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "table, 2 rows 5-50 Hz (listed below)");
    /* the track model's derived values: b = 7 / 11 = 0.6364, rho = (1 - 2.2 b^2) / (1 - b^2)
     * = 0.10909 / 0.59504 = 0.1833 */
    memset(&d, 0, sizeof d);
    vo_dyn_track_set(&d, 11, 0.3, 7, 2.2);
    d.kind = VO_DYN_TRACK;
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "inertia-track hydro: track 11 Hz, damping 0.3, notch 7 Hz, "
                             "r = 2.2; b = 0.6364, rho = 0.1833");
    vo_dyn entry[2];
    double ampl[2] = {5e-5, 1e-3};
    memset(entry, 0, sizeof entry);
    memset(&d, 0, sizeof d);
    d.kind = VO_DYN_AMPL;
    d.nampl = 2;
    d.ampl = ampl;
    d.entry = entry;
    d.a_modes = ampl[0];
    d.a_shock = ampl[1];
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "by amplitude: 2 entries, 0.05 mm to 1 mm (modes at the first, "
                             "shocks at the last)");
    /* dynamic_amplitude's choice, by its value (whole, in a report cell) */
    d.a_modes = 3e-4;
    d.a_shock = 5e-4;
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "by amplitude: 2 entries, 0.05 mm to 1 mm (modes at 0.3 mm, "
                             "shocks at 0.5 mm)");
    /* a track with four-digit values keeps its rho whole in a cell */
    memset(&d, 0, sizeof d);
    vo_dyn_track_set(&d, 11.25, 0.325, 7.125, 2.225);
    vo_rep_dyn_text(buf, sizeof buf, p, &d);
    assert_string_equal(buf, "inertia-track hydro: track 11.25 Hz, damping 0.325, notch 7.125 Hz, "
                             "r = 2.225; b = 0.6333, rho = 0.1795");
    vibopt_problem_free(p);
}

static void rate_plot_series_should_match_the_closed_forms(void **state)
{
    (void)state;
    vibopt_problem *p = load_block(K120, "spec_frequencies: [10 Hz, 25 Hz, 100 Hz]\n");
    vo_mount m;
    memset(&m, 0, sizeof m);
    m.dyn[0].kind = VO_DYN_CONST;
    m.dyn[0].ratio = 1.3;
    m.dyn[0].eta = 0.1;
    vo_dyn_hydro_set(&m.dyn[2], 11, 40 * DEG);
    m.dyn[2].kind = VO_DYN_HYDRO;
    double flo, fhi;
    /* sweep 4-60 Hz, spec 10-100 Hz, hydro peak 11 Hz and fc 23.6 Hz, a factor 2 either
     * side: whole decades 1-1000 Hz */
    vo_dyn_window(p, &m.dyn[2], &flo, &fhi);
    assert_true(flo == 1 && fhi == 1000);
    enum { N = 61 };
    double f[N], k[N], ang[N];
    const double kt = 1.5e5;
    vo_dyn_series(&m, 0, kt, flo, fhi, N, f, k, ang);
    assert_true(f[0] == 1 && f[N - 1] == 1000);
    for (size_t i = 0; i < N; i++) {
        assert_rel(k[i], kt / 1000 * 1.3 * sqrt(1 + 0.01), 1e-14, "constant |k*| in N/mm");
        assert_rel(ang[i], atan(0.1) / DEG, 1e-13, "constant loss angle in deg");
    }
    vo_dyn_series(&m, 2, kt, flo, fhi, N, f, k, ang);
    for (size_t i = 0; i < N; i++) {
        double gr, gi;
        assert_rel(f[i], pow(10, 3.0 * (double)i / (N - 1)), 1e-13, "log-spaced frequency");
        hydro_closed(11, 40 * DEG, f[i], &gr, &gi);
        assert_rel(k[i], kt / 1000 * hypot(gr, gi), 1e-12, "hydro |k*| in N/mm");
        assert_rel(ang[i], atan2(gi, gr) / DEG, 1e-12, "hydro loss angle in deg");
    }
    vibopt_problem_free(p);
}

/* ---- mounts.csv ------------------------------------------------------------------------- */

/* Splits a CSV line in place into at most max cells. */
static size_t split(char *line, char **cell, size_t max)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *c = line; n < max;) {
        cell[n++] = c;
        char *e = strchr(c, ',');
        if (!e)
            break;
        *e = '\0';
        c = e + 1;
    }
    return n;
}

static size_t column(char **head, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(head[i], name))
            return i;
    fail_msg("mounts.csv has no column '%s'", name);
    return 0;
}

/* The mounts of a snubbered block with a hydromount on w, sitting at the weight's operating
 * point in its snubber (tangent 150 + 850 N/mm): storage rate and loss angle at each spec
 * frequency are k_t g(f) of the closed form, the travel sides and gaps as written. */
static void mounts_csv_should_give_the_rates_at_the_spec_frequencies(void **state)
{
    (void)state;
    vibopt_problem *p = load_block(
        K120 ", curves: {w: {snubber: {gap: [-0.4, 0.5], rate: 850}}}, travel: {w: [-6, 5]}, "
        "dynamic: {w: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 40 deg}}, "
        "u: {ratio: 1.3, loss_factor: 0.1}}",
        "operating_point: weight\nspec_frequencies: [10 Hz, 25 Hz, 100 Hz]\n");
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    vibopt_status st = vibopt_analysis_run(a, p);
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_analysis_errmsg(a));
    char dir[] = "/tmp/vibopt-spec-XXXXXX", err[VO_ERRMSG_MAX] = "", path[512];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(vo_csv_write_mounts(p, a, dir, err), VIBOPT_OK);
    snprintf(path, sizeof path, "%s/mounts.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char hline[8192], line[8192], *h[128], *c[128];
    assert_non_null(fgets(hline, sizeof hline, f));
    size_t nh = split(hline, h, 128);
    const double fs[3] = {10, 25, 100};
    const char *tag[3] = {"10Hz", "25Hz", "100Hz"};
    size_t rows = 0;
    while (fgets(line, sizeof line, f)) {
        assert_int_equal(split(line, c, 128), nh);
        vo_mount_spec sp;
        vo_mount_spec_get(p, a, rows, &sp);
        assert_rel(sp.kt[2], 1.0e6, 1e-9, "in the snubber");
        assert_rel(strtod(c[column(h, nh, "travel_neg_w [m]")], NULL), -0.006, 1e-12, "neg");
        assert_rel(strtod(c[column(h, nh, "travel_pos_w [m]")], NULL), 0.005, 1e-12, "pos");
        assert_string_equal(c[column(h, nh, "travel_neg_u [m]")], "");
        assert_rel(strtod(c[column(h, nh, "gap_neg_w [m]")], NULL), -0.0004, 1e-12, "gap neg");
        assert_rel(strtod(c[column(h, nh, "gap_pos_w [m]")], NULL), 0.0005, 1e-12, "gap pos");
        assert_string_equal(c[column(h, nh, "gap_pos_u [m]")], "");
        for (int i = 0; i < 3; i++) {
            char name[64];
            double gr, gi;
            hydro_closed(11, 40 * DEG, fs[i], &gr, &gi);
            snprintf(name, sizeof name, "storage_rate_w_%s [N/m]", tag[i]);
            assert_rel(strtod(c[column(h, nh, name)], NULL), 1.0e6 * gr, 1e-8, name);
            snprintf(name, sizeof name, "loss_angle_w_%s [rad]", tag[i]);
            assert_rel(strtod(c[column(h, nh, name)], NULL), atan2(gi, gr), 1e-8, name);
            snprintf(name, sizeof name, "storage_rate_u_%s [N/m]", tag[i]);
            assert_rel(strtod(c[column(h, nh, name)], NULL), 1.2e5 * 1.3, 1e-8, name);
            snprintf(name, sizeof name, "loss_angle_u_%s [rad]", tag[i]);
            assert_rel(strtod(c[column(h, nh, name)], NULL), atan(0.1), 1e-8, name);
            snprintf(name, sizeof name, "loss_angle_v_%s [rad]", tag[i]);
            assert_rel(strtod(c[column(h, nh, name)], NULL) + 1, 1, 1e-15, name);
        }
        rows++;
    }
    assert_int_equal(rows, 4);
    fclose(f);
    remove(path);
    rmdir(dir);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

/* ---- a catalogue part's dynamic: -------------------------------------------------------- */

static const char *part_design =
    "design:\n"
    "  variables:\n"
    "    - {name: s, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.5, max: 2}\n"
    "  catalogue:\n"
    "    - {part: HY-200, stiffness: [100, 100, 200], dynamic: {w: {hydro: {peak_frequency: "
    "11 Hz, peak_loss_angle: 40 deg}}, u: {ratio: 1.3, loss_factor: 0.1}}}\n"
    "  objective: {decoupling: {weight: 1}}\n"
    "  constraints: {frequency: {min: 2 Hz}}\n";

static const char *part_written =
    "stiffness: [100, 100, 200], dynamic: {w: {hydro: {peak_frequency: 11 Hz, "
    "peak_loss_angle: 40 deg}}, u: {ratio: 1.3, loss_factor: 0.1}}";

static void same_modes_and_sweep(const vibopt_analysis *a, const vibopt_analysis *b,
                                 double rtol)
{
    const vibopt_modes *ma = vibopt_analysis_modes(a), *mb = vibopt_analysis_modes(b);
    assert_int_equal(ma->n, mb->n);
    for (size_t r = 0; r < ma->n; r++)
        assert_rel(ma->freq_hz[r], mb->freq_hz[r], rtol, "mode");
    const vibopt_harmonic_result *ha = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    const vibopt_harmonic_result *hb = vibopt_harmonic_get(vibopt_analysis_harmonic(b), 0);
    assert_int_equal(ha->npoints, hb->npoints);
    for (size_t i = 0; i < ha->npoints; i++) {
        assert_rel(ha->freq_hz[i], hb->freq_hz[i], rtol, "grid point");
        assert_rel(ha->amplitude[i * ha->n + 2], hb->amplitude[i * hb->n + 2], 1e3 * rtol,
                   "bounce amplitude");
    }
}

/* The optimiser takes part HY-200 for every mount: its design's modes and sweep are those
 * of the same design written with the part's rates and dynamic forms, and the optimiser's
 * own frequency check saw the same lowest mode. */
static void catalogue_part_should_bring_its_dynamic_rates(void **state)
{
    (void)state;
    /* the mounts as written: a loss factor that the part's dynamic: replaces */
    vibopt_problem *p = load_block(K120 ", loss_factor: 0.2", part_design);
    vibopt_problem *q = load_block(part_written, "");
    vibopt_problem *plain = load_block("stiffness: [100, 100, 200]", "");
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
    const vibopt_optimize_result *r = vibopt_optimize_get(h);
    const vibopt_problem *d = vibopt_optimize_design(h);
    assert_true(r->has_catalogue);
    for (size_t m = 0; m < 4; m++) {
        assert_string_equal(d->mounts[m].part, "HY-200");
        assert_int_equal(d->mounts[m].dynamic, 1);
        assert_true(d->mounts[m].eta == 0);
        assert_int_equal(d->mounts[m].dyn[2].kind, VO_DYN_HYDRO);
        assert_int_equal(d->mounts[m].dyn[1].kind, VO_DYN_NONE);
    }
    vibopt_analysis *ad = vibopt_analysis_create(d), *aq = vibopt_analysis_create(q);
    vibopt_analysis *ap = vibopt_analysis_create(plain);
    assert_non_null(ad);
    assert_non_null(aq);
    assert_non_null(ap);
    assert_int_equal(vibopt_analysis_run(ad, d), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(aq, q), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(ap, plain), VIBOPT_OK);
    const vibopt_modes *md = vibopt_analysis_modes(ad), *mp = vibopt_analysis_modes(ap);
    assert_int_equal(md->dynamic, 1);
    same_modes_and_sweep(ad, aq, 1e-12);
    /* the optimiser's frequency check is on the same (dynamic) lowest mode */
    int seen = 0;
    for (size_t k = 0; k < r->final.nchecks; k++)
        if (!strcmp(r->final.checks[k].name, "frequency")) {
            assert_rel(r->final.checks[k].value, md->freq_hz[0], 1e-10, "checked mode");
            seen = 1;
        }
    assert_true(seen);
    /* and it is not the part's static rates: the dynamic forms moved the modes */
    assert_true(md->freq_hz[5] > 1.05 * mp->freq_hz[5]);
    vibopt_analysis_free(ad);
    vibopt_analysis_free(aq);
    vibopt_analysis_free(ap);
    vibopt_optimize_free(h);
    vibopt_problem_free(plain);
    vibopt_problem_free(q);
    vibopt_problem_free(p);
}

/* A mount naming the part as written takes its dynamic: too (unless it has its own or a
 * loss_factor), and the copy of a problem owns its parts' forms. */
static void mount_naming_a_dynamic_part_should_take_its_forms(void **state)
{
    (void)state;
    vibopt_problem *p = load_block("part: HY-200", part_design);
    vibopt_problem *q = load_block(part_written, "");
    for (size_t m = 0; m < 4; m++)
        assert_true(p->mounts[m].dynamic && p->mounts[m].dyn[2].kind == VO_DYN_HYDRO &&
                    p->mounts[m].dyn[2].fc == p->design.parts[0].dyn[2].fc);
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    vibopt_problem_free(p);
    vibopt_analysis *ac = vibopt_analysis_create(c), *aq = vibopt_analysis_create(q);
    assert_int_equal(vibopt_analysis_run(ac, c), VIBOPT_OK);
    assert_int_equal(vibopt_analysis_run(aq, q), VIBOPT_OK);
    same_modes_and_sweep(ac, aq, 1e-13);
    vibopt_analysis_free(ac);
    vibopt_analysis_free(aq);
    vibopt_problem_free(c);
    vibopt_problem_free(q);
    /* its own loss_factor wins */
    p = load_block("part: HY-200, loss_factor: 0.05", part_design);
    assert_true(!p->mounts[0].dynamic && p->mounts[0].eta == 0.05);
    vibopt_problem_free(p);
}

/* ---- a catalogue part's amplitude list in the optimiser ---------------------------------- */

/* Three mounts; m3 is moved and scaled, the catalogue has one part A that every mount takes. */
static const char ampl_cat[] =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"
    "bodies:\n"
    "  - {name: engine, mass: 200 kg, cog: [0, 0, 0], inertia: {Ixx: 40, Iyy: 70, Izz: 90}}\n"
    "mounts:\n"
    "  - {name: m1, body: engine, position: [250, 200, -50], stiffness: [150, 150, 300], %s}\n"
    "  - {name: m2, body: engine, position: [250, -200, -50], stiffness: [150, 150, 300], %s}\n"
    "  - {name: m3, body: engine, position: [-250, 0, -50], stiffness: [150, 150, 300], %s}\n"
    "harmonics:\n"
    "  - {name: h, body: engine, force: [0, 0, 1000 N], range: [5 Hz, 30 Hz], points: 6}\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k, mounts: [m3], param: stiffness.scale, min: 0.5, max: 3}\n"
    "    - {name: x, mounts: [m3], param: position.x, min: -300 mm, max: -200 mm}\n"
    "  catalogue:\n"
    "    - {part: A, stiffness: [150, 150, 300], dynamic: %s}\n"
    "  objective:\n"
    "    transmissibility: {harmonic: h}\n"
    "%s"
    "  optimizer: {max_evaluations: 80, starts: 0}\n"
    "%s";

#define AMPL2 "{w: {amplitudes: [{amplitude: 0.001 mm, ratio: 1, loss_factor: 0.1}, " \
              "{amplitude: 0.01 mm, ratio: 5, loss_factor: 0.1}]}}"
#define AMPL4 "{w: {amplitudes: [{amplitude: 0.001 mm, ratio: 1, loss_factor: 0.1}, " \
              "{amplitude: 0.01 mm, ratio: 5, loss_factor: 0.1}, " \
              "{amplitude: 0.1 mm, ratio: 6, loss_factor: 0.1}, " \
              "{amplitude: 1 mm, ratio: 7, loss_factor: 0.1}]}}"

/* The optimiser's harmonic responses were planned for the amplitude lists of the mounts as
 * written: a part that brought one was swept at its first entry (no fixed point), a part
 * that replaced one left the old list's rates in place, a longer list wrote past the plan;
 * and dynamic_amplitude.modes did not reach a part's list (its modes, so the natural
 * frequencies on the sweep's grid, were at the first entry). The optimum's objective must
 * be the one its design has when read back. */
static void catalogue_amplitude_lists_should_be_swept_as_the_design_has_them(void **state)
{
    (void)state;
    static const char *const cases[][4] = {
        {"loss_factor: 0.1", AMPL2, "", ""},             /* the part brings the list */
        {"dynamic: " AMPL2, "{ratio: 1.2, loss_factor: 0.1}", "", ""},  /* it drops it */
        {"dynamic: " AMPL2, AMPL4, "", ""},              /* the part's is longer */
        {"loss_factor: 0.1", AMPL2, "    frequency_placement: {weight: 1, avoid: [[1 Hz, 30 Hz]]}\n",
         "dynamic_amplitude: {modes: 0.005 mm}\n"},     /* the modes at 0.005 mm */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char text[4096];
        snprintf(text, sizeof text, ampl_cat, cases[c][0], cases[c][0], cases[c][0],
                 cases[c][1], cases[c][2], cases[c][3]);
        vibopt_problem *p = load_text(text);
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        assert_non_null(h);
        vibopt_status st = vibopt_optimize_run(h);
        assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
        const vibopt_optimize_result *r = vibopt_optimize_get(h);
        assert_true(r->has_catalogue);
        char *t = vibopt_problem_text(vibopt_optimize_design(h));
        assert_non_null(t);
        vibopt_problem *q = load_text(t);
        vibopt_free(t);
        vibopt_objective *o = vibopt_objective_create(q);
        assert_non_null(o);
        assert_int_equal(vibopt_objective_run(o, vibopt_objective_initial(o)), VIBOPT_OK);
        char what[64];
        snprintf(what, sizeof what, "case %zu: the optimum's objective", c + 1);
        assert_rel(r->final.objective, vibopt_objective_get(o)->objective, 1e-12, what);
        vibopt_objective_free(o);
        vibopt_problem_free(q);
        vibopt_optimize_free(h);
        vibopt_problem_free(p);
    }
}

/* A copy of a problem owns its catalogue parts' attachment forms too: a part's attachment
 * with a dynamic table (and one with an amplitude-free track) read, copied, the original
 * freed, the copy analysed and freed (the copy shared the tables: a double free). */
static void a_copy_should_own_its_parts_attachment_forms(void **state)
{
    (void)state;
    static const char text[] =
        "vibopt: 1\n"
        "units: {length: mm, stiffness: N/mm}\n"
        "bodies:\n"
        "  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 12, Izz: 14}}\n"
        "mounts:\n"
        "  - {name: m1, position: [200, 150, 0], part: BR}\n"
        "  - {name: m2, position: [200, -150, 0], part: BR}\n"
        "  - {name: m3, position: [-200, 150, 0], part: BR}\n"
        "  - {name: m4, position: [-200, -150, 0], part: BR}\n"
        "harmonics:\n"
        "  - {name: h, body: b, force: [0, 0, 100 N], range: [2 Hz, 40 Hz], points: 5}\n"
        "design:\n"
        "  variables:\n"
        "    - {name: k, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.5, max: 2}\n"
        "  catalogue:\n"
        "    - part: BR\n"
        "      stiffness: [50, 50, 100]\n"
        "      attachment:\n"
        "        stiffness: [1000, 1000, 2000]\n"
        "        dynamic: {table: [[5 Hz, 1.1, 0.05], [50 Hz, 1.3, 0.1]]}\n"
        "  objective: {decoupling: {weight: 1}}\n";
    vibopt_problem *p = load_text(text);
    assert_int_equal(p->design.parts[0].att.dyn[2].kind, VO_DYN_TABLE);
    vibopt_problem *c = vibopt_problem_copy(p);
    assert_non_null(c);
    assert_true(c->design.parts[0].att.dyn[2].rows != p->design.parts[0].att.dyn[2].rows);
    vibopt_problem_free(p);
    vibopt_analysis *a = vibopt_analysis_create(c);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, c), VIBOPT_OK);
    vibopt_analysis_free(a);
    vibopt_optimizer *h = vibopt_optimize_create(c, NULL);   /* the catalogue stage reads them */
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_set_max_evaluations(h, 30), VIBOPT_OK);
    vibopt_status st = vibopt_optimize_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    vibopt_optimize_free(h);
    vibopt_problem_free(c);
}

/* contract 10.3: --check warns of a one-pole form whose implied r exceeds 3 (printing r);
 * it did so on the mounts' own forms only, never on an attachment's or on a catalogue part
 * the optimiser may give a mount. A part a mount names is warned of through the mount. */
static void one_pole_warning_should_reach_attachments_and_parts(void **state)
{
    (void)state;
    char text[4096];
    snprintf(text, sizeof text, ampl_cat,
             "loss_factor: 0.1, attachment: {stiffness: [1000, 1000, 1000], dynamic: {w: "
             "{hydro: {peak_frequency: 11 Hz, peak_loss_angle: 45 deg}}}}",
             "loss_factor: 0.1", "loss_factor: 0.1",
             "{hydro: {peak_frequency: 11 Hz, peak_loss_angle: 40 deg}}, attachment: "
             "{stiffness: [2000, 2000, 2000], dynamic: {hydro: {peak_frequency: 9 Hz, "
             "peak_loss_angle: 50 deg}}}", "", "");
    vibopt_problem *p = load_text(text);
    static const char *const want[] = {
        "mounts[0].attachment.dynamic: the one-pole hydromount of axis w (peak loss angle "
        "45 deg at 11 Hz) implies a high-frequency ratio r = 5.8",
        "design.catalogue[0].dynamic: the one-pole hydromount of every axis (peak loss angle "
        "40 deg at 11 Hz) implies a high-frequency ratio r = 4.6",
        "design.catalogue[0].attachment.dynamic: the one-pole hydromount of every axis (peak "
        "loss angle 50 deg at 9 Hz) implies a high-frequency ratio r = 7.5"};
    assert_int_equal(vibopt_problem_warning_count(p), 3);
    for (size_t i = 0; i < 3; i++)
        if (!strstr(vibopt_problem_warning(p, i), want[i]))
            fail_msg("warning %zu: %s", i, vibopt_problem_warning(p, i));
    vibopt_problem_free(p);
    /* named by a mount: warned of there, once */
    snprintf(text, sizeof text, ampl_cat, "part: A", "loss_factor: 0.1", "loss_factor: 0.1",
             "{hydro: {peak_frequency: 11 Hz, peak_loss_angle: 40 deg}}", "", "");
    p = load_text(text);
    assert_int_equal(vibopt_problem_warning_count(p), 1);
    assert_non_null(strstr(vibopt_problem_warning(p, 0), "mounts[0].dynamic: the one-pole"));
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(axis_rate_should_match_the_closed_forms),
        cmocka_unit_test(spec_frequencies_should_default_to_idle_firing_and_100_hz),
        cmocka_unit_test(report_texts_should_name_each_law_and_form_with_its_values),
        cmocka_unit_test(rate_plot_series_should_match_the_closed_forms),
        cmocka_unit_test(mounts_csv_should_give_the_rates_at_the_spec_frequencies),
        cmocka_unit_test(catalogue_part_should_bring_its_dynamic_rates),
        cmocka_unit_test(mount_naming_a_dynamic_part_should_take_its_forms),
        cmocka_unit_test(catalogue_amplitude_lists_should_be_swept_as_the_design_has_them),
        cmocka_unit_test(a_copy_should_own_its_parts_attachment_forms),
        cmocka_unit_test(one_pole_warning_should_reach_attachments_and_parts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
