/* model/parse_links.c: `links:` (torque rods, contract 10.5), expanded as they are read into
 * a rigid body and two bushings (mounts LINK.from, LINK.to) whose u runs along the rod. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"


static const char *const link_keys[] = {"name", "from", "to", "mass", "inertia",
                                        "inertia_tensor", "bushings", NULL};
static const char *const end_keys[] = {"body", "position", NULL};
static const char *const bushings_keys[] = {"from", "to", NULL};
static const char *const end_names[2] = {"from", "to"};

/* One end: {body: NAME | ground, position: [x, y, z]}; the body among the first nb. */
static vibopt_status parse_end(vo_pctx *c, struct fy_node *item, int e, size_t nb,
                               size_t *body, double pos[3])
{
    struct fy_node *k, *n = vo_pget(item, end_names[e], &k);
    if (!k)
        return vo_perr(c, item, "missing required key '%s' ({body: NAME, position: [x, y, z]})",
                       end_names[e]);
    vo_pmark m = vo_ppush_key(c, end_names[e], k);
    VO_TRY(vo_pcheck_keys(c, n, end_keys));
    const char *s;
    size_t len;
    VO_TRY(vo_pstr(c, n, "body", VO_REQ, &s, &len, NULL));
    *body = VO_GROUND;
    if (!(len == 6 && memcmp(s, "ground", 6) == 0))
        VO_TRY(vo_pref(c, n, "body", "body", c->p->bodies, nb, sizeof *c->p->bodies, VO_REQ,
                       body, NULL));
    VO_TRY(vo_pvec(c, n, "position", VO_Q_LENGTH, VO_REQ, 3, pos, NULL));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* The link's name, its body's; the bushings' names NAME.from and NAME.to, unique among the
 * mounts before them. */
static vibopt_status parse_names(vo_pctx *c, struct fy_node *item, size_t bi, size_t mi)
{
    vibopt_problem *p = c->p;
    VO_TRY(vo_pname(c, item, "name", p->bodies, bi, sizeof *p->bodies, "body or link"));
    const char *name = p->bodies[bi].name;
    struct fy_node *k, *v = vo_pget(item, "name", &k);
    vo_pmark m = vo_ppush_key(c, "name", k);
    if (strcmp(name, "ground") == 0)
        return vo_perr(c, v, "'ground' is reserved for the fixed end of mounts");
    if (strlen(name) + 5 > VO_NAME_MAX)
        return vo_perr(c, v, "a link's name may have at most %d characters (its bushings are "
                             "NAME.from and NAME.to), got %zu", VO_NAME_MAX - 5, strlen(name));
    for (int e = 0; e < 2; e++) {
        char buf[VO_NAME_MAX + 8];
        snprintf(buf, sizeof buf, "%s.%s", name, end_names[e]);
        size_t first = vo_pfind(p->mounts, mi + (size_t)e, sizeof *p->mounts, buf, strlen(buf));
        if (first != VO_NONE)
            return vo_perr(c, v, "the link's bushing '%s' has the name of mount %zu", buf,
                           first);
        if (!(p->mounts[mi + (size_t)e].name = strdup(buf)))
            return vo_pnomem(c);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* Inertia given as a body's (inertia: or inertia_tensor:, global axes), else the slender
 * rod's: m L^2 / 12 across, m r^2 / 2 about the rod, turned into the global axes (the
 * bushings placed, the rod's length L). */
static vibopt_status parse_link_inertia(vo_pctx *c, struct fy_node *item, vo_body *b,
                                        vo_mount *ms, double L)
{
    struct fy_node *k1, *k2;
    vo_pget(item, "inertia", &k1);
    vo_pget(item, "inertia_tensor", &k2);
    if (k1 || k2)
        return vo_parse_inertia(c, item, b->J);
    b->link_rod = 1;
    vo_link_place(b, &ms[0], &ms[1]);
    struct fy_node *k, *v = vo_pget(item, "mass", &k);
    vo_pmark m = vo_ppush_key(c, "mass", k);
    /* 2 m L^2 / 12 >= m r^2 / 2: a real mass distribution needs L >= sqrt(3) r */
    if (!(L >= sqrt(3.0) * VO_LINK_RADIUS))
        return vo_perr(c, v, "a link %.3g mm long is too short for the slender rod's inertia "
                             "(m L^2 / 12 across, m r^2 / 2 about it, r = %g mm, needs L >= "
                             "%.3g mm): give its inertia", 1e3 * L, 1e3 * VO_LINK_RADIUS,
                       1e3 * sqrt(3.0) * VO_LINK_RADIUS);
    VO_TRY(vo_pcheck_tensor(c, v, b->J));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* bushings: {from: MOUNT, to: MOUNT}, each a mount's keys without where it sits. */
static vibopt_status parse_bushings(vo_pctx *c, struct fy_node *item, vo_mount *ms)
{
    struct fy_node *k, *n = vo_pget(item, "bushings", &k);
    if (!k)
        return vo_perr(c, item, "missing required key 'bushings' ({from: {stiffness: ..}, to: "
                                "{stiffness: ..}})");
    vo_pmark m = vo_ppush_key(c, "bushings", k);
    VO_TRY(vo_pcheck_keys(c, n, bushings_keys));
    for (int e = 0; e < 2; e++) {
        struct fy_node *ke, *ne = vo_pget(n, end_names[e], &ke);
        if (!ke)
            return vo_perr(c, n, "missing required key '%s' (the bushing at the link's %s end)",
                           end_names[e], end_names[e]);
        vo_pmark me = vo_ppush_key(c, end_names[e], ke);
        ms[e].loc = vo_pnode_loc(c, ne); /* where the bushing's own numbers are */
        VO_TRY(vo_pcheck_keys(c, ne, vo_bushing_keys));
        VO_TRY(vo_parse_mount_props(c, ne, &ms[e]));
        vo_ppop(c, me);
    }
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* Link item: its body at bodies[bi], its bushings at mounts[mi], mounts[mi + 1]. The
 * counts grow first, so that a failure part-way frees what was read. */
static vibopt_status parse_link(vo_pctx *c, struct fy_node *item, size_t bi, size_t mi)
{
    vibopt_problem *p = c->p;
    vo_body *b = &p->bodies[bi];
    vo_mount *ms = &p->mounts[mi];
    size_t ends[2];
    double P[2][3];
    p->nbodies = bi + 1;
    p->nmounts = mi + 2;
    b->loc = ms[0].loc = ms[1].loc = vo_pnode_loc(c, item);
    VO_TRY(vo_pcheck_keys(c, item, link_keys));
    VO_TRY(parse_names(c, item, bi, mi));
    for (int i = 0; i < 2; i++)
        VO_TRY(parse_end(c, item, i, bi, &ends[i], P[i]));
    if (ends[0] == VO_GROUND && ends[1] == VO_GROUND)
        return vo_perr(c, item, "a link needs a body at one end at least, got ground at both");
    double L = hypot(hypot(P[1][0] - P[0][0], P[1][1] - P[0][1]), P[1][2] - P[0][2]);
    if (!(L > 0)) {
        struct fy_node *kt, *kp, *to = vo_pget(item, "to", &kt);
        struct fy_node *n = vo_pget(to, "position", &kp);
        vo_ppush_key(c, "to", kt);
        vo_ppush_key(c, "position", kp);
        return vo_perr(c, n, "the link has zero length: from and to are the same point");
    }
    VO_TRY(vo_pnum(c, item, "mass", VO_Q_MASS, VO_REQ | VO_POS, &b->mass, NULL));
    for (int i = 0; i < 2; i++) {
        vo_mount *mt = &ms[i];
        mt->link_end = i + 1;
        mt->body = bi;
        mt->to = ends[i];
        memcpy(mt->pos, P[i], sizeof mt->pos);
    }
    vo_link_place(b, &ms[0], &ms[1]); /* the COG at the midpoint, u along the rod */
    VO_TRY(parse_link_inertia(c, item, b, ms, L));
    VO_TRY(parse_bushings(c, item, ms));
    /* springs at two points of the rod's axis cannot hold a turn about it */
    if (!(ms[0].kr[0] > 0) && !(ms[1].kr[0] > 0))
        return vo_perr(c, item, "link '%s' spins freely about its own axis (no bushing "
                                "restrains it): give a bushing a rotational_stiffness about u",
                       b->name);
    return VIBOPT_OK;
}

/* The catalogue stage puts a part on every mount, a link's bushings too (design/
 * catalogue.c, vo_mount_take_part), and a part's rotational rates replace the bushing's: a
 * part with rotational rates but none about u (rotational_damping alone, or
 * rotational_stiffness [0, ..]) may go on both bushings of a link, which then spins freely
 * (contract 10.5). Refused at the part's key, naming the part and the first link. */
static vibopt_status check_link_parts(vo_pctx *c, struct fy_node *root, size_t link_body)
{
    const vo_design *d = &c->p->design;
    for (size_t q = 0; q < d->nparts; q++) {
        const vo_part *pt = &d->parts[q];
        if (!pt->has_rotational || pt->kr[0] > 0)
            continue;
        struct fy_node *kd, *kc, *kr, *dn = vo_pderef(vo_pget(root, "design", &kd));
        struct fy_node *cat = vo_pderef(vo_pget(dn, "catalogue", &kc));
        struct fy_node *item = vo_pderef(fy_node_sequence_get_by_index(cat, (int)q));
        vo_pget(item, "rotational_stiffness", &kr);
        const char *key = kr ? "rotational_stiffness" : "rotational_damping";
        struct fy_node *v = vo_pget(item, key, &kr);
        vo_ppush_key(c, "design", kd);
        vo_ppush_key(c, "catalogue", kc);
        vo_ppush_index(c, q, item);
        vo_ppush_key(c, key, kr);
        return vo_perr(c, v ? v : item, "part '%s' has no rotational_stiffness about u, "
                                        "yet its rotational rates replace a bushing's where "
                                        "the catalogue stage puts it: on both bushings of link "
                                        "'%s' it leaves the link spinning freely about its own "
                                        "axis: give the part a rotational_stiffness about u",
                       pt->name, c->p->bodies[link_body].name);
    }
    return VIBOPT_OK;
}

vibopt_status vo_parse_links(vo_pctx *c, struct fy_node *root)
{
    vibopt_problem *p = c->p;
    struct fy_node *k, *n = vo_pget(root, "links", &k), *item;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "links", k);
    size_t count;
    VO_TRY(vo_pseq_node(c, n, &count));
    n = vo_pderef(n);
    if (count > VO_BODIES_MAX || p->nbodies + count > VO_BODIES_MAX ||
        p->nmounts + 2 * count > VO_MOUNTS_MAX)
        return vo_perr(c, n, "too many links: %zu (at most %d bodies and %d mounts in all)",
                       count, VO_BODIES_MAX, VO_MOUNTS_MAX);
    size_t nb = p->nbodies, nm = p->nmounts;
    vo_body *bodies = realloc(p->bodies, (nb + count + 1) * sizeof *bodies);
    if (!bodies)
        return vo_pnomem(c);
    p->bodies = bodies;
    memset(bodies + nb, 0, (count + 1) * sizeof *bodies);
    vo_mount *mounts = realloc(p->mounts, (nm + 2 * count + 1) * sizeof *mounts);
    if (!mounts)
        return vo_pnomem(c);
    p->mounts = mounts;
    memset(mounts + nm, 0, (2 * count + 1) * sizeof *mounts);
    void *it = NULL;
    for (size_t i = 0; (item = fy_node_sequence_iterate(n, &it)) != NULL && i < count; i++) {
        vo_pmark mi = vo_ppush_index(c, i, item);
        struct fy_node *d = vo_pderef(item);
        VO_TRY(parse_link(c, d ? d : item, nb + i, nm + 2 * i));
        vo_ppop(c, mi);
    }
    vo_ppop(c, m);
    return count ? check_link_parts(c, root, nb) : VIBOPT_OK;
}
