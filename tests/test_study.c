/* test_study.c: trade studies: overrides at the YAML level, three variants and a five-point
 * Pareto sweep, resume, interruption, and override errors at FILE:LINE:COLUMN. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>
#include "vibopt.h"
#include "vibopt/study.h"
#include "vibopt/optimize.h"
#include "vibopt/analysis.h"
#include "vibopt/static.h"
#include "vibopt/shock.h"
#include "study/study_impl.h"

#define PROBLEM "problems/study-engine.problem"

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

static int exists(const char *dir, const char *file)
{
    char path[600];
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", dir, file);
    return stat(path, &sb) == 0 && sb.st_size > 0;
}

static size_t lines(const char *dir, const char *file)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "r");
    size_t n = 0;
    int c;
    while (f && (c = fgetc(f)) != EOF)
        n += c == '\n';
    if (f)
        fclose(f);
    return n;
}

static void rm_rf(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static vibopt_problem *load(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

typedef struct watch {
    size_t calls, finished, skipped, count;
    size_t stop_after;              /* set the stop flag once this many items finished */
    volatile sig_atomic_t stop;
} watch;

static void on_progress(void *user, const vibopt_study_progress *p)
{
    watch *w = user;
    w->calls++;
    w->count = p->count;
    if (p->finished) {
        w->finished++;
        w->skipped += (size_t)p->skipped;
        if (w->stop_after && w->finished >= w->stop_after)
            w->stop = 1;
    }
}

static vibopt_status run(const vibopt_problem *p, const char *dir, int resume, watch *w,
                         vibopt_study **out)
{
    /* plots only in the first full run: they cost time and are tested in test_report */
    vibopt_study_cfg cfg = {dir, "vibopt --study", resume, resume || w->stop_after, on_progress,
                            w, &w->stop, 0, NULL};
    vibopt_study *s = vibopt_study_create(p, &cfg);
    assert_non_null(s);
    vibopt_status st = vibopt_study_run(s);
    *out = s;
    return st;
}

/* Fails on a front with an infeasible, duplicate or dominated point, or out of x order. */
static void assert_front(const vibopt_study_result *r)
{
    for (size_t i = 0; i < r->npoints; i++) {
        const vibopt_study_point *a = &r->points[i];
        assert_true(a->feasible && a->status == VIBOPT_OK);
        if (i > 0)
            assert_true(r->points[i - 1].x <= a->x);
        for (size_t j = 0; j < r->npoints; j++) {
            const vibopt_study_point *b = &r->points[j];
            if (j == i)
                continue;
            int same = fabs(a->x - b->x) <= 1e-9 * fmax(fabs(a->x), fabs(b->x)) &&
                       fabs(a->y - b->y) <= 1e-9 * fmax(fabs(a->y), fabs(b->y));
            if (same)
                fail_msg("points %zu and %zu are duplicates", a->index, b->index);
            if (b->x <= a->x && b->y <= a->y)
                fail_msg("point %zu is dominated by point %zu", a->index, b->index);
        }
    }
    if (r->npoints > 1)
        assert_true(r->pareto_status == VIBOPT_PARETO_FRONT ||
                    r->pareto_status == VIBOPT_PARETO_FLAT);
}

