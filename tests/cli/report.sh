#!/bin/sh
# report.sh: reports and trade studies from the command line: report.html/report.md with
# their plots, the study pages, --resume keeping finished variants.
# usage: sh tests/cli/report.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
P=tests/problems/study-engine.problem

if ! "$VIBOPT" --help 2>&1 | grep -q -- "--resume"; then
    echo "  skip: this vibopt does not write reports and studies yet (no --resume)"
    exit 0
fi

# a report for an analysis-only run
"$VIBOPT" --quiet --analyze "$P" --out "$T/a" >"$T/out" 2>"$T/err" || { bad "--analyze exit $?"; cat "$T/err"; }
[ -s "$T/a/report.html" ] && [ -s "$T/a/report.md" ] && ok "report.html and report.md" || bad "report files"
for id in problem design modes cos static shock harmonic objective optimizer layout reproducibility; do
    grep -q "id=\"$id\"" "$T/a/report.html" || bad "section $id missing"
done
sum=$(sha256sum "$P" | cut -d' ' -f1)
grep -q "$sum" "$T/a/report.html" && ok "SHA-256 of the problem file in the report" || bad "sha256"
grep -q "<script" "$T/a/report.html" && bad "report.html has a script"
n=0
for f in $(sed -n 's/.*](\(plot-[^)]*\.svg\)).*/\1/p' "$T/a/report.md"); do
    n=$((n + 1))
    [ "$(wc -c <"$T/a/$f")" -gt 5000 ] && grep -q "</svg>" "$T/a/$f" || bad "plot $f"
done
[ "$n" -ge 5 ] && ok "$n plots beside report.md" || bad "only $n plots"

# honest results (issue 10): the file's units, centre of rotation, bands, travel, no -0
"$VIBOPT" --quiet --analyze problems/engine.problem --out "$T/e" >"$T/out" 2>"$T/err" || { bad "engine --analyze exit $?"; cat "$T/err"; }
grep -q '| COG x (mm) |' "$T/e/report.md" && grep -q '| ku (N/mm) |' "$T/e/report.md" \
    && ok "engine.problem's report reads in mm and N/mm" || bad "engine report units"
grep -q 'centre of rotation (mm)' "$T/e/report.md" && ok "centre of rotation in mm" || bad "centre of rotation column"
grep -q '^## Mount specification sheet' "$T/e/report.md" && grep -q '^| preload weight (N) |' "$T/e/report.md" \
    && head -1 "$T/e/mounts.csv" | grep -q '^mount,body,to,x \[m\],.*,weight.preload_w \[N\],.*,travel_used_neg_w \[1\],.*,travel_used_pos_w \[1\],compression_u,compression_v,compression_w,part$' \
    && [ "$(wc -l <"$T/e/mounts.csv")" = 5 ] && ok "the mount specification sheet in the report and mounts.csv" \
    || bad "mount specification sheet"
nt=$(grep -c '<table' "$T/e/report.html"); ns=$(grep -c '<div class="scroll"><table>' "$T/e/report.html")
[ "$nt" -gt 0 ] && [ "$nt" = "$ns" ] && grep -q 'overflow-x:auto' "$T/e/report.html" \
    && ok "every table scrolls inside the page ($nt)" || bad "tables without a scrolling wrapper ($ns of $nt)"
"$VIBOPT" --quiet --analyze problems/prism.problem --out "$T/m" >"$T/out" 2>"$T/err" || { bad "prism --analyze exit $?"; cat "$T/err"; }
grep -q '| COG x (m) |' "$T/m/report.md" && ! grep -q '(mm)' "$T/m/report.md" \
    && ok "a file without units: reads in m" || bad "prism report units"
