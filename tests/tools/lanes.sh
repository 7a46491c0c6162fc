#!/bin/sh
# lanes.sh: make check's runs in two lanes side by side, one per core of a 2-core CI machine:
# lane 1 the cmocka programs (plain, then under ASan/UBSan) and the valgrind script, lane 2
# the other command-level scripts. Every run writes its own temporary files (mkstemp, or
# names with the process id), so the lanes share nothing. Each lane's log is printed whole
# when both have ended, with the seconds each run took; any failure fails the check.
# usage: sh tests/tools/lanes.sh LOGDIR PROGRAM...   (from the repository root)
logs=$1
shift
mkdir -p "$logs" || exit 1

# run NAME COMMAND...: one run of a lane, timed; a failure ends the lane
run() {
    name=$1
    shift
    echo "== $name"
    t0=$(date +%s)
    "$@" || { echo "FAILED: $name"; return 1; }
    echo "   ($name: $(($(date +%s) - t0)) s)"
}

lane1() {
    for t in "$@"; do
        run "$t" sh -c 'cd tests && "../$1"' sh "$t" || return 1
    done
    run tests/cli/valgrind.sh sh tests/cli/valgrind.sh ./vibopt
}

lane2() {
    for s in tests/cli/*.sh; do
        [ -f "$s" ] && [ "$s" != tests/cli/valgrind.sh ] || continue
        run "$s" sh "$s" ./vibopt || return 1
    done
}

lane1 "$@" >"$logs/lane1.log" 2>&1 &
p1=$!
lane2 >"$logs/lane2.log" 2>&1 &
p2=$!
wait $p1
r1=$?
wait $p2
r2=$?
cat "$logs/lane1.log" "$logs/lane2.log"
[ $r1 = 0 ] && [ $r2 = 0 ] || { echo "make check: lane 1 exit $r1, lane 2 exit $r2"; exit 1; }
