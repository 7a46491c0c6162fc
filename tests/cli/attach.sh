#!/bin/sh
# attach.sh: attachment compliance at the command level (contract 10.6): results.json's
# isolation_db per mount and harmonic (null for a mount without attachment), the CSV's
# MOUNT.isolation_db_u|v|w columns, nothing of it in a file without attachments, a shock
# on a damped series pair, and the CSV's force phases of dynamic and attached axes.
# usage: sh tests/cli/attach.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

expect_rc 0 "the series SDOF analyses" "$VIBOPT" --analyze --quiet --no-plots tests/problems/attach-sdof.problem --out "$T/a"
python3 - "$T/a" <<'PY' && ok "isolation_db in results.json and the CSV" || bad "isolation_db outputs"
import csv, json, math, sys
d = sys.argv[1]
r = json.load(open(d + "/results.json"))
want = 20 * math.log10(abs(1 + 4 / (1 + 0.1j)))   # |1 + kb / (k (1 + i eta))|, every frequency
ms = r["harmonic"][0]["mounts"]
for m in ms[:3]:
    assert all(abs(v - want) < 1e-8 for v in m["isolation_db"]), m
assert ms[3]["isolation_db"] == [None, None, None], ms[3]
rows = list(csv.DictReader(open(d + "/harmonic-h.csv")))
assert "m4.isolation_db_u" not in rows[0]
for row in rows:
    for a in "uvw":
        assert abs(float(row["m1.isolation_db_" + a]) - want) < 1e-6, row
