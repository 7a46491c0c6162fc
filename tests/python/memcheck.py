# tests/python/memcheck.py: a short tour of the module for valgrind (tests/cli/python.sh
# runs it under memcheck): load, an error, analyses with and without a selection, changes by
# key and by text, a mount's rate and bodies, results.json, a copy, the problem as text, a
# small DOE and the sensitivity table. Not a pytest file.
import sys

import vibopt

path = sys.argv[1]
p = vibopt.load(path)
try:
    vibopt.loads("vibopt: 1\nname: x\nbodies: 3\n", filename="bad.problem")
except vibopt.Error as e:
    assert e.line == 3
r = p.analyze()
j = r.json
f = r.modes.frequency_hz, r.static["weight"].deflection, r.harmonic["unbalance"].amplitude
s = r.shock["vertical-shock"].peak_deflection, r.tra, r.center_of_stiffness
k = r.mount_rate("front-left", 25.0).storage, p.mount_bodies("front-left"), p.mount_bodies(0)
try:
    r.mount_rate("no-such-mount", 25.0)
except KeyError:
    pass
try:
    r.mount_rate(0, -1.0)
except vibopt.Error:
    pass
p.mounts["front-left"].stiffness = [2e5, 2e5, 4e5]
try:
    p.mounts["front-left"].stiffness = [-1, 0, 0]
except vibopt.Error:
    pass
q = p.copy()
for _ in range(3):
    r2 = q.analyze(analyses=("modes", "static"))
del r
q.set_text("mounts[front-left].stiffness", "[200, 200, 400]")
try:
    q.set_text("mounts[front-left].stiffness", "[a, b]")
except vibopt.Error:
    pass
text = q.text()
q.variables["front-x"] = 0.25
run = q.doe(method="lhs", points=4, seed=2)
sens = p.sensitivity()
print("memcheck.py: ok", len(j), f[0][0], sens.derivative.shape, len(text), run.x.shape)
