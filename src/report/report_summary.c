/* report/report_summary.c: the executive summary at the top of the report (issue 25 item 5):
 * one table of the final design's headline numbers against their targets, with pass/fail,
 * each row left out (and named below the table) when its input is missing. */
#include <math.h>
#include <string.h>
#include "vibopt/harmonic.h"
#include "vibopt/modal.h"
#include "vibopt/robust.h"
#include "vibopt/shock.h"
#include "vibopt/static.h"
#include "vibopt/tra.h"
#include "model/spec.h"
#include "report/report_impl.h"

typedef struct vo_sum {
    vo_doc *d;
    char missing[1024];   /* the rows left out, "; "-separated */
} vo_sum;

static void row(vo_sum *s, const char *item, const char *value, const char *target,
                const char *verdict)
{
    vo_doc_cell(s->d, "%s", item);
    vo_doc_cell(s->d, "%s", value);
    vo_doc_cell(s->d, "%s", target);
    vo_doc_cell(s->d, "%s", verdict);
    vo_doc_row(s->d);
}

static void left_out(vo_sum *s, const char *what)
{
    size_t n = strlen(s->missing);
    snprintf(s->missing + n, sizeof s->missing - n, "%s%s", n ? "; " : "", what);
}

static const char *pf(int ok) { return ok ? "pass" : "FAIL"; }

/* The frequency constraint of p (NULL when none). */
static const vo_constraint *cons_of(const vibopt_problem *p, vibopt_cons kind)
{
    for (size_t i = 0; p->design.present && i < p->design.ncons; i++)
        if (p->design.cons[i].kind == kind)
            return &p->design.cons[i];
    return NULL;
}

static void modes_rows(vo_sum *s, const vibopt_problem *p, const vibopt_modes *m)
{
    const vo_constraint *c = cons_of(p, VIBOPT_CONS_FREQUENCY);
    char v[64], t[64];
    if (!m || m->n == 0) {
        left_out(s, "lowest and highest mode (no modes)");
        return;
    }
    if (!c || !c->has_min) {
        left_out(s, "lowest mode against the window (no frequency min: in the constraints)");
    } else {
        snprintf(v, sizeof v, "%.4g Hz", m->freq_hz[0]);
        snprintf(t, sizeof t, ">= %.4g Hz", c->min);
        row(s, "lowest mode", v, t, pf(m->freq_hz[0] >= c->min));
    }
    if (!c || !c->has_max) {
        left_out(s, "highest mode against the window (no frequency max: in the constraints)");
    } else {
        double hi = m->freq_hz[m->n - 1];
        snprintf(v, sizeof v, "%.4g Hz", hi);
        snprintf(t, sizeof t, "<= %.4g Hz", c->max);
        row(s, "highest mode", v, t, pf(hi <= c->max));
    }
}

static void roll_row(vo_sum *s, const vibopt_problem *p, const vibopt_analysis *a,
                     const vibopt_modes *m)
{
    const vibopt_tra *tra = vibopt_analysis_tra(a);
    if (!tra || !m || tra->roll_mode == 0 || tra->roll_mode > m->n || !m->decoupling) {
        left_out(s, "roll-mode decoupling (no engine: block, so no torque roll axis)");
        return;
    }
    const vo_constraint *c = cons_of(p, VIBOPT_CONS_DECOUPLING);
    double dc = m->decoupling[tra->roll_mode - 1];
    char v[96], t[64];
    snprintf(v, sizeof v, "%.1f %% (mode %zu, %.4g Hz)", 100 * dc, tra->roll_mode,
             m->freq_hz[tra->roll_mode - 1]);
    if (c && c->has_min) {
        snprintf(t, sizeof t, ">= %.1f %%", 100 * c->min);
        row(s, "roll-mode decoupling", v, t, pf(dc >= c->min));
    } else
        row(s, "roll-mode decoupling", v, "no target (no decoupling min:)", "-");
}

static void static_row(vo_sum *s, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_static *w = vibopt_analysis_static(a);
    double best = -1;
    size_t bl = 0, bm = 0;
    for (size_t l = 0; w && l < p->nloads; l++) {
        const vibopt_static_case *sc = vibopt_static_get(w, l);
        for (size_t i = 0; sc && i < p->nmounts; i++)
            for (int x = 0; sc->mounts[i].has_travel && x < 3; x++) {
                double u = sc->mounts[i].travel_used[x];
                u = isnan(u) ? 0 : fabs(u); /* an axis without a limit: none used */
                if (u > best) {
                    best = u;
                    bl = l;
                    bm = i;
                }
            }
    }
    if (best < 0) {
        left_out(s, "static (WOT) travel used (no load case, or no mount with travel:)");
        return;
    }
    char v[192];
    snprintf(v, sizeof v, "%.1f %% (%s, mount %s)", 100 * best, p->loads[bl].name,
             p->mounts[bm].name);
    row(s, "static travel used (load cases, WOT)", v, "<= 100 %", pf(best <= 1));
}

static void shock_row(vo_sum *s, const vibopt_problem *p, const vibopt_analysis *a)
{
    const vibopt_shock *w = p->nshocks ? vibopt_analysis_shock(a) : NULL;
    double best = -1;
    size_t bs = 0;
    int any_travel = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        any_travel |= p->mounts[i].has_travel;
    for (size_t k = 0; w && any_travel && k < p->nshocks; k++) {
        const vibopt_shock_result *r = vibopt_shock_get(w, k);
        double used = r && r->valid ? r->max_travel_used : -1;
        if (isnan(used)) /* mounts with travel, no axis with a limit: none used */
            used = 0;
        if (used > best) {
            best = used;
            bs = k;
        }
    }
    if (best < 0) {
        left_out(s, "shock travel used (no shock, or no mount with travel:)");
        return;
    }
    char v[160];
    snprintf(v, sizeof v, "%.1f %% (%s)", 100 * best, p->shocks[bs].name);
    row(s, "shock travel used", v, "<= 100 %", pf(best <= 1));
}