static void study_should_run_three_variants_and_a_five_point_pareto_sweep(void **state)
{
    (void)state;
    char dir[256];
    snprintf(dir, sizeof dir, "/tmp/vibopt-test-study-%ld", (long)getpid());
    vibopt_problem *p = load(PROBLEM);
    assert_true(vibopt_problem_has_study(p));
    watch w = {0};
    vibopt_study *s;
    vibopt_status st = run(p, dir, 0, &w, &s);
    if (st != VIBOPT_OK)
        fail_msg("study: %s", vibopt_study_errmsg(s));
    const vibopt_study_result *r = vibopt_study_get(s);
    assert_int_equal(r->nvariants, 3);
    assert_string_equal(r->variants[0].name, "baseline");
    assert_string_equal(r->variants[2].name, "hard-shock");
    for (size_t i = 0; i < 3; i++) {
        assert_true(r->variants[i].optimised);
        assert_true(r->variants[i].objective_final <= r->variants[i].objective_initial + 1e-12);
        char rep[300];
        snprintf(rep, sizeof rep, "variants/%s/results.json", r->variants[i].name);
        assert_true(exists(dir, r->variants[i].report));
        assert_true(exists(dir, rep));
    }
    /* the overrides reached the variants: a 10 g shock uses more travel than 6 g */
    assert_true(r->variants[2].shock_utilisation > 1.4 * r->variants[0].shock_utilisation);
    assert_int_equal(r->pareto_counts.swept, 5);
    assert_int_equal(r->npoints, r->pareto_counts.kept);
    assert_int_equal(r->pareto_counts.kept + r->pareto_counts.infeasible +
                     r->pareto_counts.duplicates + r->pareto_counts.dominated, 5);
    assert_front(r);
    for (size_t i = 0; i < r->npoints; i++) {
        assert_true(r->points[i].y <= r->points[i].epsilon + 1e-6);
        /* feasible: no violated check, VIBOPT_NOT_FOUND (it was 0, the first check's index) */
        assert_true(r->points[i].violated == VIBOPT_NOT_FOUND);
    }
    /* the figures are the constraints' and named by their case */
    assert_string_equal(r->variants[0].deflection_load, "weight");
    assert_string_equal(r->variants[2].shock_name, "bump");
    assert_int_equal(w.count, 8);
    assert_int_equal(w.finished, 8);
    assert_true(exists(dir, "study.html") && exists(dir, "study.md"));
    assert_true(exists(dir, "plot-pareto.svg") && exists(dir, "plot-study-variants.svg"));
    assert_true(exists(dir, "variants/soft-front/plot-layout.svg"));
    assert_int_equal(lines(dir, "study.csv"), 4);
    assert_int_equal(lines(dir, "pareto.csv"), 6);
    vibopt_study_free(s);

    /* resume: nothing is run again and the table is the same */
    watch w2 = {0};
    st = run(p, dir, 1, &w2, &s);
    assert_int_equal(st, VIBOPT_OK);
    r = vibopt_study_get(s);
    assert_int_equal(w2.skipped, 3);
    assert_true(r->variants[1].skipped);
    assert_int_equal(lines(dir, "study.csv"), 4);
    vibopt_study_free(s);
    vibopt_problem_free(p);
    rm_rf(dir);
}

static void study_should_stop_and_keep_the_finished_variants(void **state)
{
    (void)state;
    char dir[256];
    snprintf(dir, sizeof dir, "/tmp/vibopt-test-study-stop-%ld", (long)getpid());
    vibopt_problem *p = load(PROBLEM);
    watch w = {0};
    w.stop_after = 1;
    vibopt_study *s;
    assert_int_equal(run(p, dir, 0, &w, &s), VIBOPT_EINTERRUPTED);
    assert_true(vibopt_study_get(s)->interrupted);
    assert_true(exists(dir, "variants/baseline/variant.txt"));
    assert_false(exists(dir, "variants/hard-shock/variant.txt"));
    assert_true(exists(dir, "study.html"));
    vibopt_study_free(s);
    watch w2 = {0};
    assert_int_equal(run(p, dir, 1, &w2, &s), VIBOPT_OK);
    assert_int_equal(w2.skipped, 1);
    assert_true(exists(dir, "variants/hard-shock/variant.txt"));
    vibopt_study_free(s);
    vibopt_problem_free(p);
    rm_rf(dir);
}

