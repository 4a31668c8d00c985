"""The sums of mission times and path lengths in results.h5 (docs/semantics.md §6.1) are exact
sums rounded once: each equals Python's math.fsum of the cell's records (correctly rounded, an
independent implementation), whatever the block size, and the means are those sums over the runs.
A running double sum of the same records differs from them in some cells, so the check can fail."""

import math
import os
import subprocess
import tempfile
import unittest

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

SCENARIO = """
runs = 300

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor"]
"""


class ExactSums(unittest.TestCase):
    def test_every_sum_is_the_correctly_rounded_sum_of_its_records(self):
        with tempfile.TemporaryDirectory() as directory:
            scenario = os.path.join(directory, "sums.toml")
            base = os.path.join(ROOT, "scenarios", "iros22-kitchen-fire.toml")
            with open(scenario, "w", encoding="utf-8") as handle:
                handle.write(f'extends = "{base}"\n{SCENARIO}')
            running_differs = 0
            for block_runs in ("7", "300"):
                out = os.path.join(directory, "blocks-" + block_runs)
                done = subprocess.run([HAZSIM, "sweep", scenario, "--out", out, "--block-runs", block_runs, "--quiet"],
                                      capture_output=True, text=True, env=dict(os.environ, HAZSIM_RESULTS=directory))
                self.assertEqual(done.returncode, 0, done.stderr)
                with h5py.File(os.path.join(out, "results.h5"), "r") as results:
                    runs = results["cells/runs"][()]
                    for name, mean in (("time", "mean_time"), ("path_length", "mean_path_length")):
                        records = results["runs/" + name][()]
                        sums = results["cells/" + name][()]
                        means = results["cells/" + mean][()]
                        for cell in range(records.shape[1]):
                            values = records[:, cell].tolist()
                            exact = math.fsum(values)
                            self.assertEqual(float(sums[cell]), exact, f"{name}, cell {cell}, blocks of {block_runs}")
                            self.assertEqual(float(means[cell]), exact / int(runs[cell]))
                            running = 0.0
                            for value in values:
                                running += value
                            running_differs += running != exact
            self.assertGreater(running_differs, 0, "no cell where a running sum is off: the check tells nothing")


if __name__ == "__main__":
    unittest.main()
