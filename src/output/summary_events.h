/* output/summary_events.h: drive events in the console summary (internal). */
#ifndef VO_OUTPUT_SUMMARY_EVENTS_H
#define VO_OUTPUT_SUMMARY_EVENTS_H

#include <stdio.h>
#include "vibopt/analysis.h"
#include "model/problem_impl.h"

/* vo_summary_events: per event of p that analysis a ran: a title line, per mount the total
 * deflection per axis that uses most travel with that travel use and its times, the peak
 * force per axis (elastic + damping) with its times, and per body the peak motion from the
 * start equilibrium; in the file's units. */
void vo_summary_events(FILE *out, const vibopt_problem *p, const vibopt_analysis *a);

#endif