grep -q '| pure translation |' "$T/m/report.md" && ok "pure translation without a centre of rotation" || bad "pure translation"
"$VIBOPT" --quiet --analyze tests/problems/constraint-lists.problem --out "$T/c" >"$T/out" 2>"$T/err"
grep -q 'inside avoid band 9.50 - 11.00 Hz' "$T/c/report.md" && ok "a mode inside an avoid band is flagged" || bad "band flag"
grep '^| fl | design |' "$T/c/report.md" | grep -q -- '-123 compression FAIL | FAIL |' && ok "static travel beyond 100 % is a FAIL" || bad "static travel FAIL"
grep -q '^| bands | - | max | 0 | Hz |' "$T/c/report.md" && ok "the bands constraint in Hz" || bad "bands constraint unit"
nz=0
for f in "$T/e/report.md" "$T/m/report.md" "$T/c/report.md"; do
    grep -E -q '(^|[^[:alnum:].])-0(\.0*)?([^[:digit:].e]|$)' "$f" && { bad "negative zero in $f"; nz=1; }
done
[ "$nz" = 0 ] && ok "no negative zero in the reports"

# travel sides (issue 20 item 4): results.json keeps both sides of every axis; the sides are
# named by compression (default: the negative side of w) in the console, the report's mount
# table, the static table and the specification sheet, and compression: {w: positive} turns
# the names round
cat > "$T/sides.problem" <<'YAML'
vibopt: 1
name: sides
units: {length: mm, stiffness: N/mm}
bodies: [{name: b, mass: 150, cog: [0, 0, 0], inertia: {Ixx: 8, Iyy: 10, Izz: 9}}]
mounts:
  - {name: up, position: [300, 200, -50], stiffness: [200, 200, 600], travel: {w: [-12, 9]}}
  - {name: hang, position: [300, -200, -50], stiffness: [200, 200, 600], travel: {u: [-4, 5], w: [-12, 9]},
     compression: {w: positive}}
  - {name: free, position: [-300, 0, 80], stiffness: [200, 200, 600]}
loads: [{name: weight, gravity: true}]
YAML
"$VIBOPT" --analyze "$T/sides.problem" --out "$T/sd" >"$T/sd.txt" 2>"$T/err" || { bad "sides: exit $?"; cat "$T/err"; }
python3 - "$T/sd/results.json" "$T/sd.txt" "$T/sd/report.md" "$T/sd/mounts.csv" <<'PY' && ok "travel sides: both kept in results.json, named by compression everywhere" || bad "travel sides"
import csv, json, re, sys
r = json.load(open(sys.argv[1]))
m = {x["name"]: x for x in r["design"]["mounts"]}
assert m["up"]["travel"] == [[None, None], [None, None], [-0.012, 0.009]], m["up"]["travel"]
assert m["hang"]["travel"] == [[-0.004, 0.005], [None, None], [-0.012, 0.009]], m["hang"]["travel"]
assert "travel" not in m["free"]
assert m["up"]["compression"] == [None, None, "negative"] and m["hang"]["compression"] == [None, None, "positive"]
assert m["free"]["compression"] == [None, None, "negative"]
txt, md = open(sys.argv[2]).read(), open(sys.argv[3]).read()
up = re.search(r"^  up .*$", txt, re.M).group(0)
hang = re.search(r"^  hang .*$", txt, re.M).group(0)
assert re.search(r"-\d+\.\d% compression$", up), up          # weight compresses w: the negative side
assert re.search(r"-\d+\.\d% extension$", hang), hang        # a hanging mount: the negative side extends
assert "| compression -12.0 / extension 9.0 |" in md and "| extension -12.0 / compression 9.0 |" in md
assert "| -4.0 / 5.0 |" in md
assert re.search(r"^\| up \| design \|.* compression \| pass \|$", md, re.M)
assert re.search(r"^\| hang \| design \|.* extension \| pass \|$", md, re.M)
sheet = md.split("### hang")[1]
assert re.search(r"^\| travel used, - side \(%\) \| [0-9.]+ \| - \| [0-9.]+ extension \|$", sheet, re.M), sheet
assert re.search(r"^\| travel used, \+ side \(%\) \| [0-9.]+ \| - \| 0\.0 compression \|$", sheet, re.M), sheet
assert "jounce" not in md and "rebound" not in md and "jounce" not in txt and "rebound" not in txt
rows = {x["mount"]: x for x in csv.DictReader(open(sys.argv[4]))}
assert rows["hang"]["compression_w"] == "positive" and rows["up"]["compression_w"] == "negative"
assert rows["hang"]["compression_u"] == "" and rows["up"]["travel_used_neg_u [1]"] == ""
u = float(rows["up"]["travel_used_neg_w [1]"])
d = next(x for x in r["static"][0]["mounts"] if x["name"] == "up")["deflection"][2]
assert abs(u - (-d) / 0.012) < 1e-9, (u, d)
PY

