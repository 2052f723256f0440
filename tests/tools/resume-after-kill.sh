#!/bin/sh
# A run killed mid-way (SIGKILL, no chance to tidy up) and resumed with `dqlcs run --resume`
# writes byte-identical files to an uninterrupted run; an edited scenario is refused on resume.
# Usage: resume-after-kill.sh DQLCS SOURCE_DIR
set -eu
dqlcs=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The scenario and what it includes, copied so that the test can edit it.
mkdir -p "$work/scenarios"
cp -r "$src/scenarios/thesis" "$src/scenarios/shared" "$work/scenarios/"
scenario="$work/scenarios/thesis/approach_goal.toml"
args="run $scenario --trials 6000 --checkpoint-every 300 --path --trajectory --out out -q"
fail() { echo "resume-after-kill: $*" >&2; exit 1; }

mkdir "$work/whole" "$work/killed"
(cd "$work/whole" && "$dqlcs" $args >/dev/null)
[ ! -e "$work/whole/out/checkpoint.dqlcs" ] || fail "a finished run left its checkpoint behind"

cd "$work/killed"
"$dqlcs" $args >/dev/null &
pid=$!
i=0
while [ ! -e out/checkpoint.dqlcs ]; do
  i=$((i + 1))
  [ $i -lt 2000 ] || fail "no checkpoint appeared"
  sleep 0.01
done
kill -9 $pid
wait $pid 2>/dev/null && fail "the run finished before it could be killed" || true
done_trials=$(grep -a '^done ' out/checkpoint.dqlcs | cut -d' ' -f2)
[ -n "$done_trials" ] && [ "$done_trials" -lt 6000 ] || fail "the checkpoint is not mid-way: done '$done_trials'"
[ ! -e out/summary.json ] || fail "the killed run left outputs"
echo "killed after the checkpoint at trial $done_trials"

# An edited scenario is refused, and leaves the checkpoint as it was.
cp "$scenario" "$work/saved.toml"
echo "# edited" >>"$scenario"
if (cd / && "$dqlcs" run --resume "$work/killed/out" -q >/dev/null 2>"$work/err"); then
  fail "resumed with an edited scenario"
fi
grep -q "has changed since the checkpoint" "$work/err" || fail "unexpected message: $(cat "$work/err")"
cp "$work/saved.toml" "$scenario"
# Other options do not go with --resume.
if "$dqlcs" run --resume out --seed 3 >/dev/null 2>&1; then fail "--resume took --seed"; fi

# Resumed from another working directory: the run's own comes back from the checkpoint.
(cd / && "$dqlcs" run --resume "$work/killed/out" -q >/dev/null)
[ ! -e out/checkpoint.dqlcs ] || fail "the resumed run left its checkpoint behind"
diff -r "$work/whole/out" "$work/killed/out" || fail "the resumed run's files differ from the uninterrupted run's"
echo "resumed run identical: $(ls "$work/killed/out" | tr '\n' ' ')"
