/* model/parse_study.c: the `study:` section: variants as YAML-level overrides, Pareto settings. */
#include <stdlib.h>
#include <string.h>
#include "vibopt/terms.h"
#include "model/parse_impl.h"
#include "model/terms_impl.h"
#include "model/ypath.h"

/* Apply one override key: value (a node of the problem file) to doc. */
static vibopt_status apply_one(vo_pctx *c, struct fy_document *doc, struct fy_node *key,
                               struct fy_node *val)
{
    vo_step st[VO_STEPS_MAX];
    size_t len;
    const char *s = fy_node_is_scalar(key) ? fy_node_get_scalar(key, &len) : NULL;
    size_t n = s ? vo_split_path(s, len, st, VO_STEPS_MAX) : 0;
    if (!n)
        return vo_perr(c, key, "expected a path like mounts[front-left].stiffness or "
                       "engine.idle, got '%.*s'", s ? (int)len : 0, s ? s : "");
    if (!st[0].bracket && st[0].len == 5 && !memcmp(st[0].s, "study", 5))
        return vo_perr(c, key, "a variant cannot override the study itself");
    struct fy_node *parent = fy_document_root(doc);
    for (size_t i = 0; i + 1 < n && parent; i++)
        parent = vo_ychild(parent, &st[i]);
    if (!parent)
        return vo_perr(c, key, "'%.*s': no such value in the problem file", (int)len, s);
    struct fy_node *copy = vo_yis_null(val) ? NULL : fy_node_copy(doc, val);
    if (!vo_yis_null(val) && !copy)
        return vo_pnomem(c);
    if (vo_yput(doc, parent, &st[n - 1], copy) != 0) {
        fy_node_free(copy);
        return vo_perr(c, key, "'%.*s': cannot %s here (a key of a mapping, [index], [name] "
                       "or [+] of a list)", (int)len, s, copy ? "set" : "delete");
    }
    return VIBOPT_OK;
}

/* The file without its study section: what every variant starts from (cloned once, so that
 * building n variants costs n copies of the problem, not n copies of the n-variant file). */
static struct fy_document *base_document(struct fy_node *study)
{
    struct fy_document *doc = fy_document_clone(fy_node_document(study));
    struct fy_node *root = doc ? fy_document_root(doc) : NULL;
    if (!root || (fy_node_mapping_lookup_pair_by_string(root, "study", 5) &&
                  vo_yremove_key(doc, root, "study", 5) != 0)) {
        fy_document_destroy(doc);
        return NULL;
    }
    return doc;
}

/* The text of base with the first `upto` overrides of set applied. */
static vibopt_status variant_text(vo_pctx *c, struct fy_document *base, struct fy_node *set,
                                  size_t upto, char **text, size_t *len)
{
    struct fy_document *doc = fy_document_clone(base);
    if (!doc || !fy_document_root(doc)) {
        fy_document_destroy(doc);
        return vo_pnomem(c);
    }
    vibopt_status st = VIBOPT_OK;
    void *it = NULL;
    struct fy_node_pair *pr;
    for (size_t i = 0; set && i < upto && (pr = fy_node_mapping_iterate(set, &it)); i++) {
        struct fy_node *k = fy_node_pair_key(pr);
        vo_pmark m = vo_ppush_key(c, fy_node_get_scalar0(k) ? fy_node_get_scalar0(k) : "?", k);
        st = apply_one(c, doc, k, vo_pderef(fy_node_pair_value(pr)));
        if (st != VIBOPT_OK)
            break;
        vo_ppop(c, m);
    }
    if (st == VIBOPT_OK) {
        *text = fy_emit_document_to_string(doc, FYECF_DEFAULT);
        *len = *text ? strlen(*text) : 0;
        if (!*text)
            st = vo_pnomem(c);
    }
    fy_document_destroy(doc);
    return st;
}

vibopt_status vo_study_variant_text(vo_pctx *c, struct fy_node *study, struct fy_node *set,
                                    size_t upto, char **text, size_t *len)
{
    struct fy_document *base = base_document(study);
    if (!base)
        return vo_pnomem(c);
    vibopt_status st = variant_text(c, base, set, upto, text, len);
    fy_document_destroy(base);
    return st;
}

