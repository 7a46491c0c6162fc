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

# every mode validates the whole file: --analyze refuses what --check refuses
expect_rc 1 "--check refuses an unknown algorithm" "$VIBOPT" --check tests/problems/opt-bad-algorithm.problem
expect_rc 1 "--analyze refuses it too" "$VIBOPT" --analyze tests/problems/opt-bad-algorithm.problem --out "$T/badalg"
grep -q "opt-bad-algorithm.problem:25:5: design.optimizer.algorithm: unknown algorithm" "$T/err" \
    && ok "--analyze names FILE:LINE:COLUMN and the key" || bad "--analyze message"
[ ! -e "$T/badalg" ] && ok "--analyze wrote nothing" || bad "--analyze wrote output"

# plausibility warnings: each classic slip is named, the file stays valid
expect_rc 0 "a file of slips is still valid" "$VIBOPT" --check tests/problems/slips.problem
for w in "bodies\[0\].mass: 0.192 kg is very light" "bodies\[0\].inertia: a radius of gyration" \
         "mounts\[0\].position: .* m from the COG" "mounts\[0\].stiffness: rates of at most 220 N/m" \
         "engine.idle: up to 850 Hz" "harmonics\[0\].range: up to 6000 Hz" "gravity: points up"; do
    grep -q "warning: tests/problems/slips.problem:[0-9]*:[0-9]*: $w" "$T/err" && ok "warns: $w" \
        || bad "no warning: $w"
done
expect_rc 0 "the engine example gives no plausibility warning" "$VIBOPT" --check problems/engine.problem
grep -q "warning" "$T/err" && bad "engine.problem warned: $(cat "$T/err")" || ok "engine.problem: no warning"

# moments as written on drawings, and a percent for a dimensionless number
cat > "$T/units.problem" <<'YAML'
vibopt: 1
units: {length: mm, stiffness: N/mm}
bodies: [{name: b, mass: 120, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}]
mounts:
  - {name: m1, position: [200, 150, 0], stiffness: [100, 100, 200], loss_factor: 12%}
  - {name: m2, position: [-200, 150, 0], stiffness: [100, 100, 200]}
  - {name: m3, position: [0, -150, 50], stiffness: [100, 100, 200]}
loads:
  - {name: a, body: b, moment: [0, 320 Nm, 0]}
  - {name: b, body: b, moment: [0, 320 N.m, 0]}
  - {name: c, body: b, moment: [0, 0.32 kNm, 0]}
YAML
expect_rc 0 "Nm, N.m, kNm and 12% are accepted" "$VIBOPT" --analyze --quiet --no-plots "$T/units.problem" --out "$T/units"
python3 - "$T/units/results.json" <<'PY' && ok "the three moments are the same load" || bad "Nm/N.m/kNm differ"
import json, sys
s = json.load(open(sys.argv[1]))["static"]
r = [c["bodies"][0]["rotation"][1] for c in s]
assert r[0] != 0 and abs(r[1] - r[0]) < 1e-15 and abs(r[2] - r[0]) < 1e-15, r
PY

# the torque roll axis in every analysis with an engine block (contract 7.3): the optimised
# engine example reports it for both designs, the FWD pendulum example in an analysis
python3 - "$T/blas1/results.json" <<'PY' && ok "engine.problem: \"tra\" for the optimised and the initial design" || bad "engine.problem: no \"tra\""
import json, sys
r = json.load(open(sys.argv[1]))
for t in (r["tra"], r["initial"]["tra"]):
    assert set(t) >= {"direction", "angle_to_crank", "roll_mode", "torque_decoupling",
                      "roll_mode_angle", "axis_offset"}, t
PY
expect_rc 0 "the FWD pendulum example is valid" "$VIBOPT" --check problems/fwd-pendulum.problem
grep -q "warning" "$T/err" && bad "fwd-pendulum.problem warned: $(cat "$T/err")" || ok "fwd-pendulum.problem: no warning"
expect_rc 0 "the FWD pendulum example analyses" "$VIBOPT" --analyze --quiet --no-plots problems/fwd-pendulum.problem --out "$T/fwd"
python3 - "$T/fwd/results.json" <<'PY' && ok "fwd-pendulum: \"tra\" with a unit direction and torque_decoupling in (0, 1]" || bad "fwd-pendulum: \"tra\""
import json, math, sys
t = json.load(open(sys.argv[1]))["tra"]
d = t["direction"]
assert abs(math.sqrt(sum(x * x for x in d)) - 1) < 1e-9, d
assert d[1] > 0 and 0 < t["torque_decoupling"] <= 1, t   # crank along y: signed towards +y
assert 1 <= t["roll_mode"] <= 6 and t["axis_offset"] >= 0 and 0 <= t["roll_mode_angle"] <= math.pi / 2, t
PY
python3 - "$T/fwd/results.json" "$T/fwd/report.md" <<'PY' && ok "fwd-pendulum: the report's TRA table in mm and deg as in results.json" || bad "fwd-pendulum: report TRA table"
import json, math, sys
t = json.load(open(sys.argv[1]))["tra"]
md = open(sys.argv[2]).read()
row = next(l for l in md.split("\n")[md.split("\n").index("## Torque roll axis"):] if l.startswith("| design |") and "[" in l)
cells = [c.strip() for c in row.strip("|").split("|")]
assert cells[3] == "%d (%.2f Hz)" % (t["roll_mode"], t["roll_mode_frequency_hz"]), cells
assert cells[5] == "%.2f" % math.degrees(t["roll_mode_angle"]), cells
assert cells[6] == "%.3g" % (1e3 * t["axis_offset"]), cells
PY

if [ "$fails" -ne 0 ]; then echo "honest.sh: $fails failure(s)"; exit 1; fi
echo "honest.sh: all passed"
