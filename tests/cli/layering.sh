#!/bin/sh
# layering.sh: the library's objects form a pipeline (no cycle, no upward edge), and the
# checker itself fails on a planted cycle and on a planted upward edge.
set -e
cd "$(dirname "$0")/../.."
check=tests/tools/layering.py
python3 "$check" --src src build/obj core model solve design output report run study cli

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/low" "$tmp/high"
printf 'int vo_b(int);\nint vo_a(int x) { return x > 0 ? vo_b(x - 1) : 0; }\n' > "$tmp/a.c"
printf 'int vo_a(int);\nint vo_b(int x) { return vo_a(x); }\n' > "$tmp/b.c"
printf 'int vo_c(int);\nint vo_low(int x) { return vo_c(x); }\n' > "$tmp/low.c"
printf 'int vo_c(int x) { return x; }\n' > "$tmp/c.c"
cc -c "$tmp/a.c" -o "$tmp/low/a.o"
cc -c "$tmp/b.c" -o "$tmp/low/b.o"
if python3 "$check" "$tmp" low 2>"$tmp/err"; then
    echo "layering.sh: a planted cycle was not found" >&2; exit 1
fi
grep -q "cycle: low/a.o <-> low/b.o" "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
rm -f "$tmp"/low/*.o
cc -c "$tmp/low.c" -o "$tmp/low/low.o"
cc -c "$tmp/c.c" -o "$tmp/high/c.o"
if python3 "$check" "$tmp" low high 2>"$tmp/err"; then
    echo "layering.sh: a planted upward edge was not found" >&2; exit 1
fi
grep -q "upward edge: low/low.o uses vo_c of high/c.o" "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
echo "layering.sh: ok"
