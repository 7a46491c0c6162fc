#!/usr/bin/env python3
"""api_names.py: the public functions of include/vibopt.h and include/vibopt/*.h, by header.
usage: python3 tests/tools/api_names.py INCLUDEDIR            (one "HEADER: NAME ..." a line)
       python3 tests/tools/api_names.py INCLUDEDIR PAGE       (exit 1 naming every function
                                                               missing from the page)"""
import glob
import os
import re
import sys

DECL = re.compile(r"VIBOPT_API\b[^;{]*?\b(vibopt_\w+)\s*\(", re.S)


def names(incdir):
    out = {}
    for h in sorted(glob.glob(os.path.join(incdir, "vibopt", "*.h"))):
        text = re.sub(r"/\*.*?\*/", "", open(h).read(), flags=re.S)
        found = DECL.findall(text)
        if found:
            out["vibopt/" + os.path.basename(h)] = sorted(set(found))
    return out


def main(argv):
    api = names(argv[1])
    if len(argv) < 3:
        for h, ns in api.items():
            print("%s: %s" % (h, " ".join(ns)))
        return 0
    page = open(argv[2]).read().replace("\\-", "-").replace("\\fB", " ").replace("\\fR", " ")
    n, missing = 0, []
    for h, ns in api.items():
        for f in ns:
            n += 1
            if not re.search(r"(^|[^\w])" + f + r"([^\w]|$)", page, re.M):
                missing.append("%s (%s)" % (f, h))
    for m in missing:
        print("  FAIL: %s: the public function %s is not in the page" % (argv[2], m))
    if n < 50:
        print("  FAIL: only %d public functions found in %s" % (n, argv[1]))
        return 1
    if not missing:
        print("  ok: all %d public functions of %s are in %s" % (n, argv[1], argv[2]))
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
