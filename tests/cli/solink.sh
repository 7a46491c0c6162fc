#!/bin/sh
# solink.sh: libvibopt-report.so is linked against libvibopt.so (NEEDED libvibopt.so.0) and
# carries no copy of it: it defines none of libvibopt's exported symbols, dynamic or hidden;
# libvibopt.so exports the API and, privately, exactly the vo_ symbols libvibopt-report.so
# calls (libvibopt(3), PRIVATE SYMBOLS); a program linked against both shared libraries runs.
# usage: sh tests/cli/solink.sh ./vibopt   (from the repository root, after make libs)
VIBOPT=${1:-./vibopt}
. tests/cli/common.shlib
CC=${CC:-cc}
CORE=$(ls libvibopt.so.[0-9]*.[0-9]*.[0-9]* 2>/dev/null | head -1)
REP=$(ls libvibopt-report.so.[0-9]*.[0-9]*.[0-9]* 2>/dev/null | head -1)
if [ -z "$CORE" ] || [ -z "$REP" ]; then
    bad "no shared libraries (make libs)"
    echo "solink.sh: $fails failed"; exit 1
fi

readelf -d "$REP" | grep -q 'NEEDED.*\[libvibopt\.so\.0\]' &&
    ok "$REP needs libvibopt.so.0" || bad "$REP has no NEEDED libvibopt.so.0"

nm -D --defined-only "$CORE" | awk '{print $3}' | LC_ALL=C sort -u >"$T/core.dyn"
nm -D --defined-only "$REP" | awk '{print $3}' | LC_ALL=C sort -u >"$T/rep.dyn"
LC_ALL=C comm -12 "$T/core.dyn" "$T/rep.dyn" >"$T/both"
[ -s "$T/both" ] && { bad "$REP defines libvibopt's exported symbols: $(head -5 "$T/both" | tr '\n' ' ')"; } ||
    ok "$REP defines none of libvibopt.so's $(wc -l <"$T/core.dyn") exported symbols"
grep -v '^vibopt_' "$T/rep.dyn" >"$T/rep.other"
[ -s "$T/rep.other" ] && bad "$REP exports non-vibopt_ symbols: $(head -5 "$T/rep.other" | tr '\n' ' ')" ||
    ok "$REP exports vibopt_ symbols alone"

# no hidden copy either: no symbol of its own (local or global) is one libvibopt.so exports
nm --defined-only "$REP" | awk 'NF == 3 {print $3}' | LC_ALL=C sort -u >"$T/rep.all"
LC_ALL=C comm -12 "$T/core.dyn" "$T/rep.all" >"$T/copy"
[ -s "$T/copy" ] && bad "$REP carries a copy of: $(head -5 "$T/copy" | tr '\n' ' ')" ||
    ok "$REP carries no copy of libvibopt"

# the private exports are exactly what the report library takes from libvibopt.so
grep -v '^vibopt_' "$T/core.dyn" >"$T/private"
nm -D --undefined-only "$REP" | awk '{print $2}' | grep '^vo_' | LC_ALL=C sort -u >"$T/needed"
if cmp -s "$T/private" "$T/needed"; then
    ok "libvibopt.so's $(wc -l <"$T/private") private vo_ exports are exactly those $REP calls"
else
    bad "libvibopt.so's private exports differ from what $REP calls:"; diff "$T/private" "$T/needed" | head
fi
grep -v '^vo_' "$T/private" >"$T/odd"
[ -s "$T/odd" ] && bad "libvibopt.so exports neither vibopt_ nor vo_ symbols: $(head -5 "$T/odd" | tr '\n' ' ')"

# a program of the report library, linked against both shared libraries, runs
cat >"$T/run.c" <<'PROG'
#include <stdio.h>
#include <vibopt.h>
int main(int argc, char **argv)
{
    vibopt_problem *p = vibopt_problem_create();
    if (argc != 3 || vibopt_problem_load(p, argv[1]) != VIBOPT_OK)
        return 2;
    vibopt_pipeline_cfg cfg = {0};
    cfg.dir = argv[2];
    cfg.analyze_only = 1;
    cfg.no_plots = 1;
    vibopt_pipeline *h = vibopt_pipeline_create(p, &cfg);
    vibopt_status st = vibopt_pipeline_run(h);
    if (st != VIBOPT_OK)
        fprintf(stderr, "%s\n", vibopt_pipeline_errmsg(h));
    vibopt_pipeline_free(h);
    vibopt_problem_free(p);
    return st == VIBOPT_OK ? 0 : 1;
}
PROG
if $CC -std=c11 -Iinclude "$T/run.c" -o "$T/run" -L. -lvibopt-report -lvibopt 2>"$T/err"; then
    readelf -d "$T/run" | grep -q 'NEEDED.*libvibopt-report\.so' || bad "the program is not linked to $REP"
    if LD_LIBRARY_PATH=. "$T/run" problems/engine.problem "$T/out" && [ -s "$T/out/results.json" ] &&
        [ -s "$T/out/report.html" ]; then
        ok "a program on the two shared libraries runs the pipeline (results.json, report.html)"
    else
        bad "the pipeline through the shared libraries failed"
    fi
else
    bad "a program does not link against -lvibopt-report -lvibopt: $(head -3 "$T/err")"
fi
[ $fails = 0 ] && echo "solink.sh: all passed" || { echo "solink.sh: $fails failed"; exit 1; }
