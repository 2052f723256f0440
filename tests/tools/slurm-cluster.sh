#!/bin/bash
# The Slurm recipe on a real one-node Slurm cluster started here (Debian's slurm-wlm and munge,
# no systemd): a sweep of two thesis scenarios over 40 seeds in 4 shards, merged; again with one
# shard made to fail (its --out a file: the merge job is cancelled, not left pending), then
# resubmitted with --resume; and with the GNU parallel recipe. All three merge to the files of
# one `dqlcs sweep`, byte for byte. Every
# daemon it starts is stopped again by its process id. Skipped (77) only when not root.
# Usage: slurm-cluster.sh DQLCS SOURCE_DIR
set -euo pipefail
dqlcs=$1
src=$2
[ "$(id -u)" = 0 ] || { echo "slurm-cluster: skipped: starting slurmctld, slurmd and munged needs root"; exit 77; }
for d in munged slurmctld slurmd sbatch; do
  command -v "$d" >/dev/null || [ -x "/usr/sbin/$d" ] || { echo "slurm-cluster: no $d: run tools/setup.sh" >&2; exit 1; }
done
work=$(mktemp -d)
chmod 755 "$work"
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap stop EXIT
fail() {
  echo "slurm-cluster: $*" >&2
  tail -5 "$work"/log/* >&2 2>/dev/null || true
  exit 1
}
pid_of() { # a daemon's pid file, once it is there
  for _ in $(seq 100); do [ -s "$1" ] && { cat "$1"; return; }; sleep 0.1; done
  fail "no $1"
}

# munge: its own key, socket and files, run as the munge user.
mkdir -p "$work/munge" "$work/log" "$work/state" "$work/spool"
dd if=/dev/urandom of="$work/munge/key" bs=1024 count=1 2>/dev/null
chown -R munge:munge "$work/munge"
chmod 700 "$work/munge"
chmod 400 "$work/munge/key"
runuser -u munge -- /usr/sbin/munged --key-file="$work/munge/key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" --log-file="$work/munge/log" --force
pids+=("$(pid_of "$work/munge/munged.pid")")

# A one-node cluster on loopback, on ports of its own.
host=$(hostname -s)
port=$((20000 + $$ % 20000))
cat >"$work/slurm.conf" <<CONF
ClusterName=dqlcstest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
DependencyParameters=kill_invalid_depend
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=dqlcs Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
/usr/sbin/slurmctld -f "$SLURM_CONF" -i
pids+=("$(pid_of "$work/slurmctld.pid")")
/usr/sbin/slurmd -f "$SLURM_CONF"
pids+=("$(pid_of "$work/slurmd.pid")")
for _ in $(seq 100); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %t | grep -q idle || fail "the node did not come up: $(sinfo 2>&1)"
echo "slurm-cluster: one node up ($host, ports $port-$((port + 1)))"

cd "$work"
mkdir -p scenarios
cp -r "$src/scenarios/thesis" "$src/scenarios/shared" scenarios/
args=(scenarios/thesis/approach_goal.toml scenarios/thesis/seek_goal_modular.toml --seeds 1-40)
"$dqlcs" sweep "${args[@]}" --out whole >/dev/null
recipe="$src/tools/cluster/slurm-sweep.sh"

"$recipe" --shards 4 --dir a --dqlcs "$dqlcs" --wait -- "${args[@]}" || fail "the recipe failed"
diff -r whole a/merged || fail "the Slurm sweep's files differ from one sweep's"
echo "slurm-cluster: 4 shards and a merge job: identical to one sweep"

mkdir b
touch b/shard-2 # shard 2 cannot write its folder: it fails
if "$recipe" --shards 4 --dir b --dqlcs "$dqlcs" --wait -- "${args[@]}" 2>err; then fail "a failed shard went unnoticed"; fi
grep -q "unfinished shards: 2" err || fail "unexpected message: $(cat err)"
[ -z "$(squeue -h)" ] || fail "jobs left in the queue: $(squeue)"
[ ! -e b/merged ] || fail "the merge ran after a failed shard"
echo "slurm-cluster: a failed shard: the merge job was cancelled ($(cat err))"
rm b/shard-2
"$recipe" --resubmit --dir b --wait || fail "the resubmitted shard failed"
diff -r whole b/merged || fail "the resubmitted sweep's files differ from one sweep's"
echo "slurm-cluster: resubmitted with --resume: identical to one sweep"

"$src/tools/cluster/parallel-sweep.sh" --shards 4 --dir c --dqlcs "$dqlcs" -- "${args[@]}" >/dev/null
diff -r whole c/merged || fail "the GNU parallel sweep's files differ from one sweep's"
echo "slurm-cluster: the GNU parallel recipe: identical to one sweep"
