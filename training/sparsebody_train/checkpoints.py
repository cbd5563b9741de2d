"""What a checkpoint records of the networks in it, and loading one safely: every checkpoint
holds the architecture its networks were built from (models.built_from), and loading it
into a network built otherwise stops with the --arch it needs, since some keys (heads,
prior_query_latent) change no weight's shape and load_state_dict alone would not notice."""
import sys

import torch


def unwrap(m):
    return m.module if hasattr(m, "module") else m


def architecture_of(model):
    """The architecture every network in `model` was built from (models.built_from)."""
    out = {}
    for m in unwrap(model).modules():
        out.update(getattr(m, "built_from", {}))
    return out


TRAIN = ("this run builds", "pass --arch {arch} to use it, or another --out")


def check_architecture(path, checkpoint, model, against=TRAIN):
    """`against`: (who builds `model`, what to do on a mismatch, with {arch} the --arch
    value the checkpoint needs)."""
    builder, remedy = against
    saved = checkpoint.get("architecture")
    if saved is None:
        print(f"train: warning: {path} does not record its architecture (written by an older "
              f"train.py); assuming it matches", file=sys.stderr)
        return
    wanted = architecture_of(model)
    differ = [k for k, v in wanted.items() if k in saved and saved[k] != v]
    if differ:
        needed = ",".join(f"{k}={saved[k]}" for k in differ)
        sys.exit(f"train: {path} was trained with {', '.join(f'{k}={saved[k]}' for k in differ)}"
                 f" but {builder} {', '.join(f'{k}={wanted[k]}' for k in differ)}; "
                 + remedy.format(arch=needed))


def load(path, model, against=TRAIN):
    """Loads `path` into `model` once its architecture is checked; returns the checkpoint."""
    checkpoint = torch.load(path, map_location="cpu")
    check_architecture(path, checkpoint, model, against)
    unwrap(model).load_state_dict(checkpoint["model"])
    return checkpoint
