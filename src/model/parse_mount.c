/* model/parse_mount.c: what a mount and a link's bushing share (the mount's properties:
 * rates, damping, travel, part, curves, rotational rates, dynamic:) and a body's inertia,
 * read for model/parse.c (bodies, mounts) and model/parse_links.c (links). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

#define TOL_REL 1e-9            /* inertia symmetry, positive definiteness, triangle inequality */

/* ---- a body's inertia -------------------------------------------------------------------- */

static const char *const inertia_keys[] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", NULL};

/* Principal moments ascending; positive definite; the largest not above the sum of the other
 * two (a real mass distribution: I1 + I2 >= I3). */
vibopt_status vo_pcheck_tensor(vo_pctx *c, struct fy_node *n, const double J[9])
{
    double A[9], w[3];
    memcpy(A, J, sizeof A);
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 3, A, 3, w) != 0 || !isfinite(w[2]))
        return vo_perr(c, n, "cannot compute the principal moments of inertia");
    if (!(w[2] > 0) || !(w[0] > TOL_REL * w[2]))
        return vo_perr(c, n,
                       "the inertia tensor must be positive definite, got principal moments "
                       "%.6g, %.6g, %.6g kg m^2",
                       w[0], w[1], w[2]);
    if (w[0] + w[1] < w[2] * (1 - TOL_REL))
        return vo_perr(c, n,
                       "principal moments %.6g, %.6g, %.6g kg m^2 violate the triangle "
                       "inequality (the largest may not exceed the sum of the other two)",
                       w[0], w[1], w[2]);
    return VIBOPT_OK;
}

static vibopt_status parse_inertia_map(vo_pctx *c, struct fy_node *n, double J[9])
{
    double mom[6] = {0, 0, 0, 0, 0, 0};
    VO_TRY(vo_pcheck_keys(c, n, inertia_keys));
    for (int i = 0; i < 6; i++)
        VO_TRY(vo_pnum(c, n, inertia_keys[i], VO_Q_INERTIA, i < 3 ? VO_REQ | VO_POS : 0, &mom[i],
                       NULL));
    /* products Ixy = integral x*y dm (CAD convention) enter the tensor negated */
    const double T[9] = {mom[0],  -mom[3], -mom[4], -mom[3], mom[1],
                         -mom[5], -mom[4], -mom[5], mom[2]};
    memcpy(J, T, sizeof T);
    return VIBOPT_OK;
}

static vibopt_status parse_inertia_tensor(vo_pctx *c, struct fy_node *n, double J[9])
{
    size_t rows;
    void *it = NULL;
    struct fy_node *row;
    char d[96];
    VO_TRY(vo_pseq_node(c, n, &rows));
    if (rows != 3)
        return vo_perr(c, n, "expected 3 rows [[..], [..], [..]], got %s",
                       vo_pdescribe(n, d, sizeof d));
    for (size_t i = 0; (row = fy_node_sequence_iterate(n, &it)) != NULL; i++) {
        vo_pmark m = vo_ppush_index(c, i, row);
        VO_TRY(vo_pvec_node(c, row, VO_Q_INERTIA, 0, 3, &J[3 * i]));
        vo_ppop(c, m);
    }
    double big = 0;
    for (int i = 0; i < 9; i++)
        big = fmax(big, fabs(J[i]));
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (fabs(J[3 * i + j] - J[3 * j + i]) > TOL_REL * big)
                return vo_perr(c, n, "must be symmetric, got [%d][%d] = %g but [%d][%d] = %g", i,
                               j, J[3 * i + j], j, i, J[3 * j + i]);
    return VIBOPT_OK;
}

