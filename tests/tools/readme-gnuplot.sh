#!/bin/sh
# The README's gnuplot line, run as a reader would after the quick start's run: it must read the
# run's trials.csv and plot the column headed "cycles".
# Usage: readme-gnuplot.sh DQLCS SOURCE_DIR
set -eu
dqlcs=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "readme-gnuplot: $*" >&2; exit 1; }
line=$(grep -m1 '^ *gnuplot -p -e ' "$src/README.md" | sed 's/^ *//')
[ -n "$line" ] || fail "README.md has no gnuplot line"
script=$(printf '%s\n' "$line" | sed -n "s/^gnuplot -p -e \"\(.*\)\"$/\1/p")
[ -n "$script" ] || fail "cannot read the gnuplot script out of: $line"
file=$(printf '%s\n' "$script" | sed -n "s/.*plot '\([^']*\)'.*/\1/p")
column=$(printf '%s\n' "$script" | sed -n 's/.*using 1:\([0-9]*\).*/\1/p')
[ -n "$file" ] && [ -n "$column" ] || fail "the line names no file or column: $line"
cd "$work"
"$dqlcs" run "$src/scenarios/thesis/approach_goal.toml" --quiet --out "$(dirname "$file")" >/dev/null
[ -e "$file" ] || fail "the run did not write $file"
header=$(head -1 "$file" | cut -d, -f"$column")
[ "$header" = "cycles" ] || fail "the line plots column $column of $file, '$header', not 'cycles'"
# The same script, drawn to a file: gnuplot must read every trial.
gnuplot -e "set terminal svg; set output 'curve.svg'; $script" 2>err.txt || fail "gnuplot failed: $(cat err.txt)"
[ -s curve.svg ] || fail "gnuplot drew nothing"
grep -q 'warning' err.txt && fail "gnuplot warned: $(cat err.txt)"
echo "README's gnuplot line plots '$header' (column $column) of $file"
