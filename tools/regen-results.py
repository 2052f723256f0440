#!/usr/bin/env python3
"""Regenerates the generated blocks of a results document (docs/results.md) from the commands
they name. A block is

    <!-- generated: dqlcs report scenarios/experiments/three_learners.toml --seeds 1-1000 -->
    ...
    <!-- end generated -->

and its lines between the markers are replaced by the `summary.md` that the command writes into
its `--out` folder, followed by a link to the command's figure, which is copied beside the
document (`figures/<document>-<block>.svg`; <block> is made from the command's words). The
commands a block may name, each with `--seeds S` (the document states the seeds of every number)
and without `--out` (this script gives it):

    dqlcs report [EXPERIMENT.toml] --seeds S [--replication-seeds R] [--bootstrap N]
                                                                  figure: curves or architectures
    dqlcs calibrate --seeds S [--alpha ...] [--gamma ...]         figure: residual.svg
    dqlcs benchmark PROBLEM --seeds S [OPTIONS]                   figure: benchmark.svg
    python3 docs/examples/python/SCRIPT.py --seeds S [OPTIONS]    figure: curves.svg
                  (a learner of the examples, run by Debian's python3 with the built package,
                  BUILD/python beside the dqlcs of --dqlcs, on PYTHONPATH)

A report on an experiment file that declares `replication_seeds` names them in its marker as
`--replication-seeds R`, the file's own, so that the document states the seeds of both blocks.
Nothing else runs. Everything outside the blocks is left as it is. With --at-seeds a Python
block is copied from FILE as it stands (marker and text): a learner in PyTorch draws its floats
with kernels chosen by the CPU, so its numbers are not the same on every machine, and the tests'
small copy must be. Relative paths are from the
project's root (the folder above this script).

Usage: tools/regen-results.py [--check | --markers] [--at-seeds S [--at-replication-seeds R]] [--only TEXT]
                              [--output OUT] [--dqlcs PATH] [FILE]
  FILE          default docs/results.md
  --at-seeds S  run every block at seeds S instead of its own, and say so in its marker (the
                tests' small copy: --at-seeds 1-3 --at-replication-seeds 4-6 --output
                tests/golden/results-small.md)
  --at-replication-seeds R
                with --at-seeds: the replication seeds of every block that names some
  --output OUT  write the document (and its figures) to OUT, not FILE
  --only TEXT   run only the blocks whose command contains TEXT (e.g. mixed_learners.toml;
                repeatable); every other block, and its figure, is kept as OUT has it
  --check       write nothing; exit 1 and name each block (text or figure) that differs from OUT's
  --markers     run nothing: check that every block is closed and names a command it may run
"""
import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BLOCK = re.compile(r"^<!-- generated: (.*?) -->\n(.*?)^<!-- end generated -->\n", re.M | re.S)
# The commands a block may run: each one's figures, the first of them that the command wrote.
FIGURES = {
    "report": ["figures/curves.svg", "figures/fig-architectures.svg"],
    "calibrate": ["residual.svg"],
    "benchmark": ["benchmark.svg"],
    "python3": ["curves.svg"],
}
PYTHON = "/usr/bin/python3"  # Debian's, with the packages tools/setup.sh installs
QUIET = {"report", "calibrate"}  # the commands with progress to silence


