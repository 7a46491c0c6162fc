#!/bin/sh
# python.sh: the Python module (make python): its pytest suite (tests/python) against the
# build, the example problems/rate_sweep.py in text mode (and with a plot when matplotlib
# is there), the ten-line Python example of vibopt-python(3) printing what the README's
# C example prints, and one tour of the module under valgrind memcheck: no invalid access
# and no definite leak in libvibopt or the module.
# usage: sh tests/cli/python.sh ./vibopt   (from the repository root, after make python)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
PYTHON=${PYTHON:-$( [ -x /usr/bin/python3 ] && echo /usr/bin/python3 || echo python3)}
export PYTHONPATH="$PWD/build/python" OPENBLAS_NUM_THREADS=1 PYTHONDONTWRITEBYTECODE=1
if ! ls build/python/vibopt/_vibopt*.so >/dev/null 2>&1; then
    echo "  FAIL: build/python/vibopt has no extension (make python)"; exit 1
fi
"$PYTHON" -c 'import pytest, numpy' 2>/dev/null || {
    echo "  FAIL: $PYTHON lacks pytest or numpy (make deps: python3-pytest python3-numpy)"; exit 1; }

# make python alone gives an importable module: the extension's rule makes the SONAME
# links it loads (libvibopt.so.0, libvibopt-report.so.0), not only the link names
deps=$(${MAKE:-make} --no-print-directory -pn build/python/_vibopt.so 2>/dev/null |
       sed -n 's|^build/python/_vibopt.so: *||p' | head -n 1)
missing=
for l in libvibopt.so.0 libvibopt-report.so.0; do
    case " $deps " in *" $l "*) ;; *) missing="$missing $l" ;; esac
done
[ -n "$deps" ] && [ -z "$missing" ] && ok "make python makes the SONAME links the extension loads" ||
    bad "build/python/_vibopt.so does not depend on$missing: $deps"

# the test suite
if VIBOPT="$VIBOPT" "$PYTHON" -m pytest -q -p no:cacheprovider tests/python >"$T/pytest" 2>&1; then
    ok "pytest tests/python: $(tail -n 1 "$T/pytest")"
else
    bad "pytest tests/python"; cat "$T/pytest"
fi

# the example: a table of 11 steps of 3 modes, every frequency a number
if (cd "$T" && "$PYTHON" "$OLDPWD/problems/rate_sweep.py" --text) >"$T/sweep" 2>"$T/err"; then
    rows=$(grep -c '^ *[0-9.]* *[0-9.]* *[0-9.]*%' "$T/sweep")
    [ "$rows" = 11 ] && ok "rate_sweep.py --text: 11 rows" || { bad "rate_sweep.py rows: $rows"; cat "$T/sweep"; }
else
    bad "rate_sweep.py --text failed"; cat "$T/err"
fi
if "$PYTHON" -c 'import matplotlib' 2>/dev/null; then
    "$PYTHON" problems/rate_sweep.py --out "$T/sweep.png" >/dev/null 2>"$T/err" && [ -s "$T/sweep.png" ] &&
        ok "rate_sweep.py plots" || { bad "rate_sweep.py plot"; cat "$T/err"; }
else
    "$PYTHON" problems/rate_sweep.py >"$T/sweep2" 2>"$T/err" && grep -q 'matplotlib is not installed' "$T/sweep2" &&
        ok "rate_sweep.py without matplotlib: the table only" || { bad "rate_sweep.py without matplotlib"; cat "$T/err"; }
fi

# the README's C example and vibopt-python(3)'s modes.py print the same lines
awk '/^## The library in ten lines/ {s = 1} s && /^```c$/ {c = 1; next} c && /^```$/ {exit} c {print}' \
    README.md >"$T/modes.c"
sh tests/tools/man_example.sh src/cli/vibopt-python.3 modes.py >"$T/modes.py"
awk '/^## And in Python/ {s = 1} s && /^```python$/ {c = 1; next} c && /^```$/ {exit} c {print}' \
    README.md >"$T/readme.py"