/* The text of variant v: the file with every override of set applied (the reader in
 * model/load.c then loads it, blaming an invalid one on its first bad override). */
static vibopt_status build_variant(vo_pctx *c, struct fy_document *base, struct fy_node *set,
                                   vo_variant *v)
{
    int n = set ? fy_node_mapping_item_count(set) : 0;
    return variant_text(c, base, set, (size_t)n, &v->text, &v->len);
}

/* The variants' names by hash (open addressing, slots hold index + 1), so that telling a
 * duplicate costs one look-up, not a scan of every name before it. */
typedef struct name_set {
    size_t *slot;
    size_t mask;
} name_set;

static size_t name_hash(const char *s)
{
    size_t h = 14695981039346656037u & (size_t)-1;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * (size_t)1099511628211u;
    return h;
}

/* Add variant i's name; the index of the variant already so named, else VO_NONE. */
static size_t name_set_add(name_set *ns, const vo_variant *v, size_t i)
{
    size_t h = name_hash(v[i].name) & ns->mask;
    for (; ns->slot[h]; h = (h + 1) & ns->mask)
        if (!strcmp(v[ns->slot[h] - 1].name, v[i].name))
            return ns->slot[h] - 1;
    ns->slot[h] = i + 1;
    return VO_NONE;
}

/* The variant's name: a safe name, not used by an earlier variant (the baseline included). */
static vibopt_status variant_name(vo_pctx *c, struct fy_node *item, vo_study_def *d, size_t i,
                                  name_set *ns)
{
    struct fy_node *k;
    VO_TRY(vo_pname(c, item, "name", d->variants + i, 0, sizeof *d->variants, "variant"));
    size_t first = name_set_add(ns, d->variants, i);
    if (first == VO_NONE)
        return VIBOPT_OK;
    struct fy_node *v = vo_pget(item, "name", &k);
    vo_ppush_key(c, "name", k);
    return vo_perr(c, v, "duplicate variant name '%s' (already used by item %zu)",
                   d->variants[i].name, first);
}

static vibopt_status parse_variant(vo_pctx *c, struct fy_document *base, struct fy_node *item,
                                   vo_study_def *d, size_t i, name_set *ns)
{
    static const char *const keys[] = {"name", "set", NULL};
    struct fy_node *k, *set;
    VO_TRY(vo_pcheck_keys(c, item, keys));
    VO_TRY(variant_name(c, item, d, i, ns));
    d->variants[i].loc = vo_pnode_loc(c, item);
    set = vo_pderef(vo_pget(item, "set", &k));
    if (k && set && !fy_node_is_mapping(set)) {
        vo_ppush_key(c, "set", k);
        return vo_perr(c, set, "expected a mapping of path: value overrides");
    }
    vo_pmark m = k ? vo_ppush_key(c, "set", k) : (vo_pmark){c->plen, c->loc};
    VO_TRY(build_variant(c, base, k ? set : NULL, &d->variants[i]));
    vo_ppop(c, m);
    return VIBOPT_OK;
}

/* The baseline (when asked for) and the listed variants, each built from base. */
static vibopt_status build_variants(vo_pctx *c, struct fy_document *base, struct fy_node *list,
                                    vo_study_def *d, int baseline, name_set *ns)
{
    if (baseline) {
        d->variants[0].name = strdup("baseline");
        d->nvariants = 1;
        d->has_baseline = 1;
        if (!d->variants[0].name)
            return vo_pnomem(c);
        name_set_add(ns, d->variants, 0);
        VO_TRY(build_variant(c, base, NULL, &d->variants[0]));
    }
    void *it = NULL;
    struct fy_node *item;
    for (size_t i = 0; list && (item = fy_node_sequence_iterate(list, &it)) != NULL; i++) {
        vo_pmark mi = vo_ppush_index(c, i, item);
        d->nvariants++;
        VO_TRY(parse_variant(c, base, vo_pderef(item), d, d->nvariants - 1, ns));
        vo_ppop(c, mi);
    }
    return VIBOPT_OK;
}

