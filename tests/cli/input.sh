#!/bin/sh
# input.sh: command-level checks of how the reader meets odd input (issue 21, items 13-14):
# implausible values refused naming the key (exit 1, one line on stderr, nothing from LAPACK).
# usage: sh tests/cli/input.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

# a mass or inertia of 5e-324, ratio or loss_factor 1e308 (on a shock: "dgeev failed (info -6)"
# and XERBLA's lines on stderr before), a mount 1e300 mm out: exit 1 with
# FILE:LINE:COLUMN: key, the message alone on stderr (no XERBLA line), nothing written
for f in tests/bad/implausible-*.problem; do
    n=${f#tests/bad/implausible-}; n=${n%.problem}
    expect_rc 1 "$n: refused at load" "$VIBOPT" --analyze "$f" --out "$T/$n"
    want=$(sed -n '1s/^# expect: //p' "$f")
    if [ "$(wc -l <"$T/err")" -eq 1 ] && grep -qF "vibopt: $f:" "$T/err" && grep -qF "$want" "$T/err"; then
        ok "$n: one line naming $f:LINE:COLUMN and the key"
    else
        bad "$n: stderr is not the one message"; cat "$T/err"
    fi
    cat "$T/out" "$T/err" | grep -q "On entry to" && bad "$n: LAPACK's XERBLA printed" || ok "$n: nothing from LAPACK"
    [ ! -e "$T/$n" ] && ok "$n: nothing written" || bad "$n: a results directory was written"
done

# a UTF-8 byte order mark before the first key: accepted
expect_rc 0 "a file starting with a byte order mark: accepted" "$VIBOPT" --check tests/problems/bom.problem

# a shock step finer than t_end / 20000 is raised with a warning naming the key
cat >"$T/step.problem" <<'PROBLEM'
vibopt: 1
bodies:
  - {name: engine, mass: 250 kg, cog: [0, 0, 0], inertia: {Ixx: 45, Iyy: 80, Izz: 110}}
mounts:
  - {name: m1, body: engine, position: [0.2, 0.2, 0], stiffness: [1e5, 1e5, 2e5], damping: [100, 100, 100]}
  - {name: m2, body: engine, position: [0.2, -0.2, 0], stiffness: [1e5, 1e5, 2e5], damping: [100, 100, 100]}
  - {name: m3, body: engine, position: [-0.2, 0, 0], stiffness: [1e5, 1e5, 2e5], damping: [100, 100, 100]}
shocks:
  - {name: bump, pulse: half-sine, peak: 10 g, duration: 10 ms, direction: z, t_end: 1 s, step: 0.01 ms}
PROBLEM
expect_rc 0 "a step finer than t_end / 20000: run" "$VIBOPT" --analyze --no-plots "$T/step.problem" --out "$T/step"
grep -qF "$T/step.problem:9:6: shocks[0].step: 1e-05 s is finer than t_end / 20000 (t_end 1 s); the time history is written every 5e-05 s" "$T/err" \
    && ok "the raised step is a warning naming shocks[0].step" || { bad "no step warning"; cat "$T/err"; }
grep -qF "shocks[0].step: 1e-05 s is finer" "$T/step/results.json" && ok "the warning is in results.json" || bad "step warning in results.json"

# report.md shows the problem path and --out as written: every markdown-special character
# escaped (report.html escapes them as HTML)
d='a*b_[c]`<x>|&\y'
o='o*u_t[1]`<b>|&\z'
mkdir -p "$T/$d" && cp tests/problems/bom.problem "$T/$d/p1.problem"
vib=$(cd "$(dirname "$VIBOPT")" && pwd)/$(basename "$VIBOPT")
(cd "$T" && "$vib" --analyze --quiet "$d/p1.problem" --out "$o" >/dev/null 2>&1)
esc() { printf '%s' "$1" | sed 's/[][\\*_`<>|&]/\\&/g'; }
md="$T/$o/report.md"
if grep -qF "| problem file | $(esc "$d")/p1.problem |" "$md" && grep -qF -- "--out $(esc "$o") |" "$md"; then
    ok "report.md: the problem path and --out escaped"
else
    bad "report.md: path or --out not escaped"; grep -n "problem file\|command" "$md"
fi
grep -F -- "$o" "$md" >/dev/null && bad "report.md: --out copied raw somewhere" || ok "report.md: --out nowhere raw"

if [ "$fails" -ne 0 ]; then echo "input.sh: $fails failure(s)"; exit 1; fi
echo "input.sh: all passed"
