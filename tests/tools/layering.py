#!/usr/bin/env python3
"""layering.py: check, from the object files' symbols, that the library is a pipeline.

Usage: layering.py [--src SRCROOT] OBJROOT STAGE [STAGE ...]

OBJROOT/STAGE/*.o are the objects of each stage, the stages given bottom first. An object may
use symbols defined in its own stage or in a stage below it; a use of a higher stage is an
"upward edge". With --src, an object whose source SRCROOT/STAGE/NAME.c is gone (a stale
build product) is left out. Within the whole graph no two objects may depend on each other, directly or
around a longer circle (a "cycle"). Exit 0 when both hold, 1 with a list of the offences.
"""
import os
import subprocess
import sys


def symbols(obj):
    """(defined, undefined) global symbol sets of one object file."""
    out = subprocess.run(["nm", "-P", obj], check=True, capture_output=True, text=True).stdout
    defined, undefined = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2:
            continue
        name, kind = parts[0], parts[1]
        if kind == "U":
            undefined.add(name)
        elif kind in "TDBRCGSVW" and kind.isupper():
            defined.add(name)
    return defined, undefined


def strongly_connected(nodes, edges):
    """Tarjan's algorithm, iterative; returns the components of more than one node."""
    index, low, on_stack, stack, comps = {}, {}, set(), [], []
    counter = [0]
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(sorted(edges.get(root, ()))))]
        index[root] = low[root] = counter[0]; counter[0] += 1
        stack.append(root); on_stack.add(root)
        while work:
            node, it = work[-1]
            advanced = False
            for nxt in it:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter[0]; counter[0] += 1
                    stack.append(nxt); on_stack.add(nxt)
                    work.append((nxt, iter(sorted(edges.get(nxt, ())))))
                    advanced = True
                    break
                if nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop(); on_stack.discard(w); comp.append(w)
                    if w == node:
                        break
                if len(comp) > 1:
                    comps.append(sorted(comp))
    return comps


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    src = None
    if argv[1] == "--src" and len(argv) > 3:
        src, argv = argv[2], argv[:1] + argv[3:]
    root, stages = argv[1], argv[2:]
    level, owner, uses = {}, {}, {}
    for rank, stage in enumerate(stages):
        folder = os.path.join(root, stage)
        if not os.path.isdir(folder):
            print(f"layering: no folder {folder}", file=sys.stderr)
            return 2
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".o"):
                continue
            if src and not os.path.exists(os.path.join(src, stage, name[:-2] + ".c")):
                continue
            obj = f"{stage}/{name}"
            level[obj] = rank
            defined, uses[obj] = symbols(os.path.join(folder, name))
            for sym in defined:
                owner[sym] = obj
    edges, offences = {}, []
    for obj, needed in uses.items():
        for sym in sorted(needed):
            dep = owner.get(sym)
            if dep is None or dep == obj:
                continue
            edges.setdefault(obj, set()).add(dep)
            if level[dep] > level[obj]:
                offences.append(f"upward edge: {obj} uses {sym} of {dep}")
    for comp in strongly_connected(sorted(level), edges):
        offences.append("cycle: " + " <-> ".join(comp))
    for line in offences:
        print("layering: " + line, file=sys.stderr)
    nedges = sum(len(v) for v in edges.values())
    if not offences:
        print(f"layering: {len(level)} objects in {len(stages)} stages, {nedges} edges, "
              "no cycle, no upward edge")
    return 1 if offences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
