#!/bin/sh
# opstates.sh: an operating point per analysis (contract 11.1). Each shock, harmonic and the
# modes named at their own operating point give, to 1e-12 (and their CSVs and console blocks
# byte for byte), what a file naming only that state as its top-level operating_point gives;
# `none` gives what a file without operating_point gives; the objective's modal terms follow
# modes.operating_point; results.json, the console and the report name each analysis' state;
# the objective, its constraints and an optimisation evaluate each shock and sweep at its own
# state; a drive event names its own operating point beside its start; unknown names are
# refused at FILE:LINE:COLUMN with nothing written.
# usage: sh tests/cli/opstates.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
VIBOPT=$(cd "$(dirname "$VIBOPT")" && pwd)/$(basename "$VIBOPT")   # the runs below cd to $T

# a block on four curved mounts (tables on w, snubbers on u), one with dynamic rates, so
# that the two load cases' tangent rates, the frequency-consistent modes and the shocks'
# start all differ from state to state
cat >"$T/base.yaml" <<'EOF'
vibopt: 1
name: NAME
units: {length: mm, stiffness: N/mm, damping: N*s/mm}
bodies:
  - name: block
    mass: 96.5 kg
    cog: [12, -8, 40]
    inertia: {Ixx: 3.1, Iyy: 4.2, Izz: 3.7, Ixy: 0.11, Ixz: -0.2, Iyz: 0.07}
mounts:
  - name: fl
    body: block
    position: [210, 180, -20]
    stiffness: [90, 80, 170]
    curves:
      w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]
      u: {snubber: {gap: [-3, 3], rate: 700}}
    damping: [0.1, 0.1, 0.3]
    dynamic: {ratio: 1.3, loss_factor: 0.12}
  - name: fr
    body: block
    position: [210, -180, -20]
    stiffness: [90, 80, 170]
    curves:
      w: [[-9, -2600], [-2, -360], [0, 0], [5, 800], [9, 2100]]
    damping: [0.1, 0.1, 0.3]
  - name: rl
    body: block
    position: [-230, 170, -10]
    stiffness: [110, 70, 150]
    curves:
      w: [[-10, -2300], [-6, -900], [0, 0], [6, 900], [10, 1900]]
      u: {snubber: {gap: [-4, 2.5], rate: 900}}
    damping: [0.1, 0.1, 0.3]
  - name: rr
    body: block
    position: [-230, -170, -10]
    stiffness: [110, 70, 150]
    damping: [0.1, 0.1, 0.3]
loads:
  - name: weight
    gravity: true
  - name: push
    gravity: true
    body: block
    force: [1500 N, 0, -1400 N]
    moment: [0, 35 N*m, 0]
EOF

# mk NAME TOP MODES BUMP KICK JOLT SHAKE ROCK SWAY: a problem with the top-level
# operating_point TOP, modes: {operating_point: MODES} and each analysis' own ("-": the key
# is not written)
item() { printf '  - %s\n' "$1"; [ "$2" = - ] || printf '    operating_point: %s\n' "$2"; }
mk() {
    f="$T/$1.problem"
    sed "s/NAME/$1/" "$T/base.yaml" >"$f"
    [ "$2" = - ] || printf 'operating_point: %s\n' "$2" >>"$f"
    [ "$3" = - ] || printf 'modes: {operating_point: %s}\n' "$3" >>"$f"
    {
        echo "shocks:"
        item "name: bump
    pulse: half-sine
    peak: 6 g
    duration: 11 ms
    direction: z" "$4"
        item "name: kick
    pulse: half-sine
    peak: 3 g
    duration: 20 ms
    direction: [0.8, 0, -0.6]
    t_end: 0.6 s" "$5"
        item "name: jolt
    pulse: rectangular
    peak: 2 g
    duration: 8 ms
    direction: y
    input: force
    t_end: 0.5 s" "$6"
        echo "harmonics:"
        item "name: shake
    body: block
    unbalance: 0.012 kg*m
    direction: z
    range: [2 Hz, 40 Hz]
    points: 120" "$7"
        item "name: rock
    body: block
    moment: [0, 12 N*m, 0]
    range: [2 Hz, 40 Hz]
    points: 90" "$8"
        item "name: sway
    body: block
    force: [0, 30 N, 0]
    range: [3 Hz, 30 Hz]
    points: 250" "$9"
    } >>"$f"
}
run() { "$VIBOPT" --quiet --no-plots "$@"; }

