"""Tests of analysis/plot_likelihoods.py and analysis/plot_fusion.py on small files written here
in the documented layouts (docs/data-formats.md): PNGs appear, a foreign file is refused."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

ANALYSIS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "analysis")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def write_likelihood(group, diagonal):
    mean = np.full((5, 5), (1 - diagonal) / 4)
    np.fill_diagonal(mean, diagonal)
    group["mean"] = mean
    group["per_fold"] = np.stack([mean, mean])
    group["counts"] = np.ones((2, 5, 5), dtype=np.uint64)
    group.attrs["folds"] = np.int64(2)
    group.attrs["truth"] = "mode"


def write_vision_cache(path, source="surrogate"):
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-vision-cache"
        f.attrs["version"] = np.int64(1)
        f.attrs["source"] = source
        f.attrs["source_detail"] = "test"
        f.attrs["source_parameters"] = json.dumps({"like": "VGG-13"}) if source == "surrogate" else "{}"
        write_likelihood(f.create_group("likelihood"), 0.5)


def write_language_cache(path):
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-language-cache"
        f.attrs["version"] = np.int64(2)
        write_likelihood(f.create_group("likelihood"), 0.4)
        f.create_group("model").attrs["name"] = "SVM-rbf"


def write_fusion_table(path):
    modality = ["vision", "language"] + [f"VL-{m}" for m in range(1, 11)]
    rows = len(modality)
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-fusion-table"
        f.attrs["version"] = np.int64(1)
        f.attrs["repeats"] = np.int64(5)
        f.attrs["images"] = np.int64(101)
        f.attrs["vision_source"] = "surrogate"
        f.attrs["vision_label"] = "surrogate CNN like VGG-13"
        f.attrs["language_model"] = "SVM-rbf"
        f.create_dataset("modality", data=modality, dtype=h5py.string_dtype())
        f["words"] = np.array([0, 1] + list(range(1, 11)), dtype=np.int32)
        f["mean"] = np.linspace(0.4, 0.6, rows * 3).reshape(rows, 3)
        f["sd"] = np.full((rows, 3), 0.02)
        paper = np.full((rows, 3), np.nan)
        paper[:7] = [[0.475, 1.24, 0.792]] * 7
        f["paper"] = paper


def run_script(name, *arguments):
    return subprocess.run([sys.executable, os.path.join(ANALYSIS, name), *arguments], capture_output=True, text=True)


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.path = lambda name: os.path.join(self.directory.name, name)

    def tearDown(self):
        self.directory.cleanup()

    def assert_png(self, path):
        with open(path, "rb") as png:
            self.assertEqual(png.read(8), PNG_MAGIC)
        self.assertGreater(os.path.getsize(path), 20000)

    def test_likelihood_heatmaps(self):
        write_vision_cache(self.path("v.h5"))
        write_language_cache(self.path("l.h5"))
        result = run_script("plot_likelihoods.py", "--vision", self.path("v.h5"), "--language", self.path("l.h5"),
                            "--out", self.path("out/likelihoods.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("out/likelihoods.png"))

    def test_fusion_curves(self):
        write_fusion_table(self.path("t.h5"))
        result = run_script("plot_fusion.py", "--table", self.path("t.h5"), "--out", self.path("fusion.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("fusion.png"))

    def test_a_foreign_or_missing_file_is_one_line_and_status_2(self):
        write_language_cache(self.path("l.h5"))
        result = run_script("plot_likelihoods.py", "--vision", self.path("l.h5"), "--language", self.path("l.h5"),
                            "--out", self.path("x.png"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stderr.count("\n"), 1)
        self.assertIn("is 'hazsim-language-cache' version 2, expected 'hazsim-vision-cache' version 1", result.stderr)
        missing = run_script("plot_fusion.py", "--table", self.path("none.h5"), "--out", self.path("y.png"))
        self.assertEqual(missing.returncode, 2)
        self.assertIn("none.h5: no such file", missing.stderr)
        self.assertFalse(os.path.exists(self.path("x.png")) or os.path.exists(self.path("y.png")))


if __name__ == "__main__":
    unittest.main()
