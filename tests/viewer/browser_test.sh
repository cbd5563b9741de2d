#!/usr/bin/env bash
# The web viewer in a real browser: Debian's chromium, headless, driven by puppeteer-core
# (viewer/web/node_modules) through tests/viewer/browser_check.mjs, loads the page
#   1. of sparsebodyd replaying the demo's device log in real time: frames arrive, the
#      skeleton moves, what is drawn is what arrived, the head is at the headset, and the
#      page's Calibrate button starts a calibration the daemon's status then shows;
#   2. of `sparsebody view --bvh` on the demo's motion: the source motion is drawn too.
# Screenshots and figures go to ARTIFACTS (CI keeps them). Skipped (77) when chromium or
# puppeteer-core is missing, unless SPARSEBODY_REQUIRE_BROWSER=1 (CI sets it where
# chromium is installed), which makes that a failure.
# Usage: browser_test.sh SPARSEBODY SPARSEBODYD SOURCE_DIR ARTIFACTS
set -euo pipefail
cli="$1" daemon="$2" src="$3" artifacts="$4"
chromium="${CHROMIUM:-/usr/bin/chromium}"
missing=""
[ -x "$chromium" ] || missing="chromium ($chromium; Debian's package chromium)"
[ -d "$src/viewer/web/node_modules/puppeteer-core" ] ||
  missing="${missing:+$missing and }puppeteer-core (viewer/web/node_modules: scripts/install-deps.sh runs npm ci)"
command -v node > /dev/null || missing="${missing:+$missing and }node"
if [ -n "$missing" ]; then
  echo "viewer browser test: skipped: no $missing" >&2
  [ "${SPARSEBODY_REQUIRE_BROWSER:-0}" = 1 ] && { echo "SPARSEBODY_REQUIRE_BROWSER=1: failing" >&2; exit 1; }
  exit 77
fi

work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$artifacts"

# The URL a program printed ("... http://127.0.0.1:PORT/ ..."), waiting up to 60 s.
url_from() {
  local file="$1" pid="$2"
  for _ in $(seq 600); do
    if url="$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$file" | head -1)" && [ -n "$url" ]; then
      echo "$url"
      return 0
    fi
    kill -0 "$pid" 2> /dev/null || { echo "it exited:" >&2; cat "$file" >&2; return 1; }
    sleep 0.1
  done
  echo "no URL after 60 s:" >&2
  cat "$file" >&2
  return 1
}

"$cli" demo --out-dir "$work/demo" --seconds 12 > /dev/null
cat > "$work/daemon.toml" <<TOML
[daemon]
state_directory = "$work/state"
status_socket = "$work/status.sock"

[viewer]
port = 0

[[source]]
kind = "device-log"
path = "$work/demo/walk_and_reach_devices.csv"
pace = "real-time"
loop = true
TOML

echo "== sparsebodyd replaying the demo"
"$daemon" --config "$work/daemon.toml" > "$work/daemon.log" 2>&1 &
pids+=($!)
url="$(url_from "$work/daemon.log" "${pids[0]}")"
echo "viewer at $url"
# browser_check.mjs exits 77 when chromium cannot be started: a skip, or where a browser is
# required, a failure.
check() {
  local rc=0
  node "$src/tests/viewer/browser_check.mjs" --chromium "$chromium" "$@" || rc=$?
  if [ "$rc" -eq 77 ] && [ "${SPARSEBODY_REQUIRE_BROWSER:-0}" = 1 ]; then
    echo "SPARSEBODY_REQUIRE_BROWSER=1: the browser could not be started: failing" >&2
    exit 1
  fi
  [ "$rc" -eq 0 ] || exit "$rc"
}
check --url "$url" --seconds 6 --calibrate --screenshot "$artifacts/viewer-daemon.png" \
  --json "$artifacts/viewer-daemon.json"
# The page's button reached the daemon: its status says so, and counts the browser.
status="$("$cli" status --socket "$work/status.sock" --json)"
echo "$status" | /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)
phase = s["calibration"]["phase"]
v = s["viewer"]
print("daemon: calibration", phase, "| viewer:", v["browsers_seen"], "browsers seen,", v["ticks_sent"], "ticks sent,", v["ticks_dropped"], "dropped")
assert phase in ("standing", "tpose", "done"), "the Calibrate button did not start a calibration: " + phase
assert v["browsers_seen"] >= 1 and v["ticks_sent"] > 0, v
assert any(p["kind"] == "view" and p["ticks"] > 0 for p in s["publishers"]), s["publishers"]
'
kill -TERM "${pids[0]}"
wait "${pids[0]}" || { echo "sparsebodyd did not exit 0 on SIGTERM:" >&2; cat "$work/daemon.log" >&2; exit 1; }

echo "== sparsebody view --bvh (the source motion beside the estimate)"
"$cli" view --bvh "$work/demo/walk_and_reach.bvh" --port 0 > "$work/view.log" 2>&1 &
pids+=($!)
url="$(url_from "$work/view.log" "${pids[1]}")"
check --url "$url" --seconds 4 --truth --screenshot "$artifacts/viewer-file.png" \
  --json "$artifacts/viewer-file.json"
kill -INT "${pids[1]}"
wait "${pids[1]}" || true
echo "viewer browser test: passed (screenshots in $artifacts)"
