/* test_sensitivity.c: the sensitivity table (contract 12.1) against central differences of
 * the analysis made here independently (other steps, the objective's own design moves), on
 * engine.problem (its 8 design variables) and a small hand model without a design (every
 * mount rate and coordinate, an order sweep, the TRA). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/analysis.h"
#include "vibopt/harmonic.h"
#include "vibopt/modal.h"
#include "vibopt/sensitivity.h"
#include "vibopt/static.h"
#include "vibopt/tra.h"
#include "design/objective_impl.h"
#include "model/problem_impl.h"

/* A metric of the analysis a of q by its name (the contract's rules, written out again). */
static double metric_by_name(const vibopt_analysis *a, const vibopt_problem *q, const char *nm)
{
    const vibopt_modes *m = vibopt_analysis_modes(a);
    size_t r;
    char what[64], load[64];
    if (sscanf(nm, "mode%zu.%63s", &r, what) == 2)
        return strcmp(what, "frequency_hz") == 0 ? m->freq_hz[r - 1] : m->decoupling[r - 1];
    if (strcmp(nm, "tra.roll_mode_angle") == 0)
        return vibopt_analysis_tra(a)->roll_mode_angle;
    for (size_t l = 0; l < q->nloads; l++) {
        snprintf(load, sizeof load, "static.%s.", q->loads[l].name);
        if (strncmp(nm, load, strlen(load)) != 0)
            continue;
        const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), l);
        int trav = strstr(nm, "travel") != NULL;
        double v = 0;
        for (size_t j = 0; j < q->nmounts; j++)
            for (int ax = 0; ax < 3; ax++)
                v = fmax(v, trav ? fabs(c->mounts[j].travel_used[ax])
                                 : ax == 0 ? vo_mount_deflection(c, j) : 0);
        return v;
    }
    for (size_t h = 0; h < q->nharmonics; h++) {
        snprintf(load, sizeof load, "order.%s.max_mount_force", q->harmonics[h].name);
        if (strcmp(nm, load) != 0)
            continue;
        const vibopt_harmonic_result *hr = vibopt_harmonic_get(vibopt_analysis_harmonic(a), h);
        double f = 0;
        for (size_t j = 0; j < hr->nmounts; j++)
            for (int ax = 0; ax < 3; ax++)
                f = fmax(f, hr->mounts[j].peak_force[ax]);
        return f;
    }
    fail_msg("unknown metric %s", nm);
    return NAN;
}

/* Entry (i, j) agrees with the reference: 1e-5 relative, or within 1e-6 of elasticity
 * (entries that are differencing noise around zero, e.g. a symmetric layout's couplings). */
static void check_entry(const vibopt_sensitivity_result *r, size_t i, size_t j, double ref)
{
    double d = r->derivative[i * r->nparams + j];
    double floor = 1e-6 * fabs(r->metric_value[i] / (r->param_value[j] ? r->param_value[j] : 1));
    double tol = 1e-5 * fmax(fabs(d), fabs(ref)) + floor;
    if (!(fabs(d - ref) <= tol))
        fail_msg("d %s / d %s = %.10g, central difference %.10g (tolerance %.3g)",
                 r->metrics[i], r->params[j], d, ref, tol);
    double e = r->elasticity[i * r->nparams + j];
    if (r->metric_value[i] == 0)
        assert_true(isnan(e));
    else
        assert_true(fabs(e - r->param_value[j] / r->metric_value[i] * d) <= 1e-12 * fabs(e) + 1e-300);
}

/* Sets the parameter under test to a value (the view analysed below follows). */
typedef void (*set_fn)(void *ctx, double value);

/* The metrics of the analysis a of v with the parameter at value into out. */
static void metrics_at(set_fn set, void *ctx, double value, vibopt_analysis *a,
                       const vibopt_problem *v, const vibopt_sensitivity_result *r, double *out)
{
    set(ctx, value);
    if (vibopt_analysis_run(a, v) != VIBOPT_OK)
        fail_msg("%s", vibopt_analysis_errmsg(a));
    for (size_t i = 0; i < r->nmetrics; i++)
        out[i] = metric_by_name(a, v, r->metrics[i]);
}

/* The reference: central differences with steps h and h/2, Richardson-extrapolated
 * ((4 D(h/2) - D(h)) / 3, error O(h^4)), so that close modes (whose eigenvalues and
 * vectors curve strongly) do not spoil the check; then every entry of column j checked. */
