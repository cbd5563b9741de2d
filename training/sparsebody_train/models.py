"""The networks. Every size comes from an architecture dict that is saved into the
exported weights' metadata, so the C++ runtime builds exactly what was trained."""
import math

import torch
from torch import nn

from .conventions import FEATURES, POSE, WINDOW

MOTION = POSE + 3      # plus root translation relative to the window's first frame

DEFAULT_ARCH = {
    "window": WINDOW,
    "d_model": 64, "heads": 4, "ff": 128, "encoder_layers": 2,
    "dropout": 0.1,
    # The prior's own depth and width: only its latent (d_model) is shared with the sparse
    # encoder, and the prior never runs at run time, so it may be larger than the encoder.
    "prior_layers": 2, "prior_ff": 128,
    # 1: the prior decoder's queries are the positions plus the latent (0: the positions
    # alone, as MotionCLIP). With the latent as the only memory token, cross-attention
    # gives every query the same vector, so the latent reaches the first layer's
    # self-attention not at all; adding it to the queries lets every layer condition on it.
    "prior_query_latent": 1,
    "me_mapped": 64, "lstm_hidden": 128, "lstm_layers": 3, "lstm_dropout": 0.2,
    "me_cadence": 3,
    # At a stream's start the LSTM first runs this many ticks on a copy of the first tick
    # (the encoder's window is padded the same way), so it does not start cold.
    "lstm_warm_up": 15,
    "ap_window": 40, "ap_d_model": 256, "ap_heads": 8, "ap_ff": 512, "ap_layers": 3,
}


def built_from(arch, keys, **effective):
    """What a network records of the architecture it was built from: the values that decide
    what it computes (not the dropout rates, which only train it). train.py saves them in
    every checkpoint and checks them when one is loaded, since some (heads,
    prior_query_latent) change no weight's shape."""
    return {k: arch[k] for k in keys} | effective


class FeatureNorm(nn.Module):
    """Standardises the 54 features with training-set statistics (positions in metres,
    velocities in metres per tick and near-identity 6D differ by orders of magnitude).
    Export folds it into the first layer that reads the features, so the runtime never
    sees it (export.fold_feature_norm)."""

    def __init__(self):
        super().__init__()
        self.register_buffer("mean", torch.zeros(FEATURES))
        self.register_buffer("std", torch.ones(FEATURES))

    def set(self, mean, std):
        self.mean.copy_(torch.as_tensor(mean, dtype=torch.float32))
        self.std.copy_(torch.as_tensor(std, dtype=torch.float32))

    def forward(self, x):
        return (x - self.mean) / self.std


def sinusoidal(length, d):
    pos = torch.arange(length, dtype=torch.float32).unsqueeze(1)
    div = torch.exp(torch.arange(0, d, 2, dtype=torch.float32) * (-math.log(10000.0) / d))
    pe = torch.zeros(length, d)
    pe[:, 0::2] = torch.sin(pos * div)
    pe[:, 1::2] = torch.cos(pos * div)
    return pe


class WindowEncoder(nn.Module):
    """MotionCLIP-style encoder: per-frame Linear, a learnt query token in front,
    sinusoidal positions, post-norm transformer layers; the query's output is the latent."""

    def __init__(self, in_dim, arch, activation="gelu"):
        super().__init__()
        d = arch["d_model"]
        self.input = nn.Linear(in_dim, d)
        self.query = nn.Parameter(torch.randn(d) * 0.02)
        self.register_buffer("positions", sinusoidal(arch["window"] + 1, d), persistent=False)
        layer = nn.TransformerEncoderLayer(d, arch["heads"], arch["ff"], arch["dropout"],
                                           activation=activation, batch_first=True)
        self.layers = nn.ModuleList([_clone(layer) for _ in range(arch["encoder_layers"])])

    def forward(self, x):  # x [B, T, in_dim] -> [B, d]
        h = self.input(x)
        q = self.query.expand(h.shape[0], 1, -1)
        h = torch.cat([q, h], dim=1) + self.positions[: h.shape[1] + 1]
        for layer in self.layers:
            h = layer(h)
        return h[:, 0]


class MotionPrior(nn.Module):
    """Transformer autoencoder over 60-frame windows of full-body motion. There is no
    CLIP here: the latent is learnt from motion alone."""

    def __init__(self, arch):
        super().__init__()
        d = arch["d_model"]
        # Runs from before prior_layers/prior_ff existed had the encoder's sizes.
        layers = arch.get("prior_layers", arch["encoder_layers"])
        ff = arch.get("prior_ff", arch["ff"])
        self.query_latent = bool(arch.get("prior_query_latent", 0))
        self.built_from = built_from(arch, ("window", "d_model", "heads"), prior_layers=layers,
                                     prior_ff=ff, prior_query_latent=int(self.query_latent))
        self.encoder = WindowEncoder(MOTION, dict(arch, encoder_layers=layers, ff=ff))
        self.register_buffer("queries", sinusoidal(arch["window"], d), persistent=False)
        layer = nn.TransformerDecoderLayer(d, arch["heads"], ff, arch["dropout"],
                                           activation="gelu", batch_first=True)
        self.decoder = nn.TransformerDecoder(layer, layers)
        self.output = nn.Linear(d, MOTION)

    def decode(self, z):  # z [B, d] -> [B, 60, MOTION]
        q = self.queries.expand(z.shape[0], -1, -1)
        if self.query_latent:
            q = q + z.unsqueeze(1)
        return self.output(self.decoder(q, z.unsqueeze(1)))

    def forward(self, motion):
        z = self.encoder(motion)
        return self.decode(z), z


