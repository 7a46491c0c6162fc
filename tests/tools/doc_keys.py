#!/usr/bin/env python3
"""doc_keys.py: the problem format's manual page, vibopt-problem(5), documents every key.

usage: python3 tests/tools/doc_keys.py PAGE SRCDIR EXAMPLE...
  PAGE     src/cli/vibopt-problem.5
  SRCDIR   src/model (every *.c file is read)
  EXAMPLE  problem files (problems/*.problem)

1. Every key table of the reader (the NULL-terminated `static const char *const NAME[] = {..}`
   arrays whose name ends in `keys` or that are passed to vo_pcheck_keys, and the objective's
   and constraints' names in terms.c) is
   read from the sources, and each of its keys must appear in bold (a .B/.BR/.BI argument or
   \\fB...\\f) in the section of the page that describes that table (TABLE_SECTION below).
2. Every call of vo_pcheck_keys must use a table this script reads, so a key list added
   another way cannot pass unseen.
3. Every key of every example file must appear in bold somewhere in the page.
Exits 1 with one line per missing key.
"""
import glob
import os
import re
import sys

import yaml

# the section (.SH or .SS heading, as rendered) that documents each key table: by its
# array's name, or by "FILE:ARRAY" ("FILE:ARRAY:FIRST KEY" where a file has several arrays
# of one name) where several files use the name
TABLE_SECTION = {
    # by array name, wherever it is defined
    "top_keys": "TOP LEVEL",
    "units_keys": "UNITS",
    "body_keys": "BODIES",
    "inertia_keys": "BODIES",
    "mount_keys": "MOUNTS",
    "axes": "MOUNTS",  # the compression axes u, v, w
    "load_keys": "LOAD CASES",
    "shock_keys": "SHOCKS",
    "harmonic_keys": "HARMONICS",
    "snubber_keys": "Force-deflection curves",
    "snubber_inner_keys": "Force-deflection curves",
    "form_keys": "Dynamic rates",
    "hydro_keys": "Dynamic rates",
    "engine_keys": "ENGINE",
    "design_keys": "DESIGN",
    "part_keys": "Catalogue",
    "variable_keys": "Design variables",
    "term_keys": "Objective",
    "cons_keys": "Constraints",
    "optimizer_keys": "Optimiser",
    "term_names": "Objective",
    "cons_names": "Constraints",
    "tol_keys": "ROBUST DESIGN",
    "robust_keys": "ROBUST DESIGN",
    "vo_bushing_keys": "LINKS",
    "attach_keys": "Attachment",
    "table_keys": "Dynamic rates",
    "entry_keys": "Dynamic rates",
    "amp_keys": "Dynamic rates",
    "event_keys": "EVENTS",
    "modes_keys": "The operating point",
    "doe_keys": "Design of experiments",
    "measured_keys": "Measured modes",
    "mode_keys": "Measured modes",
    "link_keys": "LINKS",
    "end_keys": "LINKS",
    "bushings_keys": "LINKS",
    "terms.h:VIBOPT_TERM_LIST": "Objective",
    "terms.h:VIBOPT_TERM_LIST options": "Objective",
    "terms.h:VIBOPT_CONS_LIST": "Constraints",
    # names that several files use: FILE:ARRAY (and the first key for several in one file)
    "parse_util.c:axis_keys": "MOUNTS",  # travel: {u, v, w}
    "parse_curves.c:axis_keys": "Force-deflection curves",
    "parse_dynamic.c:axis_keys": "Dynamic rates",
    "parse_study.c:keys:name": "STUDY",
    "parse_study.c:keys:x": "STUDY",
    "parse_study.c:keys:variants": "STUDY",
}

ARRAY = re.compile(r"(?:static\s+)?const\s+char\s*\*\s*const\s+(\w+)\s*((?:\[[^\]]*\])+)\s*=\s*"
                   r"\{(.*?)\};", re.S)
CALL = re.compile(r"vo_pcheck_keys\s*\(\s*[^,]+,\s*[^,]+,\s*([^)]+?)\s*\)")


TERM_ROW = re.compile(r'X\(\s*VIBOPT_TERM_\w+\s*,\s*"?(\w+)"?\s*,\s*(NULL|"\w*")')
CONS_ROW = re.compile(r'X\(\s*VIBOPT_CONS_\w+\s*,\s*"(\w+)"')


def list_macros(srcdir):
    """The objective terms (with their option keys) and constraint kinds of the X-macro rows
    VIBOPT_TERM_LIST / VIBOPT_CONS_LIST in include/vibopt/terms.h, where those tables live
    once the reader takes them from there."""
    out = {}
    path = os.path.join(srcdir, "..", "..", "include", "vibopt", "terms.h")
    if not os.path.exists(path):
        return out
    text = open(path).read()
    terms = TERM_ROW.findall(text)
    if terms:
        out["terms.h:VIBOPT_TERM_LIST"] = [t for t, _ in terms]
        out["terms.h:VIBOPT_TERM_LIST options"] = ["weight"] + sorted(
            {o.strip('"') for _, o in terms if o != "NULL" and o.strip('"')})
    cons = CONS_ROW.findall(text)
    if cons:
        out["terms.h:VIBOPT_CONS_LIST"] = cons
    return out


