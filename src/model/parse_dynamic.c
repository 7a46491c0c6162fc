/* model/parse_dynamic.c: a mount's `dynamic:` block, the frequency- and amplitude-dependent
 * rates of its axes (README 'Dynamic rates'; contract 6.4, 10.1 to 10.3), read into
 * vo_mount.dyn, and the top-level `dynamic_amplitude:`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

static const char *const form_keys[] = {"ratio", "loss_factor", "table", "hydro",
                                        "amplitudes", NULL};
static const char *const entry_keys[] = {"amplitude", "ratio", "loss_factor", "table", "hydro",
                                         NULL};
static const char *const axis_keys[] = {"u", "v", "w", NULL};
static const char *const hydro_keys[] = {"peak_frequency", "peak_loss_angle",
                                         "track_frequency", "track_damping", "notch_frequency",
                                         "high_frequency_ratio", NULL};
static const char *const table_keys[] = {"columns", "rows", NULL};
static const char *const amp_keys[] = {"modes", "shock", NULL};

/* A table's columns: frequency, then ratio or storage_rate, then loss_factor or loss_angle */
typedef struct table_cols {
    int storage, angle;
    double ks;            /* the axis' stiffness (N/m), which storage rates are divided by */
} table_cols;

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

/* a storage rate (> 0, a stiffness) at x as a ratio to the axis' stiffness */
static vibopt_status read_storage(vo_pctx *c, struct fy_node *x, const table_cols *tc,
                                  double *ratio)
{
    double k;
    char buf[48];
    VO_TRY(vo_pnum_node(c, x, VO_Q_STIFFNESS, 0, &k));
    if (!(k > 0))
        return vo_perr(c, x, "a storage rate must be > 0, got %s",
                       vo_pshow(c, VO_Q_STIFFNESS, k, buf, sizeof buf));
    if (!(tc->ks > 0))
        return vo_perr(c, x, "a storage rate needs the axis' stiffness > 0 (its ratio is "
                             "storage_rate / stiffness); the axis' stiffness is 0");
    *ratio = k / tc->ks;
    return VIBOPT_OK;
}

/* a loss angle 0 <= phi < 90 deg at x */
static vibopt_status read_angle(vo_pctx *c, struct fy_node *x, double *phi)
{
    VO_TRY(vo_pnum_node(c, x, VO_Q_ANGLE, 0, phi));
    if (!(*phi >= 0 && *phi < 0.5 * VO_PI))
        return vo_perr(c, x, "a loss angle must lie in [0, 90) deg, got %g deg",
                       *phi * 180 / VO_PI);
    return VIBOPT_OK;
}

