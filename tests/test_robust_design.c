/* test_robust_design.c: robust design (README 'Robust design'): the tolerances:/robust:
 * reader, the quasi-random sample, the Monte Carlo against closed forms, yields, the robust
 * objective against the Monte Carlo, the robust optimum against the deterministic one, and
 * determinism. */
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
#include "fixture.h"
#include "model/tolerance.h"
#include "design/robust.h"
#include "design/objective_impl.h"

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

static const char base_yaml[] =
    "vibopt: 1\n"
    "name: rb\n"
    "units: {length: mm, stiffness: N/mm}\n"
    "bodies:\n"
    "  - {name: e, mass: 120 kg, cog: [0, 0, 0], inertia: {Ixx: 6, Iyy: 9, Izz: 11}}\n"
    "mounts:\n"
    "  - {name: a, body: e, position: [200, 150, -40], stiffness: [120, 120, 260], travel: [9, 9, 6]}\n"
    "  - {name: b, body: e, position: [200, -150, -40], stiffness: [120, 120, 260], travel: [9, 9, 6]}\n"
    "  - {name: c, body: e, position: [-220, 0, -20], stiffness: [150, 150, 300], travel: [9, 9, 6]}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n";

/* base_yaml followed by extra, loaded; NULL with the message in msg when refused. */
static vibopt_problem *load_with(const char *extra, char *msg, size_t len)
{
    size_t n = strlen(base_yaml) + strlen(extra) + 1;
    char *text = malloc(n);
    snprintf(text, n, "%s%s", base_yaml, extra);
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "rb.problem");
    free(text);
    if (msg)
        snprintf(msg, len, "%s", vibopt_errmsg(p));
    if (st != VIBOPT_OK) {
        vibopt_problem_free(p);
        return NULL;
    }
    return p;
}

static void reader_should_take_tolerances_in_file_units(void **state)
{
    (void)state;
    char msg[512];
    vibopt_problem *p = load_with("tolerances: {stiffness: 15%, position: 2, orientation: 1.5, "
                                  "mass: 0.02, inertia: 5%, cog: 3 mm}\n"
                                  "robust: {samples: 24, seed: 9, objective: mean + 1.5 sd, "
                                  "yield: 97.5%}\n", msg, sizeof msg);
    assert_non_null(p);
    assert_true(p->tol.present && !p->tol.uniform);
    assert_true(fabs(p->tol.stiffness - 0.15) < 1e-15);
    assert_true(fabs(p->tol.position - 0.002) < 1e-15);
    assert_true(fabs(p->tol.orientation - 1.5 * VO_PI / 180) < 1e-15);
    assert_true(fabs(p->tol.mass - 0.02) < 1e-15 && fabs(p->tol.inertia - 0.05) < 1e-15);
    assert_true(fabs(p->tol.cog - 0.003) < 1e-15);
    assert_true(p->robust.present);
    assert_int_equal(p->robust.samples, 24);
    assert_int_equal(p->robust.seed, 9);
    assert_int_equal(p->robust.form, VO_ROBUST_MEAN_SD);
    assert_true(fabs(p->robust.k - 1.5) < 1e-15 && fabs(p->robust.yield - 0.975) < 1e-15);
    vibopt_problem_free(p);
    /* defaults, the other forms, uniform */
    p = load_with("tolerances: {stiffness: 10%, distribution: uniform}\n", msg, sizeof msg);
    assert_non_null(p);
    assert_true(p->tol.uniform && !p->robust.present);
    assert_int_equal(p->robust.samples, 64);
    assert_true(p->robust.form == VO_ROBUST_MEAN_SD && p->robust.k == 2 && p->robust.yield == 0.99);
    vibopt_problem_free(p);
    p = load_with("tolerances: {mass: 1%}\nrobust: {objective: worst}\n", msg, sizeof msg);
    assert_non_null(p);
    assert_int_equal(p->robust.form, VO_ROBUST_WORST);
    vibopt_problem_free(p);
    p = load_with("tolerances: {mass: 1%}\nrobust: {objective: 'mean+3*sd'}\n", msg, sizeof msg);
    assert_non_null(p);
    assert_true(p->robust.form == VO_ROBUST_MEAN_SD && p->robust.k == 3);
    vibopt_problem_free(p);
}