/* The largest mount force at the idle firing frequency over the harmonic cases whose sweep
 * covers it, each mount's force the norm of its axis amplitudes interpolated linearly. */
static void idle_row(vo_sum *s, const vibopt_problem *p, const vibopt_analysis *a)
{
    double fi;
    const vibopt_harmonic *w = p->nharmonics ? vibopt_analysis_harmonic(a) : NULL;
    if (!vo_idle_firing_hz(p, &fi) || !w) {
        left_out(s, "idle mount forces (no engine idle speed, or no harmonic case)");
        return;
    }
    double best = -1;
    size_t bh = 0, bm = 0;
    for (size_t h = 0; h < p->nharmonics; h++) {
        const vibopt_harmonic_result *r = vibopt_harmonic_get(w, h);
        if (!r || !r->valid || r->npoints < 2 || fi < r->freq_hz[0] ||
            fi > r->freq_hz[r->npoints - 1])
            continue;
        size_t j = 0;
        while (j + 2 < r->npoints && r->freq_hz[j + 1] < fi)
            j++;
        double t = (fi - r->freq_hz[j]) / (r->freq_hz[j + 1] - r->freq_hz[j]);
        for (size_t i = 0; i < r->nmounts; i++) {
            double f2 = 0;
            for (int x = 0; x < 3; x++) {
                double f0 = r->force[j * 3 * r->nmounts + 3 * i + (size_t)x];
                double f1 = r->force[(j + 1) * 3 * r->nmounts + 3 * i + (size_t)x];
                double fx = f0 + t * (f1 - f0);
                f2 += fx * fx;
            }
            if (sqrt(f2) > best) {
                best = sqrt(f2);
                bh = h;
                bm = i;
            }
        }
    }
    if (best <= 0) {
        left_out(s, "idle mount forces (no harmonic sweep covers the idle firing frequency)");
        return;
    }
    char v[224];
    snprintf(v, sizeof v, "%.1f dB re 1 N (%.4g N, mount %s, %s at %.4g Hz)",
             20 * log10(best), best, p->mounts[bm].name, p->harmonics[bh].name, fi);
    row(s, "largest idle mount force", v, "no target", "-");
}

static void yield_rows(vo_sum *s, const vibopt_robustness *rb)
{
    if (!rb || rb->nyields == 0) {
        left_out(s, "yields (no tolerances: with constraints)");
        return;
    }
    double target = rb->optimised ? rb->yield_target : -1;
    for (size_t i = 0; i < rb->nyields; i++) {
        const vibopt_robust_yield *y = &rb->yields[i];
        double v = y->fresh >= 0 ? y->fresh : y->yield;
        char item[160], val[64], t[64];
        snprintf(item, sizeof item, "yield: %s", y->name);
        snprintf(val, sizeof val, "%.1f %%", 100 * v);
        if (target > 0) {
            snprintf(t, sizeof t, ">= %.1f %%", 100 * target);
            row(s, item, val, t, pf(!y->yield_short));
        } else
            row(s, item, val, "no target (no robust: yield)", "-");
    }
}

static void feasible_row(vo_sum *s, const vo_rep *r)
{
    const vibopt_optimize_result *o = r->opt;
    if (!o) {
        left_out(s, r->p[0]->design.present ? "feasibility (analysed as written: not optimised)"
                                             : "feasibility (no design: section)");
        return;
    }
    char why[512] = "";
    size_t n = 0;
    for (size_t i = 0; i < o->final.nchecks && n < sizeof why; i++) {
        const vibopt_check *c = &o->final.checks[i];
        if (!c->satisfied)
            n += (size_t)snprintf(why + n, sizeof why - n, "%s%s %s%s%s", n ? ", " : "",
                                  c->name, c->bound, c->subject ? " " : "",
                                  c->subject ? c->subject : "");
    }
    if (n >= sizeof why)
        n = sizeof why - 1;
    const char *v = r->run->feasible ? "feasible" : "infeasible";
    char t[560];
    if (r->run->feasible)
        snprintf(t, sizeof t, "every constraint holds");
    else if (why[0])
        snprintf(t, sizeof t, "violated: %s", why);
    else
        snprintf(t, sizeof t, "a robust yield falls short");
    row(s, "design", v, t, pf(r->run->feasible));
}

void vo_rep_summary(vo_rep *r, vo_doc *d)
{
    size_t k = r->ndesigns - 1;
    const vibopt_problem *p = r->p[k];
    const vibopt_analysis *a = r->a[k];
    const vibopt_modes *m = vibopt_analysis_modes(a);
    vo_sum s = {d, ""};
    static const char *const head[] = {"item", "value", "target", "pass/fail", NULL};
    vo_doc_heading(d, 1, "summary", "Executive summary");
    vo_doc_table_head(d, head);
    modes_rows(&s, p, m);
    roll_row(&s, p, a, m);
    static_row(&s, p, a);
    shock_row(&s, p, a);
    idle_row(&s, p, a);
    yield_rows(&s, r->run->robustness);
    feasible_row(&s, r);
    vo_doc_table_end(d);
    vo_doc_para(d, "Values of the %s. Forces in dB are 20 log10(F / 1 N), F the largest "
                   "mount's force amplitude at the idle firing frequency (the norm of its u v w "
                   "amplitudes).",
                r->ndesigns > 1 ? "optimised design" : "design as written");
    if (s.missing[0])
        vo_doc_para(d, "Left out for want of input: %s.", s.missing);
}
