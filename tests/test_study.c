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
                            w, &w->stop};
    vibopt_study *s = vibopt_study_create(p, &cfg);
    assert_non_null(s);
    vibopt_status st = vibopt_study_run(s);
    *out = s;
    return st;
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
    const vibopt_study_result *r = vibopt_study_result_get(s);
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
    assert_int_equal(r->npoints, 5);
    for (size_t i = 0; i < r->npoints; i++) {
        const vibopt_study_point *pt = &r->points[i];
        if (pt->feasible)
            assert_true(pt->y <= pt->epsilon + 1e-6);
        if (i > 0)
            assert_true(pt->epsilon < r->points[i - 1].epsilon);
    }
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
    r = vibopt_study_result_get(s);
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
    assert_true(vibopt_study_result_get(s)->interrupted);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(study_should_run_three_variants_and_a_five_point_pareto_sweep),
        cmocka_unit_test(study_should_stop_and_keep_the_finished_variants),
        cmocka_unit_test(study_overrides_should_set_delete_and_append),
        cmocka_unit_test(study_override_errors_should_point_at_the_override),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
