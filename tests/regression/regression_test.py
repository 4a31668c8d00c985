"""Regression sweeps with frozen reference results (after OpenMC's regression suite), on the real
data and the real perception caches, compared EXACTLY with the files in tests/regression/:

- the paper's experiment, scenarios/iros22.toml, at 200 runs per cell: iros22_200.csv;
- every built-in planner (tests/regression/every_planner.toml: risk-aware, shortest-path by hops
  and by length, hindsight, spatial, pomcp) on iros22's worlds: every_planner.csv;
- the inputs beside the results: each sweep's resolved scenario (results.h5 `@scenario_resolved`,
  what the sweep's inputs key hashes) as iros22_resolved.json and every_planner_resolved.json,
  with the data directory written as "@data", and the scenario's path and its text's hash left out
  (a comment is not a setting).

Any change of a success count, or of a resolved setting, is a change of meaning. After an
intended one (a new vision calibration, a new planner rule, a new scenario key), rewrite the
references and commit them with the reason:

    HAZSIM_UPDATE_REFERENCE=1 ctest --test-dir build -R regression

The perception caches are built under <build>/regression/ (the language cache takes about a
minute on 2 cores the first time) and reused while their inputs are unchanged.
"""
import csv
import io
import json
import os
import subprocess
import unittest

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
WORK = os.path.join(os.path.dirname(HAZSIM), "regression")
REFERENCES = os.path.join(ROOT, "tests", "regression")
COLUMNS = ["planner", "modality", "tau", "runs", "successes"]
UPDATE = os.environ.get("HAZSIM_UPDATE_REFERENCE") == "1"


def hazsim(*arguments):
    environment = dict(os.environ, HAZSIM_RESULTS=WORK)
    result = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=environment, cwd=ROOT)
    if result.returncode != 0:
        raise AssertionError(f"hazsim {' '.join(arguments)} failed ({result.returncode}):\n{result.stderr}")
    return result.stdout


def counts(text):
    return [{column: row[column] for column in COLUMNS} for row in csv.DictReader(io.StringIO(text))]


def resolved_scenario(results):
    """The resolved scenario of a results.h5, free of where this machine keeps things."""
    data = hazsim("data", "locate").split("\t")[0]
    with h5py.File(results, "r") as f:
        text = f.attrs["scenario_resolved"]
    document = json.loads(text.replace(data, "@data"))
    document.pop("file")  # the path the scenario was given by
    document.pop("sha256")  # of its text, comments included: not a setting
    return document


class Regression(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        hazsim("perceive", "language")
        hazsim("perceive", "vision")

    def sweep(self, scenario, name, *extra):
        out = os.path.join(WORK, name)
        hazsim("sweep", scenario, "--out", out, "--records", "none", "--restart", "--quiet", *extra)
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            measured = counts(handle.read())
        return measured, resolved_scenario(os.path.join(out, "results.h5"))

    def compare(self, name, measured, resolved):
        counts_file = os.path.join(REFERENCES, f"{name}.csv")
        resolved_file = os.path.join(REFERENCES, f"{name}_resolved.json")
        if UPDATE:
            with open(counts_file, "w", encoding="utf-8", newline="") as handle:
                writer = csv.DictWriter(handle, fieldnames=COLUMNS, lineterminator="\n")
                writer.writeheader()
                writer.writerows(measured)
            with open(resolved_file, "w", encoding="utf-8") as handle:
                json.dump(resolved, handle, indent=1, ensure_ascii=False)
                handle.write("\n")
            self.skipTest(f"references rewritten: {counts_file}, {resolved_file}")
        with open(counts_file, encoding="utf-8") as handle:
            reference = counts(handle.read())
        self.assertEqual(len(measured), len(reference), "the cells differ from the reference's")
        differences = [f"{m['planner']}/{m['modality']}/τ={m['tau']}: {r['successes']} → {m['successes']}"
                       for m, r in zip(measured, reference) if m != r]
        self.assertEqual(differences, [], f"success counts differ from {counts_file} "
                         "(if intended: HAZSIM_UPDATE_REFERENCE=1 ctest -R regression, and say why in the commit)")
        with open(resolved_file, encoding="utf-8") as handle:
            self.assertEqual(resolved, json.load(handle), f"the resolved scenario differs from {resolved_file}")

    def test_the_papers_experiment_matches_its_references(self):
        self.compare("iros22_200", *self.sweep("scenarios/iros22.toml", "iros22", "--runs", "200"))

    def test_every_built_in_planner_matches_its_references(self):
        self.compare("every_planner", *self.sweep("tests/regression/every_planner.toml", "every_planner"))


if __name__ == "__main__":
    unittest.main()
