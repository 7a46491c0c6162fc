#!/usr/bin/env python3
"""docnames.py: the documentation names only what exists, and every source file says what it is.

Usage: docnames.py ROOT SHARED_LIBRARY...

1. Every vibopt_* name that a public header's comments, README.md or a man page (any
   *.[1-9] file outside build/) mentions is declared in include/ (a function, type, struct,
   enum or macro in the headers' code) or exported by the shared libraries (nm -D).
2. Every function a public header declares with VIBOPT_API is exported by one of the shared
   libraries: a declaration without a definition is documentation of nothing.
3. Every src/**/*.[ch] and include/**/*.h starts with a comment naming the file and what it
   is for: "/* PATH: ...", PATH relative to src/ or include/ (the architecture map is made
   from these lines).

Exit 0 when all hold, 1 with one line per offence.
"""
import os
import re
import subprocess
import sys

NAME = re.compile(r"\bvibopt_[a-z0-9_]+\b")
COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.S)
API_DECL = re.compile(r"VIBOPT_API\b[^;{]*?\b(vibopt_[a-z0-9_]+)\s*\(", re.S)


def files_under(root, top, suffixes):
    out = []
    for base, dirs, names in os.walk(os.path.join(root, top)):
        dirs[:] = sorted(d for d in dirs if d not in (".git", "build"))
        for n in sorted(names):
            if n.endswith(suffixes):
                out.append(os.path.join(base, n))
    return out


def man_pages(root):
    pages = []
    for base, dirs, names in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in (".git", "build", "results"))
        pages += [os.path.join(base, n) for n in sorted(names) if re.search(r"\.[1-9]$", n)]
    return pages


def exported(libs):
    names = set()
    for lib in libs:
        out = subprocess.run(["nm", "-D", "--defined-only", lib], check=True,
                             capture_output=True, text=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if parts:
                names.add(parts[-1].split("@")[0])
    return names


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root, libs = argv[1], argv[2:]
    offences = []
    headers = files_under(root, "include", (".h",))
    code_names, api_funcs, mentions = set(), set(), []
    for h in headers:
        text = read(h)
        code = COMMENT.sub(" ", text)
        code_names |= set(NAME.findall(code))
        api_funcs |= set(API_DECL.findall(code))
        for c in COMMENT.finditer(text):
            line = text.count("\n", 0, c.start()) + 1
            for m in NAME.finditer(c.group(0)):
                mentions.append((h, line + c.group(0).count("\n", 0, m.start()), m.group(0)))
    docs = [os.path.join(root, "README.md")] + man_pages(root)
    for d in docs:
        if not os.path.exists(d):
            continue
        for i, line in enumerate(read(d).splitlines(), 1):
            for m in NAME.finditer(line):
                mentions.append((d, i, m.group(0)))
    have = exported(libs)
    known = code_names | have
    for path, line, name in mentions:
        if name not in known:
            offences.append(f"{os.path.relpath(path, root)}:{line}: {name}: named, but no header "
                            "declares it and no library exports it")
    for name in sorted(api_funcs - have):
        offences.append(f"include: {name}: declared VIBOPT_API, but neither library exports it")
    for top in ("src", "include"):
        for f in files_under(root, top, (".c", ".h")):
            rel = os.path.relpath(f, os.path.join(root, top))
            first = read(f).split("\n", 1)[0]
            if not re.match(r"/\* " + re.escape(rel) + r": \S", first):
                offences.append(f"{top}/{rel}:1: does not start with \"/* {rel}: what it is for\"")
    for o in offences:
        print("docnames: " + o, file=sys.stderr)
    if not offences:
        print(f"docnames: {len(mentions)} mentions of {len({m[2] for m in mentions})} names in "
              f"{len(headers)} headers and {len([d for d in docs if os.path.exists(d)])} documents, "
              f"{len(api_funcs)} API functions: all exist; every source file says what it is")
    return 1 if offences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
