#!/bin/sh
# schema.sh: every example's and every test problem's results.json is valid against the JSON
# Schema src/cli/vibopt-results.schema.json (vibopt-results(5)), and the schema refuses a
# planted wrong type, an unknown key and a missing key. Every example runs in full (optimised,
# robust, study with its variants) except engine-study.problem, whose 50 s study is left to
# its own tests: it runs with --analyze here. Needs python3-jsonschema (make deps).
# usage: sh tests/cli/schema.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
SCHEMA=src/cli/vibopt-results.schema.json
python3 -c 'import jsonschema' 2>/dev/null || {
    echo "  FAIL: python3-jsonschema is not installed (make deps installs it)"; exit 1; }

for f in problems/*.problem tests/problems/*.problem tests/problems/*.json; do
    n=$(basename "$f"); n=${n%.*}
    case $n in engine-study) a=--analyze ;; *) a= ;; esac
    # shellcheck disable=SC2086
    "$VIBOPT" $a --quiet --no-plots --jobs 2 "$f" --out "$T/$n" >/dev/null 2>"$T/$n.err"
    rc=$?
    case $rc in
        0|3) [ -f "$T/$n/results.json" ] || bad "$f: exit $rc but no results.json" ;;
        1|4) [ -e "$T/$n" ] && bad "$f: exit $rc but wrote $T/$n" ;; # bad input, numerical failure
        *) bad "$f: exit $rc"; cat "$T/$n.err" ;;
    esac
done
find "$T" -name results.json | sort >"$T/list"
count=$(wc -l <"$T/list")
[ "$count" -ge 14 ] || bad "only $count results.json written"
# the kinds of run whose keys the schema must know: optimised, robust, a study's variants
grep -q '/engine/results.json' "$T/list" && grep -q '"optimization"' "$T/engine/results.json" ||
    bad "engine.problem was not optimised"
grep -q '"robustness"' "$T/engine-robust/results.json" || bad "engine-robust has no robustness"
grep -q '/study/variants/' "$T/list" || bad "no study variant written"

# shellcheck disable=SC2046
if python3 tests/tools/schema_check.py "$SCHEMA" $(cat "$T/list") >"$T/out" 2>&1; then
    ok "$count results.json valid against $SCHEMA"
else
    bad "results.json not valid against the schema:"; cat "$T/out"
fi
if python3 tests/tools/schema_check.py --planted "$SCHEMA" "$T/engine/results.json" >"$T/out" 2>&1; then
    ok "the schema refuses planted wrong types, an unknown key, a missing key"
else
    bad "planted errors:"; cat "$T/out"
fi

[ "$fails" = 0 ] && echo "schema.sh: all passed" || { echo "schema.sh: $fails failed"; exit 1; }