# a full run: optimisation, report, then the study in DIR/study
"$VIBOPT" --quiet "$P" --out "$T/s" >"$T/out" 2>"$T/err"; rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] && ok "full run (exit $rc)" || { bad "full run exit $rc"; cat "$T/err"; }
grep -q 'id="optimizer"' "$T/s/report.html" && [ -s "$T/s/plot-convergence.svg" ] && ok "optimiser section and convergence plot" || bad "optimiser section"
[ -s "$T/s/study/study.html" ] && [ -s "$T/s/study/study.csv" ] && ok "study.html and study.csv" || bad "study pages"
[ "$(wc -l <"$T/s/study/study.csv")" = 4 ] && ok "three variants in study.csv" || bad "study.csv rows"
[ "$(wc -l <"$T/s/study/pareto.csv")" = 6 ] && ok "five Pareto points" || bad "pareto.csv rows"
python3 - "$T/s/study" <<'PY' && ok "study.csv figures equal the variants' results.json" || bad "study.csv figures"
import csv, json, math, sys, os
d = sys.argv[1]
for row in csv.DictReader(open(os.path.join(d, "study.csv"))):
    r = json.load(open(os.path.join(d, "variants", row["variant"], "results.json")))
    f = [m["frequency_hz"] for m in r["modes"]]
    assert abs(float(row["f_min_hz"]) - min(f)) < 1e-6 * max(f), row
    assert abs(float(row["f_max_hz"]) - max(f)) < 1e-6 * max(f), row
    assert os.path.exists(os.path.join(d, row["report"])), row
    # one definition: |d| and tilt over every load case, peak / travel over every shock
    dm = max((math.sqrt(sum(c * c for c in m["deflection"])), s["load"])
             for s in r["static"] for m in s["mounts"])
    assert abs(float(row["max_static_deflection_m"]) - dm[0]) <= 1e-5 * dm[0], (row, dm)
    assert row["static_deflection_load"] == dm[1], row
    tl = max(b["tilt"] for s in r["static"] for b in s["bodies"])
    assert abs(float(row["max_tilt_rad"]) - tl) <= 1e-5 * tl + 1e-15, row
    su = max((u, s["name"]) for s in r["shock"] for m in s["mounts"] for u in m["utilisation"])
    assert abs(float(row["shock_utilisation"]) - su[0]) <= 1e-5 * su[0], (row, su)
    assert row["shock"] == su[1], row
    # the new columns (issue 20 item 6): isolation = rms over the worst harmonic's grid of
    # the ground-mount forces; peak mount force over the load cases and shocks
    hc = list(csv.DictReader(open(os.path.join(d, "variants", row["variant"], "harmonic-unbalance.csv"))))
    ms = [m["name"] for m in r["design"]["mounts"]]
    rms = math.sqrt(sum(sum(float(h["%s.force_%s" % (m, a)]) ** 2 for m in ms for a in "uvw") for h in hc) / len(hc))
    assert abs(float(row["isolation_rms_force_n"]) - rms) <= 1e-5 * rms and row["isolation_harmonic"] == "unbalance", (row, rms)
    fs = [(abs(f), m["name"]) for s in r["static"] for m in s["mounts"] for f in m["force"]]
    fs += [(f, m["name"]) for s in r["shock"] for m in s["mounts"] for f in m["peak_force"]]
    pf = max(f for f, _ in fs)
    assert abs(float(row["peak_mount_force_n"]) - pf) <= 1e-5 * pf, (row, pf)
    assert row["peak_force_mount"] in [n for f, n in fs if f >= pf * (1 - 1e-9)], (row, fs)
