#!/bin/sh
# jobs.sh: wall-clock speed-up of --jobs 2 over --jobs 1 (and of 2 MPI ranks over 1 when
# vibopt-mpi is built) on the multistart optimisation and the trade study (make bench; not a
# test) and on the robust example (its optimisation, and its Monte Carlo alone on 1024 points).
# The outputs are the same for every count (tests/cli/jobs.sh, tests/cli/mpi.sh).
# usage: sh tests/bench/jobs.sh ./vibopt
VIBOPT=${1:-./vibopt}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none

secs() { # wall-clock seconds of a command (outputs to $T)
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>"$T/err" || { echo "bench: failed: $*" >&2; cat "$T/err" >&2; }
    t1=$(date +%s.%N)
    echo "$t0 $t1" | awk '{printf "%.2f", $2 - $1}'
}
line() { # what, t1, t2, label, target speed-up ("" for none)
    echo "$2 $3" | awk -v w="$1" -v l="$4" -v g="$5" '{
        s = $1 / $2
        t = g == "" ? "no target" : sprintf("target >= %sx: %s", g, s >= g ? "met" : "NOT met")
        printf "  %-34s %8.2f s %8.2f s   %s %.2fx (%s)\n", w, $1, $2, l, s, t }'
}
target() { # the speed-up target of a case on two threads
    case "$1" in study) echo 1.7 ;; *) echo "" ;; esac
}

cases="problems/engine.problem:multistart-optimisation problems/engine-study.problem:study"
[ -f problems/engine-robust.problem ] && cases="$cases problems/engine-robust.problem:robust-optimisation"
# the tolerance Monte Carlo alone: engine-robust.problem's design as written on 1024 points
# (--analyze; --no-plots, since PLplot draws one plot at a time whatever the thread count)
if [ -f problems/engine-robust.problem ]; then
    sed 's/^  samples: 8$/  samples: 1024/' problems/engine-robust.problem >"$T/mc.problem"
    grep -q "samples: 1024" "$T/mc.problem" && cases="$cases $T/mc.problem:monte-carlo-1024"
fi
flags() { # the options of a case
    case "$1" in monte-carlo-*) echo "--analyze --no-plots" ;; *) echo "" ;; esac
}
# each case REPS times (VIBOPT_BENCH_JOBS_REPS, default 2), --jobs 1 and 2 alternating so
# that a slow minute of this virtual machine falls on both; the best time of each
REPS=${VIBOPT_BENCH_JOBS_REPS:-2}
best() { # the smaller of two times ("" counts as none)
    if [ -z "$1" ]; then echo "$2"; else echo "$1 $2" | awk '{print ($1 < $2) ? $1 : $2}'; fi
}
echo "parallel speed-up (wall clock, best of $REPS alternating runs; $(nproc) online CPUs; load $(cut -d' ' -f1 /proc/loadavg))"
echo "  case                                --jobs 1  --jobs 2   speed-up"
for c in $cases; do
    f=${c%%:*}; name=${c#*:}
    a=""; b=""; r=0
    while [ "$r" -lt "$REPS" ]; do
        a=$(best "$a" "$(secs "$VIBOPT" --quiet $(flags "$name") --jobs 1 "$f" --out "$T/o1")")
        b=$(best "$b" "$(secs "$VIBOPT" --quiet $(flags "$name") --jobs 2 "$f" --out "$T/o2")")
        r=$((r + 1))
    done
    line "$name" "$a" "$b" "x2 threads:" "$(target "$name")"
done
if [ -x ./vibopt-mpi ] && command -v mpirun >/dev/null 2>&1; then
    echo "  case                                1 rank    2 ranks    speed-up (--jobs 1 per rank)"
    for c in $cases; do
        f=${c%%:*}; name=${c#*:}
        a=$(secs mpirun --oversubscribe -n 1 ./vibopt-mpi --quiet $(flags "$name") --jobs 1 "$f" --out "$T/m1")
        b=$(secs mpirun --oversubscribe -n 2 ./vibopt-mpi --quiet $(flags "$name") --jobs 1 "$f" --out "$T/m2")
        line "$name" "$a" "$b" "x2 ranks:"
    done
else
    echo "  (vibopt-mpi not built: make mpi for the rank counts)"
fi
