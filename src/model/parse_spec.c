/* model/parse_spec.c: the top-level spec_frequencies: list (contract 10.7), the
 * frequencies at which mounts.csv gives every mount axis' storage rate and loss angle. */
#include <stdio.h>
#include <string.h>
#include "model/parse_impl.h"

vibopt_status vo_parse_spec_frequencies(vo_pctx *c, struct fy_node *root)
{
    vibopt_problem *p = c->p;
    struct fy_node *k, *v = vo_pget(root, "spec_frequencies", &k);
    size_t n;
    if (!k)
        return VIBOPT_OK;
    vo_pmark m = vo_ppush_key(c, "spec_frequencies", k);
    VO_TRY(vo_pseq_node(c, v, &n));
    v = vo_pderef(v);
    if (n == 0 || n > VO_SPEC_MAX)
        return vo_perr(c, v, "expected 1 to %d frequencies, e.g. [10 Hz, 25 Hz, 100 Hz], got %zu",
                       VO_SPEC_MAX, n);
    void *it = NULL;
    struct fy_node *x;
    for (size_t i = 0; (x = fy_node_sequence_iterate(v, &it)) != NULL && i < n; i++) {
        vo_pmark mi = vo_ppush_index(c, i, x);
        double f;
        VO_TRY(vo_pnum_node(c, x, VO_Q_FREQUENCY, VO_POS, &f));
        if (i > 0 && !(f > p->spec[i - 1]))
            return vo_perr(c, x, "the frequencies must increase strictly, got %g Hz after %g Hz",
                           f, p->spec[i - 1]);
        /* mounts.csv names its columns by the frequency to 6 significant digits */
        char a[32], b[32];
        snprintf(a, sizeof a, "%.6g", f);
        snprintf(b, sizeof b, "%.6g", i > 0 ? p->spec[i - 1] : 0.0);
        if (i > 0 && strcmp(a, b) == 0)
            return vo_perr(c, x, "%.9g Hz and %.9g Hz are the same to 6 significant digits "
                                 "(mounts.csv's column names): give them further apart",
                           p->spec[i - 1], f);
        p->spec[i] = f;
        vo_ppop(c, mi);
    }
    p->nspec = n;
    p->spec_loc = vo_pnode_loc(c, k);
    vo_ppop(c, m);
    return VIBOPT_OK;
}
