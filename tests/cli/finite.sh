#!/bin/sh
# finite.sh: finite inputs whose products overflow (issue 21, items 1, 3 and 4) never reach
# an output as nan or inf: each is refused at load by the plausibility limits (exit 1,
# naming the key); the check of every computed output before writing (exit 4) is
# test_finite.c's, on planted values, with a message naming the key, load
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
case_ range-1e308 1 "harmonics[0].range[1]: 1e+308 Hz is implausibly large"
{ prism ""; printf 'harmonics:\n  - {name: h, body: prism, force: [0, 0, 100], order: 2, speed: [600 rpm, 1e308 Hz], points: 100}\n'; } >"$T/speed-1e308.problem"
case_ speed-1e308 1 "harmonics[0].speed[1]: 1e+308 Hz is implausibly large"

{ prism "$CURVE"; printf 'loads:\n  - {name: push, body: prism, force: [0, 0, -1e160 N]}\noperating_point: push\n'; } >"$T/load-1e160.problem"
case_ load-1e160 1 "loads[0].force[2]: -1e+160 N is implausibly large"

{ prism ""; printf 'gravity: [0, 0, -1e308]\nloads:\n  - {name: weight, gravity: true}\n'; } >"$T/gravity.problem"
case_ gravity 1 "gravity[2]: -1e+308 m/s^2 is implausibly large"
{ prism "$CURVE"; printf 'gravity: [0, 0, -1e308]\nloads:\n  - {name: weight, gravity: true}\n'; } >"$T/gravity-curved.problem"
case_ gravity-curved 1 "gravity[2]: -1e+308 m/s^2 is implausibly large"
{ prism ""; printf 'loads:\n  - {name: torque, body: prism, crank_torque: 1e308 N*m}\n'; } >"$T/load-torque.problem"
case_ load-torque 1 "loads[0].crank_torque: 1e+308 N*m is implausibly large"
{ prism ""; printf 'harmonics:\n  - {name: idle, body: prism, force: [0, 0, 100], crank_torque: 1e308 N*m, range: [0.5 Hz, 15 Hz], points: 50}\n'; } >"$T/harmonic-torque.problem"
case_ harmonic-torque 1 "harmonics[0].crank_torque: 1e+308 N*m is implausibly large"

# a load just above 1.3e154 N: refused at load by the plausibility limits; the Newton
# norms that once overflowed there are tested in test_newton.c
{ prism "$CURVE"; printf 'loads:\n  - {name: push, body: prism, force: [0, 0, -1.4e154 N]}\noperating_point: push\n'; } >"$T/load-1.4e154.problem"
case_ load-1.4e154 1 "loads[0].force[2]: -1.4e+154 N is implausibly large"

[ "$fails" = 0 ] && echo "finite.sh: all passed" || { echo "finite.sh: $fails failed"; exit 1; }
