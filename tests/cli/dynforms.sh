#!/bin/sh
# dynforms.sh: the mount as a supplier specifies it (contract 10.1 to 10.3) at the command
# level: amplitude-dependent rates add MOUNT.amplitude_u|v|w to the harmonic CSV (the
# converged amplitude, the axis' own |d|), measured tables and the inertia track run, and a
# bad new key is refused with FILE:LINE:COLUMN, exit 1, nothing written.
# usage: sh tests/cli/dynforms.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

cat >"$T/amp.problem" <<'P'
vibopt: 1
units: {length: mm, stiffness: N/mm}
bodies:
  - {name: e, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}
mounts:
  - name: m1
    position: [200, 150, 0]
    stiffness: [100, 100, 250]
    damping: [300, 300, 0]
    dynamic:
      w:
        amplitudes:
          - {amplitude: 0.1 mm, ratio: 1.05, loss_factor: 0.04}
          - {amplitude: 1 mm, hydro: {track_frequency: 11 Hz, track_damping: 0.3,
                                      notch_frequency: 7 Hz, high_frequency_ratio: 2.2}}
  - name: m2
    position: [200, -150, 0]
    stiffness: [100, 100, 250]
    damping: [300, 300, 0]
    dynamic: {w: {table: {columns: [frequency, storage_rate, loss_angle],
                          rows: [[5 Hz, 230 N/mm, 4 deg], [20 Hz, 260 N/mm, 9 deg]]}}}
  - {name: m3, position: [-200, 150, 0], stiffness: [100, 100, 250], damping: [300, 300, 300]}
  - {name: m4, position: [-200, -150, 0], stiffness: [100, 100, 250], damping: [300, 300, 300]}
harmonics:
  - {name: h, body: e, force: [0, 0, 250 N], range: [2 Hz, 60 Hz], points: 80}
P

expect_rc 0 "amplitude-dependent rates analysed" "$VIBOPT" --analyze "$T/amp.problem" --out "$T/o1"
csv="$T/o1/harmonic-h.csv"
if [ -f "$csv" ]; then
    head -1 "$csv" | tr ',' '\n' >"$T/cols"
    grep -qx 'm1.amplitude_w' "$T/cols" && ok "m1.amplitude_w in the CSV" || bad "no m1.amplitude_w"
    grep -q 'amplitude_u\|amplitude_v\|m2.amplitude\|m3.amplitude' "$T/cols" &&
        bad "an amplitude column for an axis without amplitudes" || ok "no other amplitude column"
    # the amplitude column is the axis' converged |d|: equal to m1.w on every row
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "m1.w") a = i; if ($i == "m1.amplitude_w") b = i } next }
             { n++; if ($a != $b || $b + 0 <= 0) bad++ }
             END { exit !(a && b && n > 0 && !bad) }' "$csv" &&
        ok "m1.amplitude_w equals m1.w on every row" || bad "m1.amplitude_w differs from m1.w"
else
    bad "no harmonic-h.csv"
fi

# a bad new key: exit 1, FILE:LINE:COLUMN, nothing written
sed 's/{amplitude: 1 mm, hydro/{amplitude: 0.05 mm, hydro/' "$T/amp.problem" >"$T/bad.problem"
expect_rc 1 "decreasing amplitudes refused" "$VIBOPT" --analyze "$T/bad.problem" --out "$T/o2"
grep -q "bad.problem:14:25: mounts\[0\].dynamic.w.amplitudes\[1\].amplitude: the amplitudes must increase strictly" "$T/err" &&
    ok "the message names FILE:LINE:COLUMN and the key" || { bad "message"; cat "$T/err"; }
[ -e "$T/o2" ] && bad "an output directory was written" || ok "nothing written"

# an extreme softening (ratio 5 at 0.001 mm to 0.2 at 10 mm, almost no loss, on
# engine.problem's w axes, near its resonance): Newton from the first entries and the plain
# iteration both fail at 6.125 Hz (they did, exit 4), the continuation in the load from zero
# reaches the fixed point there (front 0.536 mm, rear 0.478 mm): exit 0, and the CSV's
# amplitudes at that point are those.
awk '{print} /travel: \[9, 9, 6\]/ {print "    dynamic: {w: {amplitudes: [{amplitude: 0.001 mm, ratio: 5}, {amplitude: 10 mm, ratio: 0.2, loss_factor: 0.01}]}}"}' \
    problems/engine.problem >"$T/soft.problem"
