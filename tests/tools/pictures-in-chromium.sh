#!/usr/bin/env bash
# Opens `dqlcs draw`'s SVG and `dqlcs replay`'s page in headless Chromium (Debian's chromium, from
# tools/setup.sh), offline, as a reader would, and checks what they show. The room:
#   - every text (names, tick labels, start labels, legend, caption) lies wholly on the canvas;
#   - each robot's start pose is drawn, and the drawn robot's sensor cones: a sonar lobe, the
#     goal detectors and a bumper for each of its three sensor groups;
#   - the screenshot is not blank;
#   - docs/figures/draw-mixed_learners.svg is the drawing this build makes (the docs are current:
#     tools/docs/screenshots.sh regenerates it and its screenshot).
# The replay of trial 3 of a run:
#   - opened at a cycle (#cycle=K), its panel shows that cycle's condition and action as path.csv
#     has them, and the sonar echoes;
#   - played (#play, in the browser's virtual time) it reaches the trial's end and says how it ended;
#   - it fetches nothing: the console reports no blocked or failed load.
# Usage: pictures-in-chromium.sh DQLCS SOURCE_DIR WORK_DIR
set -euo pipefail
. "$(dirname "$0")/chromium.sh" "$@" # dqlcs, src, work and run_chromium
fail=0
"$dqlcs" draw scenarios/examples/mixed_learners.toml --plot "$work/mixed.svg" 2> /dev/null
"$dqlcs" draw scenarios/examples/gaff_three_robots.toml --robot c --plot "$work/three.svg"
if ! cmp -s "$work/mixed.svg" docs/figures/draw-mixed_learners.svg; then
  echo "FAIL: docs/figures/draw-mixed_learners.svg is stale: run tools/docs/screenshots.sh"; fail=1
fi
check() { # check NAME ROBOTS: NAME.svg inlined in a page whose script measures what is drawn
  local name=$1 robots=$2
  {
    printf '<!DOCTYPE html><html><head><meta charset="utf-8"><title>%s</title></head><body>\n' "$name"
    cat "$work/$name.svg"
    cat <<'JS'
<script>
const svg = document.querySelector('svg');
const W = svg.width.baseVal.value, H = svg.height.baseVal.value;
const outside = [];
for (const t of svg.querySelectorAll('text')) {
  const b = t.getBBox();
  if (b.width === 0 || b.x < -0.5 || b.y < -0.5 || b.x + b.width > W + 0.5 || b.y + b.height > H + 0.5)
    outside.push(t.textContent);
}
const result = {
  texts: svg.querySelectorAll('text').length,
  outside: outside,
  starts: svg.querySelectorAll('g.start').length,
  cones: svg.querySelectorAll('svg.sensors path').length,
};
document.body.insertAdjacentHTML('beforeend', '<pre id="result">' + JSON.stringify(result) + '</pre>');
</script></body></html>
JS
  } > "$work/$name.html"
  run_chromium "p-$name" --dump-dom "file://$work/$name.html" > "$work/$name.dom" 2> "$work/$name.log"
  local result
  result=$(grep -o '<pre id="result">{[^<]*' "$work/$name.dom" | sed 's/<pre id="result">//' | sed 's/&quot;/"/g')
  echo "$name: $result"
  case "$result" in *'"outside":[]'*) ;; *) echo "FAIL: $name: text off the canvas"; fail=1 ;; esac
  case "$result" in *"\"starts\":$robots,"*) ;; *) echo "FAIL: $name: not $robots start poses drawn"; fail=1 ;; esac
  case "$result" in *'"cones":9'*) ;; *) echo "FAIL: $name: not 9 cones (3 groups: sonar, goal detectors, bumper)"; fail=1 ;; esac
  run_chromium "s-$name" --window-size=900,1000 --screenshot="$work/$name.png" "file://$work/$name.svg" > /dev/null 2>&1
}
check mixed 4   # two robots, two starts each
check three 3
printf '<!DOCTYPE html><html><head><meta charset="utf-8"><title>blank</title></head><body></body></html>\n' > "$work/blank.html"
run_chromium blank --window-size=900,1000 --screenshot="$work/blank.png" "file://$work/blank.html" > /dev/null 2>&1
blank_size=$(stat -c %s "$work/blank.png")
for png in mixed three; do
  size=$(stat -c %s "$work/$png.png")
  if [ "$size" -lt $((10 * blank_size)) ]; then echo "FAIL: $png.png looks blank ($size bytes, a blank page $blank_size)"; fail=1; fi
done
# The replay: a run with its path, trial 3 replayed, opened at cycle 4 and played to its end.
"$dqlcs" run scenarios/thesis/approach_goal.toml --trials 5 --seed 2 --path --quiet --out "$work/run" > /dev/null
"$dqlcs" replay "$work/run" --trial 3 --page "$work/replay.html" > /dev/null
row=$(awk -F, '$1 == 3 && $2 == 4 { print $7 "," $8 }' "$work/run/path.csv")
outcome=$(awk -F, '$1 == 3 && $9 != "" { print $9 " after " $2 " cycles" }' "$work/run/path.csv")
run_chromium r1 --enable-logging=stderr --v=0 --dump-dom "file://$work/replay.html#cycle=4" > "$work/replay-4.dom" 2> "$work/replay.log"
run_chromium r2 --virtual-time-budget=60000 --dump-dom "file://$work/replay.html#play" > "$work/replay-end.dom" 2> /dev/null
cell() { grep -o "<td id=\"$2\">[^<]*" "$1" | sed 's/<td id="[a-z]*">//'; }
echo "replay at cycle 4: $(cell "$work/replay-4.dom" cycle); $(cell "$work/replay-4.dom" condition); $(cell "$work/replay-4.dom" action); sonar $(cell "$work/replay-4.dom" sonar)"
echo "replay played: $(cell "$work/replay-end.dom" cycle)"
case "$(cell "$work/replay-4.dom" cycle)" in "4 of "*) ;; *) echo "FAIL: the replay opened at #cycle=4 does not show cycle 4"; fail=1 ;; esac
[ "$(cell "$work/replay-4.dom" condition | cut -d: -f1),$(cell "$work/replay-4.dom" action | cut -d: -f1)" = "$row" ] ||
  { echo "FAIL: cycle 4's condition and action are not path.csv's ($row)"; fail=1; }
case "$(cell "$work/replay-4.dom" sonar)" in *middle*m*) ;; *) echo "FAIL: no sonar echo shown at cycle 4"; fail=1 ;; esac
[ "$(cell "$work/replay-end.dom" cycle)" = "ended: $outcome" ] ||
  { echo "FAIL: played, the replay does not end as path.csv does ($outcome)"; fail=1; }
if grep -E "Content Security Policy|Failed to load|ERR_" "$work/replay.log" | grep -q CONSOLE; then
  echo "FAIL: the replay tried to fetch something:"; grep CONSOLE "$work/replay.log"; fail=1
fi
exit $fail
