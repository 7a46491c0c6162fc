/* model/parse_sensitivity.c: the top-level `sensitivity:` (contract 12.1): an empty mapping
 * (no keys yet: every key is refused, so a misspelt option cannot pass unnoticed). */
#include "model/parse_impl.h"

vibopt_status vo_parse_sensitivity(vo_pctx *c, struct fy_node *root)
{
    struct fy_node *k, *n = vo_pderef(vo_pget(root, "sensitivity", &k));
    char d[96];
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "sensitivity", k);
    if (!n || !fy_node_is_mapping(n))
        return vo_perr(c, n ? n : k, "expected an empty mapping {} (sensitivity: takes no keys), "
                                     "got %s", vo_pdescribe(n, d, sizeof d));
    void *it = NULL;
    struct fy_node_pair *pr = fy_node_mapping_iterate(n, &it);
    if (pr)
        return vo_perr(c, fy_node_pair_key(pr), "unknown key %s (sensitivity: takes no keys)",
                       vo_pdescribe(fy_node_pair_key(pr), d, sizeof d));
    c->p->sensitivity = 1;
    vo_ppop(c, m);
    return VIBOPT_OK;
}
