#!/usr/bin/env python3
"""Structured mutation of shipped scenarios (#13): every variant either fails `dqlcs check` with a
located error (exit 2, `file:line:col: error:`) or runs to a normal end with finite outputs and
valid JSON.

Each scenario is taken as `dqlcs check --print` gives it (includes merged). Every number in it is
set, one at a time, to 0, -1, 1e308, nan, inf, -0.0 and 2^63 - 1; every string to 100,000
characters; every table is deleted, and every entry of an array of tables duplicated. The
variants of a scenario are checked in one pass; the accepted ones run 3 trials.

Usage: mutate-scenarios.py DQLCS SOURCE_DIR WORKDIR SCENARIO...
"""
import copy
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tomllib

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import toml_text  # noqa: E402 (beside this script)

NUMBERS = [0, -1, 1e308, math.nan, math.inf, -0.0, 2**63 - 1]


def paths(node, at=()):
    """Every leaf, table and array-of-tables entry: (path, kind)."""
    if isinstance(node, dict):
        if at:
            yield at, "table"
        for k, v in node.items():
            yield from paths(v, at + (k,))
    elif isinstance(node, list) and node and all(isinstance(x, dict) for x in node):
        for i, x in enumerate(node):
            yield at + (i,), "entry"
            yield from paths(x, at + (i,))
    elif isinstance(node, bool):
        return
    elif isinstance(node, (int, float)):
        yield at, "number"
    elif isinstance(node, str):
        yield at, "string"


def variants(doc):
    for path, kind in paths(doc):
        parent_path, last = path[:-1], path[-1]

        def edit(f):
            d = copy.deepcopy(doc)
            parent = d
            for p in parent_path:
                parent = parent[p]
            f(parent, last)
            return d

        name = ".".join(str(p) for p in path)
        if kind == "number":
            for n in NUMBERS:
                yield f"{name}={n!r}", edit(lambda p, k, n=n: p.__setitem__(k, n))
        elif kind == "string":
            yield f"{name}=long", edit(lambda p, k: p.__setitem__(k, "x" * 100_000))
        elif kind == "table":
            yield f"{name} deleted", edit(lambda p, k: p.__delitem__(k))
        elif kind == "entry":
            yield f"{name} duplicated", edit(lambda p, k: p.insert(k, copy.deepcopy(p[k])))


def finite_outputs(folder):
    bad = re.compile(r"(?<![A-Za-z_])-?(nan|inf|infinity)(?![A-Za-z_])", re.I)
    for root, _, files in os.walk(folder):
        for f in files:
            path = os.path.join(root, f)
            text = open(path, encoding="utf-8", errors="replace").read()
            if f.endswith(".json"):
                try:
                    json.loads(text, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
                except ValueError as e:
                    return f"{f}: not valid JSON ({e})"
            elif f.endswith(".csv"):
                for line in text.splitlines():
                    for field in line.split(","):
                        if bad.fullmatch(field.strip()):
                            return f"{f}: a non-finite number: {line[:120]}"
    return None


def main():
    dqlcs, src, work = (os.path.abspath(a) for a in sys.argv[1:4])
    scenarios = sys.argv[4:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    failures, checked, ran = [], 0, 0
    for rel in scenarios:
        printed = subprocess.run([dqlcs, "check", os.path.join(src, rel), "--print"], capture_output=True, text=True)
        doc = tomllib.loads(printed.stdout)
        for i, (what, variant) in enumerate(variants(doc)):
            path = os.path.join(work, f"v{i}.toml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(toml_text.text(variant))
            checked += 1
            r = subprocess.run([dqlcs, "check", path], capture_output=True, text=True, timeout=60)
            if r.returncode == 2:
                if not re.search(re.escape(path) + r":\d+:\d+: error: ", r.stderr) and "--" not in what:
                    failures.append(f"{rel}: {what}: refused without a location:\n  {r.stderr.strip()[:300]}")
                continue
            if r.returncode != 0:
                failures.append(f"{rel}: {what}: check exited {r.returncode}:\n  {r.stderr.strip()[:300]}")
                continue
            out = os.path.join(work, "out")
            ran += 1
            r = subprocess.run([dqlcs, "run", path, "--trials", "3", "--quiet", "--out", out], capture_output=True,
                               text=True, timeout=120)
            if r.returncode != 0:
                failures.append(f"{rel}: {what}: check accepted it, the run exited {r.returncode}:\n  "
                                f"{r.stderr.strip()[:300]}")
            elif (why := finite_outputs(out)) is not None:
                failures.append(f"{rel}: {what}: {why}")
            shutil.rmtree(out, ignore_errors=True)
    for f in failures:
        print(f, file=sys.stderr)
    print(f"{checked} variants checked, {ran} accepted and run, {len(failures)} failures")
    sys.exit(1 if failures else 0)


main()
