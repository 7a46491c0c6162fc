/* study_write.c: study.csv (SI) and study.html / study.md comparing the variants. */
#include <math.h>
#include <string.h>
#include "vibopt/objective.h"
#include "report/report_impl.h"
#include "study/study_impl.h"

static const char *status_text(const vibopt_study_variant *v)
{
    if (v->status == VIBOPT_OK)
        return v->feasible ? "feasible" : "infeasible";
    if (v->status == VIBOPT_EINFEASIBLE)
        return "infeasible";
    return "failed";
}

/* A CSV number field, empty when the figure does not apply (no shock, no harmonic). */
static void csv_num(FILE *f, const char *sep, double v)
{
    if (isfinite(v))
        fprintf(f, "%s%.6g", sep, v);
    else
        fputs(sep, f);
}

static vibopt_status write_csv(const vibopt_study_result *r, const char *dir, char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, "study.csv", err);
    if (st != VIBOPT_OK)
        return st;
    fprintf(o.f, "variant,status,optimised,feasible,objective_initial,objective_final,"
            "evaluations,binding,binding_margin,f_min_hz,f_max_hz,min_decoupling,"
            "max_static_deflection_m,max_tilt_rad,shock_utilisation,transmissibility,"
            "resumed,report\n");
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        fprintf(o.f, "%s,%s,%d,%d,%.10g,%.10g,%zu,%s,%.6g,%.10g,%.10g,%.6g,%.6g,%.6g",
                v->name, status_text(v), v->optimised, v->feasible, v->objective_initial,
                v->objective_final, v->evaluations, v->binding, v->binding_margin,
                v->f_min_hz, v->f_max_hz, v->min_decoupling, v->max_deflection, v->max_tilt);
        csv_num(o.f, ",", v->shock_utilisation);
        csv_num(o.f, ",", v->transmissibility);
        fprintf(o.f, ",%d,%s\n", v->skipped, v->report);
    }
    return vo_outfile_commit(&o, err);
}

/* A number cell, "-" when not applicable. */
static void num(vo_doc *d, const char *fmt, double v)
{
    if (isfinite(v))
        vo_doc_cell(d, fmt, v);
    else
        vo_doc_cell(d, "-");
}

static void variants_table(vo_doc *d, const vibopt_study_result *r)
{
    static const char *const h[] = {"variant", "feasible", "objective as given",
                                    "objective optimised", "evaluations", "binds",
                                    "margin (%)", "f min (Hz)", "f max (Hz)",
                                    "min decoupling (%)", "static deflection (mm)",
                                    "tilt (deg)", "shock (% of travel)", "transmissibility",
                                    "report", NULL};
    vo_doc_table_head(d, h);
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        vo_doc_cell(d, "%s", v->name);
        vo_doc_cell(d, "%s", v->status == VIBOPT_OK || v->status == VIBOPT_EINFEASIBLE
                                 ? (v->feasible ? "yes" : "no") : "failed");
        num(d, "%.4g", v->objective_initial);
        num(d, "%.4g", v->objective_final);
        vo_doc_cell(d, "%zu", v->evaluations);
        vo_doc_cell(d, "%s", v->binding);
        num(d, "%.1f", 100 * v->binding_margin);
        num(d, "%.2f", v->f_min_hz);
        num(d, "%.2f", v->f_max_hz);
        num(d, "%.1f", 100 * v->min_decoupling);
        num(d, "%.3f", 1e3 * v->max_deflection);
        num(d, "%.3f", 180 / VO_PI * v->max_tilt);
        num(d, "%.1f", 100 * v->shock_utilisation);
        num(d, "%.3f", v->transmissibility);
        vo_doc_cell(d, "%s", v->report);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
    for (size_t i = 0; i < r->nvariants; i++) {
        const vibopt_study_variant *v = &r->variants[i];
        char text[160];
        snprintf(text, sizeof text, "Report of variant %s%s", v->name,
                 v->skipped ? " (from an earlier run)" : "");
        if (v->message[0])
            vo_doc_para(d, "%s: %s", v->name, v->message);
        else
            vo_doc_link(d, v->report, text);
    }
}

