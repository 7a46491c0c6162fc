/* report/report_mounts.c: the mount specification sheet, one table per mount (mounts.csv in the report). */
#include <math.h>
#include <stdio.h>
#include "vibopt/static.h"
#include "solve/analysis_impl.h"
#include "output/csv.h"
#include "report/report_impl.h"

static void row3(vo_doc *d, const vibopt_problem *p, const char *label, vo_quantity q,
                 const double *v, double res)
{
    char lab[128];
    vo_rep_unitstr(lab, sizeof lab, p, label);
    vo_doc_cell(d, "%s", lab);
    vo_rep_cells3(d, p, q, v, res);
    vo_doc_row(d);
}

/* Travel shares of one side (sign < 0: the negative) in %, "-" where that side has no
 * limit, each named "compression" or "extension" where the mount knows which side
 * compresses (contract part three, "Travel sides"). */
static void share_row(vo_doc *d, const vibopt_problem *p, const vo_mount *mt, double sign,
                      const double *v)
{
    vo_doc_cell(d, "travel used, %s side (%%)", sign < 0 ? "-" : "+");
    for (int x = 0; x < 3; x++) {
        char num[48];
        if (isnan(v[x]))
            vo_doc_cell(d, "-");
        else if (vo_mount_compression(mt, x))
            vo_doc_cell(d, "%s %s", vo_rep_num(num, sizeof num, p, VO_Q_PERCENT, v[x], 1e-3),
                        vo_travel_side(mt, x, sign));
        else
            vo_rep_cell(d, p, VO_Q_PERCENT, v[x], 1e-3);
    }
    vo_doc_row(d);
}

static void mount_sheet(const vo_rep *r, vo_doc *d, size_t m)
{
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    const vibopt_analysis *a = r->a[r->ndesigns - 1];
    const vo_mount *mt = &p->mounts[m];
    static const char *const h[] = {"item", "x / u", "y / v", "z / w", NULL};
    vo_mount_spec sp;
    vo_mount_spec_get(p, a, m, &sp);
    char id[32];
    snprintf(id, sizeof id, "mount-%zu", m + 1);
    vo_doc_heading(d, 2, id, mt->name);
    vo_doc_para(d, "%s to %s; catalogue part: %s.", p->bodies[mt->body].name,
                mt->to == VO_GROUND ? "ground" : p->bodies[mt->to].name,
                mt->part ? mt->part : "none");
    vo_doc_table_head(d, h);
    row3(d, p, "position (@L)", VO_Q_LENGTH, mt->pos, VO_RES_LEN);
    row3(d, p, "orientation a b c (@A)", VO_Q_ANGLE, mt->orient, VO_RES_ANGLE_DESIGN);
    row3(d, p, "rate u v w (@K)", VO_Q_STIFFNESS, sp.k, VO_RES_K);
    row3(d, p, "tangent rate at the operating point (@K)", VO_Q_STIFFNESS, sp.kt, VO_RES_K);
    if (vibopt_analysis_valid(a) & VIBOPT_ANALYSIS_STATIC)
        for (size_t i = 0; i < p->nloads; i++) {
            char lab[96];
            snprintf(lab, sizeof lab, "preload %s (@F)", p->loads[i].name);
            row3(d, p, lab, VO_Q_FORCE,
                 vibopt_static_get(vibopt_analysis_static(a), i)->mounts[m].force, 1.0);
        }
    row3(d, p, "peak force, every case and shock (@F)", VO_Q_FORCE, sp.peak_force, 1.0);
    share_row(d, p, mt, -1, sp.used_neg);
    share_row(d, p, mt, 1, sp.used_pos);
    vo_doc_table_end(d);
}

void vo_rep_mounts(vo_rep *r, vo_doc *d)
{
    vo_doc_heading(d, 1, "mounts", "Mount specification sheet");
    vo_doc_para(d, "Per mount of the %s: where it sits, its rates (as designed and the "
                "tangent of its force-deflection law at the operating point), the force it "
                "carries in each load case, the largest force over every load case and shock, "
                "and the largest share of each side's travel used (total deflection). "
                "mounts.csv holds the same in SI.", r->ndesigns > 1 ? "optimised design" : "design");
    for (size_t m = 0; m < r->p[r->ndesigns - 1]->nmounts; m++)
        mount_sheet(r, d, m);
}
