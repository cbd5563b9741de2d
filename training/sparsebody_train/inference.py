"""Streaming inference exactly as the C++ runtime does it (model/body_estimator.hpp):
causal 60-frame windows padded with the first frame, the motion embedding on the schedule
of `embedding_source_ticks`, the LSTM run statefully over the whole stream, 6D decoded by
Gram-Schmidt, FK, and head anchoring on the headset's position."""
import numpy as np
import torch

from .conventions import WINDOW
from .geometry import HEAD, JOINTS, forward_kinematics, rot6d_to_matrix

# Where the headset sits in the head joint's frame: core/device_mounting.hpp.
HEAD_DEVICE_OFFSET = (0.0, 0.08, 0.11)


def causal_windows(features, frames, window):
    t = np.asarray(frames)[:, None] + np.arange(-window + 1, 1)[None, :]
    return features[np.maximum(t, 0)]


def embedding_source_ticks(n, cadence):
    """For each tick j of a stream, the tick whose causal window gave the motion embedding
    the LSTM uses at j (model/embedding_schedule.hpp). With cadence N > 1 the runtime starts
    an embedding at ticks N, 2N, ... and spreads its computation over N ticks, so the one
    started at k is used from tick k + N - 1 on; the embedding of tick 0 is computed at once
    when the stream starts. N = 1 computes every tick's own embedding inline."""
    return embedding_source(np.arange(n), cadence)


def embedding_source(ticks, cadence):
    """embedding_source_ticks for any array of a stream's ticks."""
    ticks = np.asarray(ticks)
    if cadence <= 1:
        return ticks
    return cadence * np.maximum(0, (ticks + 1 - cadence) // cadence)


def with_warm_up(a, warm_up):
    """The stream's first tick repeated `warm_up` times in front: what the LSTM runs on
    before the stream's first tick (nn::Lstm in model/layers.hpp)."""
    return np.concatenate([np.repeat(a[:1], warm_up, axis=0), a]) if warm_up > 0 else a


@torch.no_grad()
def predict_sparsebody(encoder, sequence, features, cadence, window=WINDOW, warm_up=0):
    f = np.array(features, dtype=np.float32)
    source = embedding_source_ticks(len(f), cadence)
    ticks, which = np.unique(source, return_inverse=True)
    z = encoder(torch.from_numpy(causal_windows(f, ticks, window))).numpy()
    me = with_warm_up(z[which], warm_up)
    pred, _ = sequence(torch.from_numpy(with_warm_up(f, warm_up))[None], torch.from_numpy(me)[None])
    return pred[0, warm_up:].numpy()


@torch.no_grad()
def predict_lstm(sequence, features, warm_up=0):
    f = with_warm_up(np.array(features, dtype=np.float32), warm_up)
    pred, _ = sequence(torch.from_numpy(f)[None])
    return pred[0, warm_up:].numpy()


@torch.no_grad()
def predict_avatarposer(model, features, window=40):
    f = np.array(features, dtype=np.float32)
    return model(torch.from_numpy(causal_windows(f, np.arange(len(f)), window))).numpy()


def body_from_6d(pose6d, skeleton, head_device):
    """pose6d [T, 132], skeleton [22, 3], head_device [T, 3] -> (pelvis-fixed joints,
    head-anchored world joints, rotation matrices), all numpy."""
    r = rot6d_to_matrix(torch.from_numpy(np.asarray(pose6d, dtype=np.float32)).reshape(-1, JOINTS, 6))
    joints, world_r = forward_kinematics(r, torch.from_numpy(np.asarray(skeleton, dtype=np.float32)))
    offset = torch.tensor(HEAD_DEVICE_OFFSET)
    device = joints[:, HEAD] + (world_r[:, HEAD] @ offset)
    shift = torch.from_numpy(np.asarray(head_device, dtype=np.float32)) - device
    return joints.numpy(), (joints + shift[:, None]).numpy(), r.numpy()
