"""`hazsim sweep --precision H` (docs/semantics.md §6.1, §6.4) from the command line: every cell
stops once its anytime-valid interval is within H of its rate on each side; results.h5 is the same
bytes on 1 and 2 threads, on 3 MPI ranks, and after a SIGKILL and --resume; a stopped cell's skipped runs are end
code 255 and count nowhere; summary.csv's cs_low/cs_high are the intervals that decided it, and
summary.md and the command say what the target cost against the fixed design."""

import csv
import filecmp
import os
import shutil
import subprocess
import tempfile
import unittest

import h5py
import numpy

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
TARGET = "0.06"

SCENARIO = """
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
"""


class PrecisionSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.scenario = os.path.join(cls.directory.name, "precise.toml")
        with open(cls.scenario, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{os.path.join(ROOT, "scenarios", "iros22.toml")}"\nname = "precise"\n' + SCENARIO)
        cls.one = cls.sweep("one", "--threads", "1")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def run_hazsim(cls, *arguments, environment=None, status=0):
        done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True,
                              env=dict(os.environ, **(environment or {})))
        if done.returncode != status:
            raise AssertionError(f"hazsim {' '.join(arguments)}: status {done.returncode}\n{done.stderr}")
        return done

    @classmethod
    def sweep(cls, name, *options, environment=None, status=0):
        out = os.path.join(cls.directory.name, name)
        cls.run_hazsim("sweep", cls.scenario, "--precision", TARGET, "--block-runs", "40", "--out", out, "--quiet",
                       *options, environment=environment, status=status)
        return out

    def test_every_cell_meets_the_target_and_skipped_runs_are_end_255(self):
        with h5py.File(os.path.join(self.one, "results.h5"), "r") as results:
            runs = results["cells/runs"][:]
            end, success = results["runs/end"][:], results["runs/success"][:]
            self.assertEqual(end.shape[0], results.attrs["runs"])
        with open(os.path.join(self.one, "summary.csv"), encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
        self.assertEqual(len(rows), len(runs))
        for c, row in enumerate(rows):
            self.assertEqual(int(row["runs"]), runs[c])
            self.assertTrue((end[runs[c]:, c] == 255).all() and (end[:runs[c], c] != 255).all())
            self.assertEqual(success[:runs[c], c].sum(), int(row["successes"]))
            rate = float(row["rate"])
            if runs[c] < end.shape[0]:  # stopped early: the target was met
                self.assertLessEqual(max(rate - float(row["cs_low"]), float(row["cs_high"]) - rate), float(TARGET))
        self.assertGreater(len(set(runs)), 1)  # the cells stopped at different runs
        with open(os.path.join(self.one, "summary.md"), encoding="utf-8") as handle:
            summary = handle.read()
        self.assertIn(f"**precision target ±{TARGET}**", summary)
        self.assertIn(f"{runs.sum()} missions in all", summary)

    def test_the_same_bytes_on_two_threads_and_after_a_kill_and_a_resume(self):
        two = self.sweep("two", "--threads", "2")
        self.assertTrue(filecmp.cmp(os.path.join(self.one, "results.h5"), os.path.join(two, "results.h5"),
                                    shallow=False))
        killed = self.sweep("killed", "--threads", "2", environment={"HAZSIM_TEST_KILL_AT": "block-committed:3"},
                            status=-9)
        self.assertTrue(os.path.exists(os.path.join(killed, "sweep.journal")))
        self.sweep("killed", "--threads", "2", "--resume")
        for name in ("results.h5", "summary.csv", "summary.md"):
            self.assertTrue(filecmp.cmp(os.path.join(self.one, name), os.path.join(killed, name), shallow=False), name)

    def test_the_command_reports_the_cost_against_the_fixed_design(self):
        out = os.path.join(self.directory.name, "printed")
        printed = self.run_hazsim("sweep", self.scenario, "--precision", TARGET, "--out", out, "--quiet").stdout
        self.assertRegex(printed, rf"precision ±{TARGET}: \d+ missions, against \d+ for the fixed design of the same "
                                  r"worst-case half-width \(\d+ runs per cell\)")

    def test_mistakes_are_one_line(self):
        for options, message in [(["--precision", "0.7"], "--precision 0.7: a half-width must lie in (0, 0.5)"),
                                 (["--precision", "0.05", "--runs", "10"], "--runs with a precision target"),
                                 (["--max-runs", "10"], "--max-runs caps a precision target's runs")]:
            out = os.path.join(self.directory.name, "never")
            done = self.run_hazsim("sweep", self.scenario, "--out", out, *options, status=2)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
            self.assertIn(message, done.stderr)
            self.assertFalse(os.path.exists(out))

    def mpirun(self, ranks, name, *options, environment=None):
        out = os.path.join(self.directory.name, name)
        done = subprocess.run(["env", "OMP_NUM_THREADS=1", *[f"{k}={v}" for k, v in (environment or {}).items()],
                               "mpirun", "--oversubscribe", "--allow-run-as-root", "-np", str(ranks), HAZSIM, "sweep",
                               self.scenario, "--precision", TARGET, "--block-runs", "40", "--out", out, "--quiet",
                               *options], capture_output=True, text=True)
        return out, done

    def test_mpi_ranks_give_the_bytes_of_one_process_and_resume_a_killed_job(self):
        if "MPI: on" not in self.run_hazsim("--version").stdout or not shutil.which("mpirun"):
            self.skipTest("an MPI build and mpirun are needed")
        # Which cells a block runs is decided from the blocks before it, sent with the block.
        out, done = self.mpirun(3, "mpi")
        self.assertEqual(done.returncode, 0, done.stderr)
        for name in ("results.h5", "summary.csv", "summary.md"):
            self.assertTrue(filecmp.cmp(os.path.join(self.one, name), os.path.join(out, name), shallow=False), name)
        out, done = self.mpirun(3, "mpi-killed", environment={"HAZSIM_TEST_KILL_AT": "block-committed:4"})
        self.assertNotEqual(done.returncode, 0)
        out, done = self.mpirun(2, "mpi-killed", "--resume")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertTrue(filecmp.cmp(os.path.join(self.one, "results.h5"), os.path.join(out, "results.h5"),
                                    shallow=False))


if __name__ == "__main__":
    unittest.main()
