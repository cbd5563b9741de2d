#!/usr/bin/env bash
# Retrains everything from a BVH folder, on this machine's CPUs:
#   bash scripts/train-all.sh BVH_DIR [WORK_DIR]
# builds the tools, exports the dataset, trains the prior, the sparse encoder and the
# embeddings, the baseline LSTM's first phase, then ours (sparsebody_tune: that first phase
# plus the motion embedding, at a low learning rate) and the baseline's own second phase
# (lstm_tune, the same minutes), and AvatarPoser in two phases (avatarposer,
# avatarposer_tune). Each stage runs on a wall-clock budget: TRAIN_MINUTES overrides, e.g.
# "prior=20,encoder=15,lstm=45,sparsebody_tune=15,lstm_tune=15,avatarposer=45,
# avatarposer_tune=15"; TRAIN_SEED, default 1, seeds every stage. Then it exports the weight
# files into model/weights and evaluates every model on the validation takes. Re-running
# resumes from the checkpoints in WORK_DIR; one built from another architecture than the
# run's stops it (train.py names the --arch it needs).
# Two single-threaded processes train side by side, about 105 minutes in all (prior,
# encoder and embeddings while the LSTM's first phase trains; then AvatarPoser on one core
# and the two tune stages one after the other on the other): on these small networks one
# PyTorch thread per core is 2-3x faster than two threads in one. Each tune stage runs in a
# process of its own with the same seed, so ours and lstm_tune draw the same windows.
# BVH_DIR and WORK_DIR are taken relative to where it is run; WORK_DIR defaults to the
# repository's build/train.
set -euo pipefail
bvh=${1:?usage: train-all.sh BVH_DIR [WORK_DIR]}
[ -d "$bvh" ] || { echo "train-all: BVH_DIR '$bvh' is not a folder" >&2; exit 1; }
bvh=$(realpath "$bvh")
work=${2:+$(realpath -m "$2")}
cd "$(dirname "$0")/.."
work=$(realpath -m "${work:-build/train}")
minutes=${TRAIN_MINUTES:-prior=20,encoder=15,lstm=45,sparsebody_tune=15,lstm_tune=15,avatarposer=45,avatarposer_tune=15}
seed=${TRAIN_SEED:-1}
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)"
cli=./build/release/cli/sparsebody
mkdir -p "$work"
[ -f "$work/data.safetensors" ] || "$cli" dataset --bvh "$bvh" --out "$work/data.safetensors"
train() {
  (cd training && OMP_NUM_THREADS=1 /usr/bin/python3 -m sparsebody_train.train --threads 1 --seed "$seed" \
     --data "$work/data.safetensors" --out "$work" --minutes "$minutes" --resume --stages "$1")
}
(train prior,encoder,embeddings 2>&1 | tee "$work/train_ours.log") &
ours=$!
train lstm 2>&1 | tee "$work/train_lstm.log"
(train avatarposer,avatarposer_tune 2>&1 | tee "$work/train_avatarposer.log") &
avatarposer=$!
wait "$ours"
train sparsebody_tune 2>&1 | tee -a "$work/train_ours.log"  # from lstm's first phase
train lstm_tune 2>&1 | tee -a "$work/train_lstm.log"
wait "$avatarposer"
(cd training && /usr/bin/python3 -m sparsebody_train.export --train "$work" --out ../model/weights)
SPARSEBODY_MODEL_DIR=model/weights "$cli" eval --data "$work/data.safetensors" --json > "$work/eval.json"
SPARSEBODY_MODEL_DIR=model/weights "$cli" eval --data "$work/data.safetensors"
