#!/bin/sh
# honest.sh: command-level checks that no output is silently wrong (issue "Honest results").
# usage: sh tests/cli/honest.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

# a body on one mount: the static solve is a numerical failure naming the free DOFs,
# and nothing is written
expect_rc 4 "single mount: static solve refused" \
    "$VIBOPT" --analyze tests/problems/single-mount.problem --out "$T/single"
grep -q "unrestrained DOFs.*pt\.r" "$T/err" && ok "the free DOFs are named" || bad "free DOFs named"
[ ! -e "$T/single" ] && ok "nothing written" || bad "a results directory was written"

# the BLAS environment changes no result: same file and seed, byte-identical outputs
for n in 1 2; do
    OPENBLAS_NUM_THREADS=$n "$VIBOPT" --quiet --no-plots problems/engine.problem \
        --out "$T/blas$n" >/dev/null 2>&1
done
if cmp -s "$T/blas1/results.json" "$T/blas2/results.json"; then
    ok "results.json identical for OPENBLAS_NUM_THREADS=1 and 2"
else
    bad "results.json differs between OPENBLAS_NUM_THREADS=1 and 2"
fi

# every mode validates the whole file: --analyze refuses what --check refuses
expect_rc 1 "--check refuses an unknown algorithm" "$VIBOPT" --check tests/problems/opt-bad-algorithm.problem
expect_rc 1 "--analyze refuses it too" "$VIBOPT" --analyze tests/problems/opt-bad-algorithm.problem --out "$T/badalg"
grep -q "opt-bad-algorithm.problem:25:5: design.optimizer.algorithm: unknown algorithm" "$T/err" \
    && ok "--analyze names FILE:LINE:COLUMN and the key" || bad "--analyze message"
[ ! -e "$T/badalg" ] && ok "--analyze wrote nothing" || bad "--analyze wrote output"

# plausibility warnings: each classic slip is named, the file stays valid
expect_rc 0 "a file of slips is still valid" "$VIBOPT" --check tests/problems/slips.problem
for w in "bodies\[0\].mass: 0.192 kg is very light" "bodies\[0\].inertia: a radius of gyration" \
         "mounts\[0\].position: .* m from the COG" "mounts\[0\].stiffness: rates of at most 220 N/m" \
         "engine.idle: up to 850 Hz" "harmonics\[0\].range: up to 6000 Hz" "gravity: points up"; do
    grep -q "warning: tests/problems/slips.problem:[0-9]*:[0-9]*: $w" "$T/err" && ok "warns: $w" \
        || bad "no warning: $w"
done
expect_rc 0 "the engine example gives no plausibility warning" "$VIBOPT" --check problems/engine.problem
grep -q "warning" "$T/err" && bad "engine.problem warned: $(cat "$T/err")" || ok "engine.problem: no warning"

