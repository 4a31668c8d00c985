"""`hazsim sweep --compare A=B` (docs/semantics.md §6.5) from the command line: the two cells of a
comparison run until the anytime-valid interval of their paired difference excludes 0, every other
cell runs every run; comparisons.csv and summary.md's "Comparisons" give the decision, the paired
runs and the interval, which match the runs in results.h5; the scenario key `compare` and the
option give the same results; the bytes are the same on 1 and 2 threads, on 3 MPI ranks and after
a SIGKILL and --resume; mistakes are one line."""

import csv
import filecmp
import os
import shutil
import subprocess
import tempfile
import unittest

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
COMPARE = "risk-aware/oracle=shortest-path/no-sensor"
RUNS = "800"

PLANNERS = """
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
"""


class ComparisonSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.scenario = cls.write("compared.toml", "")
        cls.one = cls.sweep("one", "--threads", "1")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def write(cls, name, keys):
        path = os.path.join(cls.directory.name, name)
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{os.path.join(ROOT, "scenarios", "iros22.toml")}"\nname = "compared"\n{keys}'
                         + PLANNERS)
        return path

    @classmethod
    def run_hazsim(cls, *arguments, environment=None, status=0):
        done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True,
                              env=dict(os.environ, **(environment or {})))
        if done.returncode != status:
            raise AssertionError(f"hazsim {' '.join(arguments)}: status {done.returncode}\n{done.stderr}")
        return done

    @classmethod
    def sweep(cls, name, *options, scenario=None, compare=True, environment=None, status=0):
        out = os.path.join(cls.directory.name, name)
        cls.run_hazsim("sweep", scenario or cls.scenario, *(["--compare", COMPARE] if compare else []), "--runs", RUNS,
                       "--block-runs", "40", "--out", out, "--quiet", *options, environment=environment,
                       status=status)
        return out

    def comparisons(self, directory):
        with open(os.path.join(directory, "comparisons.csv"), encoding="utf-8") as handle:
            return list(csv.DictReader(handle))

    def test_the_decisions_are_those_of_the_runs_in_results_h5(self):
        with h5py.File(os.path.join(self.one, "results.h5"), "r") as results:
            planner = [p.decode() for p in results["cells/planner"][:]]
            modality = [m.decode() for m in results["cells/modality"][:]]
            tau = results["cells/tau"][:]
            runs = results["cells/runs"][:]
            end, success = results["runs/end"][:], results["runs/success"][:]
        names = [f"{p}/{m}" for p, m in zip(planner, modality)]
        rows = self.comparisons(self.one)
        self.assertEqual(len(rows), len(set(tau)))  # one per τ
        compared = set()
        for row in rows:
            a = names.index(row["cell"]) + list(tau[names.index(row["cell"]):]).index(int(row["tau"]))
            b = names.index(row["against"]) + list(tau[names.index(row["against"]):]).index(int(row["tau"]))
            compared |= {a, b}
            both_ran = (end[:, a] != 255) & (end[:, b] != 255)
            self.assertEqual(int(row["runs"]), both_ran.sum())
            self.assertEqual(int(row["only_cell"]), ((success[:, a] == 1) & (success[:, b] == 0) & both_ran).sum())
            self.assertEqual(int(row["only_against"]), ((success[:, a] == 0) & (success[:, b] == 1) & both_ran).sum())
            low, high, difference = float(row["cs_low"]), float(row["cs_high"]), float(row["difference"])
            self.assertLessEqual(low, difference)
            self.assertGreaterEqual(high, difference)
            decision = "higher" if low > 0 else "lower" if high < 0 else "undecided at the run cap"
            self.assertEqual(row["decision"], decision)
            if decision != "undecided at the run cap":
                self.assertLess(int(row["runs"]), int(RUNS))  # decided, it stopped its cells
        for c in range(len(names)):
            if c not in compared:  # no target: every run
                self.assertEqual(runs[c], int(RUNS), names[c])
        # The oracle knows every danger: it escapes more often than the blind shortest path, and
        # that was known long before the cap.
        self.assertIn("higher", [row["decision"] for row in rows])
        with open(os.path.join(self.one, "summary.md"), encoding="utf-8") as handle:
            summary = handle.read()
        self.assertIn("## Comparisons", summary)
        self.assertIn("**sequential comparisons**", summary)

    def test_the_key_gives_what_the_option_gives(self):
        keyed = self.write("keyed.toml", f'compare = ["{COMPARE}"]\n')
        out = self.sweep("keyed", "--threads", "2", scenario=keyed, compare=False)
        self.assertEqual(self.comparisons(out), self.comparisons(self.one))
        self.assertTrue(filecmp.cmp(os.path.join(self.one, "summary.csv"), os.path.join(out, "summary.csv"),
                                    shallow=False))

    def test_the_same_bytes_on_two_threads_and_after_a_kill_and_a_resume(self):
        two = self.sweep("two", "--threads", "2")
        self.assertTrue(filecmp.cmp(os.path.join(self.one, "results.h5"), os.path.join(two, "results.h5"),
                                    shallow=False))
        killed = self.sweep("killed", "--threads", "2", environment={"HAZSIM_TEST_KILL_AT": "block-committed:3"},
                            status=-9)
        self.assertTrue(os.path.exists(os.path.join(killed, "sweep.journal")))
        self.sweep("killed", "--threads", "2", "--resume")
        for name in ("results.h5", "summary.csv", "summary.md", "comparisons.csv"):
            self.assertTrue(filecmp.cmp(os.path.join(self.one, name), os.path.join(killed, name), shallow=False), name)

    def test_mpi_ranks_give_the_bytes_of_one_process(self):
        if "MPI: on" not in self.run_hazsim("--version").stdout or not shutil.which("mpirun"):
            self.skipTest("an MPI build and mpirun are needed")
        out = os.path.join(self.directory.name, "mpi")
        done = subprocess.run(["env", "OMP_NUM_THREADS=1", "mpirun", "--oversubscribe", "--allow-run-as-root", "-np",
                               "3", HAZSIM, "sweep", self.scenario, "--compare", COMPARE, "--runs", RUNS,
                               "--block-runs", "40", "--out", out, "--quiet"], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        for name in ("results.h5", "summary.csv", "summary.md", "comparisons.csv"):
            self.assertTrue(filecmp.cmp(os.path.join(self.one, name), os.path.join(out, name), shallow=False), name)

    def test_mistakes_are_one_line(self):
        for options, message in [(["--compare", "nobody=shortest-path"], "no planner is labelled 'nobody'"),
                                 (["--compare", "risk-aware"], "'risk-aware' is no comparison: write A=B"),
                                 (["--compare", "baseline", "--baseline", ""], "and no baseline is named")]:
            out = os.path.join(self.directory.name, "never")
            done = self.run_hazsim("sweep", self.scenario, "--out", out, *options, status=2)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
            self.assertIn(message, done.stderr)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