static void reader_should_refuse_bad_robust_blocks(void **state)
{
    (void)state;
    static const char *const cases[][2] = {
        {"tolerances: {stiffness: -5%}\n", "rb.problem:12:25: tolerances.stiffness: must be non-negative"},
        {"tolerances: {mass: 1%}\nrobust: {samples: 1}\n", "robust.samples: expected an integer from 2"},
        {"tolerances: {mass: 1%}\nrobust: {yield: 100%}\n", "robust.yield: expected a share strictly"},
        {"tolerances: {mass: 1%}\nrobust: {yield: 0}\n", "robust.yield: expected a share strictly"},
        {"tolerances: {mass: 1%}\nrobust: {objective: median}\n", "robust.objective: expected mean"},
        {"tolerances: {mass: 1%}\nrobust: {objective: mean + sd}\n", "robust.objective: expected"},
        {"robust: {samples: 8}\n", "rb.problem:12:1: robust: needs a tolerances: block"},
        {"tolerances: {stiffness: 50%}\n", "tolerances.stiffness: expected less than 50%"},
        {"tolerances: {distribution: gauss}\n", "tolerances.distribution: expected normal or uniform"},
        {"tolerances: {stifness: 5%}\n", "stifness"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char msg[512];
        vibopt_problem *p = load_with(cases[i][0], msg, sizeof msg);
        if (p || !strstr(msg, cases[i][1]))
            fail_msg("case %zu: got '%s', expected '%s'", i, msg, cases[i][1]);
    }
}

/* A body on two vertical mounts on the vertical line through its COG (rotations held by
 * horizontal springs only): the bounce mode stays pure whatever the rates, so its
 * f^2 = (kw_a + kw_b) / (4 pi^2 m) is linear in the two vertical rates. */
static vibopt_problem *bounce_problem(double tol, int uniform, size_t samples)
{
    vibopt_problem *p = fx_problem(1, 4);
    fx_body(p, 0, "block", 100, 0, 0, 0, 5, 6, 7);
    fx_mount(p, 0, "top", 0, VO_GROUND, FX_V3(0, 0, 0.3), FX_V3(2e4, 2e4, 4e5), NULL);
    fx_mount(p, 1, "bottom", 0, VO_GROUND, FX_V3(0, 0, -0.3), FX_V3(2e4, 2e4, 4e5), NULL);
    fx_mount(p, 2, "front", 0, VO_GROUND, FX_V3(0.4, 0, 0), FX_V3(0, 2e4, 0), NULL);
    fx_mount(p, 3, "rear", 0, VO_GROUND, FX_V3(-0.4, 0, 0), FX_V3(0, 2e4, 0), NULL);
    p->tol.present = 1;
    p->tol.stiffness = tol;
    p->tol.uniform = uniform;
    p->robust.samples = samples;
    p->robust.seed = 7;
    p->robust.form = VO_ROBUST_MEAN_SD;
    p->robust.k = 2;
    p->robust.yield = 0.99;
    return p;
}

static const vibopt_robust_metric *metric(const vibopt_robustness *r, const char *name)
{
    for (size_t k = 0; k < r->nmetrics; k++)
        if (strcmp(r->metrics[k].name, name) == 0)
            return &r->metrics[k];
    fail_msg("no metric %s", name);
    return NULL;
}

static void bounce_squared_should_follow_the_sample_rates(void **state)
{
    (void)state;
    vibopt_problem *p = bounce_problem(0.15, 0, 64);
    vibopt_robustness *r = NULL;
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    const vibopt_robust_metric *f = metric(r, "mode6.frequency_hz");
    vo_sample s;
    assert_int_equal(vo_sample_make(p, 64, 0, 0, &s), VIBOPT_OK);
    assert_int_equal(s.dims, 12);
    double c = 1 / (4 * VO_PI * VO_PI * 100), sum = 0, sum2 = 0, msum = 0, msum2 = 0;
    for (size_t i = 0; i < 64; i++) {
        const double *d = vo_sample_point(&s, i);
        double want = c * (4e5 * (1 + d[2]) + 4e5 * (1 + d[VO_TOL_MOUNT + 2]));
        double got = f->values[i] * f->values[i];
        assert_true(fabs(got - want) <= 1e-9 * want);
        sum += want;
        sum2 += want * want;
        msum += got;
        msum2 += got * got;
    }
    /* the sample's mean and sd of f^2 are those of the rates it drew */
    double mean = sum / 64, sd = sqrt((sum2 - 64 * mean * mean) / 63);
    double gmean = msum / 64, gsd = sqrt((msum2 - 64 * gmean * gmean) / 63);
    assert_true(fabs(gmean - mean) <= 1e-9 * mean);
    assert_true(fabs(gsd - sd) <= 1e-6 * sd);
    assert_true(sd > 0.01 * mean); /* the rates did scatter */
    vo_sample_free(&s);
    vibopt_robustness_free(r);
    vibopt_problem_free(p);
}

/* With a large sample, mean and sd of f^2 approach the law's: f^2 / f0^2 = 1 + (e_a + e_b) / 2,
 * so its sd is sigma / sqrt 2 (normal: sigma = tol / 3; uniform: tol / sqrt 3). */
static void bounce_squared_should_match_the_law_on_a_large_sample(void **state)
{
    (void)state;
    for (int uniform = 0; uniform < 2; uniform++) {
        vibopt_problem *p = bounce_problem(0.15, uniform, 2048);
        vibopt_robustness *r = NULL;
        char msg[VO_ERRMSG_MAX];
        assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
        const vibopt_robust_metric *f = metric(r, "mode6.frequency_hz");
        double f0sq = 8e5 / 100 / (4 * VO_PI * VO_PI), s = 0, s2 = 0;
        for (size_t i = 0; i < r->samples; i++) {
            double v = f->values[i] * f->values[i] / f0sq;
            s += v;
            s2 += v * v;
        }
        double n = (double)r->samples, mean = s / n, sd = sqrt((s2 - n * mean * mean) / (n - 1));
        double sigma = uniform ? 0.15 / sqrt(3.0) : 0.05;
        assert_true(fabs(mean - 1) < 2e-3);
        assert_true(fabs(sd / (sigma / sqrt(2.0)) - 1) < 0.03);
        vibopt_robustness_free(r);
        vibopt_problem_free(p);
    }
}

/* A design section the design as written meets with margin. */
static void loose_design(vibopt_problem *p)
{
    fx_with_weight(p);
    fx_var(p, "top-z", VO_PARAM_POS_Z, 0.2, 0.4, 1, (size_t)0, 1.0);
    fx_term(p, VIBOPT_TERM_DECOUPLING, 1);
    vo_constraint *c = vo_design_add_constraint(&p->design, VIBOPT_CONS_FREQUENCY);
    c->has_min = c->has_max = 1;
    c->min = 1;
    c->max = 30;
    c = vo_design_add_constraint(&p->design, VIBOPT_CONS_STATIC_DEFLECTION);
    c->has_max = 1;
    c->max = 0.01;
    c->load = 0;
    fx_optimizer(p, "LN_COBYLA", 200, 2, 1);
}

static void yield_should_be_full_without_scatter(void **state)
{
    (void)state;
    vibopt_problem *p = bounce_problem(0, 0, 16);
    loose_design(p);
    vibopt_robustness *r = NULL;
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    assert_int_equal(r->parameters, 0);
    assert_int_equal(r->nyields, 3);
    for (size_t k = 0; k < r->nyields; k++)
        assert_true(r->yields[k].yield == 1.0);
    for (size_t k = 0; k < r->nmetrics; k++)
        assert_true(r->metrics[k].sd == 0 && r->metrics[k].min == r->metrics[k].max);
    double nominal = metric(r, "constraint.static_deflection.weight.max")->mean;
    vibopt_robustness_free(r);
    /* with scatter, a limit at the nominal value is met by the share of samples below it */
    p->tol.stiffness = 0.15;
    p->design.cons[1].max = nominal;
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    const vibopt_robust_metric *m = metric(r, "constraint.static_deflection.weight.max");
    double below = 0;
    for (size_t i = 0; i < r->samples; i++)
        below += (m->values[i] - nominal) / nominal <= VIBOPT_FEASIBILITY_TOL;
    assert_true(strcmp(r->yields[2].name, "static_deflection max (weight)") == 0);
    assert_true(r->yields[2].yield > 0 && r->yields[2].yield < 1);
    assert_true(r->yields[2].yield == below / (double)r->samples);
    assert_true(r->yields[0].yield == 1.0 && r->yields[1].yield == 1.0);
    vibopt_robustness_free(r);
    vibopt_problem_free(p);
}

/* With dynamic rates a shock runs on the storage rates at f1 (contract 6.4): the Monte
 * Carlo's shock rows too, so without scatter every sample gives the analysis' value, which
 * the static rates would miss by the rubber's stiffening. */
static void monte_carlo_shock_should_run_on_the_dynamic_rates(void **state)
{
    (void)state;
    vibopt_problem *p = bounce_problem(0, 0, 4);
    loose_design(p);
    fx_add_shock(p, "bump", VO_PULSE_HALF_SINE, 10 * 9.80665, 0.01, 0, 0, 1, 0);
    for (size_t i = 0; i < p->nmounts; i++) {
        vo_mount *m = &p->mounts[i];
        m->has_travel = 1;
        for (int a = 0; a < 3; a++) {
            m->travel[a] = 0.01;
            m->limits.lo[a] = -0.01;
            m->limits.hi[a] = 0.01;
        }
    }
    char msg[VO_ERRMSG_MAX];
    vibopt_robustness *r = NULL;
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    double static_rates = metric(r, "shock.bump.max_travel_used")->mean;
    vibopt_robustness_free(r);
    for (size_t i = 0; i < p->nmounts; i++) {
        vo_mount *m = &p->mounts[i];
        m->dynamic = 1;
        m->eta = 0;
        for (int a = 0; a < 3; a++) {
            m->dyn[a].kind = VO_DYN_CONST;
            m->dyn[a].ratio = 1.4;
            m->dyn[a].eta = 0.1;
        }
    }
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_run(a, p), VIBOPT_OK);
    double nominal = vibopt_shock_get(vibopt_analysis_shock(a), 0)->max_travel_used;
    vibopt_analysis_free(a);
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    const vibopt_robust_metric *m = metric(r, "shock.bump.max_travel_used");
    assert_true(m->sd == 0);
    assert_true(fabs(m->mean - nominal) <= 1e-12 * nominal);
    assert_true(fabs(static_rates - nominal) > 0.05 * nominal);
    vibopt_robustness_free(r);
    /* with a shock term each sample's row reads the peaks its objective ran: the same */
    fx_term(p, VIBOPT_TERM_SHOCK_DEFLECTION, 1);
    p->design.terms[VIBOPT_TERM_SHOCK_DEFLECTION].shock = VO_NONE;
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    m = metric(r, "shock.bump.max_travel_used");
    assert_true(m->sd == 0 && fabs(m->mean - nominal) <= 1e-12 * nominal);
    vibopt_robustness_free(r);
    vibopt_problem_free(p);
}

