#!/bin/sh
# export.sh: the finite-element decks (contract 12.4, issue 25 item 4): --export and export:
# write model.bdf and model.inp; CalculiX (ccx, Debian's calculix-ccx) run on model.inp of
# three examples gives vibopt's modes to 1e-6 and static deflections to 1e-5; the BDF is read
# back card by card (tests/tools/bdf_check.py) and its M and K give the modes to 1e-6;
# unknown formats are refused (exit 2 on the command line, FILE:LINE:COLUMN in the file).
# usage: sh tests/cli/export.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
case $VIBOPT in /*) ;; *) VIBOPT=$(pwd)/$VIBOPT ;; esac
TOOLS=$(pwd)/tests/tools
command -v ccx >/dev/null 2>&1 || { echo "  FAIL: ccx (calculix-ccx) is not installed: make deps"; exit 1; }

# three examples: one body, two bodies (engine on a subframe), an operating point on curves;
# and mounts in series with attachments (contract 10.6: the decks held the mount's own rate,
# the modes and statics of the deck those of a stiffer model)
for ex in problems/engine.problem problems/engine-subframe.problem problems/fwd-pendulum.problem \
    tests/problems/attach-sdof.problem; do
    n=$(basename "$ex" .problem)
    expect_rc 0 "$n: --export nastran,calculix" "$VIBOPT" --analyze --quiet --no-plots \
        --export nastran,calculix "$ex" --out "$T/$n"
    [ -s "$T/$n/model.bdf" ] && [ -s "$T/$n/model.inp" ] && ok "$n: model.bdf and model.inp written" ||
        { bad "$n: decks missing"; continue; }
    mkdir -p "$T/$n.ccx" && cp "$T/$n/model.inp" "$T/$n.ccx/"
    (cd "$T/$n.ccx" && ccx -i model >log.txt 2>&1) || { bad "$n: ccx failed"; tail "$T/$n.ccx/log.txt"; continue; }
    grep -q "ERROR" "$T/$n.ccx/log.txt" && bad "$n: ccx reported an error: $(grep -m1 ERROR "$T/$n.ccx/log.txt")"
    only=""; [ "$n" = fwd-pendulum ] && only=--modes-only
    python3 "$TOOLS/ccx_check.py" "$T/$n.ccx/model.dat" "$T/$n/results.json" $only >"$T/out" 2>&1 &&
        ok "$n: $(cat "$T/out")" || bad "$n: $(cat "$T/out")"
    python3 "$TOOLS/bdf_check.py" "$T/$n/model.bdf" "$T/$n/results.json" >"$T/out" 2>&1 &&
        ok "$n: $(cat "$T/out")" || bad "$n: $(cat "$T/out")"
done
grep -q "tangent rates at the operating point 'idle-drive'" "$T/fwd-pendulum/model.inp" &&
    ok "the deck says its rates are the tangent rates of the modes' state" || bad "no tangent-rate note"

# the checker can fail: a stiffness changed in the BDF is caught
sed 's/^\(PBUSH\*  1               K               \)[^ ]*/\19.99E+05/' "$T/engine/model.bdf" >"$T/wrong.bdf"
python3 "$TOOLS/bdf_check.py" "$T/wrong.bdf" "$T/engine/results.json" >/dev/null 2>&1 &&
    bad "bdf_check passed a changed PBUSH" || ok "bdf_check refuses a changed PBUSH"

# export: in the file writes the decks without the option
sed 's/^name: engine$/name: engine\nexport: [calculix]/' problems/engine.problem >"$T/file.problem"
expect_rc 0 "export: [calculix] in the file" "$VIBOPT" --analyze --quiet --no-plots "$T/file.problem" --out "$T/file"
[ -s "$T/file/model.inp" ] && [ ! -e "$T/file/model.bdf" ] && ok "the file's export: wrote model.inp only" ||
    bad "export: in the file: $(ls "$T/file")"

# unknown formats
expect_rc 2 "--export ansys is a usage error" "$VIBOPT" --analyze --quiet problems/prism.problem --export ansys --out "$T/u"
grep -q "unknown export format 'ansys' (known: nastran, calculix)" "$T/err" && ok "the message lists the known formats" ||
    bad "message: $(cat "$T/err")"
[ -e "$T/u" ] && bad "--export ansys wrote output" || ok "nothing written"
expect_rc 2 "--export without a list" "$VIBOPT" --analyze problems/prism.problem --export
expect_rc 1 "export: [nastran, ansys] in the file" "$VIBOPT" --analyze tests/bad/export-unknown.problem --out "$T/u"
grep -q "export-unknown.problem:9:19: export\[1\]: unknown export format 'ansys'" "$T/err" &&
    ok "FILE:LINE:COLUMN and the key" || bad "message: $(cat "$T/err")"

[ "$fails" = 0 ] && echo "export.sh: all passed" || { echo "export.sh: $fails failed"; exit 1; }
