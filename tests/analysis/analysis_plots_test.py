"""Tests of the analysis scripts on small files written here in the documented layouts
(docs/data-formats.md): the likelihood heatmaps, the fusion curves, the success-rate figure
(synthetic results.h5 cells) and the mission map (a synthetic `hazsim run --json` trace) and the reliability diagram. Each test
checks the numbers the Figure draws against the numbers in the file, so that a script plotting
zeros, the wrong column or a transposed matrix fails; PNGs appear; a foreign file is refused."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import (ANALYSIS, analysis_module, axes_by_gid, check_map_figure,  # noqa: E402
                         errorbar_data, legend_texts)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def column_stochastic(seed):
    """A 5 × 5 likelihood with no symmetry, so that a transposed heatmap shows."""
    columns = np.random.default_rng(seed).dirichlet(np.ones(5), size=5)
    return columns.T  # rows: estimate i, columns: true level d


def write_likelihood(group, mean):
    group["mean"] = mean
    group["per_fold"] = np.stack([mean, mean])
    group["counts"] = np.ones((2, 5, 5), dtype=np.uint64)
    group.attrs["folds"] = np.int64(2)
    group.attrs["truth"] = "mode"


def write_vision_cache(path, mean, source="surrogate"):
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-vision-cache"
        f.attrs["version"] = np.int64(1)
        f.attrs["source"] = source
        f.attrs["source_detail"] = "test"
        f.attrs["source_parameters"] = json.dumps({"like": "VGG-13"}) if source == "surrogate" else "{}"
        write_likelihood(f.create_group("likelihood"), mean)


def write_language_cache(path, mean):
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-language-cache"
        f.attrs["version"] = np.int64(2)
        write_likelihood(f.create_group("likelihood"), mean)
        f.create_group("model").attrs["name"] = "SVM-rbf"


FUSION_MODALITIES = ["vision", "language"] + [f"VL-{m}" for m in range(1, 11)]


def write_fusion_table(path):
    rows = len(FUSION_MODALITIES)
    rng = np.random.default_rng(3)
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-fusion-table"
        f.attrs["version"] = np.int64(2)
        f.attrs["repeats"] = np.int64(5)
        f.attrs["images"] = np.int64(101)
        f.attrs["vision_source"] = "surrogate"
        f.attrs["vision_label"] = "surrogate CNN like VGG-13"
        f.attrs["language_model"] = "SVM-rbf"
        f.create_dataset("modality", data=FUSION_MODALITIES, dtype=h5py.string_dtype())
        f["words"] = np.array([0, 1] + list(range(1, 11)), dtype=np.int32)
        f["mean"] = rng.uniform(0.3, 0.9, (rows, 3))
        f["sd"] = rng.uniform(0.01, 0.05, (rows, 3))
        paper = np.full((rows, 3), np.nan)
        paper[:7] = rng.uniform(0.4, 0.8, (7, 3))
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
        f.attrs["version"] = np.int64(2)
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


def cells_of(planners, taus):
    """(planner, modality, τ) per cell in the sweep's order: planner, modality, then τ."""
    return [(planner, modality, tau) for planner, modalities in planners for modality in modalities for tau in taus]


def write_results(path, planners, taus=(1, 2, 3), surrogate=True, baseline="shortest-path", runs=250, seed=5):
    """A results.h5 with only what plot_success_rate.py reads: per-cell rates with asymmetric
    intervals and paired differences, all different, so that each drawn number has one source."""
    cells = cells_of(planners, taus)
    rng = np.random.default_rng(seed)
    count = len(cells)
    rate = rng.uniform(0.1, 0.8, count)
    low = rate - rng.uniform(0.01, 0.05, count)
    high = rate + rng.uniform(0.06, 0.12, count)  # never centred: a marker at the centre would fail
    base = np.full(count, -1, dtype=np.int64)
    for c, (planner, _, tau) in enumerate(cells):
        if baseline and planner != baseline:
            base[c] = next(i for i, cell in enumerate(cells) if cell[0] == baseline and cell[2] == tau)
    difference = np.where(base >= 0, rng.uniform(-0.1, 0.3, count), 0.0)
    difference_low = np.where(base >= 0, difference - rng.uniform(0.01, 0.04, count), 0.0)
    difference_high = np.where(base >= 0, difference + rng.uniform(0.05, 0.09, count), 0.0)
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "hazsim-results"
        f.attrs["version"] = np.int64(2)
        f.attrs["scenario_name"] = "synthetic-escape"
        f.attrs["runs"] = np.int64(runs)
        f.attrs["vision_is_surrogate"] = np.int64(1 if surrogate else 0)
        group = f.create_group("cells")
        group.create_dataset("planner", data=[c[0] for c in cells], dtype=h5py.string_dtype())
        group.create_dataset("modality", data=[c[1] for c in cells], dtype=h5py.string_dtype())
        group["tau"] = np.array([c[2] for c in cells], dtype=np.int32)
        for name, values in (("rate", rate), ("ci_low", low), ("ci_high", high), ("difference", difference),
                             ("difference_ci_low", difference_low), ("difference_ci_high", difference_high)):
            group[name] = values
        group["baseline"] = base
    return {"cells": cells, "rate": rate, "low": low, "high": high, "baseline": base, "difference": difference,
            "difference_low": difference_low, "difference_high": difference_high}


