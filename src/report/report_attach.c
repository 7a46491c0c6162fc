/* report/report_attach.c: the isolation across each mount and its attachment per harmonic
 * (contract 10.6), a table after the harmonic's mount forces. */
#include <math.h>
#include "vibopt/harmonic.h"
#include "report/report_impl.h"

/* one cell: the dB value, or "-" on an axis without an attachment */
static void db_cell(vo_doc *d, double v)
{
    if (isfinite(v))
        vo_doc_cell(d, "%.1f", v);
    else
        vo_doc_cell(d, "-");
}

void vo_rep_isolation(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "isolation u (dB)", "v", "w", NULL};
    int any = 0;   /* a design may have an attachment the other lacks (a catalogue part's) */
    for (size_t k = 0; k < r->ndesigns; k++) {
        const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
        any |= x && x->isolation_db;
    }
    if (!any)
        return;
    vo_doc_para(d, "Isolation across each mount and the structure it is bolted to, "
                   "20 log10 |1 + kb*(f) / km*(f)|, its smallest value over the grid.");
    vo_doc_table_head(d, h);
    for (size_t m = 0; m < r->p[0]->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
            if (!x || !x->isolation_db || !r->p[k]->mounts[m].att.present)
                continue;
            vo_doc_cell(d, "%s", r->p[k]->mounts[m].name);
            vo_doc_cell(d, "%s", r->label[k]);
            for (int a = 0; a < 3; a++)
                db_cell(d, vo_attach_isolation_min(x->isolation_db, x->npoints, x->nmounts, m,
                                                   a));
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}
