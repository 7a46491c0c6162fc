/* test_montecarlo.c: the tolerance Monte Carlo from code (vibopt/robust.h): the same bits as
 * the run pipeline's robustness section (results.json) for the design as written and for an
 * optimum, whatever the threads; samples and seed set from code as the file would set them;
 * the robust objective stated; no tolerances refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "vibopt.h"
#include "model/tolerance.h"

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

#define RB "problems/robust-bands.problem"

static char tmp[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmp, sizeof tmp, "/tmp/vibopt-test-mc-XXXXXX");
    return mkdtemp(tmp) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    return system(cmd) == 0 ? 0 : -1;
}

static vibopt_problem *load(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

#define SAME(a, b, what, k)                                                                   \
    do {                                                                                      \
        if (!same_bits((a), (b)))                                                             \
            fail_msg("%s %zu: %.17g != %.17g", (what), (size_t)(k), (a), (b));               \
    } while (0)

/* Every number of the two results the same, bit for bit. */
static void assert_same_robustness(const vibopt_robustness *a, const vibopt_robustness *b)
{
    assert_int_equal(a->samples, b->samples);
    assert_int_equal(a->seed, b->seed);
    assert_string_equal(a->distribution, b->distribution);
    assert_string_equal(a->sequence, b->sequence);
    assert_int_equal(a->parameters, b->parameters);
    assert_int_equal(a->nmetrics, b->nmetrics);
    assert_true(a->nmetrics > 12);
    for (size_t k = 0; k < a->nmetrics; k++) {
        const vibopt_robust_metric *x = &a->metrics[k], *y = &b->metrics[k];
        assert_string_equal(x->name, y->name);
        SAME(x->mean, y->mean, x->name, k);
        SAME(x->sd, y->sd, x->name, k);
        SAME(x->min, y->min, x->name, k);
        SAME(x->max, y->max, x->name, k);
        SAME(x->p01, y->p01, x->name, k);
        SAME(x->p99, y->p99, x->name, k);
        assert_int_equal(x->has_limit, y->has_limit);
        /* a metric no constraint bounds has no limit: NaN and no bound, never 0 */
        assert_true(x->has_limit ? isfinite(x->limit) && x->bound
                                 : isnan(x->limit) && !x->bound);
        for (size_t i = 0; i < a->samples; i++)
            SAME(x->values[i], y->values[i], x->name, i);
    }
    assert_int_equal(a->nyields, b->nyields);
    assert_true(a->nyields > 0);
    for (size_t k = 0; k < a->nyields; k++) {
        assert_string_equal(a->yields[k].name, b->yields[k].name);
        SAME(a->yields[k].yield, b->yields[k].yield, a->yields[k].name, k);
    }
    assert_string_equal(a->objective, b->objective);
    SAME(a->robust_objective, b->robust_objective, "robust objective", 0);
    SAME(a->z, b->z, "z", 0);
}

/* The pipeline's run of p (analysis only or optimised) into tmp/sub, its robustness. */
static vibopt_pipeline *pipeline(const vibopt_problem *p, const char *sub, int analyze_only)
{
    vibopt_pipeline_cfg c = {0};
    c.dir = tmp;
    c.subdir = sub;
    c.no_plots = 1;
    c.summary_only = 1;
    c.analyze_only = analyze_only;
    vibopt_pipeline *h = vibopt_pipeline_create(p, &c);
    vibopt_status st = vibopt_pipeline_run(h);
    if (st != VIBOPT_OK && st != VIBOPT_EINFEASIBLE)
        fail_msg("%s", vibopt_pipeline_errmsg(h));
    assert_non_null(vibopt_pipeline_get(h)->robustness);
    return h;
}

/* results.json's text holds "key": %.10g of v (as the writer prints it). */
static void assert_in_results(const char *dir, const char *key, double v)
{
    char path[600], want[128];
    snprintf(path, sizeof path, "%s/results.json", dir);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    snprintf(want, sizeof want, "\"%s\": %.10g", key, v);
    if (!strstr(buf, want))
        fail_msg("%s: no %s", path, want);
}

