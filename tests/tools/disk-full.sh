#!/bin/sh
# A run that fills its disk fails naming the reason ("No space left on device"), leaves the
# previous set in --out exactly as it was and no staging folder behind; a checkpointed run that
# fills it can be resumed once there is room, and then writes what an uninterrupted run writes.
# The disk is a small tmpfs, so this needs root (mount); without it the test is skipped (77).
# Usage: disk-full.sh DQLCS SOURCE_DIR
set -eu
dqlcs=$1
src=$2
scenario="$src/scenarios/thesis/approach_goal.toml"
work=$(mktemp -d)
small="$work/small"
mkdir "$small"
cleanup() {
  umount "$small" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if [ "$(id -u)" != 0 ] || ! mount -t tmpfs -o size=1m tmpfs "$small" 2>/dev/null; then
  echo "disk-full: skipped (mounting a small tmpfs needs root)"
  exit 77
fi
fail() { echo "disk-full: $*" >&2; exit 1; }
cd "$work"

# The previous set: a short run that fits.
"$dqlcs" run "$scenario" --out "$small/out" -q >/dev/null
cp -a "$small/out" "$work/before"

# A long run with its trajectory does not fit.
if "$dqlcs" run "$scenario" --trials 20000 --trajectory --out "$small/out" -q >/dev/null 2>"$work/err"; then
  fail "a run that cannot fit on its disk succeeded"
fi
grep -q "No space left on device" "$work/err" || fail "the error does not name the reason: $(cat "$work/err")"
diff -r "$work/before" "$small/out" || fail "the previous set changed"
[ "$(ls -A "$small")" = "out" ] || fail "a staging folder was left behind: $(ls -A "$small")"
echo "plain run: $(cat "$work/err")"

# Checkpointed: it fails the same way, the previous set's files stay as they were, and once
# there is room (the tmpfs grown) --resume finishes it exactly.
args="--trials 6000 --trajectory --path --checkpoint-every 500 -q"
# shellcheck disable=SC2086
"$dqlcs" run "$scenario" $args --out "$work/whole" >/dev/null
# shellcheck disable=SC2086
if "$dqlcs" run "$scenario" $args --out "$small/out" >/dev/null 2>"$work/err"; then
  fail "a checkpointed run that cannot fit succeeded"
fi
grep -q "No space left on device" "$work/err" || fail "the error does not name the reason: $(cat "$work/err")"
for f in $(grep -v '^#' "$work/before/.dqlcs") .dqlcs; do
  cmp -s "$work/before/$f" "$small/out/$f" || fail "the previous set's $f changed"
done
[ -e "$small/out/checkpoint.dqlcs" ] || fail "no checkpoint to resume from"
echo "checkpointed run: $(cat "$work/err"); checkpoint after trial $(grep -a '^done ' "$small/out/checkpoint.dqlcs" | cut -d' ' -f2)"
mount -o remount,size=64m "$small"
"$dqlcs" run --resume "$small/out" -q >/dev/null
sed -i 's|"command": .*|"command": null,|' "$work/whole/summary.json" "$small/out/summary.json"
diff -r "$work/whole" "$small/out" || fail "the resumed run's files differ from the uninterrupted run's"
echo "resumed after the disk had room: identical to the uninterrupted run"
