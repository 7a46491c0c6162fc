/* study/front.c: the Pareto sweep's points filtered to a front: feasible, distinct and
 * non-dominated (both goals are minimised). */
#include <math.h>
#include <string.h>
#include "vibopt/terms.h"
#include "study/study_impl.h"

#define REL 1e-9

/* a and b agree to a relative REL (a scale of 0 only matches exactly). */
static int same(double a, double b)
{
    return a == b || fabs(a - b) <= REL * fmax(fabs(a), fabs(b));
}

/* a <= b allowing the same tolerance. */
static int no_worse(double a, double b) { return a <= b || same(a, b); }

static int duplicate(const vibopt_study_point *a, const vibopt_study_point *b, size_t nvars)
{
    if (same(a->x, b->x) && same(a->y, b->y))
        return 1;
    if (!a->vars || !b->vars)
        return 0;
    for (size_t j = 0; j < nvars; j++)
        if (!same(a->vars[j], b->vars[j]))
            return 0;
    return 1;
}

static int usable(const vibopt_study_point *p)
{
    return p->status == VIBOPT_OK && p->feasible && isfinite(p->x) && isfinite(p->y);
}

/* The first of the other kept points that dominates point j (n when none); the pairs left
 * after the duplicates differ in one goal beyond the tolerance, so 'no worse in both' is
 * 'better in one'. */
static size_t dominator(const vibopt_study_point *pts, const vo_pareto_verdict *v, size_t n,
                        size_t j)
{
    for (size_t i = 0; i < n; i++)
        if (i != j && v[i].why == VO_PARETO_KEPT && no_worse(pts[i].x, pts[j].x) &&
            no_worse(pts[i].y, pts[j].y))
            return i;
    return n;
}

/* 1 when x or y of the kept points spans less than 0.1 % of its size: a front in name only. */
static int flat(const vibopt_study_point *pts, const vo_pareto_verdict *v, size_t n)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (size_t j = 0; j < n; j++) {
        if (v[j].why != VO_PARETO_KEPT)
            continue;
        double g[2] = {pts[j].x, pts[j].y};
        for (int k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], g[k]);
            hi[k] = fmax(hi[k], g[k]);
        }
    }
    for (int k = 0; k < 2; k++)
        if (hi[k] - lo[k] < VO_PARETO_FLAT * fmax(fabs(lo[k]), fabs(hi[k])))
            return 1;
    return 0;
}

vibopt_pareto_status vo_pareto_front(const vibopt_study_point *pts, size_t n, size_t nvars,
                                     vo_pareto_verdict *v, vibopt_pareto_counts *c)
{
    memset(c, 0, sizeof *c);
    c->swept = n;
    for (size_t j = 0; j < n; j++) {
        v[j].why = usable(&pts[j]) ? VO_PARETO_KEPT : VO_PARETO_INFEASIBLE;
        v[j].by = j;
        for (size_t i = 0; v[j].why == VO_PARETO_KEPT && i < j; i++)
            if (v[i].why == VO_PARETO_KEPT && duplicate(&pts[i], &pts[j], nvars)) {
                v[j].why = VO_PARETO_DUPLICATE;
                v[j].by = i;
            }
    }
    /* every dominance is decided against the distinct points before any is dropped (by
     * holds the dominator meanwhile; dominance is transitive, so a kept one exists) */
    for (size_t j = 0; j < n; j++)
        if (v[j].why == VO_PARETO_KEPT)
            v[j].by = dominator(pts, v, n, j);
    for (size_t j = 0; j < n; j++)
        if (v[j].why == VO_PARETO_KEPT) {
            v[j].why = v[j].by < n ? VO_PARETO_DOMINATED : VO_PARETO_KEPT;
            v[j].by = v[j].by < n ? v[j].by : j;
        }
    int had_feasible = 0;
    for (size_t j = 0; j < n; j++) {
        c->kept += v[j].why == VO_PARETO_KEPT;
        c->infeasible += v[j].why == VO_PARETO_INFEASIBLE;
        c->duplicates += v[j].why == VO_PARETO_DUPLICATE;
        c->dominated += v[j].why == VO_PARETO_DOMINATED;
        had_feasible += v[j].why != VO_PARETO_INFEASIBLE;
    }
    if (c->kept == 0)
        return VIBOPT_PARETO_NO_FEASIBLE;
    if (c->kept > 1)
        return flat(pts, v, n) ? VIBOPT_PARETO_FLAT : VIBOPT_PARETO_FRONT;
    return had_feasible > 1 ? VIBOPT_PARETO_NO_CONFLICT : VIBOPT_PARETO_ONE_FEASIBLE;
}

const char *vibopt_pareto_status_text(vibopt_pareto_status st)
{
    switch (st) {
    case VIBOPT_PARETO_FRONT: return "a front of designs that trade one goal against the other";
    case VIBOPT_PARETO_FLAT:
        return "practically no conflict: along the front one goal varies by less than 0.1 %, "
               "so the design best in the other is practically best for both";
    case VIBOPT_PARETO_NO_CONFLICT:
        return "no conflict: one design is best for both goals, so there is no front";
    case VIBOPT_PARETO_ONE_FEASIBLE: return "only one swept point is feasible: no front";
    case VIBOPT_PARETO_NO_FEASIBLE: return "no swept point is feasible: no front";
    default: return "no Pareto sweep";
    }
}

const char *vo_pareto_why(vo_pareto_why_t why)
{
    switch (why) {
    case VO_PARETO_KEPT: return "front";
    case VO_PARETO_INFEASIBLE: return "infeasible";
    case VO_PARETO_DUPLICATE: return "duplicate";
    default: return "dominated";
    }
}

/* "LABEL (UNIT)" of every term, from its row (vibopt/terms.h) */
static const char *const axis_labels[VIBOPT_NTERMS] = {
#define VO_X_AXIS(id, key, option, label, unit) [id] = label " (" unit ")",
    VIBOPT_TERM_LIST(VO_X_AXIS)
#undef VO_X_AXIS
};

const char *vo_pareto_axis_label(int t)
{
    return t >= 0 && t < VIBOPT_NTERMS ? axis_labels[t] : "";
}