cmp -s "$T/readme.py" "$T/modes.py" && ok "the README's Python example is vibopt-python(3)'s modes.py" ||
    { bad "the README's Python example differs from vibopt-python(3)'s modes.py"; diff "$T/readme.py" "$T/modes.py"; }
n=$(grep -c . "$T/modes.py")
[ "$n" -gt 0 ] && [ "$n" -le 10 ] && ok "modes.py: $n lines" || bad "modes.py has $n lines (ten at most)"
if ${CC:-cc} -std=c11 -Iinclude "$T/modes.c" -o "$T/modes" -L. -lvibopt -Wl,-rpath,"$PWD" 2>"$T/err"; then
    for f in problems/engine.problem problems/prism.problem tests/bad/bodies-not-list.problem tests/bad/bad-input.problem; do
        [ -f "$f" ] || continue
        "$T/modes" "$f" >"$T/c.out" 2>"$T/c.err"; rc=$?
        "$PYTHON" "$T/modes.py" "$f" >"$T/p.out" 2>"$T/p.err"; rp=$?
        if [ "$rc" = "$rp" ] && cmp -s "$T/c.out" "$T/p.out" && cmp -s "$T/c.err" "$T/p.err"; then
            ok "modes.py prints what the C example prints: $f (exit $rc)"
        else
            bad "modes.py and the C example differ on $f (exit $rc / $rp)"
            diff "$T/c.out" "$T/p.out"; diff "$T/c.err" "$T/p.err"
        fi
    done
else
    bad "the README's C example does not build"; cat "$T/err"
fi

# make install into a prefix: the package in the interpreter's site directory under it,
# importable from elsewhere, its extension loading the prefix's libvibopt.so
root=$PWD
if ${MAKE:-make} --no-print-directory -s install PREFIX="$T/prefix" >"$T/log" 2>&1; then
    site=$("$PYTHON" src/python/sitedir.py "$T/prefix")
    if (cd / && PYTHONPATH="$site" "$PYTHON" -c '
import sys, vibopt
assert vibopt.__file__.startswith(sys.argv[1]), vibopt.__file__
m = vibopt.load(sys.argv[2]).analyze().modes
libs = {l.split()[-1] for l in open("/proc/self/maps") if "libvibopt.so" in l}
assert libs == {sys.argv[3] + "/lib/libvibopt.so.0.1.0"}, libs
print(len(m.frequency_hz))' "$site" "$root/problems/engine.problem" "$T/prefix") >"$T/out" 2>"$T/err" &&
        [ "$(cat "$T/out")" = 6 ]; then
        ok "make install PREFIX=...: the module imports from $site and loads the prefix's libvibopt"
    else
        bad "the installed module"; cat "$T/out" "$T/err"
    fi
else
    bad "make install PREFIX=$T/prefix"; cat "$T/log"
fi

# memcheck: the records that name libvibopt or the module (Python's own are not ours)
if command -v valgrind >/dev/null; then
    PYTHONMALLOC=malloc valgrind -q --leak-check=full --show-leak-kinds=definite \
        --errors-for-leak-kinds=definite --suppressions=/usr/lib/valgrind/python3.supp \
        --num-callers=40 "$PYTHON" tests/python/memcheck.py problems/engine.problem \
        >"$T/vg" 2>&1
    awk '/^==[0-9]+== [^ ]/ { if (rec ~ /vibopt/) print rec; rec = "" } { rec = rec $0 "\n" }
         END { if (rec ~ /vibopt/) print rec }' "$T/vg" | grep -v '^==[0-9]*== *$' >"$T/ours"
    if grep -q '^memcheck.py: ok' "$T/vg" && ! grep -q 'lost\|Invalid\|uninitialised\|Mismatched' "$T/ours"; then
        ok "memcheck: the module and libvibopt clean (no invalid access, no definite leak)"
    else
        bad "memcheck of tests/python/memcheck.py"; head -80 "$T/ours"; grep 'memcheck.py' "$T/vg"
    fi
else
    bad "valgrind missing (make deps installs it)"
fi
[ "$fails" = 0 ] && echo "python.sh: all passed" || exit 1
