#!/bin/sh
# valgrind.sh: every example problem through the command under valgrind memcheck:
# no errors, no definite or indirect leaks.
VIBOPT=${1:-./vibopt}
command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind missing (make deps installs it)"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
export OPENBLAS_NUM_THREADS=1
fails=0
for f in problems/*.problem; do
    n=$(basename "$f" .problem)
    # --analyze keeps memcheck's 30x slowdown affordable; the optimiser runs under ASan
    valgrind -q --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite,indirect \
        "$VIBOPT" --analyze --quiet --no-plots "$f" --out "$T/$n" >"$T/log" 2>&1
    rc=$?
    if [ "$rc" = 0 ]; then echo "  ok: memcheck clean: $f"; else
        echo "  FAIL: memcheck $f (exit $rc)"; cat "$T/log"; fails=$((fails + 1)); fi
done
# one run with plots (their font caches suppressed) and the full optimisation of the demo
valgrind -q --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite,indirect \
    --suppressions=tests/cli/valgrind.supp "$VIBOPT" --quiet problems/engine.problem \
    --out "$T/engine-full" >"$T/log" 2>&1
rc=$?
if [ "$rc" = 0 ]; then echo "  ok: memcheck clean: optimisation and report of engine.problem"; else
    echo "  FAIL: memcheck of the full engine run (exit $rc)"; cat "$T/log"; fails=$((fails + 1)); fi
valgrind -q --error-exitcode=9 --leak-check=full "$VIBOPT" --check tests/bad/*.problem >/dev/null 2>"$T/log"
[ $? = 1 ] && echo "  ok: memcheck clean on bad inputs" || { echo "  FAIL: memcheck on bad inputs"; cat "$T/log"; fails=$((fails + 1)); }
[ "$fails" = 0 ] && echo "valgrind.sh: all passed" || exit 1
