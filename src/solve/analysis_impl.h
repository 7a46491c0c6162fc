/* solve/analysis_impl.h: the analysis object's insides, for results and report writers. */
#ifndef VO_ANALYSIS_IMPL_H
#define VO_ANALYSIS_IMPL_H

#include "vibopt/analysis.h"
#include "vibopt/tra.h"
#include "model/problem_impl.h"
#include "solve/operating.h"

#define VO_MAX_WARNINGS 16

struct vibopt_analysis {
    const vibopt_problem *p;     /* the design analysed last */
    const vibopt_problem *lin;   /* what the linear analyses (modes, centres of stiffness,
                                  * TRA, shocks, harmonics) ran on: p, or the operating
                                  * point's linearised view (contract 6.2) */
    vo_operating *op;            /* the operating point's workspace; NULL without one */
    vibopt_system *sys;
    vibopt_modal *modal;
    vibopt_static *stat;
    vibopt_stiffness_centre *centres;
    vibopt_shock *shock;         /* every shock's peaks (results per shock inside) */
    vibopt_harmonic *harm;       /* every harmonic's sweep */
    int static_ok;               /* 0 when K was singular */
    unsigned select;             /* VIBOPT_ANALYSIS_* bits the runs compute */
    unsigned valid;              /* bits whose results belong to the last run */
    struct vo_modal_dyn *mdyn;   /* frequency-consistent modes (NULL without dynamic rates) */
    vibopt_problem *shock_view;  /* the shocks' mounts at the storage rates and equivalent
                                  * viscous loss of f1 (NULL without dynamic rates) */
    vibopt_system *shock_sys;    /* its assembled system */
    vibopt_tra tra;              /* the torque roll axis (solve/tra.c) */
    int has_tra;                 /* 1 with an engine block */
    size_t nwarnings;
    char warnings[VO_MAX_WARNINGS][512];   /* a kink warning names a load case and a mount */
    char errmsg[VO_ERRMSG_MAX];
    struct vo_events *events;    /* drive events (solve/event.h); NULL without any */
};

#endif
