#!/bin/sh
# man.sh: every manual page (vibopt(1), libvibopt(3), vibopt-problem(5), vibopt-results(5)
# and the built vibopt-internals(7)) renders with man-db and with groff -ww without any
# warning and without a line wider than the 80 columns it is rendered for, has the sections
# a page needs, and vibopt(1) lists every option and every exit status of `vibopt --help`.
# usage: sh tests/cli/man.sh ./vibopt   (from the repository root)
VIBOPT=${1:-./vibopt}
. "$(dirname "$0")/common.shlib"
PAGE=${MANPAGE:-src/cli/vibopt.1}
PAGES=${MANPAGES:-"src/cli/vibopt.1 src/cli/libvibopt.3 src/cli/vibopt-python.3 src/cli/vibopt-problem.5 src/cli/vibopt-results.5 build/man/vibopt-internals.7"}

if ! command -v man >/dev/null 2>&1; then
    echo "  FAIL: 'man' is not installed: this check needs man-db (Debian package man-db;"
    echo "        the Makefile's deps should install it: apt-get install man-db)"
    exit 1
fi
export MANWIDTH=80 MANPAGER=cat PAGER=cat LC_ALL=C

for pg in $PAGES; do
    if [ ! -f "$pg" ]; then bad "$pg does not exist (make man builds vibopt-internals.7)"; continue; fi
    man --warnings -l "$pg" >"$T/r" 2>"$T/w"
    groff -man -ww -z "$pg" 2>>"$T/w"
    if [ -s "$T/w" ]; then bad "$pg: warnings:"; cat "$T/w"; else ok "$pg renders without warnings"; fi
    awk -v p="$pg" 'length > 80 { print "  FAIL: " p ": a line of " length " columns: " $0; n++ }
                    END { exit n > 0 }' "$T/r" || fails=$((fails + 1))
    for sec in NAME DESCRIPTION "SEE ALSO"; do
        grep -q "^$sec" "$T/r" || bad "$pg has no $sec section"
    done
done
# the checks can fail: a page with a bad macro warns
printf '.TH T 1\n.SH NAME\nt \\- t\n.SH DESCRIPTION\n.XX oops\n' >"$T/bad.1"
{ man --warnings -l "$T/bad.1"; groff -man -ww -z "$T/bad.1"; } 2>&1 >/dev/null | grep -q . ||
    bad "a planted unknown macro gives no warning"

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

# every exit status of the usage text ("exit status: 0 done, 1 bad input, ...") is in EXIT STATUS
codes=$(sed -n '/^exit status:/,$p' "$T/help" | grep -o '\(^\|[:,] \)[0-9][0-9]* ' | grep -o '[0-9][0-9]*')
[ -n "$codes" ] || bad "no exit status found in vibopt --help"
sed -n '/^EXIT STATUS/,/^[A-Z]/p' "$T/page" >"$T/exit"
before=$fails
for c in $codes; do
    grep -qE "^ +$c( |\$)" "$T/exit" || bad "exit status $c of --help is missing from the page's EXIT STATUS"
done
[ -n "$codes" ] && [ "$fails" = "$before" ] && ok "every exit status of --help is in EXIT STATUS ($(echo $codes | tr '\n' ' '))"

[ "$fails" = 0 ] && echo "man.sh: all passed" || { echo "man.sh: $fails failed"; exit 1; }
