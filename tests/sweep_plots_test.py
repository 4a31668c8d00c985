"""analysis/plot_success_rate.py and analysis/plot_map.py on a real (small) sweep of the school
(the perception plots are tested in analysis_plots_test.py)."""

import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
PYTHON = "/usr/bin/python3"


def run(command):
    return subprocess.run(command, capture_output=True, text=True)


class SweepPlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        with open(os.path.join(ROOT, "scenarios", "iros22.toml"), encoding="utf-8") as handle:
            text = handle.read()
        # No perception caches needed: the knowledge modalities and no sensing.
        start = text.index("modalities = [", text.index('name = "risk-aware"'))
        end = text.index("]", start) + 1
        text = text[:start] + 'modalities = ["no-sensor", "full-knowledge", "oracle"]' + text[end:]
        text = text.replace("runs = 1000", "runs = 80")
        cls.scenario = os.path.join(cls.directory.name, "small.toml")
        with open(cls.scenario, "w", encoding="utf-8") as handle:
            handle.write(text)
        cls.out = os.path.join(cls.directory.name, "out")
        result = run([HAZSIM, "sweep", cls.scenario, "--out", cls.out, "--quiet"])
        if result.returncode != 0:
            raise AssertionError(result.stderr)
        cls.trace = os.path.join(cls.directory.name, "trace.json")
        result = run([HAZSIM, "run", cls.scenario, "--planner", "risk-aware", "--modality", "oracle", "--tau", "3",
                      "--run", "5", "--json", cls.trace])
        if result.returncode != 0:
            raise AssertionError(result.stderr)

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def test_success_rate_figure(self):
        png = os.path.join(self.directory.name, "rate.png")
        result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_success_rate.py"),
                      os.path.join(self.out, "results.h5"), "--out", png])
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(png, "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(png), 20000)

    def test_map_figure(self):
        png = os.path.join(self.directory.name, "map.png")
        result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_map.py"), self.trace, "--out", png])
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertGreater(os.path.getsize(png), 20000)

    def test_foreign_files_are_one_line_errors(self):
        result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_success_rate.py"), self.trace])
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
        result = run([PYTHON, os.path.join(ROOT, "analysis", "plot_map.py"), os.path.join(self.out, "summary.csv")])
        self.assertEqual(result.returncode, 2)
        self.assertIn("summary.csv", result.stderr)


if __name__ == "__main__":
    unittest.main()
