"""Checkpoints record the architecture their networks were built from, and loading one
into a network built otherwise stops with a clear message even where no weight's shape
differs."""
import contextlib
import io
import json
import os
import shutil
import tempfile
import unittest

import torch

from sparsebody_train.models import (DEFAULT_ARCH, AvatarPoser, MotionPrior, SequenceModel,
                                     SparseEncoder)
from sparsebody_train.checkpoints import architecture_of
from sparsebody_train.export import export_trained
from sparsebody_train.train import TunedSequence, load_checkpoint

ARCH = dict(DEFAULT_ARCH, d_model=8, heads=2, ff=16, encoder_layers=1, me_mapped=4,
            lstm_hidden=6, lstm_layers=2, prior_layers=1, prior_ff=12, ap_d_model=8,
            ap_heads=2, ap_ff=16, ap_layers=1)
TRAINING_ONLY = ("dropout", "lstm_dropout")


def networks():  # name, constructor, an input
    return (("prior", MotionPrior, lambda: (torch.randn(2, 60, 135),)),
            ("encoder", SparseEncoder, lambda: (torch.randn(2, 60, 54),)),
            ("lstm", lambda a: SequenceModel(a, use_embedding=False), lambda: (torch.randn(2, 5, 54),)),
            ("sparsebody", SequenceModel,
             lambda: (torch.randn(2, 5, 54), torch.randn(2, 5, ARCH["d_model"]))),
            ("avatarposer", AvatarPoser, lambda: (torch.randn(2, 40, 54),)))


def output(make, arch, inputs):
    torch.manual_seed(3)
    model = make(arch).eval()
    with torch.no_grad():
        out = model(*inputs)
    return model, out[0] if isinstance(out, tuple) else out


class BuiltFrom(unittest.TestCase):
    def test_every_key_a_network_does_not_record_changes_nothing_it_computes(self):
        for name, make, make_inputs in networks():
            torch.manual_seed(1)
            inputs = make_inputs()
            model, want = output(make, ARCH, inputs)
            recorded = set(model.built_from)
            self.assertTrue(recorded, name)
            for key in set(ARCH) - recorded - set(TRAINING_ONLY):
                value = 1 - ARCH[key] if ARCH[key] in (0, 1) else ARCH[key] + 1  # flags flip
                other, got = output(make, dict(ARCH, **{key: value}), inputs)
                self.assertEqual({k: v.shape for k, v in other.state_dict().items()},
                                 {k: v.shape for k, v in model.state_dict().items()}, (name, key))
                torch.testing.assert_close(got, want, rtol=0, atol=0, msg=f"{name}: {key}")

    def test_a_tune_stage_records_its_sequence_model_and_encoder(self):
        tuned = TunedSequence(SequenceModel(ARCH), SparseEncoder(ARCH))
        arch = architecture_of(tuned)
        self.assertEqual(arch["encoder_layers"], ARCH["encoder_layers"])
        self.assertEqual(arch["lstm_hidden"], ARCH["lstm_hidden"])


class LoadCheckpoint(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.dir)

    def save(self, name, model, record=True):
        ck = {"model": model.state_dict()}
        if record:
            ck["architecture"] = architecture_of(model)
        torch.save(ck, os.path.join(self.dir, f"{name}.ckpt"))

    def test_a_prior_with_other_decoder_queries_stops_the_run(self):
        self.save("prior", MotionPrior(dict(ARCH, prior_query_latent=0)))
        with self.assertRaises(SystemExit) as stop:
            load_checkpoint(self.dir, "prior", MotionPrior(dict(ARCH, prior_query_latent=1)))
        message = str(stop.exception.code)
        self.assertIn("prior.ckpt was trained with prior_query_latent=0", message)
        self.assertIn("--arch prior_query_latent=0", message)

    def test_the_same_architecture_loads(self):
        prior = MotionPrior(ARCH)
        self.save("prior", prior)
        loaded = load_checkpoint(self.dir, "prior", MotionPrior(ARCH))
        torch.testing.assert_close(loaded.state_dict(), prior.state_dict(), rtol=0, atol=0)

    def test_keys_a_network_does_not_read_may_differ(self):
        # the wider-latent ablation tunes from a first phase trained with d_model 64
        self.save("lstm", SequenceModel(ARCH, use_embedding=False))
        load_checkpoint(self.dir, "lstm", SequenceModel(dict(ARCH, d_model=16, lstm_warm_up=0),
                                                        use_embedding=False))

    def test_an_older_checkpoint_loads_with_a_warning(self):
        self.save("encoder", SparseEncoder(ARCH), record=False)
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            load_checkpoint(self.dir, "encoder", SparseEncoder(ARCH))
        self.assertIn("does not record its architecture", err.getvalue())

    def test_export_stops_where_architecture_json_differs_from_a_checkpoint(self):
        # ap_heads changes no shape: the weight file would carry the wrong head count
        self.save("avatarposer", AvatarPoser(ARCH))
        with open(os.path.join(self.dir, "architecture.json"), "w") as f:
            json.dump({"architecture": dict(ARCH, ap_heads=4), "rate_hz": 30.0}, f)
        with self.assertRaises(SystemExit) as stop:
            export_trained(self.dir, os.path.join(self.dir, "weights"))
        self.assertIn("avatarposer.ckpt was trained with ap_heads=2", str(stop.exception.code))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "weights", "avatarposer.safetensors")))


if __name__ == "__main__":
    unittest.main()