expect_rc 0 "a fixed point the iterations from the first entries miss" "$VIBOPT" --analyze "$T/soft.problem" --out "$T/o3"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "front-left.amplitude_w") a = i;
                                               if ($i == "rear-left.amplitude_w") b = i;
                                               if ($i == "front-left.w") c = i } next }
         $1 > 6.12 && $1 < 6.13 { n++; print "at", $1, "Hz: front", $a * 1000, "mm, rear", $b * 1000, "mm";
                                  if ($a < 0.000535 || $a > 0.000537 || $b < 0.000477 || $b > 0.000479 || $a != $c) bad++ }
         END { exit !(a && b && c && n == 1 && !bad) }' "$T/o3/harmonic-unbalance.csv" &&
    ok "its amplitudes at 6.125 Hz: front 0.536 mm, rear 0.478 mm" || bad "the soft case's amplitudes at 6.125 Hz"

# not converging: a list that softens 17 times to 0.1 mm and stiffens again to 10 mm, where
# all three ways of the fixed point fail (Newton, the plain iteration, the continuation in
# the load; a fixed point does exist, the rates being continuous and bounded): exit 4, the
# message names harmonic, frequency, mount and axis, nothing written. (Should the solver one
# day converge here, this case needs a harder one.)
awk '{print} /travel: \[9, 9, 6\]/ {print "    dynamic: {w: {amplitudes: [{amplitude: 0.001 mm, ratio: 5}, {amplitude: 0.1 mm, ratio: 0.3, loss_factor: 0.05}, {amplitude: 10 mm, ratio: 5}]}}"}' \
    problems/engine.problem >"$T/zigzag.problem"
expect_rc 4 "a fixed point that does not converge" "$VIBOPT" --analyze "$T/zigzag.problem" --out "$T/o5"
grep -q "the amplitude-dependent rates of harmonic unbalance do not converge at [0-9.]* Hz: mount [a-z-]*, axis w: its rate taken at" "$T/err" &&
    ok "the message names harmonic, frequency, mount and axis" || { bad "message"; cat "$T/err"; }
[ -e "$T/o5" ] && bad "an output directory was written" || ok "nothing written"

# catalogue parts with amplitude lists (engine.problem's, the mounts without): the optimiser's
# transmissibility term is the delivered sweep's peak transmissibility (each at its fixed
# point), not a sweep at the parts' first entries
awk '{print} /^      travel: \[[0-9]+ mm, [0-9]+ mm, [0-9]+ mm\]$/ && part {print "      dynamic: {w: {amplitudes: [{amplitude: 0.02 mm, ratio: 1.0, loss_factor: 0.05}, {amplitude: 0.5 mm, ratio: 1.8, loss_factor: 0.4}]}}"}
     /^  catalogue:/ {part = 1} /^  objective:/ {part = 0; print "    transmissibility: {weight: 1, harmonic: unbalance}"}' problems/engine.problem |
    sed 's/max_evaluations: 20000/max_evaluations: 1500/; s/starts: 16/starts: 2/' >"$T/cat.problem"
expect_rc 0 "catalogue parts with amplitude lists optimised" "$VIBOPT" "$T/cat.problem" --out "$T/o4" --no-plots
python3 - "$T/o4/results.json" <<'PY2' && ok "the transmissibility term is the delivered sweep's peak" || bad "transmissibility term differs from the delivered sweep"
import json, sys
r = json.load(open(sys.argv[1]))
parts = r["optimization"]["parts"]
term = r["optimization"]["terms"]["transmissibility"]
peak = r["harmonic"][0]["peak_transmissibility"]
print("term", term, "peak", peak, "parts", parts)
sys.exit(0 if abs(term - peak) <= 1e-9 * peak else 1)
PY2

[ "$fails" = 0 ] && echo "dynforms.sh: all passed" || echo "dynforms.sh: $fails failed"
[ "$fails" = 0 ]
