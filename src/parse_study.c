/* parse_study.c: STUB of the `study:` reader; the trade-study module replaces this file. */
#include "parse_impl.h"

/* vo_parse_study: accepts any `study:` value and stores nothing (yet). See parse_impl.h. */
vibopt_status vo_parse_study(vo_pctx *c, struct fy_node *study)
{
    /* the reader lives with the trade-study module (src/study_parse.c) */
    extern vibopt_status vo_study_parse(vo_pctx * ctx, struct fy_node * node);
    return vo_study_parse(c, study);
}
