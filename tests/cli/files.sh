#!/bin/sh
# files.sh: what vibopt does with the results directory and its files (issue "Reliability
# III"): --out checked before any computing, the input file and files vibopt did not write
# never deleted, no link followed below the results (--resume), stale stages removed, I/O
# failures (a full disk, a lost race) their own exit status 5 naming the file, a failed study
# variant shown as failed (no figures, no link, the study's status), variant.txt round trips,
# the 10000-variant limit.
# usage: sh tests/cli/files.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
case $VIBOPT in /*) ;; *) VIBOPT=$(pwd)/$VIBOPT ;; esac
PRISM=$(pwd)/problems/prism.problem

# a small study: three analysis-only variants, one of which cannot be analysed (one mount left)
cat >"$T/s.problem" <<'EOF'
vibopt: 1
name: s
bodies:
  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 5, Iyy: 6, Izz: 7}}
mounts:
  - {name: m1, body: b, position: [0.2, 0.2, 0], stiffness: [1e5, 1e5, 2e5]}
  - {name: m2, body: b, position: [0.2, -0.2, 0], stiffness: [1e5, 1e5, 2e5]}
  - {name: m3, body: b, position: [-0.2, 0, 0], stiffness: [1e5, 1e5, 2e5]}
loads:
  - {name: weight, gravity: true}
study:
  variants:
    - name: stiff
      set:
        "mounts[m1].stiffness": [2e5, 2e5, 4e5]
    - name: one-mount
      set:
        "mounts[m2]": null
        "mounts[m3]": null
EOF
# the same without the failing variant
sed '/- name: one-mount/,$d' "$T/s.problem" >"$T/good.problem"

# ---- --out checked before anything is computed (exit 2) --------------------------------
mkdir -p "$T/x"
for o in "" "$T/x/." "$T/x/.." "/" "." "./"; do
    expect_rc 2 "--out '$o' refused" "$VIBOPT" --quiet problems/engine.problem --out "$o"
    grep -q "must end in a name\|empty directory name" "$T/err" || bad "--out '$o': message: $(cat "$T/err")"
done
[ -z "$(ls -A "$T/x")" ] && ok "nothing written for a refused --out" || bad "wrote into $T/x"
echo data >"$T/x/file"
expect_rc 2 "--out below a file refused" "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/x/file/sub"
grep -q "x/file is not a directory" "$T/err" || bad "the message names the file: $(cat "$T/err")"
expect_rc 0 "--out with a trailing slash is the directory" "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/slash/"
[ -f "$T/slash/results.json" ] && ok "written into it" || bad "no results in $T/slash"

# ---- the input file and files vibopt did not write are never deleted ---------------------
mkdir -p "$T/own"
echo mine >"$T/own/report.md"
expect_rc 2 "a directory without results.json is refused, whatever its files are named" \
    "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/own"
[ "$(cat "$T/own/report.md")" = mine ] || bad "own/report.md changed"
mkdir -p "$T/D"
"$VIBOPT" --quiet --analyze "$PRISM" --out "$T/D" || bad "first run into D"
cp "$PRISM" "$T/D/my.problem"
expect_rc 2 "--out D D/my.problem refused" "$VIBOPT" --quiet --analyze "$T/D/my.problem" --out "$T/D"
grep -q "holds the input file .*my.problem" "$T/err" && ok "the refusal names the input file" ||
    bad "message: $(cat "$T/err")"
cmp -s "$T/D/my.problem" "$PRISM" && ok "my.problem untouched" || bad "my.problem changed or deleted"
echo keep >"$T/D/notes.txt"
expect_rc 2 "a results directory with files vibopt did not write is refused" \
    "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/D"
grep -q "holds 2 files vibopt did not write (my.problem, notes.txt)" "$T/err" &&
    ok "the refusal lists the files a replacement would remove" || bad "message: $(cat "$T/err")"
[ "$(cat "$T/D/notes.txt")" = keep ] || bad "notes.txt changed"
rm "$T/D/my.problem" "$T/D/notes.txt"
expect_rc 0 "its own results are replaced" "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/D"
grep -qx results.json "$T/D/.vibopt-files" && ok "the manifest lists what vibopt wrote" ||
    bad "no manifest"
# a results directory of an older vibopt (no manifest): its known outputs are replaced, a
# file of another name is not
rm "$T/D/.vibopt-files"
cp "$PRISM" "$T/D/engine.problem"
expect_rc 2 "an older results directory holding a problem file is refused" \
    "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/D"
rm "$T/D/engine.problem"
expect_rc 0 "an older results directory is replaced" "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/D"

# ---- --resume writes through no link planted in the study tree ---------------------------
expect_rc 4 "the study (one variant fails)" "$VIBOPT" --quiet "$T/s.problem" --out "$T/R"
mkdir -p "$T/elsewhere"
echo precious >"$T/elsewhere/results.json"
rm -rf "$T/R/study/variants/stiff"
ln -s "$T/elsewhere" "$T/R/study/variants/stiff"
expect_rc 2 "--resume refuses a link as a variant's directory" "$VIBOPT" --quiet --resume "$T/s.problem" --out "$T/R"
grep -q "R/study/variants/stiff: a symbolic link" "$T/err" && ok "the message names the link" ||
    bad "message: $(cat "$T/err")"
[ "$(cat "$T/elsewhere/results.json")" = precious ] && [ "$(ls "$T/elsewhere")" = results.json ] &&
    ok "nothing written through the variant's link" || bad "wrote through the link: $(ls "$T/elsewhere")"
rm "$T/R/study/variants/stiff"
mv "$T/R/study" "$T/study.saved"
ln -s "$T/elsewhere" "$T/R/study"
expect_rc 2 "--resume refuses a link as the study directory" "$VIBOPT" --quiet --resume "$T/s.problem" --out "$T/R"
grep -q "R/study: a symbolic link" "$T/err" || bad "message: $(cat "$T/err")"
[ "$(ls "$T/elsewhere")" = results.json ] && [ "$(cat "$T/elsewhere/results.json")" = precious ] &&
    ok "nothing written through the study's link" || bad "wrote through the link: $(ls "$T/elsewhere")"
rm "$T/R/study"
echo file >"$T/R/study"
expect_rc 2 "--resume refuses a file where the study directory belongs" "$VIBOPT" --quiet --resume "$T/s.problem" --out "$T/R"
rm "$T/R/study"
mv "$T/study.saved" "$T/R/study"
ln -s "$T/elsewhere/results.json" "$T/R/study/variants/stiff-link.json"
expect_rc 2 "--resume refuses a link to a file in the study" "$VIBOPT" --quiet --resume "$T/s.problem" --out "$T/R"
rm "$T/R/study/variants/stiff-link.json"
expect_rc 4 "--resume without links runs" "$VIBOPT" --quiet --resume "$T/s.problem" --out "$T/R"
[ -f "$T/R/study/variants/stiff/results.json" ] && ok "the variant is written in place" || bad "stiff missing"

# ---- a failed variant: no figures, its reason, no link, the study's exit status ----------
expect_rc 4 "a study with a variant that cannot be analysed exits 4" \
    "$VIBOPT" "$T/s.problem" --out "$T/F"
grep -q "one-mount *failed *(no figures" "$T/out" && ok "the console row says failed, no figures" ||
    bad "console: $(grep one-mount "$T/out")"
grep -q "variant one-mount failed: .*singular" "$T/err" && ok "stderr names the variant and why" ||
    bad "stderr: $(cat "$T/err")"
python3 - "$T/F/study/study.csv" <<'PY' && ok "study.csv: empty cells, the reason, no report" || bad "study.csv row of the failed variant"
import csv, sys
rows = {r["variant"]: r for r in csv.DictReader(open(sys.argv[1]))}
r = rows["one-mount"]
assert r["status"] == "failed", r
for k in ("objective_initial", "objective_final", "evaluations", "f_min_hz", "f_max_hz",
          "min_decoupling", "max_static_deflection_m", "max_tilt_rad", "shock_utilisation",
          "transmissibility", "report"):
    assert r[k] == "", (k, r[k])
assert "singular" in r["failure"], r["failure"]
assert rows["stiff"]["report"] == "variants/stiff/report.html" and rows["stiff"]["failure"] == ""
PY
grep -q 'href="variants/one-mount/report.html"' "$T/F/study/study.html" &&
    bad "study.html links the failed variant's report" || ok "no link to a report that does not exist"
[ -e "$T/F/study/variants/one-mount/report.html" ] && bad "a report for the failed variant" || :
grep -q "one-mount: .*singular" "$T/F/study/study.html" && ok "study.html gives the reason" ||
    bad "study.html lacks the reason"

# ---- variant.txt: empty for a figure that does not apply, read back as absent -----------
expect_rc 0 "a study of analysis-only variants" "$VIBOPT" --quiet "$T/good.problem" --out "$T/G"
grep -q "^objective_initial=$" "$T/G/study/variants/stiff/variant.txt" &&
    ok "variant.txt: an absent figure is empty" || bad "variant.txt: $(grep objective "$T/G/study/variants/stiff/variant.txt")"
cp "$T/G/study/study.csv" "$T/first.csv"
expect_rc 0 "the same study resumed" "$VIBOPT" --quiet --resume "$T/good.problem" --out "$T/G"
grep -q ",1,variants/stiff/report.html" "$T/G/study/study.csv" || bad "stiff was not kept"
cut -d, -f1-20 "$T/first.csv" >"$T/a" && cut -d, -f1-20 "$T/G/study/study.csv" >"$T/b"
cmp -s "$T/a" "$T/b" && ok "kept variants show the same figures (absent ones stay empty)" ||
    { bad "resumed figures differ"; diff "$T/a" "$T/b"; }

# ---- stale stages of dead processes are removed, live ones kept --------------------------
mkdir -p "$T/st"
"$VIBOPT" --quiet --analyze "$PRISM" --out "$T/st/o" || bad "first run into st/o"
sleep 30 &
live=$!
sh -c 'exit 0' &
dead=$!
wait $dead
host=$(hostname)
mkdir "$T/st/.o.new.$dead" "$T/st/.o.new.$dead.$host" "$T/st/.o.new.$live" \
    "$T/st/.o.new.$live.$host" "$T/st/.o.new.$dead.another-host" "$T/st/.p.new.$dead"
echo half >"$T/st/.o.new.$dead.$host/results.json"
expect_rc 0 "a run into st/o" "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/st/o"
[ ! -e "$T/st/.o.new.$dead" ] && [ ! -e "$T/st/.o.new.$dead.$host" ] &&
    ok "the stages of a dead process are removed" || bad "stale stages left: $(ls -a "$T/st")"
[ -d "$T/st/.o.new.$live" ] && [ -d "$T/st/.o.new.$live.$host" ] &&
    ok "the stages of a live process stay" || bad "a live process's stage was removed"
[ -d "$T/st/.o.new.$dead.another-host" ] && [ -d "$T/st/.p.new.$dead" ] &&
    ok "another host's stage and another directory's stay" || bad "removed a stage not ours"
# and the temporaries a killed study left in the directories it writes directly
for f in ".results.json.tmp.$dead" ".results.json.tmp.$dead.$host" ".report.md.tmp.$live.$host"; do
    echo half >"$T/R/study/variants/stiff/$f"
done
echo half >"$T/R/study/.study.csv.tmp.$dead.$host"
echo half >"$T/R/study/.study.csv.tmp.$dead.another-host"
expect_rc 4 "the study resumed over a killed run's temporaries" "$VIBOPT" --quiet --resume "$T/s.problem" --out "$T/R"
[ ! -e "$T/R/study/variants/stiff/.results.json.tmp.$dead" ] &&
    [ ! -e "$T/R/study/variants/stiff/.results.json.tmp.$dead.$host" ] &&
    [ ! -e "$T/R/study/.study.csv.tmp.$dead.$host" ] &&
    ok "the temporaries of a dead process are removed" || bad "stale temporaries left: $(ls -a "$T/R/study" "$T/R/study/variants/stiff")"
[ -f "$T/R/study/variants/stiff/.report.md.tmp.$live.$host" ] && [ -f "$T/R/study/.study.csv.tmp.$dead.another-host" ] &&
    ok "a live process's and another host's temporaries stay" || bad "removed a temporary not ours"
rm -f "$T/R/study/variants/stiff/.report.md.tmp.$live.$host" "$T/R/study/.study.csv.tmp.$dead.another-host"
kill $live 2>/dev/null
rm -rf "$T/st"/.o.new.*
for d in 0.05 0.1 0.2 0.3; do
    "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/st/o" &
    pid=$!; sleep $d; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
done
"$VIBOPT" --quiet --analyze --no-plots "$PRISM" --out "$T/st/o" || bad "the run after the kills"
[ -z "$(ls -A "$T/st" | grep '^\.o\.new\.')" ] && ok "no stage of a killed run is left" ||
    bad "stages left: $(ls -a "$T/st")"

# ---- I/O failures: exit 5, the file named, the previous results kept --------------------
"$VIBOPT" --quiet --analyze "$PRISM" --out "$T/io" || bad "first run into io"
cp "$T/io/results.json" "$T/io-before.json"
# a file-size limit makes every write past 20 blocks fail (EFBIG), as a full disk does
(trap '' XFSZ; ulimit -f 20; exec "$VIBOPT" --quiet --analyze problems/engine.problem --out "$T/io") \
    >"$T/out" 2>"$T/err"
rc=$?
[ "$rc" = 5 ] && ok "a write that fails exits 5" || bad "exit $rc, wanted 5: $(cat "$T/err")"
grep -q "$T/io/[a-z-]*\.[a-z]*: write failed: File too large" "$T/err" &&
    ok "the message names the file where it was to go" || bad "message: $(cat "$T/err")"
grep -q "\.new\." "$T/err" && bad "the message names the stage, not the file"
cmp -s "$T/io/results.json" "$T/io-before.json" && ok "the previous results stay" ||
    bad "the previous results changed"
# a full disk: a 64 KiB tmpfs (needs root and mount; otherwise said and skipped)
mkdir -p "$T/full"
if mount -t tmpfs -o size=64k tmpfs "$T/full" 2>/dev/null; then
    expect_rc 5 "a full disk exits 5" "$VIBOPT" --quiet --analyze "$PRISM" --out "$T/full/o"
    grep -q "$T/full/o/.*: write failed: No space left on device" "$T/err" &&
        ok "the message names the file" || bad "message: $(cat "$T/err")"
    [ -z "$(ls -A "$T/full")" ] && ok "nothing is left on the full disk" || bad "left: $(ls -A "$T/full")"
    umount "$T/full"
else
    echo "  skipped: a full tmpfs (mount -t tmpfs needs root here); the file-size limit above stands in"
fi
# the loser of two writers racing for one directory: a preloaded rename() lets the other
# writer's directory appear just before vibopt renames its stage into place
if command -v cc >/dev/null 2>&1; then
    cat >"$T/race.c" <<'EOF'
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
int rename(const char *from, const char *to)
{
    int (*real)(const char *, const char *) = (int (*)(const char *, const char *))dlsym(RTLD_NEXT, "rename");
    const char *base = strrchr(from, '/');
    base = base ? base + 1 : from;
    if (!strncmp(base, ".won.new.", 9)) { /* the stage itself, not a file inside it */
        char path[4096];
        mkdir(to, 0777);
        snprintf(path, sizeof path, "%s/results.json", to);
        FILE *f = fopen(path, "w");
        if (f) { fputs("{}\n", f); fclose(f); }
    }
    return real(from, to);
}
EOF
    if cc -shared -fPIC -o "$T/race.so" "$T/race.c" -ldl 2>"$T/cc.err"; then
        LD_PRELOAD="$T/race.so" "$VIBOPT" --quiet --analyze --no-plots "$PRISM" --out "$T/won" \
            >"$T/out" 2>"$T/err"
        rc=$?
        [ "$rc" = 5 ] && ok "the loser of a race exits 5" || bad "exit $rc, wanted 5: $(cat "$T/err")"
        grep -q "won: cannot rename into place: .*another run wrote it meanwhile" "$T/err" &&
            ok "the loser's message names the directory" || bad "message: $(cat "$T/err")"
        [ "$(cat "$T/won/results.json")" = "{}" ] && ok "the winner's results stay" || bad "winner's results changed"
    else
        bad "cannot build the rename shim: $(cat "$T/cc.err")"
    fi
