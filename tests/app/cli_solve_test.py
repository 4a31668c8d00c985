"""`hazsim solve` from the command line (docs/semantics.md, "The planning limit"): its JSON keys, the
mean over starts, more information never lowering the optimum (no-sensor ≤ full-knowledge ≤
oracle), an optimum no simulated planner exceeds, and one-line refusals (too many states, a
modality it does not solve)."""

import json
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

LADDER = """{"directed": false, "multigraph": false, "graph": {},
 "nodes": [{"id": "s", "x": 0, "y": 0}, {"id": "t", "x": 0, "y": 8}, {"id": "a", "x": 4, "y": 4},
           {"id": "b", "x": 4, "y": -4}, {"id": "c", "x": 8, "y": 4}, {"id": "x", "x": 12, "y": 4, "exit": true},
           {"id": "y", "x": 8, "y": -4, "exit": true}],
 "links": [{"source": "s", "target": "a"}, {"source": "s", "target": "b"}, {"source": "a", "target": "b"},
           {"source": "a", "target": "c"}, {"source": "c", "target": "x"}, {"source": "b", "target": "y"},
           {"source": "c", "target": "b"}, {"source": "t", "target": "a"}]}
"""

SCENARIO = """name = "ladder"
seed = 1
runs = 4000
taus = [3]
start = ["s", "t"]
step_cap = 8
[map]
file = "ladder.json"
[[segments]]
name = "calm"
vertices = ["s", "t", "x", "a"]
scenes = ["Titanic/FancyInterior_59"]
[[segments]]
name = "danger"
vertices = "remaining"
scenes = ["Titanic/InitialHit_142", "EscapeFromLA/Sewer_104"]
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "full-knowledge", "oracle"]
"""


class SolveCommand(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        with open(os.path.join(cls.directory.name, "ladder.json"), "w", encoding="utf-8") as handle:
            handle.write(LADDER)
        cls.scenario = os.path.join(cls.directory.name, "ladder.toml")
        with open(cls.scenario, "w", encoding="utf-8") as handle:
            handle.write(SCENARIO)
        cls.environment = dict(os.environ, HAZSIM_RESULTS=cls.directory.name)

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def hazsim(self, *arguments):
        return subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=self.environment)

    def solve(self, modality):
        done = self.hazsim("solve", self.scenario, "--modality", modality, "--tau", "3", "--json")
        self.assertEqual(done.returncode, 0, done.stderr)
        return json.loads(done.stdout)

    def test_the_optimum_per_start_and_more_information_never_lowers_it(self):
        values = {}
        for modality in ("no-sensor", "full-knowledge", "oracle"):
            document = self.solve(modality)
            for key in ("success", "starts", "states", "seconds"):
                self.assertIn(key, document)
            self.assertEqual([s["start"] for s in document["starts"]], ["s", "t"])
            self.assertAlmostEqual(document["success"], sum(s["success"] for s in document["starts"]) / 2)
            self.assertGreater(document["states"], 0)
            values[modality] = document["success"]
        self.assertGreater(values["no-sensor"], 0)
        self.assertLessEqual(values["no-sensor"], values["full-knowledge"] + 1e-12)
        self.assertLessEqual(values["full-knowledge"], values["oracle"] + 1e-12)
        self.assertLessEqual(values["oracle"], 1)

    def test_no_simulated_planner_beats_it(self):
        out = os.path.join(self.directory.name, "sweep")
        done = self.hazsim("sweep", self.scenario, "--out", out, "--quiet")
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            rows = [line.split(",") for line in handle.read().splitlines()]
        header = rows[0]
        for row in rows[1:]:
            cell = dict(zip(header, row))
            limit = self.solve(cell["modality"])["success"]
            # 3 standard errors at 4000 runs
            self.assertLessEqual(float(cell["rate"]), limit + 3 * (max(limit * (1 - limit), 1e-4) / 4000) ** 0.5, cell)

    def test_refusals_are_one_line_with_status_2(self):
        for arguments, message in (
                (("--modality", "VL-7", "--tau", "3"), "no planner of the scenario senses with VL-7"),
                (("--modality", "oracle", "--tau", "3", "--max-states", "10"), "more than 10 partial image assignments"),
                (("--modality", "full-knowledge", "--tau", "3", "--max-states", "1"), "more than 1 information states"),
                (("--modality", "sonar", "--tau", "3"), "unknown modality 'sonar'")):
            done = self.hazsim("solve", self.scenario, *arguments)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertEqual(done.stdout, "")
            self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
            self.assertIn(message, done.stderr)


if __name__ == "__main__":
    unittest.main()
