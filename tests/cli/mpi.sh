#!/bin/sh
# mpi.sh: vibopt-mpi (make mpi) under `mpirun -n 3` writes what vibopt writes (contract 9: a
# multistart, a study, a robust optimisation and its Monte Carlo),
# a rank that cannot read the problem stops every rank with its message (no hang),
# --resume continues a study under MPI from the variants a run left, and after a rank is
# killed the others say which variants are kept and that --resume continues.
# usage: sh tests/cli/mpi.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
MPI=./vibopt-mpi
# OpenMPI refuses root without being told (this machine's tests run as root)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# no network probing in a container: ranks on one host talk through shared memory
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
if ! command -v mpirun >/dev/null 2>&1 || ! command -v mpicc >/dev/null 2>&1; then
    bad "OpenMPI (mpicc, mpirun) is missing: make deps installs it"
    echo "mpi.sh: $fails failed"; exit 1
fi
make --no-print-directory mpi >"$T/make.out" 2>&1 && [ -x "$MPI" ] && ok "make mpi builds vibopt-mpi" ||
    { bad "make mpi"; cat "$T/make.out"; echo "mpi.sh: $fails failed"; exit 1; }
run_mpi() { timeout 300 mpirun --oversubscribe -n "$@"; }

# quick versions of the examples: the same keys, smaller budgets
sed -e 's/max_evaluations: 20000/max_evaluations: 1500/' -e 's/starts: 16/starts: 4/' \
    -e 's/max_evaluations: 300/max_evaluations: 80/' problems/engine-study.problem >"$T/study.problem"
sed -e 's/max_evaluations: 20000/max_evaluations: 3000/' problems/engine.problem >"$T/engine.problem"

# every file of $1 in $2, byte-identical
same_tree() {
    (cd "$1" && find . -type f | sort) >"$T/f1"; (cd "$2" && find . -type f | sort) >"$T/f2"
    cmp -s "$T/f1" "$T/f2" || { diff "$T/f1" "$T/f2"; return 1; }
    while read -r f; do
        cmp -s "$1/$f" "$2/$f" || { echo "  differs: $f"; return 1; }
    done <"$T/f1"
}

for prob in "$T/engine.problem" "$T/study.problem" problems/engine-robust.problem; do
    name=$(basename "$prob" .problem)
    rm -rf "$T/out"; "$VIBOPT" --quiet --jobs 1 "$prob" --out "$T/out"; mv "$T/out" "$T/$name-serial"
    rm -rf "$T/out"; run_mpi 3 "$MPI" --quiet --jobs 1 "$prob" --out "$T/out" >"$T/mpi.out" 2>&1
    rc=$?
    [ $rc = 0 ] || { bad "$name: mpirun -n 3 exit $rc"; cat "$T/mpi.out"; }
    mv "$T/out" "$T/$name-mpi" 2>/dev/null
    same_tree "$T/$name-serial" "$T/$name-mpi" && ok "$name: mpirun -n 3 vibopt-mpi writes what vibopt writes" ||
        bad "$name: the MPI run's files differ"
done
rm -rf "$T/out"; run_mpi 2 "$MPI" --quiet --jobs 2 "$T/study.problem" --out "$T/out" >"$T/mpi.out" 2>&1
mv "$T/out" "$T/study-mpi2" 2>/dev/null
same_tree "$T/study-serial" "$T/study-mpi2" && ok "study: 2 ranks of 2 threads write the same" ||
    bad "study: 2 ranks of 2 threads differ"

# rank 0 speaks: a warning of the analysis (an operating point at a curve's knot) and the
# infeasible ending are said as often as a serial run says them, not once per rank
cat >"$T/speak.problem" <<'EOF'
vibopt: 1
name: speak
bodies:
  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 10, Izz: 10, Ixy: 0, Ixz: 0, Iyz: 0}}
mounts:
  - {name: m1, body: b, position: [0.3, 0.3, 0], stiffness: [10000, 10000, 30000],
     curves: {w: [[-0.1, -2000], [0, 0], [0.1, 4000]]}}
  - {name: m2, body: b, position: [0.3, -0.3, 0], stiffness: [10000, 10000, 30000]}
  - {name: m3, body: b, position: [-0.3, 0.3, 0], stiffness: [10000, 10000, 30000]}
  - {name: m4, body: b, position: [-0.3, -0.3, 0], stiffness: [10000, 10000, 30000]}
