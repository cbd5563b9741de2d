"""Per-tick latency of a weight file's network in PyTorch eager mode, streaming as the C++
runtime does (one tick at a time, the LSTM state carried, one embedding per `cadence` ticks:
the same work, though eager PyTorch runs each embedding pass whole rather than spread). `sparsebody bench` runs this in the same run to print the ratio.

    /usr/bin/python3 -m sparsebody_train.bench_torch --model W.safetensors [--frames 2000] [--cadence K]
"""
import argparse
import json
import time

import numpy as np
import torch

from .conventions import FEATURES
from .export import load_weight_file
from .inference import causal_windows


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--model", required=True)
    p.add_argument("--frames", type=int, default=2000)
    p.add_argument("--cadence", type=int, default=0, help="0: the file's me_cadence")
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args(argv)
    torch.set_num_threads(args.threads)
    kind, arch, parts = load_weight_file(args.model)
    rng = np.random.default_rng(1)
    feats = (rng.standard_normal((args.frames, FEATURES)) * 0.3).astype(np.float32)
    cadence = args.cadence or arch["me_cadence"]
    times = []
    with torch.no_grad():
        if kind in ("sparsebody", "lstm"):
            enc = parts.get("encoder")
            seq = parts["sequence"]
            state, me = None, None
            for i in range(args.frames):
                t0 = time.perf_counter()
                x = torch.from_numpy(feats[i:i + 1])[None]
                if enc is not None and i % cadence == 0:
                    me = enc(torch.from_numpy(causal_windows(feats, [i], arch["window"])))[None]
                if i == 0 and arch.get("lstm_warm_up", 0) > 0:  # untimed: i < 50
                    w = arch["lstm_warm_up"]
                    _, state = seq(x.expand(1, w, -1), None if me is None else me.expand(1, w, -1))
                out, state = seq(x, me, state)
                times.append(time.perf_counter() - t0)
        else:
            ap = parts["avatarposer"]
            for i in range(args.frames):
                t0 = time.perf_counter()
                ap(torch.from_numpy(causal_windows(feats, [i], arch["ap_window"])))
                times.append(time.perf_counter() - t0)
    ms = np.array(times[50:]) * 1e3
    print(json.dumps({"p50_ms": float(np.percentile(ms, 50)), "p99_ms": float(np.percentile(ms, 99)),
                      "mean_ms": float(ms.mean()), "frames": len(ms), "threads": args.threads,
                      "cadence": cadence if kind == "sparsebody" else None}))


if __name__ == "__main__":
    main()