static vibopt_status parse_variants(vo_pctx *c, struct fy_node *study, vo_study_def *d,
                                    int baseline)
{
    struct fy_node *k, *list = vo_pget(study, "variants", &k);
    size_t n = 0;
    vo_pmark m = k ? vo_ppush_key(c, "variants", k) : (vo_pmark){c->plen, c->loc};
    if (k) {
        VO_TRY(vo_pseq_node(c, list, &n));
        if (n > VO_LIST_MAX) /* the limit of every list of the file */
            return vo_perr(c, vo_pderef(list), "too many entries: %zu (at most %d, one variant "
                           "each)", n, VO_LIST_MAX);
    } else if (!baseline) {
        return vo_perr(c, study, "a study needs variants");
    }
    d->variants = calloc(n + 1, sizeof *d->variants);
    name_set ns = {NULL, 0};
    while (ns.mask < 2 * (n + 1)) /* at most half full */
        ns.mask = 2 * ns.mask + 1;
    ns.slot = calloc(ns.mask + 1, sizeof *ns.slot);
    struct fy_document *base = d->variants && ns.slot ? base_document(study) : NULL;
    if (!base) {
        free(ns.slot);
        return vo_pnomem(c);
    }
    vibopt_status st = build_variants(c, base, k ? vo_pderef(list) : NULL, d, baseline, &ns);
    fy_document_destroy(base);
    free(ns.slot);
    if (st == VIBOPT_OK)
        vo_ppop(c, m);
    return st;
}

static vibopt_status term_ref(vo_pctx *c, struct fy_node *map, const char *key, int *out)
{
    const char *s;
    size_t len;
    struct fy_node *k;
    VO_TRY(vo_pstr(c, map, key, VO_REQ, &s, &len, NULL));
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        if (strlen(vibopt_term_name(t)) == len && !memcmp(vibopt_term_name(t), s, len)) {
            *out = t;
            return VIBOPT_OK;
        }
    struct fy_node *v = vo_pget(map, key, &k);
    vo_ppush_key(c, key, k);
    return vo_perr(c, v, "unknown objective term '%.*s' (%s)", (int)len, s, vo_term_list());
}

static vibopt_status parse_pareto(vo_pctx *c, struct fy_node *n, vo_study_def *d)
{
    static const char *const keys[] = {"x", "y", "points", "variant", "max_evaluations", NULL};
    long points = 5, evals = 300;
    const char *s;
    size_t len;
    int has;
    VO_TRY(vo_pcheck_keys(c, n, keys));
    VO_TRY(term_ref(c, n, "x", &d->x));
    VO_TRY(term_ref(c, n, "y", &d->y));
    if (d->x == d->y)
        return vo_perr(c, n, "x and y must be two different terms");
    VO_TRY(vo_pint(c, n, "points", 2, 50, 0, &points, NULL));
    VO_TRY(vo_pint(c, n, "max_evaluations", 10, 1000000, 0, &evals, NULL));
    VO_TRY(vo_pstr(c, n, "variant", 0, &s, &len, &has));
    d->variant = has ? vo_pfind(d->variants, d->nvariants, sizeof *d->variants, s, len) : 0;
    if (d->variant == VO_NONE) {
        struct fy_node *k, *v = vo_pget(n, "variant", &k);
        vo_ppush_key(c, "variant", k);
        return vo_perr(c, v, "no variant named '%.*s'", (int)len, s);
    }
    if (!c->p->design.present)
        return vo_perr(c, n, "a Pareto sweep needs a design: section");
    d->points = (size_t)points;
    d->max_evaluations = (size_t)evals;
    d->has_pareto = 1;
    return VIBOPT_OK;
}

vibopt_status vo_parse_study(vo_pctx *c, struct fy_node *study)
{
    static const char *const keys[] = {"variants", "baseline", "pareto", NULL};
    int baseline = 1;
    struct fy_node *k, *n;
    study = vo_pderef(study);
    VO_TRY(vo_pcheck_keys(c, study, keys));
    vo_study_def *d = calloc(1, sizeof *d);
    if (!d)
        return vo_pnomem(c);
    c->p->study = d;
    VO_TRY(vo_pbool(c, study, "baseline", &baseline, NULL));
    VO_TRY(parse_variants(c, study, d, baseline));
    if ((n = vo_pget(study, "pareto", &k)), k) {
        vo_pmark m = vo_ppush_key(c, "pareto", k);
        VO_TRY(parse_pareto(c, vo_pderef(n), d));
        vo_ppop(c, m);
    }
    return VIBOPT_OK;
}
