#!/usr/bin/env python3
"""Every shipped scenario file, and every file it includes, validates against `dqlcs schema`
(#30), and so does every example of docs/scenario-reference.md; the schema refuses what check refuses by key, type, bound or choice: a misspelt key,
a string where a number goes, a value out of range, a choice that is none of the choices.
docs/scenario.schema.json, the copy editors point at, is the schema this build prints.

Usage: schema-validates.py DQLCS SOURCE_DIR
"""
import glob
import json
import os
import re
import subprocess
import sys
import tomllib

import jsonschema

dqlcs, src = sys.argv[1], os.path.abspath(sys.argv[2])
out = subprocess.run([dqlcs, "schema"], capture_output=True, text=True, check=True).stdout
schema = json.loads(out)
jsonschema.Draft7Validator.check_schema(schema)
validator = jsonschema.Draft7Validator(schema)
failures = []
with open(os.path.join(src, "docs/scenario.schema.json"), encoding="utf-8") as f:
    if f.read() != out:
        failures.append("docs/scenario.schema.json is not what dqlcs schema prints: dqlcs schema > docs/scenario.schema.json")

files = sorted(glob.glob(os.path.join(src, "scenarios/**/*.toml"), recursive=True))
checked = 0
for path in files:
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    if "experiment" in doc:  # an experiment file (docs/experiments.md), another language
        continue
    checked += 1
    for e in validator.iter_errors(doc):
        failures.append(f"{os.path.relpath(path, src)}: {'.'.join(str(p) for p in e.absolute_path)}: {e.message}")
# The reference's examples: each a whole scenario or one section's keys (the schema requires none).
with open(os.path.join(src, "docs/scenario-reference.md"), encoding="utf-8") as f:
    reference = f.read()
blocks = 0
for m in re.finditer(r"^```toml\n(.*?)^```", reference, re.S | re.M):
    blocks += 1
    line = reference.count("\n", 0, m.start()) + 2
    for e in validator.iter_errors(tomllib.loads(m.group(1))):
        failures.append(f"docs/scenario-reference.md:{line}: {'.'.join(str(p) for p in e.absolute_path)}: {e.message}")
if blocks < 10:
    failures.append(f"only {blocks} examples found in docs/scenario-reference.md")
if checked < 20:
    failures.append(f"only {checked} scenario files found under {src}/scenarios")

with open(os.path.join(src, "scenarios/thesis/approach_goal.toml"), "rb") as f:
    base = tomllib.load(f)


def refused(what, edit):
    doc = json.loads(json.dumps(base))
    edit(doc)
    if validator.is_valid(doc):
        failures.append(f"the schema accepts {what}")


refused("an unknown key in [timing]", lambda d: d["timing"].update(modem_bauds=2400))
refused("a string for learner.alpha", lambda d: d["learner"].update(alpha="0.5"))
refused("learner.alpha = 1.5", lambda d: d["learner"].update(alpha=1.5))
refused("learner.rules = \"some\"", lambda d: d["learner"].update(rules="some"))
refused("a start's position of three numbers", lambda d: d["trials"]["starts"][0].update(position_m=[0, 0, 0]))
refused("an unknown key under [[robots]]", lambda d: d.update(robots=[{"name": "a", "speed": 1}]))
refused("a robot's own learner with an unknown key",
        lambda d: d.update(robots=[{"name": "a", "learner": {"alhpa": 0.5}}]))
refused("a sonar cone of 180 degrees", lambda d: d.update(robot={"sonar": {"fov_deg": 180}}))

for f in failures:
    print(f, file=sys.stderr)
if failures:
    sys.exit(1)
print(f"{checked} scenario files and {blocks} reference examples validate against the schema; 8 bad edits are refused")