# pareto.csv: every swept point with its verdict; the kept ones form a front
pts = list(csv.DictReader(open(os.path.join(d, "pareto.csv"))))
xk, yk = list(pts[0].keys())[2:4]
front = [p for p in pts if p["front"] == "on the front"]
assert front and all(p["front"].startswith("dropped: ") for p in pts if p not in front), pts
for a in front:
    for b in front:
        if a is not b:
            assert not (float(b[xk]) <= float(a[xk]) and float(b[yk]) <= float(a[yk])), (a, b)
PY
# budgets are hard caps (issue 20 item 6): a small Pareto budget holds for every point, the
# anchors' search included; the variants keep design.optimizer.max_evaluations; pareto.csv
# says why a point was dropped; the "binds" column never names a bands check met at 0
sed -e 's/^    max_evaluations: 200/    max_evaluations: 12/' -e 's/^    max_evaluations: 120/    max_evaluations: 15/' \
    -e 's/static_deflection: {load: weight, max: 5 mm}/static_deflection: {load: weight, max: 5 mm}\n    bands: {}/' "$P" >"$T/budget.problem"
"$VIBOPT" --quiet --no-plots "$T/budget.problem" --out "$T/b" >/dev/null 2>"$T/err"; rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] || { bad "budget study exit $rc"; cat "$T/err"; }
python3 - "$T/b/study" <<'PY' && ok "Pareto points and variants within max_evaluations; drops explained; binds not bands at 0" || bad "study budgets, drops or binds"
import csv, json, os, sys
d = sys.argv[1]
pts = list(csv.DictReader(open(os.path.join(d, "pareto.csv"))))
assert len(pts) == 5 and all(0 < int(p["evaluations"]) <= 12 for p in pts), [p["evaluations"] for p in pts]
for p in pts:
    f = p["front"]
    assert f != "dropped: infeasible", p               # always with its reason
    if f.startswith("dropped: infeasible"):
        assert " violated" in f or " above epsilon " in f, f
for row in csv.DictReader(open(os.path.join(d, "study.csv"))):
    assert int(row["evaluations"]) <= 15, row
    r = json.load(open(os.path.join(d, "variants", row["variant"], "results.json")))
    cons = r["optimization"]["constraints"]
    bands = next(c for c in cons if c["name"] == "bands")
    if bands["satisfied"]:
        assert not row["binding"].startswith("bands"), row
    def margin(c):
        s = abs(c["limit"]) or 1
        return ((c["value"] - c["limit"]) if c["bound"] == "min" else (c["limit"] - c["value"])) / s
    m = min((margin(c), c) for c in cons if not (c["limit"] == 0 and c["satisfied"]))
    want = "%s %s" % (m[1]["name"], m[1]["bound"]) + (" (%s)" % m[1]["subject"] if "subject" in m[1] else "")
    assert row["binding"] == want and abs(float(row["binding_margin"]) - m[0]) < 1e-5, (row, want, m)
PY
touch "$T/s/study/variants/baseline/marker"
"$VIBOPT" --resume "$P" --out "$T/s" >"$T/out" 2>"$T/err"; rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] && ok "--resume (exit $rc)" || { bad "--resume exit $rc"; cat "$T/err"; }
grep -q "^Study: 3 variants" "$T/out" && grep -q "^  hard-shock " "$T/out" && grep -q "^Pareto sweep on baseline" "$T/out" \
    && ok "the study's variant table and Pareto status on the console" || bad "no study table on the console"
