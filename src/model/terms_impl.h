/* model/terms_impl.h: what the reader takes from the terms' rows (vibopt/terms.h), internal. */
#ifndef VO_TERMS_IMPL_H
#define VO_TERMS_IMPL_H

/* vo_term_option: the one option key term takes besides weight ("dofs", "load", ...), NULL
 * when it takes none or term is out of range. */
const char *vo_term_option(int term);

/* vo_term_list: every term's key in order, ", " between (static text). */
const char *vo_term_list(void);

#endif