static const char base_text[] =
    "vibopt: 1\n"
    "bodies: [{name: b, mass: 100, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]\n"
    "mounts:\n"
    "  - {name: m1, body: b, position: [0.3, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m2, body: b, position: [0.3, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m3, body: b, position: [-0.3, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "  - {name: m4, body: b, position: [-0.3, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}\n"
    "loads: [{name: weight, gravity: true}]\n";

static vibopt_status load_text(vibopt_problem **p, const char *study)
{
    char text[4096];
    snprintf(text, sizeof text, "%s%s", base_text, study);
    *p = vibopt_problem_create();
    return vibopt_problem_load_string(*p, text, strlen(text), "mem.problem");
}

/* A variant that cannot be analysed: no figures (NaN), no report to link, its reason, and
 * the study's status; a resumed study runs it again and keeps the finished ones. */
static void study_should_report_a_failed_variant_without_figures(void **state)
{
    (void)state;
    char dir[256];
    snprintf(dir, sizeof dir, "/tmp/vibopt-test-study-failed-%ld", (long)getpid());
    vibopt_problem *p;
    vibopt_status st = load_text(&p,
        "study:\n"
        "  variants:\n"
        "    - name: one-mount\n"
        "      set: {\"mounts[m2]\": null, \"mounts[m3]\": null, \"mounts[m4]\": null}\n"
        "    - name: stiff\n"
        "      set: {\"mounts[m1].stiffness\": [2e5, 2e5, 4e5]}\n");
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    watch w = {0};
    vibopt_study *s;
    assert_int_equal(run(p, dir, 0, &w, &s), VIBOPT_ESINGULAR);
    assert_non_null(strstr(vibopt_study_errmsg(s), "variant one-mount failed: "));
    const vibopt_study_result *r = vibopt_study_get(s);
    assert_int_equal(r->nvariants, 3);
    const vibopt_study_variant *v = &r->variants[1];
    assert_string_equal(v->name, "one-mount");
    assert_int_equal(v->status, VIBOPT_ESINGULAR);
    assert_true(isnan(v->f_min_hz) && isnan(v->f_max_hz) && isnan(v->max_deflection));
    assert_true(isnan(v->max_tilt) && isnan(v->min_decoupling) && isnan(v->objective_final));
    assert_string_equal(v->report, "");
    assert_non_null(strstr(v->message, "singular"));
    assert_int_equal(r->variants[2].status, VIBOPT_OK);   /* the study went on */
    assert_string_equal(r->variants[2].report, "variants/stiff/report.html");
    assert_true(exists(dir, "study.csv") && exists(dir, "variants/stiff/report.html"));
    assert_false(exists(dir, "variants/one-mount/report.html"));
    vibopt_study_free(s);
    watch w2 = {0};
    assert_int_equal(run(p, dir, 1, &w2, &s), VIBOPT_ESINGULAR);
    assert_int_equal(w2.skipped, 2); /* baseline and stiff kept, one-mount run again */
    assert_true(isnan(vibopt_study_get(s)->variants[1].f_min_hz));
    assert_true(isnan(vibopt_study_get(s)->variants[2].objective_final)); /* read back absent */
    vibopt_study_free(s);
    vibopt_problem_free(p);
    rm_rf(dir);
}

static void study_overrides_should_set_delete_and_append(void **state)
{
    (void)state;
    vibopt_problem *p;
    vibopt_status st = load_text(&p,
        "study:\n"
        "  baseline: false\n"
        "  variants:\n"
        "    - name: three\n"
        "      set:\n"
        "        mounts[m4]: null\n"
        "        mounts[0].stiffness: [3e5, 1e5, 2e5]\n"
        "        name: renamed\n"
        "    - name: five\n"
        "      set:\n"
        "        \"mounts[+]\": {name: m5, body: b, position: [0, 0, -0.1], stiffness: [1, 1, 1]}\n"
        "        \"loads[+]\": {name: push, body: b, force: [10, 0, 0]}\n");
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    const vo_study_def *d = p->study;
    assert_int_equal(d->nvariants, 2);
    vibopt_problem *q = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(q, d->variants[0].text, d->variants[0].len,
                                                "mem.problem"), VIBOPT_OK);
    assert_int_equal(q->nmounts, 3);
    assert_string_equal(q->name, "renamed");
    assert_true(fabs(q->mounts[0].k[0] - 3e5) < 1e-9);
    assert_false(vibopt_problem_has_study(q));
    vibopt_problem_free(q);
    q = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(q, d->variants[1].text, d->variants[1].len,
                                                "mem.problem"), VIBOPT_OK);
    assert_int_equal(q->nmounts, 5);
    assert_string_equal(q->mounts[4].name, "m5");
    assert_int_equal(q->nloads, 2);
    assert_string_equal(q->loads[1].name, "push");
    vibopt_problem_free(q);
    vibopt_problem_free(p);
}

