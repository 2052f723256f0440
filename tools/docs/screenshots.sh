#!/usr/bin/env bash
# Regenerates the pictures of the commands that docs/commands.md shows: `dqlcs draw`'s SVG of
# scenarios/examples/mixed_learners.toml and a screenshot of it in headless Chromium, and a
# screenshot of `dqlcs replay`'s page of approach_goal's trial 3 (seed 2), open at cycle 4.
# Usage (from the source tree, after a release build): tools/docs/screenshots.sh [DQLCS]
set -euo pipefail
dqlcs=${1:-build/release/tools/dqlcs}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$dqlcs" draw scenarios/examples/mixed_learners.toml --plot docs/figures/draw-mixed_learners.svg 2> /dev/null
chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$work/profile" \
  --hide-scrollbars --window-size=840,880 --screenshot="$work/shot.png" \
  "file://$PWD/docs/figures/draw-mixed_learners.svg" > /dev/null 2>&1
mv "$work/shot.png" docs/figures/draw-mixed_learners.png
"$dqlcs" run scenarios/thesis/approach_goal.toml --trials 5 --seed 2 --quiet --out out/replay-example > /dev/null
"$dqlcs" replay out/replay-example --trial 3 --page "$work/replay.html" > /dev/null
chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$work/profile" \
  --hide-scrollbars --window-size=1300,560 --screenshot="$work/shot.png" "file://$work/replay.html#cycle=4" > /dev/null 2>&1
mv "$work/shot.png" docs/figures/replay-approach_goal.png
echo "wrote docs/figures/draw-mixed_learners.svg, draw-mixed_learners.png and replay-approach_goal.png"
