#!/bin/sh
# python.sh: make bench's Python row: 10 000 modal+static analyses of engine.problem through
# the module (tests/python/bench_loop.py) against the same loop in C
# (build/python/bench_loop, tests/python/bench_loop.c); the best of three runs of each, and
# the ratio against its target (< 3x the C time). Not a test.
# usage: sh tests/bench/python.sh [N]   (from the repository root, after make python)
N=${1:-10000}
PYTHON=${PYTHON:-$( [ -x /usr/bin/python3 ] && echo /usr/bin/python3 || echo python3)}
export PYTHONPATH="$PWD/build/python" OPENBLAS_NUM_THREADS=1
best() { # the smallest first field of three runs of a command, and its second field
    for i in 1 2 3; do "$@" || exit 1; done | sort -g | head -n 1
}
c=$(best build/python/bench_loop problems/engine.problem "$N") || { echo "bench: C loop failed"; exit 1; }
p=$(best "$PYTHON" tests/python/bench_loop.py problems/engine.problem "$N") ||
    { echo "bench: Python loop failed"; exit 1; }
# the two loops must have computed the same numbers
[ "${c#* }" = "${p#* }" ] || { echo "bench: the loops differ: C $c, Python $p"; exit 1; }
echo "${c%% *} ${p%% *}" | awk -v n="$N" '{
    r = $2 / $1
    printf "%d modal+static analyses of engine.problem from Python: %.3f s (C %.3f s): " \
           "%.2fx C (target < 3x: %s)\n", n, $2, $1, r, r < 3 ? "met" : "NOT met" }'
