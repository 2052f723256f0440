#!/usr/bin/env python3
"""The structure of the tree: the libraries stand on each other in one order (core < devices <
dsl < tools' application layer; python/ on all of them), no file of a library includes one above
it, no file of the libraries, tools/ or python/ grows past 800 lines (#52); as issue #26 left
tools/: every file of the application layer includes only its own folder and the folders below
it, no header includes itself round a circle, the command line's main stays a table of commands;
and core's experiment runner includes no learner.

Usage: check-structure.py SOURCE_DIR. Exit 0 when all holds; else each breach on a line, exit 1.
"""
import os
import re
import sys

# The floors of tools/app, lowest first; tools/cli stands on all of them.
FLOORS = ["output", "figures", "running", "timing", "measure"]
MAX_LINES = 800
# The libraries, lowest first, by the folder of their headers (dqlcs/<name>/): each includes only
# its own and those below. tools/ holds dqlcs::app (dqlcs/app/, dqlcs/dqlcs.hpp); python/ binds them all.
LIBRARIES = [("core", "core"), ("devices", "devices"), ("dsl", "dsl"), ("tools", "app")]
CAPPED = ["core", "devices", "dsl", "tools", "python"]  # folders whose every file stays under MAX_LINES
# Files that must not include these: the experiment runner knows no learner (#26).
FORBIDDEN = {
    os.path.join("core", "include", "dqlcs", "core", "experiment.hpp"): [
        "dqlcs/core/qlcs.hpp", "dqlcs/core/bba.hpp", "dqlcs/core/learner.hpp", "dqlcs/core/dqlcs.hpp",
        "dqlcs/core/task.hpp"],
    os.path.join("core", "src", "experiment.cpp"): [
        "dqlcs/core/qlcs.hpp", "dqlcs/core/bba.hpp", "dqlcs/core/learner.hpp", "dqlcs/core/dqlcs.hpp",
        "dqlcs/core/task.hpp"],
}
MAX_MAIN_LINES = 200  # tools/dqlcs.cpp: main and its table of commands (about 150 lines)
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def floor_of(path):
    """The floor index of a file of tools/app or tools/cli (None for any other file)."""
    parts = path.split(os.sep)
    if parts[:2] == ["tools", "cli"] or path == os.path.join("tools", "dqlcs.cpp"):
        return len(FLOORS)
    if parts[:2] != ["tools", "app"]:
        return None
    if parts[-2:] == ["dqlcs", "dqlcs.hpp"]:  # the library's one public header: above every floor
        return len(FLOORS)
    for room in parts:
        if room in FLOORS:
            return FLOORS.index(room)
    return -1  # version.hpp.in and the like: below every floor


def floor_of_include(name):
    m = re.match(r"dqlcs/app/([a-z_]+)/", name)
    if m:
        return FLOORS.index(m.group(1)) if m.group(1) in FLOORS else None
    if name == "dqlcs/app/version.hpp":
        return -1
    return None


def main(src):
    os.chdir(src)
    problems = []
    graph = {}
    libraries = [folder for folder, _ in LIBRARIES]
    for folder in CAPPED:
        for root, _, files in os.walk(folder):
            for f in sorted(files):
                path = os.path.join(root, f)
                if not f.endswith((".cpp", ".hpp", ".in", ".py")):
                    continue
                text = open(path, encoding="utf-8").read()
                lines = text.count("\n")
                if lines > MAX_LINES:
                    problems.append(f"{path}: {lines} lines, over {MAX_LINES}")
                if folder not in libraries:
                    continue
                mine = libraries.index(folder)
                for inc in INCLUDE.findall(text):
                    for k, (above, headers) in enumerate(LIBRARIES[mine + 1:], mine + 1):
                        if inc.startswith(f"dqlcs/{headers}/") or (headers == "app" and inc == "dqlcs/dqlcs.hpp"):
                            problems.append(f"{path}: includes {inc}, of {above}/, a library above {folder}/")
    for root, _, files in os.walk("tools"):
        for f in sorted(files):
            path = os.path.join(root, f)
            if not f.endswith((".cpp", ".hpp", ".in")):
                continue
            text = open(path, encoding="utf-8").read()
            mine = floor_of(path)
            includes = INCLUDE.findall(text)
            if path.endswith(".hpp"):
                graph[path] = includes
            if mine is None:
                continue
            for inc in includes:
                if inc.startswith("cli/") and mine < len(FLOORS):
                    problems.append(f"{path}: includes {inc}, the command line, from the application layer")
                theirs = floor_of_include(inc)
                if theirs is not None and theirs > mine:
                    problems.append(f"{path}: includes {inc}, a floor above its own "
                                    f"({FLOORS[theirs]} above {FLOORS[mine] if mine >= 0 else 'the version'})")
    for path, banned in FORBIDDEN.items():
        for inc in INCLUDE.findall(open(path, encoding="utf-8").read()):
            if inc in banned:
                problems.append(f"{path}: includes {inc}; the experiment runner knows no learner")
    main_lines = open(os.path.join("tools", "dqlcs.cpp"), encoding="utf-8").read().count("\n")
    if main_lines > MAX_MAIN_LINES:
        problems.append(f"tools/dqlcs.cpp: {main_lines} lines; main is a table of commands (at most {MAX_MAIN_LINES})")

    # Circles among the headers: resolve an include to a header of tools/ by its path.
    def resolve(inc):
        for base in (os.path.join("tools", "app", "include"), "tools"):
            p = os.path.normpath(os.path.join(base, inc))
            if p in graph:
                return p
        return None

    state = {}
    stack = []

    def visit(h):
        state[h] = 1
        stack.append(h)
        for inc in graph[h]:
            n = resolve(inc)
            if n is None:
                continue
            if state.get(n) == 1:
                problems.append("a circle of includes: " + " -> ".join(stack[stack.index(n):] + [n]))
            elif n not in state:
                visit(n)
        stack.pop()
        state[h] = 2

    for h in sorted(graph):
        if h not in state:
            visit(h)
    for p in problems:
        print(p)
    print(f"libraries {' < '.join(f for f, _ in LIBRARIES)}, {len(graph)} headers of tools/, floors "
          f"{' < '.join(FLOORS)} < cli: "
          f"{'no breach' if not problems else str(len(problems)) + ' breaches'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
