#!/usr/bin/env python3
"""Functions in src/ longer than N lines (default 120), longest first.

    scripts/long-functions.py [N]

Counts from the `fn` line to its closing brace by matching braces outside
string and character literals (a heuristic, not a Rust parser: raw strings
holding braces can miscount)."""
import glob
import re
import sys

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 120
literal = re.compile(r'"(?:\\.|[^"\\])*"|\'(?:\\.|[^\'\\])\'|//.*$')
found = []
for path in sorted(glob.glob("src/**/*.rs", recursive=True)):
    lines = [literal.sub("", l) for l in open(path, encoding="utf-8").read().split("\n")]
    for i, line in enumerate(lines):
        m = re.match(r"^\s*(pub(\([a-z]+\))? )?(const )?(async )?(unsafe )?fn (\w+)", line)
        if not m:
            continue
        depth, started, j = 0, False, i
        while j < len(lines):
            if not started and lines[j].rstrip().endswith(";"):
                break
            for ch in lines[j]:
                if ch == "{":
                    depth, started = depth + 1, True
                elif ch == "}":
                    depth -= 1
            if started and depth == 0:
                break
            j += 1
        if started and j - i + 1 > limit:
            found.append((j - i + 1, path, i + 1, m.group(6)))
for n, path, line, name in sorted(found, reverse=True):
    print(f"{n:5} {path}:{line} {name}")
