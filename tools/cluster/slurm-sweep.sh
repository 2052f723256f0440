#!/usr/bin/env bash
# A dqlcs sweep on a Slurm cluster: a job array of N shards (`dqlcs sweep ... --shard I/N`), then
# a merge job that runs once every shard has succeeded (`dqlcs merge`), into files byte-identical
# to one `dqlcs sweep --out`. The folder WORK must be on a file system every node sees.
#
#   tools/cluster/slurm-sweep.sh --shards N --dir WORK [options] -- SWEEP-ARGUMENTS...
#       submits the array and the merge job; WORK/merged/ gets the sweep's files
#   tools/cluster/slurm-sweep.sh --resubmit --dir WORK [options]
#       submits again, with --resume, the shards that have not finished (a node failed, a job
#       was cancelled or ran out of time), and a new merge job
#
# Options: --dqlcs PATH (default: the dqlcs on PATH, else build/release/tools/dqlcs), --sbatch
# "OPTIONS" (added to every sbatch: --partition, --time, --account ...), --wait (wait for the
# merge job; exit 0 only when WORK/merged is complete). Each shard uses the CPUs Slurm gives it
# (--cpus-per-task in --sbatch; dqlcs sweep --jobs follows SLURM_CPUS_PER_TASK).
#
# A shard that fails leaves its finished runs; the merge job that depends on it is cancelled, not
# left pending (--kill-on-invalid-dep=yes), and --resubmit finishes the work. The generated job
# scripts are WORK/shard.sbatch and WORK/merge.sbatch.
set -euo pipefail
usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }
shards="" work="" dqlcs="" extra="" wait=0 resubmit=0
while [ $# -gt 0 ]; do
  case $1 in
    --shards) shards=$2; shift 2 ;;
    --dir) work=$2; shift 2 ;;
    --dqlcs) dqlcs=$2; shift 2 ;;
    --sbatch) extra=$2; shift 2 ;;
    --wait) wait=1; shift ;;
    --resubmit) resubmit=1; shift ;;
    -h|--help) usage 0 ;;
    --) shift; break ;;
    *) echo "slurm-sweep: unknown option '$1'" >&2; usage ;;
  esac
done
[ -n "$work" ] || usage
command -v sbatch >/dev/null || { echo "slurm-sweep: no sbatch here: run it on a Slurm login node" >&2; exit 2; }
mkdir -p "$work/logs" "$work/done"
work=$(cd "$work" && pwd)
if [ "$resubmit" = 0 ]; then
  [ -n "$shards" ] && [ "$shards" -ge 1 ] && [ $# -gt 0 ] || usage
  [ ! -e "$work/sweep.args" ] || { echo "slurm-sweep: $work holds a sweep already; use --resubmit" >&2; exit 2; }
  if [ -z "$dqlcs" ]; then dqlcs=$(command -v dqlcs || echo "$PWD/build/release/tools/dqlcs"); fi
  dqlcs=$(cd "$(dirname "$dqlcs")" && pwd)/$(basename "$dqlcs")
  # The sweep's arguments, one a line (so that spaces survive), the dqlcs and the shard count.
  printf '%s\n' "$@" >"$work/sweep.args"
  printf '%s\n' "$dqlcs" >"$work/dqlcs.path"
  printf '%s\n' "$shards" >"$work/shards"
  printf '%s\n' "$PWD" >"$work/cwd"
  cat >"$work/shard.sbatch" <<SCRIPT
#!/usr/bin/env bash
# A shard of the sweep in $work (written by tools/cluster/slurm-sweep.sh).
set -euo pipefail
cd "\$(cat "$work/cwd")"
mapfile -t args <"$work/sweep.args"
i=\$SLURM_ARRAY_TASK_ID
"\$(cat "$work/dqlcs.path")" sweep "\${args[@]}" --shard "\$i/$shards" --out "$work/shard-\$i" --resume \\
  --jobs "\${SLURM_CPUS_PER_TASK:-1}"
touch "$work/done/shard-\$i"
SCRIPT
  cat >"$work/merge.sbatch" <<SCRIPT
#!/usr/bin/env bash
# The merge of the sweep in $work (written by tools/cluster/slurm-sweep.sh).
set -euo pipefail
cd "\$(cat "$work/cwd")"
dirs=()
for i in \$(seq 0 \$(($shards - 1))); do dirs+=("$work/shard-\$i"); done
"\$(cat "$work/dqlcs.path")" merge "\${dirs[@]}" --out "$work/merged"
touch "$work/done/merged"
SCRIPT
  todo=$(seq -s, 0 $((shards - 1)))
else
  [ -e "$work/sweep.args" ] || { echo "slurm-sweep: $work holds no sweep to resubmit" >&2; exit 2; }
  shards=$(cat "$work/shards")
  todo=""
  for i in $(seq 0 $((shards - 1))); do
    [ -e "$work/done/shard-$i" ] || todo="$todo${todo:+,}$i"
  done
  rm -f "$work/done/merged"
fi
cd "$(cat "$work/cwd")"
dependency=""
if [ -n "$todo" ]; then
  # shellcheck disable=SC2086
  array=$(sbatch --parsable $extra --job-name=dqlcs-shard --array="$todo" \
    --output="$work/logs/shard-%a.out" "$work/shard.sbatch")
  array=${array%%;*}
  dependency="--dependency=afterok:$array --kill-on-invalid-dep=yes"
  echo "slurm-sweep: shards $todo of $shards: job array $array"
fi
# shellcheck disable=SC2086
merge=$(sbatch --parsable $extra $dependency --job-name=dqlcs-merge --output="$work/logs/merge.out" \
  "$work/merge.sbatch")
merge=${merge%%;*}
echo "slurm-sweep: merge: job $merge; its files go to $work/merged/"
[ "$wait" = 1 ] || exit 0
while squeue -h -j "$merge" 2>/dev/null | grep -q .; do sleep 1; done
if [ -e "$work/done/merged" ]; then
  echo "slurm-sweep: done: $work/merged/"
else
  failed=""
  for i in $(seq 0 $((shards - 1))); do [ -e "$work/done/shard-$i" ] || failed="$failed $i"; done
  echo "slurm-sweep: the merge did not run; unfinished shards:${failed:- none} (logs in $work/logs/);" \
    "--resubmit --dir $work finishes them" >&2
  exit 1
fi
