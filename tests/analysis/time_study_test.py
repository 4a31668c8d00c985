"""analysis/time_study.py on a small study written here in the documented layout (study.csv, and the
generated scenarios' [hazard] rate): each scenario's gain is its mean over τ, forecast − risk-aware
is the paired difference of their rates, the intervals are Student t over the scenarios (checked
against the t table), the bands of the fire's time per link take the right scenarios, and a study
without its scenarios is refused in one line."""

import math
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import ANALYSIS, analysis_module  # noqa: E402

HEADER = ("scenario,variant,planner,modality,tau,runs,successes,rate,ci_low,ci_high,baseline_rate,gain,"
          "gain_ci_low,gain_ci_high,mcnemar_p")
# Per scenario: the fire's rate (per second), and the success rates of the cells at τ = 1 and 2.
SCENARIOS = {
    "000": (1 / 10, {"shortest-path": (0.10, 0.20), "risk-aware": (0.12, 0.22), "forecast": (0.15, 0.27)}),
    "001": (1 / 60, {"shortest-path": (0.10, 0.30), "risk-aware": (0.14, 0.32), "forecast": (0.15, 0.33)}),
    "002": (1 / 300, {"shortest-path": (0.20, 0.30), "risk-aware": (0.26, 0.34), "forecast": (0.26, 0.34)}),
}


def write_study(directory):
    lines = [HEADER]
    os.makedirs(os.path.join(directory, "scenarios"))
    for scenario, (rate, cells) in SCENARIOS.items():
        with open(os.path.join(directory, "scenarios", f"{scenario}.toml"), "w", encoding="utf-8") as handle:
            handle.write(f'name = "s{scenario}"\n[hazard]\nmodel = "ignition-spread"\nrate = {rate!r}\n')
        for planner, rates in cells.items():
            modality = "no-sensor" if planner == "shortest-path" else "VL-10"
            for tau, value in zip((1, 2), rates):
                baseline = cells["shortest-path"][tau - 1]
                gain = "" if planner == "shortest-path" else repr(value - baseline)
                lines.append(f"{scenario},base,{planner},{modality},{tau},100,0,{value!r},0,1,{baseline!r},{gain},0,0,1")
    with open(os.path.join(directory, "study.csv"), "w", encoding="utf-8") as handle:
        handle.write("\n".join(lines) + "\n")


class TimeStudy(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.study = os.path.join(self.directory.name, "fire")
        write_study(self.study)
        self.module = analysis_module("time_study")

    def tearDown(self):
        self.directory.cleanup()

    def test_the_t_quantiles_are_the_tables(self):
        for dof, expected in ((1, 12.706), (2, 4.303), (5, 2.571), (29, 2.045), (200, 1.972)):
            self.assertAlmostEqual(self.module.student_quantile(0.975, dof), expected, places=3)

    def test_gains_and_paired_differences_are_means_over_tau_with_t_intervals(self):
        cells = self.module.per_scenario(self.module.read_study(self.study))
        gains = [g for (_, g) in cells[("base", "forecast", "VL-10")].values()]
        self.assertEqual([round(g, 9) for g in gains], [6.0, 4.0, 5.0])  # points, mean over τ
        differences = self.module.differences(cells, "base", "forecast", "risk-aware", "VL-10")
        self.assertEqual([round(d, 9) for d in differences], [4.0, 1.0, 0.0])
        mean, low, high = self.module.interval(differences)
        half = 4.303 * math.sqrt(((4 - 5 / 3) ** 2 + (1 - 5 / 3) ** 2 + (5 / 3) ** 2) / 2) / math.sqrt(3)
        self.assertAlmostEqual(mean, 5 / 3)
        self.assertAlmostEqual(high - mean, half, places=3)
        self.assertAlmostEqual(mean - low, half, places=3)

    def test_the_report_and_figure_are_written_with_one_scenario_per_band(self):
        done = subprocess.run([sys.executable, os.path.join(ANALYSIS, "time_study.py"), self.study, "--surrogate"],
                              capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        markdown, png = done.stdout.split()
        with open(markdown, encoding="utf-8") as handle:
            text = handle.read()
        self.assertIn("| forecast | VL-10 | +5.0 [+2.5, +7.5] |", text)
        self.assertIn("| VL-10 | +1.7 [-3.5, +6.8] | 2 / 0 |", text)  # forecast − risk-aware, paired
        self.assertIn("| 0–30 s | 1 | +2.0 [—, —] | +4.0 [—, —] |", text)
        self.assertIn("| 30–120 s | 1 | +3.0 [—, —] | +1.0 [—, —] |", text)
        self.assertIn("| ≥ 120 s | 1 | +5.0 [—, —] | +0.0 [—, —] |", text)
        self.assertIn("SURROGATE", text)
        with open(png, "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")

    def test_a_study_without_its_scenarios_is_refused_in_one_line(self):
        os.remove(os.path.join(self.study, "scenarios", "001.toml"))
        done = subprocess.run([sys.executable, os.path.join(ANALYSIS, "time_study.py"), self.study],
                              capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
        self.assertIn("001.toml: no [hazard] rate of a fire-spread scenario", done.stderr)


if __name__ == "__main__":
    unittest.main()
