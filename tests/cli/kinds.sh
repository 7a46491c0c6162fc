#!/bin/sh
# kinds.sh: a new mount law kind, dynamic form or objective term makes the compiler name
# every switch that must handle it. A copy of the sources gets one more value in each enum
# (the term: one more row of VIBOPT_TERM_LIST); every file using them is compiled twice, with -Wswitch (in -Wall: switches without `default:`) and
# with -Wswitch-enum (every switch over the enum, default or not). The two must flag the
# same places -- a switch whose `default:` would swallow the new kind is the offence -- and
# the places the kinds' properties are decided must be among them.
# usage: sh tests/cli/kinds.sh [VIBOPT]   (from the repository root; VIBOPT unused)
cd "$(dirname "$0")/../.." || exit 1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
cp -r src include "$tmp"/ || exit 1
sed -i 's|^\(    VO_LAW_SNUBBER\)\( *\)/\*|\1, VO_LAW_PLANTED\2/*|' "$tmp/src/model/law.h"
sed -i 's|^\(    VO_DYN_AMPL\)\( *\)/\*|\1, VO_DYN_PLANTED\2/*|' "$tmp/src/model/dynamic.h"
sed -i 's|^\(      "isolation term, rms ground force / as written", "-")\)$|\1 \\\
    X(VIBOPT_TERM_PLANTED, planted, NULL, "planted term", "-")|' "$tmp/include/vibopt/terms.h"
grep -q VO_LAW_PLANTED "$tmp/src/model/law.h" && grep -q VO_DYN_PLANTED "$tmp/src/model/dynamic.h" &&
    grep -q VIBOPT_TERM_PLANTED "$tmp/include/vibopt/terms.h" || {
    echo "kinds.sh: could not plant a kind (the enums' last lines changed?)"; exit 1; }

CFLAGS_K="-std=c11 -D_POSIX_C_SOURCE=200809L -DVIBOPT_BUILD -I$tmp/include -I$tmp/src \
$(pkg-config --cflags nlopt lapacke openblas libfyaml gsl plplot)"
files=$(cd "$tmp" && grep -rl 'VO_LAW_\|VO_DYN_\|VIBOPT_TERM_' src --include='*.c' | grep -v '_source\.c$' | sort)
# flagged FLAG: "file function value" for every unhandled planted value the compiler names
flagged() {
    for f in $files; do
        LC_ALL=C cc $CFLAGS_K "$1" -fsyntax-only "$tmp/$f" 2>&1 |
            awk -v f="$f" '/In function/ { fn = $NF; gsub(/[^A-Za-z0-9_]/, "", fn) }
                 /not handled in switch/ { v = $0; sub(/.*value ./, "", v); sub(/. not.*/, "", v)
                                           if (v ~ /_PLANTED$/) print f, fn, v }'
    done | sort -u
}
flagged -Wswitch >"$tmp/switch"
flagged -Wswitch-enum >"$tmp/enum"
if cmp -s "$tmp/switch" "$tmp/enum"; then
    echo "  ok: every switch over a kind has no default ($(wc -l <"$tmp/enum") places)"
else
    echo "  FAIL: switches whose default: hides a new kind (flagged by -Wswitch-enum only):"
    comm -13 "$tmp/switch" "$tmp/enum" | sed 's/^/    /'
    fails=$((fails + 1))
fi
for want in "src/model/law.c vo_law_force VO_LAW_PLANTED" \
            "src/model/law.c vo_law_slope0 VO_LAW_PLANTED" \
            "src/model/plausible.c law_reach VO_LAW_PLANTED" \
            "src/model/dynamic.c vo_dyn_g VO_DYN_PLANTED" \
            "src/model/dynamic.c vo_dyn_depends_on_f VO_DYN_PLANTED" \
            "src/model/dynamic.c vo_dyn_storage_static VO_DYN_PLANTED" \
            "src/model/parse_design.c term_options VIBOPT_TERM_PLANTED"; do
    if grep -qx "$want" "$tmp/switch"; then
        echo "  ok: a new kind is named in ${want% *}"
    else
        echo "  FAIL: a new kind passes silently through ${want% *}"
        fails=$((fails + 1))
    fi
done
[ "$fails" = 0 ] && echo "kinds.sh: ok" || { echo "kinds.sh: $fails failed"; exit 1; }
