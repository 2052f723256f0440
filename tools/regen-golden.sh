#!/usr/bin/env bash
# Regenerates tests/golden/ from the thesis scenarios named in tests/golden/scenarios.txt, at seed 7. Do this on purpose only, and say
# why in the commit message: a golden file that changes is a result that changed.
# Usage: tools/regen-golden.sh [path/to/dqlcs]   (default: build/release/tools/dqlcs)
set -euo pipefail
cd "$(dirname "$0")/.."
dqlcs=${1:-build/release/tools/dqlcs}
for s in $(cat tests/golden/scenarios.txt); do
  rm -rf "tests/golden/$s"
  "$dqlcs" run "scenarios/thesis/$s.toml" --seed 7 --trajectory --quiet --out "tests/golden/$s"
done