[ -f "$T/s/study/variants/baseline/marker" ] && grep -q ",1,variants/baseline" "$T/s/study/study.csv" \
    && ok "--resume kept the finished variants" || bad "--resume reran the variants"

# a monotone harmonic response peaks at the start of the grid: the report says so
"$VIBOPT" --analyze --quiet --no-plots problems/fwd-pendulum.problem --out "$T/fwd-range" >/dev/null 2>&1
grep -q "powertrain.x | design | 600.0 (range start)" "$T/fwd-range/report.md" \
    && ok "report: a peak at the range start is named so (an order sweep's in rpm)" || bad "report: range start not named"
# the order sweeps' section: forces in dB against speed per order and the Campbell diagram
"$VIBOPT" --analyze --quiet problems/fwd-pendulum.problem --out "$T/fwd-orders" >/dev/null 2>&1
grep -q "^## Engine orders: mount forces against engine speed" "$T/fwd-orders/report.md" \
    && grep -q "| peak at (rpm) |" "$T/fwd-orders/report.md" \
    && [ -s "$T/fwd-orders/plot-orders-1.svg" ] && [ -s "$T/fwd-orders/plot-campbell.svg" ] \
    && grep -q "Campbell diagram" "$T/fwd-orders/report.html" \
    && ok "report: order sweeps in rpm, forces against speed and a Campbell diagram" \
    || bad "report: no order section or plots"
"$VIBOPT" --analyze --quiet problems/engine.problem --out "$T/engine-noorders" >/dev/null 2>&1
grep -q "Engine orders\|Campbell" "$T/engine-noorders/report.md" \
    && bad "report: an order section without order sweeps" || ok "report: no order section without order sweeps"
# dynamic rates: each mode's frequency on the static rates beside it (the pendulum's first
# mode, at idle in Drive with the torque rod a link, is 6.375 Hz on its static rates and
# above that on the storage rates; tests/tools/fwd_modes.py checks both), none without
grep -q "| at static rates (Hz) |" "$T/fwd-orders/report.md" \
    && grep -q "^| 1 | 7.131 | [0-9]* | 6.375 |" "$T/fwd-orders/report.md" \
    && ok "report: modes at dynamic rates show the static-rate frequency" \
    || bad "report: no static-rate frequency beside the dynamic-rate modes"
grep -q "at static rates" "$T/engine-noorders/report.md" \
    && bad "report: a static-rate column without dynamic rates" \
    || ok "report: no static-rate column without dynamic rates"

# the mount model (contract 10.7): per axis the law, travel per side, the dynamic form with
# its derived values, k' and loss angle at the idle firing frequency and the spec
# frequencies; a |k*| / loss-angle plot per dynamic axis and none for the others; mounts.csv
# the same at spec_frequencies
cat > "$T/model.problem" <<'YAML'
vibopt: 1
name: model
units: {length: mm, stiffness: N/mm}
bodies: [{name: b, mass: 120, cog: [0, 0, 0], inertia: {Ixx: 6, Iyy: 9, Izz: 8}}]
mounts:
  - {name: hydro, position: [300, 200, -50], stiffness: [200, 200, 300], damping: [100, 100, 100],
     curves: {w: {snubber: {gap: [-9, 6], rate: 1500}}}, travel: {w: [-12, 9]},
     dynamic: {w: {hydro: {peak_frequency: 11 Hz, peak_loss_angle: 40 deg}}}}
  - {name: rubber, position: [300, -200, -50], stiffness: [200, 200, 300], damping: [100, 100, 100],
     dynamic: {ratio: 1.3, loss_factor: 0.1}}
  - {name: plain, position: [-300, 0, 80], stiffness: [200, 200, 300], damping: [100, 100, 100], loss_factor: 0.05}
  - {name: tabled, position: [-300, 0, -80], stiffness: [20, 20, 30], damping: [100, 100, 100],
     dynamic: {w: {table: [[5 Hz, 1.15, 0.08], [50 Hz, 1.40, 0.12]]}}}
  - {name: zero, position: [0, 0, -80], stiffness: [0, 20, 30], damping: [100, 100, 100],
     dynamic: {u: {ratio: 1.2, loss_factor: 0.1}}}