mk multi weight push - push none push none -     # modes at push, the top level weight
mk multi2 push weight weight - weight none - weight
mk onlyW weight - - - - - - -
mk onlyP push - - - - - - -
mk onlyN - - - - - - - -
# (run from $T: the report names the file as given)
for n in multi multi2 onlyW onlyP onlyN; do
    (cd "$T" && "$VIBOPT" --analyze --no-plots "$n.problem" --out "$n" >"con-$n.txt" 2>"err-$n.txt") \
        && ok "$n analyses" || bad "$n: $(cat "$T/err-$n.txt")"
done

# same ANALYSIS (modes, center_of_stiffness, shock NAME, harmonic NAME) in two results
python3 - "$T" <<'PY' && ok "each analysis equals the one of a file naming only its state (to 1e-12), results.json names the state" \
    || bad "per-analysis operating points against single-state files"
import json, sys
T = sys.argv[1]
R = {n: json.load(open(f"{T}/{n}/results.json"))
     for n in ("multi", "multi2", "onlyW", "onlyP", "onlyN")}
def diff(a, b, path):
    if isinstance(a, dict):
        if set(a) != set(b):
            return [f"{path}: keys {sorted(set(a) ^ set(b))}"]
        return sum((diff(a[k], b[k], f"{path}.{k}") for k in a), [])
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} vs {len(b)} entries"]
        return sum((diff(x, y, f"{path}[{i}]") for i, (x, y) in enumerate(zip(a, b))), [])
    if isinstance(a, float) and isinstance(b, (int, float)):
        return [] if abs(a - b) <= 1e-12 * max(abs(a), abs(b)) else [f"{path}: {a!r} vs {b!r}"]
    return [] if a == b else [f"{path}: {a!r} vs {b!r}"]
def entry(r, kind, name):
    e = dict([x for x in r[kind] if x["name"] == name][0])
    return e
checks = [  # (file, kind, name, single-state file, state)
    ("multi", "modes", None, "onlyP", "push"), ("multi", "center_of_stiffness", None, "onlyP", "push"),
    ("multi", "shock", "bump", "onlyW", "weight"), ("multi", "shock", "kick", "onlyP", "push"),
    ("multi", "shock", "jolt", "onlyN", None), ("multi", "harmonic", "shake", "onlyP", "push"),
    ("multi", "harmonic", "rock", "onlyN", None), ("multi", "harmonic", "sway", "onlyW", "weight"),
    ("multi2", "modes", None, "onlyW", "weight"), ("multi2", "center_of_stiffness", None, "onlyW", "weight"),
    ("multi2", "shock", "bump", "onlyW", "weight"), ("multi2", "shock", "kick", "onlyP", "push"),
    ("multi2", "shock", "jolt", "onlyW", "weight"), ("multi2", "harmonic", "shake", "onlyN", None),
    ("multi2", "harmonic", "rock", "onlyP", "push"), ("multi2", "harmonic", "sway", "onlyW", "weight"),
]
bad = 0
for f, kind, name, single, state in checks:
    if name is None:
        a, b = R[f][kind], R[single][kind]
        rec = R[f]["modes_operating_point"]
    else:
        a, b = entry(R[f], kind, name), entry(R[single], kind, name)
        rec = a.pop("operating_point")
        b.pop("operating_point")
    errs = diff(a, b, f"{f}.{kind}.{name}")
    if rec != state:
        errs.append(f"{f}.{kind}.{name}: results.json records {rec!r}, ran at {state!r}")
    if errs:
        bad = 1
        print("\n".join(errs[:5]))
# the single-state files themselves differ (else the comparisons prove nothing)
for kind, name in (("shock", "kick"), ("harmonic", "shake")):
    if not diff(entry(R["onlyW"], kind, name), entry(R["onlyP"], kind, name), "") or \
       not diff(entry(R["onlyW"], kind, name), entry(R["onlyN"], kind, name), ""):
        bad = 1
        print(f"{kind} {name}: the states give the same result: no test")
if not diff(R["onlyW"]["modes"], R["onlyP"]["modes"], ""):
    bad = 1
    print("modes: weight and push give the same modes: no test")
sys.exit(bad)
PY

