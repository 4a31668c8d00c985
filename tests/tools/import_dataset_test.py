"""Tests of tools/import_dataset.py: the restricted unpickler and the conversion (stdlib only)."""

import json
import os
import pickle
import struct
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
import import_dataset  # noqa: E402

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "import_dataset.py")


def numpy_scalar_opcodes(code, raw):
    """The opcodes numpy itself emits for a scalar: scalar(dtype(code, False, True) + state, raw)."""
    state = b"(K\x03X\x01\x00\x00\x00<NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xffK\x00tb"
    code_bytes = code.encode()
    return (b"cnumpy.core.multiarray\nscalar\ncnumpy\ndtype\nX" + struct.pack("<I", len(code_bytes)) + code_bytes
            + b"K\x00K\x01\x87R" + state + b"C" + bytes([len(raw)]) + raw + b"\x86R")


class RestrictedUnpicklerTest(unittest.TestCase):
    def test_decodes_numpy_float64_and_int64_scalars(self):
        data = (b"\x80\x03]("
                + numpy_scalar_opcodes("f8", struct.pack("<d", 0.786245363513509))
                + numpy_scalar_opcodes("i8", struct.pack("<q", 3)) + b"e.")
        self.assertEqual(import_dataset.load_pickle(data), [0.786245363513509, 3])

    def test_refuses_every_other_global(self):
        class Evil:
            def __reduce__(self):
                return (os.system, ("echo pwned",))
        with self.assertRaisesRegex(import_dataset.BadInput, "refusing to load global '(posix|os).system'"):
            import_dataset.load_pickle(pickle.dumps(Evil()))
        with self.assertRaisesRegex(import_dataset.BadInput, "refusing to load global 'builtins.eval'"):
            import_dataset.load_pickle(b"cbuiltins\neval\n(X\x01\x00\x00\x001tR.")

    def test_truncated_pickle(self):
        data = pickle.dumps({"a": list(range(100))})
        with self.assertRaisesRegex(import_dataset.BadInput, "truncated or corrupt"):
            import_dataset.load_pickle(data[: len(data) // 2])

    def test_unsupported_numpy_type(self):
        with self.assertRaisesRegex(import_dataset.BadInput, "unsupported type 'c16'"):
            import_dataset.load_pickle(b"\x80\x03" + numpy_scalar_opcodes("c16", b"\x00" * 16) + b".")


class ConvertTest(unittest.TestCase):
    def test_converts_one_image(self):
        document = import_dataset.convert({"M": {"S": {"7": {
            "Danger Level": [0, 1, 2, 12, 0], "Keywords": ["fire"], "img_path": "test/M/S/img7.png",
            "mode": 4, "entropy": 0.5, "median": 4.0, "Language": [("fire", 5)], "category": "test"}}}}, "h")
        self.assertEqual(document["format"], "hazsim-dataset-json")
        image = document["images"][0]
        self.assertEqual((image["movie"], image["scene"], image["key"], image["mode"]), ("M", "S", "7", 4))
        self.assertEqual(image["language"], [["fire", 5]])

    def test_names_the_image_with_a_bad_field(self):
        with self.assertRaisesRegex(import_dataset.BadInput, "M/S/7: 'Danger Level' must hold 5 vote counts"):
            import_dataset.convert({"M": {"S": {"7": {
                "Danger Level": [1, 2], "Keywords": [], "img_path": "x", "mode": 1, "entropy": 0.0,
                "median": 1.0, "Language": [], "category": "train"}}}}, "h")
        with self.assertRaisesRegex(import_dataset.BadInput, "M/S/7: missing field 'category'"):
            import_dataset.convert({"M": {"S": {"7": {
                "Danger Level": [1, 2, 3, 4, 5], "Keywords": [], "img_path": "x", "mode": 1,
                "entropy": 0.0, "median": 1.0, "Language": []}}}}, "h")


class CommandLineTest(unittest.TestCase):
    def run_script(self, data):
        with tempfile.TemporaryDirectory() as directory:
            path = os.path.join(directory, "in.p")
            with open(path, "wb") as stream:
                stream.write(data)
            return subprocess.run([sys.executable, SCRIPT, path], capture_output=True, text=True)

    def test_malicious_pickle_exits_2_with_one_line(self):
        with tempfile.TemporaryDirectory() as directory:
            marker = os.path.join(directory, "ran")

            class Evil:
                def __reduce__(self):
                    return (os.system, (f"touch {marker}",))
            result = self.run_script(pickle.dumps(Evil()))
            self.assertEqual(result.returncode, 2)
            self.assertEqual(result.stdout, "")
            self.assertEqual(len(result.stderr.strip().splitlines()), 1)
            self.assertIn("refusing to load global", result.stderr)
            self.assertFalse(os.path.exists(marker))

    def test_empty_file(self):
        result = self.run_script(b"")
        self.assertEqual(result.returncode, 2)
        self.assertIn("empty file", result.stderr)

    def test_well_formed_pickle_becomes_json(self):
        result = self.run_script(pickle.dumps({"M": {"S": {"1": {
            "Danger Level": [15, 0, 0, 0, 0], "Keywords": ["calm"], "img_path": "train/M/S/img1.png",
            "mode": 1, "entropy": 0.0, "median": 1.0, "Language": [("calm", 1)], "category": "train"}}}}))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(json.loads(result.stdout)["images"][0]["votes"], [15, 0, 0, 0, 0])


if __name__ == "__main__":
    unittest.main()
