#!/bin/sh
# sensitivity.sh: the sensitivity table from the command line (contract 12.1): --sensitivity
# and sensitivity: {} give results.json "sensitivity" in the contract's shape,
# sensitivity.csv, the report's section with its sentences and heat map; without a design
# the parameters are the mounts' rates and coordinates; a bad sensitivity: is refused
# (FILE:LINE:COLUMN, exit 1, nothing written); a file without it has no table.
# usage: sh tests/cli/sensitivity.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

expect_rc 0 "--sensitivity on engine.problem" "$VIBOPT" --analyze --quiet --sensitivity \
    problems/engine.problem --out "$T/e"
python3 - "$T/e/results.json" "$T/e/sensitivity.csv" <<'PY' && ok "results.json and sensitivity.csv: the contract's shape, the same numbers" || bad "results.json / sensitivity.csv"
import csv, json, math, sys
s = json.load(open(sys.argv[1]))["sensitivity"]
assert sorted(s) == ["derivative", "elasticity", "metrics", "parameters"], sorted(s)
assert s["parameters"] == ["front-x", "front-y", "front-z", "rear-x", "rear-y", "rear-z",
                           "front-stiffness", "rear-stiffness"], s["parameters"]
assert s["metrics"][:2] == ["mode1.frequency_hz", "mode1.decoupling"], s["metrics"]
assert "static.weight.max_deflection" in s["metrics"] and "tra.roll_mode_angle" in s["metrics"]
np, nm = len(s["parameters"]), len(s["metrics"])
for k in ("derivative", "elasticity"):
    assert len(s[k]) == nm and all(len(r) == np for r in s[k]), k
# f ~ sqrt(k): the two stiffness factors' elasticities of a frequency sum to 1/2
for i, m in enumerate(s["metrics"]):
    if m.endswith("frequency_hz"):
        assert abs(s["elasticity"][i][6] + s["elasticity"][i][7] - 0.5) < 1e-4, (m, s["elasticity"][i])
rows = list(csv.reader(open(sys.argv[2])))
assert rows[0][:4] == ["metric", "value", "front-x.derivative", "front-x.elasticity"], rows[0]
assert [r[0] for r in rows[1:]] == s["metrics"]
for i, r in enumerate(rows[1:]):
    for j in range(np):
        d, e = float(r[2 + 2 * j]), float(r[3 + 2 * j])
        assert abs(d - s["derivative"][i][j]) <= 1e-8 * abs(d) + 1e-300, (i, j)
        assert abs(e - s["elasticity"][i][j]) <= 1e-8 * abs(e) + 1e-300, (i, j)
        v = float(r[1])
        assert v != 0
PY
grep -q "mode 1 frequency depends most on " "$T/e/report.md" && ok "report: the largest elasticity in words" || bad "report: no sentence"
[ -s "$T/e/plot-sensitivity.svg" ] && ok "report: heat map" || bad "report: no plot-sensitivity.svg"

# without a design: the mounts' rates and coordinates, and the file's own key
cat >"$T/hand.problem" <<'EOF2'
vibopt: 1
units: {length: mm, stiffness: N/mm}
bodies:
  - {name: block, mass: 120 kg, cog: [0, 0, 0], inertia: {Ixx: 6, Iyy: 9, Izz: 11}}
mounts:
  - {name: rear-left, body: block, position: [-200, 150, -50], stiffness: [120, 140, 260], travel: [8, 8, 6]}
  - {name: rear-right, body: block, position: [-200, -150, -50], stiffness: [120, 140, 260], travel: [8, 8, 6]}
  - {name: front, body: block, position: [240, 0, -20], stiffness: [90, 160, 310], travel: [8, 8, 6]}
loads:
  - {name: weight, gravity: true}
  - {name: nothing, body: block, force: [0, 0, 0]}
sensitivity: {}
EOF2
expect_rc 0 "sensitivity: {} without a design" "$VIBOPT" --quiet "$T/hand.problem" --out "$T/h"
python3 - "$T/h/results.json" <<'PY' && ok "no design: mounts[NAME].stiffness.u ... position.z" || bad "no-design parameter names"
import json, sys
s = json.load(open(sys.argv[1]))["sensitivity"]
want = ["mounts[%s].%s" % (m, k) for m in ("rear-left", "rear-right", "front")
        for k in ("stiffness.u", "stiffness.v", "stiffness.w", "position.x", "position.y", "position.z")]
assert s["parameters"] == want, s["parameters"]
assert s["metrics"][-4:] == ["static.weight.max_deflection", "static.weight.max_travel_used",
                             "static.nothing.max_deflection", "static.nothing.max_travel_used"]
# a metric of 0 has a derivative (0 here) and no elasticity: null, never nan or 0
assert s["elasticity"][-1] == [None] * 18 and s["derivative"][-1] == [0] * 18
i = s["metrics"].index("static.weight.max_deflection")
# the weight's deflection goes as 1/k: its elasticities to all the rates sum to -1
assert abs(sum(s["elasticity"][i][j] for j in range(18) if j % 6 < 3) + 1) < 1e-6
# a coordinate of 0 has an elasticity of 0, never null (the metric is not 0)
assert s["elasticity"][i][16] == 0 or abs(s["elasticity"][i][16]) < 1e-12
PY
grep -q "^The largest deflection under weight depends most on front w rate: -1.00.$" "$T/h/report.md" && ok "report names mount and axis" || bad "report: no mount-axis sentence"
grep -q "^The largest deflection under nothing is 0 here: it has no elasticity.$" "$T/h/report.md" && ok "report: a metric of 0 has no elasticity" || bad "report: metric of 0"
grep -q "^static.nothing.max_deflection,0,0,,0,," "$T/h/sensitivity.csv" && ok "sensitivity.csv: an empty elasticity where the metric is 0" || bad "sensitivity.csv: metric of 0"

# the same bytes for every --jobs
"$VIBOPT" --quiet --no-plots --jobs 1 "$T/hand.problem" --out "$T/j1" >/dev/null 2>&1
"$VIBOPT" --quiet --no-plots --jobs 2 "$T/hand.problem" --out "$T/j2" >/dev/null 2>&1
cmp -s "$T/j1/sensitivity.csv" "$T/j2/sensitivity.csv" && cmp -s "$T/j1/results.json" "$T/j2/results.json" \
    && ok "--jobs 1 and 2: the same sensitivity.csv and results.json" || bad "outputs differ with --jobs"

# a bad sensitivity: is refused before anything runs
cp "$T/hand.problem" "$T/bad.problem"
sed -i 's/^sensitivity: {}$/sensitivity: {steps: 3}/' "$T/bad.problem"
expect_rc 1 "an unknown key in sensitivity:" "$VIBOPT" --quiet "$T/bad.problem" --out "$T/b"
grep -q "bad.problem:12:15: sensitivity: unknown key 'steps'" "$T/err" && ok "FILE:LINE:COLUMN message" || { bad "message"; cat "$T/err"; }
[ -e "$T/b" ] && bad "results written for a bad file" || ok "nothing written"

# without the key or the flag: no table
expect_rc 0 "engine.problem without --sensitivity" "$VIBOPT" --analyze --quiet --no-plots problems/engine.problem --out "$T/n"
grep -q '"sensitivity"' "$T/n/results.json" && bad "a sensitivity block without asking" || ok "no sensitivity block without asking"
[ -e "$T/n/sensitivity.csv" ] && bad "sensitivity.csv without asking" || ok "no sensitivity.csv without asking"

[ "$fails" = 0 ] && echo "sensitivity.sh: all passed" || { echo "sensitivity.sh: $fails failed"; exit 1; }
