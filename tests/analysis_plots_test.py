"""Tests of analysis/plot_likelihoods.py, plot_fusion.py and plot_reliability.py on small files written here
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


def write_reliability(path, tempered=True, source="surrogate"):
    """A reliability file with no-sensor, vision, L-1, VL-1, VL-3 (and VLt-1, VLt-3): 4 τ + pooled each."""
    modalities = [("no-sensor", 0, 1.0), ("vision", 0, 1.0), ("L-1", 1, 1.0), ("VL-1", 1, 1.0), ("VL-3", 3, 1.0)]
    if tempered:
        modalities += [("VLt-1", 1, 0.9), ("VLt-3", 3, 0.6)]
    names, words, alpha, tau = [], [], [], []
    for name, k, a in modalities:
        for t in [1, 2, 3, 4, 0]:
            names.append(name)
            words.append(k)
            alpha.append(a)
            tau.append(t)
    rows, bins = len(names), 10
    generator = np.random.default_rng(3)
    counts = generator.integers(0, 50, size=(rows, bins))
    estimate = (np.arange(bins) + 0.5) / bins + np.zeros((rows, bins))
    outcome = np.clip(estimate + generator.normal(0, 0.1, size=(rows, bins)), 0, 1)
    estimate[counts == 0] = np.nan
    outcome[counts == 0] = np.nan
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-reliability"
        f.attrs["version"] = np.int64(1)
        for name, value in (("images", 101), ("draws", 20), ("bins", bins), ("seed", 1)):
            f.attrs[name] = np.int64(value)
        f.attrs["vision_source"] = source
        f.attrs["vision_label"] = "surrogate CNN like VGG-13" if source == "surrogate" else "imported CNN outputs"
        f.attrs["language_model"] = "SVM-rbf"
        f.attrs["prior_name"] = "uniform"
        f.attrs["tempering_file"] = "/x/fusion_tempering.h5" if tempered else ""
        f.create_dataset("modality", data=names, dtype=h5py.string_dtype())
        f["words"] = np.array(words, dtype=np.int32)
        f["alpha"] = np.array(alpha)
        f["tau"] = np.array(tau, dtype=np.int32)
        f["n"] = counts.sum(axis=1).astype(np.int64)
        f["brier"] = np.full(rows, 0.2)
        f["ece"] = np.full(rows, 0.05)
        f["bin_edges"] = np.linspace(0, 1, bins + 1)
        f["bin_count"] = counts.astype(np.int64)
        f["bin_mean_estimate"] = estimate
        f["bin_mean_outcome"] = outcome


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

    def test_reliability_diagram(self):
        for tempered in (True, False):
            write_reliability(self.path("r.h5"), tempered=tempered)
            result = run_script("plot_reliability.py", "--reliability", self.path("r.h5"), "--out",
                                self.path(f"out/reliability-{tempered}.png"))
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assert_png(self.path(f"out/reliability-{tempered}.png"))
        foreign = run_script("plot_reliability.py", "--reliability", self.path("none.h5"), "--out", self.path("z.png"))
        self.assertEqual(foreign.returncode, 2)
        write_fusion_table(self.path("t.h5"))
        wrong = run_script("plot_reliability.py", "--reliability", self.path("t.h5"), "--out", self.path("z.png"))
        self.assertEqual(wrong.returncode, 2)
        self.assertIn("expected 'hazsim-reliability' version 1", wrong.stderr)
        self.assertFalse(os.path.exists(self.path("z.png")))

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
