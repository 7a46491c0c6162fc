#!/usr/bin/env python3
"""ccx_check.py MODEL.dat RESULTS.json [--modes-only]: CalculiX's eigenvalues and static
displacements of vibopt's model.inp against results.json: every mode to 1e-6 (the frequency
from the eigenvalue column, 7 digits), every load case's body translations and rotations to
1e-5 of the largest of them (the .dat gives 7 digits). --modes-only: the statics are
nonlinear (mount curves) and the deck's static steps are the tangent response, not them."""
import json, math, sys

def fail(msg):
    print("ccx_check: " + msg); sys.exit(1)

lines = open(sys.argv[1]).read().split("\n")
res = json.load(open(sys.argv[2]))
nb = len(res["dofs"]) // 6
eig, disp, i = [], [], 0
while i < len(lines):
    l = lines[i]
    if "E I G E N V A L U E   O U T P U T" in l:
        i += 6
        while lines[i].split():
            eig.append(float(lines[i].split()[1])); i += 1
    elif l.strip().startswith("displacements (vx,vy,vz) for set"):
        i += 2
        block = []
        while i < len(lines) and lines[i].split():
            block.append([float(x) for x in lines[i].split()[1:4]]); i += 1
        disp.append(block)
    i += 1
want = [m.get("static_rate_frequency_hz") or m["frequency_hz"] for m in res["modes"]]
got = [math.sqrt(max(e, 0)) / (2 * math.pi) for e in eig[:len(want)]]
if len(got) != len(want):
    fail("%d modes from ccx, %d from vibopt" % (len(got), len(want)))
for r, (a, b) in enumerate(zip(got, want)):
    if abs(a - b) > 1e-6 * b:
        fail("mode %d: %.9g Hz from ccx, %.10g Hz from vibopt" % (r + 1, a, b))
n = 0
if "--modes-only" not in sys.argv:
    if len(disp) != 2 * len(res["static"]):
        fail("%d displacement blocks for %d load cases" % (len(disp), len(res["static"])))
    for l, case in enumerate(res["static"]):
        for k, key in enumerate(("translation", "rotation")):
            w = [b[key] for b in case["bodies"]]
            g = disp[2 * l + k]
            scale = max(abs(x) for v in w for x in v) or 1.0
            for b in range(nb):
                for c in range(3):
                    if abs(g[b][c] - w[b][c]) > 1e-5 * scale:
                        fail("load case %s body %d %s[%d]: %.7g from ccx, %.10g from vibopt"
                             % (case["load"], b + 1, key, c, g[b][c], w[b][c]))
        n += 1
print("ccx_check: %d modes to 1e-6, %d load cases to 1e-5" % (len(got), n))
