/* model/parse_curves.c: the `curves:` of a mount or a catalogue part, per local axis a
 * force-deflection table or a snubber, checked against the axis' rate (README
 * 'Force-deflection curves'). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "model/parse_impl.h"

#define SLOPE_TOL 0.01          /* a table's slope at 0 must match the stiffness to 1 % */

static const char *const axis_keys[] = {"u", "v", "w", NULL};
static const char *const snubber_keys[] = {"snubber", NULL};
static const char *const snubber_inner_keys[] = {"gap", "rate", NULL};

/* One point [deflection, force] of a table. */
static vibopt_status parse_point(vo_pctx *c, struct fy_node *item, double *d, double *f)
{
    char desc[96];
    item = vo_pderef(item);
    if (!item || !fy_node_is_sequence(item) || fy_node_sequence_item_count(item) != 2)
        return vo_perr(c, item, "expected a point [deflection, force], got %s",
                       vo_pdescribe(item, desc, sizeof desc));
    struct fy_node *nd = fy_node_sequence_get_by_index(item, 0);
    struct fy_node *nf = fy_node_sequence_get_by_index(item, 1);
    vo_pmark m = vo_ppush_index(c, 0, nd);
    VO_TRY(vo_pnum_node(c, nd, VO_Q_LENGTH, 0, d));
    vo_ppop(c, m);
    m = vo_ppush_index(c, 1, nf);
    VO_TRY(vo_pnum_node(c, nf, VO_Q_FORCE, 0, f));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* Point i after point i - 1: both columns strictly increasing (a law that never loses
 * stiffness into a negative slope and has one force per deflection). */
static vibopt_status check_order(vo_pctx *c, struct fy_node *item, const vo_law *L, size_t i)
{
    char a[64], b[64];
    if (!(L->d[i] > L->d[i - 1]))
        return vo_perr(c, item, "deflections must increase strictly, got %s after %s",
                       vo_pshow(c, VO_Q_LENGTH, L->d[i], a, sizeof a),
                       vo_pshow(c, VO_Q_LENGTH, L->d[i - 1], b, sizeof b));
    if (!(L->f[i] > L->f[i - 1]))
        return vo_perr(c, item, "forces must increase strictly, got %s after %s",
                       vo_pshow(c, VO_Q_FORCE, L->f[i], a, sizeof a),
                       vo_pshow(c, VO_Q_FORCE, L->f[i - 1], b, sizeof b));
    return VIBOPT_OK;
}

/* The table passes through [0, 0] and its slope there matches the axis' rate k. */
static vibopt_status check_origin(vo_pctx *c, struct fy_node *n, const vo_law *L, int axis,
                                  double k)
{
    char a[64], b[64];
    size_t z = 0;
    while (z < L->npts && L->d[z] != 0)
        z++;
    if (z == L->npts)
        return vo_perr(c, n, "the table must include the point [0, 0]");
    if (L->f[z] != 0) {
        vo_ppush_index(c, z, fy_node_sequence_get_by_index(n, (int)z));
        return vo_perr(c, fy_node_sequence_get_by_index(n, (int)z),
                       "the point at deflection 0 has force %s: the curve must pass through "
                       "[0, 0]", vo_pshow(c, VO_Q_FORCE, L->f[z], a, sizeof a));
    }
    double s0 = vo_law_slope0(L);
    if (!(fabs(s0 - k) <= SLOPE_TOL * k))
        return vo_perr(c, n,
                       "slope at 0 is %s but stiffness %s is %s: a table in the wrong unit? "
                       "(the mean slope of the two segments meeting at 0 must match the "
                       "stiffness to 1%%)",
                       vo_pshow(c, VO_Q_STIFFNESS, s0, a, sizeof a), axis_keys[axis],
                       vo_pshow(c, VO_Q_STIFFNESS, k, b, sizeof b));
    return VIBOPT_OK;
}

static vibopt_status parse_table(vo_pctx *c, struct fy_node *n, vo_law *L, int axis, double k)
{
    size_t count;
    void *it = NULL;
    struct fy_node *item;
    VO_TRY(vo_pseq_node(c, n, &count));
    if (count < 2)
        return vo_perr(c, n, "a table needs at least 2 points [[deflection, force], ...], got %zu",
                       count);
    if (count > VO_LIST_MAX) /* the limit of every list of the file */
        return vo_perr(c, n, "too many points: %zu (at most %d)", count, VO_LIST_MAX);
    L->d = malloc(count * sizeof *L->d);
    L->f = malloc(count * sizeof *L->f);
    if (!L->d || !L->f)
        return vo_pnomem(c);
    L->npts = count;
    for (size_t i = 0; (item = fy_node_sequence_iterate(n, &it)) != NULL && i < count; i++) {
        vo_pmark m = vo_ppush_index(c, i, item);
        VO_TRY(parse_point(c, item, &L->d[i], &L->f[i]));
        if (i > 0)
            VO_TRY(check_order(c, item, L, i));
        vo_ppop(c, m);
    }
    L->kind = VO_LAW_TABLE;
    return check_origin(c, n, L, axis, k);
}

/* {snubber: {gap: [lo, hi], rate: R}}: linear inside the gap, R added beyond it. */
static vibopt_status parse_snubber(vo_pctx *c, struct fy_node *n, vo_law *L)
{
    char a[64], b[64];
    double gap[2];
    VO_TRY(vo_pcheck_keys(c, n, snubber_keys));
    struct fy_node *k, *s = vo_pget(n, "snubber", &k);
    if (!k)
        return vo_perr(c, n, "expected {snubber: {gap: [lo, hi], rate: R}}, got an empty "
                             "mapping");
    vo_pmark m = vo_ppush_key(c, "snubber", k);
    VO_TRY(vo_pcheck_keys(c, s, snubber_inner_keys));
    VO_TRY(vo_pvec(c, s, "gap", VO_Q_LENGTH, VO_REQ, 2, gap, NULL));
    if (!(gap[0] < 0 && gap[1] > 0)) {
        struct fy_node *gk, *gv = vo_pget(s, "gap", &gk);
        vo_ppush_key(c, "gap", gk);
        return vo_perr(c, gv, "expected [lo, hi] with lo < 0 < hi, got [%s, %s]",
                       vo_pshow(c, VO_Q_LENGTH, gap[0], a, sizeof a),
                       vo_pshow(c, VO_Q_LENGTH, gap[1], b, sizeof b));
    }
    VO_TRY(vo_pnum(c, s, "rate", VO_Q_STIFFNESS, VO_REQ | VO_NONNEG, &L->rate, NULL));
    vo_ppop(c, m);
    L->gap_lo = gap[0];
    L->gap_hi = gap[1];
    L->kind = VO_LAW_SNUBBER;
    return VIBOPT_OK;
}

static vibopt_status parse_axis(vo_pctx *c, struct fy_node *n, vo_law *L, int axis, double k)
{
    char desc[96];
    L->line = c->loc.line; /* the axis' key */
    L->col = c->loc.col;
    if (!(k > 0))
        return vo_perr(c, n, "stiffness %s is 0: a curve needs the axis' rate at zero "
                             "deflection (its slope at 0)", axis_keys[axis]);
    if (n && fy_node_is_sequence(n))
        return parse_table(c, n, L, axis, k);
    if (n && fy_node_is_mapping(n))
        return parse_snubber(c, n, L);
    return vo_perr(c, n,
                   "expected a table [[deflection, force], ...] or {snubber: {gap: [lo, hi], "
                   "rate: R}}, got %s", vo_pdescribe(n, desc, sizeof desc));
}

vibopt_status vo_pcurves(vo_pctx *c, struct fy_node *map, const double k[3], vo_law law[3],
                         int *has)
{
    struct fy_node *key, *n = vo_pget(map, "curves", &key);
    for (int a = 0; a < 3; a++)
        law[a].k_ref = k[a];
    *has = key != NULL;
    if (!key)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "curves", key);
    VO_TRY(vo_pcheck_keys(c, n, axis_keys));
    if (fy_node_mapping_item_count(n) == 0)
        return vo_perr(c, n, "expected a curve for at least one of u, v, w, got an empty "
                             "mapping");
    for (int a = 0; a < 3; a++) {
        struct fy_node *ak, *av = vo_pget(n, axis_keys[a], &ak);
        if (!ak)
            continue;
        vo_pmark ma = vo_ppush_key(c, axis_keys[a], ak);
        VO_TRY(parse_axis(c, av, &law[a], a, k[a]));
        vo_ppop(c, ma);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}
