#!/bin/sh
# install.sh: `make install` into a staged prefix gives what a new user needs: the command,
# the manual pages in their sections (vibopt(1), libvibopt(3), vibopt-problem(5),
# vibopt-results(5), vibopt-internals(7)) and the results schema, static and shared
# libraries (with their SONAME), headers and relocatable .pc files; libvibopt(3)'s example
# and the README's build against it with pkg-config and run, and a program that only
# analyses links no PLplot.
# usage: sh tests/cli/install.sh   (from the repository root, after make)
cd "$(dirname "$0")/../.." || exit 1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "  ok: $1"; }
bad() { echo "  FAIL: $1"; fails=$((fails + 1)); }
CC=${CC:-cc}
PKG_CONFIG=${PKG_CONFIG:-pkg-config}
MAKE=${MAKE:-make}

if $MAKE --no-print-directory -s install DESTDIR="$T/stage" PREFIX=/usr/local >"$T/log" 2>&1; then
    ok "make install DESTDIR=... PREFIX=/usr/local"
else
    bad "make install failed"; cat "$T/log"; exit 1
fi
P=$T/stage/usr/local
L=$P/lib
for f in bin/vibopt share/man/man1/vibopt.1 share/man/man3/libvibopt.3 \
         share/man/man5/vibopt-problem.5 share/man/man5/vibopt-results.5 \
         share/man/man7/vibopt-internals.7 share/vibopt/vibopt-results.schema.json \
         include/vibopt.h include/vibopt/problem.h \
         lib/libvibopt.a lib/libvibopt-report.a lib/libvibopt.so.0.1.0 lib/libvibopt.so.0 \
         lib/libvibopt.so lib/libvibopt-report.so.0 lib/libvibopt-report.so \
         lib/pkgconfig/vibopt.pc lib/pkgconfig/vibopt-report.pc; do
    [ -e "$P/$f" ] && ok "installed $f" || bad "missing $f"
done
# man finds every page in the staged tree, and the installed internals page has its map
for pg in vibopt libvibopt vibopt-problem vibopt-results vibopt-internals; do
    MANPATH="$P/share/man" man -w "$pg" >/dev/null 2>&1 || bad "man -w $pg in the staged prefix"
done
grep -q 'src/model/parse.c' "$P/share/man/man7/vibopt-internals.7" ||
    bad "the installed vibopt-internals(7) has no map of the sources"
cmp -s "$P/share/vibopt/vibopt-results.schema.json" src/cli/vibopt-results.schema.json ||
    bad "the installed schema differs from src/cli/vibopt-results.schema.json"
[ "$(readlink "$L/libvibopt.so")" = libvibopt.so.0 ] || bad "libvibopt.so -> libvibopt.so.0"
readelf -d "$L/libvibopt.so.0.1.0" | grep -q 'SONAME.*\[libvibopt\.so\.0\]' \
    && ok "SONAME libvibopt.so.0" || bad "libvibopt.so.0.1.0 has no SONAME libvibopt.so.0"
readelf -d "$L/libvibopt-report.so.0.1.0" | grep -q 'SONAME.*\[libvibopt-report\.so\.0\]' \
    && ok "SONAME libvibopt-report.so.0" || bad "libvibopt-report has no SONAME"
readelf -d "$L/libvibopt.so.0.1.0" | grep -q 'NEEDED.*plplot' && bad "libvibopt.so needs PLplot"
# besides the API, libvibopt.so exports exactly the private vo_ symbols libvibopt-report.so
# calls (libvibopt(3), PRIVATE SYMBOLS; tests/cli/solink.sh)
nm -D --defined-only "$L/libvibopt.so.0.1.0" | awk '{print $3}' | grep -v '^vibopt_' | sort >"$T/leak"
nm -D --undefined-only "$L/libvibopt-report.so.0.1.0" | awk '{print $2}' | grep '^vo_' | sort >"$T/private"
cmp -s "$T/leak" "$T/private" || { bad "libvibopt.so exports non-vibopt_ symbols libvibopt-report does not call"; diff "$T/leak" "$T/private" | head; }

# pkg-config from the staged prefix (the .pc files locate it from their own directory)
export PKG_CONFIG_PATH="$L/pkgconfig"
flags=$($PKG_CONFIG --cflags --libs vibopt) || bad "pkg-config vibopt"
sflags=$($PKG_CONFIG --cflags --libs --static vibopt) || bad "pkg-config --static vibopt"
case "$flags $sflags" in *plplot*) bad "vibopt.pc brings PLplot: $flags $sflags" ;; esac
case "$flags" in *"-I$P/include"*|*"-I$L/pkgconfig/../../include"*) ok "pkg-config vibopt: $flags" ;;
    *) bad "pkg-config vibopt does not point into the staged prefix: $flags" ;; esac
$PKG_CONFIG --libs --static vibopt-report | grep -q plplot || bad "vibopt-report.pc lacks PLplot"