/* The optimiser's robust objective (design variables applied, then each sample's scatter)
 * and the Monte Carlo's (the design frozen, then the scatter) are two routes to one number. */
static void robust_objective_should_equal_the_monte_carlo(void **state)
{
    (void)state;
    vibopt_problem *p = bounce_problem(0.12, 0, 12);
    loose_design(p);
    p->tol.position = 0.004;
    p->tol.mass = 0.03;
    p->robust.present = 1;
    vibopt_objective *o = vibopt_objective_create(p);
    assert_non_null(o);
    assert_int_equal(vibopt_objective_run(o, NULL), VIBOPT_OK);
    const vibopt_objective_result *res = vibopt_objective_get(o);
    vibopt_robustness *r = NULL;
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_robust_analyse(p, p, NULL, &r, msg), VIBOPT_OK);
    assert_true(fabs(res->objective - r->robust_objective) <= 1e-12 * fabs(r->robust_objective));
    const vibopt_robust_metric *m = metric(r, "constraint.static_deflection.weight.max");
    double z = 2.3263478740408408; /* Phi^-1(0.99) */
    double want = m->mean + z * m->sd;
    assert_true(fabs(res->checks[2].value - want) <= 1e-9 * want);
    assert_true(m->sd > 0);
    vibopt_robustness_free(r);
    vibopt_objective_free(o);
    vibopt_problem_free(p);
}

