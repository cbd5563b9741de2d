"""Trains every network on a dataset exported by `sparsebody dataset`.

    /usr/bin/python3 -m sparsebody_train.train --data DATA.safetensors --out DIR \
        [--stages prior,encoder,embeddings,lstm,sparsebody_tune,lstm_tune,avatarposer,
                  avatarposer_tune] [--minutes ...] [--resume]

Each stage trains for a wall-clock budget (fits a 2-core machine), checkpoints every few
minutes and at its end, and `--resume` continues where a stage stopped. A *_tune stage
continues a first phase at a low learning rate (sparsebody_tune the baseline LSTM's, with
the motion embedding added; see --sparsebody-from); export prefers its checkpoint. Progress
lines give loss and ETA; loss curves go to DIR/<stage>_loss.csv and .png. Under torchrun the same script
runs data-parallel (DistributedDataParallel, gloo or nccl): each rank draws its own batches,
rank 0 writes checkpoints and logs.
"""
import argparse
import csv
import json
import os
import sys
import time

import numpy as np
import torch
import torch.distributed as dist

from . import checkpoints, losses
from .checkpoints import architecture_of, unwrap
from .data import Dataset, WindowSampler, to_tensor, validation_sampler
from .inference import embedding_source
from .models import WINDOW, DEFAULT_ARCH, AvatarPoser, MotionPrior, SequenceModel, SparseEncoder

# In the order they run, whatever the order --stages names them in.
STAGES = ["prior", "encoder", "embeddings", "lstm", "sparsebody", "sparsebody_tune", "lstm_tune",
          "avatarposer", "avatarposer_tune"]
# What a run trains unless --stages says otherwise: the shipped recipe. Ours has no first
# phase of its own: sparsebody_tune starts from the baseline LSTM's (--sparsebody-from), so
# the two differ only by the embedding; the sparsebody stage is for --sparsebody-from
# sparsebody and the ablations.
DEFAULT_STAGES = [s for s in STAGES if s != "sparsebody"]
# The *_tune stages are a second phase of a model's training, restarted at a low learning
# rate; every learnt model gets the same minutes, so they stay compared at equal training
# time. With --tune-encoder, sparsebody's trains its encoder too (end to end, the embedding
# computed in the forward pass on the runtime's schedule; ~30 encoder passes per window).
DEFAULT_MINUTES = {"prior": 20, "encoder": 15, "embeddings": 0, "sparsebody": 45,
                   "sparsebody_tune": 15, "lstm": 45, "lstm_tune": 15, "avatarposer": 45,
                   "avatarposer_tune": 15}
BATCH = {"prior": 64, "encoder": 64, "sparsebody": 32, "sparsebody_tune": 32, "lstm": 32,
         "lstm_tune": 32, "avatarposer": 64, "avatarposer_tune": 64}
TUNED_ENCODER_BATCH = 16  # sparsebody_tune --tune-encoder: each window costs ~30 encoder passes
LR = {"prior": 1e-3, "encoder": 1e-3, "sparsebody": 2e-3, "sparsebody_tune": 3e-4, "lstm": 2e-3,
      "lstm_tune": 3e-4, "avatarposer": 1e-3, "avatarposer_tune": 1.5e-4}
SEQ_LENGTH = 90   # LSTM training windows (3 s at 30 Hz)
BURN_IN = 15      # frames before the loss applies, as the seed does, except in windows that
                  # start where a clip (a stream) starts: see stream_start_fraction


class Run:
    def __init__(self):
        self.distributed = int(os.environ.get("WORLD_SIZE", "1")) > 1
        if self.distributed:
            dist.init_process_group("nccl" if torch.cuda.is_available() else "gloo")
        self.rank = dist.get_rank() if self.distributed else 0
        self.world = dist.get_world_size() if self.distributed else 1
        self.device = torch.device("cuda", int(os.environ.get("LOCAL_RANK", 0))) \
            if torch.cuda.is_available() else torch.device("cpu")

    def wrap(self, model):
        model.to(self.device)
        if self.distributed:
            return torch.nn.parallel.DistributedDataParallel(model)
        return model

    def log(self, *args):
        if self.rank == 0:
            print(*args, flush=True)


