/* report/report_responses.c: report sections on shock peaks against travel and harmonic peaks. */
#include <math.h>
#include <string.h>
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "solve/analysis_impl.h"
#include "report/report_impl.h"
#include "output/summary.h"

/* Per mount axis the extreme of the total deflection, the force and the travel used at
 * that instant and side (contract part three, "One reference state per line"); the other
 * side's share where it is the larger. */
static void shock_mounts(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "extreme u (@L)", "v", "w",
                                    "force there u (@F)", "v", "w", "travel used there u (%)",
                                    "v", "w", "within travel", "other side (%)", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t m = 0; m < r->p[0]->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            vo_shock_extreme e;
            vo_shock_extreme_get(r->p[k], r->shock[k], idx, m, &e);
            const vibopt_shock_mount_peak *pk = &vibopt_shock_get(r->shock[k], idx)->mounts[m];
            const vo_mount *mt = &r->p[k]->mounts[m];
            vo_doc_cell(d, "%s", mt->name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_LENGTH, e.deflection, VO_RES_FINE);
            vo_rep_cells3(d, p, VO_Q_FORCE, e.force, 1.0);
            vo_rep_travel_cells(d, mt, pk->has_travel, &mt->limits, e.used, e.has, e.fail);
            char other[96] = "";
            size_t at = 0;
            for (int a = 0; a < 3 && at < sizeof other; a++)
                if (e.other_has[a] && fabs(e.other_used[a]) > fabs(e.used[a])) {
                    int n = snprintf(other + at, sizeof other - at, "%s%c: %.0f %s",
                                     at ? "; " : "", "uvw"[a], 100 * e.other_used[a],
                                     vo_travel_side(mt, a, e.other_used[a]));
                    at += n > 0 ? (size_t)n : 0;
                }
            vo_doc_cell(d, "%s", other[0] ? other : "-");
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

static void shock_bodies(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"body", "design", "peak x (@L)", "y", "z", "peak rx (@A)",
                                    "ry", "rz", NULL};
    const vibopt_problem *p = r->p[0];
    vo_rep_head(d, p, h);
    for (size_t b = 0; b < r->p[0]->nbodies; b++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_shock_result *s = vibopt_shock_get(r->shock[k], idx);
            vo_doc_cell(d, "%s", r->p[k]->bodies[b].name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, p, VO_Q_LENGTH, s->bodies[b].peak_translation, VO_RES_FINE);
            vo_rep_cells3(d, p, VO_Q_ANGLE, s->bodies[b].peak_rotation, VO_RES_ANGLE);
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

static int all_ok(const int *ok, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!ok[i])
            return 0;
    return 1;
}

void vo_rep_shock(vo_rep *r, vo_doc *d)
{
    char title[160], file[160], id[32];
    vo_doc_heading(d, 1, "shock", "Shock: peak mount deflections against travel");
    if (!r->p[0]->nshocks) {
        vo_doc_para(d, "No shock pulses in this problem.");
        return;
    }
    if (!all_ok(r->shock_ok, r->ndesigns)) {
        vo_doc_para(d, "The shock response could not be computed for every design.");
        return;
    }
    for (size_t i = 0; i < r->p[0]->nshocks; i++) {
        const vo_shock *s = &r->p[0]->shocks[i];
        snprintf(title, sizeof title, "Shock %s", s->name);
        snprintf(id, sizeof id, "shock-%zu", i + 1);
        vo_doc_heading(d, 2, id, title);
        vo_doc_para(d, "Over [0, %.3f s] of the response: per mount axis the extreme of the "
                    "total deflection (the larger in size of its maximum and minimum), the "
                    "force and the travel used at that instant and side, signed by the "
                    "deflection (the side named compression or extension where the mount "
                    "says which side compresses: by default the negative side of w); FAIL "
                    "beyond 100 %% of either side, a larger share of the other side beside.",
                    vibopt_shock_get(r->shock[r->ndesigns - 1], i)->t_end);
        shock_mounts(r, i, d);
        shock_bodies(r, i, d);
        snprintf(file, sizeof file, "plot-shock-%zu.svg", i + 1);
        vo_rep_plot(r, d, vo_plot_shock, i, file,
                    "Mount deflections along u, v, w during the shock, with the travel limits "
                    "(thick horizontal lines); thin grey: the design as given.");
    }
}

static void harmonic_peaks(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"DOF", "design", "peak at (Hz)", "amplitude", "unit", NULL};
    static const char *const ho[] = {"DOF", "design", "peak at (rpm)", "amplitude", "unit",
                                     NULL};
    char lab[160], at[48];
    vo_doc_table_head(d, r->p[0]->harmonics[idx].is_order ? ho : h);
    for (size_t k6 = 0; k6 < 6 * r->p[0]->nbodies; k6++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
            int rot = k6 % 6 >= 3;
            vo_dof_label(r->p[k], k6, lab, sizeof lab);
            vo_doc_cell(d, "%s", lab);
            vo_doc_cell(d, "%s", r->label[k]);
            /* a monotone response peaks at an end of the grid: say so, it is no resonance */
            double fp = x->peaks[k6].frequency_hz;
            const char *end = !(x->peaks[k6].amplitude > 0)      ? " (not excited)"
                              : x->npoints && fp == x->freq_hz[0] ? " (range start)"
                              : x->npoints && fp == x->freq_hz[x->npoints - 1] ? " (range end)"
                                                                               : "";
            vo_doc_cell(d, "%s%s", vo_rep_peak_at(x, fp, at, sizeof at), end);
            vo_quantity q = rot ? VO_Q_ANGLE : VO_Q_LENGTH;
            vo_doc_cell(d, "%.4g", vo_show_value(r->p[0], q, x->peaks[k6].amplitude));
            vo_doc_cell(d, "%s", vo_show_unit(r->p[0], q));
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

static void harmonic_mounts(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "peak force u (@F)", "v", "w",
                                    "peak transmissibility", "at (Hz)", NULL};
    static const char *const ho[] = {"mount", "design", "peak force u (@F)", "v", "w",
                                     "peak transmissibility", "at (rpm)", NULL};
    char at[48];
    vo_rep_head(d, r->p[0], r->p[0]->harmonics[idx].is_order ? ho : h);
    for (size_t m = 0; m < r->p[0]->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
            const vibopt_harmonic_mount_peak *pk = &x->mounts[m];
            vo_doc_cell(d, "%s", r->p[k]->mounts[m].name);
            vo_doc_cell(d, "%s", r->label[k]);
            vo_rep_cells3(d, r->p[0], VO_Q_FORCE, pk->peak_force, 0.1);
            if (isfinite(pk->peak_transmissibility)) {
                vo_doc_cell(d, "%.3f", pk->peak_transmissibility);
                if (x->is_order)
                    vo_doc_cell(d, "%s", vo_rep_peak_at(x, pk->frequency_of_transmissibility, at,
                                                        sizeof at));
                else
                    vo_doc_cell(d, "%.2f", pk->frequency_of_transmissibility);
            } else { /* no force part in the excitation: no ratio to show */
                vo_doc_cell(d, "-");
                vo_doc_cell(d, "-");
            }
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

void vo_rep_harmonic(vo_rep *r, vo_doc *d)
{
    char title[160], file[160], id[32];
    vo_doc_heading(d, 1, "harmonic", "Harmonic response: peaks and transmissibility");
    if (!r->p[0]->nharmonics) {
        vo_doc_para(d, "No harmonic excitations in this problem.");
        return;
    }
    if (!all_ok(r->harm_ok, r->ndesigns)) {
        vo_doc_para(d, "The frequency response could not be computed for every design.");
        return;
    }
    for (size_t i = 0; i < r->p[0]->nharmonics; i++) {
        snprintf(title, sizeof title, "Excitation %s", r->p[0]->harmonics[i].name);
        snprintf(id, sizeof id, "harmonic-%zu", i + 1);
        vo_doc_heading(d, 2, id, title);
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], i);
            if (isfinite(x->peak_transmissibility))
                vo_doc_para(d, "%s: peak total transmissibility %.3f at %.2f Hz.",
                            r->label[k], x->peak_transmissibility,
                            x->frequency_of_peak_transmissibility);
        }
        int force = vo_harmonic_applies_force(r, i);
        if (!force)
            vo_doc_para(d, "This excitation applies no force (a pure moment), so it has no "
                           "transmissibility (shown as -) and no transmissibility plot; the "
                           "mount forces below are what reaches the ground, and the isolation "
                           "objective term rates them.");
        harmonic_peaks(r, i, d);
        harmonic_mounts(r, i, d);
        vo_rep_isolation(r, i, d);   /* with attachments (report/report_attach.c) */
        snprintf(file, sizeof file, "plot-harmonic-%zu.svg", i + 1);
        vo_rep_plot(r, d, vo_plot_harmonic, i, file,
                    force ? "Amplitude of the COG translations and the total force "
                            "transmissibility against frequency; dashed: the design as given."
                          : "Amplitude of the COG translations against frequency; dashed: "
                            "the design as given.");
    }
}
