/* model/parse_dynamic.c: a mount's `dynamic:` block, the frequency-dependent rates of its
 * axes (README 'Dynamic rates'; contract 6.4), read into vo_mount.dyn. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

static const char *const form_keys[] = {"ratio", "loss_factor", "table", "hydro", NULL};
static const char *const axis_keys[] = {"u", "v", "w", NULL};
static const char *const hydro_keys[] = {"peak_frequency", "peak_loss_angle", NULL};

/* ratio > 0 at n (the path names it) */
static vibopt_status read_ratio(vo_pctx *c, struct fy_node *n, double *ratio)
{
    VO_TRY(vo_pnum_node(c, n, VO_Q_NONE, 0, ratio));
    if (!(*ratio > 0))
        return vo_perr(c, n, "a dynamic-to-static rate ratio must be > 0, got %g", *ratio);
    return VIBOPT_OK;
}

/* {ratio, loss_factor}: ratio defaults to 1, the loss factor to 0 */
static vibopt_status read_const(vo_pctx *c, struct fy_node *n, vo_dyn *d)
{
    struct fy_node *k, *v = vo_pget(n, "ratio", &k);
    d->kind = VO_DYN_CONST;
    d->ratio = 1;
    d->eta = 0;
    if (k) {
        vo_pmark m = vo_ppush_key(c, "ratio", k);
        VO_TRY(read_ratio(c, v, &d->ratio));
        vo_ppop(c, m);
    }
    return vo_pnum(c, n, "loss_factor", VO_Q_NONE, VO_NONNEG, &d->eta, NULL);
}

