#!/usr/bin/env bash
# `cmake --install` of this build into a staging folder (DESTDIR): every file the daemon
# needs is there, the unit passes `systemd-analyze verify`, and the installed tool finds the
# installed weights (share/sparsebody/weights), not this source tree's.
#   install_test.sh BUILD_DIR
set -euo pipefail
build="$1"
stage="$(mktemp -d)"
trap 'rm -rf "$stage"' EXIT
DESTDIR="$stage" cmake --install "$build" > "$stage/install.log"
prefix="$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")"
root="$stage$prefix"
for f in bin/sparsebodyd bin/sparsebody share/sparsebody/weights/sparsebody.safetensors \
         share/sparsebody/weights/lstm.safetensors share/sparsebody/weights/avatarposer.safetensors \
         lib/systemd/system/sparsebodyd.service etc/sparsebody/sparsebodyd.toml \
         lib/udev/rules.d/70-sparsebody.rules lib/sysusers.d/sparsebody.conf; do
  [ -e "$root/$f" ] || { echo "not installed: $f"; exit 1; }
done
unit="$root/lib/systemd/system/sparsebodyd.service"
grep -q "^ExecStart=$prefix/bin/sparsebodyd --config $prefix/etc/sparsebody/sparsebodyd.toml" "$unit" \
  || { echo "the unit does not start the installed binary with the installed config:"; grep Exec "$unit"; exit 1; }
# verify checks that ExecStart's binary exists: point it into the staging folder.
sed "s#$prefix/bin/#$root/bin/#g" "$unit" > "$stage/sparsebodyd.service"
out="$(systemd-analyze verify "$stage/sparsebodyd.service" 2>&1 | grep -v 'Unit sysinit.target not found' | grep -v '/bin/kill is not executable' || true)"
[ -z "$out" ] || { echo "systemd-analyze verify:"; echo "$out"; exit 1; }
"$root/bin/sparsebodyd" --check-config "$root/etc/sparsebody/sparsebodyd.toml"
# udevadm verify (systemd 253 and later) checks the rules' syntax; Debian 12's udev is 252,
# where tests/drivers/udev_rules_test.cpp's checks of the shipped file are what there is.
if command -v udevadm > /dev/null && udevadm verify --help > /dev/null 2>&1; then
  udevadm verify "$root/lib/udev/rules.d/70-sparsebody.rules"
else
  echo "udevadm verify not available here: skipped (udev_rules_test checks the rules)"
fi
# Reinstalling keeps the user's config.
echo '# edited by the user' >> "$root/etc/sparsebody/sparsebodyd.toml"
DESTDIR="$stage" cmake --install "$build" > "$stage/install2.log"
grep -q '# edited by the user' "$root/etc/sparsebody/sparsebodyd.toml" \
  || { echo "reinstalling overwrote the config"; exit 1; }
[ -e "$root/share/doc/sparsebody/sparsebodyd.toml" ] || { echo "example not in share/doc"; exit 1; }
info="$(env -u SPARSEBODY_MODEL_DIR "$root/bin/sparsebody" model-info --model sparsebody)"
case "$info" in
  "$root/share/sparsebody/weights/sparsebody.safetensors:"*) echo "$info" ;;
  *) echo "the installed tool did not use the installed weights: $info"; exit 1 ;;
esac
# The web viewer's page and the parts of three.js it loads, found and served by the installed
# tool from share/sparsebody/viewer, not from this source tree.
for f in index.html viewer.js style.css node_modules/three/build/three.module.js \
         node_modules/three/build/three.core.js node_modules/three/examples/jsm/controls/OrbitControls.js; do
  [ -e "$root/share/sparsebody/viewer/$f" ] || { echo "viewer not installed: $f"; exit 1; }
done
for f in "$(dirname "$0")"/../../viewer/web/*.js; do
  [ -e "$root/share/sparsebody/viewer/$(basename "$f")" ] || { echo "viewer not installed: $(basename "$f")"; exit 1; }
done
"$root/bin/sparsebody" demo --out-dir "$stage/demo" --seconds 3 > /dev/null
env -u SPARSEBODY_VIEWER_DIR "$root/bin/sparsebody" view --bvh "$stage/demo/walk_and_reach.bvh" --port 0 \
  > "$stage/view.log" 2>&1 &
view=$!
for _ in $(seq 300); do grep -q 'http://127.0.0.1:[0-9]*/' "$stage/view.log" && break; sleep 0.1; done
url="$(grep -o 'http://127.0.0.1:[0-9]*/' "$stage/view.log" | head -1)"
grep -q "the page: $root/share/sparsebody/viewer" "$stage/view.log" \
  || { echo "the installed tool did not serve the installed page:"; cat "$stage/view.log"; kill "$view"; exit 1; }
/usr/bin/python3 - "$url" <<'PY'
import sys, urllib.request
for path in ("", "viewer.js", "vendor/three/build/three.module.js", "vendor/three/build/three.core.js",
             "vendor/three/examples/jsm/controls/OrbitControls.js"):
    with urllib.request.urlopen(sys.argv[1] + path, timeout=10) as r:
        assert r.status == 200 and len(r.read()) > 0, path
print("installed viewer served:", sys.argv[1])
PY
kill -INT "$view"
wait "$view" || true
echo "install test: ok"
