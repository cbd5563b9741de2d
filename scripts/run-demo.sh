#!/usr/bin/env bash
# Sets everything up and runs the main job on the embedded defaults: the simulated-devices
# demo on a procedural walk-and-reach (no data from ../shared needed), then its replay
# through the pipeline and the default model, and its evaluation.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)"
./build/release/cli/sparsebody demo --out-dir build/demo
# ... and the whole offline path on it: simulated devices, pipeline, the default model.
./build/release/cli/sparsebody replay --bvh build/demo/walk_and_reach.bvh \
  --out-bvh build/demo/walk_and_reach_estimated.bvh
./build/release/cli/sparsebody eval --data build/demo/walk_and_reach.bvh
