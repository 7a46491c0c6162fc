#!/bin/sh
# robust.sh: robust design from the command line (README 'Robust design'): the example
# problems/engine-robust.problem optimised robustly, its results.json "robustness" block in
# the contract's shape, the console's yield table, the report's section and histograms, the
# same numbers from a second run, and an analysis of a file with tolerances only.
# usage: sh tests/cli/robust.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
P=problems/engine-robust.problem

expect_rc 0 "robust optimisation of $P" "$VIBOPT" "$P" --out "$T/r1"
grep -q "yield (share of the sample" "$T/out" && ok "console: yield table" || bad "console: no yield table"
grep -q "deterministic optimum" "$T/out" && ok "console: deterministic optimum beside" || bad "console: no deterministic optimum"
python3 - "$T/r1/results.json" <<'PY' && ok "results.json robustness block" || bad "results.json robustness block"
import json, sys
d = json.load(open(sys.argv[1]))
r = d["robustness"]
assert r["samples"] == 8 and r["seed"] == 7 and r["distribution"] == "normal"
assert r["parameters"] == 41 and r["sequence"] == "sobol+mt19937"
names = [m["name"] for m in r["metrics"]]
for want in ["mode1.frequency_hz", "mode6.decoupling", "static.weight.max_deflection",
             "static.weight.max_travel_used", "shock.vertical-shock.max_travel_used",
             "constraint.frequency.min"]:
    assert want in names, want
for m in r["metrics"]:
    for k in ["mean", "sd", "min", "max", "p01", "p99"]:
        assert isinstance(m[k], (int, float)), (m["name"], k)
    assert m["min"] <= m["p01"] <= m["mean"] <= m["p99"] <= m["max"], m["name"]
    assert m["sd"] >= 0
cons = [c["name"] for c in r["constraints"]]
assert cons[0] == "frequency min" and len(cons) == 6, cons
for c in r["constraints"]:
    for k in ["yield", "yield_fresh", "deterministic_yield", "deterministic_yield_fresh"]:
        assert 0 <= c[k] <= 1, (c, k)
o = r["optimization"]
assert o["objective"] == "mean + 2 sd" and o["fresh_samples"] == 80
assert abs(o["z"] - 1.2815515655446004) < 1e-9
assert abs(o["robust_objective"] - d["optimization"]["objective_final"]) <= 1e-9 * o["robust_objective"]
assert o["deterministic"]["robust_objective"] > 0
PY
grep -q 'id="robustness"' "$T/r1/report.html" && ok "report: robustness section" || bad "report: no robustness section"
for f in plot-robust-frequencies.svg plot-robust-constraints.svg; do
    grep -q "</svg>" "$T/r1/$f" 2>/dev/null && ok "report: $f" || bad "report: $f missing"
done

# same file, same seed: the same numbers (the timing aside)
"$VIBOPT" --quiet "$P" --out "$T/r2" >/dev/null 2>&1
python3 - "$T/r1/results.json" "$T/r2/results.json" <<'PY' && ok "same seed, same results" || bad "results differ between runs"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for d in (a, b):
    d["optimization"].pop("time_s", None)
assert a == b
PY

# tolerances without robust: an analysis runs the sample, the optimiser stays deterministic
sed -e '/^robust:/,$d' "$P" >"$T/tol.problem"
expect_rc 0 "--analyze with tolerances only" "$VIBOPT" --analyze --no-plots "$T/tol.problem" --out "$T/a"
python3 -c "
import json; r = json.load(open('$T/a/results.json'))['robustness']
assert r['samples'] == 64 and 'optimization' not in r and len(r['metrics']) > 12
" && ok "default sample of 64, no optimisation block" || bad "tolerances-only results"

# a file without the new keys has no robustness block
"$VIBOPT" --analyze --quiet --no-plots problems/engine.problem --out "$T/e" >/dev/null 2>&1
grep -q '"robustness"' "$T/e/results.json" && bad "robustness block without tolerances" || ok "no robustness block without tolerances"

[ "$fails" = 0 ] && echo "robust.sh: all passed" || { echo "robust.sh: $fails failed"; exit 1; }
