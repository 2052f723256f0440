# Sourced, with the arguments DQLCS SOURCE_DIR WORK_DIR, by the tests that open a page in headless
# Chromium (Debian's chromium, from tools/setup.sh): it sets dqlcs, src and work, fails at once
# when chromium is missing, empties WORK_DIR, goes to SOURCE_DIR, and gives
# run_chromium PROFILE ARGS..., an offline browser (a profile of its own under $work; Chromium's
# own background requests go to a dead local proxy and resolve nowhere: nothing leaves).
dqlcs=$1 src=$2 work=$3
chromium=$(command -v chromium || true)
if [ -z "$chromium" ]; then
  echo "FAIL: chromium is not installed (tools/setup.sh installs Debian's chromium)"
  exit 1
fi
run_chromium() {
  local profile=$1
  shift
  timeout 180 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions \
    --disable-background-networking --disable-sync --disable-component-update --disable-default-apps \
    --host-resolver-rules="MAP * ~NOTFOUND" --proxy-server=127.0.0.1:9 \
    --user-data-dir="$work/$profile" "$@"
}
rm -rf "$work"
mkdir -p "$work"
cd "$src"
