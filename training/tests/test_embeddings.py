"""The motion embeddings training feeds the LSTM: the same as the runtime's, whether
precomputed for the frozen encoder or computed in the forward pass while tuning it."""
import unittest

import numpy as np
import torch

from sparsebody_train.data import WindowSampler
from sparsebody_train.inference import causal_windows, embedding_source_ticks
from sparsebody_train.models import DEFAULT_ARCH, SequenceModel, SparseEncoder
from sparsebody_train.train import TunedSequence, compute_embeddings, window_embeddings

ARCH = dict(DEFAULT_ARCH, d_model=8, heads=2, ff=16, encoder_layers=1, me_mapped=4,
            lstm_hidden=6, lstm_layers=1)


class Stream:
    """Clips laid end to end, with random features: what embeddings read of a Dataset."""

    def __init__(self, lengths, seed=0):
        self.clip_length = np.array(lengths, dtype=np.int64)
        self.clip_start = np.concatenate([[0], np.cumsum(self.clip_length)[:-1]])
        self.clip_split = np.zeros(len(lengths), dtype=np.int64)
        self.frame_clip = np.repeat(np.arange(len(lengths)), self.clip_length)
        rng = np.random.default_rng(seed)
        self.features = rng.standard_normal((self.clip_length.sum(), 54)).astype(np.float32)

    def split_clips(self, split):
        return np.nonzero(self.clip_split == (1 if split == "validation" else 0))[0]


def encoder(seed=0):
    torch.manual_seed(seed)
    return SparseEncoder(ARCH).eval()


class Embeddings(unittest.TestCase):
    def test_every_tick_gets_the_runtimes_embedding(self):
        data, enc = Stream([7, 130, 64]), encoder()
        for cadence in (1, 3, 5):
            all_rows = compute_embeddings(data, enc, cadence, "cpu")
            for c in range(3):
                s, n = data.clip_start[c], data.clip_length[c]
                ticks = embedding_source_ticks(n, cadence)
                with torch.no_grad():  # as inference.predict_sparsebody computes it
                    want = enc(torch.from_numpy(causal_windows(data.features[s:s + n], ticks, 60)))
                np.testing.assert_allclose(all_rows[s:s + n], want.numpy(), atol=1e-5)

    def test_training_windows_see_the_precomputed_embeddings(self):
        data, enc = Stream([12, 200, 95]), encoder(1)
        precomputed = compute_embeddings(data, enc, 3, "cpu")
        idx, clips, at_start, _ = WindowSampler(data, "train", 5).sequences(40, 90, 0.5, 15)
        self.assertTrue(at_start.any() and not at_start.all())
        with torch.no_grad():
            z = window_embeddings(enc, data, idx, data.clip_start[clips][:, None], 3, "cpu", chunk=7)
        np.testing.assert_allclose(z.numpy(), precomputed[idx], atol=1e-5)

    def test_tuning_trains_the_encoder_through_the_lstm(self):
        data = Stream([100])
        torch.manual_seed(2)
        model = TunedSequence(SequenceModel(ARCH, True), SparseEncoder(ARCH))
        idx, clips, _, _ = WindowSampler(data, "train", 6).sequences(4, 90)
        pred = model(torch.from_numpy(data.features[idx]), lambda enc: window_embeddings(
            enc, data, idx, data.clip_start[clips][:, None], 3, "cpu"))
        pred.square().mean().backward()
        self.assertGreater(model.encoder.encoder.input.weight.grad.abs().sum().item(), 0)
        self.assertEqual({k.split(".")[0] for k in model.state_dict()}, {"sequence", "encoder"})


if __name__ == "__main__":
    unittest.main()
