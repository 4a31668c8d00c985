"""`hazsim bench replan`: replans recorded from real missions on a small grid, posed again to the
full and to the incremental search, and to the benchmark's own lazy D* Lite (the limit). The
timings are not checked (they are measurements); what is checked is that the command records
something, that every search agrees on every replan, and the JSON line's keys and their consistency."""

import json
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))


class BenchReplan(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.results = tempfile.TemporaryDirectory()
        # The benchmark senses by vision: a vision cache of its own, in a results directory of its own.
        cls.environment = dict(os.environ, HAZSIM_RESULTS=cls.results.name)
        made = subprocess.run([HAZSIM, "perceive", "vision"], capture_output=True, text=True, env=cls.environment)
        assert made.returncode == 0, made.stderr

    @classmethod
    def tearDownClass(cls):
        cls.results.cleanup()

    def bench(self, *arguments):
        return subprocess.run([HAZSIM, "bench", "replan", *arguments], capture_output=True, text=True,
                              env=self.environment)

    def test_both_searches_agree_on_every_recorded_replan(self):
        result = self.bench("--grid", "15x15", "--runs", "10", "--rounds", "1", "--json")
        self.assertEqual(result.returncode, 0, result.stderr)
        line = json.loads(result.stdout)
        for key in ["map", "vertices", "replans", "full_ns", "incremental_ns", "ratio", "agreement", "touched_mean",
                    "limit_ns", "ratio_limit", "limit_agreement", "start_ns", "start_limit_ns", "starts", "rounds"]:
            self.assertIn(key, line)
        self.assertEqual(line["rounds"], 1)
        self.assertEqual(line["limit_agreement"], 1.0)
        self.assertEqual(line["starts"], line["missions"])  # every recorded mission is among the replans
        self.assertAlmostEqual(line["ratio_limit"], line["incremental_ns"] / line["limit_ns"], places=6)
        self.assertEqual(line["map"], "grid 15x15")
        self.assertEqual(line["vertices"], 225)
        self.assertGreater(line["replans"], 20)  # 10 runs × 2 τ of missions that walk and observe
        self.assertGreater(line["new_beliefs"], line["missions"])  # beliefs change inside missions
        self.assertEqual(line["agreement"], 1.0)
        self.assertEqual(line["recorded_agreement"], 1.0)
        self.assertAlmostEqual(line["ratio"], line["full_ns"] / line["incremental_ns"], places=6)

    def test_a_full_limit_replays_only_the_first_replans_with_the_full_search(self):
        result = self.bench("--grid", "15x15", "--runs", "10", "--full-limit", "7", "--json")
        self.assertEqual(result.returncode, 0, result.stderr)
        line = json.loads(result.stdout)
        self.assertEqual(line["replans"], 7)
        self.assertGreater(line["recorded_replans"], 7)

    def test_the_text_report_names_the_map_and_the_agreement(self):
        result = self.bench("--grid", "9x9", "--runs", "5")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("grid 9x9 (81 vertices)", result.stdout)
        self.assertIn("agreement 1.000000", result.stdout)
        self.assertIn("lazy D* Lite (limit)", result.stdout)
        self.assertIn("medians over 5 rounds", result.stdout)

    def test_exactly_one_map_is_required(self):
        for arguments in [[], ["--grid", "3x3", "--school"], ["--grid", "3by3"], ["--grid", "3x3", "--rounds", "0"]]:
            result = self.bench(*arguments)
            self.assertEqual(result.returncode, 2, arguments)
            self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)


if __name__ == "__main__":
    unittest.main()
