/* bench_events.h: drive events of the pendulum example (tests/bench/bench_events.c). */
#ifndef VO_BENCH_EVENTS_H
#define VO_BENCH_EVENTS_H

/* bench_events: load problems/fwd-pendulum.problem (the argument is bench.c's engine file,
 * not used) and print the median time of its 1.5 s tip-in and 1.5 s key start on its
 * curves (targets < 100 ms, < 300 ms), then the wall time of its optimisation with the
 * tip-in added to the travel constraint, with 2 threads (target < 30 s). */
void bench_events(const char *unused);

#endif