/* one row [f, ratio, eta] of a table into R[0..3) */
static vibopt_status read_row(vo_pctx *c, struct fy_node *row, double R[3])
{
    char desc[96];
    struct fy_node *r = vo_pderef(row);
    if (!r || !fy_node_is_sequence(r) || fy_node_sequence_item_count(r) != 3)
        return vo_perr(c, r, "expected a row [frequency, ratio, loss factor], got %s",
                       vo_pdescribe(r, desc, sizeof desc));
    void *it = NULL;
    struct fy_node *x;
    for (size_t j = 0; (x = fy_node_sequence_iterate(r, &it)) != NULL; j++) {
        vo_pmark m = vo_ppush_index(c, j, x);
        if (j == 0)
            VO_TRY(vo_pnum_node(c, x, VO_Q_FREQUENCY, VO_NONNEG, &R[0]));
        else if (j == 1)
            VO_TRY(read_ratio(c, x, &R[1]));
        else
            VO_TRY(vo_pnum_node(c, x, VO_Q_NONE, VO_NONNEG, &R[2]));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

static vibopt_status read_table(vo_pctx *c, struct fy_node *n, vo_dyn *d)
{
    size_t rows;
    VO_TRY(vo_pseq_node(c, n, &rows));
    if (rows == 0 || rows > VO_LIST_MAX)
        return vo_perr(c, n, "expected 1 to %d rows [frequency, ratio, loss factor], got %zu",
                       VO_LIST_MAX, rows);
    d->kind = VO_DYN_TABLE;
    d->rows = malloc(3 * rows * sizeof(double));
    if (!d->rows)
        return vo_pnomem(c);
    d->nrows = rows;
    void *it = NULL;
    struct fy_node *row;
    for (size_t i = 0; (row = fy_node_sequence_iterate(vo_pderef(n), &it)) != NULL; i++) {
        vo_pmark m = vo_ppush_index(c, i, row);
        double *R = d->rows + 3 * i;
        VO_TRY(read_row(c, row, R));
        if (i > 0 && !(R[0] > R[-3]))
            return vo_perr(c, row, "the frequencies must increase strictly, got %g Hz after "
                                   "%g Hz", R[0], R[-3]);
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

static vibopt_status read_hydro(vo_pctx *c, struct fy_node *n, vo_dyn *d)
{
    double fp = 0, phi = 0;
    VO_TRY(vo_pcheck_keys(c, n, hydro_keys));
    VO_TRY(vo_pnum(c, n, "peak_frequency", VO_Q_FREQUENCY, VO_REQ | VO_POS, &fp, NULL));
    VO_TRY(vo_pnum(c, n, "peak_loss_angle", VO_Q_ANGLE, VO_REQ, &phi, NULL));
    if (!(phi > 0 && phi < 0.5 * VO_PI)) {
        struct fy_node *k, *v = vo_pget(n, "peak_loss_angle", &k);
        vo_ppush_key(c, "peak_loss_angle", k);
        return vo_perr(c, v, "a loss angle must lie strictly between 0 and 90 deg, got %g deg",
                       phi * 180 / VO_PI);
    }
    vo_dyn_hydro_set(d, fp, phi);
    return VIBOPT_OK;
}

/* One form (constant, table or hydro) at mapping n into d. */
static vibopt_status read_form(vo_pctx *c, struct fy_node *n, vo_dyn *d)
{
    struct fy_node *kt, *kh, *kr, *kl;
    VO_TRY(vo_pcheck_keys(c, n, form_keys));
    struct fy_node *vt = vo_pget(n, "table", &kt), *vh = vo_pget(n, "hydro", &kh);
    vo_pget(n, "ratio", &kr);
    vo_pget(n, "loss_factor", &kl);
    int forms = (kt != NULL) + (kh != NULL) + (kr || kl);
    vo_loc at = vo_pnode_loc(c, n);
    d->line = at.line;
    d->col = at.col;
    if (forms == 0)
        return vo_perr(c, n, "expected ratio (and loss_factor), table or hydro");
    if (forms > 1) {
        struct fy_node *second = kh ? kh : kt;
        return vo_perr(c, second, "give one form: ratio and loss_factor, table, or hydro");
    }
    vo_pmark m = {c->plen, c->loc};
    if (kt) {
        m = vo_ppush_key(c, "table", kt);
        VO_TRY(read_table(c, vt, d));
    } else if (kh) {
        m = vo_ppush_key(c, "hydro", kh);
        VO_TRY(read_hydro(c, vh, d));
    } else {
        VO_TRY(read_const(c, n, d));
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* A copy of one axis' form for another axis (the table rows duplicated). */
static vibopt_status copy_form(vo_pctx *c, const vo_dyn *src, vo_dyn *dst)
{
    *dst = *src;
    if (src->kind != VO_DYN_TABLE)
        return VIBOPT_OK;
    dst->rows = malloc(3 * src->nrows * sizeof(double));
    if (!dst->rows) {
        dst->nrows = 0;   /* never the source's rows: each axis frees its own */
        return vo_pnomem(c);
    }
    memcpy(dst->rows, src->rows, 3 * src->nrows * sizeof(double));
    return VIBOPT_OK;
}

/* {u: FORM, v: FORM, w: FORM}, each optional (an axis left out keeps its static rate) */
static vibopt_status read_axes(vo_pctx *c, struct fy_node *n, vo_mount *mt)
{
    VO_TRY(vo_pcheck_keys(c, n, axis_keys));
    for (int a = 0; a < 3; a++) {
        struct fy_node *k, *v = vo_pget(n, axis_keys[a], &k);
        if (!k)
            continue;
        vo_pmark m = vo_ppush_key(c, axis_keys[a], k);
        VO_TRY(read_form(c, v, &mt->dyn[a]));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

static int has_axis_key(struct fy_node *n)
{
    for (int a = 0; a < 3; a++)
        if (vo_pget(n, axis_keys[a], NULL))
            return 1;
    return 0;
}

vibopt_status vo_parse_dynamic(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    struct fy_node *k, *n = vo_pget(item, "dynamic", &k);
    char desc[96];
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "dynamic", k);
    struct fy_node *kl;
    vo_pget(item, "loss_factor", &kl);
    if (kl)
        return vo_perr(c, k, "give either dynamic (its own loss factors) or loss_factor, not "
                             "both");
    n = vo_pderef(n);
    if (!n || !fy_node_is_mapping(n))
        return vo_perr(c, n, "expected a mapping (ratio and loss_factor, table, hydro, or per "
                             "axis u, v, w), got %s", vo_pdescribe(n, desc, sizeof desc));
    mt->dynamic = 1;
    if (has_axis_key(n))
        VO_TRY(read_axes(c, n, mt));
    else {
        VO_TRY(read_form(c, n, &mt->dyn[0]));
        VO_TRY(copy_form(c, &mt->dyn[0], &mt->dyn[1]));
        VO_TRY(copy_form(c, &mt->dyn[0], &mt->dyn[2]));
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}