/* one row [f, ratio or storage rate, loss factor or angle] of a table into R[0..3) */
static vibopt_status read_row(vo_pctx *c, struct fy_node *row, const table_cols *tc,
                              double R[3])
{
    char desc[96];
    struct fy_node *r = vo_pderef(row);
    if (!r || !fy_node_is_sequence(r) || fy_node_sequence_item_count(r) != 3)
        return vo_perr(c, r, "expected a row [frequency, %s, %s], got %s",
                       tc->storage ? "storage rate" : "ratio",
                       tc->angle ? "loss angle" : "loss factor",
                       vo_pdescribe(r, desc, sizeof desc));
    void *it = NULL;
    struct fy_node *x;
    for (size_t j = 0; (x = fy_node_sequence_iterate(r, &it)) != NULL; j++) {
        vo_pmark m = vo_ppush_index(c, j, x);
        if (j == 0)
            VO_TRY(vo_pnum_node(c, x, VO_Q_FREQUENCY, VO_NONNEG, &R[0]));
        else if (j == 1 && tc->storage)
            VO_TRY(read_storage(c, x, tc, &R[1]));
        else if (j == 1)
            VO_TRY(read_ratio(c, x, &R[1]));
        else if (tc->angle)
            VO_TRY(read_angle(c, x, &R[2]));
        else
            VO_TRY(vo_pnum_node(c, x, VO_Q_NONE, VO_NONNEG, &R[2]));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

/* columns: [frequency, ratio | storage_rate, loss_factor | loss_angle] into tc */
static vibopt_status read_columns(vo_pctx *c, struct fy_node *n, table_cols *tc)
{
    static const char *const names[3][2] = {{"frequency", "frequency"},
                                             {"ratio", "storage_rate"},
                                             {"loss_factor", "loss_angle"}};
    char desc[96];
    n = vo_pderef(n);
    if (!n || !fy_node_is_sequence(n) || fy_node_sequence_item_count(n) != 3)
        return vo_perr(c, n, "expected [frequency, ratio or storage_rate, loss_factor or "
                             "loss_angle], got %s", vo_pdescribe(n, desc, sizeof desc));
    void *it = NULL;
    struct fy_node *x;
    int pick[3] = {0, 0, 0};
    for (size_t j = 0; (x = fy_node_sequence_iterate(n, &it)) != NULL; j++) {
        vo_pmark m = vo_ppush_index(c, j, x);
        const char *s;
        size_t len;
        VO_TRY(vo_pscalar(c, x, "a column name", &s, &len));
        int found = -1;
        for (int k = 0; k < 2 && found < 0; k++)
            if (strlen(names[j][k]) == len && memcmp(names[j][k], s, len) == 0)
                found = k;
        if (found < 0)
            return j == 0 ? vo_perr(c, x, "the first column must be frequency, got '%.*s'",
                                    (int)len, s)
                          : vo_perr(c, x, "column %zu must be %s or %s, got '%.*s'", j + 1,
                                    names[j][0], names[j][1], (int)len, s);
        pick[j] = found;
        vo_ppop(c, m);
    }
    tc->storage = pick[1];
    tc->angle = pick[2];
    return VIBOPT_OK;
}

/* the rows of a table (a list, or the rows: of a mapping with columns:) into d */
static vibopt_status read_rows(vo_pctx *c, struct fy_node *n, const table_cols *tc, vo_dyn *d)
{
    size_t rows;
    VO_TRY(vo_pseq_node(c, n, &rows));
    if (rows == 0 || rows > VO_LIST_MAX)
        return vo_perr(c, n, "expected 1 to %d rows [frequency, %s, %s], got %zu", VO_LIST_MAX,
                       tc->storage ? "storage rate" : "ratio",
                       tc->angle ? "loss angle" : "loss factor", rows);
    d->kind = VO_DYN_TABLE;
    d->storage = tc->storage;
    d->angle = tc->angle;
    d->rows = malloc(3 * rows * sizeof(double));
    if (!d->rows)
        return vo_pnomem(c);
    d->nrows = rows;
    void *it = NULL;
    struct fy_node *row;
    for (size_t i = 0; (row = fy_node_sequence_iterate(vo_pderef(n), &it)) != NULL; i++) {
        vo_pmark m = vo_ppush_index(c, i, row);
        double *R = d->rows + 3 * i;
        VO_TRY(read_row(c, row, tc, R));
        if (i > 0 && !(R[0] > R[-3]))
            return vo_perr(c, row, "the frequencies must increase strictly, got %g Hz after "
                                   "%g Hz", R[0], R[-3]);
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}

/* table: [[f, ratio, eta], ...] (part two) or {columns: [...], rows: [...]} (contract 10.1) */
static vibopt_status read_table(vo_pctx *c, struct fy_node *n, double ks, vo_dyn *d)
{
    table_cols tc = {0, 0, ks};
    struct fy_node *v = vo_pderef(n);
    if (!v || !fy_node_is_mapping(v))
        return read_rows(c, n, &tc, d);
    VO_TRY(vo_pcheck_keys(c, v, table_keys));
    struct fy_node *kc, *kr, *vc = vo_pget(v, "columns", &kc), *vr = vo_pget(v, "rows", &kr);
    if (kc) {
        vo_pmark m = vo_ppush_key(c, "columns", kc);
        VO_TRY(read_columns(c, vc, &tc));
        vo_ppop(c, m);
    }
    if (!kr)
        return vo_perr(c, v, "a table mapping needs rows: [[frequency, ...], ...]");
    vo_pmark m = vo_ppush_key(c, "rows", kr);
    VO_TRY(read_rows(c, vr, &tc, d));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* the inertia-track model (contract 10.3): four positive values, fn < ft, rho > 0 */
static vibopt_status read_track(vo_pctx *c, struct fy_node *n, vo_dyn *d)
{
    double ft = 0, zeta = 0, fn = 0, r = 0;
    char a[48], b[48];
    VO_TRY(vo_pnum(c, n, "track_frequency", VO_Q_FREQUENCY, VO_REQ | VO_POS, &ft, NULL));
    VO_TRY(vo_pnum(c, n, "track_damping", VO_Q_NONE, VO_REQ | VO_POS, &zeta, NULL));
    VO_TRY(vo_pnum(c, n, "notch_frequency", VO_Q_FREQUENCY, VO_REQ | VO_POS, &fn, NULL));
    VO_TRY(vo_pnum(c, n, "high_frequency_ratio", VO_Q_NONE, VO_REQ | VO_POS, &r, NULL));
    if (!(fn < ft)) {
        struct fy_node *k, *v = vo_pget(n, "notch_frequency", &k);
        vo_ppush_key(c, "notch_frequency", k);
        return vo_perr(c, v, "the notch frequency must lie below the track frequency "
                             "(b = fn / ft must be < 1), got fn = %s, ft = %s (b = %g)",
                       vo_pshow(c, VO_Q_FREQUENCY, fn, a, sizeof a),
                       vo_pshow(c, VO_Q_FREQUENCY, ft, b, sizeof b), fn / ft);
    }
    vo_dyn_track_set(d, ft, zeta, fn, r);
    if (!(d->rho > 0))
        return vo_perr(c, n, "the inertia track's low-frequency asymptote rho = (1 - r b^2) / "
                             "(1 - b^2) = %g must be > 0 (track_frequency %s, track_damping %g, "
                             "notch_frequency %s, high_frequency_ratio %g, b = %g): lower r "
                             "or the notch", d->rho,
                       vo_pshow(c, VO_Q_FREQUENCY, ft, a, sizeof a), zeta,
                       vo_pshow(c, VO_Q_FREQUENCY, fn, b, sizeof b), r, d->b);
    return VIBOPT_OK;
}

static vibopt_status read_hydro(vo_pctx *c, struct fy_node *n, vo_dyn *d)
{
    double fp = 0, phi = 0;
    VO_TRY(vo_pcheck_keys(c, n, hydro_keys));
    struct fy_node *kp, *kt = NULL;
    vo_pget(n, "peak_frequency", &kp);
    if (!kp)
        vo_pget(n, "peak_loss_angle", &kp);
    for (size_t i = 2; hydro_keys[i] && !kt; i++)
        vo_pget(n, hydro_keys[i], &kt);
    if (kp && kt)
        return vo_perr(c, kt, "give either the one-pole form (peak_frequency, "
                              "peak_loss_angle) or the inertia track (track_frequency, "
                              "track_damping, notch_frequency, high_frequency_ratio), not both");
    if (kt)
        return read_track(c, n, d);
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

static vibopt_status read_amplitudes(vo_pctx *c, struct fy_node *n, double ks, vo_dyn *d);

/* One form (constant, table, hydro or, when keys lists it, amplitudes) at mapping n into d;
 * ks is the axis' stiffness (a table's storage rates are divided by it). */
static vibopt_status read_form(vo_pctx *c, struct fy_node *n, double ks, vo_dyn *d,
                               const char *const *keys)
{
    struct fy_node *kt, *kh, *kr, *kl, *ka;
    VO_TRY(vo_pcheck_keys(c, n, keys));
    struct fy_node *vt = vo_pget(n, "table", &kt), *vh = vo_pget(n, "hydro", &kh);
    struct fy_node *va = vo_pget(n, "amplitudes", &ka);
    vo_pget(n, "ratio", &kr);
    vo_pget(n, "loss_factor", &kl);
    int forms = (kt != NULL) + (kh != NULL) + (ka != NULL) + (kr || kl);
    vo_loc at = vo_pnode_loc(c, n);
    d->line = at.line;
    d->col = at.col;
    const char *more = keys == form_keys ? ", or amplitudes" : "";
    if (forms == 0)
        return vo_perr(c, n, "expected ratio (and loss_factor), table or hydro%s", more);
    if (forms > 1) {
        struct fy_node *second = ka ? ka : kh ? kh : kt;
        return vo_perr(c, second, "give one form: ratio and loss_factor, table, or hydro%s",
                       more);
    }
    vo_pmark m = {c->plen, c->loc};
    if (kt) {
        m = vo_ppush_key(c, "table", kt);
        VO_TRY(read_table(c, vt, ks, d));
    } else if (kh) {
        m = vo_ppush_key(c, "hydro", kh);
        VO_TRY(read_hydro(c, vh, d));
    } else if (ka) {
        m = vo_ppush_key(c, "amplitudes", ka);
        VO_TRY(read_amplitudes(c, va, ks, d));
    } else {
        VO_TRY(read_const(c, n, d));
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* amplitudes: [{amplitude: A, FORM}, ...], A > 0 strictly increasing (contract 10.2) */
static vibopt_status read_amplitudes(vo_pctx *c, struct fy_node *n, double ks, vo_dyn *d)
{
    size_t count;
    VO_TRY(vo_pseq_node(c, n, &count));
    if (count == 0 || count > VO_LIST_MAX)
        return vo_perr(c, n, "expected 1 to %d entries {amplitude: A, and a form}, got %zu",
                       VO_LIST_MAX, count);
    d->kind = VO_DYN_AMPL;
    d->ampl = calloc(count, sizeof *d->ampl);
    d->entry = calloc(count, sizeof *d->entry);
    if (!d->ampl || !d->entry)
        return vo_pnomem(c);
    d->nampl = count;   /* entries not yet read are NONE and own nothing: vo_dyn_free is safe */
    void *it = NULL;
    struct fy_node *item;
    char a[48], b[48];
    for (size_t i = 0; (item = fy_node_sequence_iterate(vo_pderef(n), &it)) != NULL; i++) {
        vo_pmark m = vo_ppush_index(c, i, item);
        struct fy_node *e = vo_pderef(item), *k;
        VO_TRY(vo_pcheck_keys(c, e, entry_keys));
        VO_TRY(vo_pnum(c, e, "amplitude", VO_Q_LENGTH, VO_REQ | VO_POS, &d->ampl[i], NULL));
        if (i > 0 && !(d->ampl[i] > d->ampl[i - 1])) {
            struct fy_node *v = vo_pget(e, "amplitude", &k);
            vo_ppush_key(c, "amplitude", k);
            return vo_perr(c, v, "the amplitudes must increase strictly, got %s after %s",
                           vo_pshow(c, VO_Q_LENGTH, d->ampl[i], a, sizeof a),
                           vo_pshow(c, VO_Q_LENGTH, d->ampl[i - 1], b, sizeof b));
        }
        VO_TRY(read_form(c, e, ks, &d->entry[i], entry_keys));
        vo_ppop(c, m);
    }
    d->a_modes = d->ampl[0];
    d->a_shock = d->ampl[count - 1];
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
        VO_TRY(read_form(c, v, mt->k[a], &mt->dyn[a], form_keys));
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
        return vo_perr(c, n, "expected a mapping (ratio and loss_factor, table, hydro, "
                             "amplitudes, or per axis u, v, w), got %s", vo_pdescribe(n, desc, sizeof desc));
    mt->dynamic = 1;
    if (has_axis_key(n))
        VO_TRY(read_axes(c, n, mt));
    else   /* read once per axis: a storage rate's ratio is the axis' own */
        for (int a = 0; a < 3; a++)
            VO_TRY(read_form(c, n, mt->k[a], &mt->dyn[a], form_keys));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* dynamic_amplitude's amplitudes onto d when it is amplitude-dependent */
static void set_amplitudes(vo_dyn *d, int has_m, double am, int has_s, double as)
{
    if (d->kind != VO_DYN_AMPL)
        return;
    if (has_m)
        d->a_modes = am;
    if (has_s)
        d->a_shock = as;
}

/* the top-level dynamic_amplitude: {modes: A, shock: A} (contract 10.2) onto every
 * amplitude-dependent axis, the catalogue parts' too (the optimiser gives their forms to
 * mounts as they are); the defaults (first and last entry) were set by the reader */
vibopt_status vo_parse_dynamic_amplitude(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *k, *n = vo_pget(root, "dynamic_amplitude", &k);
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "dynamic_amplitude", k);
    VO_TRY(vo_pcheck_keys(c, n, amp_keys));
    double am = 0, as = 0;
    int has_m, has_s;
    VO_TRY(vo_pnum(c, n, "modes", VO_Q_LENGTH, VO_POS, &am, &has_m));
    VO_TRY(vo_pnum(c, n, "shock", VO_Q_LENGTH, VO_POS, &as, &has_s));
    vibopt_problem *p = c->p;
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            set_amplitudes(&p->mounts[i].dyn[a], has_m, am, has_s, as);
    for (size_t i = 0; i < p->design.nparts; i++)   /* read already, design: or not */
        for (int a = 0; a < 3; a++)
            set_amplitudes(&p->design.parts[i].dyn[a], has_m, am, has_s, as);
    vo_ppop(c, m);
    return VIBOPT_OK;
}

