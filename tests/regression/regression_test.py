"""Regression sweep with frozen reference results (after OpenMC's regression suite): the paper's
experiment, scenarios/iros22.toml, at 200 runs per cell on the real data and the real perception
caches, compared cell by cell and EXACTLY with tests/regression/iros22_200.csv.

Any change of a success count is a change of meaning. After an intended one (a new vision
calibration, a new planner rule), rewrite the reference and commit it with the reason:

    HAZSIM_UPDATE_REFERENCE=1 ctest --test-dir build -R regression

The perception caches are built under <build>/regression/ (the language cache takes about a
minute on 2 cores the first time) and reused while their inputs are unchanged.
"""
import csv
import io
import os
import subprocess
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
WORK = os.path.join(os.path.dirname(HAZSIM), "regression")
REFERENCE = os.path.join(ROOT, "tests", "regression", "iros22_200.csv")
COLUMNS = ["planner", "modality", "tau", "runs", "successes"]
RUNS = 200


def hazsim(*arguments):
    environment = dict(os.environ, HAZSIM_RESULTS=WORK)
    result = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=environment, cwd=ROOT)
    if result.returncode != 0:
        raise AssertionError(f"hazsim {' '.join(arguments)} failed ({result.returncode}):\n{result.stderr}")
    return result.stdout


def counts(text):
    return [{column: row[column] for column in COLUMNS} for row in csv.DictReader(io.StringIO(text))]


class Iros22Regression(unittest.TestCase):
    def test_per_cell_success_counts_match_the_reference(self):
        hazsim("perceive", "language")
        hazsim("perceive", "vision")
        out = os.path.join(WORK, "iros22")
        hazsim("sweep", "scenarios/iros22.toml", "--out", out, "--runs", str(RUNS), "--records", "none", "--restart",
               "--quiet")
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            measured = counts(handle.read())
        if os.environ.get("HAZSIM_UPDATE_REFERENCE") == "1":
            with open(REFERENCE, "w", encoding="utf-8", newline="") as handle:
                writer = csv.DictWriter(handle, fieldnames=COLUMNS, lineterminator="\n")
                writer.writeheader()
                writer.writerows(measured)
            self.skipTest(f"reference rewritten: {REFERENCE}")
        with open(REFERENCE, encoding="utf-8") as handle:
            reference = counts(handle.read())
        self.assertEqual(len(measured), len(reference), "the cells differ from the reference's")
        differences = [f"{m['planner']}/{m['modality']}/τ={m['tau']}: {r['successes']} → {m['successes']}"
                       for m, r in zip(measured, reference) if m != r]
        self.assertEqual(differences, [], "success counts differ from tests/regression/iros22_200.csv "
                         "(if intended: HAZSIM_UPDATE_REFERENCE=1 ctest -R regression, and say why in the commit)")


if __name__ == "__main__":
    unittest.main()
