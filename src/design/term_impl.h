/* design/term_impl.h: the objective terms' descriptor table (internal): each term's row of
 * vibopt/terms.h (key, option key, label, unit) with what its file src/design/term_KEY.c
 * says (what it needs, what it is relative to, how it is evaluated). */
#ifndef VO_TERM_IMPL_H
#define VO_TERM_IMPL_H

#include "vibopt/terms.h"
#include "design/objective_impl.h"

/* What a term needs evaluated beyond the modes (the objective plans the analyses from the
 * enabled terms' needs and the constraints'). */
enum {
    VO_NEEDS_MODES = 0,           /* the modes only (always computed) */
    VO_NEEDS_STATIC = 1 << 0,     /* the static load cases */
    VO_NEEDS_SHOCK = 1 << 1,      /* the shocks' peak deflections (o->shock_ratio) */
    VO_NEEDS_SWEEP = 1 << 2,      /* the harmonic sweeps' peak transmissibility (o->tpeak) */
    VO_NEEDS_GROUND_FORCES = 1 << 3  /* one harmonic's rms ground force (o->iso_rms) */
};

/* What a term's file defines, as vo_term_impl_KEY. */
typedef struct vo_term_impl {
    unsigned needs;           /* VO_NEEDS_* */
    const char *reference;    /* what the term's value is relative to, in words */
    /* The term's unweighted value for the design o has just evaluated (its analyses done,
     * m its modes); a term that cannot apply to the problem is 0. May set the result's
     * details of the term (o->res.tra, o->res.transmissibility_hz); allocates nothing. */
    double (*eval)(vibopt_objective *o, const vibopt_modes *m);
} vo_term_impl;

/* A term: its row and its file's part. */
typedef struct vo_term_desc {
    vibopt_term id;
    const char *key, *option, *label, *unit;
    const vo_term_impl *impl;
} vo_term_desc;

#define VO_X_TERM_IMPL(id, key, option, label, unit) extern const vo_term_impl vo_term_impl_##key;
VIBOPT_TERM_LIST(VO_X_TERM_IMPL)
#undef VO_X_TERM_IMPL

/* The table, indexed by vibopt_term (design/term_table.c). */
extern const vo_term_desc vo_terms[VIBOPT_NTERMS];

#endif