loads: [{name: weight, gravity: true}]
harmonics: [{name: shake, body: b, force: [0, 0, 100 N], range: [3 Hz, 80 Hz], points: 40}]
engine: {body: b, cylinders: 4, idle: [750 rpm, 850 rpm]}
spec_frequencies: [10 Hz, 25 Hz, 100 Hz]
YAML
"$VIBOPT" --analyze --quiet "$T/model.problem" --out "$T/mm" >"$T/out" 2>"$T/err" || { bad "model: exit $?"; cat "$T/err"; }
R="$T/mm/report.md"
grep -q '^| law | linear | linear | snubber: gaps -9 mm / 6 mm, rate 1500 N/mm |$' "$R" \
    && grep -q '^| travel, - side (mm) | - | - | -12.0 compression |$' "$R" \
    && grep -q '^| travel, + side (mm) | - | - | 9.0 extension |$' "$R" \
    && grep -q '^| dynamic form | none (static rate) | none (static rate) | one-pole hydro: peak 11 Hz at 40 deg; r = 4.599, fc = 23.59 Hz |$' "$R" \
    && grep -q "^| k' at idle firing 25 Hz (N/mm) | 200.0 | 200.0 | [0-9.]* |$" "$R" \
    && grep -q "^| loss angle at idle firing 25 Hz (deg) | 0.00 | 0.00 | 31.74 |$" "$R" \
    && grep -q "^| k' at 10 Hz (N/mm) |" "$R" && grep -q "^| loss angle at 100 Hz (deg) | 5.71 | 5.71 | 5.71 |$" "$R" \
    && grep -q "^| loss angle at 100 Hz (deg) | 2.86 | 2.86 | 2.86 |$" "$R" \
    && grep -q 'Idle firing frequency: 25 Hz' "$R" \
    && grep -q '^| dynamic form | none (static rate) | none (static rate) | table, 2 rows 5-50 Hz (listed below) |$' "$R" \
    && grep -q '^Rows of the w dynamic table of tabled:' "$R" && grep -q '^| 2 | 50 | 1.4 | 0.12 |$' "$R" \
    && grep -q "^| k' at idle firing 25 Hz (N/mm) | 20.0 | 20.0 | 37.8 |$" "$R" \
    && ok "report: the mount model per axis (law, travel sides, dynamic form, k' and loss angle)" \
    || bad "report: mount model rows"
have=$(cd "$T/mm" && ls plot-rate-*.svg 2>/dev/null | tr '\n' ' ')
want="plot-rate-1-w.svg plot-rate-2-u.svg plot-rate-2-v.svg plot-rate-2-w.svg plot-rate-4-w.svg "
n=0
for f in $want; do
    [ "$(wc -c <"$T/mm/$f")" -gt 5000 ] && grep -q "</svg>" "$T/mm/$f" && grep -q "](${f})" "$R" && n=$((n + 1))
done
[ "$have" = "$want" ] && [ "$n" = 5 ] \
    && grep -q '^Axis u of zero has no rate (k\\_t = 0): no rate plot.$' "$R" \
    && ok "a |k*| and loss-angle plot per dynamic mount axis ($have), none on an axis without rate" || bad "rate plots: have '$have', want '$want' ($n drawn)"
