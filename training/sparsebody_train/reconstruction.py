"""How much of a pose the motion embedding can carry: the prior's reconstruction of true
motion windows, and the sparse path (sparse encoder -> frozen prior decoder) from the
features, as FK MPJPE (cm, pelvis fixed) over the window and at its last tick, the one the
LSTM estimates. Compare with the LSTMs' MPJPE: an embedding that decodes far worse than they
estimate can add little to them. `--fit-latent STEPS` also fits a latent per window to the
true motion's last tick through the frozen decoder (Adam, STEPS steps, 128 windows): how
precisely the decoder can place the current pose at all.

    /usr/bin/python3 -m sparsebody_train.reconstruction --train DIR [--windows N]
        [--fit-latent STEPS] [--json]
"""
import argparse
import json
import os

import torch

from .conventions import POSE
from .data import Dataset, to_tensor, validation_sampler
from .losses import fk_from_6d
from .models import MotionPrior, SparseEncoder
from .train import load_checkpoint


def reconstruction(data, prior, encoder, idx, clips):
    skeleton = to_tensor(data.clip_skeleton[clips])
    with torch.no_grad():
        motion = to_tensor(data.motion(idx))
        truth = fk_from_6d(motion[..., :POSE], skeleton)
        z_true = prior.encoder(motion)
        z_sparse = encoder(to_tensor(data.features[idx]))
        out = {}
        for name, z in (("prior", z_true), ("sparse", z_sparse)):
            joints = fk_from_6d(prior.decode(z)[..., :POSE], skeleton)
            per_tick = 100 * (joints - truth).norm(dim=-1).mean(dim=-1).mean(dim=0)
            out[f"{name}_window_mpjpe_cm"] = per_tick.mean().item()
            out[f"{name}_last_tick_mpjpe_cm"] = per_tick[-1].item()
        out["latent_mse"] = ((z_sparse - z_true) ** 2).mean().item()
        out["latent_variance"] = z_true.var(dim=0).mean().item()
    return out


def fitted_last_tick(data, prior, idx, clips, steps):
    """FK MPJPE (cm) at the last tick of latents fitted to it, from the prior's encoding."""
    skeleton = to_tensor(data.clip_skeleton[clips])
    motion = to_tensor(data.motion(idx))
    prior.requires_grad_(False)
    with torch.no_grad():
        truth = fk_from_6d(motion[:, -1:, :POSE], skeleton)
        z = prior.encoder(motion)
    z.requires_grad_(True)
    opt = torch.optim.Adam([z], lr=0.02)

    def error():
        joints = fk_from_6d(prior.decode(z)[:, -1:, :POSE], skeleton)
        return 100 * (joints - truth).norm(dim=-1).mean()
    for _ in range(steps):
        loss = error()
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        return error().item()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", required=True, help="a train.py output folder (prior and encoder)")
    p.add_argument("--data", help="dataset (default: the one the folder was trained on)")
    p.add_argument("--windows", type=int, default=1024, help="causal validation windows drawn")
    p.add_argument("--fit-latent", type=int, default=0, metavar="STEPS")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    info = json.load(open(os.path.join(args.train, "architecture.json")))
    data = Dataset(args.data or info["data"])
    arch = info["architecture"]
    prior = load_checkpoint(args.train, "prior", MotionPrior(arch)).eval()
    encoder = load_checkpoint(args.train, "encoder", SparseEncoder(arch)).eval()
    sampler, split = validation_sampler(data)
    idx, clips = sampler.causal_windows(args.windows)
    out = dict(reconstruction(data, prior, encoder, idx, clips), windows=args.windows, split=split)
    if args.fit_latent > 0:
        out["fitted_last_tick_mpjpe_cm"] = fitted_last_tick(data, prior, idx[:128], clips[:128],
                                                            args.fit_latent)
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in out.items()))


if __name__ == "__main__":
    main()
