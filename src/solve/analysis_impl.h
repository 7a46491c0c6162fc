/* solve/analysis_impl.h: the analysis object's insides, for results and report writers. */
#ifndef VO_ANALYSIS_IMPL_H
#define VO_ANALYSIS_IMPL_H

#include "vibopt/analysis.h"
#include "vibopt/tra.h"
#include "model/problem_impl.h"
#include "solve/states.h"

#define VO_MAX_WARNINGS 16

/* The analyses at one operating state (contract 11.1): the state's system and modes, and
 * the workspace of the shocks that start from it. Slot i belongs to state i of the
 * analysis' vo_states; slot 0 is the modes' state. */
typedef struct vo_slot {
    const vibopt_problem *lin;   /* the state's view after the last run (operating.h) */
    const double *q;             /* its equilibrium, NULL for none */
    size_t load;                 /* its load case, VO_NONE for none */
    vibopt_system *sys;          /* assembled from lin */
    vibopt_modal *modal;         /* its modes (frequency-consistent with dynamic rates) */
    struct vo_modal_dyn *mdyn;   /* NULL without dynamic rates */
    vibopt_shock *shock;         /* its shocks' workspace: the analysis' own (a->shock) for
                                  * the top-level state, else owned by the slot (NULL when
                                  * no shock starts there) */
    vibopt_problem *shock_view;  /* the shocks' mounts at the storage rates and equivalent
                                  * viscous loss of its f1 (NULL without dynamic rates) */
    vibopt_system *shock_sys;    /* its assembled system */
    size_t nshocks, nharmonics;  /* how many shocks and harmonics run at this state */
    size_t nevents;              /* and drive events (their operating point, 11.1) */
} vo_slot;

struct vibopt_analysis {
    const vibopt_problem *p;     /* the design analysed last */
    const vibopt_problem *lin;   /* what the modes, centres of stiffness and TRA ran on: the
                                  * modes' state's view (p without operating points) */
    struct vo_states *states;    /* the operating states the analyses name */
    vo_slot *slots;              /* one per state */
    size_t nslots;
    size_t top;                  /* the slot of the top-level operating_point's state */
    vibopt_shock **route;        /* nshocks: the slot workspace of each shock (NULL: a->shock) */
    vibopt_system *sys;          /* slot 0's (the statics run on it first) */
    vibopt_modal *modal;         /* slot 0's: the modes reported */
    vibopt_static *stat;
    vibopt_stiffness_centre *centres;
    vibopt_shock *shock;         /* every shock's peaks (results per shock inside, routed to
                                  * the slots' workspaces) */
    vibopt_harmonic *harm;       /* every harmonic's sweep */
    int static_ok;               /* 0 when K was singular */
    unsigned select;             /* VIBOPT_ANALYSIS_* bits the runs compute */
    unsigned valid;              /* bits whose results belong to the last run */
    vibopt_tra tra;              /* the torque roll axis (solve/tra.c) */
    int has_tra;                 /* 1 with an engine block */
    size_t nwarnings;
    char warnings[VO_MAX_WARNINGS][512];   /* a kink warning names a load case and a mount */
    char errmsg[VO_ERRMSG_MAX];
    struct vo_events *events;    /* drive events (solve/event.h); NULL without any */
};

#endif
