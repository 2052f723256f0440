#!/bin/sh
# Sweep shards on one machine: four shards merged equal one sweep byte for byte; a doctored set of
# shard folders (a run missing, a run twice, a damaged run, a scenario edited since) is refused
# with the file named, writing nothing; a shard stopped by SIGTERM loses no finished run, one
# killed by SIGKILL leaves no partial run, and resumed either merges to the same files; the GNU
# parallel recipe gives the same files too, here and through its --sshlogin path.
# Usage: shards.sh DQLCS SOURCE_DIR
set -eu
dqlcs=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "shards: $*" >&2; exit 1; }
# The scenarios, copied so that the test can edit one; paths relative to the working directory.
mkdir -p "$work/scenarios"
cp -r "$src/scenarios/thesis" "$src/scenarios/shared" "$work/scenarios/"
cd "$work"
set -- scenarios/thesis/approach_goal.toml scenarios/thesis/seek_goal_modular.toml --seeds 1-40 --bootstrap 200
"$dqlcs" sweep "$@" --out whole >whole.txt

for i in 0 1 2 3; do "$dqlcs" sweep "$@" --shard "$i/4" --out "shard-$i" >/dev/null; done
"$dqlcs" merge shard-0 shard-1 shard-2 shard-3 --out merged >merged.txt
diff -r whole merged || fail "the merged files differ from one sweep's"
sed 's|merged/|whole/|g' merged.txt | cmp -s - whole.txt || fail "merge printed another table than sweep"
echo "4 shards merged: identical to one sweep"

# Doctored folders: each refused, naming the file, nothing written.
expect_refused() { # what, then the grep pattern of the message
  if "$dqlcs" merge shard-0 shard-1 shard-2 shard-3 --out refused >/dev/null 2>err; then fail "merged $1"; fi
  grep -q "$2" err || fail "$1: unexpected message: $(cat err)"
  [ ! -e refused ] || fail "$1: merge wrote files"
  echo "refused $1: $(head -1 err)"
}
run=$(ls shard-2/runs/approach_goal | head -1)
mv "shard-2/runs/approach_goal/$run" saved.run
expect_refused "a missing run" "shard-2/runs/approach_goal/$run: error: .* is missing; it is shard 2/4's"
cp saved.run "shard-1/runs/approach_goal/$run"
cp saved.run "shard-2/runs/approach_goal/$run"
expect_refused "a run twice" "shard-2/runs/approach_goal/$run: error: .* is also in .*shard-1/runs/approach_goal/$run"
rm "shard-1/runs/approach_goal/$run"
head -c 200 saved.run >"shard-2/runs/approach_goal/$run"
expect_refused "a truncated run" "shard-2/runs/approach_goal/$run: error: .* damaged"
cp saved.run "shard-2/runs/approach_goal/$run"
cp scenarios/thesis/seek_goal_modular.toml saved.toml
echo "# edited" >>scenarios/thesis/seek_goal_modular.toml
expect_refused "an edited scenario" "seek_goal_modular.toml: error: the scenario .* has changed since the shards ran"
cp saved.toml scenarios/thesis/seek_goal_modular.toml
"$dqlcs" sweep "$@" --shard 1/4 --out other --last 10 >/dev/null
if "$dqlcs" merge shard-0 other shard-2 shard-3 --out refused >/dev/null 2>err; then fail "merged another sweep's shard"; fi
grep -q "other: error: a shard of another sweep" err || fail "another sweep's shard: $(cat err)"
echo "refused another sweep's shard: $(head -1 err)"
if "$dqlcs" merge shard-0 shard-1 shard-3 --out refused >/dev/null 2>err; then fail "merged without a shard"; fi
grep -q "shard 2/4 is missing" err || fail "a missing shard: $(cat err)"

# A shard stopped by SIGTERM mid-way, then resumed.
"$dqlcs" sweep scenarios/thesis/seek_goal_modular.toml --seeds 1-200 --out long >/dev/null
"$dqlcs" sweep scenarios/thesis/seek_goal_modular.toml --seeds 1-200 --shard 0/2 --out long-0 >/dev/null
# Shard 1/2 started in the background, once it has written its first runs: its pid in $pid.
start_long_shard() {
  "$dqlcs" sweep scenarios/thesis/seek_goal_modular.toml --seeds 1-200 --shard 1/2 --out long-1 --jobs 2 >/dev/null 2>err &
  pid=$!
  i=0
  while [ "$(ls long-1/runs/seek_goal_modular 2>/dev/null | wc -l)" -lt 5 ]; do
    i=$((i + 1))
    [ $i -lt 3000 ] || fail "the shard wrote no runs"
    sleep 0.01
  done
}
start_long_shard
kill -TERM $pid
status=0
wait $pid || status=$?
[ $status = 143 ] || fail "a shard stopped by SIGTERM exited $status, not 143"
grep -q "stopped by SIGTERM after" err || fail "unexpected message: $(cat err)"
if ls -a long-1/runs/seek_goal_modular | grep -v '\.run$' | grep -qv '^\.\.\{0,1\}$'; then
  fail "the stopped shard left a partial file"
fi
if "$dqlcs" merge long-0 long-1 --out long-merged >/dev/null 2>&1; then fail "merged a stopped shard"; fi
"$dqlcs" sweep scenarios/thesis/seek_goal_modular.toml --seeds 1-200 --shard 1/2 --out long-1 --resume >resumed.txt
grep -q "were done" resumed.txt || fail "unexpected resume output: $(cat resumed.txt)"
"$dqlcs" merge long-0 long-1 --out long-merged >/dev/null
diff -r long long-merged || fail "the resumed shard's merge differs from one sweep's"
echo "stopped by SIGTERM ($(cut -c1-90 err)...), resumed: identical"

# Killed outright (SIGKILL: no chance to tidy up), then resumed.
rm -rf long-1
start_long_shard
kill -9 $pid
wait $pid 2>/dev/null || true
"$dqlcs" sweep scenarios/thesis/seek_goal_modular.toml --seeds 1-200 --shard 1/2 --out long-1 --resume >/dev/null
if ls -a long-1/runs/seek_goal_modular | grep -v '\.run$' | grep -qv '^\.\.\{0,1\}$'; then
  fail "the resumed shard left a killed one's temporary file"
fi
rm -rf long-merged
"$dqlcs" merge long-0 long-1 --out long-merged >/dev/null
diff -r long long-merged || fail "the shard resumed after SIGKILL merges to other files"
echo "killed with SIGKILL, resumed: identical"

# The GNU parallel recipe, here and through its ssh path (':' is this machine to parallel).
"$src/tools/cluster/parallel-sweep.sh" --shards 3 --dir par --dqlcs "$dqlcs" -- "$@" >/dev/null
diff -r whole par/merged || fail "the GNU parallel recipe's files differ from one sweep's"
"$src/tools/cluster/parallel-sweep.sh" --shards 2 --dir par-ssh --dqlcs "$dqlcs" --sshlogin 2/: -- "$@" >/dev/null
diff -r whole par-ssh/merged || fail "the GNU parallel recipe over --sshlogin gives other files"
echo "tools/cluster/parallel-sweep.sh: identical, also with --sshlogin"
