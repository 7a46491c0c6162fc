#!/bin/sh
# doe.sh: a design of experiments and a correlation with measured modes through the command
# (contract 12.2, 12.3): doe.csv (a row per point, the variables in the file's units, the
# metrics by name), results.json's doe and correlation blocks, the report's sections, and
# the same bytes for --jobs 1 and 2 (and under mpirun -n 2 when vibopt-mpi is built).
# usage: sh tests/cli/doe.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

cp problems/engine.problem "$T/e.problem"
cat >>"$T/e.problem" <<'YAML'
doe: {method: lhs, samples: 40, seed: 7}
measured:
  modes:
    - {frequency: 11 Hz, shape: [0, 0, 1, 0, 0.1, 0]}
    - {frequency: 8 Hz, shape: [1, 0, 0, 0, 0, 0]}
YAML
expect_rc 0 "a DOE with --analyze --jobs 1" "$VIBOPT" --quiet --analyze --jobs 1 "$T/e.problem" --out "$T/o1"
expect_rc 0 "a DOE with --analyze --jobs 2" "$VIBOPT" --quiet --analyze --jobs 2 "$T/e.problem" --out "$T/o2"
for f in doe.csv results.json; do
    cmp -s "$T/o1/$f" "$T/o2/$f" && ok "$f byte-identical for --jobs 1 and 2" || bad "$f differs between --jobs 1 and 2"
done
# the report names its command line (--out differs): the rest is the same
grep -v 'command' "$T/o1/report.md" >"$T/r1"; grep -v 'command' "$T/o2/report.md" >"$T/r2"
cmp -s "$T/r1" "$T/r2" && ok "report.md the same for --jobs 1 and 2 but the command line" || bad "report.md differs"
[ "$(wc -l <"$T/o1/doe.csv")" = 41 ] && ok "doe.csv: a header and 40 rows" || bad "doe.csv has $(wc -l <"$T/o1/doe.csv") lines"
head -1 "$T/o1/doe.csv" | grep -q '^point,front-x \[mm\],.*,front-stiffness,rear-stiffness,mode1.frequency_hz,mode1.decoupling,.*static.weight.max_deflection,.*constraint.frequency.min,.*,feasible,objective$' &&
    ok "doe.csv header: variables with units, metric names, feasible, objective" || { bad "doe.csv header"; head -1 "$T/o1/doe.csv"; }
# the variables in mm: front-x lies in its box 150..300 mm on every row
awk -F, 'NR > 1 && ($2 < 150 || $2 > 300) { bad = 1 } END { exit bad }' "$T/o1/doe.csv" &&
    ok "doe.csv variables in the file's units (front-x within 150..300 mm)" || bad "doe.csv front-x outside its box in mm"
python3 - "$T/o1/results.json" <<'PY' && ok "results.json doe and correlation blocks" || bad "results.json doe/correlation"
import json, sys
d = json.load(open(sys.argv[1]))
doe, c = d["doe"], d["correlation"]
assert doe["method"] == "lhs" and doe["points"] == 40 and doe["csv"] == "doe.csv"
assert len(doe["main_effects"]) == 8 and len(doe["main_effects"][0]["bins"]) == 5
assert sum(doe["main_effects"][0]["counts"]) == 40
assert doe["best"] is None or 1 <= doe["best"]["point"] <= 40
assert c["paired_by"] == "mac" and len(c["pairs"]) == 2 and len(c["mac"]) == 2 and len(c["mac"][0]) == 6
for p in c["pairs"]:
    e = 100 * (p["computed_hz"] - p["measured_hz"]) / p["measured_hz"]
    assert abs(p["frequency_error_percent"] - e) < 1e-7 * max(1, abs(e))
    assert abs(p["mac"] - c["mac"][p["measured"] - 1][p["mode"] - 1]) < 1e-12
PY
grep -q '^## Design of experiments' "$T/o1/report.md" && grep -q '^## Correlation with measured modes' "$T/o1/report.md" &&
    ok "report: DOE and correlation sections" || bad "report lacks the DOE or correlation section"
[ -s "$T/o1/plot-doe-effects.svg" ] && [ -s "$T/o1/plot-mac.svg" ] && ok "report: main-effect plot and MAC heat map" ||
    bad "main-effect plot or MAC heat map missing"
# a factorial: levels^n rows
sed 's/^doe: .*/doe: {method: factorial, levels: 2}/' "$T/e.problem" >"$T/f.problem"
expect_rc 0 "a factorial DOE" "$VIBOPT" --quiet --analyze --jobs 2 "$T/f.problem" --out "$T/of"
[ "$(wc -l <"$T/of/doe.csv")" = 257 ] && ok "factorial of 2 levels over 8 variables: 256 rows" || bad "factorial rows: $(wc -l <"$T/of/doe.csv")"
# bad input: nothing written, FILE:LINE:COLUMN
sed 's/^doe: .*/doe: {method: lhs, samples: 0}/' "$T/e.problem" >"$T/b.problem"
expect_rc 1 "doe.samples 0 refused" "$VIBOPT" --quiet --analyze "$T/b.problem" --out "$T/ob"
grep -q 'b.problem:[0-9]*:[0-9]*: doe.samples: ' "$T/err" && [ ! -e "$T/ob" ] &&
    ok "doe.samples 0: located message, nothing written" || { bad "doe.samples 0 message"; cat "$T/err"; }
if [ -x ./vibopt-mpi ] && command -v mpirun >/dev/null 2>&1; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
    timeout 300 mpirun --oversubscribe -n 2 ./vibopt-mpi --quiet --analyze --jobs 1 "$T/e.problem" --out "$T/om" >"$T/mpi.out" 2>&1
    cmp -s "$T/o1/doe.csv" "$T/om/doe.csv" && cmp -s "$T/o1/results.json" "$T/om/results.json" &&
        ok "mpirun -n 2: doe.csv and results.json byte-identical" || { bad "MPI DOE differs"; cat "$T/mpi.out"; }
fi
echo "doe.sh: $fails failed"
[ "$fails" = 0 ]
