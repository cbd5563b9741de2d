#!/usr/bin/env bash
# The main job on the embedded defaults, from a fresh machine: installs and builds, writes
# the demo (a procedural walk-and-reach seen through simulated devices: a device recording;
# no data from ../shared needed), scores the default model on it, then runs sparsebodyd in
# the foreground replaying that recording in a loop in real time, publishing VMC and plain
# OSC on localhost and serving the web viewer on http://127.0.0.1:39545/, until Ctrl-C.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)"
./build/release/cli/sparsebody demo --out-dir build/demo
./build/release/cli/sparsebody replay --bvh build/demo/walk_and_reach.bvh \
  --out-bvh build/demo/walk_and_reach_estimated.bvh
./build/release/cli/sparsebody eval --data build/demo/walk_and_reach.bvh
./build/release/daemon/sparsebodyd --check-config scripts/run-demo.toml
cat <<'HOW'

sparsebodyd is starting: the demo's devices, replayed in a loop, through the default model.
See the body arrive:
  a browser  http://127.0.0.1:39545/  (the web viewer: the body beside the devices, the
             status, a Calibrate button; the daemon prints this URL below as it starts)
  VSeeFace   General settings > OSC/VMC receiver: enable, port 39539 (its VMC receiver
             applies the body to the loaded avatar)
  Warudo     Motion capture > add "VMC" as the body tracking source, port 39539
  Blender    a VMC add-on (VMC4B, or the free mili-inch add-on) listening on 39539
  a terminal oscdump 39539        (VMC bundles: /VMC/Ext/Bone/Pos "Hips" ...)
             oscdump 9100         (plain OSC: /sparsebody/frame, /sparsebody/joint/<name>)
             ./build/release/cli/sparsebody status
A receiver on another PC (VSeeFace and Warudo are Windows apps): set host = "<its address>"
in scripts/run-demo.toml. Stop with Ctrl-C.

HOW
exec ./build/release/daemon/sparsebodyd --config scripts/run-demo.toml
