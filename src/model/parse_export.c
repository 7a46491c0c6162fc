/* model/parse_export.c: the top-level export: list (contract 12.4), the finite-element decks
 * written beside results.json, e.g. export: [nastran, calculix]. */
#include "model/parse_impl.h"
#include "vibopt/export.h"

vibopt_status vo_parse_export(vo_pctx *c, struct fy_node *root)
{
    vibopt_problem *p = c->p;
    struct fy_node *k, *v = vo_pget(root, "export", &k);
    size_t n;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "export", k);
    VO_TRY(vo_pseq_node(c, v, &n));
    v = vo_pderef(v);
    void *it = NULL;
    struct fy_node *x;
    unsigned mask = 0;
    for (size_t i = 0; (x = fy_node_sequence_iterate(v, &it)) != NULL && i < n; i++) {
        vo_pmark mi = vo_ppush_index(c, i, x);
        const char *s;
        size_t len;
        VO_TRY(vo_pscalar(c, x, "an export format", &s, &len));
        unsigned bit = vibopt_export_format(s, len);
        if (!bit)
            return vo_perr(c, x, "unknown export format '%.*s' (known: %s)",
                           (int)(len > 64 ? 64 : len), s, vibopt_export_known());
        mask |= bit;
        vo_ppop(c, mi);
    }
    p->export_formats = mask;
    vo_ppop(c, m);
    return VIBOPT_OK;
}
