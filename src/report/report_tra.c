/* report/report_tra.c: the torque roll axis section (README, "Torque roll axis"), with an engine
 * block only, so that reports of other problems stay as they were. */
#include <math.h>
#include <stdio.h>
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

/* A unit-vector component as printed to 3 decimals, never "-0.000". */
static double c3(double v) { return fabs(v) < 5e-4 ? 0.0 : v; }

/* One row per design: the TRA is fixed by the inertia, the roll mode moves with the mounts. */
static void tra_row(const vo_rep *r, size_t k, vo_doc *d)
{
    const vibopt_problem *p = r->p[k];
    const vibopt_tra *t = vibopt_analysis_tra(r->a[k]);
    vo_doc_cell(d, "%s", r->label[k]);
    vo_doc_cell(d, "[%.3f, %.3f, %.3f]", c3(t->direction[0]), c3(t->direction[1]),
                c3(t->direction[2]));
    vo_doc_cell(d, "%.2f", vo_show_value(p, VO_Q_ANGLE, t->angle_to_crank));
    vo_doc_cell(d, "%zu (%.2f Hz)", t->roll_mode, t->roll_mode_frequency_hz);
    vo_doc_cell(d, "%.1f", 100 * t->torque_decoupling);
    vo_doc_cell(d, "%.2f", vo_show_value(p, VO_Q_ANGLE, t->roll_mode_angle));
    vo_doc_cell(d, "%.3g", vo_show_value(p, VO_Q_LENGTH, t->axis_offset));
    vo_doc_row(d);
}

void vo_rep_tra(vo_rep *r, vo_doc *d)
{
    const vibopt_problem *p = r->p[0];
    for (size_t k = 0; k < r->ndesigns; k++)
        if (!vibopt_analysis_tra(r->a[k]))
            return;
    const vibopt_tra *t = vibopt_analysis_tra(r->a[0]);
    char h_crank[48], h_roll[48], h_off[48];
    snprintf(h_crank, sizeof h_crank, "to crank axis (%s)", vo_show_unit(p, VO_Q_ANGLE));
    snprintf(h_roll, sizeof h_roll, "roll mode off TRA (%s)", vo_show_unit(p, VO_Q_ANGLE));
    snprintf(h_off, sizeof h_off, "roll axis from COG (%s)", vo_show_unit(p, VO_Q_LENGTH));
    const char *const h[] = {"design", "TRA direction", h_crank, "roll mode",
                             "torque decoupling (%)", h_roll, h_off, NULL};
    vo_doc_heading(d, 1, "tra", "Torque roll axis");
    vo_doc_para(d, "The torque roll axis (TRA) of %s is the direction J^-1 e_c in which a crank "
                "torque about the crank axis [%.3f, %.3f, %.3f] turns the free body. The roll "
                "mode is the mode a crank torque excites most; torque decoupling is its share "
                "of the energy of a crank-torque impulse (100%% = decoupled). A well-tuned "
                "layout rolls that mode about the TRA itself: a small angle and an axis through "
                "the COG.", p->bodies[t->body].name, c3(t->crank_axis[0]),
                c3(t->crank_axis[1]), c3(t->crank_axis[2]));
    vo_doc_table_head(d, h);
    for (size_t k = 0; k < r->ndesigns; k++)
        tra_row(r, k, d);
    vo_doc_table_end(d);
}
