"""Losses of the seed paper (R6D, MPJPE, MPJVE; per-frame velocities) and AvatarPoser's."""
import torch

from .conventions import POSE, ROT6D
from .geometry import JOINTS, forward_kinematics, rot6d_to_matrix


def fk_from_6d(pose6d, skeleton):
    """pose6d [B, T, 132], skeleton [B, 22, 3] -> joints [B, T, 22, 3] (pelvis at origin)."""
    r = rot6d_to_matrix(pose6d.reshape(*pose6d.shape[:-1], JOINTS, ROT6D))
    joints, _ = forward_kinematics(r, skeleton[:, None])
    return joints


def sequence_losses(pred6d, true6d, skeleton, velocity_weight=1.0, scored=None):
    """pred6d, true6d [B, T, 132]; `scored` [B, T] (bool) says which ticks the loss covers
    (all when None); a velocity counts where its tick and the one before are scored."""
    if scored is None:
        scored = torch.ones(pred6d.shape[:2], dtype=torch.bool, device=pred6d.device)
    w = scored.float()
    wv = w[:, 1:] * w[:, :-1]
    pj = fk_from_6d(pred6d, skeleton)
    tj = fk_from_6d(true6d, skeleton)
    d6 = (pred6d - true6d).reshape(*pred6d.shape[:-1], JOINTS, ROT6D).norm(dim=-1).mean(dim=-1)
    rot = (d6 * w).sum() / w.sum()
    mpjpe = ((pj - tj).norm(dim=-1).mean(dim=-1) * w).sum() / w.sum()
    dv = ((pj[:, 1:] - pj[:, :-1]) - (tj[:, 1:] - tj[:, :-1])).norm(dim=-1).mean(dim=-1)
    vel = (dv * wv).sum() / wv.sum().clamp(min=1.0)
    total = rot + mpjpe + velocity_weight * vel
    return total, {"r6d": rot.item(), "mpjpe_m": mpjpe.item(), "mpjve_m_per_frame": vel.item()}


def motion_losses(pred, true, skeleton, tick_weight=None):
    """Prior reconstruction: 6D + translation MSE, their frame-difference MSE, FK MPJPE,
    each a mean over the window's ticks, weighted by `tick_weight` [T] (mean 1) if given."""
    w = torch.ones(pred.shape[1], device=pred.device) if tick_weight is None else tick_weight
    rc = (((pred - true) ** 2).mean(dim=-1) * w).mean()
    dv = (((pred[:, 1:] - pred[:, :-1]) - (true[:, 1:] - true[:, :-1])) ** 2).mean(dim=-1)
    vel = (dv * w[1:]).mean() / w[1:].mean()
    pj = fk_from_6d(pred[..., :POSE], skeleton)
    tj = fk_from_6d(true[..., :POSE], skeleton)
    xyz = ((pj - tj).norm(dim=-1).mean(dim=-1) * w).mean()
    total = rc + 10.0 * vel + xyz
    return total, {"rc": rc.item(), "vel": vel.item(), "mpjpe_m": xyz.item()}


def avatarposer_losses(pred, true, skeleton):
    glob = (pred[:, :6] - true[:, :6]).abs().mean()
    local = (pred[:, 6:] - true[:, 6:]).abs().mean()
    pj = fk_from_6d(pred[:, None], skeleton)
    tj = fk_from_6d(true[:, None], skeleton)
    pos = (pj - tj).abs().mean()
    total = 0.02 * glob + local + pos
    return total, {"global": glob.item(), "local": local.item(), "pos": pos.item()}