static void expect_error(const char *study, const char *where, const char *what)
{
    vibopt_problem *p;
    assert_int_equal(load_text(&p, study), VIBOPT_EINPUT);
    const char *msg = vibopt_errmsg(p);
    if (!strstr(msg, where) || !strstr(msg, what))
        fail_msg("message '%s' lacks '%s' or '%s'", msg, where, what);
    vibopt_problem_free(p);
}

static void study_override_errors_should_point_at_the_override(void **state)
{
    (void)state;
    /* base_text has 8 lines: the study starts on line 9 */
    expect_error("study:\n  variants:\n    - name: v\n      set:\n"
                 "        mounts[nope].stiffness: [1, 2, 3]\n",
                 "mem.problem:13:9: study.variants[0].set.mounts[nope].stiffness",
                 "no such value");
    expect_error("study:\n  variants:\n    - name: v\n      set:\n"
                 "        mounts[m1].position: [0, 0, 0]\n"
                 "        mounts[m2].stiffness: [1 mm, 2, 3]\n",
                 "mem.problem:14:9: study.variants[0].set.mounts[m2].stiffness",
                 "this override makes variant 'v' invalid");
    expect_error("study:\n  variants:\n    - {name: baseline}\n", "mem.problem:11:",
                 "duplicate variant name");
    expect_error("study:\n  variants: [{name: a}]\n  pareto: {x: decoupling, y: nonsense}\n",
                 "study.pareto.y", "unknown objective term");
    expect_error("study:\n  variants: [{name: a}]\n  pareto: {x: tilt, y: decoupling}\n",
                 "study.pareto", "needs a design");
    expect_error("study:\n  variantz: []\n", "study", "variantz");
    expect_error("study:\n  variants: [{name: a, set: {study.baseline: false}}]\n",
                 "study.variants[0].set.study.baseline", "cannot override the study");
}

/* A hand-made swept point. */
static vibopt_study_point pt(size_t index, double x, double y, int feasible, double *vars)
{
    vibopt_study_point p = {0};
    p.index = index;
    p.status = VIBOPT_OK;
    p.epsilon = y;
    p.x = x;
    p.y = y;
    p.feasible = feasible;
    p.vars = vars;
    return p;
}

/* The kept points of a filtered sweep, as the study keeps them. */
static size_t kept(const vibopt_study_point *pts, const vo_pareto_verdict *v, size_t n,
                   vibopt_study_point *out)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (v[i].why == VO_PARETO_KEPT)
            out[k++] = pts[i];
    return k;
}

static void pareto_front_should_drop_duplicates_dominated_and_infeasible_points(void **state)
{
    (void)state;
    double a[2] = {0.1, 2}, b[2] = {0.2, 2}, c[2] = {0.1, 2}, d[2] = {0.3, 1}, e[2] = {0.4, 1},
           f[2] = {0.5, 1};
    vibopt_study_point pts[6] = {
        pt(1, 1.0, 5.0, 1, a),
        pt(2, 2.0, 3.0, 1, b),
        pt(3, 1.0 + 1e-12, 5.0, 1, c),   /* point 1 again (the same design and goals) */
        pt(4, 2.5, 3.5, 1, d),           /* worse than point 2 in both goals */
        pt(5, 0.5, 1.0, 0, e),           /* would dominate all, but infeasible */
        pt(6, 4.0, 1.0, 1, f),
    };
    vo_pareto_verdict v[6];
    vibopt_pareto_counts cnt;
    assert_int_equal(vo_pareto_front(pts, 6, 2, v, &cnt), VIBOPT_PARETO_FRONT);
    assert_int_equal(v[0].why, VO_PARETO_KEPT);
    assert_int_equal(v[1].why, VO_PARETO_KEPT);
    assert_int_equal(v[2].why, VO_PARETO_DUPLICATE);
    assert_int_equal(v[2].by, 0);
    assert_int_equal(v[3].why, VO_PARETO_DOMINATED);
    assert_int_equal(v[3].by, 1);
    assert_int_equal(v[4].why, VO_PARETO_INFEASIBLE);
    assert_int_equal(v[5].why, VO_PARETO_KEPT);
    assert_int_equal(cnt.swept, 6);
    assert_int_equal(cnt.kept, 3);
    assert_int_equal(cnt.duplicates, 1);
    assert_int_equal(cnt.dominated, 1);
    assert_int_equal(cnt.infeasible, 1);
    vibopt_study_result r = {0};
    vibopt_study_point front[6];
    r.points = front;
    r.npoints = kept(pts, v, 6, front);
    r.pareto_status = VIBOPT_PARETO_FRONT;
    assert_front(&r);

    /* the same design with goals apart (a failed evaluation would differ): a duplicate too */
    double g[2] = {0.3, 1};
    vibopt_study_point same[2] = {pt(1, 1.0, 2.0, 1, d), pt(2, 0.5, 3.0, 1, g)};
    assert_int_equal(vo_pareto_front(same, 2, 2, v, &cnt), VIBOPT_PARETO_NO_CONFLICT);
    assert_int_equal(v[1].why, VO_PARETO_DUPLICATE);
}