static void montecarlo_should_equal_the_pipeline_for_the_design_as_written(void **state)
{
    (void)state;
    vibopt_problem *p = load(RB);
    vibopt_pipeline *h = pipeline(p, "analysed", 1);
    const vibopt_robustness *want = vibopt_pipeline_get(h)->robustness;
    const vibopt_robustness *got[2];
    vibopt_montecarlo *mc[2];
    for (int j = 0; j < 2; j++) { /* jobs 1 and 2 */
        mc[j] = vibopt_montecarlo_create(p, NULL);
        assert_non_null(mc[j]);
        assert_null(vibopt_montecarlo_get(mc[j]));
        assert_int_equal(vibopt_montecarlo_run(mc[j], j + 1), VIBOPT_OK);
        assert_string_equal(vibopt_montecarlo_errmsg(mc[j]), "");
        got[j] = vibopt_montecarlo_get(mc[j]);
        assert_non_null(got[j]);
        assert_same_robustness(got[j], want);
    }
    assert_same_robustness(got[0], got[1]);
    assert_int_equal(got[0]->samples, 8);
    assert_int_equal(got[0]->seed, 7);
    assert_in_results(vibopt_pipeline_dir(h), "mean", got[0]->metrics[0].mean);
    assert_in_results(vibopt_pipeline_dir(h), "p99", got[0]->metrics[1].p99);
    /* robust: is given: the design's robust objective, mean + 2 sd of the samples' objective */
    assert_string_equal(got[0]->objective, "mean + 2 sd");
    assert_true(isfinite(got[0]->robust_objective) && got[0]->robust_objective > 0);
    assert_true(fabs(got[0]->yield_target - 0.9) < 1e-15);
    assert_true(fabs(got[0]->z - 1.2815515655446004) < 1e-12);
    /* nothing optimised: "not available" is NaN */
    assert_int_equal(got[0]->optimised, 0);
    assert_true(isnan(got[0]->yields[0].fresh) && isnan(got[0]->yields[0].det) &&
                isnan(got[0]->det_robust_objective));
    for (int j = 0; j < 2; j++)
        vibopt_montecarlo_free(mc[j]);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

static void montecarlo_should_equal_the_pipeline_at_the_optimum(void **state)
{
    (void)state;
    vibopt_problem *p = load(RB);
    vibopt_pipeline *h = pipeline(p, "optimised", 0);
    const vibopt_run *run = vibopt_pipeline_get(h);
    const vibopt_optimize_result *o = run->opt;
    assert_non_null(o);
    double x[16];
    assert_true(o->nvars <= 16);
    for (size_t i = 0; i < o->nvars; i++)
        x[i] = o->vars[i].continuous; /* no catalogue: the optimum's variables */
    vibopt_montecarlo *mc = vibopt_montecarlo_create(p, x);
    assert_int_equal(vibopt_montecarlo_run(mc, 2), VIBOPT_OK);
    const vibopt_robustness *got = vibopt_montecarlo_get(mc);
    assert_same_robustness(got, run->robustness);
    assert_in_results(vibopt_pipeline_dir(h), "robust_objective", got->robust_objective);
    /* the design as written is another design: other numbers */
    vibopt_montecarlo *m0 = vibopt_montecarlo_create(p, NULL);
    assert_int_equal(vibopt_montecarlo_run(m0, 1), VIBOPT_OK);
    assert_false(same_bits(vibopt_montecarlo_get(m0)->metrics[0].mean, got->metrics[0].mean));
    vibopt_montecarlo_free(m0);
    /* an edit after the create that changes the design variables is refused (the handle
     * holds x for the variables it was made with) */
    vibopt_problem *q = vibopt_problem_copy(p);
    assert_non_null(q);
    vibopt_montecarlo *ed = vibopt_montecarlo_create(q, x);
    if (vibopt_problem_set_text(q, "design", "~") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(q));
    assert_int_equal(vibopt_montecarlo_run(ed, 1), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_montecarlo_errmsg(ed), "create it again"));
    vibopt_montecarlo_free(ed);
    vibopt_problem_free(q);
    /* a non-finite variable is refused */
    x[0] = NAN;
    vibopt_montecarlo *bad = vibopt_montecarlo_create(p, x);
    assert_int_equal(vibopt_montecarlo_run(bad, 1), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_montecarlo_errmsg(bad), "not finite"));
    assert_null(vibopt_montecarlo_get(bad));
    vibopt_montecarlo_free(bad);
    vibopt_montecarlo_free(mc);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
}

