#!/bin/sh
# man_example.sh: print the example program NAME of a manual page: the .EX ... .EE block
# after the page's comment line `.\" example: NAME`, with the roff escapes undone (\- \e \&
# \(aq), so that the page's example is the very program the tests compile and run.
# usage: sh tests/tools/man_example.sh PAGE NAME > NAME
awk -v name="$2" '
    $0 == ".\\\" example: " name { s = 1; next }
    s && $0 == ".EX" { c = 1; next }
    c && $0 == ".EE" { exit }
    c { print }
' "$1" | sed -e 's/\\(aq/'"'"'/g' -e 's/\\&//g' -e 's/\\-/-/g' -e 's/\\e/\\/g'
