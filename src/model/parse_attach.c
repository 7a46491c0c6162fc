/* model/parse_attach.c: a mount's `attachment:` block, the body-side structure in series
 * with the mount (contract 10.6), read into vo_mount.att. */
#include <string.h>
#include "model/parse_impl.h"

static const char *const attach_keys[] = {"stiffness", "damping", "dynamic", NULL};

/* An attachment's rate cannot depend on amplitude: the harmonic fixed point (contract 10.2)
 * follows the mounts' own axes, and an attachment's list would be taken at its first entry
 * in every sweep, silently. The error names the amplitudes key (for every axis or one). */
static vibopt_status no_amplitudes(vo_pctx *c, struct fy_node *n, const vo_attach *t)
{
    static const char *const ax[3] = {"u", "v", "w"};
    struct fy_node *kd, *d = vo_pderef(vo_pget(n, "dynamic", &kd));
    for (int a = 0; a < 3; a++) {
        if (t->dyn[a].kind != VO_DYN_AMPL)
            continue;
        vo_pmark m = vo_ppush_key(c, "dynamic", kd);
        struct fy_node *ka, *axis = vo_pderef(vo_pget(d, ax[a], &ka));
        if (ka)
            vo_ppush_key(c, ax[a], ka);
        else
            axis = d;
        vo_pget(axis, "amplitudes", &ka);
        vo_ppush_key(c, "amplitudes", ka);
        vibopt_status st = vo_perr(c, ka, "an attachment's rate cannot depend on the "
                                         "amplitude (the amplitude fixed point follows the "
                                         "mounts' own axes): give the attachment a frequency "
                                         "form (ratio and loss_factor, table or hydro)");
        vo_ppop(c, m);
        return st;
    }
    return VIBOPT_OK;
}

/* attachment.dynamic through the mount's own dynamic-form reader (a scratch mount holds
 * the forms, with the attachment's rates, which a table's storage rates are divided by;
 * their tables move into the attachment). */
static vibopt_status parse_attach_dynamic(vo_pctx *c, struct fy_node *n, vo_attach *t)
{
    vo_mount tmp;
    memset(&tmp, 0, sizeof tmp);
    memcpy(tmp.k, t->k, sizeof tmp.k);
    vibopt_status st = vo_parse_dynamic(c, n, &tmp);
    memcpy(t->dyn, tmp.dyn, sizeof t->dyn);   /* owned by t from here, freed with it */
    t->dynamic = tmp.dynamic;
    return st != VIBOPT_OK ? st : no_amplitudes(c, n, t);
}

/* every mount axis needs a rate for the pair (and its isolation_db) to mean anything */
static vibopt_status check_rates(vo_pctx *c, struct fy_node *k, const double rate[3],
                                 const char *whose)
{
    for (int a = 0; a < 3; a++)
        if (!(rate[a] > 0))
            return vo_perr(c, k, "the %s stiffness along %c is 0: an attachment needs a "
                                 "mount rate > 0 on every axis", whose, "uvw"[a]);
    return VIBOPT_OK;
}

/* item's attachment: into t (t->present 0 when item has none), the rates rate (the mount's
 * or the part's, named whose in messages) checked > 0 */
static vibopt_status parse_block(vo_pctx *c, struct fy_node *item, const double rate[3],
                                 const char *whose, vo_attach *t)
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
    vo_loc at = vo_pnode_loc(c, n);
    t->line = at.line;
    t->col = at.col;
    VO_TRY(vo_pcheck_keys(c, n, attach_keys));
    VO_TRY(vo_pvec(c, n, "stiffness", VO_Q_STIFFNESS, VO_REQ | VO_POS, 3, t->k, NULL));
    VO_TRY(vo_pvec(c, n, "damping", VO_Q_DAMPING, VO_NONNEG, 3, t->c, NULL));
    VO_TRY(parse_attach_dynamic(c, n, t));
    VO_TRY(check_rates(c, k, rate, whose));
    t->present = 1;
    vo_ppop(c, m);
    return VIBOPT_OK;
}

vibopt_status vo_parse_part_attach(vo_pctx *c, struct fy_node *item, vo_part *pt)
{
    return parse_block(c, item, pt->k, "part's", &pt->att);
}

/* The part mt names, when it has an attachment and the mount writes none: the part's, its
 * forms copied (the mount owns its tables). */
static vibopt_status take_part_attach(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    const vo_design *d = &c->p->design;
    const vo_part *q = NULL;
    for (size_t i = 0; mt->part && i < d->nparts; i++)
        if (d->parts[i].name == mt->part)
            q = &d->parts[i];
    if (mt->att.present || !q || !q->att.present)
        return VIBOPT_OK;
    mt->att = q->att;
    memset(mt->att.dyn, 0, sizeof mt->att.dyn);   /* none of q's tables, even on a failure */
    for (int a = 0; a < 3; a++)
        if (!vo_dyn_copy(&mt->att.dyn[a], &q->att.dyn[a]))
            return vo_pnomem(c);
    struct fy_node *k;
    vo_pget(item, "part", &k);
    vo_pmark m = vo_ppush_key(c, "part", k);
    VO_TRY(check_rates(c, k, mt->k, "mount's (its part carries an attachment)"));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* A mount with an attachment may be given any part of the catalogue by the optimiser: a
 * part with a zero rate would leave the pair without a mount rate on that axis. */
static vibopt_status check_catalogue(vo_pctx *c, struct fy_node *item, const vo_mount *mt)
{
    const vo_design *d = &c->p->design;
    for (size_t i = 0; mt->att.present && i < d->nparts; i++)
        for (int a = 0; a < 3; a++) {
            if (d->parts[i].k[a] > 0)
                continue;
            struct fy_node *k;
            const char *key = "attachment";   /* the mount's own, else the part's it took */
            if (vo_pget(item, key, &k), !k)
                vo_pget(item, key = "part", &k);
            vo_ppush_key(c, key, k);
            return vo_perr(c, k, "catalogue part '%s' has stiffness 0 along %c and the "
                                 "optimiser may give it to this mount, whose attachment needs "
                                 "a mount rate > 0 on every axis", d->parts[i].name, "uvw"[a]);
        }
    return VIBOPT_OK;
}

vibopt_status vo_parse_attach(vo_pctx *c, struct fy_node *item, vo_mount *mt)
{
    VO_TRY(parse_block(c, item, mt->k, "mount's", &mt->att));
    VO_TRY(take_part_attach(c, item, mt));
    return check_catalogue(c, item, mt);
}

vibopt_status vo_parse_cons_isolation(vo_pctx *c, struct fy_node *n, vo_constraint *k)
{
    if (!vo_problem_has_attach(c->p))
        return vo_perr(c, n, "no mount has an attachment: isolation_db is the isolation "
                             "across a mount and its attachment (give a mount attachment: "
                             "{stiffness: [..]})");
    return vo_pnum(c, n, "min", VO_Q_NONE, VO_REQ, &k->min, &k->has_min);
}
