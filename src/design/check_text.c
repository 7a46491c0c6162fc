/* design/check_text.c: constraint checks as text in the file's units (README, "Units"). */
#include <stdio.h>
#include "design/check_text.h"

/* The quantity a check's value is shown in: frequencies and band depths in Hz, shares
 * (decoupling, travel used) in percent, deflections and tilts in the file's units. */
vo_quantity vo_check_quantity(int cons)
{
    switch (cons) {
    case VIBOPT_CONS_FREQUENCY:
    case VIBOPT_CONS_BANDS: return VO_Q_FREQUENCY;
    case VIBOPT_CONS_STATIC_DEFLECTION: return VO_Q_LENGTH;
    case VIBOPT_CONS_TILT: return VO_Q_ANGLE;
    case VIBOPT_CONS_TRANSMITTED_FORCE: return VO_Q_FORCE;
    case VIBOPT_CONS_ISOLATION_DB: return VO_Q_NONE;   /* dB */
    default: return VO_Q_PERCENT;
    }
}

/* A check's value in its display unit; frequencies stay in Hz whatever the file's default. */
double vo_check_show(const vibopt_problem *p, int cons, double si)
{
    vo_quantity q = vo_check_quantity(cons);
    double v = q == VO_Q_FREQUENCY ? si : vo_show_value(p, q, si);
    return v == 0 ? 0.0 : v;
}

const char *vo_check_unit(const vibopt_problem *p, int cons)
{
    vo_quantity q = vo_check_quantity(cons);
    if (cons == VIBOPT_CONS_ISOLATION_DB)
        return "dB";
    return q == VO_Q_FREQUENCY ? "Hz" : vo_show_unit(p, q);
}

/* "static_deflection (weight)": the check's name and, when it has one, its subject. */
void vo_check_label(const vibopt_check *c, char *buf, size_t len)
{
    if (c->subject)
        snprintf(buf, len, "%s (%s)", c->name, c->subject);
    else
        snprintf(buf, len, "%s", c->name);
}

void vo_check_text(const vibopt_problem *p, const vibopt_check *c, char *buf, size_t len)
{
    char lab[160];
    const char *u = vo_check_unit(p, c->cons);
    const char *sp = *u && *u != '%' ? " " : "";
    vo_check_label(c, lab, sizeof lab);
    snprintf(buf, len, "%s %s: %.4g%s%s (limit %.4g%s%s)", lab, c->bound,
             vo_check_show(p, c->cons, c->value), sp, u, vo_check_show(p, c->cons, c->limit), sp,
             u);
}
