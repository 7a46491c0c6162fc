#!/bin/sh
# honest.sh: command-level checks that no output is silently wrong (issue "Honest results").
# usage: sh tests/cli/honest.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "  ok: $1"; }
bad() { echo "  FAIL: $1"; fails=$((fails + 1)); }
expect_rc() { # expected-status description command...
    want=$1; what=$2; shift 2
    "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" = "$want" ]; then ok "$what (exit $got)"; else bad "$what: exit $got, wanted $want"; cat "$T/err"; fi
}

# a body on one mount: the static solve is a numerical failure naming the free DOFs,
# and nothing is written
expect_rc 4 "single mount: static solve refused" \
    "$VIBOPT" --analyze tests/problems/single-mount.problem --out "$T/single"
grep -q "unrestrained DOFs.*pt\.r" "$T/err" && ok "the free DOFs are named" || bad "free DOFs named"
[ ! -e "$T/single" ] && ok "nothing written" || bad "a results directory was written"

# the BLAS environment changes no result: same file and seed, byte-identical outputs
for n in 1 2; do
    OPENBLAS_NUM_THREADS=$n "$VIBOPT" --quiet --no-plots problems/engine.problem \
        --out "$T/blas$n" >/dev/null 2>&1
done
if cmp -s "$T/blas1/results.json" "$T/blas2/results.json"; then
    ok "results.json identical for OPENBLAS_NUM_THREADS=1 and 2"
else
    bad "results.json differs between OPENBLAS_NUM_THREADS=1 and 2"
fi

if [ "$fails" -ne 0 ]; then echo "honest.sh: $fails failure(s)"; exit 1; fi
echo "honest.sh: all passed"
