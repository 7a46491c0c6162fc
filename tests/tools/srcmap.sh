#!/bin/sh
# srcmap.sh: the map of the sources for vibopt-internals(7), in man(7) macros: per file of
# include/ and src/ (every *.h and *.c, sorted) its path and its first comment (from the
# first line's "/*" to the "*/" that ends it, the leading path and colon dropped). A file
# that does not open with such a comment is listed with "(no description)", and the script
# then exits 1, so that the page cannot lack a file or a file its line.
# usage: sh tests/tools/srcmap.sh [ROOT] > map.roff
cd "${1:-.}" || exit 1
# shellcheck disable=SC2046
ls include/*.h include/vibopt/*.h $(find src -name '*.c' -o -name '*.h' | sort) 2>/dev/null |
awk '
function desc(file,    line, text, done) {
    text = ""; done = 0
    if ((getline line < file) <= 0 || line !~ /^\/\*/) { close(file); return "" }
    sub(/^\/\*+ */, "", line)
    while (1) {
        if (line ~ /\*\//) { sub(/ *\*\/.*/, "", line); done = 1 }
        sub(/^ *\* ?/, "", line)
        text = text (text == "" ? "" : " ") line
        if (done || (getline line < file) <= 0) break
    }
    close(file)
    sub(/^[-A-Za-z0-9_.\/]+: */, "", text)   # "model/parse.c: ..." -> "..."
    gsub(/ *\(README[^)]*\)/, "", text)      # sections of the old README, now gone
    gsub(/; README \047[^\047]*\047/, "", text)
    return text
}
function roff(s) {
    gsub(/\\/, "\\e", s)
    gsub(/-/, "\\-", s)
    if (s ~ /^[.\047]/) s = "\\&" s
    return s
}
{
    d = desc($0)
    if (d == "") { d = "(no description)"; bad = 1 }
    print ".TP"
    print ".I " roff($0)
    print roff(d)
}
END { exit bad }
'