static void same_seed_should_give_the_same_numbers(void **state)
{
    (void)state;
    vibopt_problem *p = bounce_problem(0.15, 0, 32);
    p->tol.position = 0.002;
    p->tol.cog = 0.003;
    p->tol.inertia = 0.05;
    vibopt_robustness *a = NULL, *b = NULL, *c = NULL;
    char msg[VO_ERRMSG_MAX];
    assert_int_equal(vo_robust_analyse(p, p, NULL, &a, msg), VIBOPT_OK);
    assert_int_equal(vo_robust_analyse(p, p, NULL, &b, msg), VIBOPT_OK);
    p->robust.seed = 8;
    assert_int_equal(vo_robust_analyse(p, p, NULL, &c, msg), VIBOPT_OK);
    assert_int_equal(a->nmetrics, b->nmetrics);
    int differs = 0;
    for (size_t k = 0; k < a->nmetrics; k++) {
        assert_memory_equal(a->metrics[k].values, b->metrics[k].values, 32 * sizeof(double));
        assert_true(a->metrics[k].mean == b->metrics[k].mean && a->metrics[k].p99 == b->metrics[k].p99);
        differs |= memcmp(a->metrics[k].values, c->metrics[k].values, 32 * sizeof(double)) != 0;
    }
    assert_true(differs);
    /* the fresh stream is another rotation of another part of the sequence */
    vo_sample s0, s1;
    assert_int_equal(vo_sample_make(p, 4, 0, 0, &s0), VIBOPT_OK);
    assert_int_equal(vo_sample_make(p, 4, 4, 1, &s1), VIBOPT_OK);
    assert_true(memcmp(s0.delta, s1.delta, 4 * s0.width * sizeof(double)) != 0);
    vo_sample_free(&s0);
    vo_sample_free(&s1);
    vibopt_robustness_free(a);
    vibopt_robustness_free(b);
    vibopt_robustness_free(c);
    vibopt_problem_free(p);
}