loads:
  - {name: rest, force: [0, 0, 0]}
operating_point: rest
design:
  variables:
    - {name: k, mounts: [m2, m3, m4], param: stiffness.scale, min: 0.5, max: 2}
  objective: {decoupling: {weight: 1}}
  constraints: {frequency: {min: 100 Hz}}
  optimizer: {max_evaluations: 20, starts: 2, seed: 1}
EOF
rm -rf "$T/out"; "$VIBOPT" --quiet --jobs 1 "$T/speak.problem" --out "$T/out" 2>"$T/speak-serial.err"
rm -rf "$T/out"; run_mpi 2 "$MPI" --quiet --jobs 1 "$T/speak.problem" --out "$T/out" >"$T/speak-mpi.err" 2>&1
nw=$(grep -c "^vibopt: warning: speak: operating point 'rest': mount m1 axis w sits" "$T/speak-serial.err")
ni=$(grep -c "^vibopt: optimisation ended infeasible" "$T/speak-serial.err")
[ "$nw" -ge 1 ] && [ "$ni" = 1 ] && ok "the serial run warns and says infeasible" ||
    { bad "the serial run's messages"; cat "$T/speak-serial.err"; }
[ "$(grep -c "^vibopt: warning: speak: operating point 'rest': mount m1 axis w sits" "$T/speak-mpi.err")" = "$nw" ] &&
    [ "$(grep -c "^vibopt: optimisation ended infeasible" "$T/speak-mpi.err")" = 1 ] &&
    ok "under mpirun -n 2 rank 0 alone says the warning and the infeasible ending" ||
    { bad "messages repeated per rank"; cat "$T/speak-mpi.err"; }

# a rank whose copy of the problem is missing (a node without the shared filesystem):
# every rank says so and fails, and nothing is left waiting
run_mpi 2 "$MPI" --quiet problems/prism.problem --out "$T/bad" : -n 1 "$MPI" --quiet \
    "$T/nowhere/prism.problem" --out "$T/bad" >"$T/mpi.out" 2>&1
rc=$?
[ $rc != 0 ] && [ $rc != 124 ] && ok "a rank that cannot read its file fails the run (exit $rc)" ||
    bad "a failing rank: exit $rc"
[ "$(grep -c "rank 2: .*nowhere/prism.problem" "$T/mpi.out")" = 3 ] &&
    ok "every rank reports rank 2's failure" || { bad "the failure is not on every rank"; cat "$T/mpi.out"; }
[ ! -e "$T/bad" ] && ok "nothing written" || bad "a failed MPI run wrote results"
# a rank whose copy differs
sed 's/mass: 1000 kg/mass: 1001 kg/' problems/prism.problem >"$T/prism-other.problem"
cmp -s problems/prism.problem "$T/prism-other.problem" && bad "the test's copy does not differ"
run_mpi 1 "$MPI" --quiet problems/prism.problem --out "$T/bad" : -n 1 "$MPI" --quiet \
    "$T/prism-other.problem" --out "$T/bad" >"$T/mpi.out" 2>&1
rc=$?
[ $rc != 0 ] && [ $rc != 124 ] && grep -q "not rank 0's" "$T/mpi.out" &&
    ok "a rank with another copy of the file fails the run" || { bad "a differing copy: exit $rc"; cat "$T/mpi.out"; }

# --resume under MPI after a run that did not finish (one variant missing, the pages
# gone): the kept variants are not run again, the missing one is, and the files are those
# of a serial --resume from the same state
unfinished() { # the state a run that failed after the first variants leaves
    rm -rf "$T/out"; cp -r "$T/study-serial" "$T/out"
    rm -rf "$T/out/study/variants/shock-15g" "$T/out/study/study.html" "$T/out/study/study.csv"
}
unfinished
"$VIBOPT" --quiet --jobs 1 --resume "$T/study.problem" --out "$T/out"; mv "$T/out" "$T/res-serial"
unfinished
run_mpi 3 "$MPI" --quiet --jobs 1 --resume "$T/study.problem" --out "$T/out" >"$T/mpi.out" 2>&1 ||
    { bad "mpirun --resume"; cat "$T/mpi.out"; }
mv "$T/out" "$T/res-mpi"
same_tree "$T/res-serial" "$T/res-mpi" && ok "--resume under MPI writes what vibopt --resume writes" ||
    bad "--resume under MPI differs"