static void check_column(set_fn set, void *ctx, double x, double h, vibopt_analysis *a,
                         const vibopt_problem *v, const vibopt_sensitivity_result *r, size_t j)
{
    size_t n = r->nmetrics;
    double *m = malloc(4 * n * sizeof *m);
    assert_non_null(m);
    metrics_at(set, ctx, x + h, a, v, r, m);
    metrics_at(set, ctx, x - h, a, v, r, m + n);
    metrics_at(set, ctx, x + h / 2, a, v, r, m + 2 * n);
    metrics_at(set, ctx, x - h / 2, a, v, r, m + 3 * n);
    set(ctx, x);
    for (size_t i = 0; i < n; i++) {
        double d1 = (m[i] - m[n + i]) / (2 * h), d2 = (m[2 * n + i] - m[3 * n + i]) / h;
        check_entry(r, i, j, (4 * d2 - d1) / 3);
    }
    free(m);
}

static void set_slot(void *ctx, double value) { *(double *)ctx = value; }

typedef struct design_ctx {
    vibopt_objective *o;
    double *x;
    size_t j;
} design_ctx;

static void set_design(void *ctx, double value)
{
    design_ctx *c = ctx;
    c->x[c->j] = value;
    vo_objective_apply(c->o, c->x);
}

static const char hand[] =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: block, mass: 120 kg, cog: [10, 5, 30],\n"
    "     inertia: {Ixx: 6, Iyy: 9, Izz: 11, Ixy: 0.3, Ixz: 0, Iyz: 0}}\n"
    "mounts:\n"
    "  - {name: front-left, body: block, position: [200, 150, -50], stiffness: [120, 140, 260],\n"
    "     damping: [0.2, 0.2, 0.4], travel: [8, 8, 6]}\n"
    "  - {name: front-right, body: block, position: [210, -140, -45], stiffness: [130, 110, 280],\n"
    "     damping: [0.2, 0.2, 0.4], travel: [8, 8, 6]}\n"
    "  - {name: rear, body: block, position: [-240, 10, -20], orientation: [0, 20 deg, 0],\n"
    "     stiffness: [90, 160, 310], damping: [0.2, 0.2, 0.4], travel: [8, 8, 6],\n"
    "     rotational_stiffness: [40, 30, 20]}\n"
    "links:\n"
    "  - name: rod\n"
    "    from: {body: block, position: [300, 0, 50]}\n"
    "    to: {body: ground, position: [450, 20, 40]}\n"
    "    mass: 1 kg\n"
    "    bushings:\n"
    "      from: {stiffness: [500, 40, 40], damping: [0.1, 0.1, 0.1], rotational_stiffness: [10, 3, 3]}\n"
    "      to: {stiffness: [700, 50, 50], damping: [0.1, 0.1, 0.1], rotational_stiffness: [10, 3, 3]}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "harmonics:\n"
    "  - {name: free-2nd, body: block, order: 2, speed: [600 rpm, 3000 rpm], points: 40,\n"
    "     unbalance: 0.005 kg*m, direction: z}\n"
    "engine: {body: block, cylinders: 4, strokes: 4, crank_axis: x, idle: [750 rpm, 850 rpm],\n"
    "         orders: [firing]}\n"
    "sensitivity: {}\n";

static vibopt_problem *load_text(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "hand.problem");
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

/* hand with the link's end e (0 from, 1 to) at coordinate ax moved by dx mm (written as a
 * file would write it), loaded. */
static const char *const rod_end[2] = {"position: [300, 0, 50]", "position: [450, 20, 40]"};

static vibopt_problem *load_moved_end(int e, int ax, double dx)
{
    static const double at[2][3] = {{300, 0, 50}, {450, 20, 40}};
    static char text[sizeof hand + 128];
    const char *where = strstr(hand, rod_end[e]);
    assert_non_null(where);
    double x[3];
    memcpy(x, at[e], sizeof x);
    x[ax] += dx;
    snprintf(text, sizeof text, "%.*sposition: [%.17g, %.17g, %.17g]%s", (int)(where - hand),
             hand, x[0], x[1], x[2], where + strlen(rod_end[e]));
    return load_text(text);
}

/* The metrics of hand with the link's end moved, analysed afresh (the reader places the
 * link: its body's COG, axis and inertia follow the end), into out. */
static void metrics_moved(int e, int ax, double dx, const vibopt_sensitivity_result *r,
                          double *out)
{
    vibopt_problem *q = load_moved_end(e, ax, dx);
    vibopt_analysis *a = vibopt_analysis_create(q);
    assert_non_null(a);
    if (vibopt_analysis_run(a, q) != VIBOPT_OK)
        fail_msg("%s", vibopt_analysis_errmsg(a));
    for (size_t i = 0; i < r->nmetrics; i++)
        out[i] = metric_by_name(a, q, r->metrics[i]);
    vibopt_analysis_free(a);
    vibopt_problem_free(q);
}

/* Column j, a coordinate of a link's bushing, against the files with the link's end moved
 * by +-h, +-h/2 mm (Richardson-extrapolated as check_column). */
