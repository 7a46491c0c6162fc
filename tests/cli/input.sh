#!/bin/sh
# input.sh: command-level checks of how the reader meets odd input (issue 21, items 13-14):
# implausible values refused naming the key (exit 1, one line on stderr, nothing from LAPACK).
# usage: sh tests/cli/input.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

# a mass or inertia of 5e-324, ratio or loss_factor 1e308, a mount 1e300 mm out: exit 1 with
# FILE:LINE:COLUMN: key, the message alone on stderr (no XERBLA line), nothing written
for n in mass inertia ratio loss-factor position; do
    f=tests/bad/implausible-$n.problem
    expect_rc 1 "$n: refused at load" "$VIBOPT" --analyze "$f" --out "$T/$n"
    want=$(sed -n '1s/^# expect: //p' "$f")
    if [ "$(wc -l <"$T/err")" -eq 1 ] && grep -qF "vibopt: $f:" "$T/err" && grep -qF "$want" "$T/err"; then
        ok "$n: one line naming $f:LINE:COLUMN and the key"
    else
        bad "$n: stderr is not the one message"; cat "$T/err"
    fi
    [ ! -e "$T/$n" ] && ok "$n: nothing written" || bad "$n: a results directory was written"
done

if [ "$fails" -ne 0 ]; then echo "input.sh: $fails failure(s)"; exit 1; fi
echo "input.sh: all passed"
