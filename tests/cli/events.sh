#!/bin/sh
# events.sh: drive events (contract 11.2) at the command level: fwd-pendulum's tip-in,
# tip-out and key start in results.json, event-NAME.csv, the console and the report; the
# same outputs for every --jobs; a constraint naming an unknown event refused.
# usage: sh tests/cli/events.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"

f=problems/fwd-pendulum.problem
expect_rc 0 "--check counts the events" "$VIBOPT" --check "$f"
grep -q ", 3 events" "$T/out" && ok "--check: 3 events" || { bad "--check line"; cat "$T/out"; }

expect_rc 0 "fwd-pendulum analysed with its events" "$VIBOPT" --analyze --jobs 1 "$f" --out "$T/a1"
for e in tip-in tip-out key-start; do
    grep -q "^event $e (" "$T/out" && ok "console: event $e" || bad "console: no line for event $e"
    c="$T/a1/event-$e.csv"
    if [ -f "$c" ]; then
        rows=$(($(wc -l <"$c") - 1))
        cols=$(head -1 "$c" | awk -F, '{print NF}')
        # 1.5 s every 1 ms: 1501 rows; t, 12 DOFs (the powertrain and the torque-rod link),
        # 4 x 3 deflections, 4 x 3 forces (two mounts and the link's two bushings)
        [ "$rows" = 1501 ] && ok "$e: 1501 rows" || bad "$e: $rows rows, wanted 1501"
        [ "$cols" = 37 ] && ok "$e: 37 columns" || bad "$e: $cols columns, wanted 37"
        awk -F, 'NR > 1 && $1 != (NR - 2) / 1000 { bad = 1 } END { exit bad }' "$c" \
            && ok "$e: rows every output_step from 0" || bad "$e: row times"
    else
        bad "$e: no event-$e.csv"
    fi
done
python3 - "$T/a1/results.json" <<'PY' && ok "results.json events[]: names, starts, peaks" || bad "results.json events[]"
import json, sys
r = json.load(open(sys.argv[1]))
ev = {e["name"]: e for e in r["events"]}
assert list(ev) == ["tip-in", "tip-out", "key-start"], list(ev)
assert ev["tip-in"]["start"] == "idle-drive" and ev["key-start"]["kind"] == "order"
for e in ev.values():
    assert e["csv"] == "event-%s.csv" % e["name"]
    assert len(e["mounts"]) == 4 and len(e["bodies"]) == 2  # the torque rod is a link
    for m in e["mounts"]:
        for k in ("peak_force", "time_of_peak_force", "peak_travel_used",
                  "time_of_peak_travel_used", "max_deflection", "min_deflection"):
            assert len(m[k]) == 3, (e["name"], m["name"], k)
        assert all(f >= 0 for f in m["peak_force"])
        assert all(0 <= t <= e["duration"] for t in m["time_of_peak_force"])
    assert max(abs(u) for m in e["mounts"] for u in m["peak_travel_used"] if u is not None) \
        == e["max_travel_used"]
PY
grep -q 'id="events"' "$T/a1/report.html" && ok "report: events section" || bad "report: no events section"
for i in 1 2 3; do
    [ -s "$T/a1/plot-event-$i.svg" ] && ok "report: plot-event-$i.svg" || bad "no plot-event-$i.svg"
done

"$VIBOPT" --analyze --quiet --no-plots --jobs 2 "$f" --out "$T/a2" >/dev/null 2>&1
"$VIBOPT" --analyze --quiet --no-plots --jobs 1 "$f" --out "$T/a3" >/dev/null 2>&1
same=1
for x in results.json event-tip-in.csv event-tip-out.csv event-key-start.csv; do
    cmp -s "$T/a2/$x" "$T/a3/$x" || same=0
done
[ "$same" = 1 ] && ok "results.json and event CSVs identical for --jobs 1 and 2" || bad "outputs differ with --jobs"

# a constraint naming an event the file does not have
sed "s/travel: {loads: \[weight, wot-1st, wot-reverse\]/travel: {loads: [weight], events: [tip-inn]/" "$f" >"$T/bad.problem"
expect_rc 1 "a travel constraint naming an unknown event is refused" "$VIBOPT" --check "$T/bad.problem"
grep -q "design.constraints.travel.events\[0\]: expected the name of a drive event" "$T/err" \
    && ok "the message names the key" || { bad "message"; cat "$T/err"; }

[ "$fails" = 0 ] && echo "events.sh: all passed" || echo "events.sh: $fails failed"
[ "$fails" = 0 ]
