/* bench_orders.h: the pendulum example's optimisation with isolation (tests/bench/bench_orders.c). */
#ifndef VO_BENCH_ORDERS_H
#define VO_BENCH_ORDERS_H

/* bench_orders: load problems/fwd-pendulum.problem (the path argument is the engine file
 * that bench.c passes every file case, not used) and print the wall time of its whole
 * optimisation (isolation of the idle order sweep against the full-throttle travel). */
void bench_orders(const char *unused);

#endif