python3 - "$T/mm/mounts.csv" <<'PY' && ok "mounts.csv: storage rate and loss angle at the spec frequencies, travel and gaps per side" || bad "mounts.csv mount model columns"
import csv, math, sys
rows = {r["mount"]: r for r in csv.DictReader(open(sys.argv[1]))}
h = rows["hydro"]
t = math.tan(math.radians(40)); s = t + math.sqrt(t * t + 1); r = s * s; fc = 11 * s
kt = float(h["tangent_w [N/m]"])
for f in (10, 25, 100):
    x = f / fc
    g = 1 + (r - 1) * complex(x * x, x) / (1 + x * x)
    assert abs(float(h["storage_rate_w_%dHz [N/m]" % f]) - kt * g.real) < 1e-7 * kt, f
    assert abs(float(h["loss_angle_w_%dHz [rad]" % f]) - math.atan2(g.imag, g.real)) < 1e-8, f
    assert float(h["loss_angle_u_%dHz [rad]" % f]) == 0
    assert abs(float(rows["rubber"]["storage_rate_v_%dHz [N/m]" % f]) - 1.3 * 2e5) < 1e-3
    assert abs(float(rows["plain"]["loss_angle_w_%dHz [rad]" % f]) - math.atan(0.05)) < 1e-9
assert h["travel_neg_w [m]"] == "-0.012" and h["travel_pos_w [m]"] == "0.009" and h["travel_neg_u [m]"] == ""
assert h["gap_neg_w [m]"] == "-0.009" and h["gap_pos_w [m]"] == "0.006" and h["gap_neg_v [m]"] == ""
assert rows["zero"]["storage_rate_u_25Hz [N/m]"] == "0" and rows["zero"]["loss_angle_u_25Hz [rad]"] == ""
assert "storage_rate_w_25Hz [N/m]" in rows["plain"] and not any("Hz" in k and "_50Hz" in k for k in h)
PY
# a table law's knots and a dynamic table's rows are listed under the sheet
grep -q "^Knots of the w law of engine-hydromount:" "$T/fwd-orders/report.md" \
    && grep -q "^| 8 | 12.0 | 5400 |$" "$T/fwd-orders/report.md" \
    && [ "$(ls "$T/fwd-orders" | grep -c '^plot-rate-')" = 12 ] \
    && ok "report: a table law's knots listed; fwd-pendulum's 12 dynamic axes plotted" || bad "table knots or fwd-pendulum rate plots"
# the torque rod's bushings show their rotational rates (contract 10.4; 10 and 15 N*m/deg)
[ "$(grep -c '^| rotational rate about u v w (N\\\*m/rad) | 573 | 859.4 | 859.4 |$' "$T/fwd-orders/report.md")" = 2 ] \
    && grep -q '^| rotational damping about u v w (N\\\*m\\\*s/rad) | 0.02 | 0.03 | 0.03 |$' "$T/fwd-orders/report.md" \
    && ok "report: the bushings' rotational rates on their sheets" || bad "rotational rates on the mount sheet"
# no engine: no idle firing frequency, said so; spec_frequencies default to 100 Hz alone
grep -q "^| law |" "$T/m/report.md" && grep -q "No idle firing frequency" "$T/m/report.md" \
    && grep -q "^| k' at 100 Hz (N/m) |" "$T/m/report.md" && ! grep -q "idle firing [0-9]" "$T/m/report.md" \
    && head -1 "$T/m/mounts.csv" | grep -q ',storage_rate_u_100Hz \[N/m\],' \
    && ! ls "$T/m" | grep -q plot-rate \
    && ok "no engine: no idle firing frequency, 100 Hz alone, no rate plot without dynamic rates" \
    || bad "mount model without an engine"

