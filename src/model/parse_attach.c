/* model/parse_attach.c: a mount's `attachment:` block, the body-side structure in series
 * with the mount (contract 10.6), read into vo_mount.att. */
#include <string.h>
#include "model/parse_impl.h"

static const char *const attach_keys[] = {"stiffness", "damping", "dynamic", NULL};

/* attachment.dynamic through the mount's own dynamic-form reader (a scratch mount holds
 * the forms; their tables move into the attachment). */
static vibopt_status parse_attach_dynamic(vo_pctx *c, struct fy_node *n, vo_attach *t)
{
    vo_mount tmp;
    memset(&tmp, 0, sizeof tmp);
    vibopt_status st = vo_parse_dynamic(c, n, &tmp);
    memcpy(t->dyn, tmp.dyn, sizeof t->dyn);   /* owned by t from here, freed with it */
    t->dynamic = tmp.dynamic;
    return st;
}

/* every mount axis needs a rate for the pair (and its isolation_db) to mean anything */
static vibopt_status check_mount_rates(vo_pctx *c, struct fy_node *k, const vo_mount *mt)
{
    for (int a = 0; a < 3; a++)
        if (!(mt->k[a] > 0))
            return vo_perr(c, k, "the mount's stiffness along %c is 0: an attachment needs a "
                                 "mount rate > 0 on every axis", "uvw"[a]);
    return VIBOPT_OK;
}

vibopt_status vo_parse_attach(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    char desc[96];
    struct fy_node *k, *n = vo_pderef(vo_pget(item, "attachment", &k));
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "attachment", k);
    if (!n || !fy_node_is_mapping(n))
        return vo_perr(c, n ? n : k, "expected a mapping {stiffness: [ku, kv, kw], damping: "
                                     "[..], dynamic: ..}, got %s",
                       vo_pdescribe(n, desc, sizeof desc));
    vo_attach *t = &mt->att;
    vo_loc at = vo_pnode_loc(c, n);
    t->line = at.line;
    t->col = at.col;
    VO_TRY(vo_pcheck_keys(c, n, attach_keys));
    VO_TRY(vo_pvec(c, n, "stiffness", VO_Q_STIFFNESS, VO_REQ | VO_POS, 3, t->k, NULL));
    VO_TRY(vo_pvec(c, n, "damping", VO_Q_DAMPING, VO_NONNEG, 3, t->c, NULL));
    VO_TRY(parse_attach_dynamic(c, n, t));
    VO_TRY(check_mount_rates(c, k, mt));
    t->present = 1;
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_parse_cons_isolation(vo_pctx *c, struct fy_node *n, vo_constraint *k)
{
    if (!vo_problem_has_attach(c->p))
        return vo_perr(c, n, "no mount has an attachment: isolation_db is the isolation "
                             "across a mount and its attachment (give a mount attachment: "
                             "{stiffness: [..]})");
    return vo_pnum(c, n, "min", VO_Q_NONE, VO_REQ, &k->min, &k->has_min);
}
