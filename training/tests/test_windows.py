"""Training-window sampling: which ticks the sequence models train and are scored on."""
import unittest

import numpy as np

from sparsebody_train.data import WindowSampler, validation_sampler
from sparsebody_train.train import BURN_IN, stream_start_fraction


class Clips:
    """The part of a Dataset that sampling reads: clips laid end to end, all training."""

    def __init__(self, lengths):
        self.clip_length = np.array(lengths, dtype=np.int64)
        self.clip_start = np.concatenate([[0], np.cumsum(self.clip_length)[:-1]])
        self.clip_split = np.zeros(len(lengths), dtype=np.int64)

    def split_clips(self, split):
        return np.nonzero(self.clip_split == (1 if split == "validation" else 0))[0]


class SequenceWindows(unittest.TestCase):
    def test_stream_start_windows_cover_short_clips_and_mark_their_end(self):
        data = Clips([12, 200])
        idx, clips, at_start, valid = WindowSampler(data, "train", 1).sequences(400, 90, 1.0, 5)
        self.assertTrue(at_start.all())
        short = clips == 0
        self.assertTrue(short.any())
        for row, ok in zip(idx[short], valid[short]):
            np.testing.assert_array_equal(row[:6], 0)            # warm-up repeats the first tick
            np.testing.assert_array_equal(row[5:17], np.arange(12))
            np.testing.assert_array_equal(row[17:], 11)           # past the end: last tick ...
            np.testing.assert_array_equal(ok, np.arange(90) < 17)  # ... and not valid

    def test_clips_shorter_than_a_window_train_from_their_start_alone(self):
        sampler = WindowSampler(Clips([10, 40]), "train", 4)
        _, clips, _, valid = sampler.sequences(64, 90, 1.0, 15)
        self.assertEqual(set(clips), {0, 1})
        self.assertEqual(valid.sum(axis=1).max(), 55)
        with self.assertRaisesRegex(ValueError, "no clip is 90 ticks long"):
            sampler.sequences(64, 90, 0.5, 15)

    def test_stream_starts_are_drawn_per_clip_not_per_tick(self):
        data = Clips([10, 990])
        _, clips, _, _ = WindowSampler(data, "train", 2).sequences(4000, 90, 1.0, 0)
        self.assertGreater((clips == 0).mean(), 0.4)

    def test_mid_stream_windows_lie_inside_long_enough_clips(self):
        data = Clips([30, 100, 300])
        idx, clips, at_start, valid = WindowSampler(data, "train", 3).sequences(500, 90, 0.0, 15)
        self.assertFalse(at_start.any())
        self.assertTrue(valid.all())
        self.assertNotIn(0, clips)
        start, end = data.clip_start[clips], data.clip_start[clips] + data.clip_length[clips]
        self.assertTrue(((idx >= start[:, None]) & (idx < end[:, None])).all())
        np.testing.assert_array_equal(np.diff(idx, axis=1), 1)


class StreamStartShare(unittest.TestCase):
    def test_scored_ticks_match_the_data(self):
        data = Clips([20, 50, 75, 120, 300, 466])
        length, lead = 90, 15
        p = stream_start_fraction(data, data.split_clips("train"), length, lead)
        n = data.clip_length
        near_start = np.minimum(n, length - lead)
        from_starts = p * near_start.mean()
        from_mid = (1 - p) * (length - BURN_IN)
        self.assertAlmostEqual(from_starts / (from_starts + from_mid), near_start.sum() / n.sum())

    def test_only_short_clips_train_from_their_start(self):
        data = Clips([10, 40, 60])
        self.assertAlmostEqual(stream_start_fraction(data, data.split_clips("train"), 90, 15), 1.0)



class ValidationDraws(unittest.TestCase):
    def test_the_same_whatever_drew_before(self):
        data = Clips([100, 150, 120])
        data.clip_split[1:] = 1
        first, split = validation_sampler(data)
        self.assertEqual(split, "validation")
        first.causal_windows(64)  # another stage's draws, as in a run of several stages
        again = validation_sampler(data)[0].sequences(16, 90, 0.5, 15)
        fresh = validation_sampler(data)[0].sequences(16, 90, 0.5, 15)
        for a, b in zip(again, fresh):
            np.testing.assert_array_equal(a, b)
        self.assertTrue(set(again[1]) <= {1, 2})

    def test_training_takes_when_there_is_no_validation_take(self):
        self.assertEqual(validation_sampler(Clips([100]))[1], "train")


if __name__ == "__main__":
    unittest.main()
