"""Exports trained checkpoints as the runtime's weight files (safetensors with metadata), and
writes the small parity fixtures the C++ tests compare against.

    /usr/bin/python3 -m sparsebody_train.export --train DIR --out model/weights
    /usr/bin/python3 -m sparsebody_train.export --parity-fixtures model/testdata
"""
import argparse
import datetime
import json
import os

import numpy as np
import torch

from . import checkpoints, safetensors_io
from .conventions import FEATURES, JOINTS, RATE_HZ, VERSION
from .inference import body_from_6d, predict_avatarposer, predict_lstm, predict_sparsebody
from .models import DEFAULT_ARCH, AvatarPoser, SequenceModel, SparseEncoder

FORMAT_VERSION = 1
FEATURE_VERSION = 1
MODELS = ("sparsebody", "lstm", "avatarposer")
# architecture.json is what the last train.py run in the folder was given.
ARCHITECTURE_JSON = ("the folder's architecture.json builds",
                     "the folder holds checkpoints of more than one architecture; export "
                     "from one whose every stage was trained with --arch {arch}")


def build(kind, arch):
    if kind == "sparsebody":
        return {"encoder": SparseEncoder(arch), "sequence": SequenceModel(arch, True)}
    if kind == "lstm":
        return {"sequence": SequenceModel(arch, False)}
    return {"avatarposer": AvatarPoser(arch)}


def fold_feature_norm(module):
    """Folds a module's FeatureNorm into the layer that reads the features:
    W (x - m) / s + b = (W / s) x + (b - (W / s) m). The module computes the same function
    afterwards, with an identity FeatureNorm, which the weight file leaves out."""
    norm = getattr(module, "feature_norm", None)
    if norm is None:
        return
    weight, bias, cols = module.feature_input()
    with torch.no_grad():
        scaled = weight[:, cols] / norm.std
        bias -= scaled @ norm.mean
        weight[:, cols] = scaled
        norm.set(torch.zeros_like(norm.mean), torch.ones_like(norm.std))


def tensors_of(parts):
    out = {}
    for prefix, module in parts.items():
        fold_feature_norm(module)
        for k, v in module.state_dict().items():
            if k.startswith("feature_norm."):
                continue
            out[f"{prefix}.{k}"] = v.detach().cpu().numpy().astype(np.float32)
    return out