static const char design_yaml[] =
    "design:\n"
    "  variables:\n"
    "    - {name: fy, mounts: [a, b], param: position.y, signs: [1, -1], min: 100, max: 220}\n"
    "    - {name: cx, mounts: [c], param: position.x, min: -300, max: -150}\n"
    "    - {name: cz, mounts: [c], param: position.z, min: -80, max: 0}\n"
    "  objective:\n"
    "    decoupling: {weight: 1}\n"
    "    center_of_stiffness: {weight: 0.5}\n"
    "  constraints:\n"
    "    frequency: {min: 3 Hz, max: 30 Hz}\n"
    "  optimizer: {algorithm: LN_COBYLA, max_evaluations: 900, starts: 3, seed: 2}\n"
    "tolerances: {stiffness: 12%, position: 4 mm, mass: 3%}\n"
    "robust: {samples: 8, seed: 5, objective: mean + 2 sd, yield: 95%}\n";

/* Feasible means what the table shows (contract part three): rows whose g values pass at
 * mean + z sd while the printed check (a bands depth clamped at 0, limit 0) fails at
 * mean + z sd make the design infeasible; with every printed check passing it is feasible. */
static void robust_feasibility_should_follow_the_printed_checks(void **state)
{
    (void)state;
    char msg[512];
    vibopt_problem *p = load_with("tolerances: {stiffness: 10%}\n"
                                  "robust: {samples: 8, seed: 3, objective: mean, yield: 90%}\n",
                                  msg, sizeof msg);
    assert_non_null(p);
    vo_robust_obj *r = vo_robust_obj_create(p, 2, 1);
    assert_non_null(r);
    size_t n = vo_robust_obj_n(r), w = vo_robust_obj_width(r);
    assert_int_equal(n, 8);
    assert_int_equal(w, 5);
    for (int pass = 0; pass < 2; pass++) {
        double *rows = vo_robust_obj_rows(r);
        for (size_t i = 0; i < n; i++) {
            double *row = rows + i * w;
            row[0] = 0.25 + 0.01 * (double)i;      /* objective */
            row[1] = -0.30 + 0.002 * (double)i;    /* g: a mode's depth, well outside */
            row[2] = -0.05;                        /* g: another constraint */
            /* the check: one point of eight 0.4 Hz inside the band (pass 0), none (pass 1) */
            row[3] = pass == 0 && i == 5 ? 0.4 : 0.0;
            row[4] = row[3] <= 0;
        }
        vibopt_objective_result res;
        memset(&res, 0, sizeof res);
        double g[2];
        vibopt_check ck = {0};
        ck.name = "bands";
        ck.bound = "max";
        ck.limit = 0;
        vo_robust_obj_finish(r, &p->robust, &res, g, &ck);
        assert_true(g[0] < 0 && g[1] < 0);      /* the optimiser's g all pass */
        if (pass == 0) {
            assert_true(ck.value > 0.1);        /* mean 0.05 + 1.28 sd 0.141 */
            assert_false(ck.satisfied);
            assert_false(res.feasible);
            assert_true(res.max_violation > 0.1);
        } else {
            assert_true(ck.value == 0 && ck.satisfied);
            assert_true(res.feasible);
            assert_true(res.max_violation == 0);
        }
    }
    vo_robust_obj_free(r);
    vibopt_problem_free(p);
}

