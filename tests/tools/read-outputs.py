#!/usr/bin/env python3
"""Reads a run's CSV files as a script would, with Python's csv module, and checks the types:
bit strings stay strings of their full width (leading zeros kept), numbers parse as numbers.
Usage: read-outputs.py DQLCS SOURCE_DIR WORK_DIR"""
import csv, os, re, subprocess, sys

dqlcs, src, work = sys.argv[1:4]
out = os.path.join(work, "holistic")
subprocess.run([dqlcs, "run", "scenarios/thesis/holistic.toml", "--trials", "5", "--trajectory", "--path", "--quiet",
                "--out", out], cwd=src, check=True, stdout=subprocess.DEVNULL)
bits = re.compile(r"^[01#]+$")
failures = []

def rows(name):
    with open(os.path.join(out, name), newline="") as f:
        return list(csv.DictReader(f))

def check_bits(name, column, values, allow=()):
    widths = {len(v) for v in values if v not in allow}
    bad = [v for v in values if v not in allow and not bits.match(v)]
    if bad: failures.append(f"{name}: {column} holds non-bit strings {bad[:3]}")
    if not any(v.startswith("0") for v in values): failures.append(f"{name}: no {column} starts with 0 (zeros dropped?)")
    return widths

def check_numbers(name, column, values, allow_empty=False):
    for v in values:
        if v == "" and allow_empty: continue
        try: float(v)
        except ValueError: failures.append(f"{name}: {column} '{v}' is not a number"); return

for module in ("approach", "locate", "combiner"):
    name = f"rules-{module}.csv"
    r = rows(name)
    for column in ("condition", "action"):
        if len(check_bits(name, column, [x[column] for x in r])) != 1: failures.append(f"{name}: {column} widths vary")
    check_numbers(name, "q", [x["q"] for x in r])
t = rows("trajectory.csv")
for column in ("condition", "action", "sensors"): check_bits("trajectory.csv", column, [x[column] for x in t])
check_bits("trajectory.csv", "next_condition", [x["next_condition"] for x in t], allow=("estop",))
for column in ("cost", "q_before", "q_after"): check_numbers("trajectory.csv", column, [x[column] for x in t])
p = [x for x in rows("path.csv") if x["outcome"] == ""]
for column in ("condition", "action"): check_bits("path.csv", column, [x[column] for x in p])
for column in ("x_m", "y_m", "heading_deg", "time_s"): check_numbers("path.csv", column, [x[column] for x in p])
tr = rows("trials.csv")
for column in ("cycles", "sim_time_s", "cost", "seed"): check_numbers("trials.csv", column, [x[column] for x in tr])
check_numbers("trials.csv", "estop_x_m", [x["estop_x_m"] for x in tr], allow_empty=True)

if failures:
    print("\n".join(failures)); sys.exit(1)
print(f"read-outputs: {len(t)} trajectory rows, {len(p)} path rows, rule tables of 3 modules: types as documented")
