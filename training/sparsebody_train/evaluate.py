"""Python evaluation of exported weight files on a dataset's validation clips, with the
metric definitions of docs/metrics.md. `sparsebody eval` (C++ runtime) must agree with it;
this is the reference the agreement test compares against.

    /usr/bin/python3 -m sparsebody_train.evaluate --data DATA.safetensors --model W.safetensors [--json]
"""
import argparse
import json

import numpy as np
import torch

from .data import Dataset
from .export import load_weight_file, predict
from .geometry import LEGS, HANDS, geodesic_deg, rot6d_to_matrix
from .inference import body_from_6d


def load_weights(path):
    kind, arch, parts = load_weight_file(path)
    return lambda f: predict(kind, parts, arch, f)


def evaluate(data, predict, clips):
    sums = dict.fromkeys(["mpjpe", "global", "legs", "hands", "mpjre"], 0.0)
    vel, vel_n, jerk, jerk_n, frames = 0.0, 0, 0.0, 0, 0
    for c in clips:
        s, n = int(data.clip_start[c]), int(data.clip_length[c])
        sl = slice(s, s + n)
        skel = data.clip_skeleton[c]
        pred6d = predict(np.asarray(data.features[sl]))
        p_local, p_world, p_r = body_from_6d(pred6d, skel, data.head_device[sl])
        t_local, _, t_r = body_from_6d(data.rot6d[sl], skel, data.head_device[sl])
        t_world = np.asarray(data.joints[sl])
        sums["mpjpe"] += np.linalg.norm(p_local - t_local, axis=-1).mean(axis=1).sum()
        sums["global"] += np.linalg.norm(p_world - t_world, axis=-1).mean(axis=1).sum()
        sums["legs"] += np.linalg.norm(p_local[:, LEGS] - t_local[:, LEGS], axis=-1).mean(axis=1).sum()
        sums["hands"] += np.linalg.norm(p_world[:, HANDS] - t_world[:, HANDS], axis=-1).mean(axis=1).sum()
        sums["mpjre"] += geodesic_deg(torch.from_numpy(p_r), torch.from_numpy(t_r)).numpy().mean(axis=1).sum()
        frames += n
        if n > 1:
            dv = (p_world[1:] - p_world[:-1]) - (t_world[1:] - t_world[:-1])
            vel += np.linalg.norm(dv, axis=-1).mean(axis=1).sum()
            vel_n += n - 1
        if n > 3:
            j = p_world[3:] - 3 * p_world[2:-1] + 3 * p_world[1:-2] - p_world[:-3]
            jerk += np.linalg.norm(j, axis=-1).mean(axis=1).sum()
            jerk_n += n - 3
    r = data.rate
    return {"clips": len(clips), "frames": frames, "mpjpe_cm": 100 * sums["mpjpe"] / frames,
            "global_mpjpe_cm": 100 * sums["global"] / frames, "legs_mpjpe_cm": 100 * sums["legs"] / frames,
            "hand_pe_cm": 100 * sums["hands"] / frames, "mpjve_cms": 100 * r * vel / max(vel_n, 1),
            "jitter": r ** 3 * jerk / max(jerk_n, 1) / 100, "mpjre_deg": sums["mpjre"] / frames}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True)
    p.add_argument("--model", required=True, nargs="+")
    p.add_argument("--all", action="store_true", help="every clip, not just validation")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    torch.set_num_threads(1)  # faster than 2 on these small networks (train.py --threads)
    data = Dataset(args.data)
    clips = np.arange(len(data.clip_start)) if args.all else data.split_clips("validation")
    out = {m: evaluate(data, load_weights(m), clips) for m in args.model}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        for m, r in out.items():
            print(m, " ".join(f"{k}={v:.3f}" if isinstance(v, float) else f"{k}={v}" for k, v in r.items()))


if __name__ == "__main__":
    main()
