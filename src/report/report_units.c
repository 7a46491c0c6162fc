/* report/report_units.c: the report's numbers and column heads in the file's own units. */
#include <math.h>
#include <string.h>
#include "report/report_impl.h"

int vo_rep_decimals(const vibopt_problem *p, vo_quantity q, double res)
{
    double step = fabs(vo_show_value(p, q, res));
    if (!(step > 0) || !isfinite(step))
        return 0;
    /* the last digit must resolve res: 1e-6 m is 3 decimals in mm, 6 in m */
    double n = ceil(-log10(step) - 1e-9);
    return n < 0 ? 0 : n > 9 ? 9 : (int)n;
}

const char *vo_rep_num(char *buf, size_t len, const vibopt_problem *p, vo_quantity q,
                       double si, double res)
{
    snprintf(buf, len, "%.*f", vo_rep_decimals(p, q, res), vo_show_value(p, q, si));
    return buf;
}

void vo_rep_cell(vo_doc *d, const vibopt_problem *p, vo_quantity q, double si, double res)
{
    char buf[64];
    vo_doc_cell(d, "%s", vo_rep_num(buf, sizeof buf, p, q, si, res));
}

void vo_rep_cells3(vo_doc *d, const vibopt_problem *p, vo_quantity q, const double *si,
                   double res)
{
    for (int i = 0; i < 3; i++)
        vo_rep_cell(d, p, q, si[i], res);
}

/* The quantity a column-head token "@X" names. */
static vo_quantity token(char c)
{
    static const struct { char c; vo_quantity q; } map[] = {
        {'L', VO_Q_LENGTH}, {'K', VO_Q_STIFFNESS}, {'C', VO_Q_DAMPING}, {'F', VO_Q_FORCE},
        {'M', VO_Q_MOMENT}, {'A', VO_Q_ANGLE}, {'m', VO_Q_MASS}, {'I', VO_Q_INERTIA},
        {'a', VO_Q_ACCELERATION}, {'T', VO_Q_TIME}, {'U', VO_Q_UNBALANCE}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (map[i].c == c)
            return map[i].q;
    return VO_NQUANTITIES;
}

void vo_rep_unitstr(char *out, size_t len, const vibopt_problem *p, const char *text)
{
    size_t n = 0;
    for (const char *s = text; *s && n + 1 < len; s++) {
        vo_quantity q = s[0] == '@' ? token(s[1]) : VO_NQUANTITIES;
        if (q == VO_NQUANTITIES) {
            out[n++] = *s;
            continue;
        }
        const char *u = vo_show_unit(p, q);
        size_t k = strlen(u);
        if (n + k >= len)
            break;
        memcpy(out + n, u, k);
        n += k;
        s++;
    }
    out[n] = '\0';
}

void vo_rep_head(vo_doc *d, const vibopt_problem *p, const char *const *h)
{
    char buf[VO_DOC_CELL];
    vo_doc_table(d);
    for (; *h; h++) {
        vo_rep_unitstr(buf, sizeof buf, p, *h);
        vo_doc_cell(d, "%s", buf);
    }
    vo_doc_row(d);
}

double vo_rep_firing_order(const vo_engine *e)
{
    return e->strokes ? e->cylinders * 2.0 / e->strokes : 0;
}
