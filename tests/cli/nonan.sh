#!/bin/sh
# nonan.sh: no NaN or infinity reaches any output (issue "Honest results", item 1): every
# problem of problems/ and tests/problems/ is run (optimised where it has a design, with a
# small evaluation budget; --analyze otherwise) and every text file written (json, csv, md,
# html, svg, txt, whatever its name) and the console output are searched for nan/inf printed
# as a number.
# usage: sh tests/cli/nonan.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
case $VIBOPT in /*) ;; *) VIBOPT=$(pwd)/$VIBOPT ;; esac

# nan, -nan, inf, -inf, infinity as a token of its own (not inside 'dominant', 'infeasible')
NONNUM='(^|[^A-Za-z0-9_])[-+]?(nan|inf|infinity)([^A-Za-z0-9_]|$)'

# derived cases: a study whose problem has no harmonic (its transmissibility figure is absent)
mkdir -p "$T/derived"
awk '/^harmonics:/ { skip = 1; next } skip && /^[^ #]/ { skip = 0 } !skip' \
    tests/problems/study-engine.problem >"$T/derived/study-no-harmonic.problem"
# and a study of analysis-only variants (no design: section, so no objective and no sweep)
awk '/^design:/ { skip = 1; next } /^  pareto:/ { skip = 2; next }
     skip == 1 && /^[^ #]/ { skip = 0 } skip == 2 && /^  [^ ]/ { skip = 0 } !skip' \
    tests/problems/study-engine.problem >"$T/derived/study-analysis-only.problem"

n=0
nfiles=0
nrecords=0
for f in problems/*.problem tests/problems/*.problem "$T"/derived/*.problem; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    name=$(basename "$f" .problem)
    w="$T/in$n"
    mkdir -p "$w"
    # a copy beside the files it names (pulse tables), with a small optimiser budget
    cp "$(dirname "$f")"/*.csv "$w/" 2>/dev/null
    sed -e 's/^\( *max_evaluations:\).*/\1 40/' -e 's/^\( *starts:\).*/\1 1/' "$f" >"$w/$name.problem"
    mode=--analyze
    grep -q -e '^design:' -e '^study:' "$f" && mode=   # --analyze would skip a study
    (cd "$w" && "$VIBOPT" $mode "$name.problem" --out "$T/out$n" >"$T/console$n" 2>&1)
    rc=$?
    [ "$rc" -ge 128 ] && [ "$rc" != 130 ] && bad "$name: vibopt died (exit $rc)"
    hits=$(grep -Eil "$NONNUM" "$T/console$n" 2>/dev/null)
    # every text file written (grep -I skips binary ones), whatever its name: results.json,
    # the CSVs, reports, plots, a study's variant.txt records, the manifest
    [ -d "$T/out$n" ] && hits="$hits $(find "$T/out$n" -type f -exec grep -EIil "$NONNUM" {} +)"
    [ -d "$T/out$n" ] && nfiles=$((nfiles + $(find "$T/out$n" -type f | wc -l)))
    ls "$T/out$n"/study/variants/*/variant.txt >/dev/null 2>&1 && nrecords=$((nrecords + 1))
    hits=$(echo $hits)
    if [ -n "$hits" ]; then
        bad "$name ${mode:-optimised}: nan/inf in $(echo "$hits" | sed "s|$T/||g")"
        for h in $hits; do grep -Eio ".{0,60}$NONNUM.{0,20}" "$h" | head -3 | sed 's/^/      /'; done
    else
        ok "$name ${mode:-optimised} (exit $rc): no nan or inf in any output"
    fi
done

# the search must have seen what it is for: files, studies' variant.txt records among them
[ "$nfiles" -gt 100 ] && ok "$nfiles files searched" || bad "only $nfiles files written"
[ "$nrecords" -ge 2 ] && ok "variant.txt of $nrecords studies searched" ||
    bad "no study wrote its variant.txt records ($nrecords)"

[ "$fails" = 0 ] && echo "nonan.sh: all passed" || echo "nonan.sh: $fails failed"
[ "$fails" = 0 ]