grep -q "^shock-15g,.*,0,variants/shock-15g/report.html" "$T/res-mpi/study/study.csv" &&
    grep -q "^low-idle,.*,1,variants/low-idle/report.html" "$T/res-mpi/study/study.csv" &&
    ok "the missing variant ran, the finished ones were kept" || { bad "what --resume kept"; cat "$T/res-mpi/study/study.csv"; }

# a rank killed in the middle of a study: mpirun ends the others, which say which variants
# are kept and that --resume continues; --resume then writes what a serial run writes
rank_pid() { # the pid of rank $1 of the run writing into $2
    for p in /proc/[0-9]*; do
        case "$(tr '\0' ' ' <"$p/cmdline")" in
        *vibopt-mpi*"$2"*) tr '\0' '\n' <"$p/environ" | grep -qx "OMPI_COMM_WORLD_RANK=$1" &&
            echo "${p#/proc/}" && return 0 ;;
        esac
    done 2>/dev/null
    return 1
}
rm -rf "$T/out"
# mpirun gives the survivors 1 s between its SIGTERM and its SIGKILL; on a loaded machine
# their watcher thread may not be scheduled in time to say what they keep: give it 10 s
export OMPI_MCA_odls_base_sigkill_timeout=10
run_mpi 3 "$MPI" --quiet --jobs 1 "$T/study.problem" --out "$T/out" >"$T/kill.out" 2>&1 &
mpirun_pid=$!
i=0   # until three variants of six have finished (or 120 s)
while [ "$(ls "$T"/out/study/variants/*/variant.txt 2>/dev/null | wc -l)" -lt 3 ] && [ $i -lt 1200 ]; do
    sleep 0.1; i=$((i + 1))
done
victim=$(rank_pid 1 "$T/out")
[ -n "$victim" ] && kill -9 "$victim"
wait $mpirun_pid
rc=$?
unset OMPI_MCA_odls_base_sigkill_timeout
if [ -z "$victim" ]; then
    bad "no rank 1 to kill (the study ended before three variants finished?)"; cat "$T/kill.out"
else
    [ $rc != 0 ] && [ $rc != 124 ] && ok "a killed rank ends the run (exit $rc)" || bad "a killed rank: exit $rc"
    grep "^vibopt: rank [02]: stopped by SIGTERM" "$T/kill.out" >"$T/said"
    [ "$(cut -d: -f2 "$T/said" | sort -u | wc -l)" = 2 ] &&
        ok "both surviving ranks say they were stopped" || { bad "the survivors' message"; cat "$T/kill.out"; }
    if grep -q "variants finished and are kept in $T/out/study/variants (.*); the same command with --resume continues from them" "$T/said"; then
        ok "they say which variants are kept and that --resume continues"
    else
        bad "the kept variants or --resume are not said"; cat "$T/said"
    fi
    listed=$(sed -n 's/.*variants (\(.*\)); the same.*/\1/p' "$T/said" | tr ',' '\n' | tr -d ' ' | sort -u)
    missing=""
    for v in $listed; do [ -f "$T/out/study/variants/$v/variant.txt" ] || missing="$missing $v"; done
    [ -n "$listed" ] && [ -z "$missing" ] && ok "every variant said kept is finished on disk" ||
        bad "said kept but not finished:$missing"
    rm -rf "$T/killed" "$T/kill-serial"; cp -r "$T/out" "$T/killed"
    "$VIBOPT" --quiet --jobs 1 --resume "$T/study.problem" --out "$T/out"   # the same state
    mv "$T/out" "$T/kill-serial"; mv "$T/killed" "$T/out"                    # resumed serially
    run_mpi 3 "$MPI" --quiet --jobs 1 --resume "$T/study.problem" --out "$T/out" >"$T/mpi.out" 2>&1 ||
        { bad "mpirun --resume after the kill"; cat "$T/mpi.out"; }
    same_tree "$T/kill-serial" "$T/out" &&
        ok "--resume under MPI after the kill writes what vibopt --resume writes" ||
        bad "--resume after the kill differs"
    for v in $listed; do
        grep -q "^$v,.*,1,variants/$v/report.html" "$T/out/study/study.csv" ||
            bad "$v was said kept but ran again"
    done
fi

[ "$fails" = 0 ] && echo "mpi.sh: all passed" || { echo "mpi.sh: $fails failed"; exit 1; }