class Stage:
    """Time-budgeted training loop with cosine learning rate, checkpoints and curves."""

    def __init__(self, run, name, out, model, minutes, resume):
        self.run, self.name, self.out, self.model = run, name, out, model
        self.budget = minutes * 60.0
        self.opt = torch.optim.Adam(model.parameters(), lr=LR[name])
        self.step, self.elapsed, self.curve = 0, 0.0, []
        self.path = os.path.join(out, f"{name}.ckpt")
        if resume and os.path.exists(self.path):
            ck = checkpoints.load(self.path, model)
            self.opt.load_state_dict(ck["optimizer"])
            self.step, self.elapsed, self.curve = ck["step"], ck["elapsed"], ck["curve"]
            run.log(f"[{name}] resumed at step {self.step}, {self.elapsed / 60:.1f} of "
                    f"{minutes:.1f} min done")

    def done(self):
        return self.elapsed >= self.budget

    def train(self, batch_fn, val_fn):
        last_save = last_print = time.time()
        start = time.time() - self.elapsed
        while not self.done():
            frac = min(1.0, self.elapsed / max(self.budget, 1e-9))
            for g in self.opt.param_groups:
                g["lr"] = LR[self.name] * (0.05 + 0.95 * 0.5 * (1 + np.cos(np.pi * frac)))
            self.model.train()
            loss, parts = batch_fn()
            self.opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(self.model.parameters(), 1.0)
            self.opt.step()
            self.step += 1
            self.elapsed = time.time() - start
            now = time.time()
            if now - last_print > 20 or self.done():
                self.model.eval()
                with torch.no_grad():
                    val, _ = val_fn()
                self.curve.append([self.step, round(self.elapsed, 1), float(loss), float(val)])
                eta = max(0.0, self.budget - self.elapsed)
                detail = " ".join(f"{k}={v:.4g}" for k, v in parts.items())
                self.run.log(f"[{self.name}] step {self.step} loss {float(loss):.4f} val {float(val):.4f} "
                             f"({detail}) {self.elapsed / 60:.1f}/{self.budget / 60:.1f} min, "
                             f"ETA {eta / 60:.1f} min")
                last_print = now
            if now - last_save > 120 or self.done():
                self.save()
                last_save = now
        self.save()
        self.write_curve()

    def save(self):
        if self.run.rank != 0:
            return
        tmp = self.path + ".tmp"
        torch.save({"model": unwrap(self.model).state_dict(), "optimizer": self.opt.state_dict(),
                    "step": self.step, "elapsed": self.elapsed, "curve": self.curve,
                    "architecture": architecture_of(self.model)}, tmp)
        os.replace(tmp, self.path)

    def write_curve(self):
        if self.run.rank != 0 or not self.curve:
            return
        with open(os.path.join(self.out, f"{self.name}_loss.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["step", "seconds", "train_loss", "validation_loss"])
            w.writerows(self.curve)
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            c = np.array(self.curve)
            plt.figure(figsize=(6, 4))
            plt.plot(c[:, 0], c[:, 2], label="train")
            plt.plot(c[:, 0], c[:, 3], label="validation")
            plt.yscale("log")
            plt.xlabel("step")
            plt.ylabel("loss")
            plt.title(self.name)
            plt.legend()
            plt.tight_layout()
            plt.savefig(os.path.join(self.out, f"{self.name}_loss.png"), dpi=80)
            plt.close()
        except ImportError:
            pass


class TunedSequence(torch.nn.Module):
    """What a *_tune stage trains: the sequence model and, for sparsebody, its encoder, held
    even while frozen so that the checkpoint is the whole weight file (its state dict's
    prefixes are export.build's). `embed(encoder)` gives the embeddings: precomputed, or
    with --tune-encoder computed in the forward pass so that gradients reach the encoder."""

    def __init__(self, sequence, encoder=None):
        super().__init__()
        self.sequence = sequence
        if encoder is not None:
            self.encoder = encoder

    def forward(self, features, embed):
        encoder = getattr(self, "encoder", None)
        return self.sequence(features, embed(encoder) if encoder is not None else None)[0]


class TunedAvatarPoser(torch.nn.Module):
    """What avatarposer_tune trains, named by its weight file's prefix as TunedSequence is."""

    def __init__(self, avatarposer):
        super().__init__()
        self.avatarposer = avatarposer

    def forward(self, window):
        return self.avatarposer(window)


def load_checkpoint(out, name, model):
    path = os.path.join(out, f"{name}.ckpt")
    if not os.path.exists(path):
        sys.exit(f"train: stage '{name}' has no checkpoint in {out}; train it first")
    checkpoints.load(path, model)
    return model


def window_embeddings(encoder, data, idx, start, cadence, device, chunk=256):
    """The motion embedding the LSTM sees at each dataset row in `idx`, as the runtime
    computes it: each clip is a stream from its first row `start` (broadcast to idx), the
    embedding comes from the causal window of the tick inference.embedding_source gives,
    padded with the clip's first frame. Each distinct window is encoded once."""
    start = np.broadcast_to(start, idx.shape)
    source = (start + embedding_source(idx - start, cadence)).ravel()
    frames, first, which = np.unique(source, return_index=True, return_inverse=True)
    rows = np.maximum(frames[:, None] + np.arange(-WINDOW + 1, 1)[None], start.ravel()[first, None])
    z = torch.cat([encoder(to_tensor(data.features[rows[i:i + chunk]]).to(device))
                   for i in range(0, len(rows), chunk)])
    return z[torch.from_numpy(which.reshape(idx.shape)).to(z.device)]


def compute_embeddings(data, encoder, cadence, device):
    """window_embeddings of every row, for the LSTM stage that trains on a frozen encoder."""
    encoder.eval()
    with torch.no_grad():
        rows = np.arange(data.features.shape[0])
        return window_embeddings(encoder, data, rows, data.clip_start[data.frame_clip], cadence,
                                 device, chunk=512).cpu().numpy()


def recent_tick_weights(window, ticks, device):
    """Weights of a causal window's ticks in the sparse encoder's reconstruction loss, mean
    1: exp(-age / ticks), age 0 being the window's last tick, the one the LSTM estimates;
    None (every tick alike) for ticks = 0. The frozen decoder can place a window's last
    pose far more precisely than its average one (docs/model-card.md, "Ablations")."""
    if ticks <= 0:
        return None
    w = torch.exp(-torch.arange(window - 1, -1, -1, dtype=torch.float32) / ticks)
    return (w / w.mean()).to(device)


def feature_statistics(data, clips):
    """Per-column mean and standard deviation of the features of the training takes. A
    column that never varies (the head's horizontal position after normalisation) keeps
    scale 1 so its noise is not amplified."""
    rows = np.concatenate([np.arange(data.clip_start[c], data.clip_start[c] + data.clip_length[c])
                           for c in clips])
    f = data.features[rows].astype(np.float64)
    mean, std = f.mean(axis=0), f.std(axis=0)
    std = np.where(std > 1e-4, std, 1.0)
    return mean.astype(np.float32), std.astype(np.float32)


def stream_start_fraction(data, clips, length, lead):
    """Share of the LSTM training windows that begin at a stream's start. Evaluation runs
    every clip as a stream of its own from its first tick, and most ticks of short clips sit
    near it (61 % of Bandai's within 3 s), so stream-start windows get the share that makes
    the ticks they score (a clip's first `length - lead`) as common in training as such ticks
    are in the data; mid-stream windows score the rest after their burn-in."""
    n = data.clip_length[clips]
    reach = length - lead
    share = np.minimum(n, reach).sum() / n.sum()
    per_start, per_mid = np.minimum(n, reach).mean(), length - BURN_IN
    return float(share * per_mid / (per_start * (1 - share) + share * per_mid))


def with_feature_norm(model, stats):
    unwrap(model).feature_norm.set(*stats)
    return model


def overridden(defaults, text, option, convert):
    """`defaults` with the KEY=VALUE,... of `text` applied; a clear exit for a bad item."""
    out = dict(defaults)
    for item in filter(None, text.split(",")):
        k, _, v = item.partition("=")
        try:
            if k not in out:
                raise ValueError
            out[k] = convert(v)
        except ValueError:
            sys.exit(f"train: {option} '{item}': expected KEY={convert.__name__.upper()} with KEY "
                     f"one of {', '.join(out)}")
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--stages", default=",".join(DEFAULT_STAGES),
                   help=f"comma-separated, any of {', '.join(STAGES)}; they run in that order")
    p.add_argument("--minutes", default="", help="per-stage budgets, e.g. prior=8,lstm=10")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--threads", type=int, default=1,
                   help="PyTorch threads per process; on 2 cores one thread per process is "
                        "about 2-3x faster than two for these small networks")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--no-velocity-loss", action="store_true", help="ablation: drop the MPJVE term")
    p.add_argument("--tune-encoder", action="store_true",
                   help="ablation: sparsebody_tune trains the encoder with the LSTM, end to end")
    p.add_argument("--sparsebody-from", choices=["lstm", "sparsebody"], default="lstm",
                   help="first phase sparsebody_tune starts from: the baseline LSTM's (lstm "
                        "stage; default), the embedding's input weights at zero, or its own "
                        "(sparsebody stage)")
    p.add_argument("--encoder-focus", type=float, default=0.0, metavar="TICKS",
                   help="the sparse encoder's reconstruction weights a window's ticks by "
                        "exp(-age / TICKS), favouring its last (0: every tick alike)")
    p.add_argument("--arch", default="", help="architecture overrides, integers, e.g. "
                   "prior_layers=4,prior_ff=256 (every stage of one run needs the same)")
    p.add_argument("--lstm-warm-up", type=int, default=DEFAULT_ARCH["lstm_warm_up"],
                   help="ticks of a stream's first tick the LSTMs run on before it (0: none)")
    args = p.parse_args(argv)

    if not 0 <= args.lstm_warm_up <= SEQ_LENGTH // 2:
        sys.exit(f"train: --lstm-warm-up must be 0..{SEQ_LENGTH // 2} ticks (training windows are "
                 f"{SEQ_LENGTH}), not {args.lstm_warm_up}")
    torch.set_num_threads(args.threads)
    run = Run()
    torch.manual_seed(args.seed + run.rank)
    os.makedirs(args.out, exist_ok=True)
    minutes = overridden(DEFAULT_MINUTES, args.minutes, "--minutes", float)
    stages = args.stages.split(",")
    for s in stages:
        if s not in STAGES:
            sys.exit(f"train: unknown stage '{s}'; stages are {', '.join(STAGES)}")

    arch = overridden(dict(DEFAULT_ARCH, lstm_warm_up=args.lstm_warm_up), args.arch, "--arch", int)
    data = Dataset(args.data)
    # Atomically: the two processes of train-all.sh write the same file at start.
    info_path = os.path.join(args.out, "architecture.json")
    with open(f"{info_path}.{os.getpid()}", "w") as f:
        json.dump({"architecture": arch, "data": os.path.abspath(args.data),
                   "data_hash": data.meta.get("source_hash"), "rate_hz": data.rate,
                   "velocity_source": data.meta.get("velocity_source", "world")}, f, indent=1)
    os.replace(f"{info_path}.{os.getpid()}", info_path)
    train = WindowSampler(data, "train", args.seed * 1000 + run.rank)
    val, val_split = validation_sampler(data)
    if val_split == "train":
        run.log("train: warning: the dataset has no validation takes; validating on training takes")
    stats = feature_statistics(data, train.clips)
    dev = run.device
    run.log(f"train: {len(train.clips)} train clips, {len(val.clips)} validation clips, "
            f"{data.features.shape[0]} ticks at {data.rate} Hz, {run.world} process(es)")
    val_fixed = {}

    def fixed(key, make):  # make(a fresh validation sampler): the same draws in every run
        if key not in val_fixed:
            val_fixed[key] = make(validation_sampler(data)[0])
        return val_fixed[key]

    def skel(clips):
        return to_tensor(data.clip_skeleton[clips]).to(dev)

    if "prior" in stages:
        prior = run.wrap(MotionPrior(arch))

        def prior_batch(sampler, n):
            idx, clips, _, _ = sampler.sequences(n, arch["window"])
            m = to_tensor(data.motion(idx)).to(dev)
            rec, _ = prior(m)
            return losses.motion_losses(rec, m, skel(clips))
        vb = fixed("prior", lambda v: v.sequences(256, arch["window"]))

        def prior_val():
            m = to_tensor(data.motion(vb[0])).to(dev)
            rec, _ = prior(m)
            return losses.motion_losses(rec, m, skel(vb[1]))
        Stage(run, "prior", args.out, prior, minutes["prior"], args.resume).train(
            lambda: prior_batch(train, BATCH["prior"]), prior_val)

    if "encoder" in stages:
        prior = load_checkpoint(args.out, "prior", MotionPrior(arch)).to(dev).eval()
        for q in prior.parameters():
            q.requires_grad_(False)
        enc = run.wrap(with_feature_norm(SparseEncoder(arch), stats))
        focus = recent_tick_weights(arch["window"], args.encoder_focus, dev)

        def enc_losses(idx, clips):
            m = to_tensor(data.motion(idx)).to(dev)
            z = enc(to_tensor(data.features[idx]).to(dev))
            with torch.no_grad():
                z_true = prior.encoder(m)
            rec_loss, parts = losses.motion_losses(prior.decode(z), m, skel(clips), focus)
            latent = ((z - z_true) ** 2).mean()
            parts["latent"] = latent.item()
            return rec_loss + 0.1 * latent, parts
        vb = fixed("encoder", lambda v: v.causal_windows(256))
        Stage(run, "encoder", args.out, enc, minutes["encoder"], args.resume).train(
            lambda: enc_losses(*train.causal_windows(BATCH["encoder"])), lambda: enc_losses(*vb))

    emb_path = os.path.join(args.out, "embeddings.npy")
    if "embeddings" in stages and run.rank == 0:
        enc = load_checkpoint(args.out, "encoder", SparseEncoder(arch)).to(dev)
        t0 = time.time()
        np.save(emb_path, compute_embeddings(data, enc, arch["me_cadence"], dev))
        run.log(f"[embeddings] cadence {arch['me_cadence']}, {time.time() - t0:.0f} s -> {emb_path}")
    if run.distributed:
        dist.barrier()

    velocity_weight = 0.0 if args.no_velocity_loss else 1.0
    for name, use_me, tune in (("lstm", False, False), ("sparsebody", True, False),
                               ("sparsebody_tune", True, True), ("lstm_tune", False, True)):
        if name not in stages:
            continue
        sequence = SequenceModel(arch, use_embedding=use_me)
        tuned_encoder = use_me and tune and args.tune_encoder
        batch = TUNED_ENCODER_BATCH if tuned_encoder else BATCH[name]
        emb = np.load(emb_path, mmap_mode="r") if use_me and not tuned_encoder else None
        if not tune:
            model = run.wrap(with_feature_norm(sequence, stats))

            def forward(x, idx, clips, model=model, emb=emb):
                return model(x, to_tensor(emb[idx]).to(dev) if emb is not None else None)[0]
        else:  # from the first phase's networks, feature norms included
            if use_me and args.sparsebody_from == "lstm":
                sequence.start_from_baseline(
                    load_checkpoint(args.out, "lstm", SequenceModel(arch, use_embedding=False)))
            else:
                load_checkpoint(args.out, name.removesuffix("_tune"), sequence)
            encoder = load_checkpoint(args.out, "encoder", SparseEncoder(arch)) if use_me else None
            if use_me and not tuned_encoder:
                encoder.requires_grad_(False)
            model = run.wrap(TunedSequence(sequence, encoder))

            def forward(x, idx, clips, model=model, emb=emb):
                if emb is not None:
                    return model(x, lambda enc: to_tensor(emb[idx]).to(dev))
                return model(x, lambda enc: window_embeddings(
                    enc, data, idx, data.clip_start[clips][:, None], arch["me_cadence"], dev))

        lead = arch["lstm_warm_up"]
        at_start_share = stream_start_fraction(data, train.clips, SEQ_LENGTH, lead)
        run.log(f"[{name}] {at_start_share:.0%} of the windows start at a stream's start")

        def seq_losses(idx, clips, at_start, valid, forward=forward):
            pred = forward(to_tensor(data.features[idx]).to(dev), idx, clips)
            true = to_tensor(data.rot6d[idx]).to(dev)
            # Mid-stream windows are scored after a burn-in, as the seed does; windows that
            # start where a stream starts begin with the runtime's warm-up (the first tick
            # repeated `lead` times, from a zero LSTM state) and are scored from the first
            # real tick on (up to the end of a short clip), each tick weighted as any other.
            first_scored = np.where(at_start, lead, BURN_IN)
            scored = torch.from_numpy(valid & (np.arange(idx.shape[1])[None] >= first_scored[:, None])).to(dev)
            return losses.sequence_losses(pred, true, skel(clips), velocity_weight, scored)
        vb = fixed(f"seq{lead}", lambda v: v.sequences(128, SEQ_LENGTH, at_start_share, lead))
        if tuned_encoder:  # a quarter of it: each window costs ~30 encoder passes
            vb = tuple(a[:32] for a in vb)
        Stage(run, name, args.out, model, minutes[name], args.resume).train(
            lambda f=seq_losses, p=at_start_share: f(*train.sequences(batch, SEQ_LENGTH, p, lead)),
            lambda f=seq_losses: f(*vb))

    for name in ("avatarposer", "avatarposer_tune"):
        if name not in stages:
            continue
        if name == "avatarposer":
            ap = run.wrap(with_feature_norm(AvatarPoser(arch), stats))
        else:
            ap = run.wrap(TunedAvatarPoser(load_checkpoint(args.out, "avatarposer", AvatarPoser(arch))))

        def ap_losses(idx, clips, ap=ap):
            pred = ap(to_tensor(data.features[idx]).to(dev))
            true = to_tensor(data.rot6d[idx[:, -1]]).to(dev)
            return losses.avatarposer_losses(pred, true, skel(clips))
        vb = fixed("ap", lambda v: v.causal_windows(256, arch["ap_window"]))
        Stage(run, name, args.out, ap, minutes[name], args.resume).train(
            lambda f=ap_losses, n=name: f(*train.causal_windows(BATCH[n], arch["ap_window"])),
            lambda f=ap_losses: f(*vb))

    if run.distributed:
        dist.destroy_process_group()


if __name__ == "__main__":
    main()
