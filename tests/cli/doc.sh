#!/bin/sh
# doc.sh: the reference pages hold what they promise.
# - vibopt-problem(5): every key of every key table of the reader (src/model/*.c) in the
#   page's section for it, and every key the examples use (tests/tools/doc_keys.py); a key
#   taken out of the page, a key added to a reader table and a new table each fail it;
# - every example of the page is YAML, and its complete example (EXAMPLES) validates and
#   analyses;
# - the README's first problem optimises to what the README says;
# - vibopt-results(5): every key of the results schema and every column of mounts.csv,
#   study.csv and pareto.csv (tests/tools/doc_results.py); a key taken out fails it;
# - libvibopt(3): every public function of include/vibopt/*.h (tests/tools/api_names.py);
# - vibopt-internals(7): its map lists every file of include/ and src/ with its first
#   comment (tests/tools/srcmap.sh; the Makefile builds the page with it).
# usage: sh tests/cli/doc.sh ./vibopt   (from the repository root, after make)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
P5=src/cli/vibopt-problem.5
R5=src/cli/vibopt-results.5
SCHEMA=src/cli/vibopt-results.schema.json
python3 -c 'import yaml' 2>/dev/null || { echo "  FAIL: python3-yaml is needed"; exit 1; }

# vibopt-problem(5) against the reader and the examples
if python3 tests/tools/doc_keys.py "$P5" src/model problems/*.problem tests/problems/*.problem >"$T/out"; then
    cat "$T/out"
else
    cat "$T/out"; bad "vibopt-problem(5) lacks keys"
fi
# ... and the check can fail: a key taken out of the page
sed 's/peak_loss_angle/peak_loss_angel/g' "$P5" >"$T/p.5"
python3 tests/tools/doc_keys.py "$T/p.5" src/model problems/*.problem >"$T/out" &&
    bad "a page without peak_loss_angle passes"
grep -q "key 'peak_loss_angle'" "$T/out" && ok "a key missing from the page fails" ||
    bad "the missing key is not named: $(cat "$T/out")"
# a key added to a reader table, and a new key table
mkdir -p "$T/model"
cp src/model/*.c "$T/model/"
sed 's/\(static const char \*const mount_keys\[\] = {\)/\1"frobnicate", /' src/model/parse.c >"$T/model/parse.c"
grep -q frobnicate "$T/model/parse.c" || bad "could not plant a key in parse.c's mount_keys"
python3 tests/tools/doc_keys.py "$P5" "$T/model" >"$T/out" && bad "a new mount key passes"
grep -q "key 'frobnicate'" "$T/out" && ok "a key the reader accepts but the page lacks fails" ||
    bad "the new key is not named: $(cat "$T/out")"
cp src/model/parse.c "$T/model/parse.c"
printf 'static const char *const widget_keys[] = {"spin", NULL};\n' >"$T/model/parse_widget.c"
python3 tests/tools/doc_keys.py "$P5" "$T/model" >"$T/out" && bad "a new key table passes"
grep -q "parse_widget.c:widget_keys" "$T/out" && ok "a key table without a section fails" ||
    bad "the new table is not named: $(cat "$T/out")"

# every example of the page is YAML (a broken one fails)
python3 tests/tools/man_yaml.py "$P5" UNITS >"$T/out" && cat "$T/out" || { cat "$T/out"; bad "vibopt-problem(5) examples"; }
sed 's/^    dynamic: {ratio: 1.3, loss_factor: 0.1}$/    dynamic: {ratio: [1.3, loss_factor: 0.1}/' "$P5" >"$T/y.5"
python3 tests/tools/man_yaml.py "$T/y.5" UNITS >/dev/null && bad "a broken example passes man_yaml.py"

# the page's complete example
sh tests/tools/man_example.sh "$P5" small.problem >"$T/small.problem"
[ -s "$T/small.problem" ] || bad "vibopt-problem(5) has no example small.problem"
expect_rc 0 "vibopt-problem(5)'s example validates" "$VIBOPT" --check "$T/small.problem"
expect_rc 0 "vibopt-problem(5)'s example analyses" "$VIBOPT" --analyze --quiet --no-plots \
    "$T/small.problem" --out "$T/small"

# the README's first problem does what the README says of it (the four yaml blocks, joined)
python3 - "$T" <<'PY' || bad "the README's first problem could not be extracted"
import re, sys
s = open("README.md").read()
open(sys.argv[1] + "/first.problem", "w").write("".join(re.findall(r"```yaml\n(.*?)```", s, re.S)))
PY
expect_rc 0 "the README's first problem optimises" "$VIBOPT" --quiet --no-plots --jobs 2 \
    "$T/first.problem" --out "$T/first"
python3 - "$T/first/results.json" <<'PY' && ok "its optimum is the README's (y +-140 mm, 0.9 of the rate, idle force 0.78)" ||
import json, sys
r = json.load(open(sys.argv[1]))
o = r["optimization"]
v = {x["name"]: x["final"] for x in o["variables"]}
assert r["feasible"] and o["feasible"]
assert 0.135 < v["front-y"] < 0.145, v
assert 0.85 < v["front-k"] < 0.95, v
assert 0.73 < o["terms"]["isolation"] < 0.83, o["terms"]
assert abs(r["modes"][0]["frequency_hz"] - 5) < 0.05, r["modes"][0]
PY
    bad "the README's first problem no longer ends where the README says"

# vibopt-results(5) against the schema and the CSV headers of an optimised study
expect_rc 0 "a small study runs" "$VIBOPT" --quiet --no-plots --jobs 2 \
    tests/problems/study-engine.problem --out "$T/study"
if python3 tests/tools/doc_results.py "$R5" "$SCHEMA" "$T/study" >"$T/out"; then
    cat "$T/out"
else
    cat "$T/out"; bad "vibopt-results(5) lacks fields"
fi
sed 's/torque_decoupling/torque_coupling/g' "$R5" >"$T/r.5"
python3 tests/tools/doc_results.py "$T/r.5" "$SCHEMA" "$T/study" >"$T/out" &&
    bad "a page without torque_decoupling passes"
grep -q "'torque_decoupling'" "$T/out" && ok "a results.json key missing from the page fails" ||
    bad "the missing field is not named: $(cat "$T/out")"

# libvibopt(3): every public function of include/ is in the page
if python3 tests/tools/api_names.py include src/cli/libvibopt.3 >"$T/out"; then
    cat "$T/out"
else
    cat "$T/out"; bad "libvibopt(3) lacks public functions"
fi
sed 's/vibopt_shock_response/vibopt_shock_reply/g' src/cli/libvibopt.3 >"$T/l.3"
python3 tests/tools/api_names.py include "$T/l.3" >"$T/out" && bad "a page without vibopt_shock_response passes"
grep -q "vibopt_shock_response" "$T/out" && ok "a public function missing from libvibopt(3) fails" ||
    bad "the missing function is not named: $(cat "$T/out")"

# vibopt-internals(7): the map has every file, each with its first comment
if sh tests/tools/srcmap.sh >"$T/map"; then
    ok "every file of include/ and src/ opens with a comment"
else
    bad "files without their first comment:"; grep -B1 'no description' "$T/map"
fi
files=$(ls include/*.h include/vibopt/*.h 2>/dev/null; find src -name '*.c' -o -name '*.h')
n=0
for f in $files; do
    n=$((n + 1))
    grep -qx ".I $(printf '%s' "$f" | sed 's/-/\\\\-/g')" build/man/vibopt-internals.7 ||
        bad "vibopt-internals(7) lacks $f (make man rebuilds it)"
done
[ "$n" -gt 100 ] && ok "vibopt-internals(7) maps all $n files" || bad "only $n files found"
printf '/* nothing here */\n' >"$T/x.c"
printf 'int x;\n' >"$T/y.c"
mkdir -p "$T/root/src/z" && mv "$T/x.c" "$T/y.c" "$T/root/src/z/"
sh tests/tools/srcmap.sh "$T/root" >"$T/map2" && bad "a file without a first comment passes srcmap.sh"
grep -q 'nothing here' "$T/map2" || bad "srcmap.sh does not take the first comment"

[ "$fails" = 0 ] && echo "doc.sh: all passed" || { echo "doc.sh: $fails failed"; exit 1; }
