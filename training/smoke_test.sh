#!/usr/bin/env bash
# CI smoke run of the training code (ctest: training_smoke): a tiny dataset exported by the
# C++ tool from procedural motion, a few seconds of every training stage, export, and the
# C++ runtime loading and running every exported model. Usage: smoke_test.sh SPARSEBODY_CLI
set -euo pipefail
cli=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bvh"
for s in 1 2 3 4; do
  "$cli" demo --out-dir "$work/demo$s" --seconds 5 --seed "$s" > /dev/null
  cp "$work/demo$s/walk_and_reach.bvh" "$work/bvh/take_$s.bvh"
done
"$cli" dataset --bvh "$work/bvh" --out "$work/data.safetensors" --augmentations 1 --validation-fraction 0.5
cd "$here"
/usr/bin/python3 -m sparsebody_train.train --data "$work/data.safetensors" --out "$work/train" \
  --minutes prior=0.05,encoder=0.05,sparsebody_tune=0.05,lstm=0.05,lstm_tune=0.05,avatarposer=0.05,avatarposer_tune=0.05
# The default stages are the shipped recipe: ours has no first phase of its own.
test ! -e "$work/train/sparsebody.ckpt"
grep -q '"prior_query_latent": 1' "$work/train/architecture.json"
/usr/bin/python3 -m sparsebody_train.train --data "$work/data.safetensors" --out "$work/train" \
  --stages lstm --minutes lstm=0.08 --resume
/usr/bin/python3 -m sparsebody_train.export --train "$work/train" --out "$work/weights"
test -s "$work/train/lstm_loss.csv"
test -s "$work/train/sparsebody_tune_loss.csv"
for m in sparsebody lstm avatarposer; do
  "$cli" model-info --model "$work/weights/$m.safetensors"
done
# The C++ evaluation (what users get) must agree with the Python evaluation.
SPARSEBODY_MODEL_DIR="$work/weights" "$cli" eval --data "$work/data.safetensors" --all --json \
  --model sparsebody --model lstm --model avatarposer > "$work/cpp.json"
/usr/bin/python3 -m sparsebody_train.evaluate --data "$work/data.safetensors" --all --json \
  --model "$work/weights/sparsebody.safetensors" "$work/weights/lstm.safetensors" \
  "$work/weights/avatarposer.safetensors" > "$work/py.json"
/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
w = sys.argv[1]
cpp, py = json.load(open(f"{w}/cpp.json")), json.load(open(f"{w}/py.json"))
for name in ("sparsebody", "lstm", "avatarposer"):
    a, b = cpp[name], py[os.path.join(w, "weights", name + ".safetensors")]
    for key in ("mpjpe_cm", "global_mpjpe_cm", "legs_mpjpe_cm", "hand_pe_cm"):
        assert abs(a[key] - b[key]) <= 0.1, (name, key, a[key], b[key])
    print(f"eval agreement {name}: C++ MPJPE {a['mpjpe_cm']:.4f} cm, Python {b['mpjpe_cm']:.4f} cm")
PY
# The ablation script runs every ablation end to end on the same tiny data.
ln -s "$work/data.safetensors" "$work/train/data.safetensors"
SPARSEBODY_CLI="$cli" ABLATION_MINUTES=encoder=0.03,sparsebody=0.03,sparsebody_tune=0.03 \
  ABLATION_PRIOR_MINUTES=prior=0.03,encoder=0.03 \
  bash "$here/../scripts/train-ablations.sh" "$work/bvh" "$work/train"
for a in reference no-velocity-loss normalised-velocity encoder-tuning plain-queries \
         larger-prior wider-latent encoder-focus; do
  grep -q mpjpe_cm "$work/train/ablations/$a/eval.json"
done
grep -q '"prior_layers": 4' "$work/train/ablations/larger-prior/architecture.json"
grep -q '"prior_layers": 2' "$work/train/ablations/plain-queries/architecture.json"
grep -q '"d_model": 128' "$work/train/ablations/wider-latent/architecture.json"
for a in plain-queries larger-prior wider-latent; do
  grep -q '"prior_query_latent": 0' "$work/train/ablations/$a/architecture.json"
done
# What the prior and the sparse path reconstruct (the model card's diagnosis of the embedding).
/usr/bin/python3 -m sparsebody_train.reconstruction --train "$work/train" --windows 16 --json \
  --fit-latent 3 > "$work/reconstruction.json"
grep -q fitted_last_tick_mpjpe_cm "$work/reconstruction.json"
grep -q '"velocity_source": "normalised"' "$work/train/ablations/normalised-velocity/architecture.json"
# Each embedding cadence gets its own row, and the cadence changes what the model does.
SPARSEBODY_MODEL_DIR="$work/weights" "$cli" eval --data "$work/data.safetensors" --json \
  --model sparsebody --model ik --cadence 1,3 > "$work/cadence.json"
/usr/bin/python3 - "$work/cadence.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert set(r) == {"sparsebody (cadence 1)", "sparsebody (cadence 3)", "ik"}, sorted(r)
assert r["sparsebody (cadence 1)"]["mpjpe_cm"] != r["sparsebody (cadence 3)"]["mpjpe_cm"]
PY
# Replay writes a BVH that reads back as sparsebody's canonical skeleton; bench runs.
SPARSEBODY_MODEL_DIR="$work/weights" "$cli" replay --bvh "$work/bvh/take_1.bvh" --out-bvh "$work/replay.bvh"
"$cli" convert --bvh "$work/replay.bvh" --out "$work/replay_again.bvh" | grep -q "sparsebody skeleton"
SPARSEBODY_MODEL_DIR="$work/weights" "$cli" bench --frames 300 --json > "$work/bench.json"
grep -q speedup_p99 "$work/bench.json"
echo "training smoke test passed"