def tables(srcdir):
    """{label: [keys]} of every key table, and the problems found on the way."""
    out, problems = {}, []
    files = {os.path.basename(p): open(p).read() for p in sorted(glob.glob(os.path.join(srcdir, "*.c")))}
    calls = {}   # file: [(line, argument)] of every vo_pcheck_keys call
    for f, text in files.items():
        for m in CALL.finditer(text):
            if "*" not in m.group(1):   # not the definition of vo_pcheck_keys itself
                calls.setdefault(f, []).append((text.count("\n", 0, m.start()) + 1, m.group(1)))
    checked = {f: {re.match(r"\w+", a).group(0) for _, a in c} for f, c in calls.items()}
    checked_anywhere = set().union(*checked.values()) if checked else set()
    local = {}      # file: the static arrays read from it
    extern = set()  # the arrays without static, which other files may use
    for f, text in files.items():
        count = {}
        for m in ARRAY.finditer(text):
            count[m.group(1)] = count.get(m.group(1), 0) + 1
        for m in ARRAY.finditer(text):
            name = m.group(1)
            static = m.group(0).startswith("static")
            used = name in checked.get(f, ()) or (not static and name in checked_anywhere)
            if not (name.endswith("keys") or used or (f == "terms.c" and name.endswith("_names"))):
                continue
            keys = re.findall(r'"([^"\\]*)"', m.group(3))
            if not keys:
                continue
            if static:
                local.setdefault(f, set()).add(name)
            else:
                extern.add(name)
            # FILE:ARRAY, and the first key where one file has several arrays of that name
            label = "%s:%s" % (f, name) if count[name] == 1 else "%s:%s:%s" % (f, name, keys[0])
            out.setdefault(label, [])
            out[label] += [k for k in keys if k not in out[label]]
    macros = list_macros(srcdir)
    out.update(macros)
    for f, c in calls.items():
        for line, arg in c:
            base = re.match(r"\w+", arg).group(0)
            if base in local.get(f, ()) or base in extern:
                continue
            # a parameter of the reading function (const char *const *keys): the caller
            # passes one of the tables read above
            if re.search(r"const\s+char\s*\*\s*const\s*\*\s*" + base + r"\b", files[f]):
                continue
            # the objective's and constraints' names and a term's option keys, filled from
            # terms.c's arrays or from the rows of include/vibopt/terms.h (read above)
            if f == "parse_design.c" and arg in ("names", "keys") and (
                    macros or "terms.c:term_names" in out):
                continue
            problems.append("%s/%s:%d: vo_pcheck_keys(..., %s): a key list this test cannot read "
                            "(make it a const char *const array of string literals)"
                            % (srcdir, f, line, arg))
    return out, problems


def unroff(s):
    return (s.replace("\\-", "-").replace("\\e", "\\").replace("\\&", "").replace("\\~", " ")
            .replace("\\(mu", "x").replace("\\(aq", "'"))


def args(line):
    """The arguments of a macro line, quotes honoured."""
    return [a[1:-1] if a.startswith('"') else a for a in re.findall(r'"[^"]*"|\S+', line)]


def sections(page):
    """{heading: [bold texts]} of every .SH and .SS section (each up to the next heading)."""
    out, cur = {}, None
    for line in open(page):
        line = line.rstrip("\n")
        m = re.match(r"\.(SH|SS)\s+(.*)", line)
        if m:
            cur = unroff(m.group(2).strip('"'))
            out.setdefault(cur, [])
            continue
        if cur is None or line.startswith('.\\"'):
            continue
        bold = []
        m = re.match(r"\.(B|BR|RB|BI|IB)\s+(.*)", line)
        if m:
            a = args(m.group(2))
            if m.group(1) == "B":
                bold.append(" ".join(a))
            else:
                first = 0 if m.group(1) in ("BR", "BI") else 1
                bold += a[first::2]
        bold += re.findall(r"\\fB(.*?)(?=\\f[RPI]|$)", line)
        out[cur] += [unroff(b) for b in bold]
    return out


def has(bolds, key):
    word = re.compile(r"(^|[^A-Za-z0-9_])" + re.escape(key) + r"([^A-Za-z0-9_]|$)")
    return any(word.search(b) for b in bolds)


def example_keys(path):
    """Every mapping key of a problem file (not the paths under a study variant's set:)."""
    keys = set()

    def walk(v, parent):
        if isinstance(v, dict):
            for k, x in v.items():
                if parent != "set":
                    keys.add(str(k))
                walk(x, str(k))
        elif isinstance(v, list):
            for x in v:
                walk(x, parent)

    walk(yaml.safe_load(open(path)), None)
    return keys


def main(argv):
    page, srcdir, examples = argv[1], argv[2], argv[3:]
    secs = sections(page)
    found, problems = tables(srcdir)
    if len(found) < 20:
        problems.append("only %d key tables found in %s" % (len(found), srcdir))
    nkeys = 0
    for label, keys in sorted(found.items()):
        # FILE:ARRAY[:FIRST KEY] first, then the array's name alone
        sec = TABLE_SECTION.get(label) or TABLE_SECTION.get(label.split(":")[1])
        if sec is None:
            problems.append("key table %s (%s) has no section of %s: add it to TABLE_SECTION "
                            "in %s" % (label, ", ".join(keys), page, argv[0]))
            continue
        if sec not in secs:
            problems.append("%s: no section '%s' (for %s)" % (page, sec, label))
            continue
        for k in keys:
            nkeys += 1
            if not has(secs[sec], k):
                problems.append("%s: key '%s' (%s) is not in section '%s'" % (page, k, label, sec))
    allbold = [b for v in secs.values() for b in v]
    nex = 0
    for ex in examples:
        for k in sorted(example_keys(ex)):
            nex += 1
            if not has(allbold, k):
                problems.append("%s: key '%s' of %s is not in the page" % (page, k, ex))
    for p in problems:
        print("  FAIL: " + p)
    if problems:
        return 1
    print("  ok: %d keys of %d reader tables, each in its section; %d example keys (%d files)"
          % (nkeys, len(found), nex, len(examples)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