static void robust_optimum_should_beat_the_deterministic_on_its_objective(void **state)
{
    (void)state;
    char msg[512], tmp[] = "/tmp/vibopt-test-robust-XXXXXX";
    vibopt_problem *p = load_with(design_yaml, msg, sizeof msg);
    if (!p)
        fail_msg("%s", msg);
    assert_non_null(mkdtemp(tmp));
    vibopt_pipeline_cfg cfg = {0};
    cfg.dir = tmp;
    cfg.no_plots = 1;
    vibopt_pipeline *h = vibopt_pipeline_create(p, &cfg);
    vibopt_status st = vibopt_pipeline_run(h);
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_pipeline_errmsg(h));
    const vibopt_robustness *r = vibopt_pipeline_get(h)->robustness;
    assert_non_null(r);
    assert_true(r->optimised && r->has_det);
    assert_int_equal(r->fresh_samples, 80);
    assert_true(r->robust_objective <= r->det_robust_objective * (1 + 1e-9));
    /* the optimiser's own final objective is the Monte Carlo's of the design it returned */
    double fin = vibopt_pipeline_get(h)->opt->final.objective;
    assert_true(fabs(r->robust_objective - fin) <= 1e-12 * fabs(fin));
    for (size_t k = 0; k < r->nyields; k++)
        assert_true(r->yields[k].fresh >= 0 && r->yields[k].det >= 0 && r->yields[k].det_fresh >= 0);
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reader_should_take_tolerances_in_file_units),
        cmocka_unit_test(reader_should_refuse_bad_robust_blocks),
        cmocka_unit_test(bounce_squared_should_follow_the_sample_rates),
        cmocka_unit_test(bounce_squared_should_match_the_law_on_a_large_sample),
        cmocka_unit_test(yield_should_be_full_without_scatter),
        cmocka_unit_test(monte_carlo_shock_should_run_on_the_dynamic_rates),
        cmocka_unit_test(robust_objective_should_equal_the_monte_carlo),
        cmocka_unit_test(same_seed_should_give_the_same_numbers),
        cmocka_unit_test(robust_feasibility_should_follow_the_printed_checks),
        cmocka_unit_test(robust_optimum_should_beat_the_deterministic_on_its_objective),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
