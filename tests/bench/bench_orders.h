/* bench_orders.h: the pendulum example's optimisation with isolation (tests/bench/bench_orders.c). */
#ifndef VO_BENCH_ORDERS_H
#define VO_BENCH_ORDERS_H

/* bench_orders: load problems/fwd-pendulum.problem (the path argument is the engine file
 * that bench.c passes every file case, not used) and print the wall time of its whole
 * optimisation (isolation of the idle order sweep against the full-throttle travel). */
void bench_orders(const char *unused);

/* bench_links: the median time of one objective evaluation of fwd-pendulum (its torque rod
 * a link, contract 10.5) against the same model with the link written out as a body and two
 * plain mounts (tests/problems/fwd-pendulum-rod-body.problem; ratio target < 1.5) and with
 * the rod a zero-length mount (tests/problems/fwd-pendulum-mount.problem). */
void bench_links(const char *unused);

#endif
