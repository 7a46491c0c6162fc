/* model/parse_robust.c: the `tolerances:` and `robust:` blocks (README 'Robust design'). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

#define SAMPLES_MAX 100000      /* largest robust.samples (the fresh check runs ten times more) */
#define DIMS_MAX 100000         /* most toleranced parameters (a sample point's size) */

static const char *const tol_keys[] = {"stiffness", "mass", "inertia", "position",
                                       "orientation", "cog", "distribution", NULL};
static const char *const robust_keys[] = {"samples", "seed", "objective", "yield", NULL};

/* Fractions that scale a rate, a mass or an inertia: the sample reaches 2x the tolerance
 * (a normal law is cut at 6 sigma), so the value must keep the parameter positive. */
static vibopt_status fraction(vo_pctx *c, struct fy_node *n, const char *key, int uniform,
                              double *out)
{
    int has;
    VO_TRY(vo_pnum(c, n, key, VO_Q_PERCENT, VO_NONNEG, out, &has));
    double cap = uniform ? 1.0 : 0.5;
    if (has && !(*out < cap)) {
        struct fy_node *k, *v = vo_pget(n, key, &k);
        vo_pmark m = vo_ppush_key(c, key, k);
        vibopt_status st = vo_perr(c, v,
                                   "expected less than %g%% (a %s law then keeps every sampled "
                                   "value positive), got %g%%",
                                   100 * cap, uniform ? "uniform" : "normal", 100 * *out);
        vo_ppop(c, m);
        return st;
    }
    return VIBOPT_OK;
}

static vibopt_status parse_distribution(vo_pctx *c, struct fy_node *n, int *uniform)
{
    const char *s;
    size_t len;
    int has;
    VO_TRY(vo_pstr(c, n, "distribution", 0, &s, &len, &has));
    if (!has || (len == 6 && memcmp(s, "normal", 6) == 0))
        return VIBOPT_OK;
    if (len == 7 && memcmp(s, "uniform", 7) == 0) {
        *uniform = 1;
        return VIBOPT_OK;
    }
    struct fy_node *k, *v = vo_pget(n, "distribution", &k);
    vo_ppush_key(c, "distribution", k);
    return vo_perr(c, v, "expected normal or uniform, got '%.*s'", (int)(len > 40 ? 40 : len), s);
}

/* How many parameters carry a tolerance (the dimension of the quasi-random sequence). */
static size_t toleranced(const vibopt_problem *p)
{
    const vo_tolerances *t = &p->tol;
    size_t per_mount = 3 * (size_t)(t->stiffness > 0) + 3 * (size_t)(t->position > 0) +
                       3 * (size_t)(t->orientation > 0);
    size_t per_body = (size_t)(t->mass > 0) + (size_t)(t->inertia > 0) + 3 * (size_t)(t->cog > 0);
    return per_mount * p->nmounts + per_body * p->nbodies;
}

static vibopt_status parse_tolerances(vo_pctx *c, struct fy_node *n)
{
    vo_tolerances *t = &c->p->tol;
    t->present = 1;
    t->loc = vo_pnode_loc(c, n);
    VO_TRY(vo_pcheck_keys(c, n, tol_keys));
    VO_TRY(parse_distribution(c, n, &t->uniform));
    VO_TRY(fraction(c, n, "stiffness", t->uniform, &t->stiffness));
    VO_TRY(fraction(c, n, "mass", t->uniform, &t->mass));
    VO_TRY(fraction(c, n, "inertia", t->uniform, &t->inertia));
    VO_TRY(vo_pnum(c, n, "position", VO_Q_LENGTH, VO_NONNEG, &t->position, NULL));
    VO_TRY(vo_pnum(c, n, "orientation", VO_Q_ANGLE, VO_NONNEG, &t->orientation, NULL));
    VO_TRY(vo_pnum(c, n, "cog", VO_Q_LENGTH, VO_NONNEG, &t->cog, NULL));
    size_t dims = toleranced(c->p);
    if (dims > DIMS_MAX)
        return vo_perr(c, n, "%zu toleranced parameters; the quasi-random sequence takes at most "
                             "%d (give fewer tolerances)", dims, DIMS_MAX);
    return VIBOPT_OK;
}

