# tests/python/bench_loop.py: the Python side of make bench's Python row: N modal+static
# analyses of a problem through the module, reading the first frequency and the first
# mount's static deflection of each (tests/python/bench_loop.c is the same loop in C).
# usage: bench_loop.py FILE.problem N   (prints the seconds of the loop). Not a pytest file.
import sys
import time

import vibopt

p = vibopt.load(sys.argv[1])
n = int(sys.argv[2])
which = ("modes", "static")
total = 0.0
t0 = time.perf_counter()
for _ in range(n):
    r = p.analyze(analyses=which)
    total += r.modes.frequency_hz[0] + r.static["weight"].deflection[0, 2]
t = time.perf_counter() - t0
print("%.6f %.17g" % (t, total / n))