/* The file's text with its robust: samples and seed replaced. */
static vibopt_problem *load_with_sample(size_t samples, unsigned long seed)
{
    FILE *f = fopen(RB, "rb");
    assert_non_null(f);
    static char buf[1 << 16], out[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    char *at = strstr(buf, "  samples: 8\n  seed: 7\n");
    assert_non_null(at);
    snprintf(out, sizeof out, "%.*s  samples: %zu\n  seed: %lu\n%s", (int)(at - buf), buf,
             samples, seed, at + strlen("  samples: 8\n  seed: 7\n"));
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load_string(p, out, strlen(out), RB) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static void montecarlo_set_should_act_as_the_file_would(void **state)
{
    (void)state;
    vibopt_problem *p = load(RB), *q = load_with_sample(12, 3);
    vibopt_montecarlo *a = vibopt_montecarlo_create(p, NULL), *b = vibopt_montecarlo_create(q, NULL);
    assert_int_equal(vibopt_montecarlo_set(a, 12, 3), VIBOPT_OK);
    assert_int_equal(vibopt_montecarlo_run(a, 2), VIBOPT_OK);
    assert_int_equal(vibopt_montecarlo_run(b, 1), VIBOPT_OK);
    assert_int_equal(vibopt_montecarlo_get(a)->samples, 12);
    assert_int_equal(vibopt_montecarlo_get(a)->seed, 3);
    assert_same_robustness(vibopt_montecarlo_get(a), vibopt_montecarlo_get(b));
    /* 0 keeps the file's: samples 12 from b's file, seed 5 */
    assert_int_equal(vibopt_montecarlo_set(b, 0, 5), VIBOPT_OK);
    assert_int_equal(vibopt_montecarlo_run(b, 1), VIBOPT_OK);
    assert_int_equal(vibopt_montecarlo_get(b)->samples, 12);
    assert_int_equal(vibopt_montecarlo_get(b)->seed, 5);
    assert_false(same_bits(vibopt_montecarlo_get(a)->metrics[0].mean,
                           vibopt_montecarlo_get(b)->metrics[0].mean));
    /* out of range: refused, the settings kept */
    assert_int_equal(vibopt_montecarlo_set(a, 1, 3), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_montecarlo_errmsg(a), "samples 1"));
    assert_int_equal(vibopt_montecarlo_set(a, 100001, 3), VIBOPT_EARG);
    assert_int_equal(vibopt_montecarlo_run(a, 1), VIBOPT_OK);
    assert_int_equal(vibopt_montecarlo_get(a)->samples, 12);
    vibopt_montecarlo_free(a);
    vibopt_montecarlo_free(b);
    vibopt_problem_free(p);
    vibopt_problem_free(q);
}

static void montecarlo_should_refuse_a_problem_without_tolerances(void **state)
{
    (void)state;
    vibopt_problem *p = load("../problems/engine.problem");
    vibopt_montecarlo *mc = vibopt_montecarlo_create(p, NULL);
    assert_int_equal(vibopt_montecarlo_run(mc, 1), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_montecarlo_errmsg(mc), "no tolerances: block"));
    assert_null(vibopt_montecarlo_get(mc));
    vibopt_montecarlo_free(mc);
    vibopt_problem_free(p);
    assert_null(vibopt_montecarlo_create(NULL, NULL));
    assert_int_equal(vibopt_montecarlo_run(NULL, 1), VIBOPT_EARG);
    assert_null(vibopt_montecarlo_get(NULL));
    vibopt_montecarlo_free(NULL);
}

