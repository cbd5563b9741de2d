"""Streaming inference exactly as the C++ runtime does it (model/body_estimator.hpp):
causal 60-frame windows padded with the first frame, the motion embedding recomputed every
`cadence` ticks and held in between, the LSTM run statefully over the whole stream, 6D
decoded by Gram-Schmidt, FK, and head anchoring on the headset's position."""
import numpy as np
import torch

from .geometry import HEAD, JOINTS, forward_kinematics, rot6d_to_matrix

# Where the headset sits in the head joint's frame: core/device_mounting.hpp.
HEAD_DEVICE_OFFSET = (0.0, 0.08, 0.11)


def causal_windows(features, frames, window):
    t = np.asarray(frames)[:, None] + np.arange(-window + 1, 1)[None, :]
    return features[np.maximum(t, 0)]


@torch.no_grad()
def predict_sparsebody(encoder, sequence, features, cadence, window=60):
    f = np.array(features, dtype=np.float32)
    frames = np.arange(0, len(f), cadence)
    z = encoder(torch.from_numpy(causal_windows(f, frames, window))).numpy()
    me = np.repeat(z, cadence, axis=0)[: len(f)]
    pred, _ = sequence(torch.from_numpy(f)[None], torch.from_numpy(me)[None])
    return pred[0].numpy()


@torch.no_grad()
def predict_lstm(sequence, features):
    pred, _ = sequence(torch.from_numpy(np.array(features, dtype=np.float32))[None])
    return pred[0].numpy()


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
