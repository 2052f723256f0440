#!/usr/bin/env python3
"""The reference's examples pass `dqlcs check`.

docs/scenario-reference.md opens with a whole scenario in a ```toml block; every later ```toml
block is one section's example. Each example is put in place of its sections in the whole
scenario (its top-level keys replace the scenario's; [[modules]] replaces [learner] and its
[labels] and [expert], [[sessions]] replaces [trials]) and the result must pass `dqlcs check`
with exit status 0. An example that includes a whole scenario (a file with [scenario]) is a whole
file and is checked alone. An include is resolved from the docs folder, as a reader's file beside
it would.

Usage: check-reference-snippets.py DQLCS REFERENCE.md WORKDIR
"""
import os
import re
import shutil
import subprocess
import sys
import tomllib

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import toml_text  # noqa: E402 (beside this script)


def includes_a_scenario(doc, docs):
    inc = doc.get("include", [])
    for p in inc if isinstance(inc, list) else [inc]:
        with open(os.path.normpath(os.path.join(docs, p)), "rb") as f:
            if "scenario" in tomllib.load(f):
                return True
    return False


def main():
    dqlcs, reference, work = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    text = open(reference, encoding="utf-8").read()
    blocks = [(text.count("\n", 0, m.start()) + 2, m.group(1))
              for m in re.finditer(r"^```toml\n(.*?)^```", text, re.S | re.M)]
    if len(blocks) < 2:
        sys.exit(f"{reference}: expected a whole scenario and section examples in ```toml blocks")
    docs = os.path.dirname(os.path.abspath(reference))
    headings = [(text.count("\n", 0, m.start()) + 1, m.group(1))
                for m in re.finditer(r"^## (.*)$", text, re.M)]
    failures = []
    checked = set()

    def check(name, doc, line):
        if "include" in doc:  # relative to the docs folder, where the reader's file would be
            inc = doc["include"]
            paths = inc if isinstance(inc, list) else [inc]
            paths = [os.path.normpath(os.path.join(docs, p)) for p in paths]
            doc = {"include": paths if isinstance(inc, list) else paths[0], **{k: v for k, v in doc.items() if k != "include"}}
        path = os.path.join(work, f"{name}.toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(toml_text.text(doc))
        r = subprocess.run([dqlcs, "check", path], capture_output=True, text=True)
        if r.returncode != 0:
            failures.append(f"{reference}:{line}: the example does not pass check:\n{r.stderr}")

    base_line, base_text = blocks[0]
    base = tomllib.loads(base_text)
    check("whole", base, base_line)
    for line, snippet in blocks[1:]:
        try:
            part = tomllib.loads(snippet)
        except tomllib.TOMLDecodeError as e:
            failures.append(f"{reference}:{line}: not TOML: {e}")
            continue
        section = [h for l, h in headings if l < line][-1]
        checked.add(section)
        if includes_a_scenario(part, docs):
            check(f"line-{line}", part, line)
            continue
        doc = dict(base)
        if "modules" in part:
            for k in ("learner", "labels", "expert"):
                doc.pop(k, None)
        if "sessions" in part:
            doc.pop("trials", None)
        doc.update(part)
        check(f"line-{line}", doc, line)
    # Every section about the scenario file has its example.
    for l, h in headings:
        if h.startswith("`") and h not in checked:
            failures.append(f"{reference}:{l}: section '{h}' has no ```toml example")
    for f in failures:
        print(f, file=sys.stderr)
    if failures:
        sys.exit(1)
    print(f"{len(blocks)} examples pass dqlcs check ({len(checked)} sections)")


main()
