#!/usr/bin/env python3
"""`dqlcs run`'s progress on an 80-column terminal: a 20,000-trial run leaves one line.

stderr is a pseudo-terminal of 80 columns; every redraw must fit in 79 columns (it never wraps)
and the run must end with exactly one newline on it. Piped, stderr gets plain lines, one per
tenth of the run; --quiet gives none.

Usage: progress-on-a-terminal.py DQLCS SOURCE_DIR WORKDIR
"""
import fcntl
import os
import pty
import shutil
import struct
import subprocess
import sys
import termios

dqlcs, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
args = [dqlcs, "run", os.path.join(src, "scenarios/thesis/approach_goal.toml"), "--trials", "20000",
        "--out", os.path.join(work, "out")]


def fail(msg):
    sys.exit(f"progress-on-a-terminal: {msg}")


master, slave = pty.openpty()
fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
p = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave)
os.close(slave)
seen = b""
while True:
    try:
        chunk = os.read(master, 65536)
    except OSError:  # the other end closed
        break
    if not chunk:
        break
    seen += chunk
out, _ = p.communicate()
os.close(master)
if p.returncode != 0:
    fail(f"exit {p.returncode}: {seen.decode(errors='replace')}")
text = seen.decode()
# The terminal turns "\n" into "\r\n".
lines = text.replace("\r\n", "\n").split("\n")
if lines[-1] != "" or len(lines) != 2:
    fail(f"expected one line on the terminal, got {len(lines) - 1}: {text[:400]!r}")
redraws = [r for r in lines[0].split("\r") if r]
if not redraws:
    fail("no progress was drawn")
widest = max(len(r) for r in redraws)
if widest > 79:
    fail(f"a redraw is {widest} columns wide on an 80-column terminal")
last = redraws[-1]
for part in ("20000/20000", "100%", "trials/s", "left"):
    if part not in last:
        fail(f"the last redraw lacks '{part}': {last!r}")
if b"approach_goal: seed 1, 20000 trials" not in out:
    fail(f"the summary belongs on stdout: {out[:200]!r}")

piped = subprocess.run(args, capture_output=True, text=True)
plain = [l for l in piped.stderr.splitlines() if l.startswith("trial ")]
if len(plain) != 10 or "\r" in piped.stderr:
    fail(f"piped, expected ten plain lines, got {len(plain)}: {piped.stderr[:400]!r}")
quiet = subprocess.run(args + ["--quiet"], capture_output=True, text=True)
if quiet.stderr:
    fail(f"--quiet still wrote: {quiet.stderr[:200]!r}")
print(f"one line of {len(redraws)} redraws, at most {widest} columns; piped: {len(plain)} lines")
