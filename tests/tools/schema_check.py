#!/usr/bin/env python3
"""schema_check.py: validate results.json files against src/cli/vibopt-results.schema.json.

usage: python3 tests/tools/schema_check.py SCHEMA FILE...   (exit 0: every file valid)
       python3 tests/tools/schema_check.py --planted SCHEMA FILE
           plants wrong types into FILE's data (a string for a number, a number for a
           string, an unknown key, a missing required key) and exits 0 only when the schema
           refuses every one of them (the schema can fail).
Needs python3-jsonschema (Debian), any version with Draft 2020-12 or Draft 7.
"""
import copy
import json
import sys

import jsonschema
from jsonschema import validators


def validator(path):
    with open(path) as f:
        schema = json.load(f)
    cls = validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


def errors(v, data):
    return sorted(v.iter_errors(data), key=lambda e: list(e.absolute_path))


def where(e):
    return "/".join(str(p) for p in e.absolute_path) or "(top level)"


def plants(data):
    """(what, mutated copy) pairs, each of which the schema must refuse."""
    out = []

    def put(what, fn):
        d = copy.deepcopy(data)
        fn(d)
        out.append((what, d))

    put("feasible as a string", lambda d: d.__setitem__("feasible", "yes"))
    put("problem as a number", lambda d: d.__setitem__("problem", 1))
    if d_modes(data):
        put("modes[0].frequency_hz as a string",
            lambda d: d["modes"][0].__setitem__("frequency_hz", "5 Hz"))
        put("modes[0].shape as a number", lambda d: d["modes"][0].__setitem__("shape", 1.0))
    put("design.mounts[0].stiffness of two numbers",
        lambda d: d["design"]["mounts"][0].__setitem__("stiffness", [1.0, 2.0]))
    put("an unknown top-level key", lambda d: d.__setitem__("frequencies", []))
    put("no dofs", lambda d: d.pop("dofs"))
    return out


def d_modes(data):
    return isinstance(data.get("modes"), list) and data["modes"]


def main(argv):
    if len(argv) >= 2 and argv[1] == "--planted":
        v = validator(argv[2])
        with open(argv[3]) as f:
            data = json.load(f)
        if errors(v, data):
            print("schema_check: %s is not valid to begin with" % argv[3])
            return 1
        bad = 0
        for what, d in plants(data):
            if errors(v, d):
                print("  ok: refused: %s" % what)
            else:
                print("  FAIL: the schema accepts %s" % what)
                bad += 1
        return 1 if bad else 0
    v = validator(argv[1])
    bad = 0
    for path in argv[2:]:
        with open(path) as f:
            data = json.load(f)
        errs = errors(v, data)
        for e in errs[:5]:
            print("%s: %s: %s" % (path, where(e), e.message))
        bad += bool(errs)
    print("schema_check: %d of %d files valid" % (len(argv) - 2 - bad, len(argv) - 2))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
