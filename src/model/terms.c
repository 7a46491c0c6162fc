/* model/terms.c: key names of the objective terms and constraint kinds, the terms' option keys,
 * labels and units (see vibopt/terms.h). */
#include <stddef.h>
#include "vibopt/terms.h"
#include "model/terms_impl.h"

#define VO_TERM_COLUMN(col)                                                              \
    static const char *const term_##col##s[] = {                                          \
        VIBOPT_TERM_LIST(VO_X_TERM_##col)                                                 \
    };
#define VO_X_TERM_key(id, key, option, label, unit) [id] = #key,
#define VO_X_TERM_option(id, key, option, label, unit) [id] = option,
#define VO_X_TERM_label(id, key, option, label, unit) [id] = label,
#define VO_X_TERM_unit(id, key, option, label, unit) [id] = unit,
VO_TERM_COLUMN(key)
VO_TERM_COLUMN(option)
VO_TERM_COLUMN(label)
VO_TERM_COLUMN(unit)

/* every key, ", " between: the list the reader's messages give */
#define VO_X_TERM_listed(id, key, option, label, unit) ", " #key
static const char term_list[] = "" VIBOPT_TERM_LIST(VO_X_TERM_listed);

static const char *const cons_names[] = {
#define VIBOPT_X_CONS(id, name) name,
    VIBOPT_CONS_LIST(VIBOPT_X_CONS)
#undef VIBOPT_X_CONS
};

static int in_range(int term) { return term >= 0 && term < VIBOPT_NTERMS; }

const char *vibopt_term_name(int term) { return in_range(term) ? term_keys[term] : ""; }
const char *vibopt_term_label(int term) { return in_range(term) ? term_labels[term] : ""; }
const char *vibopt_term_unit(int term) { return in_range(term) ? term_units[term] : ""; }
const char *vo_term_option(int term) { return in_range(term) ? term_options[term] : NULL; }
const char *vo_term_list(void) { return term_list + 2; }

const char *vibopt_constraint_name(int cons)
{
    return cons >= 0 && cons < VIBOPT_NCONS ? cons_names[cons] : "";
}
