"""Model construction that training relies on: sparsebody starting from baseline (b), a
prior larger than the sparse encoder sharing only its latent, and the prior decoder's
queries conditioned on the latent."""
import unittest

import torch

from sparsebody_train.models import DEFAULT_ARCH, MotionPrior, SequenceModel, SparseEncoder

ARCH = dict(DEFAULT_ARCH, d_model=8, heads=2, ff=16, encoder_layers=1, me_mapped=4,
            lstm_hidden=6, lstm_layers=2, prior_layers=3, prior_ff=24)


class StartFromBaseline(unittest.TestCase):
    def setUp(self):
        torch.manual_seed(0)
        self.baseline = SequenceModel(ARCH, use_embedding=False).eval()
        self.baseline.feature_norm.set(torch.randn(54), torch.rand(54) + 0.5)
        self.model = SequenceModel(ARCH, use_embedding=True).eval().start_from_baseline(self.baseline)

    def test_computes_what_the_baseline_does_whatever_the_embedding(self):
        x = torch.randn(3, 20, 54)
        want = self.baseline(x)[0]
        for scale in (0.0, 1.0, 100.0):
            got = self.model(x, scale * torch.randn(3, 20, ARCH["d_model"]))[0]
            # the same sums but for zero terms, in a wider matrix product
            torch.testing.assert_close(got, want, rtol=0, atol=1e-6, msg=f"embedding scale {scale}")

    def test_the_embedding_path_can_learn(self):
        x, e = torch.randn(2, 10, 54), torch.randn(2, 10, ARCH["d_model"])
        self.model.train()
        self.model(x, e)[0].square().sum().backward()
        w = self.model.lstm.weight_ih_l0.grad[:, :ARCH["me_mapped"]]
        self.assertGreater(w.abs().sum().item(), 0.0)
        self.assertFalse(torch.equal(self.model.me_mapper.weight, torch.zeros_like(self.model.me_mapper.weight)))


class PriorSize(unittest.TestCase):
    def test_prior_has_its_own_depth_and_width_and_the_encoders_latent(self):
        prior = MotionPrior(ARCH)
        self.assertEqual(len(prior.encoder.layers), 3)
        self.assertEqual(len(prior.decoder.layers), 3)
        self.assertEqual(prior.encoder.layers[0].linear1.out_features, 24)
        sparse = SparseEncoder(ARCH)
        self.assertEqual(len(sparse.encoder.layers), 1)
        z = sparse(torch.randn(2, 60, 54))
        self.assertEqual(prior.decode(z).shape, (2, 60, 135))


class PriorQueryLatent(unittest.TestCase):
    def decoded(self, query_latent, z):
        torch.manual_seed(1)
        prior = MotionPrior(dict(ARCH, prior_layers=1, prior_query_latent=query_latent)).eval()
        # Cross-attention is the plain decoder's only way to read the latent: close it.
        cross = prior.decoder.layers[0].multihead_attn.out_proj
        with torch.no_grad():
            cross.weight.zero_()
            cross.bias.zero_()
        return prior.decode(z)

    def test_the_latent_reaches_the_queries_only_when_asked(self):
        z = torch.randn(2, ARCH["d_model"])
        z[1] *= 3.0
        plain = self.decoded(0, z)
        torch.testing.assert_close(plain[0], plain[1], rtol=0, atol=1e-6)
        conditioned = self.decoded(1, z)
        self.assertGreater((conditioned[0] - conditioned[1]).abs().max().item(), 1e-2)


if __name__ == "__main__":
    unittest.main()
