#!/usr/bin/env bash
# Retrains everything from a BVH folder, on this machine's CPUs:
#   bash scripts/train-all.sh BVH_DIR [WORK_DIR]
# builds the tools, exports the dataset, trains the prior, the sparse encoder, the
# embeddings, the sparsebody LSTM and both learnt baselines (each stage on a wall-clock
# budget; TRAIN_MINUTES overrides, e.g. "prior=8,encoder=7,sparsebody=24,lstm=20,avatarposer=22"),
# exports the weight files into model/weights and evaluates every model on the validation
# takes. Re-running resumes from the checkpoints in WORK_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
bvh=${1:?usage: train-all.sh BVH_DIR [WORK_DIR]}
work=${2:-build/train}
minutes=${TRAIN_MINUTES:-prior=8,encoder=7,sparsebody=24,lstm=20,avatarposer=22}
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)"
cli=./build/release/cli/sparsebody
mkdir -p "$work"
[ -f "$work/data.safetensors" ] || "$cli" dataset --bvh "$bvh" --out "$work/data.safetensors"
(cd training && /usr/bin/python3 -m sparsebody_train.train --data "../$work/data.safetensors" \
   --out "../$work" --minutes "$minutes" --resume)
(cd training && /usr/bin/python3 -m sparsebody_train.export --train "../$work" --out ../model/weights)
SPARSEBODY_MODEL_DIR=model/weights "$cli" eval --data "$work/data.safetensors" --json > "$work/eval.json"
SPARSEBODY_MODEL_DIR=model/weights "$cli" eval --data "$work/data.safetensors"