class SparseEncoder(nn.Module):
    """Maps a causal 60-frame window of the 54 features into the prior's latent space."""

    def __init__(self, arch):
        super().__init__()
        self.built_from = built_from(arch, ("window", "d_model", "heads", "ff", "encoder_layers"))
        self.feature_norm = FeatureNorm()
        self.encoder = WindowEncoder(FEATURES, arch)

    def forward(self, features):
        return self.encoder(self.feature_norm(features))

    def feature_input(self):
        """(weight, bias, feature columns) of the layer that reads the features."""
        return self.encoder.input.weight, self.encoder.input.bias, slice(0, FEATURES)


class SequenceModel(nn.Module):
    """Linear(latent -> 64) motion embedding concatenated with X_t, a 3 x 128 LSTM, and a
    linear head to 22 x 6D. Without the embedding it is baseline (b)."""

    def __init__(self, arch, use_embedding=True):
        super().__init__()
        self.use_embedding = use_embedding
        self.built_from = built_from(arch, ("lstm_hidden", "lstm_layers") +
                                     (("d_model", "me_mapped") if use_embedding else ()))
        extra = arch["me_mapped"] if use_embedding else 0
        self.feature_norm = FeatureNorm()
        if use_embedding:
            self.me_mapper = nn.Linear(arch["d_model"], arch["me_mapped"])
        self.lstm = nn.LSTM(FEATURES + extra, arch["lstm_hidden"], arch["lstm_layers"],
                            dropout=arch["lstm_dropout"], batch_first=True)
        self.head = nn.Linear(arch["lstm_hidden"], POSE)

    def forward(self, features, embedding=None, state=None):
        x = self.feature_norm(features)
        if self.use_embedding:
            x = torch.cat([self.me_mapper(embedding), x], dim=-1)
        h, state = self.lstm(x, state)
        return self.head(h), state

    def feature_input(self):
        extra = self.lstm.input_size - FEATURES
        return self.lstm.weight_ih_l0, self.lstm.bias_ih_l0, slice(extra, extra + FEATURES)

    def start_from_baseline(self, baseline):
        """Takes every weight of a trained baseline (b), which reads X_t alone; the LSTM's
        input weights for the embedding start at zero, so this model starts out computing
        exactly what the baseline does and learns what the embedding adds."""
        with torch.no_grad():
            state = dict(baseline.state_dict())
            old = state["lstm.weight_ih_l0"]
            extra = self.lstm.input_size - FEATURES
            state["lstm.weight_ih_l0"] = torch.cat([old.new_zeros(old.shape[0], extra), old], dim=1)
            state.update({k: v for k, v in self.state_dict().items() if k.startswith("me_mapper.")})
            self.load_state_dict(state)
        return self


class AvatarPoser(nn.Module):
    """Baseline (a), AvatarPoser-style: 40-frame window, Linear embedding, 3 post-norm
    layers of 8 heads at width 256 (feed-forward 512 to fit these CPUs; the original uses
    PyTorch's default 2048), last token -> global orientation and 21 local rotations."""

    def __init__(self, arch):
        super().__init__()
        d = arch["ap_d_model"]
        self.built_from = built_from(arch, ("ap_d_model", "ap_heads", "ap_ff", "ap_layers"))
        self.feature_norm = FeatureNorm()
        self.input = nn.Linear(FEATURES, d)
        layer = nn.TransformerEncoderLayer(d, arch["ap_heads"], arch["ap_ff"], arch["dropout"],
                                           activation="relu", batch_first=True)
        self.layers = nn.ModuleList([_clone(layer) for _ in range(arch["ap_layers"])])
        self.global_head = nn.Sequential(nn.Linear(d, d), nn.ReLU(), nn.Linear(d, 6))
        self.local_head = nn.Sequential(nn.Linear(d, d), nn.ReLU(), nn.Linear(d, POSE - 6))

    def forward(self, window):  # [B, 40, 54] -> [B, 132]
        h = self.input(self.feature_norm(window))
        for layer in self.layers:
            h = layer(h)
        last = h[:, -1]
        return torch.cat([self.global_head(last), self.local_head(last)], dim=-1)

    def feature_input(self):
        return self.input.weight, self.input.bias, slice(0, FEATURES)


def _clone(layer):
    import copy
    return copy.deepcopy(layer)
