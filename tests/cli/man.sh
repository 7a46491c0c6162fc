#!/bin/sh
# man.sh: the manual page src/cli/vibopt.1 renders with man-db without warnings and lists
# every option of `vibopt --help`.
# usage: sh tests/cli/man.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
PAGE=${MANPAGE:-src/cli/vibopt.1}

if ! command -v man >/dev/null 2>&1; then
    echo "  FAIL: 'man' is not installed: this check needs man-db (Debian package man-db;"
    echo "        the Makefile's deps should install it: apt-get install man-db)"
    exit 1
fi
export MANWIDTH=80 MANPAGER=cat PAGER=cat LC_ALL=C

if man -l "$PAGE" >"$T/page" 2>"$T/err" && [ -s "$T/page" ]; then
    ok "man -l $PAGE renders"
else
    bad "man -l $PAGE does not render"; cat "$T/err"
fi
man --warnings -l "$PAGE" 2>"$T/warn" >/dev/null
if [ -s "$T/warn" ]; then bad "man --warnings reports:"; cat "$T/warn"; else ok "no warnings"; fi
grep -q "^NAME" "$T/page" || bad "the page has a NAME section"
for s in SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS" FILES EXAMPLES "SEE ALSO"; do
    grep -q "^$s" "$T/page" || bad "the page has a $s section"
done

# the options column of the usage text: lines starting with blanks and a dash
"$VIBOPT" --help >"$T/help" || bad "vibopt --help"
opts=$(sed -n 's/^ \{1,\}\(-[^ ]*\( [A-Z][A-Z]*\)\{0,1\}\(, -[^ ]*\)*\).*/\1/p' "$T/help" |
       grep -o -- '-[-a-zA-Z0-9]*')
[ -n "$opts" ] || bad "no options found in vibopt --help"
sed -n '/^OPTIONS/,/^[A-Z]/p' "$T/page" >"$T/options"
before=$fails
for o in $opts; do
    if grep -qE -- "(^|[^-a-zA-Z0-9])$o([^-a-zA-Z0-9]|\$)" "$T/options"; then :; else
        bad "option $o of --help is missing from the page's OPTIONS"
    fi
done
[ -n "$opts" ] && [ "$fails" = "$before" ] && ok "every option of --help is in OPTIONS ($(echo $opts | wc -w))"

[ "$fails" = 0 ] && echo "man.sh: all passed" || { echo "man.sh: $fails failed"; exit 1; }
