#!/usr/bin/env bash
# The model card's ablations of the default model, each trained with the same code and
# the same budget as a reference run of the default settings:
#   bash scripts/train-ablations.sh BVH_DIR [WORK_DIR] [ABLATIONS]
# WORK_DIR is train-all.sh's (its dataset, prior, sparse encoder and embeddings are reused).
# ABLATIONS, comma-separated, run one after another (default: all of them):
#   reference            ours with a first phase of its own (the sparsebody stage, from
#                        scratch, with the embedding) at the ablation budget
#   no-velocity-loss     the same without the MPJVE term of the loss
#   normalised-velocity  the same with velocity features from the normalised positions (its
#                        own dataset export and sparse encoder; the prior does not see
#                        features)
#   encoder-tuning       ours (sparsebody_tune from WORK_DIR's lstm.ckpt) with the encoder
#                        trained too, end to end; compare with WORK_DIR/eval.json's sparsebody
#   plain-queries        its own prior and sparse encoder (ABLATION_PRIOR_MINUTES) whose
#                        decoder queries are the positions alone (prior_query_latent=0, as
#                        MotionCLIP), then ours as train-all.sh trains it; compare with
#                        WORK_DIR/eval.json's sparsebody and lstm
#   larger-prior         plain-queries with a larger prior (4 + 4 layers, feed-forward 256;
#                        the sparse encoder and the latent keep their run-time sizes)
#   wider-latent         plain-queries with a latent of 128 (d_model 128 for the prior and the
#                        sparse encoder, feed-forward 256): the encoder costs about twice
#                        the run time per tick
#   encoder-focus        its own sparse encoder (ABLATION_MINUTES' encoder budget) whose
#                        reconstruction loss favours the window's last ticks
#                        (--encoder-focus 3), from WORK_DIR's prior, then ours
# Budgets: ABLATION_MINUTES (default "encoder=12,sparsebody=20"; sparsebody_tune keeps
# train-all.sh's 15), ABLATION_PRIOR_MINUTES (default "prior=20,encoder=15", train-all.sh's).
# Each run ends with WORK_DIR/ablations/NAME/eval.json, from the C++ evaluation on the validation takes.
# Paths are taken relative to where it is run, as train-all.sh's; WORK_DIR defaults to the
# repository's build/train.
set -euo pipefail
bvh=${1:?usage: train-ablations.sh BVH_DIR [WORK_DIR] [ABLATIONS]}
[ -d "$bvh" ] || { echo "train-ablations: BVH_DIR '$bvh' is not a folder" >&2; exit 1; }
bvh=$(realpath "$bvh")
work=${2:+$(realpath -m "$2")}
cli=${SPARSEBODY_CLI:+$(realpath -m "$SPARSEBODY_CLI")}
cd "$(dirname "$0")/.."
work=$(realpath -m "${work:-build/train}")
ablations=${3:-reference,no-velocity-loss,normalised-velocity,encoder-tuning,plain-queries,larger-prior,wider-latent,encoder-focus}
minutes=${ABLATION_MINUTES:-encoder=12,sparsebody=20}
prior_minutes=${ABLATION_PRIOR_MINUTES:-prior=20,encoder=15}
cli=${cli:-./build/release/cli/sparsebody}
[ -x "$cli" ] || { cmake --preset release && cmake --build --preset release -j"$(nproc)"; }
cli=$(realpath "$cli")
need() {  # FILE...: what train-all.sh left in WORK_DIR that an ablation reuses
  for f; do
    [ -e "$work/$f" ] || { echo "train-ablations: $work/$f is missing; run scripts/train-all.sh first" >&2; exit 1; }
  done
}
need data.safetensors prior.ckpt encoder.ckpt embeddings.npy

train() {  # DIR DATA STAGES [extra train.py options]
  local dir=$1 data=$2 stages=$3
  shift 3
  (cd training && OMP_NUM_THREADS=1 /usr/bin/python3 -m sparsebody_train.train --threads 1 \
     --data "$data" --out "$dir" --stages "$stages" --minutes "$minutes" --resume "$@")
  (cd training && /usr/bin/python3 -m sparsebody_train.export --train "$dir" --out "$dir/weights")
  "$cli" eval --data "$data" --model "$dir/weights/sparsebody.safetensors" --json > "$dir/eval.json"
}

for name in ${ablations//,/ }; do
  dir="$work/ablations/$name"
  mkdir -p "$dir"
  case "$name" in
    reference | no-velocity-loss)
      cp -n "$work/prior.ckpt" "$work/encoder.ckpt" "$work/embeddings.npy" "$dir/"
      flags=()
      [ "$name" = no-velocity-loss ] && flags=(--no-velocity-loss)
      train "$dir" "$work/data.safetensors" sparsebody "${flags[@]}"
      ;;
    normalised-velocity)
      data="$work/data_normalised_velocity.safetensors"
      # The same export as the reference data but for the velocities: same takes, split,
      # augmentations, seeds and yaws.
      if [ ! -f "$data" ]; then
        read -r -a same < <(cd training && /usr/bin/python3 -c '
import sys
from sparsebody_train import safetensors_io
_, m = safetensors_io.read(sys.argv[1])
args = ["--rate", m["rate_hz"], "--augmentations", m["augmentations"],
        "--validation-fraction", m["validation_fraction"], "--seed", m.get("seed", "1")]
print(" ".join(args + (["--no-yaw"] if m.get("random_yaw") == "false" else [])))' "$work/data.safetensors")
        "$cli" dataset --bvh "$bvh" --out "$data" --velocity-from normalised "${same[@]}"
      fi
      cp -n "$work/prior.ckpt" "$dir/"
      train "$dir" "$data" encoder,embeddings,sparsebody
      ;;
    encoder-tuning)
      need lstm.ckpt
      cp -n "$work/prior.ckpt" "$work/encoder.ckpt" "$work/lstm.ckpt" "$dir/"
      train "$dir" "$work/data.safetensors" sparsebody_tune --tune-encoder
      ;;
    encoder-focus)
      need lstm.ckpt
      cp -n "$work/prior.ckpt" "$work/lstm.ckpt" "$dir/"
      train "$dir" "$work/data.safetensors" encoder,embeddings,sparsebody_tune --encoder-focus 3
      ;;
    plain-queries | larger-prior | wider-latent)
      need lstm.ckpt
      cp -n "$work/lstm.ckpt" "$dir/"
      case "$name" in
        plain-queries) size=prior_query_latent=0 ;;
        larger-prior) size=prior_query_latent=0,prior_layers=4,prior_ff=256 ;;
        wider-latent) size=prior_query_latent=0,d_model=128,ff=256,prior_ff=256 ;;
      esac
      minutes="$minutes,$prior_minutes" train "$dir" "$work/data.safetensors" \
        prior,encoder,embeddings,sparsebody_tune --arch "$size"
      ;;
    *)
      echo "train-ablations: unknown ablation '$name'" >&2
      exit 1
      ;;
  esac
  echo "train-ablations: $name -> $dir/eval.json"
done