def command_of(text, where):
    """A block's command, checked: the words after `dqlcs`, or `python3 SCRIPT ...` whole."""
    words = shlex.split(text)
    if len(words) >= 2 and words[0] == "python3":
        if not re.fullmatch(r"docs/examples/python/[A-Za-z0-9_]+\.py", words[1]) or \
                not os.path.isfile(os.path.join(ROOT, words[1])):
            sys.exit(f"{where}: error: a Python block runs a script of docs/examples/python/, not `{words[1]}`")
    elif len(words) < 2 or words[0] != "dqlcs" or words[1] not in FIGURES or words[1] == "python3":
        sys.exit(f"{where}: error: a generated block must name `dqlcs report|calibrate|benchmark ...` or "
                 f"`python3 docs/examples/python/SCRIPT.py ...`, not `{text}`")
    else:
        words = words[1:]
    if "--seeds" not in words or words.index("--seeds") + 1 >= len(words):
        sys.exit(f"{where}: error: `{text}` names no `--seeds S`: the document states the seeds of every number")
    if any(w == "--out" or w.startswith("--out=") for w in words):
        sys.exit(f"{where}: error: `{text}` names --out: this script gives it")
    if words[0] == "report" and len(words) > 1 and not words[1].startswith("-"):
        if not os.path.isfile(os.path.join(ROOT, words[1])):
            sys.exit(f"{where}: error: no experiment file {words[1]}")
        with open(os.path.join(ROOT, words[1]), "rb") as f:
            declared = tomllib.load(f).get("experiment", {}).get("replication_seeds")
        named = words[words.index("--replication-seeds") + 1] if "--replication-seeds" in words else None
        if declared is not None and named != declared:
            sys.exit(f"{where}: error: {words[1]} declares replication_seeds = \"{declared}\": name them in the "
                     f"marker as `--replication-seeds {declared}`, so that the document states the seeds of both blocks")
    return words


def marker_of(words):
    """The marker's command: `dqlcs ...`, or `python3 SCRIPT ...` as it stands."""
    return shlex.join(words) if words[0] == "python3" else "dqlcs " + shlex.join(words)


def at_seeds(words, seeds, replication):
    out = list(words)
    out[out.index("--seeds") + 1] = seeds
    if "--replication-seeds" in out:
        if replication is None:
            sys.exit(f"regen-results: error: `dqlcs {shlex.join(words)}` names --replication-seeds: give "
                     "--at-replication-seeds too")
        out[out.index("--replication-seeds") + 1] = replication
    return out


def slug(words):
    """The block's figure name: its command's words, without the seeds, paths to their stem."""
    parts, skip = [], False
    for w in words:
        if skip:
            skip = False
            continue
        if w in ("--seeds", "--replication-seeds", "--published", "--jobs"):
            skip = True
            continue
        w = os.path.splitext(os.path.basename(w))[0] if "/" in w or w.endswith(".toml") else w.lstrip("-")
        parts.append(w)
    if parts == ["report"]:
        parts.append("chapter6")  # `dqlcs report` with no experiment file judges chapter 6
    return re.sub(r"[^A-Za-z0-9_.]+", "-", "-".join(parts)).strip("-")


