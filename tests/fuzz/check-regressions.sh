#!/usr/bin/env bash
# Every input that ever failed the fuzzer (tests/fuzz/regressions/) is, for `dqlcs check`, a
# scenario or a located error: exit 0 or 2, never a crash. Two are the inputs #13 names for known
# toml++ 3.3.0 parser bugs (upstream issues #190, #295: an internal assert on `[[.x]]` when
# toml++'s asserts are on, an unreachable branch on a section sign after a key); with Debian's
# toml++ both give a located error here, in Release and under the sanitizers alike, and this
# keeps it so. The fuzz preset leaves -fsanitize=unreachable out so fuzzing can go past the
# second if it is ever reached.
# Usage: check-regressions.sh DQLCS REGRESSIONS_DIR
set -uo pipefail
dqlcs=$1
status=0
for f in "$2"/*; do
  "$dqlcs" check "$f" >/dev/null 2>"${TMPDIR:-/tmp}/fuzz-regression.err"
  rc=$?
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 2 ]; then
    echo "$f: dqlcs check exited $rc (0 or 2 expected):"
    cat "${TMPDIR:-/tmp}/fuzz-regression.err"
    status=1
  elif [ "$rc" -eq 2 ] && ! grep -q "error: " "${TMPDIR:-/tmp}/fuzz-regression.err"; then
    echo "$f: exit 2 without an error message"
    status=1
  fi
done
exit $status
