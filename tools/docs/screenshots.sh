#!/usr/bin/env bash
# Regenerates the pictures of the commands that docs/commands.md shows: `dqlcs draw`'s SVG of
# scenarios/examples/mixed_learners.toml and a screenshot of it in headless Chromium.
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
echo "wrote docs/figures/draw-mixed_learners.svg and docs/figures/draw-mixed_learners.png"
