#!/bin/sh
# docnames.sh: every vibopt_* name the public headers' comments, README.md and the man pages
# mention exists (declared in include/ or exported by the shared libraries), every VIBOPT_API
# function is exported, and every source file's first line says what it is for; then the
# checker itself fails on a planted stale name and a planted undocumented file.
# usage: sh tests/cli/docnames.sh [VIBOPT]   (from the repository root, after make libs)
cd "$(dirname "$0")/../.." || exit 1
check=tests/tools/docnames.py
libs="libvibopt.so libvibopt-report.so"
for l in $libs; do [ -f "$l" ] || { echo "docnames.sh: $l missing (make libs)"; exit 1; }; done
python3 "$check" . $libs || exit 1

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/include/vibopt" "$tmp/src/core"
printf '/* vibopt.h: x */\n/* vibopt_planted_stale(): gone */\nVIBOPT_API int vibopt_real(void);\n' \
    >"$tmp/include/vibopt.h"
printf 'int vibopt_real(void) { return 0; }\n' >"$tmp/src/core/x.c"
printf '.TH X 1\nvibopt_real and vibopt_planted_man\n' >"$tmp/x.1"
cc -shared -fPIC -o "$tmp/lib.so" "$tmp/src/core/x.c"
if python3 "$check" "$tmp" "$tmp/lib.so" 2>"$tmp/err"; then
    echo "docnames.sh: the planted offences were not found"; exit 1
fi
for want in "include/vibopt.h:2: vibopt_planted_stale" "x.1:2: vibopt_planted_man" \
            "src/core/x.c:1: does not start"; do
    grep -q "$want" "$tmp/err" || { echo "docnames.sh: missed: $want"; cat "$tmp/err"; exit 1; }
done
echo "docnames.sh: ok"
