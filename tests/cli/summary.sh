#!/bin/sh
# summary.sh: the report's executive summary and --summary-only (issue 25 item 5): the table
# first after the verdict, its values recomputed from results.json and the CSVs
# (tests/tools/summary_check.py), FAIL where a target is missed, the rows without input named,
# and --summary-only a one-page report without the detailed sections or plots.
# usage: sh tests/cli/summary.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
case $VIBOPT in /*) ;; *) VIBOPT=$(pwd)/$VIBOPT ;; esac
CHECK=$(pwd)/tests/tools/summary_check.py

# engine as written: the lowest mode misses its 5 Hz floor, the shock overruns its travel
expect_rc 0 "engine --analyze" "$VIBOPT" --analyze --quiet --no-plots problems/engine.problem --out "$T/e"
python3 "$CHECK" "$T/e" >"$T/out" 2>&1 && ok "$(cat "$T/out")" || bad "$(cat "$T/out")"
awk '/^## Executive summary/{s=NR} /^## The problem/{p=NR} END{exit !(s && p && s < p)}' "$T/e/report.md" &&
    ok "the summary comes before the detailed sections" || bad "summary not first"
grep -q "^| lowest mode | 3.594 Hz | \\\\>= 5 Hz | FAIL |" "$T/e/report.md" && ok "a missed window is FAIL" ||
    bad "lowest-mode row: $(grep '^| lowest' "$T/e/report.md")"
grep -q "^| shock travel used | 135.0 % (vertical-shock) | \\\\<= 100 % | FAIL |" "$T/e/report.md" &&
    ok "shock travel over 100 % is FAIL" || bad "shock row: $(grep '^| shock travel' "$T/e/report.md")"
grep -q "Left out for want of input: .*yields (no tolerances: with constraints); feasibility (analysed as written: not optimised)" "$T/e/report.md" &&
    ok "rows without input are named" || bad "left-out line: $(grep 'Left out' "$T/e/report.md")"
grep -q 'id="summary"' "$T/e/report.html" && ok "report.html has the summary" || bad "report.html lacks it"

# --summary-only: one page
expect_rc 0 "engine --summary-only" "$VIBOPT" --analyze --quiet --summary-only problems/engine.problem --out "$T/s"
python3 "$CHECK" "$T/s" >"$T/out" 2>&1 && ok "summary-only: $(cat "$T/out")" || bad "$(cat "$T/out")"
grep -q "^## Modes\|^## The problem\|plot-" "$T/s/report.md" && bad "--summary-only kept detailed sections or plots" ||
    ok "--summary-only has no detailed sections or plots"
ls "$T/s" | grep -q '\.svg$' && bad "--summary-only drew plots" || ok "no plot files"
[ "$(wc -l <"$T/s/report.md")" -lt 60 ] && ok "one page ($(wc -l <"$T/s/report.md") lines)" || bad "summary-only report too long"

# an optimised design with an idle harmonic: the idle force in dB (idle firing 25 Hz), feasibility
expect_rc 0 "torque-idle optimised, --summary-only" "$VIBOPT" --quiet --summary-only tests/problems/torque-idle.problem --out "$T/t"
python3 "$CHECK" "$T/t" 25 >"$T/out" 2>&1 && ok "torque-idle: $(cat "$T/out")" || bad "$(cat "$T/out")"
grep -q "^| largest idle mount force | .* dB re 1 N" "$T/t/report.md" && ok "the idle force row in dB re 1 N" || bad "no idle row"
grep -q "^| design | feasible | every constraint holds | pass |" "$T/t/report.md" && ok "the feasibility row" || bad "no feasibility row"
# the operating point's example: idle firing 23.33 Hz (700 rpm, 2 firings a revolution)
expect_rc 0 "fwd-pendulum --analyze" "$VIBOPT" --analyze --quiet --summary-only problems/fwd-pendulum.problem --out "$T/f"
python3 "$CHECK" "$T/f" 23.333333333333332 >"$T/out" 2>&1 && ok "fwd-pendulum: $(cat "$T/out")" || bad "$(cat "$T/out")"
# the checker can fail: a changed value is caught
sed 's/^| lowest mode | 3.594 Hz/| lowest mode | 3.595 Hz/' "$T/e/report.md" >"$T/e/r2" && mv "$T/e/r2" "$T/e/report.md"
python3 "$CHECK" "$T/e" >/dev/null 2>&1 && bad "summary_check passed a changed value" || ok "summary_check refuses a changed value"

[ "$fails" = 0 ] && echo "summary.sh: all passed" || { echo "summary.sh: $fails failed"; exit 1; }
