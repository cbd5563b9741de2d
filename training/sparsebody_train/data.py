"""The exported dataset (see docs/dataset.md) and window sampling.

Sampling is random per step from a seeded generator, one per process: under torchrun each
rank seeds with its rank, so the same code draws independent batches on every worker."""
import json

import numpy as np
import torch

from . import safetensors_io
from .geometry import JOINTS
from .models import WINDOW


class Dataset:
    def __init__(self, path):
        t, meta = safetensors_io.read(path)
        if meta.get("format") != "sparsebody-dataset":
            raise ValueError(f"{path}: not a sparsebody dataset (format={meta.get('format')!r})")
        self.path = path
        self.meta = meta
        self.rate = float(meta["rate_hz"])
        self.features = np.asarray(t["features"], dtype=np.float32)
        self.rot6d = np.asarray(t["rot6d"], dtype=np.float32).reshape(-1, JOINTS * 6)
        self.joints = np.asarray(t["joints"], dtype=np.float32)
        self.head_device = np.asarray(t["head_device"], dtype=np.float32)
        self.clip_start = np.asarray(t["clip_start"], dtype=np.int64)
        self.clip_length = np.asarray(t["clip_length"], dtype=np.int64)
        self.clip_split = np.asarray(t["clip_split"], dtype=np.int64)
        self.clip_skeleton = np.asarray(t["clip_skeleton"], dtype=np.float32)
        self.clips = json.loads(meta["clips"])
        self.frame_clip = np.asarray(t["frame_clip"], dtype=np.int64)

    def split_clips(self, split):
        want = 1 if split == "validation" else 0
        return np.nonzero(self.clip_split == want)[0]

    def motion(self, idx):
        """[..., 135]: 22 x 6D then the root translation relative to the window's first
        frame (idx[..., 0])."""
        root = self.joints[idx, 0]
        rel = root - root[..., :1, :]
        return np.concatenate([self.rot6d[idx], rel], axis=-1)


VALIDATION_SEED = 12345


def validation_sampler(data):
    """(sampler, split) for validation: the validation takes, or the training takes if a
    dataset has none, drawn from a fixed seed. Each caller gets a fresh sampler, so what
    it draws does not depend on what else drew before it (comparable validation losses
    between runs that train different stages)."""
    split = "validation" if len(data.split_clips("validation")) else "train"
    return WindowSampler(data, split, VALIDATION_SEED), split


class WindowSampler:
    """Random windows inside clips of one split. `causal_windows` gives, for a frame t,
    the 60 frames ending at t with the clip's first frame repeated before its start (the
    same padding the runtime uses while its window fills)."""

    def __init__(self, data, split, seed):
        self.data = data
        self.clips = data.split_clips(split)
        self.rng = np.random.default_rng(seed)
        lengths = data.clip_length[self.clips]
        self.weights = lengths / lengths.sum()

    def _pick(self, n, min_length):
        ok = self.data.clip_length[self.clips] >= min_length
        if not ok.any():
            raise ValueError(f"no clip is {min_length} ticks long, as windows of this length "
                             f"need; add longer takes to the data")
        clips, w = self.clips[ok], self.weights[ok]
        return self.rng.choice(clips, size=n, p=w / w.sum())

    def causal_windows(self, n, window=WINDOW):
        clips = self._pick(n, 1)
        start = self.data.clip_start[clips]
        t = start + (self.rng.random(n) * self.data.clip_length[clips]).astype(np.int64)
        offs = np.arange(-window + 1, 1)
        idx = np.maximum(t[:, None] + offs[None, :], start[:, None])
        return idx, clips

    def sequences(self, n, length, stream_start_fraction=0.0, lead_in=0):
        """Windows of `length` ticks; returns (idx, clips, at_start, valid). Mid-stream
        windows lie inside clips at least `length` long. A `stream_start_fraction` of them
        instead begin where a clip (a stream) begins, `lead_in` ticks early with the clip's
        first tick repeated (the runtime's LSTM warm-up). Those come from every clip, picked
        uniformly since each clip has one start, short clips included: past a clip's end the
        window repeats its last tick and `valid` is False there."""
        at_start = self.rng.random(n) < stream_start_fraction
        clips = self.rng.choice(self.clips, size=n)
        if not at_start.all():
            clips[~at_start] = self._pick(int((~at_start).sum()), length)
        start, ticks = self.data.clip_start[clips], self.data.clip_length[clips]
        last = start + ticks - 1
        first = start + (self.rng.random(n) * (ticks - length + 1)).astype(np.int64)
        first = np.where(at_start, start - lead_in, first)
        raw = first[:, None] + np.arange(length)[None, :]
        idx = np.clip(raw, start[:, None], last[:, None])
        return idx, clips, at_start, raw <= last[:, None]


def causal_window_indices(start, length, t, window=WINDOW):
    """Indices of the causal window ending at absolute frame t of a clip."""
    return np.maximum(np.arange(t - window + 1, t + 1), start)


def to_tensor(a):
    return torch.from_numpy(np.ascontiguousarray(a))
