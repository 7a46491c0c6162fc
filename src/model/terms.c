/* model/terms.c: key names of the objective terms and constraint kinds (see vibopt/terms.h). */
#include "vibopt/terms.h"

static const char *const term_names[] = {
#define VIBOPT_X_TERM(id, name) name,
    VIBOPT_TERM_LIST(VIBOPT_X_TERM)
#undef VIBOPT_X_TERM
};

static const char *const cons_names[] = {
#define VIBOPT_X_CONS(id, name) name,
    VIBOPT_CONS_LIST(VIBOPT_X_CONS)
#undef VIBOPT_X_CONS
};

const char *vibopt_term_name(int term)
{
    return term >= 0 && term < VIBOPT_NTERMS ? term_names[term] : "";
}

const char *vibopt_constraint_name(int cons)
{
    return cons >= 0 && cons < VIBOPT_NCONS ? cons_names[cons] : "";
}
