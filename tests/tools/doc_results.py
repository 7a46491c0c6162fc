#!/usr/bin/env python3
"""doc_results.py: vibopt-results(5) documents every field.

usage: python3 tests/tools/doc_results.py PAGE SCHEMA RESULTSDIR
  PAGE        src/cli/vibopt-results.5
  SCHEMA      src/cli/vibopt-results.schema.json
  RESULTSDIR  the results of a run with a study (mounts.csv, study/study.csv, study/pareto.csv)

Every property name of the schema (at any depth), and every column of mounts.csv,
study.csv, pareto.csv and the shock and harmonic CSV files (names of load cases, DOFs,
mounts, variables and terms replaced by their placeholders), must appear in bold in the
page. Exits 1 with one line per missing name.
"""
import csv
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from doc_keys import has, sections  # noqa: E402


def properties(node, out):
    if isinstance(node, dict):
        for k, v in node.get("properties", {}).items():
            out.add(k)
        for v in node.values():
            properties(v, out)
    elif isinstance(node, list):
        for v in node:
            properties(v, out)
    return out


def header(path):
    with open(path, newline="") as f:
        return next(csv.reader(f))


def main(argv):
    page, schema, res = argv[1], argv[2], argv[3]
    secs = sections(page)
    bold = [b for v in secs.values() for b in v]
    missing = []
    names = sorted(properties(json.load(open(schema)), set()))
    for n in names:
        if not has(bold, n):
            missing.append("results.json key '%s' (in %s)" % (n, schema))
    cols = 0
    # mounts.csv: "k_u [N/m]", "weight.preload_u [N]", ...: the name before the unit, the
    # load case's name as LOAD, the axes v and w as u (the page lists the u column and "...")
    results = json.load(open(os.path.join(res, "results.json")))
    loads = {s["load"] for s in results["static"]}
    for c in header(os.path.join(res, "mounts.csv")):
        name = re.sub(r" \[[^]]*\]$", "", c)
        load, dot, rest = name.partition(".")
        if dot and load in loads:
            name = "." + rest  # the page: LOAD (italic) .preload_u (bold)
        name = re.sub(r"_[vw]$", "_u", name)
        # a spec frequency's columns: "storage_rate_v_25Hz" -> "storage_rate_u_" (the page:
        # storage_rate_u_ (bold) F (italic) Hz)
        name = re.sub(r"_[uvw]_[0-9.e+-]+Hz$", "_u_", name)
        if name in ("y", "z"):
            name = "x"
        if name in ("b", "c"):
            name = "a"
        cols += 1
        if not has(bold, name) and not has(bold, c):
            missing.append("mounts.csv column '%s'" % c)
    # shock-*.csv and harmonic-*.csv: "t", "engine.x" (a DOF), "front-left.force_u",
    # "engine.x.amplitude", ...: the DOF or mount name as the page's DOF / MOUNT, the axes v
    # and w as u
    dofs = set(results["dofs"])
    mounts = {m["name"] for m in results["design"]["mounts"]}
    import glob
    for f in sorted(glob.glob(os.path.join(res, "shock-*.csv")) +
                    glob.glob(os.path.join(res, "harmonic-*.csv"))):
        for c in header(f):
            cols += 1
            if c in dofs:
                continue  # "every DOF"
            name = c
            for d in dofs:
                if c.startswith(d + "."):
                    name = c[len(d):]
            for m in mounts:
                if c.startswith(m + "."):
                    name = c[len(m):]
            name = re.sub(r"_[vw]\b", "_u", name)
            name = re.sub(r"^\.[vw]$", ".u", name)
            if not has(bold, name):
                missing.append("%s column '%s'" % (os.path.basename(f), c))
    variables = [v["name"] for v in results.get("optimization", {}).get("variables", [])]
    terms = ["decoupling", "center_of_stiffness", "tilt", "frequency_placement",
             "shock_deflection", "transmissibility", "tra_alignment", "isolation"]
    for f in ("study/study.csv", "study/pareto.csv"):
        for c in header(os.path.join(res, f)):
            cols += 1
            if c in variables or c in terms:
                continue  # "every design variable by name", "the two terms by name"
            if not has(bold, c):
                missing.append("%s column '%s'" % (f, c))
    for m in missing:
        print("  FAIL: %s: %s is not in the page" % (page, m))
    if missing:
        return 1
    print("  ok: %d schema keys and %d CSV columns, each in %s" % (len(names), cols, page))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
