#!/bin/sh
# version.sh: the version is written once (include/vibopt/status.h's VIBOPT_VERSION_MAJOR/
# MINOR/PATCH) and every other place says the same: vibopt_version(), vibopt_version_number(),
# VIBOPT_VERSION_NUMBER, vibopt --version, the Makefile's VERSION (the shared library's name
# and vibopt.pc).
# usage: sh tests/cli/version.sh ./vibopt   (from the repository root, after make vibopt libs)
VIBOPT=${1:-./vibopt}
. tests/cli/common.shlib
CC=${CC:-cc}

cat >"$T/v.c" <<'PROG'
#include <stdio.h>
#include "vibopt/status.h"
int main(void)
{
    printf("%d.%d.%d %s %d %d\n", VIBOPT_VERSION_MAJOR, VIBOPT_VERSION_MINOR,
           VIBOPT_VERSION_PATCH, vibopt_version(), vibopt_version_number(),
           VIBOPT_VERSION_NUMBER);
    return 0;
}
PROG
if $CC -std=c11 -Iinclude "$T/v.c" -o "$T/v" libvibopt.a 2>"$T/cc.err"; then
    set -- $("$T/v")
    macros=$1 str=$2 num=$3 hnum=$4
    [ "$macros" = "$str" ] && ok "vibopt_version() $str is the macros' $macros" ||
        bad "vibopt_version() $str, the macros $macros"
    IFS=. read -r ma mi pa <<EOT
$macros
EOT
    want=$((ma * 10000 + mi * 100 + pa))
    [ "$num" = "$want" ] && [ "$hnum" = "$want" ] &&
        ok "vibopt_version_number() $num = VIBOPT_VERSION_NUMBER = MAJOR*10000 + MINOR*100 + PATCH" ||
        bad "vibopt_version_number() $num, VIBOPT_VERSION_NUMBER $hnum, wanted $want"
    cli=$("$VIBOPT" --version)
    [ "$cli" = "vibopt $macros" ] && ok "vibopt --version: $cli" || bad "vibopt --version: '$cli', wanted vibopt $macros"
    mk=$(make -s --no-print-directory print-version)
    [ "$mk" = "$macros" ] && ok "the Makefile's VERSION $mk" || bad "the Makefile's VERSION '$mk', the header's $macros"
    [ -f "libvibopt.so.$macros" ] && ok "libvibopt.so.$macros" || bad "no libvibopt.so.$macros (make libs)"
    if [ -f vibopt.pc ]; then
        grep -qx "Version: $macros" vibopt.pc && ok "vibopt.pc Version: $macros" || bad "vibopt.pc: $(grep Version vibopt.pc)"
    fi
else
    bad "the version macros and functions do not compile: $(cat "$T/cc.err")"
fi
[ $fails = 0 ] && echo "version.sh: all passed" || { echo "version.sh: $fails failed"; exit 1; }
