#!/usr/bin/env python3
"""summary_check.py RESULTS_DIR: the executive summary of RESULTS_DIR/report.md against
results.json and the harmonic CSVs: every row's value recomputed from them (lowest and
highest mode, the roll mode's decoupling, the largest static and shock travel used, the
idle mount force in dB re 1 N at the idle firing frequency given as argv[2] if any)."""
import csv, json, math, re, sys

d = sys.argv[1]
res = json.load(open(d + "/results.json"))
md = open(d + "/report.md").read()
sec = md.split("## Executive summary", 1)[1].split("\n## ", 1)[0]
rows = {}
for line in sec.split("\n"):
    c = [x.strip().replace("\\", "") for x in line.strip().strip("|").split("|")]
    if len(c) == 4 and c[0] not in ("item", "---"):
        rows[c[0]] = c
def fail(m):
    print("summary_check: " + m); sys.exit(1)
def g4(x): return "%.4g" % x
n = 0
f = [m["frequency_hz"] for m in res["modes"]]
if "lowest mode" in rows:
    if not rows["lowest mode"][1].startswith(g4(f[0]) + " Hz"): fail("lowest mode %s, results %s" % (rows["lowest mode"][1], f[0]))
    n += 1
if "highest mode" in rows:
    if not rows["highest mode"][1].startswith(g4(f[-1]) + " Hz"): fail("highest mode %s" % rows["highest mode"][1])
    n += 1
if "roll-mode decoupling" in rows:
    r = res["tra"]["roll_mode"]
    want = "%.1f %% (mode %d, %s Hz)" % (100 * res["modes"][r - 1]["decoupling"], r, g4(f[r - 1]))
    if rows["roll-mode decoupling"][1] != want: fail("roll %s, want %s" % (rows["roll-mode decoupling"][1], want))
    n += 1
key = "static travel used (load cases, WOT)"
if key in rows:
    best = max(abs(x or 0) for s in res["static"] for m in s["mounts"] for x in (m["travel_used"] or []) if x is not None)
    if not rows[key][1].startswith("%.1f %%" % (100 * best)): fail("static travel %s, want %.1f" % (rows[key][1], 100 * best))
    if (rows[key][3] == "pass") != (best <= 1): fail("static travel verdict")
    n += 1
if "shock travel used" in rows:
    best = max(abs(x) for s in res["shock"] for m in s["mounts"] for x in (m["peak_travel_used"] or []) if x is not None)
    if not rows["shock travel used"][1].startswith("%.1f %%" % (100 * best)): fail("shock travel %s, want %.1f" % (rows["shock travel used"][1], 100 * best))
    if (rows["shock travel used"][3] == "pass") != (best <= 1): fail("shock verdict")
    n += 1
key = "largest idle mount force"
if key in rows:
    fi = float(sys.argv[2])
    best = 0
    for h in res["harmonic"]:
        rd = list(csv.reader(open(d + "/" + h["csv"])))
        head = [x.split(" [")[0] for x in rd[0]]
        data = [[float(x) if x else 0.0 for x in r] for r in rd[1:]]
        fr = [r[0] for r in data]
        if not fr[0] <= fi <= fr[-1]:
            continue
        j = max(i for i in range(len(fr) - 1) if fr[i] < fi or i == 0)
        t = (fi - fr[j]) / (fr[j + 1] - fr[j])
        for m in res["design"]["mounts"]:
            s2 = 0
            for ax in "uvw":
                c = head.index(m["name"] + ".force_" + ax)
                v = data[j][c] + t * (data[j + 1][c] - data[j][c]); s2 += v * v
            best = max(best, math.sqrt(s2))
    want = "%.1f dB re 1 N (%s N" % (20 * math.log10(best), g4(best))
    if not rows[key][1].startswith(want): fail("idle force %s, want %s" % (rows[key][1], want))
    n += 1
if "design" in rows:
    if (rows["design"][1] == "feasible") != res["feasible"]: fail("feasibility %s vs %s" % (rows["design"][1], res["feasible"]))
    n += 1
print("summary_check: %d rows agree with results.json" % n)
