/* report/report_sensitivity.c: the report's sensitivity section (contract 12.1): the
 * largest elasticity of every metric in words, the table of elasticities and their heat
 * map. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "report/report_impl.h"
#include "vibopt/sensitivity.h"

/* A metric's name in words: "mode 1 frequency", "largest deflection under weight", ... */
static void metric_words(const char *name, char *buf, size_t len)
{
    size_t r;
    char rest[160];
    const char *dot = strrchr(name, '.');
    if (sscanf(name, "mode%zu.%159s", &r, rest) == 2)
        snprintf(buf, len, "mode %zu %s", r, strcmp(rest, "frequency_hz") == 0 ? "frequency"
                                                                             : "decoupling");
    else if (strcmp(name, "tra.roll_mode_angle") == 0)
        snprintf(buf, len, "the roll mode's angle to the torque roll axis");
    else if (dot && strncmp(name, "static.", 7) == 0)
        snprintf(buf, len, "the largest %s under %.*s",
                 strcmp(dot, ".max_deflection") == 0 ? "deflection" : "travel use",
                 (int)(dot - name - 7), name + 7);
    else if (dot && strncmp(name, "order.", 6) == 0)
        snprintf(buf, len, "the peak mount force of order sweep %.*s", (int)(dot - name - 6),
                 name + 6);
    else
        snprintf(buf, len, "%s", name);
}

/* "mode 1 frequency depends most on rear-left w rate: +0.48." per metric. */
static void sentences(vo_doc *d, const vibopt_sensitivity_result *s)
{
    for (size_t i = 0; i < s->nmetrics; i++) {
        char words[200];
        size_t best = s->nparams;
        metric_words(s->metrics[i], words, sizeof words);
        if (strncmp(words, "the ", 4) == 0) /* a sentence's first word */
            words[0] = 'T';
        for (size_t j = 0; j < s->nparams; j++) {
            double e = s->elasticity[i * s->nparams + j];
            if (isfinite(e) && (best == s->nparams ||
                                fabs(e) > fabs(s->elasticity[i * s->nparams + best])))
                best = j;
        }
        if (best == s->nparams)
            vo_doc_para(d, "%s is 0 here: it has no elasticity.", words);
        else
            vo_doc_para(d, "%s depends most on %s: %+.2f.", words, s->param_labels[best],
                        s->elasticity[i * s->nparams + best]);
    }
}

static void elasticity_table(vo_doc *d, const vibopt_sensitivity_result *s)
{
    vo_doc_table(d);
    vo_doc_cell(d, "metric");
    for (size_t j = 0; j < s->nparams; j++)
        vo_doc_cell(d, "%s", s->param_labels[j]);
    vo_doc_row(d);
    for (size_t i = 0; i < s->nmetrics; i++) {
        vo_doc_cell(d, "%s", s->metrics[i]);
        for (size_t j = 0; j < s->nparams; j++) {
            double e = s->elasticity[i * s->nparams + j];
            if (isfinite(e))
                vo_doc_cell(d, "%+.3f", e);
            else
                vo_doc_cell(d, "-");
        }
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_sensitivity(vo_rep *r, vo_doc *d)
{
    const vibopt_sensitivity_result *s = r->run->sensitivity;
    if (!s)
        return;
    vo_doc_heading(d, 1, "sensitivity", "Sensitivity");
    vo_doc_para(d, "Elasticities (p / m) dm/dp of the %s design's metrics: the relative change "
                "of a metric per relative change of a parameter (+0.5: 1 %% more of the "
                "parameter gives 0.5 %% more of the metric). Derivatives in SI in "
                "results.json and sensitivity.csv; '-' where the metric is 0.",
                r->ndesigns > 1 ? "optimised" : "given");
    sentences(d, s);
    elasticity_table(d, s);
    vo_rep_plot(r, d, vo_plot_sensitivity, 0, "plot-sensitivity.svg",
                "Elasticities of every metric (rows) to every parameter (columns); blue "
                "negative, red positive, grey: the metric is 0.");
}