vibopt_status vo_parse_inertia(vo_pctx *c, struct fy_node *item, double J[9])
{
    struct fy_node *k1, *k2, *n1 = vo_pget(item, "inertia", &k1);
    struct fy_node *n2 = vo_pget(item, "inertia_tensor", &k2);
    if (k1 && k2) {
        vo_ppush_key(c, "inertia_tensor", k2);
        return vo_perr(c, k2, "give either inertia or inertia_tensor, not both");
    }
    if (!k1 && !k2)
        return vo_perr(c, item, "missing required key 'inertia' (or 'inertia_tensor')");
    vo_pmark m = vo_ppush_key(c, k1 ? "inertia" : "inertia_tensor", k1 ? k1 : k2);
    struct fy_node *n = k1 ? n1 : n2;
    VO_TRY(k1 ? parse_inertia_map(c, n, J) : parse_inertia_tensor(c, n, J));
    VO_TRY(vo_pcheck_tensor(c, n, J));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* ---- a mount's properties ---------------------------------------------------------------- */

/* A link's bushing (contract 10.5): a mount's keys but for where it sits and how it turns,
 * which the link gives. */
const char *const vo_bushing_keys[] = {"stiffness", "damping", "loss_factor", "travel", "part",
                                       "curves", "dynamic", "rotational_stiffness",
                                       "rotational_damping", "compression", "attachment", NULL};

/* The mount's curves, or else its part's (copied: each mount owns its tables; the part's
 * k_ref stays the part's rate, so a stiffness the mount writes scales the part's curve). */
static vibopt_status parse_mount_curves(vo_pctx *c, struct fy_node *item, vo_mount *mt,
                                        const vo_part *part)
{
    int has;
    VO_TRY(vo_pcurves(c, item, mt->k, mt->law, &has));
    if (!has && part && part->has_curves) {
        for (int a = 0; a < 3; a++) {
            if (part->law[a].kind != VO_LAW_LINEAR && !(mt->k[a] > 0)) {
                struct fy_node *k, *v = vo_pget(item, "stiffness", &k);
                vo_ppush_key(c, "stiffness", k);
                return vo_perr(c, v, "the rate along %c is 0, but part '%s' has a curve on "
                                     "that axis", "uvw"[a], part->name);
            }
            if (!vo_law_copy(&mt->law[a], &part->law[a]))
                return vo_pnomem(c);
        }
    }
    mt->nonlinear = 0;
    for (int a = 0; a < 3; a++)
        mt->nonlinear |= mt->law[a].kind != VO_LAW_LINEAR;
    return VIBOPT_OK;
}

/* compression: {w: negative}: per axis the side whose deflection compresses the mount
 * (contract part three, "Travel sides"). */
static vibopt_status parse_compression(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    static const char *const axes[] = {"u", "v", "w", NULL};
    struct fy_node *k, *v = vo_pderef(vo_pget(item, "compression", &k));
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "compression", k);
    if (!v || !fy_node_is_mapping(v))
        return vo_perr(c, v ? v : k, "expected a mapping of axes to negative or positive, "
                                     "e.g. {w: negative}");
    VO_TRY(vo_pcheck_keys(c, v, axes));
    for (int a = 0; a < 3; a++) {
        const char *s;
        size_t len;
        int has;
        VO_TRY(vo_pstr(c, v, axes[a], 0, &s, &len, &has));
        if (!has)
            continue;
        if (len == 8 && (memcmp(s, "negative", 8) == 0 || memcmp(s, "positive", 8) == 0)) {
            mt->compression[a] = (signed char)(s[0] == 'n' ? -1 : 1);
            continue;
        }
        struct fy_node *ak, *av = vo_pget(v, axes[a], &ak);
        vo_ppush_key(c, axes[a], ak);
        return vo_perr(c, av, "expected negative or positive, got '%.*s'",
                       (int)(len > 40 ? 40 : len), s);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* stiffness, damping and travel, from the mount or else from its catalogue part */
static vibopt_status parse_mount_props(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    const vo_design *d = &c->p->design;
    const vo_part *part = NULL;
    size_t pi = VO_NONE;
    int has_part, has_k, has_c;
    VO_TRY(vo_pref(c, item, "part", "catalogue part", d->parts, d->nparts, sizeof *d->parts, 0,
                   &pi, &has_part));
    if (has_part) {
        part = &d->parts[pi];
        mt->part = part->name;
    }
    VO_TRY(vo_pvec(c, item, "stiffness", VO_Q_STIFFNESS, part ? VO_NONNEG : VO_NONNEG | VO_REQ,
                   3, mt->k, &has_k));
    if (has_k && mt->k[0] == 0 && mt->k[1] == 0 && mt->k[2] == 0) {
        struct fy_node *k, *v = vo_pget(item, "stiffness", &k);
        vo_ppush_key(c, "stiffness", k);
        return vo_perr(c, v, "must not be all zero");
    }
    if (!has_k)
        memcpy(mt->k, part->k, sizeof mt->k);
    VO_TRY(vo_pvec(c, item, "damping", VO_Q_DAMPING, VO_NONNEG, 3, mt->c, &has_c));
    if (!has_c && part && part->has_damping)
        memcpy(mt->c, part->c, sizeof mt->c);
    VO_TRY(vo_ptravel(c, item, &mt->limits, mt->travel, &mt->has_travel));
    if (!mt->has_travel && part && part->has_travel) {
        memcpy(mt->travel, part->travel, sizeof mt->travel);
        mt->limits = part->limits;
        mt->has_travel = 1;
    }
    VO_TRY(parse_compression(c, item, mt));
    VO_TRY(parse_mount_curves(c, item, mt, part));
    return vo_pnum(c, item, "loss_factor", VO_Q_NONE, VO_NONNEG, &mt->eta, NULL);
}

/* rotational_stiffness, rotational_damping (contract 10.4): about u v w, >= 0 */
static vibopt_status parse_mount_rotational(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    int has_k, has_c;
    VO_TRY(vo_pvec(c, item, "rotational_stiffness", VO_Q_ROT_STIFFNESS, VO_NONNEG, 3, mt->kr,
                   &has_k));
    VO_TRY(vo_pvec(c, item, "rotational_damping", VO_Q_ROT_DAMPING, VO_NONNEG, 3, mt->cr,
                   &has_c));
    const vo_part *q = NULL; /* a part's rotational rates, where the mount gives none */
    for (size_t i = 0; mt->part && i < c->p->design.nparts; i++)
        if (c->p->design.parts[i].name == mt->part)
            q = &c->p->design.parts[i];
    if (q && q->has_rotational && !has_k && !has_c) {
        vo_mount_take_rotational(mt, q);
        return VIBOPT_OK;
    }
    mt->rotational = 0;
    for (int a = 0; a < 3; a++)
        mt->rotational |= mt->kr[a] != 0 || mt->cr[a] != 0;
    return VIBOPT_OK;
}

/* A mount naming a part with dynamic: and giving neither dynamic: nor loss_factor has the
 * part's forms (its own win, as with curves). */
static vibopt_status take_part_dynamic(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    const vo_design *d = &c->p->design;
    const vo_part *q = NULL;
    for (size_t i = 0; mt->part && i < d->nparts; i++)
        if (d->parts[i].name == mt->part)
            q = &d->parts[i];
    if (!q || !q->has_dynamic || mt->dynamic || vo_pget(item, "loss_factor", NULL))
        return VIBOPT_OK;
    mt->dynamic = 1;
    for (int a = 0; a < 3; a++)
        if (!vo_dyn_copy(&mt->dyn[a], &q->dyn[a]))
            return vo_pnomem(c);
    return VIBOPT_OK;
}

vibopt_status vo_parse_mount_props(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    VO_TRY(parse_mount_props(c, item, mt));
    VO_TRY(parse_mount_rotational(c, item, mt));
    VO_TRY(vo_parse_dynamic(c, item, mt));
    VO_TRY(take_part_dynamic(c, item, mt));
    return vo_parse_attach(c, item, mt);
}
