/* model/display.c: SI values shown in the file's own units (README, "Units"). */
#include <math.h>
#include <stdio.h>
#include "model/problem_impl.h"

double vo_show_value(const vibopt_problem *p, vo_quantity q, double si)
{
    if (q == VO_Q_PERCENT)
        return 100 * si;
    double s = p->units.scale[q];
    double v = s > 0 ? si / s : si;
    return v == 0 ? 0.0 : v; /* never -0 */
}

const char *vo_show_unit(const vibopt_problem *p, vo_quantity q)
{
    if (q == VO_Q_PERCENT)
        return "%";
    return p->units.name[q] ? p->units.name[q] : "";
}

const char *vo_show(char *buf, size_t len, const vibopt_problem *p, vo_quantity q, double si,
                    int prec)
{
    const char *u = vo_show_unit(p, q);
    snprintf(buf, len, "%.*g%s%s", prec, vo_show_value(p, q, si), *u && *u != '%' ? " " : "", u);
    return buf;
}