static void pareto_table(vo_doc *d, const vibopt_study_result *r)
{
    vo_doc_table(d);
    vo_doc_cell(d, "point");
    vo_doc_cell(d, "epsilon");
    vo_doc_cell(d, "%s", vibopt_term_name(r->pareto_x));
    vo_doc_cell(d, "%s", vibopt_term_name(r->pareto_y));
    vo_doc_cell(d, "feasible");
    for (size_t j = 0; j < r->nvars; j++)
        vo_doc_cell(d, "%s", r->var_names[j]);
    vo_doc_row(d);
    for (size_t i = 0; i < r->npoints; i++) {
        const vibopt_study_point *p = &r->points[i];
        vo_doc_cell(d, "%zu", i + 1);
        vo_doc_cell(d, "%.4g", p->epsilon);
        vo_doc_cell(d, "%.4g", p->x);
        vo_doc_cell(d, "%.4g", p->y);
        vo_doc_cell(d, "%s", p->feasible ? "yes" : "no");
        for (size_t j = 0; j < r->nvars; j++)
            vo_doc_cell(d, "%.5g", p->vars[j]);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void plot(vo_doc *d, vibopt_status st, const char *file, const char *caption,
                 const char *err, vibopt_status *first)
{
    if (st == VIBOPT_OK) {
        vo_doc_plot(d, file, caption);
        return;
    }
    vo_doc_para(d, "(plot %s could not be drawn: %s)", file, err);
    if (*first == VIBOPT_OK)
        *first = st;
}

static void body(vo_doc *d, const vibopt_study_result *r, const char *dir, int plots,
                 vibopt_status *pst, char *err)
{
    vo_doc_begin(d, "vibopt trade study");
    if (r->interrupted)
        vo_doc_para(d, "Interrupted: only the variants listed as finished ran; rerun with "
                    "--resume to complete the study.");
    vo_doc_heading(d, 1, "variants", "Variants");
    vo_doc_para(d, "Each variant is the problem file with its overrides, optimised when it "
                "has a design section. 'binds' is the constraint with the least margin.");
    variants_table(d, r);
    if (plots && r->nvariants)
        plot(d, vo_plot_study_variants(r, dir, "plot-study-variants.svg", err),
             "plot-study-variants.svg", "Objective and natural-frequency span per variant.",
             err, pst);
    if (!r->has_pareto)
        return;
    vo_doc_heading(d, 1, "pareto", "Pareto sweep");
    vo_doc_para(d, "Epsilon-constraint method on variant %s: minimise %s subject to every "
                "constraint of the file and %s <= epsilon. Variables in SI (m, rad, or the "
                "stiffness factor); the points are also in pareto.csv.", r->pareto_variant,
                vibopt_term_name(r->pareto_x), vibopt_term_name(r->pareto_y));
    pareto_table(d, r);
    if (plots && r->npoints)
        plot(d, vo_plot_pareto(r, dir, "plot-pareto.svg", err), "plot-pareto.svg",
             "The Pareto front (green: feasible).", err, pst);
}

vibopt_status vo_study_write_pages(const vibopt_study_result *r, const vo_study_def *def,
                                   const char *dir, int plots, char *err)
{
    (void)def;
    vibopt_status st = write_csv(r, dir, err), pst = VIBOPT_OK;
    vo_outfile h, m;
    if (st != VIBOPT_OK || (st = vo_outfile_open(&h, dir, "study.html", err)) != VIBOPT_OK)
        return st;
    if ((st = vo_outfile_open(&m, dir, "study.md", err)) != VIBOPT_OK) {
        vo_outfile_abort(&h);
        return st;
    }
    vo_doc d;
    memset(&d, 0, sizeof d);
    d.html = h.f;
    d.md = m.f;
    d.dir = dir;
    char perr[VO_ERRMSG_MAX] = "";
    body(&d, r, dir, plots, &pst, perr);
    vo_doc_end(&d);
    if ((st = vo_outfile_commit(&h, err)) != VIBOPT_OK) {
        vo_outfile_abort(&m);
        return st;
    }
    if ((st = vo_outfile_commit(&m, err)) != VIBOPT_OK)
        return st;
    if (pst != VIBOPT_OK)
        snprintf(err, VO_ERRMSG_MAX, "%s", perr);
    return pst;
}
