#!/bin/sh
# cxx_headers.sh: every public header stands alone, as C++ (g++ -std=c++11, extern "C": its
# functions keep their C names) and as C (cc -std=c11 -pedantic), warnings as errors; and a
# C++ program that calls through a header links against libvibopt.a (a header without
# extern "C" would ask for a mangled name).
# usage: sh tests/cli/cxx_headers.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. tests/cli/common.shlib
CXX=${CXX:-g++}
CC=${CC:-cc}

for h in include/vibopt.h include/vibopt/*.h; do
    name=${h#include/}
    printf '#include "%s"\n' "$name" >"$T/one.cc"
    if $CXX -std=c++11 -fsyntax-only -Wall -Wextra -Werror -Iinclude "$T/one.cc" 2>"$T/err"; then
        ok "$name alone as C++11"
    else
        bad "$name alone as C++11: $(head -3 "$T/err")"
    fi
    cp "$T/one.cc" "$T/one.c"
    if $CC -std=c11 -pedantic -fsyntax-only -Wall -Wextra -Werror -Iinclude "$T/one.c" 2>"$T/err"; then
        ok "$name alone as C11"
    else
        bad "$name alone as C11: $(head -3 "$T/err")"
    fi
    # extern "C": every function the header declares keeps its C name in C++
    if ! grep -q 'extern "C"' "$h" && grep -q 'VIBOPT_API' "$h"; then
        bad "$name declares functions without extern \"C\""
    fi
done

# a call through vibopt/run.h (the header that had no extern "C") links from C++
if [ -f libvibopt-report.a ] && [ -f libvibopt.a ]; then
    cat >"$T/run.cc" <<'PROG'
#include "vibopt/run.h"
int main() { return vibopt_pipeline_run(nullptr) == VIBOPT_EARG ? 0 : 1; }
PROG
    libs=$(pkg-config --libs nlopt lapacke openblas libfyaml gsl plplot 2>/dev/null)
    if $CXX -std=c++11 -Iinclude "$T/run.cc" -o "$T/run" libvibopt-report.a libvibopt.a $libs \
        -lsundials_cvode -lsundials_sunlinsoldense -lsundials_sunmatrixdense \
        -lsundials_nvecserial -lpthread -lm 2>"$T/err" && "$T/run"; then
        ok "vibopt_pipeline_run links and runs from C++"
    else
        bad "vibopt_pipeline_run from C++: $(grep -m3 -i 'undefined\|error' "$T/err")"
    fi
fi
[ $fails = 0 ] && echo "cxx_headers.sh: all passed" || { echo "cxx_headers.sh: $fails failed"; exit 1; }
