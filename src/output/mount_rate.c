/* output/mount_rate.c: a mount axis' storage rate and loss angle at any frequency, as mounts.csv
 * and the report's mount sheet give them at the spec_frequencies (contract 10.7), for programs. */
#include <math.h>
#include <stdint.h>
#include "vibopt/analysis.h"
#include "output/csv.h"
#include "model/spec.h"
#include "model/units.h"
#include "solve/analysis_impl.h"

vibopt_status vibopt_analysis_mount_rate(const vibopt_analysis *a, size_t m, int axis,
                                         double f_hz, double *storage, double *loss_angle)
{
    VO_ARG(a, VIBOPT_EARG);
    vibopt_analysis *w = (vibopt_analysis *)(uintptr_t)a; /* the message buffer only */
    VO_ARG_MSG(w, storage && loss_angle, "vibopt_analysis_mount_rate: NULL argument");
    /* the operating point's tangent rates are set by the run's shock analysis (mounts.csv's
     * tangent_u ...: the state the shocks start from) */
    VO_ARG_MSG(w, a->p && (a->valid & VIBOPT_ANALYSIS_SHOCK),
               "vibopt_analysis_mount_rate: needs a run with the shock analysis "
               "(VIBOPT_ANALYSIS_SHOCK: the operating point's tangent rates)");
    VO_ARG_MSG(w, m < a->p->nmounts, "vibopt_analysis_mount_rate: mount %zu of %zu", m,
               a->p->nmounts);
    VO_ARG_MSG(w, axis >= 0 && axis < 3, "vibopt_analysis_mount_rate: axis %d (0 u, 1 v, 2 w)",
               axis);
    char why[VO_UNITS_ERR_MAX] = "";   /* vibopt-problem(5), LIMITS: a frequency's */
    VO_ARG_MSG(w, isfinite(f_hz) && f_hz >= 0 &&
                      vo_units_plausible(VO_Q_FREQUENCY, NULL, f_hz, why, sizeof why),
               "vibopt_analysis_mount_rate: frequency %g Hz: %s", f_hz,
               why[0] ? why : "expected a finite number >= 0");
    vo_mount_spec sp;
    vo_mount_spec_get(a->p, a, m, &sp);
    vo_axis_rate r;
    vo_axis_rate_at(&a->p->mounts[m], axis, sp.kt[axis], f_hz, &r);
    *storage = r.storage;
    *loss_angle = r.angle;
    return VIBOPT_OK;
}