PY
expect_rc 0 "a file without attachments analyses" "$VIBOPT" --analyze --quiet --no-plots tests/problems/torque-idle.problem --out "$T/p"
grep -q isolation_db "$T/p/results.json" "$T"/p/*.csv && bad "isolation_db written without attachments" || ok "no isolation_db without attachments"

# a shock on a damped series pair (refused before: "needs an internal state") is integrated
# with the pair's node as a state
expect_rc 0 "a shock on a damped series pair analyses" "$VIBOPT" --analyze --quiet --no-plots tests/problems/attach-shock-damped.problem --out "$T/d"
grep -q '^| attachment rate (N/mm) | 2000.0 | 2000.0 | 2000.0 |$' "$T/d/report.md" \
    && grep -q '^| attachment damping (N\\\*s/m) | ' "$T/d/report.md" \
    && [ "$(grep -c '^| attachment rate' "$T/d/report.md")" = 1 ] \
    && ok "the report's mount sheet shows the attachment (on m1 alone)" || bad "attachment on the mount sheet"
python3 - "$T/d" <<'PY' && ok "the damped pair's shock is integrated, its peaks finite" || bad "damped pair's shock"
import json, math, sys
r = json.load(open(sys.argv[1] + "/results.json"))
s = r["shock"][0]
assert s["method"] == "integrated", s["method"]
for m in s["mounts"]:
    assert all(math.isfinite(v) and v > 0 for v in m["peak_force"]), m
    assert all(math.isfinite(v) and v > 0 for v in m["peak_deflection"]), m
PY

# the harmonic CSV's force phases are the force's the solver computed, arg(z d) with the
# axis' own complex rate z: a one-pole hydromount's k g(f) + i w c (the phase took
# k (1 + i eta) + i w c, the dynamic form left out: 0.7 rad off near its loss peak), and an
# amplitude list in series with an attachment at the converged amplitude. Four equal mounts
# in the COG's plane: the bounce is an SDOF, every mount's w deflection is z.
cat >"$T/ph.problem" <<'P'
vibopt: 1
units: {length: mm, stiffness: N/mm, damping: N*s/mm}
bodies:
  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 10, Izz: 10}}
mounts:
  - {name: m1, position: [100, 100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2],
     dynamic: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 35 deg}}}
  - {name: m2, position: [-100, 100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2],
     dynamic: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 35 deg}}}
  - {name: m3, position: [100, -100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2],
     dynamic: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 35 deg}}}
  - {name: m4, position: [-100, -100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2],
     dynamic: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 35 deg}}}
harmonics:
  - {name: h, body: b, force: [0, 0, 100 N], range: [2 Hz, 40 Hz], points: 39}
P
sed -e 's/dynamic: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 35 deg}}/dynamic: {w: {amplitudes: [{amplitude: 0.01 mm, ratio: 1.6, loss_factor: 0.05}, {amplitude: 1 mm, ratio: 1.1, loss_factor: 0.2}]}}, attachment: {stiffness: [400, 400, 400], damping: [0.5, 0.5, 0.5]}/' \
    -e 's/force: \[0, 0, 100 N\]/force: [0, 0, 200 N]/' "$T/ph.problem" >"$T/pha.problem"
expect_rc 0 "a one-pole hydromount's sweep" "$VIBOPT" --analyze --quiet --no-plots "$T/ph.problem" --out "$T/ph"
expect_rc 0 "an amplitude list in series" "$VIBOPT" --analyze --quiet --no-plots "$T/pha.problem" --out "$T/pha"
python3 - "$T/ph/harmonic-h.csv" "$T/pha/harmonic-h.csv" <<'PY' && ok "force phases are arg(z d) of the axis' own rate" || bad "force phases"
import cmath, csv, math, sys
def hydro(f):   # contract 6.4's one-pole form
    t = math.tan(math.radians(35)); s = t + math.sqrt(t * t + 1); r = s * s; x = 1j * f / (11 * s)
    return 1 + (r - 1) * x / (1 + x)
def ampl(f, A):  # contract 10.2: Re g and Im g linear in log(amplitude), the ends held
    lo, hi = math.log(0.01e-3), math.log(1e-3)
    t = (min(max(math.log(A), lo), hi) - lo) / (hi - lo)
    return (1 - t) * 1.6 * (1 + 0.05j) + t * 1.1 * (1 + 0.2j)
def check(path, zof):
    for row in csv.DictReader(open(path)):
        f = float(row["frequency_hz"]); w = 2 * math.pi * f
        z = zof(f, row)
        ph = float(row["b.z.phase"]) + cmath.phase(z)   # force z d, d = the COG's z
        got = float(row["m1.force_w.phase"])
        assert abs(cmath.phase(cmath.exp(1j * (got - ph)))) < 1e-6, (path, f, got, ph)
check(sys.argv[1], lambda f, row: 100e3 * hydro(f) + 1j * 2 * math.pi * f * 200)
def pair(f, row):   # the rate at the mount's own amplitude, its share of the pair's m1.w
    A = float(row["m1.amplitude_w"])
    zm = 100e3 * ampl(f, A) + 1j * 2 * math.pi * f * 200; zb = 400e3 + 1j * 2 * math.pi * f * 500
    assert abs(A - float(row["m1.w"]) * abs(zb / (zm + zb))) < 1e-7 * A, (f, A)
    return zm * zb / (zm + zb)
check(sys.argv[2], pair)
PY
# attachments that only the optimum has (its catalogue parts'): the report's isolation table
# gives them (it was empty: it asked the design as given which mounts have one)
expect_rc 0 "a catalogue of parts with brackets optimises" "$VIBOPT" --quiet --no-plots tests/problems/attach-catalogue.problem --out "$T/c"
python3 - "$T/c" <<'PY' && ok "the report's isolation table gives the parts' attachments" || bad "isolation table of a catalogue optimum"
import json, re, sys
d = sys.argv[1]
r = json.load(open(d + "/results.json"))
assert all(p["part"] in ("SOFT", "HARD") for p in r["optimization"]["parts"])
assert all(m["isolation_db"] == [None] * 3 for m in r["initial"]["harmonic"][0]["mounts"])
md = open(d + "/report.md").read()
md = md[md.index("Isolation across each mount"):]
md = md[:md.index("\n\n", md.index("| mount |"))]
for m in r["harmonic"][0]["mounts"]:
    row = re.search(r"^\| %s \| optimised \| (.*) \|$" % m["name"], md, re.M)
    assert row, m["name"]
    assert row.group(1).split(" | ") == ["%.1f" % v for v in m["isolation_db"]], row.group(0)
# mounts.csv's tangent is the mount's own (its dynamic form's k_t), results.json's static
# tangent_stiffness the series pair's (vibopt-results(5))
import csv
rows = {x["mount"]: x for x in csv.DictReader(open(d + "/mounts.csv"))}
parts = {"SOFT": ([1e5, 1e5, 2e5], [3e6, 3e6, 4e6]), "HARD": ([4e5, 4e5, 8e5], [5e6, 5e6, 6e6])}
for i, m in enumerate(r["design"]["mounts"]):
    km, kb = parts[m["part"]]
    own = [float(rows[m["name"]]["tangent_%s [N/m]" % a]) for a in "uvw"]
    pair = r["static"][0]["mounts"][i]["tangent_stiffness"]
    assert all(abs(o - k) < 1e-6 * k for o, k in zip(own, km)), (own, km)
    assert all(abs(q - a * b / (a + b)) < 1e-6 * q for q, a, b in zip(pair, km, kb)), (pair, km, kb)
PY

[ "$fails" = 0 ] && echo "attach.sh: all passed" || { echo "attach.sh: $fails failed"; exit 1; }