static void check_link_end(const vibopt_sensitivity_result *r, size_t j, int e, int ax)
{
    size_t n = r->nmetrics;
    double h = 0.05, *m = malloc(4 * n * sizeof *m);
    assert_non_null(m);
    metrics_moved(e, ax, h, r, m);
    metrics_moved(e, ax, -h, r, m + n);
    metrics_moved(e, ax, h / 2, r, m + 2 * n);
    metrics_moved(e, ax, -h / 2, r, m + 3 * n);
    for (size_t i = 0; i < n; i++) {
        double d1 = (m[i] - m[n + i]) / (2e-3 * h), d2 = (m[2 * n + i] - m[3 * n + i]) / (1e-3 * h);
        check_entry(r, i, j, (4 * d2 - d1) / 3);
    }
    free(m);
}

static void sensitivity_should_match_central_differences_without_design(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(hand);
    assert_int_equal(p->sensitivity, 1);
    vibopt_sensitivity *s = vibopt_sensitivity_create(p, NULL);
    assert_non_null(s);
    if (vibopt_sensitivity_run(s) != VIBOPT_OK)
        fail_msg("%s", vibopt_sensitivity_errmsg(s));
    const vibopt_sensitivity_result *r = vibopt_sensitivity_get(s);
    assert_int_equal(r->nparams, 30);
    assert_string_equal(r->params[0], "mounts[front-left].stiffness.u");
    assert_string_equal(r->params[5], "mounts[front-left].position.z");
    assert_string_equal(r->params[14], "mounts[rear].stiffness.w");
    assert_string_equal(r->param_labels[14], "rear w rate");
    assert_string_equal(r->params[29], "mounts[rod.to].position.z");
    /* 12 modes x 2 (the block and the rod), weight x 2, the TRA, the order sweep */
    assert_int_equal(r->nmetrics, 28);
    assert_string_equal(r->metrics[0], "mode1.frequency_hz");
    assert_string_equal(r->metrics[25], "static.weight.max_travel_used");
    assert_string_equal(r->metrics[26], "tra.roll_mode_angle");
    assert_string_equal(r->metrics[27], "order.free-2nd.max_mount_force");
    size_t nan_free = 0;
    vibopt_problem *v = vo_problem_view(p);
    vibopt_analysis *a = vibopt_analysis_create(v);
    for (size_t j = 0; j < r->nparams; j++) {
        size_t mt = j / 6, sl = j % 6;
        double *f = sl < 3 ? &v->mounts[mt].k[sl] : &v->mounts[mt].pos[sl - 3];
        double x = *f, h = sl < 3 ? 1e-5 * x : 1e-5 * fmax(fabs(x), 0.1);
        /* a bushing's coordinate is its link's end: the file with that end moved (the rod's
         * body, axis and inertia follow), not the bushing moved alone */
        if (v->mounts[mt].link_end && sl >= 3)
            check_link_end(r, j, v->mounts[mt].link_end - 1, (int)sl - 3);
        else
            check_column(set_slot, f, x, h, a, v, r, j);
        for (size_t i = 0; i < r->nmetrics; i++)
            nan_free += isfinite(r->elasticity[i * r->nparams + j]) != 0;
    }
    assert_int_equal(nan_free, r->nmetrics * r->nparams);
    /* the linear model's frequencies and decouplings came from the eigen-sensitivities (the
     * near-degenerate rod modes 7/8 and 9/10 included), its statics from dq = -K^-1 dK q,
     * the TRA angle and the sweep's force from differences */
    for (size_t i = 0; i < 26; i++)
        for (size_t j = 0; j < r->nparams; j++)
            assert_int_equal(r->analytic[i * r->nparams + j],
                             !(v->mounts[j / 6].link_end && j % 6 >= 3));
    assert_int_equal(r->analytic[26 * r->nparams], 0);
    assert_int_equal(r->analytic[27 * r->nparams], 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(v);
    vibopt_sensitivity_free(s);
    vibopt_problem_free(p);
}

/* Every entry of path's table (its design variables) against central differences of the
 * analysis with steps of 1e-4 of each variable's range, the design moved by the objective. */
static void check_design_file(const char *path, size_t nvars)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    vibopt_sensitivity *s = vibopt_sensitivity_create(p, NULL);
    assert_non_null(s);
    if (vibopt_sensitivity_run(s) != VIBOPT_OK)
        fail_msg("%s", vibopt_sensitivity_errmsg(s));
    const vibopt_sensitivity_result *r = vibopt_sensitivity_get(s);
    assert_int_equal(r->nparams, nvars);
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    const vibopt_problem *v = vibopt_objective_design(o);
    vibopt_analysis *a = vibopt_analysis_create(v);
    double *x = malloc(nvars * sizeof *x);
    assert_true(a && x);
    memcpy(x, vibopt_objective_initial(o), nvars * sizeof *x);
    design_ctx c = {o, x, 0};
    for (size_t j = 0; j < nvars; j++) {
        c.j = j;
        check_column(set_design, &c, x[j], 1e-4 * (p->design.vars[j].max - p->design.vars[j].min),
                     a, v, r, j);
    }
    free(x);
    vibopt_analysis_free(a);
    vibopt_objective_free(o);
    vibopt_sensitivity_free(s);
    vibopt_problem_free(p);
}

