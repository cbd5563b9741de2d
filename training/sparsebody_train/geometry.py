"""Rotation and skeleton maths in PyTorch, matching core/ exactly: 6D = the first two
columns [R00, R10, R20, R01, R11, R21], Gram-Schmidt decoding, SMPL joint order."""
import torch

from .conventions import JOINTS  # noqa: F401 (re-exported)

PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
HEAD = 15
LEGS = [4, 5, 7, 8]
HANDS = [20, 21]


def rot6d_to_matrix(x):
    """x[..., 6] -> R[..., 3, 3]; same degenerate-safe Gram-Schmidt as core/rotation.cpp
    (gradients flow through all three columns)."""
    a = x[..., 0:3]
    b = x[..., 3:6]
    c0 = a / a.norm(dim=-1, keepdim=True).clamp_min(1e-8)
    b = b - (c0 * b).sum(-1, keepdim=True) * c0
    c1 = b / b.norm(dim=-1, keepdim=True).clamp_min(1e-8)
    c2 = torch.cross(c0, c1, dim=-1)
    return torch.stack([c0, c1, c2], dim=-1)


def matrix_to_rot6d(r):
    return torch.cat([r[..., :, 0], r[..., :, 1]], dim=-1)


def forward_kinematics(rot, offsets):
    """rot: [..., 22, 3, 3] (joint 0 global, others local); offsets: [..., 22, 3] broadcast
    over the leading dims. Returns world joint positions [..., 22, 3] with the pelvis at the
    origin, and world rotations [..., 22, 3, 3]."""
    world_r = [rot[..., 0, :, :]]
    world_p = [torch.zeros_like(rot[..., 0, :, 0])]
    for j in range(1, JOINTS):
        p = PARENTS[j]
        off = offsets[..., j, :].expand_as(world_p[p])
        world_p.append(world_p[p] + (world_r[p] @ off.unsqueeze(-1)).squeeze(-1))
        world_r.append(world_r[p] @ rot[..., j, :, :])
    return torch.stack(world_p, dim=-2), torch.stack(world_r, dim=-3)


def geodesic_deg(r_pred, r_true):
    """Geodesic angle in degrees between rotation matrices (no 90-degree cap)."""
    m = r_pred.transpose(-1, -2) @ r_true
    tr = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    return torch.rad2deg(torch.acos(((tr - 1) / 2).clamp(-1.0, 1.0)))
