/* solve/states.h: the operating states of one design (contract 11.1): the equilibrium of
 * every distinct load case an analysis names as its operating point, and "none", each with
 * the problem linearised there, computed once per design (internal). */
#ifndef VO_STATES_H
#define VO_STATES_H

#include "model/problem_impl.h"
#include "solve/operating.h"

/* One operating state after vo_states_run. */
typedef struct vo_state {
    size_t load;                 /* its load case; VO_NONE: none (the problem as written) */
    const vibopt_problem *view;  /* what the linear analyses at this state run on: the
                                  * load case's linearised view (operating.h), for none the
                                  * design itself (or, when the design has a top-level
                                  * operating_point, a view of it with none) */
    const double *q;             /* the equilibrium (6 nbodies); NULL for none */
    vo_operating *op;            /* its workspace (owned by the set) */
} vo_state;

typedef struct vo_states vo_states;

/* vo_states_create: the states p's analyses name: the top-level operating_point, the modes'
 * (vo_state_of(p, &p->modes_op)), every shock's and harmonic's, each distinct one once, the
 * modes' first. NULL when out of memory. p is borrowed only for its sizes and names. */
vo_states *vo_states_create(const vibopt_problem *p);
void vo_states_free(vo_states *s);

/* vo_states_add: one more state (a load case or VO_NONE), e.g. an event's start; nothing
 * when s has it already. Call before vo_states_run. VIBOPT_ENOMEM when it cannot grow. */
vibopt_status vo_states_add(vo_states *s, const vibopt_problem *p, size_t load);

/* vo_states_run: every state's equilibrium of p (the design analysed; a moved design of
 * the same problem) by Newton's method from q = 0, or with warm = 1 from its last
 * converged one. The message (in msg, len bytes) names the load case that failed.
 * Allocates nothing. */
vibopt_status vo_states_run(vo_states *s, const vibopt_problem *p, int warm, char *msg,
                            size_t len);

/* vo_states_forget: the next warm run starts each state from q = 0. */
void vo_states_forget(vo_states *s);

/* vo_states_count, vo_states_at: the states in order (0: the modes'). */
size_t vo_states_count(const vo_states *s);
const vo_state *vo_states_at(const vo_states *s, size_t i);

/* vo_states_index: the position of the state of load (VO_NONE: none), VO_NONE when s does
 * not hold it. */
size_t vo_states_index(const vo_states *s, size_t load);

/* vo_states_get: the state of load (a load case or VO_NONE for none) after the last
 * successful vo_states_run; NULL when s does not hold it. The lookup every analysis (shock,
 * harmonic, event) makes for its own operating point. */
const vo_state *vo_states_get(const vo_states *s, size_t load);

#endif