static void sensitivity_should_match_central_differences_of_the_design_variables(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "../problems/engine.problem"), VIBOPT_OK);
    vibopt_sensitivity *s = vibopt_sensitivity_create(p, NULL);
    assert_int_equal(vibopt_sensitivity_run(s), VIBOPT_OK);
    const vibopt_sensitivity_result *r = vibopt_sensitivity_get(s);
    assert_string_equal(r->params[0], "front-x");
    assert_string_equal(r->params[7], "rear-stiffness");
    assert_int_equal(r->nmetrics, 6 * 2 + 2 + 1);
    vibopt_sensitivity_free(s);
    vibopt_problem_free(p);
    check_design_file("../problems/engine.problem", 8);
}

/* Curves, dynamic rates, an operating point and order sweeps: the differences of the
 * analysis the outputs report. */
static void sensitivity_should_match_central_differences_on_a_nonlinear_model(void **state)
{
    (void)state;
    /* fwd-pendulum before its modes moved to idle in Drive (and its rod became a link): at
     * idle-drive the transmission mount sits 0.04 mm from a snubber gap, where the metrics
     * have a kink and no central difference is a reference; at the weight every axis is
     * clear of its knots by more than the differences' steps */
    check_design_file("../tests/problems/fwd-pendulum-mount.problem", 3);
}

/* An attachment's dynamic form (contract 10.6) makes the modes frequency-consistent on the
 * series pair's storage rates, which the assembled static K does not hold: no entry may then
 * come from the eigen-sensitivity (a ratio of 1.004 put it 1e-3 off the differences, inside
 * the guard that keeps a grossly wrong one out). */
static const char attached[] =
    "vibopt: 1\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: b, mass: 100 kg, cog: [10, 5, 30],\n"
    "     inertia: {Ixx: 6, Iyy: 9, Izz: 11, Ixy: 0.3, Ixz: 0, Iyz: 0}}\n"
    "mounts:\n"
    "  - {name: m1, position: [200, 150, -50], stiffness: [120, 140, 260],\n"
    "     attachment: {stiffness: [900, 700, 1100], dynamic: {ratio: 1.004, loss_factor: 0}}}\n"
    "  - {name: m2, position: [210, -140, -45], stiffness: [130, 110, 280]}\n"
    "  - {name: m3, position: [-240, 10, -20], orientation: [0, 20 deg, 0],\n"
    "     stiffness: [90, 160, 310]}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "sensitivity: {}\n";

static void sensitivity_should_match_central_differences_with_a_dynamic_attachment(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(attached);
    vibopt_sensitivity *s = vibopt_sensitivity_create(p, NULL);
    assert_non_null(s);
    if (vibopt_sensitivity_run(s) != VIBOPT_OK)
        fail_msg("%s", vibopt_sensitivity_errmsg(s));
    const vibopt_sensitivity_result *r = vibopt_sensitivity_get(s);
    assert_int_equal(r->nparams, 18);
    vibopt_problem *v = vo_problem_view(p);
    vibopt_analysis *a = vibopt_analysis_create(v);
    for (size_t j = 0; j < r->nparams; j++) {
        size_t mt = j / 6, sl = j % 6;
        double *f = sl < 3 ? &v->mounts[mt].k[sl] : &v->mounts[mt].pos[sl - 3];
        double x = *f, h = sl < 3 ? 1e-5 * x : 1e-5 * fmax(fabs(x), 0.1);
        check_column(set_slot, f, x, h, a, v, r, j);
    }
    for (size_t e = 0; e < r->nmetrics * r->nparams; e++)
        assert_int_equal(r->analytic[e], 0);
    vibopt_analysis_free(a);
    vibopt_problem_free(v);
    vibopt_sensitivity_free(s);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sensitivity_should_match_central_differences_without_design),
        cmocka_unit_test(sensitivity_should_match_central_differences_of_the_design_variables),
        cmocka_unit_test(sensitivity_should_match_central_differences_on_a_nonlinear_model),
        cmocka_unit_test(sensitivity_should_match_central_differences_with_a_dynamic_attachment),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