def metadata(kind, arch, rate, data_hash, description, velocity_source="world"):
    return {"format": "sparsebody-model", "format_version": FORMAT_VERSION, "model": kind,
            "architecture": json.dumps(arch, sort_keys=True), "feature_version": FEATURE_VERSION,
            "velocity_source": velocity_source,
            "rate_hz": rate, "data_hash": data_hash or "", "description": description,
            "sparsebody_version": VERSION,
            "exported": datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%M:%SZ")}


def load_weight_file(path):
    """(kind, architecture, {prefix: module in eval mode}) from an exported weight file."""
    t, meta = safetensors_io.read(path, mmap=False)
    arch = json.loads(meta["architecture"])
    kind = meta["model"]
    parts = build(kind, arch)
    for prefix, module in parts.items():
        state = {k[len(prefix) + 1:]: torch.from_numpy(np.array(v)) for k, v in t.items()
                 if k.startswith(prefix + ".")}
        for k, v in module.state_dict().items():  # folded away at export: identity
            if k.startswith("feature_norm."):
                state.setdefault(k, v)
        module.load_state_dict(state)
        module.eval()
    return kind, arch, parts


def predict(kind, parts, arch, features):
    for m in parts.values():
        m.eval()
    if kind == "sparsebody":
        return predict_sparsebody(parts["encoder"], parts["sequence"], features, arch["me_cadence"],
                                  arch["window"], arch.get("lstm_warm_up", 0))
    if kind == "lstm":
        return predict_lstm(parts["sequence"], features, arch.get("lstm_warm_up", 0))
    return predict_avatarposer(parts["avatarposer"], features, arch["ap_window"])


def export_trained(train_dir, out_dir):
    info = json.load(open(os.path.join(train_dir, "architecture.json")))
    arch = info["architecture"]
    os.makedirs(out_dir, exist_ok=True)
    stage_checkpoints = {"sparsebody": {"encoder": "encoder", "sequence": "sparsebody"},
                   "lstm": {"sequence": "lstm"}, "avatarposer": {"avatarposer": "avatarposer"}}
    for kind in MODELS:
        parts = build(kind, arch)
        tuned = os.path.join(train_dir, f"{kind}_tune.ckpt")
        missing = [c for c in stage_checkpoints[kind].values() if not os.path.exists(os.path.join(train_dir, c + ".ckpt"))]
        if os.path.exists(tuned):  # the tune stage's module holds every part, by prefix
            checkpoints.load(tuned, torch.nn.ModuleDict(parts), ARCHITECTURE_JSON)
            print(f"export: {kind} from {tuned}")
        elif missing:
            print(f"export: skipping {kind}: no checkpoint for {', '.join(missing)}")
            continue
        else:
            for prefix, ck in stage_checkpoints[kind].items():
                checkpoints.load(os.path.join(train_dir, ck + ".ckpt"), parts[prefix], ARCHITECTURE_JSON)
        path = os.path.join(out_dir, f"{kind}.safetensors")
        safetensors_io.write(path, tensors_of(parts),
                             metadata(kind, arch, info["rate_hz"], info.get("data_hash"),
                                      f"sparsebody {kind} model trained by sparsebody_train",
                                      info.get("velocity_source", "world")))
        print(f"export: {path} ({os.path.getsize(path) / 1e6:.2f} MB)")


def write_parity_fixtures(out_dir, frames=80, seed=3):
    """Tiny random networks plus inputs and PyTorch's outputs, small enough to commit."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    arch = dict(DEFAULT_ARCH, d_model=16, heads=2, ff=24, encoder_layers=2, me_mapped=8,
                lstm_hidden=12, lstm_layers=2, me_cadence=3, ap_d_model=16, ap_heads=4, ap_ff=20,
                ap_layers=2)
    os.makedirs(out_dir, exist_ok=True)
    features = (rng.standard_normal((frames, FEATURES)) * 0.5).astype(np.float32)
    head = np.cumsum(rng.standard_normal((frames, 3)) * 0.01, axis=0).astype(np.float32) + [0, 1.6, 0]
    skeleton = (rng.standard_normal((JOINTS, 3)) * 0.1).astype(np.float32)
    for kind in MODELS:
        parts = build(kind, arch)
        for m in parts.values():  # larger-than-init weights so errors are not hidden
            for p in m.parameters():
                p.data.mul_(3.0)
            if hasattr(m, "feature_norm"):  # so the fold at export is tested too
                m.feature_norm.set(rng.standard_normal(FEATURES) * 0.3, 0.2 + rng.random(FEATURES))
        # ... but outputs of the size trained 6D values have (about 1), so the 1e-4
        # tolerance means the same thing as for a real model: scale the output layers.
        pose = predict(kind, parts, arch, features)
        scale = 2.0 / float(np.abs(pose).max())
        for name, module in parts.items():
            for out_layer in ("head", "global_head.2", "local_head.2"):
                layer = module.get_submodule(out_layer) if _has(module, out_layer) else None
                if layer is not None:
                    layer.weight.data.mul_(scale)
                    layer.bias.data.mul_(scale)
        pose = predict(kind, parts, arch, features)
        local, world, _ = body_from_6d(pose, skeleton, head)
        t = tensors_of(parts)
        t.update({"test.features": features, "test.head_device": head.astype(np.float32),
                  "test.skeleton": skeleton, "test.rot6d": pose.astype(np.float32),
                  "test.joints_local": local.astype(np.float32), "test.joints_world": world.astype(np.float32)})
        path = os.path.join(out_dir, f"parity_{kind}.safetensors")
        safetensors_io.write(path, t, metadata(kind, arch, RATE_HZ, "parity-fixture", "parity fixture"))
        print(f"export: {path} ({os.path.getsize(path) / 1e3:.0f} kB)")


def _has(module, name):
    try:
        module.get_submodule(name)
        return True
    except AttributeError:
        return False


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", help="training folder with checkpoints")
    p.add_argument("--out", help="where the weight files go")
    p.add_argument("--parity-fixtures", help="write the C++ parity fixtures to this folder")
    args = p.parse_args(argv)
    if args.parity_fixtures:
        write_parity_fixtures(args.parity_fixtures)
    if args.train:
        export_trained(args.train, args.out or "model/weights")


if __name__ == "__main__":
    main()
