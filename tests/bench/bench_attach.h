/* bench_attach.h: fwd-pendulum's objective with attachments on its mounts against the same
 * model without them (tests/bench/bench_attach.c; contract 10.6, issue 23 item 6). */
#ifndef VO_BENCH_ATTACH_H
#define VO_BENCH_ATTACH_H

/* bench_attach: load problems/fwd-pendulum.problem (the path argument is not used), add
 * `attachment: {stiffness: [2000, 2000, 2000] N/mm}` to each mount, and print the time of
 * one objective evaluation of each model and their ratio (target <= 1.5). */
void bench_attach(const char *unused);

#endif