else
    echo "  skipped: the race (no C compiler to build the rename shim)"
fi

# ---- at most 10000 study variants (README, Limits), read in linear time -------------------
python3 - "$T" <<'PY'
import sys
head = open(sys.argv[1] + "/good.problem").read().split("study:")[0]
for n in (10000, 10001):
    with open("%s/v%d.problem" % (sys.argv[1], n), "w") as f:
        f.write(head + "study:\n  variants:\n")
        for i in range(n):
            f.write('    - {name: v%d, set: {"mounts[m1].stiffness": [%d, 1e5, 2e5]}}\n' % (i, 100000 + i))
PY
# (a guard, not a measurement: quadratic reading took minutes; make bench times it)
to=; command -v timeout >/dev/null 2>&1 && to="timeout 120"
expect_rc 0 "--check of 10000 variants" $to "$VIBOPT" --check --quiet "$T/v10000.problem"
expect_rc 1 "--check of 10001 variants is refused" "$VIBOPT" --check --quiet "$T/v10001.problem"
grep -q "v10001.problem:[0-9]*:[0-9]*: study.variants: too many entries: 10001 (at most 10000" "$T/err" &&
    ok "the refusal names FILE:LINE:COLUMN and the key" || bad "message: $(cat "$T/err")"

[ "$fails" = 0 ] && echo "files.sh: all passed" || { echo "files.sh: $fails failed"; exit 1; }
