/* design/term_tilt.c: the tilt objective term: the largest static tilt over the bodies in the
 * term's load case, per 1 deg (0 without the load case). */
#include <math.h>
#include "design/term_impl.h"

#define DEG (VO_PI / 180.0)

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    (void)m;
    size_t load = o->p->design.terms[VIBOPT_TERM_TILT].load;
    return (o->need_static && load < o->p->nloads)
           ? vo_max_tilt(o->view, vibopt_static_get(o->stat, load)) / DEG
           : 0;
}

const vo_term_impl vo_term_impl_tilt = {VO_NEEDS_STATIC, "1 deg of static tilt", eval};