/* "mean", "worst" or "mean + K sd" (spaces optional, "K*sd" too). */
static int parse_form(const char *s, size_t len, vo_robust_form *form, double *k)
{
    char buf[80];
    size_t n = 0;
    for (size_t i = 0; i < len; i++) {
        if (isspace((unsigned char)s[i]))
            continue;
        if (n + 1 >= sizeof buf)
            return 0;
        buf[n++] = s[i];
    }
    buf[n] = '\0';
    if (strcmp(buf, "mean") == 0 || strcmp(buf, "worst") == 0) {
        *form = buf[0] == 'm' ? VO_ROBUST_MEAN : VO_ROBUST_WORST;
        *k = 0;
        return 1;
    }
    if (strncmp(buf, "mean+", 5) != 0 || n < 8 || strcmp(buf + n - 2, "sd") != 0)
        return 0;
    buf[n - 2] = '\0';
    if (n > 8 && buf[n - 3] == '*')
        buf[n - 3] = '\0';
    char *end;
    double v = strtod(buf + 5, &end);
    if (end == buf + 5 || *end != '\0' || !isfinite(v) || v < 0)
        return 0;
    *form = VO_ROBUST_MEAN_SD;
    *k = v;
    return 1;
}

static vibopt_status parse_objective(vo_pctx *c, struct fy_node *n, vo_robust *r)
{
    const char *s;
    size_t len;
    int has;
    VO_TRY(vo_pstr(c, n, "objective", 0, &s, &len, &has));
    if (!has || parse_form(s, len, &r->form, &r->k))
        return VIBOPT_OK;
    struct fy_node *k, *v = vo_pget(n, "objective", &k);
    vo_ppush_key(c, "objective", k);
    return vo_perr(c, v, "expected mean, worst or 'mean + K sd' (K >= 0, e.g. mean + 2 sd), got "
                         "'%.*s'", (int)(len > 40 ? 40 : len), s);
}

static vibopt_status parse_robust_block(vo_pctx *c, struct fy_node *n)
{
    vo_robust *r = &c->p->robust;
    long samples = (long)r->samples, seed = (long)r->seed;
    int has;
    r->present = 1;
    r->loc = vo_pnode_loc(c, n);
    VO_TRY(vo_pcheck_keys(c, n, robust_keys));
    VO_TRY(vo_pint(c, n, "samples", 2, SAMPLES_MAX, 0, &samples, NULL));
    VO_TRY(vo_pint(c, n, "seed", 0, 4294967295L, 0, &seed, NULL));
    r->samples = (size_t)samples;
    r->seed = (unsigned long)seed;
    VO_TRY(parse_objective(c, n, r));
    VO_TRY(vo_pnum(c, n, "yield", VO_Q_PERCENT, 0, &r->yield, &has));
    if (has && !(r->yield > 0 && r->yield < 1)) {
        struct fy_node *k, *v = vo_pget(n, "yield", &k);
        vo_ppush_key(c, "yield", k);
        return vo_perr(c, v, "expected a share strictly between 0 and 100%%, got %g%%",
                       100 * r->yield);
    }
    return VIBOPT_OK;
}

vibopt_status vo_parse_robust(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *tk, *tn = vo_pget(root, "tolerances", &tk);
    struct fy_node *rk, *rn = vo_pget(root, "robust", &rk);
    vo_robust *r = &c->p->robust;
    r->samples = 64;
    r->seed = 1;
    r->form = VO_ROBUST_MEAN_SD;
    r->k = 2;
    r->yield = 0.99;
    if (tk) {
        vo_pmark m = vo_ppush_key(c, "tolerances", tk);
        VO_TRY(parse_tolerances(c, tn));
        vo_ppop(c, m);
    }
    if (rk) {
        vo_pmark m = vo_ppush_key(c, "robust", rk);
        if (!tk)
            return vo_perr(c, rk, "needs a tolerances: block (the scatter the sample draws "
                                  "from)");
        VO_TRY(parse_robust_block(c, rn));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}