static void pareto_front_should_say_when_there_is_no_front(void **state)
{
    (void)state;
    vo_pareto_verdict v[4];
    vibopt_pareto_counts cnt;
    /* one design best for both goals: the others are dominated or repeat it */
    vibopt_study_point one[4] = {pt(1, 1, 1, 1, NULL), pt(2, 1, 1, 1, NULL),
                                 pt(3, 2, 1, 1, NULL), pt(4, 1, 3, 1, NULL)};
    assert_int_equal(vo_pareto_front(one, 4, 0, v, &cnt), VIBOPT_PARETO_NO_CONFLICT);
    assert_int_equal(cnt.kept, 1);
    assert_int_equal(cnt.duplicates, 1);
    assert_int_equal(cnt.dominated, 2);
    /* a single feasible point among infeasible ones */
    vibopt_study_point lone[3] = {pt(1, 1, 1, 0, NULL), pt(2, 2, 2, 1, NULL),
                                  pt(3, 0, 0, 0, NULL)};
    assert_int_equal(vo_pareto_front(lone, 3, 0, v, &cnt), VIBOPT_PARETO_ONE_FEASIBLE);
    assert_int_equal(cnt.infeasible, 2);
    /* nothing feasible (a failed point counts as infeasible) */
    vibopt_study_point none[2] = {pt(1, 1, 1, 0, NULL), pt(2, 0.5, 2, 1, NULL)};
    none[1].status = VIBOPT_ENUMERIC;
    assert_int_equal(vo_pareto_front(none, 2, 0, v, &cnt), VIBOPT_PARETO_NO_FEASIBLE);
    assert_int_equal(cnt.kept, 0);
    assert_int_equal(cnt.infeasible, 2);
    assert_int_equal(vo_pareto_front(NULL, 0, 0, v, &cnt), VIBOPT_PARETO_NO_FEASIBLE);
    /* two distinct designs, but y differs by 1e-5 relative: a front in name only */
    vibopt_study_point flat[2] = {pt(1, 0.0022060, 0.8809865, 1, NULL),
                                  pt(2, 0.0022549, 0.8809766, 1, NULL)};
    assert_int_equal(vo_pareto_front(flat, 2, 0, v, &cnt), VIBOPT_PARETO_FLAT);
    assert_int_equal(cnt.kept, 2);
    assert_non_null(strstr(vibopt_pareto_status_text(VIBOPT_PARETO_NO_CONFLICT),
                           "best for both"));
}

static void study_should_say_why_an_optimised_objective_is_worse(void **state)
{
    (void)state;
    vibopt_optimize_result o;
    char why[128];
    memset(&o, 0, sizeof o);
    o.initial.objective = 0.30;
    o.final.objective = 0.25;
    o.initial.feasible = o.final.feasible = o.feasible = 1;
    vo_study_worse(why, sizeof why, &o);
    assert_string_equal(why, "");
    o.final.objective = 0.35;
    o.initial.feasible = 0;
    vo_study_worse(why, sizeof why, &o);
    assert_string_equal(why, "infeasible as given, feasible now");
    o.initial.feasible = 1;
    o.has_catalogue = 1;
    o.continuous.objective = 0.2;
    vo_study_worse(why, sizeof why, &o);
    assert_non_null(strstr(why, "catalogue snapping"));
    o.has_catalogue = 0;
    o.stop_reason = "maximum evaluations";
    vo_study_worse(why, sizeof why, &o);
    assert_non_null(strstr(why, "the optimiser ended at a worse point"));
}

