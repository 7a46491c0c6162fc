/* design/term_tra_alignment.c: the tra_alignment objective term: the roll mode's angle to the
 * torque roll axis per 10 deg plus its axis' offset from the COG per the RMS mount distance. */
#include <math.h>
#include "design/term_impl.h"

#define DEG (VO_PI / 180.0)

/* The roll mode's angle to the TRA per 10 deg plus its axis' offset from the COG per L (the
 * RMS mount distance): the angle alone is blind to an axis parallel to the TRA that misses
 * the COG, where a crank torque still shakes the body sideways. */
double vo_term_tra_alignment(const vibopt_problem *p, const vibopt_modes *m, vibopt_tra *t)
{
    if (vibopt_tra_compute(p, p->engine.body, m, t) != VIBOPT_OK)
        return 0;
    double L = vo_body_mount_rms(p, t->body);
    return t->roll_mode_angle / (10 * DEG) + (L > 0 ? t->axis_offset / L : 0);
}

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    return vo_term_tra_alignment(o->lin, m, &o->res.tra);
}

const vo_term_impl vo_term_impl_tra_alignment = {
    VO_NEEDS_MODES, "10 deg of angle; the RMS mount distance of offset", eval};
