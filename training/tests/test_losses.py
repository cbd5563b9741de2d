"""The sparse encoder's reconstruction loss can favour a causal window's latest ticks."""
import unittest

import torch

from sparsebody_train.losses import motion_losses
from sparsebody_train.train import recent_tick_weights


class RecentTickWeights(unittest.TestCase):
    def test_mean_one_and_rising_to_the_last_tick(self):
        w = recent_tick_weights(60, 3.0, "cpu")
        self.assertAlmostEqual(w.mean().item(), 1.0, places=5)
        self.assertTrue(bool((w[1:] > w[:-1]).all()))
        self.assertAlmostEqual((w[-1] / w[-4]).item(), torch.e, places=4)

    def test_zero_means_every_tick_alike(self):
        self.assertIsNone(recent_tick_weights(60, 0, "cpu"))

    def test_weights_choose_the_ticks_the_loss_sees(self):
        torch.manual_seed(0)
        true, skeleton = torch.randn(2, 60, 135), torch.rand(2, 22, 3)
        pred = true.clone()
        pred[:, :30] += torch.randn(2, 30, 135)  # wrong only in the window's first half
        uniform = motion_losses(pred, true, skeleton)[0]
        self.assertAlmostEqual(motion_losses(pred, true, skeleton, torch.ones(60))[0].item(),
                               uniform.item(), places=5)
        recent = motion_losses(pred, true, skeleton, recent_tick_weights(60, 2.0, "cpu"))[0]
        self.assertLess(recent.item(), 1e-3 * uniform.item())


if __name__ == "__main__":
    unittest.main()