/* The study's static and shock figures are the constraints' (|d| of a mount, peak / travel
 * with 10 mm for a mount without travel), over every load case and shock, with its name. */
static void study_figures_should_use_the_constraints_definitions(void **state)
{
    (void)state;
    static const char text[] =
        "vibopt: 1\n"
        "bodies: [{name: b, mass: 100, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]\n"
        "mounts:\n"
        "  - {name: m1, body: b, position: [0.3, 0.2, -0.1], stiffness: [1e5, 1e5, 2e5],"
        " travel: [0.02, 0.02, 0.01]}\n"
        "  - {name: m2, body: b, position: [0.3, -0.2, -0.1], stiffness: [1e5, 1e5, 2e5]}\n"
        "  - {name: m3, body: b, position: [-0.3, 0.2, -0.1], stiffness: [1e5, 1e5, 2e5]}\n"
        "  - {name: m4, body: b, position: [-0.3, -0.2, -0.1], stiffness: [1e5, 1e5, 2e5]}\n"
        "loads:\n"
        "  - {name: weight, gravity: true}\n"
        "  - {name: brake, body: b, force: [3000, 0, 0]}\n"
        "shocks:\n"
        "  - {name: small, pulse: half-sine, peak: 2 g, duration: 10 ms, direction: z}\n"
        "  - {name: big, pulse: half-sine, peak: 8 g, duration: 10 ms, direction: z}\n";
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "mem.problem"), VIBOPT_OK);
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    vibopt_study_variant v;
    memset(&v, 0, sizeof v);
    vo_study_figures(&v, p, a, NULL);
    double d = 0, comp = 0;
    for (size_t l = 0; l < 2; l++) {
        const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), l);
        for (size_t k = 0; k < 4; k++) {
            const double *u = c->mounts[k].deflection;
            d = fmax(d, sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
            comp = fmax(comp, fmax(fabs(u[0]), fmax(fabs(u[1]), fabs(u[2]))));
        }
    }
    assert_true(d > 1.01 * comp);               /* the case where the two definitions differ */
    assert_true(fabs(v.max_deflection - d) <= 1e-12);
    assert_string_equal(v.deflection_load, "brake");
    assert_string_equal(v.shock_name, "big");
    /* no design section: no binding constraint, "" and NaN (the pages print "-") */
    assert_string_equal(v.binding, "");
    assert_true(isnan(v.binding_margin));
    const vibopt_shock_result *sr = vibopt_shock_get(vibopt_analysis_shock(a), 1);
    double u = 0;
    for (size_t k = 0; k < 4; k++)
        for (int ax = 0; ax < 3; ax++) {
            double tr = k == 0 ? (ax == 2 ? 0.01 : 0.02) : 0.01; /* m2-m4: the 10 mm default */
            u = fmax(u, sr->mounts[k].peak_deflection[ax] / tr);
        }
    assert_true(fabs(v.shock_utilisation - u) <= 1e-9 * u);
    vibopt_analysis_free(a);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(study_should_run_three_variants_and_a_five_point_pareto_sweep),
        cmocka_unit_test(study_should_stop_and_keep_the_finished_variants),
        cmocka_unit_test(study_overrides_should_set_delete_and_append),
        cmocka_unit_test(study_should_report_a_failed_variant_without_figures),
        cmocka_unit_test(study_override_errors_should_point_at_the_override),
        cmocka_unit_test(pareto_front_should_drop_duplicates_dominated_and_infeasible_points),
        cmocka_unit_test(pareto_front_should_say_when_there_is_no_front),
        cmocka_unit_test(study_should_say_why_an_optimised_objective_is_worse),
        cmocka_unit_test(study_figures_should_use_the_constraints_definitions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