def generate(dqlcs, words, where):
    """The block's text and its figure's bytes."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "r")
        env = None
        if words[0] == "python3":
            args = [PYTHON] + words[1:] + ["--out", out]
            package = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(dqlcs))), "python")
            env = dict(os.environ, PYTHONPATH=package, PYTHONDONTWRITEBYTECODE="1")
        else:
            args = [dqlcs] + words + ["--out", out] + (["--quiet"] if words[0] in QUIET else [])
        run = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, env=env)
        if run.returncode != 0:
            sys.exit(f"{where}: error: `{' '.join(args)}` failed ({run.returncode}):\n{run.stderr}")
        with open(os.path.join(out, "summary.md"), encoding="utf-8") as f:
            text = f.read()
        for figure in FIGURES[words[0]]:
            if os.path.isfile(os.path.join(out, figure)):
                with open(os.path.join(out, figure), "rb") as f:
                    return text, f.read()
        sys.exit(f"{where}: error: `{' '.join(args)}` wrote none of {', '.join(FIGURES[words[0]])}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", default=os.path.join(ROOT, "docs", "results.md"))
    ap.add_argument("--dqlcs", default=os.path.join(ROOT, "build", "release", "tools", "dqlcs"))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--markers", action="store_true")
    ap.add_argument("--at-seeds")
    ap.add_argument("--at-replication-seeds")
    ap.add_argument("--only", action="append")
    ap.add_argument("--output")
    a = ap.parse_args()
    for option, value in (("--at-seeds", a.at_seeds), ("--at-replication-seeds", a.at_replication_seeds)):
        if value is not None and not re.fullmatch(r"[0-9][0-9,\-]*", value):
            sys.exit(f"regen-results: error: {option} {value}: seeds as `1-3` or `1,4,9`")
    if a.at_replication_seeds is not None and a.at_seeds is None:
        sys.exit("regen-results: error: --at-replication-seeds goes with --at-seeds")
    if not a.markers and not os.access(a.dqlcs, os.X_OK):
        sys.exit(f"regen-results: error: no dqlcs at {a.dqlcs}: build it (cmake --build --preset release) or give --dqlcs")
    output = a.output or a.file
    stem = os.path.splitext(os.path.basename(output))[0]
    figures_dir = os.path.join(os.path.dirname(os.path.abspath(output)), "figures")
    text = open(a.file, encoding="utf-8").read()
    old = open(output, encoding="utf-8").read() if os.path.isfile(output) else ""
    old_blocks = {m.group(1): m.group(2) for m in BLOCK.finditer(old)}
    blocks = list(BLOCK.finditer(text))
    if len(re.findall(r"^<!-- generated:", text, re.M)) != len(blocks):
        sys.exit(f"{a.file}: error: a '<!-- generated: ... -->' marker without its '<!-- end generated -->'")
    out, at, stale, figures, names = [], 0, [], {}, set()
    for m in blocks:
        where = f"{a.file}:{text.count(chr(10), 0, m.start()) + 1}"
        words = command_of(m.group(1), where)
        if a.at_seeds is not None and words[0] == "python3":  # copied as FILE has it (see above)
            if not a.markers:
                out += [text[at:m.end()]]
                at = m.end()
            continue
        if a.at_seeds is not None:
            words = at_seeds(words, a.at_seeds, a.at_replication_seeds)
        name = f"{stem}-{slug(words)}.svg"
        if name in names:
            sys.exit(f"{where}: error: two blocks would draw figures/{name}: name different commands")
        names.add(name)
        if a.markers:
            continue
        marker = marker_of(words)
        if a.only is not None and not any(text_ in marker for text_ in a.only):
            if marker not in old_blocks:
                sys.exit(f"{where}: error: --only keeps `{marker}` as {output} has it, but it has no such block")
            out += [text[at:m.start()], f"<!-- generated: {marker} -->\n", old_blocks[marker], "<!-- end generated -->\n"]
            at = m.end()
            continue
        body, figure = generate(a.dqlcs, words, where)
        body += f"\n![{marker}](figures/{name})\n"
        path = os.path.join(figures_dir, name)
        on_disk = open(path, "rb").read() if os.path.isfile(path) else None
        if body != old_blocks.get(marker) or figure != on_disk:
            stale.append(f"{where}: {marker}" + ("" if figure == on_disk else f" (figures/{name})"))
        figures[path] = figure
        out += [text[at:m.start()], f"<!-- generated: {marker} -->\n", body, "<!-- end generated -->\n"]
        at = m.end()
    out.append(text[at:])
    if a.markers:
        print(f"{a.file}: {len(blocks)} generated blocks, each closed and naming a command it may run")
        return
    new = "".join(out)
    if a.check:
        if new != old and not stale:
            stale.append(f"{output}: the text outside the blocks differs from {a.file}'s")
        if stale:
            sys.exit(f"stale generated blocks of {output} (run /usr/bin/python3 tools/regen-results.py):\n  " +
                     "\n  ".join(stale))
        print(f"{output}: {len(blocks)} generated blocks and their figures, each as its command writes it")
        return
    os.makedirs(figures_dir, exist_ok=True)
    for path, figure in figures.items():
        if not os.path.isfile(path) or open(path, "rb").read() != figure:
            with open(path, "wb") as f:
                f.write(figure)
    if new != old:
        with open(output, "w", encoding="utf-8") as f:
            f.write(new)
    outside = "" if not old or BLOCK.sub("", new) == BLOCK.sub("", old) else f"; the text outside them from {a.file}"
    print(f"{output}: {len(blocks)} generated blocks, {len(stale)} rewritten{outside}")


if __name__ == "__main__":
    main()