# the rest of the model on the sheet: an amplitude list's entries with their derived values
# (the track's rho), a measured table's loss angles as loss factors (tan phi, not phi), the
# rotational rates and the attachment with its form
cat > "$T/model2.problem" <<'YAML'
vibopt: 1
name: model2
units: {length: mm, stiffness: N/mm, damping: N*s/mm}
bodies: [{name: b, mass: 120, cog: [0, 0, 0], inertia: {Ixx: 6, Iyy: 9, Izz: 8}}]
mounts:
  - {name: amp, position: [300, 200, -50], stiffness: [200, 200, 300],
     dynamic: {w: {amplitudes: [{amplitude: 0.05 mm, ratio: 1.05, loss_factor: 0.04},
       {amplitude: 1 mm, hydro: {track_frequency: 11 Hz, track_damping: 0.3, notch_frequency: 7 Hz,
                                 high_frequency_ratio: 2.2}}]}}}
  - {name: measured, position: [300, -200, -50], stiffness: [200, 200, 260],
     dynamic: {w: {table: {columns: [frequency, storage_rate, loss_angle],
                           rows: [[5 Hz, 230 N/mm, 4 deg], [100 Hz, 310 N/mm, 14 deg]]}}}}
  - {name: bracketed, position: [-300, 0, 80], stiffness: [200, 200, 300], loss_factor: 0.05,
     rotational_stiffness: [10 N*m/deg, 15 N*m/deg, 20 N*m/deg], rotational_damping: [0.02, 0.03, 0.04],
     attachment: {stiffness: [2000, 1500, 3000], damping: [0.5, 0.5, 0.5],
                  dynamic: {ratio: 1.1, loss_factor: 0.05}}}
loads: [{name: weight, gravity: true}]
YAML
"$VIBOPT" --analyze --quiet "$T/model2.problem" --out "$T/m2" >"$T/out" 2>"$T/err" || { bad "model2: exit $?"; cat "$T/err"; }
R="$T/m2/report.md"
grep -q '^Entries of the w amplitude list of amp (Re g and Im g linear in log(amplitude) between them; the modes and the rates above at 0.05 mm, the shocks at 1 mm):$' "$R" \
    && grep -q '^| 1 | 0.050 | constant: ratio 1.05, loss factor 0.04 |$' "$R" \
    && grep -q '^| 2 | 1.000 | inertia-track hydro: track 11 Hz, damping 0.3, notch 7 Hz, r = 2.2; b = 0.6364, rho = 0.1833 |$' "$R" \
    && grep -q '^| 2 | 100 | 1.192 | 0.2493 |$' "$R" \
    && grep -q '^| rotational rate about u v w (N\\\*m/rad) | 573 | 859.4 | 1146 |$' "$R" \
    && grep -q '^| rotational damping about u v w (N\\\*m\\\*s/rad) | 0.02 | 0.03 | 0.04 |$' "$R" \
    && grep -q '^| attachment rate (N/mm) | 2000.0 | 1500.0 | 3000.0 |$' "$R" \
    && grep -q "^| tangent rate at the operating point, the mount's own without its attachment (N/mm) | 200.0 | 200.0 | 300.0 |$" "$R" \
    && grep -q '^| attachment damping (N\\\*s/mm) | 0.500 | 0.500 | 0.500 |$' "$R" \
    && grep -q '^| attachment dynamic form | constant: ratio 1.1, loss factor 0.05 | constant: ratio 1.1, loss factor 0.05 | constant: ratio 1.1, loss factor 0.05 |$' "$R" \
    && ok "report: an amplitude list's entries, a measured table's loss factors, rotational rates and the attachment on the sheet" \
    || bad "report: amplitude entries, loss-angle table, rotational rates or attachment rows"
# an amplitude list's rate plot draws each entry (its first entry alone hid the track): the
# second entry's curves in blue, one per panel; a single form's plot has no blue curve
blue='stroke:rgb(23.529412%,43.137255%,78.431373%)'
orange='stroke:rgb(86.27451%,31.372549%,11.764706%)'
[ "$(grep -c "$blue" "$T/m2/plot-rate-1-w.svg")" = 2 ] && [ "$(grep -c "$orange" "$T/m2/plot-rate-1-w.svg")" = 2 ] \
    && [ "$(grep -c "$blue" "$T/m2/plot-rate-2-w.svg")" = 0 ] \
    && ok "the rate plot of an amplitude list draws every entry" || bad "amplitude list rate plot"

[ "$fails" = 0 ] && echo "report.sh: all passed" || { echo "report.sh: $fails failed"; exit 1; }