/* A robust file without robust:: the objective's fields say "not available". */
static void montecarlo_without_robust_should_state_no_robust_objective(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    static const char yaml[] =
        "vibopt: 1\nname: t\nunits: {length: mm, stiffness: N/mm}\n"
        "bodies:\n  - {name: e, mass: 120 kg, cog: [0, 0, 0], inertia: {Ixx: 6, Iyy: 9, Izz: 11}}\n"
        "mounts:\n"
        "  - {name: a, body: e, position: [200, 150, -40], stiffness: [120, 120, 260]}\n"
        "  - {name: b, body: e, position: [200, -150, -40], stiffness: [120, 120, 260]}\n"
        "  - {name: c, body: e, position: [-220, 0, -20], stiffness: [150, 150, 300]}\n"
        "loads:\n  - {name: weight, gravity: true}\n"
        "tolerances: {stiffness: 10%}\n";
    assert_int_equal(vibopt_problem_load_string(p, yaml, strlen(yaml), "t.problem"), VIBOPT_OK);
    vibopt_montecarlo *mc = vibopt_montecarlo_create(p, NULL);
    assert_int_equal(vibopt_montecarlo_run(mc, 1), VIBOPT_OK);
    const vibopt_robustness *r = vibopt_montecarlo_get(mc);
    assert_int_equal(r->samples, 64);
    assert_string_equal(r->objective, "");
    assert_true(isnan(r->robust_objective) && isnan(r->z) && isnan(r->yield_target));
    assert_int_equal(r->nmetrics, 6 * 2 + 1);
    vibopt_montecarlo_free(mc);
    vibopt_problem_free(p);
}

/* Contract 8 with 10.5 and 10.6: each sample of the tolerance Monte Carlo is the analysis of
 * the file with that sample's scatter written into it (rates x (1 + e), coordinates + e),
 * for mounts with an attachment (the scatter moves the mount's rates, not the attachment's)
 * and for a link's bushings: a bushing's coordinate is the link's end, so the link's body,
 * axis and default inertia follow the scattered ends, as the reader places them. */
static const char mc_link_fmt[] =
    "vibopt: 1\nname: t\nunits: {length: mm, stiffness: N/mm}\n"
    "bodies:\n  - {name: e, mass: 120 kg, cog: [10, 0, 20],\n"
    "     inertia: {Ixx: 6, Iyy: 9, Izz: 11, Ixy: 0.4, Ixz: 0.2, Iyz: 0}}\n"
    "mounts:\n"
    "  - {name: a, body: e, position: [%.17g, %.17g, %.17g], stiffness: [%.17g, %.17g, %.17g],\n"
    "     attachment: {stiffness: [600, 500, 900]}}\n"
    "  - {name: b, body: e, position: [%.17g, %.17g, %.17g], stiffness: [%.17g, %.17g, %.17g]}\n"
    "  - {name: c, body: e, position: [%.17g, %.17g, %.17g], stiffness: [%.17g, %.17g, %.17g]}\n"
    "links:\n"
    "  - name: rod\n"
    "    from: {body: e, position: [%.17g, %.17g, %.17g]}\n"
    "    to: {body: ground, position: [%.17g, %.17g, %.17g]}\n"
    "    mass: 1.2 kg\n"
    "    bushings:\n"
    "      from: {stiffness: [%.17g, %.17g, %.17g], rotational_stiffness: [10, 4, 4]}\n"
    "      to: {stiffness: [%.17g, %.17g, %.17g], rotational_stiffness: [10, 4, 4],\n"
    "           attachment: {stiffness: [2000, 800, 800]}}\n"
    "loads:\n  - {name: weight, gravity: true}\n"
    "  - {name: push, gravity: true, body: e, force: [800 N, 0, 0]}\n"
    "tolerances: {stiffness: 10%%, position: 3 mm}\n"
    "robust: {samples: 4, seed: 3}\n";

/* The nominal mounts a, b, c, rod.from, rod.to: position (mm) and rates (N/mm). */
static const double mc_pos[5][3] = {{200, 150, -40}, {-210, -120, -30}, {-190, 160, -35},
                                    {150, -20, -60}, {330, -20, -75}};
static const double mc_k[5][3] = {{120, 110, 260}, {140, 130, 300}, {130, 120, 280},
                                  {900, 60, 60}, {1100, 70, 70}};

