"""The planner in examples/greedy_planner: built against the *installed* library with its own
CMakeLists.txt, loaded by the installed `hazsim` with --plugin, chosen and configured by name
from a scenario."""

import os
import re
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.dirname(os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim")))


def run(command, **kwargs):
    return subprocess.run(command, capture_output=True, text=True, **kwargs)


class ExamplePlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.prefix = os.path.join(cls.directory.name, "prefix")
        cls.plugin_build = os.path.join(cls.directory.name, "build-greedy")
        steps = [
            ["cmake", "--install", BUILD, "--prefix", cls.prefix],
            ["cmake", "-S", os.path.join(ROOT, "examples", "greedy_planner"), "-B", cls.plugin_build,
             "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_PREFIX_PATH={cls.prefix}"],
            ["cmake", "--build", cls.plugin_build],
        ]
        for step in steps:
            result = run(step)
            if result.returncode != 0:
                raise AssertionError(f"{' '.join(step)} failed:\n{result.stdout}\n{result.stderr}")
        cls.hazsim = os.path.join(cls.prefix, "bin", "hazsim")
        cls.plugin = os.path.join(cls.plugin_build, "libgreedy_planner.so")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def scenario(self, slack="0"):
        """The example scenario without perception caches and with few runs."""
        with open(os.path.join(ROOT, "examples", "greedy_planner", "school.toml"), encoding="utf-8") as handle:
            text = handle.read()
        text = text.replace("runs = 1000", "runs = 60")
        text = text.replace('["no-sensor", "vision", "VL-10", "oracle"]', '["no-sensor", "oracle"]')
        text = text.replace("slack = 0 ", f"slack = {slack} ")
        path = os.path.join(self.directory.name, f"school-{slack}.toml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        return path

    def test_the_installed_hazsim_runs_the_plugged_in_planner(self):
        out = os.path.join(self.directory.name, "out")
        result = run([self.hazsim, "sweep", self.scenario(), "--plugin", self.plugin, "--out", out, "--quiet"])
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            rows = handle.read().splitlines()
        self.assertEqual(rows[0], "planner,modality,tau,runs,successes,rate,ci_low,ci_high,vision_source")
        greedy = [row for row in rows if row.startswith("greedy,")]
        self.assertEqual(len(greedy), 8)  # two modalities × four τ
        self.assertTrue(all(row.split(",")[3] == "60" for row in greedy))

    def test_its_parameters_are_checked_with_the_scenario_line(self):
        scenario = self.scenario(slack="-1")
        with open(scenario, encoding="utf-8") as handle:
            line = next(i for i, text in enumerate(handle, 1) if text.startswith("slack ="))
        result = run([self.hazsim, "sweep", scenario, "--plugin", self.plugin, "--out", self.directory.name])
        self.assertEqual(result.returncode, 2)
        self.assertIn(f"line {line} (planners[1].slack): must lie in 0..1000", result.stderr)

    def test_without_the_plugin_the_planner_is_unknown(self):
        result = run([self.hazsim, "sweep", self.scenario(), "--out", self.directory.name])
        self.assertEqual(result.returncode, 2)
        self.assertTrue(re.search(r"unknown planner 'greedy' \(known: risk-aware, shortest-path\)", result.stderr),
                        result.stderr)

    def test_a_library_without_the_entry_point_is_refused(self):
        result = run([self.hazsim, "sweep", self.scenario(), "--plugin", "/lib/x86_64-linux-gnu/libm.so.6"])
        self.assertEqual(result.returncode, 2)
        self.assertIn("not a hazsim plug-in (no symbol hazsim_register_planners)", result.stderr)


if __name__ == "__main__":
    unittest.main()
