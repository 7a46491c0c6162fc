/* report/report_modes.c: report sections on modes and KED, centre of stiffness and statics. */
#include <math.h>
#include <string.h>
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

#define MM 1e3
#define DEG (180.0 / VO_PI)

static void modes_table(const vibopt_problem *p, const vibopt_modes *m, vo_doc *d)
{
    char lab[160];
    vo_doc_table(d);
    vo_doc_cell(d, "mode");
    vo_doc_cell(d, "frequency (Hz)");
    vo_doc_cell(d, "CPM");
    vo_doc_cell(d, "dominant DOF");
    vo_doc_cell(d, "decoupling (%%)");
    vo_doc_row(d);
    for (size_t i = 0; i < m->n; i++) {
        vo_dof_label(p, m->dominant[i], lab, sizeof lab);
        vo_doc_cell(d, "%zu", i + 1);
        vo_doc_cell(d, "%.3f", m->freq_hz[i]);
        vo_doc_cell(d, "%.0f", 60 * m->freq_hz[i]);
        vo_doc_cell(d, "%s", lab);
        vo_doc_cell(d, "%.1f", 100 * m->decoupling[i]);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

static void ked_table(const vibopt_problem *p, const vibopt_modes *m, vo_doc *d)
{
    char lab[160];
    size_t n = m->n;
    vo_doc_table(d);
    vo_doc_cell(d, "DOF \\ mode (Hz)");
    for (size_t i = 0; i < n; i++)
        vo_doc_cell(d, "%.2f", m->freq_hz[i]);
    vo_doc_row(d);
    for (size_t k = 0; k < n; k++) {
        vo_dof_label(p, k, lab, sizeof lab);
        vo_doc_cell(d, "%s", lab);
        for (size_t i = 0; i < n; i++)
            vo_doc_cell(d, "%.1f", 100 * m->ked[i * n + k]);
        vo_doc_row(d);
    }
    vo_doc_table_end(d);
}

void vo_rep_modes(vo_rep *r, vo_doc *d)
{
    char title[128];
    vo_doc_heading(d, 1, "modes", "Modes, decoupling and kinetic energy distribution");
    vo_doc_para(d, "Undamped modes of K phi = w^2 M phi. Decoupling is the largest share of a "
                "mode's kinetic energy in one DOF; the KED table gives every share in %%.");
    for (size_t k = r->ndesigns; k-- > 0;) {
        const vibopt_modes *m = vibopt_analysis_modes(r->a[k]);
        snprintf(title, sizeof title, "Modes (%s)", r->label[k]);
        vo_doc_heading(d, 2, k ? "modes-after" : "modes-design", title);
        modes_table(r->p[k], m, d);
        snprintf(title, sizeof title, "Kinetic energy distribution (%s), %%", r->label[k]);
        vo_doc_heading(d, 3, k ? "ked-after" : "ked-design", title);
        ked_table(r->p[k], m, d);
    }
    vo_rep_plot(r, d, vo_plot_freqmap, 0, "plot-frequency-map.svg",
                "Natural frequencies (markers, labelled with their dominant DOF) against the "
                "idle and cruise excitation bands (dark), their margins (light) and the "
                "frequency window (green dashes).");
    vo_rep_plot(r, d, vo_plot_ked, 0, "plot-ked.svg",
                "Kinetic energy distribution: share (%) of each mode's energy per DOF.");
}

void vo_rep_cos(vo_rep *r, vo_doc *d)
{
    vo_doc_heading(d, 1, "cos", "Centre of stiffness versus centre of gravity");
    const char *const h[] = {"body", "design", "COG x (mm)", "y", "z", "CoS x (mm)", "y", "z",
                             "distance (mm)", NULL};
    vo_doc_table_head(d, h);
    for (size_t b = 0; b < r->p[0]->nbodies; b++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_cos *c = vibopt_analysis_cos(r->a[k], b);
            const vo_body *y = &r->p[k]->bodies[b];
            vo_doc_cell(d, "%s", y->name);
            vo_doc_cell(d, "%s", r->label[k]);
            for (int i = 0; i < 3; i++)
                vo_doc_cell(d, "%.1f", MM * y->cog[i]);
            for (int i = 0; i < 4; i++) {
                double v = i < 3 ? c->position[i] : c->distance;
                if (c->ok)
                    vo_doc_cell(d, "%.1f", MM * v);
                else
                    vo_doc_cell(d, "undefined");
            }
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

static void static_bodies(const vo_rep *r, size_t lc, vo_doc *d)
{
    const char *const h[] = {"body", "design", "x (mm)", "y", "z", "rx (deg)", "ry", "rz",
                             "tilt (deg)", NULL};
    vo_doc_table_head(d, h);
    for (size_t b = 0; b < r->p[0]->nbodies; b++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_static_case *c = vibopt_static_case_get(vibopt_analysis_static(r->a[k]),
                                                                 lc);
            const vibopt_static_body *y = &c->bodies[b];
            vo_doc_cell(d, "%s", r->p[k]->bodies[b].name);
            vo_doc_cell(d, "%s", r->label[k]);
            for (int i = 0; i < 3; i++)
                vo_doc_cell(d, "%.3f", MM * y->translation[i]);
            for (int i = 0; i < 3; i++)
                vo_doc_cell(d, "%.4f", DEG * y->rotation[i]);
            vo_doc_cell(d, "%.4f", DEG * y->tilt);
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

static void static_mounts(const vo_rep *r, size_t lc, vo_doc *d)
{
    const char *const h[] = {"mount", "design", "deflection u (mm)", "v", "w", "force u (N)",
                             "v", "w", "of travel (%)", NULL};
    vo_doc_table_head(d, h);
    for (size_t m = 0; m < r->p[0]->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_static_case *c = vibopt_static_case_get(vibopt_analysis_static(r->a[k]),
                                                                 lc);
            const vibopt_static_mount *y = &c->mounts[m];
            const vo_mount *mt = &r->p[k]->mounts[m];
            vo_doc_cell(d, "%s", mt->name);
            vo_doc_cell(d, "%s", r->label[k]);
            for (int i = 0; i < 3; i++)
                vo_doc_cell(d, "%.3f", MM * y->deflection[i]);
            for (int i = 0; i < 3; i++)
                vo_doc_cell(d, "%.1f", y->force[i]);
            double use = 0;
            for (int i = 0; i < 3; i++)
                if (mt->has_travel && mt->travel[i] > 0)
                    use = fmax(use, fabs(y->deflection[i]) / mt->travel[i]);
            if (mt->has_travel)
                vo_doc_cell(d, "%.0f", 100 * use);
            else
                vo_doc_cell(d, "-");
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

void vo_rep_static(vo_rep *r, vo_doc *d)
{
    char title[160], id[32];
    vo_doc_heading(d, 1, "static", "Static deflection, tilt and mount deflections");
    if (!r->p[0]->nloads) {
        vo_doc_para(d, "No load cases.");
        return;
    }
    for (size_t lc = 0; lc < r->p[0]->nloads; lc++) {
        snprintf(title, sizeof title, "Load case %s", r->p[0]->loads[lc].name);
        snprintf(id, sizeof id, "static-%zu", lc + 1);
        vo_doc_heading(d, 2, id, title);
        static_bodies(r, lc, d);
        static_mounts(r, lc, d);
    }
}