# moments as written on drawings, and a percent for a dimensionless number
cat > "$T/units.problem" <<'YAML'
vibopt: 1
units: {length: mm, stiffness: N/mm}
bodies: [{name: b, mass: 120, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]
mounts:
  - {name: m1, position: [200, 150, 0], stiffness: [100, 100, 200], loss_factor: 12%}
  - {name: m2, position: [-200, 150, 0], stiffness: [100, 100, 200]}
  - {name: m3, position: [0, -150, 50], stiffness: [100, 100, 200]}
loads:
  - {name: a, body: b, moment: [0, 320 Nm, 0]}
  - {name: b, body: b, moment: [0, 320 N.m, 0]}
  - {name: c, body: b, moment: [0, 0.32 kNm, 0]}
YAML
expect_rc 0 "Nm, N.m, kNm and 12% are accepted" "$VIBOPT" --analyze --quiet --no-plots "$T/units.problem" --out "$T/units"
python3 - "$T/units/results.json" <<'PY' && ok "the three moments are the same load" || bad "Nm/N.m/kNm differ"
import json, sys
s = json.load(open(sys.argv[1]))["static"]
r = [c["bodies"][0]["rotation"][1] for c in s]
assert r[0] != 0 and abs(r[1] - r[0]) < 1e-15 and abs(r[2] - r[0]) < 1e-15, r
PY

# the torque roll axis in every analysis with an engine block (contract 7.3): the optimised
# engine example reports it for both designs, the FWD pendulum example in an analysis
python3 - "$T/blas1/results.json" <<'PY' && ok "engine.problem: \"tra\" for the optimised and the initial design" || bad "engine.problem: no \"tra\""
import json, sys
r = json.load(open(sys.argv[1]))
for t in (r["tra"], r["initial"]["tra"]):
    assert set(t) >= {"direction", "angle_to_crank", "roll_mode", "torque_decoupling",
                      "roll_mode_angle", "axis_offset"}, t
PY
expect_rc 0 "the FWD pendulum example is valid" "$VIBOPT" --check problems/fwd-pendulum.problem
# its only warning: the one-pole hydromount's 40 deg peak loss angle implies r = 4.6 (> 3,
# contract 10.3); the file says so too ("some 4.6 times stiffer ... far above that")
[ "$(grep -c "warning" "$T/err")" = 1 ] && grep -q "warning: problems/fwd-pendulum.problem:44:19: mounts\[0\].dynamic: the one-pole hydromount of axis w .* r = 4.6 (above 3)" "$T/err" \
    && ok "fwd-pendulum.problem: the one-pole hydromount's r = 4.6 is its only warning" || bad "fwd-pendulum.problem warned: $(cat "$T/err")"
expect_rc 0 "the FWD pendulum example analyses" "$VIBOPT" --analyze --quiet --no-plots problems/fwd-pendulum.problem --out "$T/fwd"
# and the deliverables carry it: results.json's problem_warnings and the report's problem
# section (the console alone lost it once the terminal closed)
python3 - "$T/fwd" <<'PY' && ok "fwd-pendulum: the reader's warning in results.json and the report" || bad "fwd-pendulum: the reader's warning not in the deliverables"
import json, sys
d = sys.argv[1]
w = json.load(open(d + "/results.json"))["problem_warnings"]
assert len(w) == 1 and w[0].startswith("problems/fwd-pendulum.problem:44:19: mounts[0].dynamic: the one-pole") and "r = 4.6 (above 3)" in w[0], w
md = open(d + "/report.md").read()
assert md.count("Input warning: problems/fwd-pendulum.problem:44:19: mounts\\[0\\].dynamic: the one-pole") == 1, "report"
PY
python3 tests/tools/fwd_modes.py "$T/fwd/results.json" && ok "fwd-pendulum: the modes, the TRA roll mode and the sweeps' natural frequencies at k_t g(f) (independent check)" || bad "fwd-pendulum: modes not at k_t g(f)"
python3 - "$T/fwd/results.json" <<'PY' && ok "fwd-pendulum: \"tra\" with a unit direction and torque_decoupling in (0, 1]" || bad "fwd-pendulum: \"tra\""
import json, math, sys
t = json.load(open(sys.argv[1]))["tra"]
d = t["direction"]
assert abs(math.sqrt(sum(x * x for x in d)) - 1) < 1e-9, d
assert d[1] > 0 and 0 < t["torque_decoupling"] <= 1, t   # crank along y: signed towards +y
assert 1 <= t["roll_mode"] <= 6 and t["axis_offset"] >= 0 and 0 <= t["roll_mode_angle"] <= math.pi / 2, t
PY
python3 - "$T/fwd/results.json" "$T/fwd/report.md" <<'PY' && ok "fwd-pendulum: the report's TRA table in mm and deg as in results.json" || bad "fwd-pendulum: report TRA table"
import json, math, sys
t = json.load(open(sys.argv[1]))["tra"]
md = open(sys.argv[2]).read()
row = next(l for l in md.split("\n")[md.split("\n").index("## Torque roll axis"):] if l.startswith("| design |") and "[" in l)
cells = [c.strip() for c in row.strip("|").split("|")]
assert cells[3] == "%d (%.2f Hz)" % (t["roll_mode"], t["roll_mode_frequency_hz"]), cells
assert cells[5] == "%.2f" % math.degrees(t["roll_mode_angle"]), cells
assert cells[6] == "%.3g" % (1e3 * t["axis_offset"]), cells
PY

# ---- console, results.json, CSV and messages (items 3, 4, 5, 9, 13) ----
has() { # file text description: the file holds that fixed text
    grep -qF -- "$2" "$1" && ok "$3" || bad "$3: no '$2' in $1"
}
# 3: a pure translation has no centre of rotation: the console says so, results.json is null
"$VIBOPT" --analyze --no-plots problems/prism.problem --out "$T/prism" >"$T/prism.txt" 2>&1
has "$T/prism.txt" "centre of rotation: none (pure translation)" "pure translation on the console"
python3 - "$T/prism/results.json" <<'PY' && ok "center_of_rotation null, travel_used null without travel" || bad "prism results.json"
import json, sys
s = json.load(open(sys.argv[1]))["static"][0]
assert s["bodies"][0]["center_of_rotation"] is None
assert all(m["travel_used"] is None for m in s["mounts"])
PY
# 9: a file without units: block reads in m, rotations in deg everywhere
has "$T/prism.txt" "x y z = 0.000000 0.000000 -0.081722 m, alpha beta gamma = 0.0000 0.0000 0.0000 deg" "SI file: m and deg"
has "$T/prism.txt" "Position x y z (m)" "SI file: the table heads say m"

# 4, 5: a mode inside an avoid band is flagged; travel used per axis with FAIL beyond 100 %
"$VIBOPT" --analyze --no-plots tests/problems/constraint-lists.problem --out "$T/cl" >"$T/cl.txt" 2>&1
has "$T/cl.txt" "Frequency in Z = 10.07 Hz (604 CPM)" "constraint-lists: vertical mode"
grep -q "Frequency in Z = 10.07 Hz.*IN avoid band 9.5-11.0 Hz" "$T/cl.txt" && ok "mode in the avoid band flagged" || bad "band flag"
grep -q "^  fl .* -2.452 .*-122.6% compression  FAIL" "$T/cl.txt" && ok "static travel used -122.6 % FAIL on the compression side (2 mm)" || bad "static travel FAIL"
has "$T/cl.txt" "Position x y z (mm)" "mm file: the table heads say mm"
python3 - "$T/cl/results.json" <<'PY' && ok "travel_used per mount and load case" || bad "travel_used in results.json"
import json, sys
st = json.load(open(sys.argv[1]))["static"]
fl = st[0]["mounts"][0]
assert abs(fl["travel_used"][2] - (-2.4516625 / 2)) < 1e-4, fl
assert fl["travel_used"][1] is None, fl          # fl has no v travel
assert abs(st[1]["mounts"][1]["travel_used"][0] - 1.25 / 9) < 1e-4
PY
# checks name their subject, bands in Hz, and the infeasible message is in the file's units
sed -e 's/max: 2}/max: 2}\n  optimizer: {max_evaluations: 7, starts: 3}/' \
    -e 's/{load: push, max: 1 mm}/{load: push, max: 0.5 mm}/' tests/problems/constraint-lists.problem >"$T/cl3.problem"
"$VIBOPT" --no-plots "$T/cl3.problem" --out "$T/cl3" >"$T/cl3.txt" 2>"$T/cl3.err"
grep -q "static_deflection (push) *max mm .*(limit 0.5)" "$T/cl3.txt" && ok "check with its subject, in mm" || bad "check subject"
grep -q "bands  *max Hz" "$T/cl3.txt" && ok "bands check in Hz" || bad "bands check unit"
grep -q "static_deflection (push) max: 0.62[0-9]* mm (limit 0.5 mm)" "$T/cl3.err" && ok "infeasible message in mm" \
    || bad "infeasible message units: $(cat "$T/cl3.err")"
python3 - "$T/cl3/results.json" <<'PY' && ok "max_evaluations 7 ran at most 7; constraints carry their subject" || bad "budget or subject"
import json, sys
o = json.load(open(sys.argv[1]))["optimization"]
assert 0 < o["evaluations"] <= 7, o["evaluations"]
assert [c.get("subject") for c in o["constraints"]][:2] == ["weight", "push"], o["constraints"]
PY
# 13: the budget holds with a catalogue too
sed 's/max_evaluations: 20000/max_evaluations: 10/' problems/engine.problem >"$T/budget.problem"
"$VIBOPT" --quiet --no-plots "$T/budget.problem" --out "$T/budget" >/dev/null 2>&1
python3 -c 'import json,sys; e=json.load(open(sys.argv[1]))["optimization"]["evaluations"]; sys.exit(not 0 < e <= 10)' \
    "$T/budget/results.json" && ok "max_evaluations 10 with a catalogue ran at most 10" || bad "budget with a catalogue"
# 9: a start outside the bounds is reported in the file's units
sed '93s/min: 150 mm/min: 250 mm/' problems/engine.problem >"$T/start.problem"
expect_rc 1 "a start outside its bounds is refused" "$VIBOPT" --check "$T/start.problem"
has "$T/err" "the design as written (220 mm, from mount 'front-left') is outside [min, max] = [250, 300] mm" "start outside bounds in mm"

# 4, 5, 13: a firing band, shock travel, a monotone harmonic response, products of inertia
cat > "$T/pt.problem" <<'YAML'
vibopt: 1
name: pt
units: {length: mm, stiffness: N/mm}
bodies: [{name: pt, mass: 150, cog: [0, 0, 0], inertia: {Ixx: 8, Iyy: 10, Izz: 9, Ixz: 2.5}}]
mounts:
  - {name: a, position: [300, 200, -50], stiffness: [200, 200, 600], travel: [8, 8, 6]}
  - {name: b, position: [300, -200, -50], stiffness: [200, 200, 600]}
  - {name: c, position: [-300, 0, 80], stiffness: [200, 200, 600], travel: {u: [-5, 5], w: [-1, 6]}}
loads: [{name: weight, gravity: true}]
shocks: [{name: bump, pulse: half-sine, peak: 3 g, duration: 10 ms, direction: z}]
harmonics: [{name: shake, body: pt, force: [0, 0, 100], range: [30 Hz, 60 Hz], points: 40}]
engine: {cylinders: 4, strokes: 4, idle: [700 rpm, 900 rpm], orders: [firing], margin: 10%}
YAML
"$VIBOPT" --analyze --no-plots "$T/pt.problem" --out "$T/pt" >"$T/pt.txt" 2>&1
grep -q "Frequency in beta = 22.15 Hz.*IN idle firing band 21.0-33.0 Hz" "$T/pt.txt" && ok "mode in the idle firing band flagged" || bad "firing band flag"
has "$T/pt.txt" 'Note: "firing" is the firing-frequency order' "firing order explained"
has "$T/pt.txt" "Note: with products of inertia a share can be slightly negative" "KED note on products of inertia"
grep -q "^  c  .*travel used .*-269.4% compression  FAIL" "$T/pt.txt" && ok "shock travel FAIL" || bad "shock travel FAIL"
# one reference state per line (issue 20 item 6): each shock line's deflection, force and
# travel used belong to the same instant and side, the extreme of the total deflection; with
# c.w limited to [-3, 2] mm its extreme (-2.69 mm, 90 % of the compression side) is not the
# side of its largest share (+2.67 mm, 133 % of the extension side), which is named after it
sed 's/w: \[-1, 6\]/w: [-3, 2]/' "$T/pt.problem" >"$T/pt2.problem"
"$VIBOPT" --analyze --no-plots "$T/pt2.problem" --out "$T/pt2" >"$T/pt2.txt" 2>&1
python3 - "$T/pt.txt" "$T/pt/results.json" "$T/pt2.txt" "$T/pt2/results.json" <<'PY' && ok "shock lines: deflection, force and travel used of one instant and side" || bad "shock lines mix instants or sides"
import json, re, sys
k = {"a": [200, 200, 600], "b": [200, 200, 600], "c": [200, 200, 600]}            # N/mm
lim = {"a": [[-8, 8], [-8, 8], [-6, 6]], "c": [[-5, 5], None, [-3, 2]]}
for txt, res, cw in ((sys.argv[1], sys.argv[2], [-1, 6]), (sys.argv[3], sys.argv[4], [-3, 2])):
    lim["c"][2] = cw
    mounts = {m["name"]: m for m in json.load(open(res))["shock"][0]["mounts"]}
    lines = [l for l in open(txt) if re.match(r"^  [abc] +u v w =", l)]
    assert len(lines) == 3, lines
    for l in lines:
        name = l.split()[0]
        nums = re.match(r"^  \S+ +u v w = +(\S+) +(\S+) +(\S+) mm  force +(\S+) +(\S+) +(\S+) N", l)
        d = [float(x) for x in nums.groups()[:3]]
        f = [float(x) for x in nums.groups()[3:]]
        m = mounts[name]
        for a in range(3):
            ext = max(m["max_deflection"][a], m["min_deflection"][a], key=abs) * 1e3
            assert abs(d[a] - ext) < 1.5e-3, (name, a, d, ext)
            assert abs(f[a] - k[name][a] * d[a]) <= 0.002 * abs(f[a]) + 1, (name, a, f, d)
        if name not in lim:
            continue
        used = re.findall(r"(-?\d+\.\d)% ?(compression|extension)?|  +(-)(?= |$)", l.split("travel used")[1].split(";")[0])
        for a, u in enumerate(used):
            if u[2] == "-" or lim[name][a] is None:
                continue
            share = float(u[0]) / 100
            side = lim[name][a][0 if d[a] < 0 else 1]
            assert abs(share - d[a] / abs(side)) < 2e-3, (name, a, share, d[a], side)
            if a == 2 and share != 0:
                assert u[1] == ("compression" if d[a] < 0 else "extension"), (name, u)
c2 = next(l for l in open(sys.argv[3]) if re.match(r"^  c +u v w =", l))
assert "-89.8% compression; w on the extension side 133.3%  FAIL" in c2, c2
PY
has "$T/pt.txt" "pt.z                 peak   0.02976 mm  at the range start (30.000 Hz)" "monotone response: at the range start"
head -1 "$T/pt/harmonic-shake.csv" | grep -q "a.force_u.phase,a.force_v.phase,a.force_w.phase" \
    && ok "mount force phases in the harmonic CSV" || bad "harmonic CSV force phases"
head -1 "$T/pt/shock-bump.csv" | grep -q "c.w,a.force_u,a.force_v,a.force_w" \
    && ok "mount forces in the shock CSV" || bad "shock CSV forces"
python3 - "$T/pt/results.json" <<'PY' && ok "peak_travel_used per mount and shock" || bad "peak_travel_used"
import json, sys
m = json.load(open(sys.argv[1]))["shock"][0]["mounts"]
assert m[1]["peak_travel_used"] is None and m[2]["peak_travel_used"][1] is None, m
# the signed share of the side reached: c.w swings to -2.69 mm against its -1 mm rebound limit
assert abs(m[2]["peak_travel_used"][2] - m[2]["min_deflection"][2] / 0.001) < 1e-9, m[2]
assert m[2]["peak_travel_used"][2] < -1 and m[0]["peak_travel_used"][0] > 0, m
PY
# 13: no -0 anywhere: console, CSV and JSON of every run above
neg0=$(grep -lE '(^|[^0-9.eE])-0(\.0*)?([^0-9.eE]|$)' "$T"/prism.txt "$T"/cl.txt "$T"/cl3.txt "$T"/pt.txt \
    "$T"/prism/*.json "$T"/cl/*.json "$T"/pt/*.json "$T"/pt/*.csv "$T"/cl3/*.json 2>/dev/null)
[ -z "$neg0" ] && ok "no -0 in the console, CSV or JSON" || bad "-0 printed in: $neg0"

# an undamped resonance on the harmonic grid: the dynamic stiffness is singular there, so
# the case is a numerical failure naming the harmonic, the frequency and the remedy, and
# nothing is written
expect_rc 4 "undamped resonance on the grid refused" \
    "$VIBOPT" --analyze --no-plots tests/problems/undamped-resonance.problem --out "$T/undamped"
grep -q "harmonic 'shake': dynamic stiffness is numerically singular at [0-9.]* Hz" "$T/err" \
    && ok "the harmonic and the frequency are named" || bad "harmonic and frequency named: $(cat "$T/err")"
grep -q "undamped resonance of mode [0-9]* (mostly in pt\.[a-z]*); add damping or a loss_factor" "$T/err" \
    && ok "the mode and the remedy are named" || bad "mode and remedy named"
[ ! -e "$T/undamped" ] && ok "nothing written" || bad "a results directory was written"

if [ "$fails" -ne 0 ]; then echo "honest.sh: $fails failure(s)"; exit 1; fi
echo "honest.sh: all passed"
