/* report/report_modes.c: report sections on modes and KED, centre of stiffness and statics. */
#include <math.h>
#include <string.h>
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

/* "inside idle band (order 2): 21.25 - 32.58 Hz" for a mode in a forbidden band, else "-";
 * every such mode is flagged, whether or not a bands constraint asks for it. */
static void band_cell(const vo_rep *r, double f, vo_doc *d)
{
    static const char *const names[3] = {"idle", "cruise", "avoid"};
    size_t b;
    if (!vo_band_containing(r->bands, r->nbands, f, &b)) {
        vo_doc_cell(d, "-");
        return;
    }
    const vo_band *x = &r->bands[b];
    if (x->kind == 2)
        vo_doc_cell(d, "inside avoid band %.2f - %.2f Hz", x->flo, x->fhi);
    else
        vo_doc_cell(d, "inside %s band (order %g) %.2f - %.2f Hz", names[x->kind], x->order,
                    x->flo, x->fhi);
}

static void modes_table(const vo_rep *r, const vibopt_problem *p, const vibopt_modes *m,
                        vo_doc *d)
{
    char lab[160];
    vo_doc_table(d);
    vo_doc_cell(d, "mode");
    vo_doc_cell(d, "frequency (Hz)");
    vo_doc_cell(d, "CPM");
    if (m->dynamic) /* README 'Dynamic rates': the same mode on the static rates */
        vo_doc_cell(d, "at static rates (Hz)");
    vo_doc_cell(d, "dominant DOF");
    vo_doc_cell(d, "decoupling (%%)");
    vo_doc_cell(d, "forbidden band");
    vo_doc_row(d);
    for (size_t i = 0; i < m->n; i++) {
        vo_dof_label(p, m->dominant[i], lab, sizeof lab);
        vo_doc_cell(d, "%zu", i + 1);
        vo_doc_cell(d, "%.3f", m->freq_hz[i]);
        vo_doc_cell(d, "%.0f", 60 * m->freq_hz[i]);
        if (m->dynamic)
            vo_doc_cell(d, "%.3f", m->static_rate_hz[i]);
        vo_doc_cell(d, "%s", lab);
        vo_doc_cell(d, "%.1f", 100 * m->decoupling[i]);
        band_cell(r, m->freq_hz[i], d);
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
                "mode's kinetic energy in one DOF; the KED table gives every share in %%. "
                "Small negative shares come from the products of inertia (the energy of two "
                "coupled DOFs is split between them by the off-diagonal mass terms); each "
                "mode's shares still sum to 100 %%. A mode inside a forbidden band is marked "
                "with the band, whether or not a bands constraint is set.");
    for (size_t k = r->ndesigns; k-- > 0;) {
        const vibopt_modes *m = vibopt_analysis_modes(r->a[k]);
        snprintf(title, sizeof title, "Modes (%s)", r->label[k]);
        vo_doc_heading(d, 2, k ? "modes-after" : "modes-design", title);
        modes_table(r, r->p[k], m, d);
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

void vo_rep_stiffness_centres(vo_rep *r, vo_doc *d)
{
    vo_doc_heading(d, 1, "cos", "Centre of stiffness versus centre of gravity");
    const char *const h[] = {"body", "design", "COG x (@L)", "y", "z", "CoS x (@L)", "y", "z",
                             "distance (@L)", NULL};
    vo_rep_head(d, r->p[0], h);
    for (size_t b = 0; b < r->p[0]->nbodies; b++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(r->a[k], b);
            const vo_body *y = &r->p[k]->bodies[b];
            vo_doc_cell(d, "%s", y->name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, r->p[0], VO_Q_LENGTH, y->cog, VO_RES_LEN);
            for (int i = 0; i < 4; i++) {
                double v = i < 3 ? c->position[i] : c->distance;
                if (c->ok)
                    vo_rep_cell(d, r->p[0], VO_Q_LENGTH, v, VO_RES_LEN);
                else
                    vo_doc_cell(d, "undefined");
            }
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

/* The centre of rotation, or "pure translation" when the solver has none (no rotation, or
 * a point farther than 1000 L from the COG: README, "Static load cases"). */
static void center_cell(const vibopt_problem *p, const vibopt_static_body *y, vo_doc *d)
{
    char c[3][32];
    if (!y->has_center_of_rotation) {
        vo_doc_cell(d, "pure translation");
        return;
    }
    for (int i = 0; i < 3; i++)
        vo_rep_num(c[i], sizeof c[i], p, VO_Q_LENGTH, y->center_of_rotation[i], VO_RES_LEN);
    vo_doc_cell(d, "[%s, %s, %s]", c[0], c[1], c[2]);
}

static void static_bodies(const vo_rep *r, size_t lc, vo_doc *d)
{
    const char *const h[] = {"body", "design", "x (@L)", "y", "z", "rx (@A)", "ry", "rz",
                             "tilt (@A)", "centre of rotation (@L)", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t b = 0; b < r->p[0]->nbodies; b++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(r->a[k]),
                                                                 lc);
            const vibopt_static_body *y = &c->bodies[b];
            vo_doc_cell(d, "%s", r->p[k]->bodies[b].name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_LENGTH, y->translation, VO_RES_FINE);
            vo_rep_cells3(d, p, VO_Q_ANGLE, y->rotation, VO_RES_ANGLE);
            vo_rep_cell(d, p, VO_Q_ANGLE, y->tilt, VO_RES_ANGLE);
            center_cell(p, y, d);
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

/* Per axis the signed travel used (%, the side named "compression" or "extension" where
 * mount mt knows which side compresses, "FAIL" beyond 100 %), then pass/FAIL over the axes
 * (fail: a failure found elsewhere, e.g. on the other side); "-" for an axis or a mount
 * without limits, or where the side reached has none (has[i] 0). */
void vo_rep_travel_cells(vo_doc *d, const vo_mount *mt, int has_travel, const vo_travel *t,
                         const double *used, const int *has, int fail)
{
    for (int i = 0; i < 3; i++) {
        if (!has_travel || (t->lo[i] == 0 && t->hi[i] == 0) || !has[i]) {
            vo_doc_cell(d, "-");
            continue;
        }
        int over = fabs(used[i]) > 1;
        double v = 100 * used[i];
        fail |= over;
        int named = vo_mount_compression(mt, i) && fabs(v) >= 0.5;
        vo_doc_cell(d, "%.0f%s%s%s", fabs(v) < 0.5 ? 0.0 : v, named ? " " : "",
                    named ? vo_travel_side(mt, i, v) : "", over ? " FAIL" : "");
    }
    vo_doc_cell(d, "%s", !has_travel ? "-" : fail ? "FAIL" : "pass");
}

static void static_mounts(const vo_rep *r, size_t lc, vo_doc *d)
{
    const char *const h[] = {"mount", "design", "deflection u (@L)", "v", "w", "force u (@F)",
                             "v", "w", "travel used u (%)", "v", "w", "within travel", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t m = 0; m < r->p[0]->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(r->a[k]),
                                                                 lc);
            const vibopt_static_mount *y = &c->mounts[m];
            const vo_mount *mt = &r->p[k]->mounts[m];
            vo_doc_cell(d, "%s", mt->name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_LENGTH, y->deflection, VO_RES_FINE);
            vo_rep_cells3(d, p, VO_Q_FORCE, y->force, 0.1);
            int has[3];
            for (int i = 0; i < 3; i++) /* "-" where the side reached has no limit */
                vo_travel_used(&mt->limits, i, y->deflection[i], &has[i]);
            vo_rep_travel_cells(d, mt, y->has_travel, &mt->limits, y->travel_used, has, 0);
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

/* The tangent rates of the mounts with a force-deflection curve at this load case's
 * equilibrium (no table for a linear model) and the Newton steps of each design. */
static void static_tangents(const vo_rep *r, size_t lc, vo_doc *d)
{
    const char *const h[] = {"mount", "design", "tangent ku (@K)", "kv", "kw", NULL};
    const vibopt_problem *p = r->p[0];
    int any = 0;
    for (size_t m = 0; m < p->nmounts; m++)
        any |= p->mounts[m].nonlinear;
    if (!any)
        return;
    for (size_t k = 0; k < r->ndesigns; k++) {
        size_t it = vibopt_static_get(vibopt_analysis_static(r->a[k]), lc)->iterations;
        vo_doc_para(d, "%s: nonlinear equilibrium in %zu Newton step%s.", r->label[k], it,
                    it == 1 ? "" : "s");
    }
    vo_rep_head(d, p, h);
    for (size_t m = 0; m < p->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns && p->mounts[m].nonlinear; k++) {
            const vibopt_static_case *c = vibopt_static_get(vibopt_analysis_static(r->a[k]), lc);
            vo_doc_cell(d, "%s", r->p[k]->mounts[m].name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_STIFFNESS, c->mounts[m].tangent_stiffness, 1);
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
        static_tangents(r, lc, d);
    }
}
