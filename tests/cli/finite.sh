#!/bin/sh
# finite.sh: finite inputs whose products overflow (issue 21, items 1, 3 and 4) never reach
# an output as nan or inf: each is refused at load (exit 1) or by the analysis or the check
# of every computed output before writing (exit 4), with a message naming the key, load
# case or analysis, and no results directory is written.
# usage: sh tests/cli/finite.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

prism() { # the handbook's prism, damped, with an engine block; $1: mount curve or ""
    cat <<YAML
vibopt: 1
name: prism
engine: {cylinders: 4, strokes: 4, crank_axis: x}
bodies:
  - {name: prism, mass: 1000 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 20, Izz: 30}}
mounts:
  - {name: m1, body: prism, position: [1, 2, 0], stiffness: [10000, 20000, 30000], damping: [100, 100, 100]$1}
  - {name: m2, body: prism, position: [1, -2, 0], stiffness: [10000, 20000, 30000], damping: [100, 100, 100]$1}
  - {name: m3, body: prism, position: [-1, 2, 0], stiffness: [10000, 20000, 30000], damping: [100, 100, 100]}
  - {name: m4, body: prism, position: [-1, -2, 0], stiffness: [10000, 20000, 30000], damping: [100, 100, 100]}
YAML
}
CURVE=", curves: {w: {snubber: {gap: [-0.01, 0.01], rate: 300000}}}"

# case NAME EXIT MESSAGE-TEXT: run $T/NAME.problem, expect the exit, the text, no results
case_() {
    name=$1; want=$2; text=$3
    "$VIBOPT" --analyze --no-plots "$T/$name.problem" --out "$T/out-$name" >"$T/console" 2>"$T/err"
    rc=$?
    if [ "$rc" != "$want" ]; then bad "$name: exit $rc, wanted $want: $(cat "$T/err")"; return; fi
    grep -qF "$text" "$T/err" || { bad "$name: message lacks '$text': $(cat "$T/err")"; return; }
    [ -e "$T/out-$name" ] && { bad "$name: wrote $T/out-$name"; return; }
    grep -Eiq '(^|[^A-Za-z0-9_])[-+]?(nan|inf)([^A-Za-z0-9_]|$)' "$T/console" && { bad "$name: nan/inf on the console"; return; }
    ok "$name: exit $rc, '$text', nothing written"
}

{ prism ""; printf 'harmonics:\n  - {name: h, body: prism, force: [0, 0, 100], range: [0.5 Hz, 1e308 Hz], points: 100}\n'; } >"$T/range-1e308.problem"
case_ range-1e308 1 "harmonics[0].range: up to 1e+308 Hz"
{ prism ""; printf 'harmonics:\n  - {name: h, body: prism, force: [0, 0, 100], order: 2, speed: [600 rpm, 1e308 Hz], points: 100}\n'; } >"$T/speed-1e308.problem"
case_ speed-1e308 1 "harmonics[0].speed: up to 1e+308 Hz"

{ prism "$CURVE"; printf 'loads:\n  - {name: push, body: prism, force: [0, 0, -1e160 N]}\noperating_point: push\n'; } >"$T/load-1e160.problem"
case_ load-1e160 4 "load case 'push': the response cannot be represented"

{ prism ""; printf 'gravity: [0, 0, -1e308]\nloads:\n  - {name: weight, gravity: true}\n'; } >"$T/gravity.problem"
case_ gravity 4 "load case 'weight': the load vector is not finite"
{ prism "$CURVE"; printf 'gravity: [0, 0, -1e308]\nloads:\n  - {name: weight, gravity: true}\n'; } >"$T/gravity-curved.problem"
case_ gravity-curved 4 "load case 'weight': the response cannot be represented"
{ prism ""; printf 'loads:\n  - {name: torque, body: prism, crank_torque: 1e308 N*m}\n'; } >"$T/load-torque.problem"
case_ load-torque 4 "load case 'torque': the response cannot be represented"
{ prism ""; printf 'harmonics:\n  - {name: idle, body: prism, force: [0, 0, 100], crank_torque: 1e308 N*m, range: [0.5 Hz, 15 Hz], points: 50}\n'; } >"$T/harmonic-torque.problem"
case_ harmonic-torque 4 "harmonic 'idle': prism.rx's amplitude or phase is not finite at 0.5 Hz (excitation: force, crank_torque)"

# a load just above 1.3e154 N is solved (its square overflowed once, and q = 0 was taken)
{ prism "$CURVE"; printf 'loads:\n  - {name: push, body: prism, force: [0, 0, -1.4e154 N]}\noperating_point: push\n'; } >"$T/load-1.4e154.problem"
"$VIBOPT" --analyze --no-plots "$T/load-1.4e154.problem" --out "$T/big" >"$T/console" 2>"$T/err"
rc=$?
if [ "$rc" = 0 ] && python3 - "$T/big/results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
s = json.dumps(r)
assert "NaN" not in s and "Infinity" not in s
PY
then
    grep -q "in 0 Newton steps" "$T/console" && bad "1.4e154 N: accepted at q = 0" || ok "1.4e154 N: solved (exit 0)"
else
    bad "1.4e154 N: exit $rc $(cat "$T/err")"
fi

[ "$fails" = 0 ] && echo "finite.sh: all passed" || { echo "finite.sh: $fails failed"; exit 1; }