# libvibopt(3)'s example sweep.c (as the Makefile extracts it for tests/test_api.c)
sh tests/tools/man_example.sh src/cli/libvibopt.3 sweep.c >"$T/sweep.c"
[ -s "$T/sweep.c" ] || bad "libvibopt(3)'s example sweep.c not found"
# shellcheck disable=SC2086
if $CC -std=c11 -Wall -Wextra -Werror "$T/sweep.c" -o "$T/sweep" $flags 2>"$T/err"; then
    ok "sweep.c example builds against the shared library"
else
    bad "sweep.c example does not build: $flags"; cat "$T/err"
fi
readelf -d "$T/sweep" 2>/dev/null | grep -q 'NEEDED.*\[libvibopt\.so\.0\]' || bad "sweep needs libvibopt.so.0"
readelf -d "$T/sweep" 2>/dev/null | grep -q 'NEEDED.*plplot' && bad "an analysis program links PLplot"
if LD_LIBRARY_PATH="$L" "$T/sweep" problems/engine.problem front-left >"$T/out" 2>"$T/err"; then
    ok "sweep.c example runs"
else
    bad "sweep.c example failed"; cat "$T/err"
fi
[ "$(grep -c '^front-left kw ' "$T/out")" = 50 ] || bad "the sweep printed 50 steps"
grep -q '^LN_COBYLA, [0-9]* evaluations' "$T/out" || bad "the example optimised with LN_COBYLA"
LD_LIBRARY_PATH="$L" "$T/sweep" problems/engine.problem nowhere >/dev/null 2>&1
[ $? = 1 ] || bad "sweep.c example: unknown mount exits 1"

# the README's program, against the shared library
awk '/^## The library in ten lines/ {s = 1} s && /^```c$/ {c = 1; next} c && /^```$/ {exit} c {print}' \
    README.md >"$T/modes.c"
# shellcheck disable=SC2086
if [ -s "$T/modes.c" ] && $CC -std=c11 -Wall -Wextra -Werror "$T/modes.c" -o "$T/modes" $flags 2>"$T/err" &&
   LD_LIBRARY_PATH="$L" "$T/modes" problems/prism.problem >"$T/out4" 2>"$T/err" &&
   [ "$(grep -c '^mode [1-6]: ' "$T/out4")" = 6 ]; then
    ok "the README's program builds and prints the prism's six modes"
else
    bad "the README's program"; cat "$T/err"
fi

# the same, linked statically against libvibopt.a
static=$(printf '%s\n' "$sflags" | sed "s|-lvibopt\\b|$L/libvibopt.a|")
# shellcheck disable=SC2086
if $CC -std=c11 "$T/sweep.c" -o "$T/sweep-static" $static 2>"$T/err" &&
   "$T/sweep-static" problems/engine.problem front-left >"$T/out2" 2>&1 &&
   cmp -s "$T/out" "$T/out2"; then
    ok "sweep.c example, static, same output"
else
    bad "sweep.c example against libvibopt.a"; cat "$T/err"
fi
readelf -d "$T/sweep-static" 2>/dev/null | grep -q 'NEEDED.*libvibopt' && bad "static build needs libvibopt.so"

# C++: the headers declare C linkage (skipped without a C++ compiler)
CXX=${CXX:-c++}
if command -v "$CXX" >/dev/null 2>&1; then
    printf '#include <vibopt.h>\n#include <cstdio>\nint main() { std::puts(vibopt_version()); return 0; }\n' >"$T/cxx.cc"
    # shellcheck disable=SC2086
    if "$CXX" "$T/cxx.cc" -o "$T/cxx" $flags 2>"$T/err" && LD_LIBRARY_PATH="$L" "$T/cxx" >/dev/null; then
        ok "a C++ program links against libvibopt (extern \"C\")"
    else
        bad "C++ program against libvibopt"; cat "$T/err"
    fi
fi

# the report library: its own .pc and shared library
cat >"$T/rep.c" <<'C'
#include <stdio.h>
#include <vibopt.h>
int main(void)
{
    vibopt_study_free(NULL); /* from libvibopt-report */
    printf("%s\n", vibopt_version());
    return 0;
}
C
rflags=$($PKG_CONFIG --cflags --libs vibopt-report)
# shellcheck disable=SC2086
if $CC -std=c11 "$T/rep.c" -o "$T/rep" $rflags 2>"$T/err" && LD_LIBRARY_PATH="$L" "$T/rep" >"$T/out3"; then
    ok "a report program builds with pkg-config vibopt-report"
else
    bad "report program: $rflags"; cat "$T/err"
fi

# uninstall removes every file install put there
$MAKE --no-print-directory -s uninstall DESTDIR="$T/stage" PREFIX=/usr/local >"$T/log" 2>&1 ||
    bad "make uninstall failed"
left=$(find "$T/stage" ! -type d | head -5)
[ -z "$left" ] && ok "make uninstall removes everything" || bad "left after uninstall: $left"

if [ "$fails" -ne 0 ]; then
    echo "install.sh: $fails failure(s)"; exit 1
fi
echo "install.sh: ok"
