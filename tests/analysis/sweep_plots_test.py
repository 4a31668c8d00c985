"""analysis/plot_success_rate.py and analysis/plot_map.py on real (small) sweeps of the school and
on `hazsim run --json` traces, made here with the CLI (the synthetic cases and the perception plots
are in analysis_plots_test.py). The figures must draw the numbers of results.h5 and of the trace:
rates, intervals and gains per cell, and at every decision each vertex's ŝ as hazsim computed it."""

import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import analysis_module, axes_by_gid, check_map_figure, errorbar_data, legend_texts  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
PYTHON = "/usr/bin/python3"
MODALITIES = ["no-sensor", "vision", "full-knowledge", "oracle"]


def run(command):
    return subprocess.run(command, capture_output=True, text=True)


def checked(command):
    result = run(command)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)}: {result.stderr}")
    return result


def small_scenario(runs, extra_planners=""):
    """iros22 with the modalities that need no language cache, fewer runs, more planners."""
    with open(os.path.join(ROOT, "scenarios", "iros22.toml"), encoding="utf-8") as handle:
        text = handle.read()
    start = text.index("modalities = [", text.index('name = "risk-aware"'))
    end = text.index("]", start) + 1
    modalities = "modalities = [" + ", ".join(f'"{m}"' for m in MODALITIES) + "]"
    text = text[:start] + modalities + text[end:] + extra_planners
    return text.replace("runs = 1000", f"runs = {runs}")


def extra_risk_aware(label, epsilon):
    modalities = ", ".join(f'"{m}"' for m in MODALITIES)
    return f'\n[[planners]]\nname = "risk-aware"\nlabel = "{label}"\nepsilon = {epsilon}\nmodalities = [{modalities}]\n'


def read_cells(path):
    with h5py.File(path, "r") as results:
        cells = results["cells"]
        return {name: cells[name][...] for name in ("tau", "rate", "ci_low", "ci_high", "baseline", "difference",
                                                     "difference_ci_low", "difference_ci_high")} | {
            "planner": list(cells["planner"].asstr()[...]), "modality": list(cells["modality"].asstr()[...])}


class SweepPlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.path = staticmethod(lambda name: os.path.join(cls.directory.name, name))
        # The surrogate vision cache takes about a second; vision gives decisions whose ŝ moves.
        cls.vision = cls.path("vision_cache.h5")
        checked([HAZSIM, "perceive", "vision", "--out", cls.vision])
        sweeps = {"small": small_scenario(80),
                  "many": small_scenario(30, extra_risk_aware("cautious", 0.01) + extra_risk_aware("bold", 0.3))}
        for name, text in sweeps.items():
            with open(cls.path(f"{name}.toml"), "w", encoding="utf-8") as handle:
                handle.write(text)
            checked([HAZSIM, "sweep", cls.path(f"{name}.toml"), "--out", cls.path(name), "--quiet",
                     "--vision-cache", cls.vision])
        cls.traces = {}
        for modality in ("vision", "no-sensor", "oracle"):
            cls.traces[modality] = cls.path(f"trace-{modality}.json")
            checked([HAZSIM, "run", cls.path("small.toml"), "--planner", "risk-aware", "--modality", modality,
                     "--tau", "3", "--run", "5", "--json", cls.traces[modality], "--vision-cache", cls.vision])
        cls.plot_map = analysis_module("plot_map")
        cls.plot_rate = analysis_module("plot_success_rate")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def rate_figure(self, name):
        results = os.path.join(self.path(name), "results.h5")
        return self.plot_rate.draw_success_rate(self.plot_rate.success_rate_figure_data(
            self.plot_rate.read_cells(results))), read_cells(results)

    def test_the_success_rate_figure_draws_the_sweep_s_cells(self):
        figure, cells = self.rate_figure("small")
        (rate_axis,), (gain_axis,) = axes_by_gid(figure, "rate:"), axes_by_gid(figure, "gain:")
        keys = [("risk-aware", m) for m in MODALITIES] + [("shortest-path", "no-sensor")]
        self.assertEqual(legend_texts(gain_axis), MODALITIES + ["shortest-path (baseline)"])
        self.assertEqual(len(rate_axis.containers), len(keys))
        self.assertEqual(len(gain_axis.containers), len(MODALITIES))
        for number, (key, container) in enumerate(zip(keys, rate_axis.containers)):
            index = [c for c in range(len(cells["tau"])) if (cells["planner"][c], cells["modality"][c]) == key]
            marker_x, marker_y, bar_x, bottom, top = errorbar_data(container)
            np.testing.assert_array_equal(bar_x, marker_x)  # the markers on their bars
            np.testing.assert_allclose(marker_y, 100 * cells["rate"][index], rtol=1e-12)
            np.testing.assert_allclose(bottom, 100 * cells["ci_low"][index], rtol=1e-12)
            np.testing.assert_allclose(top, 100 * cells["ci_high"][index], rtol=1e-12)
            if key[0] == "shortest-path":
                continue
            gain_x, gain_y, gain_bar_x, gain_bottom, gain_top = errorbar_data(gain_axis.containers[number])
            np.testing.assert_array_equal(gain_x, marker_x)
            np.testing.assert_array_equal(gain_bar_x, marker_x)
            np.testing.assert_allclose(gain_y, 100 * cells["difference"][index], rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(gain_bottom, 100 * cells["difference_ci_low"][index], rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(gain_top, 100 * cells["difference_ci_high"][index], rtol=1e-12, atol=1e-12)
            if key[1] == "no-sensor":
                # docs/semantics.md §4: risk-aware without sensing decides as the hops baseline.
                np.testing.assert_array_equal(gain_y, 0.0)
        title = figure._suptitle.get_text()
        self.assertIn("iros22", title)
        self.assertIn("80 runs per point", title)
        self.assertIn("SURROGATE", title)  # a vision cell used the surrogate's estimates

    def test_many_planners_are_faceted_one_column_each(self):
        figure, _ = self.rate_figure("many")  # 3 planners × 4 modalities + the baseline: 13 curves
        rates, gains = axes_by_gid(figure, "rate:"), axes_by_gid(figure, "gain:")
        self.assertEqual([axis.get_title() for axis in rates], ["risk-aware", "cautious", "bold"])
        self.assertEqual(len(gains), 3)
        for rate_axis, gain_axis in zip(rates, gains):
            self.assertEqual(legend_texts(gain_axis), MODALITIES + ["shortest-path (baseline)"])
            self.assertEqual(len(rate_axis.containers), 5)
            self.assertEqual(len(gain_axis.containers), 4)
        for name, results in (("many.png", os.path.join(self.path("many"), "results.h5")),
                              ("many-directory.png", self.path("many"))):  # the file, or the sweep's directory
            png = self.path(name)
            result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_success_rate.py"), results, "--out", png])
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(png, "rb") as handle:
                self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")

    def test_the_map_colours_each_decision_by_the_trace_s_estimates(self):
        trace = self.plot_map.read_trace(self.traces["vision"])
        self.assertGreater(len(trace["decisions"]), 2)
        data = self.plot_map.map_figure_data(trace)
        shown = [panel["step"] for panel in data["panels"] if panel["kind"] == "decision"]
        self.assertEqual(shown[0], 0)
        self.assertEqual(shown[-1], trace["decisions"][-1]["step"])
        check_map_figure(self, self.plot_map.draw_map(data), trace, shown)
        # The beliefs moved during the mission: the panels are not all the same picture.
        first, last = trace["decisions"][0], trace["decisions"][-1]
        self.assertLess(sum(first["observed"]), sum(last["observed"]))
        self.assertNotEqual(first["survival"], last["survival"])

    def test_the_estimates_in_the_trace_follow_the_modality(self):
        truth = [v["survival"] for v in self.plot_map.read_trace(self.traces["oracle"])["vertices"]]
        for decision in self.plot_map.read_trace(self.traces["oracle"])["decisions"]:
            self.assertEqual(decision["survival"], truth)  # the oracle's beliefs are the true PMFs
            self.assertEqual(set(decision["observed"]), {1})
        blind = self.plot_map.read_trace(self.traces["no-sensor"])
        for decision in blind["decisions"]:
            np.testing.assert_allclose(decision["survival"], 0.6, rtol=1e-12)  # the prior's: τ/5

    def test_map_figures_are_written(self):
        for arguments in ([], ["--step", "1"]):
            png = self.path(f"map{len(arguments)}.png")
            result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_map.py"), self.traces["vision"], "--out", png,
                          *arguments])
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertGreater(os.path.getsize(png), 20000)

    def test_foreign_files_are_one_line_errors(self):
        result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_success_rate.py"), self.traces["vision"]])
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
        result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_map.py"),
                      os.path.join(self.path("small"), "summary.csv")])
        self.assertEqual(result.returncode, 2)
        self.assertIn("summary.csv", result.stderr)


if __name__ == "__main__":
    unittest.main()
