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
# headlines (issue 20 item 6): the nominal objective leads, the robust one is named
cp "$T/out" "$T/r1.txt"
python3 - "$T/r1.txt" "$T/r1/results.json" "$T/r1/report.md" <<'PY' && ok "headlines: nominal objective first, the robust one by name" || bad "headlines"
import json, re, sys
txt, d, md = open(sys.argv[1]).read(), json.load(open(sys.argv[2])), open(sys.argv[3]).read()
md = re.sub(r"\\(.)", r"\1", md)  # the report escapes markdown's special characters
o = d["optimization"]
w = {"decoupling": 1, "center_of_stiffness": 0.2, "tilt": 0.2, "frequency_placement": 1, "shock_deflection": 0.2}
nom = [sum(w[k] * v for k, v in o[t].items()) for t in ("terms_initial", "terms")]
m = re.search(r"^  objective \(nominal terms\): (\S+) -> (\S+); robust objective \(mean \+ 2 sd\): (\S+) -> (\S+)$", txt, re.M)
assert m, "console objective line"
f = [float(x) for x in m.groups()]
assert abs(f[0] - nom[0]) <= 1e-5 * nom[0] and abs(f[1] - nom[1]) <= 1e-5 * nom[1], (f, nom)
assert abs(f[3] - o["objective_final"]) <= 1e-5 * f[3] and f[1] != f[3], (f, o["objective_final"])
assert not re.search(r"^  objective: ", txt, re.M), "the robust value presented as the objective"
head = txt.split("\n")[0]
assert head.endswith("- optimised design, feasible: objective (nominal terms) %s -> %s, robust objective (mean + 2 sd) %s -> %s" % m.groups()), head
first = next(l for l in md.split("\n") if l.startswith("Optimised design of"))
assert "objective (nominal terms) %.4g -> %.4g, robust objective (mean + 2 sd)" % tuple(nom) in first, first
assert "| objective (nominal) |" in md and "| robust objective (mean + 2 sd) |" in md
PY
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

# feasible means what the table shows (issue 20 item 3): the robust optimum at the idle
# firing band's edge; no "FAIL" beside "feasible", a fresh yield below robust.yield is
# "yield short" and infeasible (exit 3), in the console, the report and results.json alike
B=tests/problems/robust-bands.problem
expect_rc 3 "robust optimum with a yield short: infeasible" "$VIBOPT" --no-plots "$B" --out "$T/rb"
sed -n '/^optimisation:/,/^  result:/p' "$T/out" >"$T/rb.opt"
if grep -q "^  result: feasible" "$T/rb.opt" && grep -q -- "-> FAIL" "$T/rb.opt"; then
    bad "console: FAIL and feasible for the same design"
else
    ok "console: no FAIL beside feasible"
fi
grep -q "^  result: INFEASIBLE: yield short on the fresh sample of 80 (target 90%): bands max" "$T/rb.opt" \
    && ok "console: result INFEASIBLE, yield short named" || bad "console result line: $(grep result: "$T/rb.opt")"
grep -q "^    bands max .*  yield short$" "$T/out" && ok "console: the yield table marks yield short" \
    || bad "console: no yield short mark"
grep -q "optimisation ended infeasible: yield short on the fresh sample of 80" "$T/err" \
    && ok "stderr names the yield short" || bad "stderr: $(cat "$T/err")"
grep -q "The optimised design is INFEASIBLE" "$T/rb/report.md" && grep -q "| bands max | .* yield short |" "$T/rb/report.md" \
    && ok "report: INFEASIBLE, yield short" || bad "report verdict"
python3 - "$T/rb/results.json" <<'PY' && ok "results.json: feasible is the checks and the fresh yields" || bad "results.json feasible"
import json, sys
d = json.load(open(sys.argv[1]))
o, r = d["optimization"], d["robustness"]
checks = all(c["satisfied"] for c in o["constraints"])
short = [c["name"] for c in r["constraints"] if c["yield_short"]]
for c in r["constraints"]:
    assert c["yield_short"] == (c["yield_fresh"] < 0.9 - 1e-9), c
assert short, r["constraints"]
assert d["feasible"] is False and o["feasible"] is False, (d["feasible"], o["feasible"])
assert d["feasible"] == (checks and not short)
PY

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