# the time histories and sweeps, byte for byte; the console blocks too
for x in multi:shock-bump:onlyW multi:shock-kick:onlyP multi:shock-jolt:onlyN \
         multi:harmonic-shake:onlyP multi:harmonic-rock:onlyN multi:harmonic-sway:onlyW \
         multi2:shock-jolt:onlyW multi2:harmonic-shake:onlyN multi2:harmonic-rock:onlyP; do
    f=${x%%:*}; r=${x#*:}; c=${r%%:*}; o=${r##*:}
    cmp -s "$T/$f/$c.csv" "$T/$o/$c.csv" && ok "$f: $c.csv as $o's" || bad "$f: $c.csv differs from $o's"
done
block() { awk -v k="^$2 " '$0 ~ k {p = 1} p && /^$/ {exit} p' "$T/con-$1.txt"; }
for x in "multi:shock kick:onlyP" "multi:shock jolt:onlyN" "multi:harmonic shake:onlyP" \
         "multi:harmonic rock:onlyN" "multi2:shock bump:onlyW"; do
    f=${x%%:*}; r=${x#*:}; a=${r%%:*}; o=${r##*:}
    [ -n "$(block "$f" "$a")" ] && [ "$(block "$f" "$a")" = "$(block "$o" "$a")" ] \
        && ok "$f: console '$a' as $o's" || bad "$f: console '$a' differs from $o's"
done

# console and report say which state each analysis used; a file of one state keeps its line
grep -q "^  shock kick: push$" "$T/con-multi.txt" && grep -q "^  harmonic rock: none$" "$T/con-multi.txt" \
    && grep -q "^  modes, centres of stiffness, TRA: push$" "$T/con-multi.txt" \
    && ok "console: one line per analysis naming its state" || bad "console state lines"
grep -q "| shock jolt | none |" "$T/multi/report.md" && grep -q "| harmonic shake | push |" "$T/multi/report.md" \
    && ok "report: the analyses' states" || bad "report state table"
grep -q "^Operating point: load case weight" "$T/con-onlyW.txt" && ! grep -q "Operating points of" "$T/con-onlyW.txt" \
    && ok "a file of one state prints its one line" || bad "one-state console line"

# the objective's modal terms at modes.operating_point: the optimisation of a file with the
# modes at push (top level weight) is the one of a file whose top level is push
des='design:
  variables:
    - {name: rear-k, mounts: [rr], param: stiffness.scale, min: 0.7, max: 1.4}
  objective: {decoupling: {weight: 1}, frequency_placement: {weight: 1}, tra_alignment: {weight: 0.5}}
  constraints:
    frequency: {min: 6 Hz}
  optimizer: {max_evaluations: 12, seed: 3}
engine: {body: block, crank_axis: y, cylinders: 4, strokes: 4, idle: [750 rpm, 850 rpm], orders: [firing]}'
mk optM weight push - - - - - -
mk optP push - - - - - - -
for n in optM optP; do
    printf '%s\n' "$des" >>"$T/$n.problem"
    (cd "$T" && "$VIBOPT" --quiet --no-plots "$n.problem" --out "$n" >/dev/null 2>"err-$n.txt"); rc=$?
    [ $rc = 0 ] || [ $rc = 3 ] && ok "$n optimises (exit $rc)" || bad "$n: exit $rc: $(cat "$T/err-$n.txt")"
done
python3 - "$T/optM/results.json" "$T/optP/results.json" <<'PY' \
    && ok "objective, terms and optimised variables at modes.operating_point as at the top-level one" \
    || bad "objective at modes.operating_point"
import json, sys
a, b = (json.load(open(f))["optimization"] for f in sys.argv[1:3])
keys = ("objective_initial", "objective_final", "terms", "variables", "evaluations")
diffs = [k for k in keys if a.get(k) != b.get(k)]
print("differs:", diffs) if diffs else None
sys.exit(1 if diffs or a.get("evaluations", 0) < 2 else 0)
PY

# an optimisation whose objective and constraints use shocks and sweeps at states other than
# the modes' (contract 11.1): it runs, and its final constraint values and transmissibility
# term are those of the final design's analysis in the same results.json
mk optS weight - push none - push none -
sed -i 's/^    damping: \[0.1, 0.1, 0.3\]$/&\n    travel: {u: [-8, 8], v: [-8, 8], w: [-11, 11]}/' "$T/optS.problem"
cat >>"$T/optS.problem" <<'EOF'
design:
  variables:
    - {name: rear-k, mounts: [rr], param: stiffness.scale, min: 0.7, max: 1.4}
    - {name: front-x, mounts: [fl, fr], param: position.x, min: 180, max: 240}
  objective: {shock_deflection: {weight: 1}, transmissibility: {weight: 1, harmonic: shake},
              isolation: {weight: 1, harmonic: shake}}
  constraints:
    travel: {shocks: [bump, kick], max: 100%}
    transmitted_force: {harmonic: rock, max: 40 N}
  optimizer: {max_evaluations: 40, seed: 2}
EOF
(cd "$T" && "$VIBOPT" --quiet --no-plots optS.problem --out optS >/dev/null 2>"err-optS.txt"); rc=$?
[ $rc = 0 ] || [ $rc = 3 ] && ok "a design at several states optimises (exit $rc)" || bad "optS: exit $rc: $(cat "$T/err-optS.txt")"
python3 - "$T/optS/results.json" <<'PY' \
    && ok "final constraints and terms at each analysis' own state are the final analysis' (1e-9)" \
    || bad "optimisation at several states against its final analysis"
import json, sys
r = json.load(open(sys.argv[1]))
o = r["optimization"]
sh = {s["name"]: s for s in r["shock"]}
hm = {h["name"]: h for h in r["harmonic"]}
states = {n: sh[n]["operating_point"] for n in ("bump", "kick")}
states.update({n: hm[n]["operating_point"] for n in ("shake", "rock")})
want_states = {"bump": "push", "kick": None, "shake": "push", "rock": None}
lim = {m["name"]: m.get("travel") for m in r["design"]["mounts"]}
travel = max(abs(u) for n in ("bump", "kick") for m in sh[n]["mounts"] if lim[m["name"]]
             for a, u in enumerate(m["peak_travel_used"]) if lim[m["name"]][a] is not None)
force = max(f for m in hm["rock"]["mounts"] for f in m["peak_force"])   # all on ground
trans = hm["shake"]["peak_transmissibility"]
c = {x["name"]: x["value"] for x in o["constraints"]}
got = {"travel": (c["travel"], travel), "transmitted_force": (c["transmitted_force"], force),
       "transmissibility": (o["terms"]["transmissibility"], trans)}
bad = [f"{k}: optimisation {a!r}, analysis {b!r}" for k, (a, b) in got.items()
       if not abs(a - b) <= 1e-9 * max(abs(a), abs(b))]
if states != want_states:
    bad.append(f"states {states}")
if o["evaluations"] < 10 or travel <= 0.05 or force <= 0:
    bad.append(f"{o['evaluations']} evaluations, travel {travel}, force {force}: no test")
print("\n".join(bad)) if bad else None
sys.exit(1 if bad else 0)
PY

# a drive event linearised at its own operating point, from another start: the console and
# results.json say both
mk evS weight - - - - - - -
cat >>"$T/evS.problem" <<'EOF'
engine: {body: block, crank_axis: y, cylinders: 4, strokes: 4, idle: [750 rpm, 850 rpm], orders: [firing]}
events:
  - {name: tip, body: block, start: weight, operating_point: push, duration: 0.2 s,
     crank_torque: [[0 s, 0 N*m], [0.04 s, 60 N*m]]}
EOF
(cd "$T" && "$VIBOPT" --analyze --no-plots evS.problem --out evS >"con-evS.txt" 2>"err-evS.txt") \
    && grep -q "^event tip (crank torque, from the equilibrium of weight, linearised at push, " "$T/con-evS.txt" \
    && python3 -c "import json,sys; e=json.load(open(sys.argv[1]))['events'][0]; sys.exit(not (e['operating_point'] == 'push' and e['start'] == 'weight'))" "$T/evS/results.json" \
    && ok "an event's operating point and start: console and results.json" || bad "event state lines: $(cat "$T/err-evS.txt")"

# bad input: FILE:LINE:COLUMN naming the key, exit 1, nothing written
mk badS weight - - zap - - - -
mk badH weight - - - - - none zap
mk badM weight zap - - - - - -
expect_rc 1 "an unknown load case as a shock's operating point" "$VIBOPT" "$T/badS.problem" --out "$T/badS"
grep -q "badS.problem:[0-9]*:[0-9]*: shocks\[1\].operating_point: unknown load case (or none) 'zap' (known: weight, push)" "$T/err" \
    && ok "named at FILE:LINE:COLUMN: shocks[1].operating_point" || bad "message: $(cat "$T/err")"
[ ! -e "$T/badS" ] && ok "nothing written" || bad "written"
expect_rc 1 "an unknown load case as a harmonic's operating point" "$VIBOPT" "$T/badH.problem" --out "$T/badH"
grep -q "badH.problem:[0-9]*:[0-9]*: harmonics\[2\].operating_point: unknown load case" "$T/err" \
    && ok "named: harmonics[2].operating_point" || bad "message: $(cat "$T/err")"
[ ! -e "$T/badH" ] && ok "nothing written" || bad "written"
expect_rc 1 "an unknown load case as the modes' operating point" "$VIBOPT" --check "$T/badM.problem"
grep -q "badM.problem:[0-9]*:[0-9]*: modes.operating_point: unknown load case" "$T/err" \
    && ok "named: modes.operating_point" || bad "message: $(cat "$T/err")"

if [ "$fails" -ne 0 ]; then echo "opstates.sh: $fails failure(s)"; exit 1; fi
echo "opstates.sh: all passed"
