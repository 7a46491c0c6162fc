#!/bin/sh
# jobs.sh: --jobs N changes the time a run takes, never a byte of what it writes (contract
# 9): the multistart optimisation of engine.problem, the same with a budget so tight that
# the starts' budgets interact, the trade study of engine-study.problem and the robust
# optimisation and Monte Carlo of engine-robust.problem, each run with
# --jobs 1, 2 and 7 and every file written compared.
# usage: sh tests/cli/jobs.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

expect_rc 2 "--jobs 0 is a usage error" "$VIBOPT" --jobs 0 --check problems/prism.problem
expect_rc 2 "--jobs junk is a usage error" "$VIBOPT" --jobs 2x --check problems/prism.problem
expect_rc 2 "--jobs=-3 is a usage error" "$VIBOPT" --jobs=-3 --check problems/prism.problem
expect_rc 2 "--jobs without a number" "$VIBOPT" --check problems/prism.problem --jobs
grep -q "jobs" "$T/err" || bad "the usage error names --jobs"
expect_rc 0 "--jobs=3 is taken" "$VIBOPT" --jobs=3 --check problems/prism.problem
"$VIBOPT" --help | grep -q -- "--jobs N" && ok "--help lists --jobs" || bad "--help lists --jobs"

# The study is the example with smaller budgets (the same keys, a quicker check).
sed -e 's/max_evaluations: 20000/max_evaluations: 2500/' -e 's/starts: 16/starts: 5/' \
    -e 's/max_evaluations: 300/max_evaluations: 120/' problems/engine-study.problem \
    >"$T/engine-study.problem"
# 17 runs of at least 50 evaluations each in a budget of 600: the later starts are cut
# short or dropped by what the earlier ones used
sed -e 's/max_evaluations: 20000/max_evaluations: 600/' problems/engine.problem \
    >"$T/tight.problem"
grep -q "max_evaluations: 2500" "$T/engine-study.problem" && grep -q "max_evaluations: 600" \
    "$T/tight.problem" || bad "the test problems were not derived"

# Every file under $1 byte-identical to the same file under $2 (the reports hold no wall-clock
# time; their command line leaves out --jobs itself).
same_tree() {
    (cd "$1" && find . -type f | sort) >"$T/files1"
    (cd "$2" && find . -type f | sort) >"$T/files2"
    cmp -s "$T/files1" "$T/files2" || { echo "  files differ:"; diff "$T/files1" "$T/files2"; return 1; }
    n=0
    while read -r f; do
        cmp -s "$1/$f" "$2/$f" || { echo "  differs: $f"; return 1; }
        n=$((n + 1))
    done <"$T/files1"
    echo "  ($n files)"
}

# engine-robust.problem: a robust optimisation (each evaluation's tolerance sample shares the
# threads the runs leave idle) and the Monte Carlo of its result
for prob in problems/engine.problem "$T/tight.problem" "$T/engine-study.problem" \
    problems/engine-robust.problem; do
    name=$(basename "$prob" .problem)
    for j in 1 2 7; do
        rm -rf "$T/out"
        "$VIBOPT" --quiet --jobs "$j" "$prob" --out "$T/out" 2>"$T/err"
        rc=$?
        [ $rc = 0 ] || [ $rc = 3 ] || { bad "$name --jobs $j: exit $rc"; cat "$T/err"; }
        mv "$T/out" "$T/$name-$j"
    done
    for j in 2 7; do
        same_tree "$T/$name-1" "$T/$name-$j" && ok "$name: --jobs $j writes what --jobs 1 writes" ||
            bad "$name: --jobs $j differs from --jobs 1"
    done
done
[ -f "$T/engine-study-1/study/pareto.csv" ] && [ -f "$T/engine-study-1/study/variants/torque-rod/results.json" ] &&
    ok "the study wrote its variants and its sweep" || bad "the study's files are missing"
grep -q '"evaluations": 600' "$T/tight-1/results.json" 2>/dev/null ||
    python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['optimization']['evaluations'] <= 600" \
    "$T/tight-1/results.json" && ok "the tight budget holds" || bad "the tight budget is exceeded"

# --analyze of the robust file: its Monte Carlo, and the report's robust objective of the
# design as written (its tolerance sample on the --jobs threads too)
for j in 1 2 7; do
    rm -rf "$T/out"
    "$VIBOPT" --quiet --analyze --no-plots --jobs "$j" problems/engine-robust.problem \
        --out "$T/out" 2>"$T/err" || { bad "engine-robust --analyze --jobs $j failed"; cat "$T/err"; }
    mv "$T/out" "$T/analyze-$j"
done
grep -q "Objective terms" "$T/analyze-1/report.md" && ok "the analysed report evaluates the objective" ||
    bad "the analysed report has no objective terms"
for j in 2 7; do
    same_tree "$T/analyze-1" "$T/analyze-$j" && ok "engine-robust --analyze: --jobs $j writes what --jobs 1 writes" ||
        bad "engine-robust --analyze: --jobs $j differs from --jobs 1"
done

[ "$fails" = 0 ] && echo "jobs.sh: all passed" || { echo "jobs.sh: $fails failed"; exit 1; }
