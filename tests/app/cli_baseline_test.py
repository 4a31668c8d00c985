"""Any planner/modality as the reference of the paired differences (docs/semantics.md §6.1): the
scenario key `baseline = "LABEL/MODALITY"` and `hazsim sweep --baseline` choose the cell every
other is compared with, and `hazsim claims --planner … --baseline …` checks another planner's claims
with its gains over any cell. Every figure is checked against the paired runs in results.h5."""

import os
import subprocess
import tempfile
import unittest

import h5py
import numpy

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

SCENARIO = """
runs = 120
taus = [2, 3]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "risk-aware"
label = "cautious"
epsilon = 0.2
modalities = ["oracle", "no-sensor"]
"""


def cells(results):
    """(planner, modality, τ) → cell index, and every run's success per cell."""
    with h5py.File(results, "r") as file:
        names = [(p.decode(), m.decode(), int(t)) for p, m, t in zip(
            file["cells/planner"][:], file["cells/modality"][:], file["cells/tau"][:])]
        return ({name: c for c, name in enumerate(names)}, file["runs/success"][:].astype(int),
                file["cells/baseline"][:], file["cells/difference"][:])


class BaselineChoice(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.environment = dict(os.environ, HAZSIM_RESULTS=cls.directory.name)
        cls.scenario = os.path.join(cls.directory.name, "choice.toml")
        with open(cls.scenario, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{os.path.join(ROOT, "scenarios", "iros22.toml")}"\nname = "choice"\n'
                         + SCENARIO)
        cls.default = cls.sweep("default")
        cls.vision = cls.sweep("vision", "--baseline", "risk-aware/full-knowledge")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def run_hazsim(cls, *arguments, status=0):
        done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=cls.environment)
        if done.returncode != status:
            raise AssertionError(f"hazsim {' '.join(arguments)}: status {done.returncode}\n{done.stderr}")
        return done

    def hazsim(self, *arguments, status=0):
        return self.run_hazsim(*arguments, status=status)

    @classmethod
    def sweep(cls, name, *options):
        out = os.path.join(cls.directory.name, name)
        cls.run_hazsim("sweep", cls.scenario, "--out", out, "--threads", "1", "--quiet", *options)
        return out

    def test_the_chosen_cell_is_every_cells_baseline_and_the_runs_do_not_change(self):
        index, success, baseline, difference = cells(os.path.join(self.vision, "results.h5"))
        _, default_success, default_baseline, _ = cells(os.path.join(self.default, "results.h5"))
        numpy.testing.assert_array_equal(success, default_success)  # only the comparison changed
        for (planner, modality, tau), c in index.items():
            reference = index[("risk-aware", "full-knowledge", tau)]
            self.assertEqual(default_baseline[c], -1 if planner == "shortest-path"
                             else index[("shortest-path", "no-sensor", tau)])
            if c == reference:
                self.assertEqual(baseline[c], -1)
                continue
            self.assertEqual(baseline[c], reference)
            paired = (success[:, c].sum() - success[:, reference].sum()) / success.shape[0]
            self.assertAlmostEqual(difference[c], paired, places=12)
        with open(os.path.join(self.vision, "summary.md"), encoding="utf-8") as handle:
            summary = handle.read()
        self.assertIn("Δ is the paired difference with the baseline, risk-aware/full-knowledge at the same τ", summary)

    def test_the_scenario_key_and_the_option_give_the_same_bytes(self):
        keyed = os.path.join(self.directory.name, "keyed.toml")
        with open(keyed, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{self.scenario}"\nbaseline = "risk-aware/full-knowledge"\n')
        out = os.path.join(self.directory.name, "keyed")
        self.hazsim("sweep", keyed, "--out", out, "--threads", "1", "--quiet")
        for name in ("summary.csv",):
            with open(os.path.join(out, name), "rb") as a, open(os.path.join(self.vision, name), "rb") as b:
                self.assertEqual(a.read(), b.read())
        index, _, baseline, difference = cells(os.path.join(out, "results.h5"))
        _, _, option_baseline, option_difference = cells(os.path.join(self.vision, "results.h5"))
        numpy.testing.assert_array_equal(baseline, option_baseline)
        numpy.testing.assert_array_equal(difference, option_difference)

    def test_claims_take_the_gains_of_any_planner_over_any_cell(self):
        index, success, _, _ = cells(os.path.join(self.default, "results.h5"))

        def mean_gain(planner, modality, reference):
            gains = [(success[:, index[(planner, modality, tau)]].mean()
                      - success[:, index[(*reference, tau)]].mean()) for tau in (2, 3)]
            return f"{100 * numpy.mean(gains):+.1f}"

        table = self.hazsim("claims", f"mine={self.default}", "--planner", "cautious", "--baseline",
                            "risk-aware/full-knowledge").stdout
        self.assertIn("| VL-10's gain over risk-aware/full-knowledge (points, mean over τ) | — | — |", table)
        self.assertIn("| the oracle's gain (the headroom) | — | "
                      f"{mean_gain('cautious', 'oracle', ('risk-aware', 'full-knowledge'))} |", table)
        self.assertIn("Claims are cautious's.", table)
        # The default is each sweep's own baseline, for risk-aware: the table of before.
        table = self.hazsim("claims", f"mine={self.default}").stdout
        self.assertIn("| VL-10's gain over shortest-path (points, mean over τ) | +19 | — |", table)
        self.assertIn("| the oracle's gain (the headroom) | — | "
                      f"{mean_gain('risk-aware', 'oracle', ('shortest-path', 'no-sensor'))} |", table)

    def test_a_reference_that_names_no_cell_is_one_line_and_status_2(self):
        for arguments, message in [
            (["claims", f"mine={self.default}", "--planner", "nobody"],
             "--planner nobody: no sweep has such cells (they have risk-aware, shortest-path, cautious)"),
            (["claims", f"mine={self.default}", "--baseline", "risk-aware"],
             "--baseline risk-aware: give the reference as LABEL/MODALITY"),
            (["claims", f"mine={self.default}", "--baseline", "risk-aware/VL-10"],
             "--baseline risk-aware/VL-10: no sweep has such cells"),
            (["sweep", self.scenario, "--out", os.path.join(self.directory.name, "never"), "--baseline",
              "cautious/vision"],
             "--baseline cautious/vision: planner 'cautious' runs no modality 'vision' (it runs oracle, no-sensor)"),
        ]:
            done = self.hazsim(*arguments, status=2)
            self.assertEqual(done.stdout, "")
            self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
            self.assertIn(message, done.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.directory.name, "never")))


if __name__ == "__main__":
    unittest.main()
