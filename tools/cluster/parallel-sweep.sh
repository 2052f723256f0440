#!/usr/bin/env bash
# A dqlcs sweep with GNU parallel (Debian's `parallel`): N shards (`dqlcs sweep ... --shard I/N`)
# run J at a time, here or on other machines over ssh, then `dqlcs merge` into WORK/merged/,
# byte-identical to one `dqlcs sweep --out`.
#
#   tools/cluster/parallel-sweep.sh --shards N --dir WORK [options] -- SWEEP-ARGUMENTS...
#
# Options: --dqlcs PATH (default: the dqlcs on PATH, else build/release/tools/dqlcs), --jobs J
# (shards at a time on each machine; default 1 with --sshlogin, else the cores), --sshlogin
# LOGINS (parallel's: host1,host2 or 4/host1,:; the machines must see WORK, the scenarios and
# dqlcs at the same paths, and the working directory too), --jobs-per-shard K (dqlcs sweep
# --jobs; default 1).
#
# Every shard runs with --resume, so running the same command again after a failure (a machine
# went away, a shard was killed) finishes only what is missing. The merge runs only when every
# shard succeeded; a failed shard's log is WORK/logs/shard-I.err.
set -euo pipefail
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }
shards="" work="" dqlcs="" jobs="" ssh="" per_shard=1
while [ $# -gt 0 ]; do
  case $1 in
    --shards) shards=$2; shift 2 ;;
    --dir) work=$2; shift 2 ;;
    --dqlcs) dqlcs=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --sshlogin) ssh=$2; shift 2 ;;
    --jobs-per-shard) per_shard=$2; shift 2 ;;
    -h|--help) usage 0 ;;
    --) shift; break ;;
    *) echo "parallel-sweep: unknown option '$1'" >&2; usage ;;
  esac
done
[ -n "$shards" ] && [ "$shards" -ge 1 ] && [ -n "$work" ] && [ $# -gt 0 ] || usage
command -v parallel >/dev/null || { echo "parallel-sweep: needs GNU parallel (Debian: parallel)" >&2; exit 2; }
if [ -z "$dqlcs" ]; then dqlcs=$(command -v dqlcs || echo "$PWD/build/release/tools/dqlcs"); fi
dqlcs=$(cd "$(dirname "$dqlcs")" && pwd)/$(basename "$dqlcs")
mkdir -p "$work/logs"
work=$(cd "$work" && pwd)
[ -n "$jobs" ] || { [ -n "$ssh" ] && jobs=1 || jobs=$(nproc); }
remote=()
[ -z "$ssh" ] || remote=(--sshlogin "$ssh" --workdir "$PWD")
status=0
# One command line for every shard, its words quoted for the shell that parallel runs it in.
q=$(printf '%q' "$work")
command_line="$(printf '%q ' "$dqlcs" sweep "$@")--shard {}/$shards --out $q/shard-{} --resume --jobs $per_shard"
command_line="$command_line >$q/logs/shard-{}.out 2>$q/logs/shard-{}.err"
parallel --will-cite --jobs "$jobs" --halt never "${remote[@]}" "$command_line" ::: $(seq 0 $((shards - 1))) ||
  status=$?
if [ "$status" != 0 ]; then
  echo "parallel-sweep: $status shard(s) failed (logs in $work/logs/); run the same command again to finish them" >&2
  exit 1
fi
dirs=()
for i in $(seq 0 $((shards - 1))); do dirs+=("$work/shard-$i"); done
"$dqlcs" merge "${dirs[@]}" --out "$work/merged"
