#!/usr/bin/env bash
# Opens `dqlcs report`'s index.html in headless Chromium (Debian's chromium, from tools/setup.sh)
# as a reader would, offline, and checks that:
#   - every figure is in the rendered page (9 <figure>s, each with an inline <svg>);
#   - the page fetches nothing: its Content-Security-Policy forbids every load, the browser's
#     console reports no violation or failed load, and its net log requests no file but the page;
#   - the screenshot is not blank: its PNG is many times larger than a blank page's of the same size.
# Chromium's own background requests go to a dead local proxy and resolve nowhere: nothing leaves.
# Usage: report-in-chromium.sh DQLCS SOURCE_DIR WORK_DIR
set -euo pipefail
. "$(dirname "$0")/chromium.sh" "$@" # dqlcs, src, work and run_chromium
"$dqlcs" report --seeds 1-8 --jobs 2 --out "$work/report" > "$work/report.log"
page="file://$work/report/index.html"
run_chromium p1 --enable-logging=stderr --v=0 --log-net-log="$work/net.json" --dump-dom "$page" > "$work/dom.html" 2> "$work/console.log"
fail=0
figures=$(grep -o '<figure id="fig-[^"]*">' "$work/dom.html" | wc -l)
svgs=$(grep -o '<svg ' "$work/dom.html" | wc -l)
if [ "$figures" -ne 9 ] || [ "$svgs" -lt 9 ]; then echo "FAIL: the rendered page has $figures figures and $svgs pictures, not 9"; fail=1; fi
if ! grep -q 'claims hold' "$work/dom.html"; then echo "FAIL: the rendered page lacks its verdict summary"; fail=1; fi
if grep -E "Content Security Policy|Failed to load|ERR_" "$work/console.log" | grep -q CONSOLE; then
  echo "FAIL: the page tried to fetch something:"; grep CONSOLE "$work/console.log"; fail=1
fi
others=$(grep -o '"url":"file://[^"]*"' "$work/net.json" | grep -v "\"url\":\"$page\"" || true)
if [ -n "$others" ]; then echo "FAIL: the page loaded other files: $others"; fail=1; fi
printf '<!DOCTYPE html><html><head><meta charset="utf-8"><title>blank</title></head><body></body></html>\n' > "$work/blank.html"
run_chromium p2 --window-size=1200,3000 --screenshot="$work/page.png" "$page" > /dev/null 2>&1
run_chromium p3 --window-size=1200,3000 --screenshot="$work/blank.png" "file://$work/blank.html" > /dev/null 2>&1
page_size=$(stat -c %s "$work/page.png")
blank_size=$(stat -c %s "$work/blank.png")
if [ "$page_size" -lt $((20 * blank_size)) ]; then
  echo "FAIL: the screenshot looks blank ($page_size bytes against a blank page's $blank_size)"; fail=1
fi
echo "figures: $figures (inline svg: $svgs); screenshot $page_size bytes, blank $blank_size bytes"
exit $fail
