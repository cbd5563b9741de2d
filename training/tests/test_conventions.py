import pathlib
import tempfile
import unittest

from sparsebody_train import conventions


class TestConventions(unittest.TestCase):
    def test_read_from_the_cpp_header(self):
        text = conventions.HEADER.read_text()
        self.assertIn(f"kWindowTicks = {conventions.WINDOW};", text)
        self.assertIn(f"kPoseValues = {conventions.POSE};", text)
        self.assertEqual(conventions.POSE, conventions.JOINTS * conventions.ROT6D)
        self.assertIsInstance(conventions.RATE_HZ, float)

    def test_a_header_without_a_value_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            bad = pathlib.Path(d) / "conventions.hpp"
            bad.write_text(conventions.HEADER.read_text().replace("kWindowTicks", "kWindow"))
            with self.assertRaisesRegex(RuntimeError, "kWindowTicks"):
                conventions._read(bad)

    def test_weight_files_record_the_projects_version(self):
        from sparsebody_train import export
        version = (conventions.HEADER.parents[1] / "VERSION").read_text().strip()
        self.assertEqual(conventions.VERSION, version)
        meta = export.metadata("lstm", {}, 30.0, "", "test")
        self.assertEqual(meta["sparsebody_version"], version)


if __name__ == "__main__":
    unittest.main()
