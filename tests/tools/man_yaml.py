#!/usr/bin/env python3
"""man_yaml.py: every example block (.EX ... .EE) of a manual page's sections from START on
is valid YAML, its roff escapes undone.  usage: python3 tests/tools/man_yaml.py PAGE START
Exits 1 naming the line of each block that does not parse."""
import sys

import yaml


def main(argv):
    page, start = argv[1], argv[2]
    on, block, first, bad, n = False, None, 0, 0, 0
    for i, line in enumerate(open(page), 1):
        line = line.rstrip("\n")
        if line.startswith(".SH "):
            on = on or line[4:].strip('"') == start
        if not on:
            continue
        if line == ".EX":
            block, first = [], i
        elif line == ".EE" and block is not None:
            text = "\n".join(block)
            for a, b in (("\\(aq", "'"), ("\\&", ""), ("\\-", "-"), ("\\e", "\\")):
                text = text.replace(a, b)
            n += 1
            try:
                yaml.safe_load(text)
            except yaml.YAMLError as e:
                print("  FAIL: %s:%d: the example is not YAML: %s" % (page, first, str(e).split("\n")[0]))
                bad += 1
            block = None
        elif block is not None:
            block.append(line)
    if n == 0:
        print("  FAIL: %s: no examples from section %s on" % (page, start))
        return 1
    if not bad:
        print("  ok: the %d examples of %s from %s on are YAML" % (n, page, start))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
