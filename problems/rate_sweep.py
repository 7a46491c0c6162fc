#!/usr/bin/env python3
# problems/rate_sweep.py: a notebook-style example of the vibopt Python module: sweep the
# vertical rate of the rear mounts of engine.problem, print the first natural frequencies
# and their decoupling per step, and plot them with matplotlib when it is installed (text
# only otherwise, or with --text). make check runs it in text mode.
#
#   make python && PYTHONPATH=build/python python3 problems/rate_sweep.py [--text] [--out F.png]

# %% The problem: load it, look at the design as written
import argparse
import os
import sys

import numpy as np

import vibopt

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("problem", nargs="?", default=os.path.join(here, "engine.problem"))
ap.add_argument("--text", action="store_true", help="no plot, the table only")
ap.add_argument("--out", default="rate_sweep.png", help="the plot's file (PNG)")
ap.add_argument("--steps", type=int, default=11)
args = ap.parse_args()

p = vibopt.load(args.problem)
print("%s: %d bodies, mounts %s" % (p.name, len(p.bodies.names()), ", ".join(p.mounts)))
base = p.analyze(analyses="modes").modes
print("as written: %s Hz" % np.array2string(base.frequency_hz, precision=2))

# %% The sweep: the rear mounts' vertical (local w) rate from half to twice the file's.
# Every number is SI: stiffness in N/m, along the mount's local u, v, w.
rear = [m for m in p.mounts if m.startswith("rear")]
k0 = {m: p.mounts[m].stiffness.copy() for m in rear}
factors = np.geomspace(0.5, 2.0, args.steps)
freqs, decoupling = [], []
for f in factors:
    for m in rear:
        k = k0[m].copy()
        k[2] *= f                         # only w; u and v stay as written
        p.mounts[m].stiffness = k         # one mount at a time: only that mount changes
    modes = p.analyze(analyses="modes").modes
    freqs.append(modes.frequency_hz)
    decoupling.append(modes.decoupling)
freqs, decoupling = np.array(freqs), np.array(decoupling)

# %% The table: the first three modes' frequencies and how decoupled each is (the largest
# kinetic energy fraction of one DOF; 100 % is a pure mode)
nshow = min(3, freqs.shape[1])
head = "rear kw [N/mm]" + "".join("   mode %d [Hz] decoupled" % (r + 1) for r in range(nshow))
print(head)
for i, f in enumerate(factors):
    row = "%14.1f" % (k0[rear[0]][2] * f / 1e3)
    row += "".join("   %11.3f %8.1f%%" % (freqs[i, r], 100 * decoupling[i, r])
                   for r in range(nshow))
    print(row)

# %% The plot, when matplotlib is there (the table above is the whole result otherwise)
if not args.text:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: the table only)")
        sys.exit(0)
    fig, ax = plt.subplots(figsize=(7, 4))
    kw = k0[rear[0]][2] * factors / 1e3
    for r in range(freqs.shape[1]):
        ax.plot(kw, freqs[:, r], marker="o", label="mode %d" % (r + 1))
    ax.set_xscale("log")
    ax.set_xlabel("rear mounts' vertical rate [N/mm]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print("plot: %s" % args.out)
