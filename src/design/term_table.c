/* design/term_table.c: the objective terms' descriptor table, one entry per row of
 * vibopt/terms.h, each pointing at its term file's part (design/term_impl.h). */
#include "design/term_impl.h"

const vo_term_desc vo_terms[VIBOPT_NTERMS] = {
#define VO_X_TERM_ROW(id, key, option, label, unit) \
    [id] = {id, #key, option, label, unit, &vo_term_impl_##key},
    VIBOPT_TERM_LIST(VO_X_TERM_ROW)
#undef VO_X_TERM_ROW
};
