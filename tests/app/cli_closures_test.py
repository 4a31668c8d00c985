"""Closures in a scenario's outputs (docs/semantics.md §3.8, docs/data-formats.md): a sweep of the
kitchen fire with exits that close at a time (both, in the end), a link that closes at a level and
a vertex the team is told of, checked from the files alone — results.h5 counts the `trapped` end per cell and
names it in `runs/end`, summary.md shows it, a mission's trace lists the closures up to its end and
never enters a vertex after it closed — and a scenario without closures writes no `trapped` at all."""

import json
import os
import subprocess
import tempfile
import unittest

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

PLANNERS = """
[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor"]
"""

CLOSURES = """
[[hazard.closures]]
exit = 54
at = 20

[[hazard.closures]]
link = [1, 2]
level = 4

[[hazard.closures]]
vertex = 40
at = 10
told = true

[[hazard.closures]]
exit = 1
at = 45
"""


class ClosureOutputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.environment = dict(os.environ, HAZSIM_RESULTS=cls.directory.name)
        base = os.path.join(ROOT, "scenarios", "iros22-kitchen-fire.toml")
        cls.closing = cls.write("closing.toml", f'extends = "{base}"\nruns = 40\n{PLANNERS}{CLOSURES}')
        cls.open = cls.write("open.toml", f'extends = "{base}"\nruns = 40\n{PLANNERS}')

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def write(cls, name, text):
        path = os.path.join(cls.directory.name, name)
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        return path

    def hazsim(self, *arguments):
        done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=self.environment)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done.stdout

    def sweep(self, scenario, name):
        out = os.path.join(self.directory.name, name)
        self.hazsim("sweep", scenario, "--out", out, "--threads", "1")
        return out

    def test_results_count_the_trapped_end_only_where_closures_can_trap(self):
        out = self.sweep(self.closing, "closing")
        with h5py.File(os.path.join(out, "results.h5"), "r") as results:
            names = results["runs"].attrs["end_names"]
            names = names.decode() if isinstance(names, bytes) else str(names)
            self.assertEqual(names.split(","), ["exit", "hazard", "step-cap", "stranded", "trapped"])
            end = results["runs/end"][()]
            trapped = results["cells/trapped"][()]
            self.assertEqual(list(trapped), [int((end[:, c] == 4).sum()) for c in range(end.shape[1])])
            self.assertGreater(int(trapped.sum()), 0, "the closures trap some missions")
            counted = sum(results[f"cells/{key}"][()] for key in ("successes", "hazard", "step_cap", "stranded", "trapped"))
            self.assertEqual(list(counted), list(results["cells/runs"][()]))
        with open(os.path.join(out, "summary.md"), encoding="utf-8") as handle:
            summary = handle.read()
        self.assertIn("| trapped |", summary)
        self.assertIn("closures: exit 54 at 20 s, link 1–2 at level 4, vertex 40 at 10 s (told), exit 1 at 45 s", summary)
        with h5py.File(os.path.join(self.sweep(self.open, "open"), "results.h5"), "r") as results:
            self.assertNotIn("trapped", results["cells"])
            names = results["runs"].attrs["end_names"]
            names = names.decode() if isinstance(names, bytes) else str(names)
            self.assertEqual(names, "exit,hazard,step-cap,stranded")

    def test_a_trace_lists_the_closures_and_no_entry_follows_one(self):
        entered_after = 0
        for run in range(20):
            trace = json.loads(self.hazsim("run", self.closing, "--planner", "risk-aware", "--modality", "no-sensor",
                                           "--tau", "4", "--run", str(run), "--json", "-"))
            closures = trace["hazard"]["closures"]
            self.assertEqual([c["time"] for c in closures], sorted(c["time"] for c in closures))
            closed_at = {}
            for closure in closures:
                self.assertLessEqual(closure["time"], trace["record"]["time"])
                if "vertex" in closure:
                    closed_at.setdefault(closure["vertex"], closure["time"])
            if trace["record"]["time"] >= 20:
                self.assertIn({"time": 20.0, "target": "exit", "vertex": "54", "told": False}, closures)
            for event in trace["events"]:
                if event["event"] == "survival" and event["vertex"] in closed_at:
                    entered_after += event["time"] >= closed_at[event["vertex"]]
        self.assertEqual(entered_after, 0)


if __name__ == "__main__":
    unittest.main()