/* The file's text with point d's mount scatter written in (NULL: as nominal). */
static void mc_link_text(char *buf, size_t len, const double *d)
{
    double v[5][6];
    for (int m = 0; m < 5; m++)
        for (int a = 0; a < 3; a++) {
            const double *dm = d ? d + VO_TOL_MOUNT * m : NULL;
            v[m][a] = mc_pos[m][a] + (dm ? 1e3 * dm[3 + a] : 0);
            v[m][3 + a] = mc_k[m][a] * (dm ? 1 + dm[a] : 1);
        }
    snprintf(buf, len, mc_link_fmt, v[0][0], v[0][1], v[0][2], v[0][3], v[0][4], v[0][5],
             v[1][0], v[1][1], v[1][2], v[1][3], v[1][4], v[1][5], v[2][0], v[2][1], v[2][2],
             v[2][3], v[2][4], v[2][5], v[3][0], v[3][1], v[3][2], v[4][0], v[4][1], v[4][2],
             v[3][3], v[3][4], v[3][5], v[4][3], v[4][4], v[4][5]);
}

static vibopt_problem *load_text(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    if (vibopt_problem_load_string(p, text, strlen(text), "t.problem") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

/* Metric nm (robustness names) of the analysis a of q. */
static double mc_metric(const vibopt_analysis *a, const vibopt_problem *q, const char *nm)
{
    const vibopt_modes *m = vibopt_analysis_modes(a);
    size_t r;
    char what[64], load[64];
    if (sscanf(nm, "mode%zu.%63s", &r, what) == 2)
        return strcmp(what, "frequency_hz") == 0 ? m->freq_hz[r - 1] : m->decoupling[r - 1];
    for (size_t l = 0; l < q->nloads; l++) {
        snprintf(load, sizeof load, "static.%s.max_deflection", q->loads[l].name);
        if (strcmp(nm, load) != 0)
            continue;
        const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(a), l);
        double v = 0;
        for (size_t j = 0; j < q->nmounts; j++) {
            const double *x = c->mounts[j].deflection;
            v = fmax(v, sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
        }
        return v;
    }
    return NAN;
}

static void montecarlo_samples_should_be_the_perturbed_files(void **state)
{
    (void)state;
    static char text[4096];
    mc_link_text(text, sizeof text, NULL);
    vibopt_problem *p = load_text(text);
    vibopt_montecarlo *mc = vibopt_montecarlo_create(p, NULL);
    if (vibopt_montecarlo_run(mc, 1) != VIBOPT_OK)
        fail_msg("%s", vibopt_montecarlo_errmsg(mc));
    const vibopt_robustness *r = vibopt_montecarlo_get(mc);
    assert_int_equal(r->samples, 4);
    vo_sample smp;
    assert_int_equal(vo_sample_make(p, 4, 0, 0, &smp), VIBOPT_OK);
    size_t checked = 0;
    for (size_t k = 0; k < 4; k++) {
        mc_link_text(text, sizeof text, vo_sample_point(&smp, k));
        vibopt_problem *q = load_text(text);
        vibopt_analysis *a = vibopt_analysis_create(q);
        assert_non_null(a);
        if (vibopt_analysis_run(a, q) != VIBOPT_OK)
            fail_msg("%s", vibopt_analysis_errmsg(a));
        for (size_t i = 0; i < r->nmetrics; i++) {
            double want = mc_metric(a, q, r->metrics[i].name), got = r->metrics[i].values[k];
            if (isnan(want))
                continue;
            if (!(fabs(got - want) <= 1e-9 * fabs(want) + 1e-12))
                fail_msg("sample %zu: %s = %.12g, the perturbed file's %.12g", k + 1,
                         r->metrics[i].name, got, want);
            checked++;
        }
        vibopt_analysis_free(a);
        vibopt_problem_free(q);
    }
    /* 12 modes x 2 and 2 load cases' deflections per sample */
    assert_int_equal(checked, 4 * (24 + 2));
    vo_sample_free(&smp);
    vibopt_montecarlo_free(mc);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(montecarlo_should_equal_the_pipeline_for_the_design_as_written),
        cmocka_unit_test(montecarlo_should_equal_the_pipeline_at_the_optimum),
        cmocka_unit_test(montecarlo_set_should_act_as_the_file_would),
        cmocka_unit_test(montecarlo_should_refuse_a_problem_without_tolerances),
        cmocka_unit_test(montecarlo_without_robust_should_state_no_robust_objective),
        cmocka_unit_test(montecarlo_samples_should_be_the_perturbed_files),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