FOUR_CURVES = [("risk-aware", ["no-sensor", "vision", "VL-3"]), ("shortest-path", ["no-sensor"])]
TEN_CURVES = [("risk-aware", ["no-sensor", "vision", "L-1", "VL-1", "VL-2", "VL-3", "VL-5", "VL-10", "oracle"]),
              ("shortest-path", ["no-sensor"])]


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


class LikelihoodPlot(PlotTest):
    def test_the_heatmaps_draw_the_cached_matrices_unchanged(self):
        vision, language = column_stochastic(1), column_stochastic(2)
        write_vision_cache(self.path("v.h5"), vision)
        write_language_cache(self.path("l.h5"), language)
        plot = analysis_module("plot_likelihoods")
        figure = plot.draw_likelihoods(plot.likelihood_figure_data(self.path("v.h5"), self.path("l.h5")))
        heatmaps = [axis for axis in figure.axes if axis.images]
        self.assertEqual(len(heatmaps), 2)
        top = max(vision.max(), language.max())
        for axis, matrix in zip(heatmaps, (vision, language)):
            image = axis.images[0]
            np.testing.assert_array_equal(image.get_array(), matrix)  # row i = estimate, column d = truth
            self.assertEqual(image.get_clim(), (0, top))  # one colour scale for both
            self.assertIn("estimate", axis.get_ylabel())
            self.assertIn("true danger", axis.get_xlabel())
            printed = {(round(t.get_position()[1]), round(t.get_position()[0])): t.get_text() for t in axis.texts}
            self.assertEqual(printed, {(i, d): f"{matrix[i, d]:.2f}" for i in range(5) for d in range(5)})
        self.assertIn("SURROGATE CNN like VGG-13", heatmaps[0].get_title())
        self.assertIn("SVM-rbf", heatmaps[1].get_title())

    def test_the_png_is_written(self):
        write_vision_cache(self.path("v.h5"), column_stochastic(1))
        write_language_cache(self.path("l.h5"), column_stochastic(2))
        result = run_script("plot_likelihoods.py", "--vision", self.path("v.h5"), "--language", self.path("l.h5"),
                            "--out", self.path("out/likelihoods.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("out/likelihoods.png"))


class FusionPlot(PlotTest):
    def test_the_curves_bands_and_marks_are_the_table_s_numbers(self):
        write_fusion_table(self.path("t.h5"))
        with h5py.File(self.path("t.h5"), "r") as f:
            mean, sd, paper = f["mean"][...], f["sd"][...], f["paper"][...]
        plot = analysis_module("plot_fusion")
        figure = plot.draw_fusion(plot.fusion_figure_data(plot.read_table(self.path("t.h5"))))
        curve = [0] + list(range(2, 12))  # vision, then VL-1 … VL-10
        words = np.arange(11)
        language = 1
        for axis, (_, column, scale) in zip(figure.axes, plot.PANELS):
            lines = {line.get_label(): line for line in axis.get_lines()}
            measured = lines["vision + m words (measured, ±1 sd)"]
            np.testing.assert_array_equal(measured.get_xdata(), words)
            np.testing.assert_allclose(measured.get_ydata(), mean[curve, column] * scale, rtol=1e-12)
            band = axis.collections[0].get_paths()[0].vertices
            for m in words:
                at = band[np.isclose(band[:, 0], m)][:, 1]
                self.assertAlmostEqual(at.min(), (mean[curve[m], column] - sd[curve[m], column]) * scale, places=9)
                self.assertAlmostEqual(at.max(), (mean[curve[m], column] + sd[curve[m], column]) * scale, places=9)
            level = lines["language only, 1 word (±1 sd)"]
            np.testing.assert_allclose(level.get_ydata(), [mean[language, column] * scale] * 2, rtol=1e-12)
            span = axis.patches[0].get_xy()[:, 1]
            self.assertAlmostEqual(span.min(), (mean[language, column] - sd[language, column]) * scale, places=9)
            self.assertAlmostEqual(span.max(), (mean[language, column] + sd[language, column]) * scale, places=9)
            marks = lines["paper, Table III"]
            known = ~np.isnan(paper[curve, column])
            np.testing.assert_array_equal(marks.get_xdata(), words[known])
            np.testing.assert_allclose(marks.get_ydata(), paper[curve, column][known] * scale, rtol=1e-12)
            np.testing.assert_allclose(lines["paper, language only"].get_ydata(),
                                       [paper[language, column] * scale] * 2, rtol=1e-12)
        self.assertIn("SURROGATE", figure._suptitle.get_text())

    def test_the_png_is_written(self):
        write_fusion_table(self.path("t.h5"))
        result = run_script("plot_fusion.py", "--table", self.path("t.h5"), "--out", self.path("fusion.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("fusion.png"))


class SuccessRatePlot(PlotTest):
    def figure(self, planners, **options):
        expected = write_results(self.path("results.h5"), planners, **options)
        plot = analysis_module("plot_success_rate")
        data = plot.success_rate_figure_data(plot.read_cells(self.path("results.h5")))
        return plot.draw_success_rate(data), data, expected

    @staticmethod
    def key_cells(expected, key):
        return [c for c, cell in enumerate(expected["cells"]) if cell[:2] == key]

    def assert_curve(self, marker_x, marker_y, bar_x, bottom, top, values, lows, highs):
        """Markers on their bars (same x, one offset per curve), values and bars from the file."""
        np.testing.assert_array_equal(bar_x, marker_x)
        np.testing.assert_allclose(marker_y, 100 * values, rtol=1e-12)
        np.testing.assert_allclose(bottom, 100 * lows, rtol=1e-12)
        np.testing.assert_allclose(top, 100 * highs, rtol=1e-12)

    def test_markers_sit_on_their_intervals_and_curves_are_dodged_together(self):
        figure, data, expected = self.figure(FOUR_CURVES)
        (rate_axis,) = axes_by_gid(figure, "rate:")
        keys = [(planner, modality) for planner, modalities in FOUR_CURVES for modality in modalities]
        self.assertEqual(len(rate_axis.containers), len(keys))
        offsets = []
        for container, key in zip(rate_axis.containers, keys):
            cells = self.key_cells(expected, key)
            marker_x, marker_y, bar_x, bottom, top = errorbar_data(container)
            self.assert_curve(marker_x, marker_y, bar_x, bottom, top, expected["rate"][cells],
                              expected["low"][cells], expected["high"][cells])
            offset = marker_x - np.array([1, 2, 3])
            self.assertTrue(np.allclose(offset, offset[0]), "one horizontal offset per curve")
            offsets.append(offset[0])
        self.assertEqual(len(set(np.round(offsets, 9))), len(keys), "curves are spread apart")
        for curve, container in zip(data["facets"][0]["curves"], rate_axis.containers):
            np.testing.assert_array_equal(errorbar_data(container)[0], curve["x"])  # drawn from the data function

    def test_a_reference_gives_run_by_run_paired_differences_with_it(self):
        expected = write_results(self.path("results.h5"), FOUR_CURVES)
        cells = expected["cells"]
        success = np.random.default_rng(9).integers(0, 2, size=(40, len(cells))).astype(np.uint8)
        with h5py.File(self.path("results.h5"), "a") as f:
            f.create_group("runs")["success"] = success
        plot = analysis_module("plot_success_rate")
        table = plot.against_reference(self.path("results.h5"), plot.read_cells(self.path("results.h5")),
                                       ("risk-aware", "vision"))
        for c, (planner, modality, tau) in enumerate(cells):
            reference = next(i for i, cell in enumerate(cells) if cell == ("risk-aware", "vision", tau))
            if c == reference:
                self.assertEqual(table["baseline"][c], -1)  # not compared with itself
                continue
            self.assertEqual(table["baseline"][c], reference)
            differences = success[:, c].astype(float) - success[:, reference]
            self.assertAlmostEqual(table["difference"][c], differences.mean(), places=12)
            half = 1.96 * differences.std(ddof=1) / np.sqrt(len(differences))
            self.assertAlmostEqual(table["difference_high"][c] - table["difference"][c], half, places=12)
        data = plot.success_rate_figure_data(plot.keep_planner(table, "shortest-path"))
        labels = [curve["label"] for facet in data["facets"] for curve in facet["curves"]]
        self.assertEqual(labels, ["risk-aware (reference)", "no-sensor"])
        drawn = run_script("plot_success_rate.py", self.path("results.h5"), "--reference", "risk-aware/vision",
                           "--planner", "shortest-path", "--out", self.path("r.png"))
        self.assertEqual(drawn.returncode, 0, drawn.stderr)
        self.assert_png(self.path("r.png"))
        missing = run_script("plot_success_rate.py", self.path("results.h5"), "--reference", "pomcp")
        self.assertEqual(missing.returncode, 2)
        self.assertIn("no cell of pomcp to compare with", missing.stderr)

    def test_one_legend_entry_per_curve(self):
        figure, _, _ = self.figure(FOUR_CURVES)
        (rate_axis,) = axes_by_gid(figure, "rate:")
        (gain_axis,) = axes_by_gid(figure, "gain:")
        legend = legend_texts(gain_axis) or legend_texts(rate_axis)
        self.assertEqual(legend, ["no-sensor", "vision", "VL-3", "shortest-path (baseline)"])
        self.assertEqual(len(legend), len(rate_axis.containers))
        self.assertEqual(figure.legends, [])  # no other legend speaks for these curves

    def test_the_gain_panel_draws_the_paired_differences_and_their_intervals(self):
        figure, _, expected = self.figure(FOUR_CURVES)
        (rate_axis,) = axes_by_gid(figure, "rate:")
        (gain_axis,) = axes_by_gid(figure, "gain:")
        compared = [("risk-aware", m) for m in FOUR_CURVES[0][1]]  # the baseline itself has no gain
        self.assertEqual(len(gain_axis.containers), len(compared))
        for container, rate_container, key in zip(gain_axis.containers, rate_axis.containers, compared):
            cells = self.key_cells(expected, key)
            marker_x, marker_y, bar_x, bottom, top = errorbar_data(container)
            self.assert_curve(marker_x, marker_y, bar_x, bottom, top, expected["difference"][cells],
                              expected["difference_low"][cells], expected["difference_high"][cells])
            np.testing.assert_array_equal(marker_x, errorbar_data(rate_container)[0])  # same offset as its rate
        zero = [line for line in gain_axis.get_lines() if list(line.get_ydata()) == [0.0, 0.0]]
        self.assertEqual(len(zero), 1, "a zero line")

    def test_facets_per_planner_when_more_than_8_curves(self):
        figure, data, _ = self.figure(TEN_CURVES)
        rates, gains = axes_by_gid(figure, "rate:"), axes_by_gid(figure, "gain:")
        self.assertEqual(len(rates), 2)  # 9 risk-aware curves: 4 + 5, each with the baseline
        self.assertEqual(len(gains), 2)
        seen = []
        for rate_axis, gain_axis in zip(rates, gains):
            legend = legend_texts(gain_axis)
            self.assertLessEqual(len(rate_axis.containers), 8)
            self.assertEqual(len(legend), len(rate_axis.containers))
            self.assertEqual(legend[-1], "shortest-path (baseline)")  # the reference in every facet
            self.assertEqual(len(gain_axis.containers), len(legend) - 1)
            self.assertIn("risk-aware", rate_axis.get_title())
            seen += legend[:-1]
        self.assertEqual(seen, TEN_CURVES[0][1])  # each curve in exactly one facet

    def test_facets_name_their_planner_and_eight_curves_stay_in_one_panel(self):
        figure, _, _ = self.figure([("risk-aware", ["no-sensor", "vision", "VL-1", "VL-2"]),
                                    ("cautious", ["no-sensor", "vision", "VL-1", "VL-2"]),
                                    ("shortest-path", ["no-sensor"])])
        self.assertEqual([axis.get_title() for axis in axes_by_gid(figure, "rate:")], ["risk-aware", "cautious"])
        figure, _, _ = self.figure([("risk-aware", ["no-sensor", "vision", "VL-1"]),
                                    ("cautious", ["no-sensor", "vision", "VL-1", "VL-2"]),
                                    ("shortest-path", ["no-sensor"])])
        (rate_axis,) = axes_by_gid(figure, "rate:")
        labels = legend_texts(axes_by_gid(figure, "gain:")[0])
        self.assertEqual(len(rate_axis.containers), 8)
        self.assertIn("cautious VL-2", labels)  # one panel with two planners names both in its labels
        self.assertEqual(len(set(labels)), 8)

    def test_the_title_names_scenario_runs_and_a_surrogate(self):
        figure, _, _ = self.figure(FOUR_CURVES, runs=250, surrogate=True)
        title = figure._suptitle.get_text()
        self.assertIn("synthetic-escape", title)
        self.assertIn("250 runs per point", title)
        self.assertIn("SURROGATE", title)
        figure, _, _ = self.figure(FOUR_CURVES, surrogate=False)
        self.assertNotIn("SURROGATE", figure._suptitle.get_text())

    def test_without_a_baseline_there_is_no_gain_panel(self):
        figure, _, _ = self.figure(FOUR_CURVES, baseline="")
        self.assertEqual(axes_by_gid(figure, "gain:"), [])
        (rate_axis,) = axes_by_gid(figure, "rate:")
        self.assertEqual(legend_texts(rate_axis), ["risk-aware no-sensor", "risk-aware vision", "risk-aware VL-3",
                                                   "shortest-path no-sensor"])

    def test_the_png_is_written(self):
        write_results(self.path("results.h5"), TEN_CURVES)
        result = run_script("plot_success_rate.py", self.path("results.h5"), "--out", self.path("rate.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("rate.png"))


def synthetic_trace(decisions=9, stranded=True):
    """A mission on a 3 × 4 grid walking v0 → v1 → … with random ŝ and observed flags per decision;
    the last decision finds no way out."""
    rng = np.random.default_rng(11)
    count = 12
    ids = [f"v{i}" for i in range(count)]
    vertices = [{"id": ids[i], "x": float(i % 3) * 4.0, "y": float(i // 3) * 3.0, "exit": i == count - 1,
                 "survival": float(rng.uniform())} for i in range(count)]
    links = [[ids[i], ids[i + 1]] for i in range(count - 1)]
    path = ids[:decisions]
    observed = np.zeros(count, dtype=int)
    steps = []
    for k in range(decisions):
        observed[k + 1] = 1
        observed[rng.integers(0, count)] = 1
        chosen = None if stranded and k == decisions - 1 else ids[k + 1]
        steps.append({"step": k, "time": 2.5 * k, "vertex": ids[k], "chosen": chosen,
                      "survival": [float(s) for s in rng.uniform(size=count)],
                      "observed": [int(o) for o in observed]})
    return {"scenario": "grid", "planner": "risk-aware", "modality": "VL-2", "tau": 3, "run": 4,
            "vision_source": "surrogate",
            "record": {"end": "stranded" if stranded else "exit", "success": not stranded, "steps": decisions - 1,
                       "replans": decisions, "time": 2.5 * (decisions - 1), "path_length": 4.0 * (decisions - 1),
                       "final_vertex": path[-1]},
            "vertices": vertices, "links": links, "start": ids[0], "path": path, "events": [], "decisions": steps}


class MapPlot(PlotTest):
    def test_a_map_without_coordinates_is_laid_out_from_its_links_and_says_so(self):
        trace = synthetic_trace()
        for vertex in trace["vertices"]:
            del vertex["x"], vertex["y"]
        plot = analysis_module("plot_map")
        data = plot.map_figure_data(trace)
        again = plot.map_figure_data(json.loads(json.dumps(trace)))
        self.assertEqual(data["layout"], "spectral")
        self.assertIn("layout: spectral, from the links (the map has no coordinates", data["title"])
        self.assertEqual((data["x"], data["y"]), (again["x"], again["y"]))  # deterministic
        # On a path v0 – v1 – … the Fiedler vector orders the vertices along it.
        order = np.argsort(data["x"])
        self.assertTrue(list(order) in (list(range(12)), list(range(11, -1, -1))))
        figure = plot.draw_map(data)
        self.assertIn("layout: spectral", figure._suptitle.get_text())
        laid_out = json.loads(json.dumps(trace))  # the checks read positions from the trace
        for vertex, x, y in zip(laid_out["vertices"], data["x"], data["y"]):
            vertex["x"], vertex["y"] = x, y
        check_map_figure(self, figure, laid_out, [panel["step"] for panel in data["panels"][:-1]])

    def test_decision_panels_colour_vertices_by_the_trace_s_survival(self):
        trace = synthetic_trace()
        plot = analysis_module("plot_map")
        data = plot.map_figure_data(trace)
        self.assertEqual([panel["kind"] for panel in data["panels"]], ["decision"] * 6 + ["truth"])
        shown = [panel["step"] for panel in data["panels"][:-1]]
        self.assertEqual((shown[0], shown[-1]), (0, 8))  # spread over the mission, both ends included
        check_map_figure(self, plot.draw_map(data), trace, shown)
        self.assertIn("no way to an exit", data["panels"][-2]["title"])

    def test_one_chosen_step(self):
        trace = synthetic_trace()
        plot = analysis_module("plot_map")
        data = plot.map_figure_data(trace, step=3)
        check_map_figure(self, plot.draw_map(data), trace, [3])
        self.assertEqual(data["panels"][0]["path"], ["v0", "v1", "v2", "v3"])  # the path so far
        with open(self.path("trace.json"), "w", encoding="utf-8") as handle:
            json.dump(trace, handle)
        result = run_script("plot_map.py", self.path("trace.json"), "--step", "3", "--out", self.path("map.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("map.png"))
        result = run_script("plot_map.py", self.path("trace.json"), "--step", "30", "--out", self.path("x.png"))
        self.assertEqual(result.returncode, 2)
        self.assertIn("no decision at step 30 (the mission's decisions are at steps 0..8)", result.stderr)
        self.assertFalse(os.path.exists(self.path("x.png")))

    def test_a_trace_without_decisions_is_refused_in_one_line(self):
        trace = synthetic_trace()
        del trace["decisions"]
        with open(self.path("old.json"), "w", encoding="utf-8") as handle:
            json.dump(trace, handle)
        result = run_script("plot_map.py", self.path("old.json"), "--out", self.path("x.png"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stderr.count("\n"), 1)
        self.assertIn("no 'decisions'", result.stderr)


class ReliabilityPlot(PlotTest):
    def test_the_points_are_the_bins_of_the_file(self):
        write_reliability(self.path("r.h5"), tempered=True)
        plot = analysis_module("plot_reliability")
        data = plot.read_reliability(self.path("r.h5"))
        figure = plot.draw_reliability(plot.reliability_figure_data(data))
        axes = figure.axes
        self.assertEqual(len(axes), 2 * 5)  # plain and tempered rows × τ = 1..4 and pooled
        with h5py.File(self.path("r.h5"), "r") as f:
            names = [m.decode() if isinstance(m, bytes) else m for m in f["modality"][...]]
            taus, counts = f["tau"][...], f["bin_count"][...]
            estimate, outcome = f["bin_mean_estimate"][...], f["bin_mean_outcome"][...]
        # The VL-3 line of the τ = 2 panel of the top row passes through the file's bins of VL-3, τ = 2.
        index = next(i for i, (m, t) in enumerate(zip(names, taus)) if m == "VL-3" and t == 2)
        used = counts[index] > 0
        lines = [line for line in axes[1].get_lines() if line.get_label() == "VL-3"]
        self.assertEqual(len(lines), 1)
        np.testing.assert_allclose(lines[0].get_xdata(), estimate[index][used])
        np.testing.assert_allclose(lines[0].get_ydata(), outcome[index][used])
        # The pooled legends carry each modality's Brier score and ECE.
        legend = [text.get_text() for text in axes[4].get_legend().get_texts()]
        self.assertIn("VL-3 (Brier 0.200, ECE 0.050)", legend)
        tempered_lines = [line.get_label() for line in axes[9].get_lines()]
        self.assertIn("VLt-3 (Brier 0.200, ECE 0.050)", tempered_lines)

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
        self.assertIn("expected 'hazsim-reliability' version 2", wrong.stderr)
        self.assertFalse(os.path.exists(self.path("z.png")))


def write_study_csv(path):
    """Two scenarios × two τ, variants base and r2: gains chosen so each mean is distinct."""
    header = ("scenario,variant,planner,modality,tau,runs,successes,rate,ci_low,ci_high,baseline_rate,gain,"
              "gain_ci_low,gain_ci_high,mcnemar_p")
    lines = [header]
    gains = {("000", "vision"): (0.01, 0.03), ("001", "vision"): (0.05, 0.07), ("000", "VL-10"): (0.10, 0.20),
             ("001", "VL-10"): (0.0, -0.02), ("000", "oracle"): (0.3, 0.5), ("001", "oracle"): (0.2, 0.2)}
    for variant, shift in (("base", 0.0), ("r2", 0.01)):
        for scenario in ("000", "001"):
            lines.append(f"{scenario},{variant},shortest-path,no-sensor,1,100,10,0.1,0.05,0.2,,,,,")
            for modality in ("vision", "VL-10", "oracle"):
                for tau, gain in zip((1, 2), gains[(scenario, modality)]):
                    lines.append(f"{scenario},{variant},risk-aware,{modality},{tau},100,10,0.1,0.05,0.2,0.1,"
                                 f"{gain + shift},0,0,1")
    with open(path, "w", encoding="utf-8") as handle:
        handle.write("\n".join(lines) + "\n")


class StudyPlot(PlotTest):
    def test_boxes_and_points_are_each_scenarios_mean_gain_over_tau(self):
        write_study_csv(self.path("study.csv"))
        plot = analysis_module("plot_study")
        data = plot.study_figure_data(plot.read_study(self.path("study.csv")))
        self.assertEqual([v["name"] for v in data["variants"]], ["base", "r2"])
        base = data["variants"][0]
        np.testing.assert_allclose(base["gains"]["vision"], [2.0, 6.0])  # points, mean over τ
        np.testing.assert_allclose(base["gains"]["VL-10"], [15.0, -1.0])
        np.testing.assert_allclose(base["headroom"], [40.0, 20.0])
        np.testing.assert_allclose(data["variants"][1]["gains"]["vision"], [3.0, 7.0])
        figure = plot.draw_study(data, "t")
        scatter = figure.axes[2]  # bottom row, first variant (axes are filled row by row)
        points = {c.get_label(): c.get_offsets() for c in scatter.collections if c.get_label() in ("vision", "VL-10")}
        np.testing.assert_allclose(points["VL-10"], [[40.0, 15.0], [20.0, -1.0]])
        boxes = figure.axes[0]
        dots = {c.get_label(): c.get_offsets()[:, 1] for c in boxes.collections}
        np.testing.assert_allclose(dots["vision"], [2.0, 6.0])
        self.assertEqual([t.get_text() for t in boxes.get_xticklabels()], ["vision", "VL-10", "oracle"])

    def test_gains_against_a_reference_are_paired_scenario_by_scenario_and_tau_by_tau(self):
        write_study_csv(self.path("study.csv"))
        plot = analysis_module("plot_study")
        rows = plot.read_study(self.path("study.csv"))
        data = plot.study_figure_data(rows, "risk-aware", ("risk-aware", "vision"))
        base = data["variants"][0]
        self.assertNotIn("vision", base["gains"])  # not itself
        np.testing.assert_allclose(base["gains"]["VL-10"], [13.0, -7.0])  # (10 − 1, 20 − 3), (0 − 5, −2 − 7)
        np.testing.assert_allclose(base["headroom_of"]["VL-10"], [38.0, 14.0])  # oracle − vision
        same_modality = plot.study_figure_data(rows, "risk-aware", ("risk-aware", None))
        self.assertEqual(same_modality["variants"][0]["gains"], {})  # each modality against itself: nothing
        everyone = plot.study_figure_data(rows, "all")
        np.testing.assert_allclose(everyone["variants"][0]["gains"]["vision"], [2.0, 6.0])
        result = run_script("plot_study.py", self.path("study.csv"), "--reference", "risk-aware/vision",
                            "--out", self.path("r.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("r.png"))
        missing = run_script("plot_study.py", self.directory.name, "--reference", "pomcp/vision")
        self.assertEqual(missing.returncode, 2)
        self.assertIn("no planner/modality pomcp/vision", missing.stderr)
        unknown = run_script("plot_study.py", self.directory.name, "--planner", "pomcp")
        self.assertEqual(unknown.returncode, 2)
        self.assertIn("its planners: shortest-path, risk-aware", unknown.stderr)

    def test_a_file_that_is_not_a_study_is_refused(self):
        with open(self.path("study.csv"), "w", encoding="utf-8") as handle:
            handle.write("a,b\n1,2\n")
        result = run_script("plot_study.py", self.directory.name)
        self.assertEqual(result.returncode, 2)
        self.assertIn("not a hazsim study.csv", result.stderr)


def write_leaderboard_csv(path):
    """Two sets; per set the baseline, two planners × two modalities, rows per τ and their mean."""
    header = ("planner,modality,scenario_set,tau,runs,rate,gain_vs_baseline,gain_ci_low,gain_ci_high,gap_closed,"
              "us_per_decision,gain_vs_reference,reference_ci_low,reference_ci_high,timed_decisions")
    lines = [header]
    for set_name, shift in (("iros22", 0.0), ("blobs", 0.02)):
        lines.append(f"shortest-path,no-sensor,{set_name},mean,100,0.1,0,0,0,,0.000,0,0,0,0")
        for planner, micros in (("risk-aware", 0.5), ("hindsight", 90.0)):
            for modality, gain in (("vision", 0.05), ("VL-10", 0.10)):
                lines.append(f"{planner},{modality},{set_name},1,100,0.2,0.9,0,1,,{micros},0,0,0,10")
                lines.append(f"{planner},{modality},{set_name},mean,100,0.2,{gain + shift},{gain + shift - 0.03},"
                             f"{gain + shift + 0.04},0.5,{micros},0,0,0,10")
    with open(path, "w", encoding="utf-8") as handle:
        handle.write("\n".join(lines) + "\n")


class LeaderboardPlot(PlotTest):
    def test_points_are_the_mean_rows_gains_against_their_decision_times(self):
        write_leaderboard_csv(self.path("leaderboard.csv"))
        plot = analysis_module("plot_leaderboard")
        sets = plot.leaderboard_figure_data(plot.read_leaderboard(self.path("leaderboard.csv")))
        self.assertEqual(list(sets), ["iros22", "blobs"])
        hindsight = [e for e in sets["blobs"] if e[0] == "hindsight" and e[1] == "VL-10"]
        np.testing.assert_allclose(hindsight[0][2:], [12.0, 9.0, 16.0, 90.0])  # points and µs; the τ = 1 row is not drawn
        figure = plot.draw_leaderboard(sets, "t")
        self.assertEqual(len(figure.axes), 2)
        drawn = sorted(tuple(np.round(line.get_xydata()[0], 6)) for line in figure.axes[1].lines
                       if len(line.get_xydata()) == 1)
        self.assertIn((90.0, 12.0), drawn)
        self.assertIn((0.5, 7.0), drawn)
        self.assertIn((0.5, 0.0), drawn)  # the baseline (0 µs, gain 0) at the smallest time measured

    def test_against_the_leaderboards_reference_and_for_one_planner(self):
        write_leaderboard_csv(self.path("leaderboard.csv"))
        plot = analysis_module("plot_leaderboard")
        rows = plot.read_leaderboard(self.path("leaderboard.csv"))
        for row in rows:  # distinct numbers in the reference columns
            if row["tau"] == "mean" and row["planner"] == "hindsight":
                row.update(gain_vs_reference="0.02", reference_ci_low="0.01", reference_ci_high="0.04")
        sets = plot.leaderboard_figure_data(rows, "reference", "hindsight")
        self.assertEqual({entry[0] for entries in sets.values() for entry in entries}, {"hindsight"})
        np.testing.assert_allclose(sets["iros22"][0][2:5], [2.0, 1.0, 4.0])
        with open(self.path("leaderboard.toml"), "w", encoding="utf-8") as handle:
            handle.write('reference = "risk-aware"\n')
        drawn = run_script("plot_leaderboard.py", self.directory.name, "--reference", "risk-aware", "--planner",
                           "hindsight", "--out", self.path("r.png"))
        self.assertEqual(drawn.returncode, 0, drawn.stderr)
        self.assert_png(self.path("r.png"))
        other = run_script("plot_leaderboard.py", self.directory.name, "--reference", "spatial")
        self.assertEqual(other.returncode, 2)
        self.assertIn("against its baseline and 'risk-aware' only, not 'spatial'", other.stderr)

    def test_the_png_is_written_and_a_foreign_file_is_refused(self):
        write_leaderboard_csv(self.path("leaderboard.csv"))
        result = run_script("plot_leaderboard.py", self.directory.name, "--surrogate")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(self.path("leaderboard.png"))
        with open(self.path("leaderboard.csv"), "w", encoding="utf-8") as handle:
            handle.write("a,b\n1,2\n")
        refused = run_script("plot_leaderboard.py", self.directory.name)
        self.assertEqual(refused.returncode, 2)
        self.assertIn("not a hazsim leaderboard.csv", refused.stderr)


class ForeignFiles(PlotTest):




    def test_a_foreign_or_missing_file_is_one_line_and_status_2(self):
        write_language_cache(self.path("l.h5"), column_stochastic(2))
        result = run_script("plot_likelihoods.py", "--vision", self.path("l.h5"), "--language", self.path("l.h5"),
                            "--out", self.path("x.png"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stderr.count("\n"), 1)
        self.assertIn("is 'hazsim-language-cache' version 2, expected 'hazsim-vision-cache' version 1", result.stderr)
        missing = run_script("plot_fusion.py", "--table", self.path("none.h5"), "--out", self.path("y.png"))
        self.assertEqual(missing.returncode, 2)
        self.assertIn("none.h5: no such file", missing.stderr)
        self.assertFalse(os.path.exists(self.path("x.png")) or os.path.exists(self.path("y.png")))

    def test_default_locations_do_not_depend_on_the_working_directory(self):
        # Without $HAZSIM_RESULTS: results/perception in the repository, from any directory.
        environment = {k: v for k, v in os.environ.items() if k != "HAZSIM_RESULTS"}
        probe = ("import sys; sys.path.insert(0, sys.argv[1]); import hazsim_files; "
                 "print(hazsim_files.perception_directory())")
        found = subprocess.run([sys.executable, "-c", probe, ANALYSIS], capture_output=True, text=True,
                               cwd=self.directory.name, env=environment)
        self.assertEqual(found.returncode, 0, found.stderr)
        repository = os.path.dirname(os.path.abspath(ANALYSIS))
        self.assertEqual(found.stdout.strip(), os.path.join(repository, "results", "perception"))
        # $HAZSIM_RESULTS overrides it.
        perception = self.path("elsewhere/perception")
        os.makedirs(perception)
        write_fusion_table(os.path.join(perception, "fusion_table.h5"))
        result = subprocess.run([sys.executable, os.path.join(ANALYSIS, "plot_fusion.py")], capture_output=True,
                                text=True, cwd=self.directory.name,
                                env=dict(environment, HAZSIM_RESULTS=self.path("elsewhere")))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_png(os.path.join(perception, "fusion_vs_words.png"))


class HelpTest(unittest.TestCase):
    def test_every_script_describes_itself_with_its_docstring_s_whole_first_paragraph(self):
        scripts = sorted(name for name in os.listdir(ANALYSIS) if name.endswith(".py") and name != "hazsim_files.py")
        self.assertGreater(len(scripts), 5)
        for script in scripts:
            with open(os.path.join(ANALYSIS, script), encoding="utf-8") as handle:
                source = handle.read()
            if "argparse" not in source:
                continue
            module = analysis_module(script[:-3])
            paragraph = " ".join(module.__doc__.strip().split("\n\n")[0].split())
            shown = subprocess.run([sys.executable, os.path.join(ANALYSIS, script), "--help"], capture_output=True,
                                   text=True, check=True).stdout
            self.assertIn(paragraph, " ".join(shown.split()), script)  # argparse rewraps; the words stay


if __name__ == "__main__":
    unittest.main()
