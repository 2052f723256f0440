#!/usr/bin/env bash
# Opens `dqlcs draw`'s SVG in headless Chromium (Debian's chromium, from tools/setup.sh), offline,
# as a reader would, and checks what it shows:
#   - every text (names, tick labels, start labels, legend, caption) lies wholly on the canvas;
#   - each robot's start pose is drawn, and the drawn robot's sensor cones: a sonar lobe, the
#     goal detectors and a bumper for each of its three sensor groups;
#   - the screenshot is not blank;
#   - docs/figures/draw-mixed_learners.svg is the drawing this build makes (the docs are current:
#     tools/docs/screenshots.sh regenerates it and its screenshot).
# Usage: draw-in-chromium.sh DQLCS SOURCE_DIR WORK_DIR
set -euo pipefail
dqlcs=$1 src=$2 work=$3
chromium=$(command -v chromium || true)
if [ -z "$chromium" ]; then
  echo "FAIL: chromium is not installed (tools/setup.sh installs Debian's chromium)"
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
cd "$src"
fail=0
"$dqlcs" draw scenarios/examples/mixed_learners.toml --plot "$work/mixed.svg" 2> /dev/null
"$dqlcs" draw scenarios/examples/gaff_three_robots.toml --robot c --plot "$work/three.svg"
if ! cmp -s "$work/mixed.svg" docs/figures/draw-mixed_learners.svg; then
  echo "FAIL: docs/figures/draw-mixed_learners.svg is stale: run tools/docs/screenshots.sh"; fail=1
fi
run_chromium() {
  local profile=$1
  shift
  timeout 180 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions \
    --disable-background-networking --disable-sync --disable-component-update --disable-default-apps \
    --host-resolver-rules="MAP * ~NOTFOUND" --proxy-server=127.0.0.1:9 \
    --user-data-dir="$work/$profile" "$@"
}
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
exit $fail
