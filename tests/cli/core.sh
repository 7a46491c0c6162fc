#!/bin/sh
# core.sh: command-level tests of vibopt: options, exit statuses, outputs, output safety.
# usage: sh tests/cli/core.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

expect_rc 0 "--help" "$VIBOPT" --help
grep -q "usage: vibopt" "$T/out" || bad "--help prints usage"
expect_rc 0 "--version" "$VIBOPT" --version
grep -q "^vibopt [0-9]" "$T/out" || bad "--version prints the version"
expect_rc 2 "no file is a usage error" "$VIBOPT"
expect_rc 2 "unknown option is a usage error" "$VIBOPT" --frobnicate problems/prism.problem
expect_rc 2 "--out without a directory" "$VIBOPT" problems/prism.problem --out
expect_rc 1 "missing file" "$VIBOPT" --check "$T/none.problem"

for f in problems/*.problem; do
    expect_rc 0 "--check $f" "$VIBOPT" --check "$f"
done

# analysis of the prism: frequencies of the handbook, SI values in results.json
expect_rc 0 "--analyze prism" "$VIBOPT" --analyze --quiet problems/prism.problem --out "$T/prism"
[ -f "$T/prism/results.json" ] && ok "results.json written" || bad "results.json missing"
python3 - "$T/prism/results.json" <<'PY' && ok "prism frequencies in results.json" || bad "prism frequencies"
import json, sys, math
r = json.load(open(sys.argv[1]))
f = sorted(m["frequency_hz"] for m in r["modes"])
want = [1.01, 1.42, 1.74, 12.33, 14.24, 34.87]
assert all(abs(a - b) < 0.006 for a, b in zip(f, want)), f
for m in r["modes"]:
    assert abs(sum(m["ked"]) - 1) < 1e-9
    assert max(abs(x) for x in m["shape"]) == 1.0
assert r["problem"] == "prism" and r["feasible"] is True
PY
expect_rc 0 "summary printed" "$VIBOPT" --analyze problems/prism.problem --out "$T/prism"
grep -q "Frequency in X = 1.01 Hz (60 CPM)" "$T/out" && ok "handbook-style frequency line" || bad "frequency line"
grep -q "Frequency in alpha = 34.87 Hz (2092 CPM)" "$T/out" && ok "alpha line" || bad "alpha line"
expect_rc 0 "--json prints JSON only on stdout" "$VIBOPT" --analyze --json problems/prism.problem --out "$T/prism"
python3 -c "import json,sys; json.load(open('$T/out'))" && ok "--json stdout parses" || bad "--json stdout"

# determinism: the same file and seed give the same results.json, byte for byte
expect_rc 0 "optimise engine (1)" "$VIBOPT" --quiet --no-plots problems/engine.problem --out "$T/det1"
expect_rc 0 "optimise engine (2)" "$VIBOPT" --quiet --no-plots problems/engine.problem --out "$T/det2"
cmp -s "$T/det1/results.json" "$T/det2/results.json" && ok "identical results.json" || bad "results.json differs between runs"
python3 - "$T/det1/results.json" <<'PY' && ok "optimised engine is feasible and better" || bad "engine optimisation"
import json, sys
r = json.load(open(sys.argv[1]))
o = r["optimization"]
assert r["feasible"] is True and o["feasible"] is True
assert o["objective_final"] < 0.75 * o["objective_initial"], o
assert all(c["satisfied"] for c in o["constraints"])
assert "initial" in r and len(r["initial"]["modes"]) == 6
assert all(m.get("part") for m in r["design"]["mounts"])
PY

# a nearly unrestrained DOF: warned on stderr, in results.json and in the report
expect_rc 0 "soft body analyses" "$VIBOPT" --quiet tests/problems/soft-x.problem --out "$T/soft"
grep -q "nearly unrestrained, mostly in b.x" "$T/err" && ok "warning on stderr" || bad "no warning on stderr"
grep -q "nearly unrestrained" "$T/soft/results.json" && ok "warning in results.json" || bad "no warning in results.json"
grep -q "Warning (design): mode 1" "$T/soft/report.md" && ok "warning in the report" || bad "no warning in the report"

# the README's examples (every ```yaml block, in order), joined into one problem, validate
# and analyse
python3 - "$T" <<'PY' || bad "README examples could not be extracted"
import re, sys
s = open("README.md").read()
blocks = re.findall(r"```yaml\n(.*?)```", s, re.S)
assert len(blocks) >= 4, len(blocks)
open(sys.argv[1] + "/readme.problem", "w").write("".join(blocks))  # every yaml block, in order
open(sys.argv[1] + "/kerb.csv", "w").write("t [ms], a [g]\n0, 0\n5, 8\n10, 0\n")
PY
expect_rc 0 "README examples validate (study variants included)" "$VIBOPT" --check "$T/readme.problem"
expect_rc 0 "README examples analyse" "$VIBOPT" --analyze --quiet --no-plots "$T/readme.problem" --out "$T/readme"

# bad input: exit 1, FILE:LINE:COLUMN, nothing written
for f in tests/bad/*.problem; do
    [ -f "$f" ] || continue
    "$VIBOPT" --analyze "$f" --out "$T/badout" >/dev/null 2>"$T/err"; rc=$?
    if [ "$rc" != 1 ]; then bad "$f: exit $rc, wanted 1"; continue; fi
    grep -q "$f:[0-9]*:[0-9]*: " "$T/err" || bad "$f: message lacks FILE:LINE:COLUMN: $(cat "$T/err")"
    [ -e "$T/badout" ] && bad "$f: wrote output"
done
ok "bad files exit 1 with FILE:LINE:COLUMN and write nothing"

# --out never replaces a directory vibopt did not write, nor writes through a link
mkdir -p "$T/precious" && echo keep >"$T/precious/notes.txt"
expect_rc 2 "--out refuses a foreign non-empty directory" "$VIBOPT" --analyze --quiet problems/prism.problem --out "$T/precious"
[ "$(cat "$T/precious/notes.txt")" = keep ] && ok "foreign directory untouched" || bad "foreign directory changed"
mkdir -p "$T/elsewhere" "$T/res"
ln -s "$T/elsewhere" "$T/res/prism"
expect_rc 2 "a planted link as results/NAME is refused" "$VIBOPT" --analyze --quiet problems/prism.problem --out "$T/res/prism"
[ -z "$(ls "$T/elsewhere")" ] && ok "nothing written through the link" || bad "wrote through a link"

# a run killed at any moment leaves the previous or the new complete results
"$VIBOPT" --analyze --quiet problems/prism.problem --out "$T/kill" || bad "first run"
for d in 0 0.001 0.002 0.004 0.008 0.016 0.03; do
    "$VIBOPT" --analyze --quiet problems/prism.problem --out "$T/kill" &
    pid=$!; sleep $d; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
    python3 -c "import json; json.load(open('$T/kill/results.json'))" 2>/dev/null || bad "killed after ${d}s: results incomplete"
done
ok "killed runs leave complete results"

[ "$fails" = 0 ] && echo "core.sh: all passed" || { echo "core.sh: $fails failed"; exit 1; }
