"""The bad-input catalogue: every file under tests/app/bad_inputs/ beside its NAME.expect.

An .expect file holds
    args: the hazsim arguments, with {input} for the case file, {here} for its directory (where
          helper files such as a scenario naming the case lie) and {out} for an empty directory
    error: text the one-line message must contain
For every case hazsim must exit with status 2, print nothing on stdout and exactly one line on
stderr ("hazsim: error: …" containing the expected text), leave the case file unchanged and create
nothing — neither under {out} nor in the results directory.

The binary cases (pickles, HDF5 files) are not committed: each run copies the catalogue into a
temporary directory and writes them there with bad_inputs/make_cases.py.
"""

import hashlib
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest

CATALOGUE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_inputs")
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(os.path.dirname(CATALOGUE), "..", "build", "hazsim"))


def cases(catalogue):
    for directory, _, files in sorted(os.walk(catalogue)):
        for name in sorted(files):
            if name.endswith(".expect"):
                yield os.path.join(directory, name)


def read_expectation(path):
    fields = {}
    with open(path, encoding="utf-8") as stream:
        for line in stream:
            if line.strip():
                key, _, value = line.partition(":")
                fields[key.strip()] = value.strip()
    return fields["args"], fields["error"]


def digest(path):
    with open(path, "rb") as stream:
        return hashlib.sha256(stream.read()).hexdigest()


def listing(directory):
    return sorted(os.path.relpath(os.path.join(root, name), directory)
                  for root, _, names in os.walk(directory) for name in names)


class BadInputCatalogueTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.workspace = tempfile.TemporaryDirectory()
        cls.catalogue = os.path.join(cls.workspace.name, "bad_inputs")
        shutil.copytree(CATALOGUE, cls.catalogue, ignore=shutil.ignore_patterns("__pycache__"))
        subprocess.run([sys.executable, os.path.join(CATALOGUE, "make_cases.py"), cls.catalogue], check=True)

    @classmethod
    def tearDownClass(cls):
        cls.workspace.cleanup()

    def test_catalogue_is_large_enough(self):
        self.assertGreaterEqual(len(list(cases(CATALOGUE))), 90)

    def test_every_case_fails_cleanly(self):
        for expect in cases(self.catalogue):
            case = expect[: -len(".expect")]
            with self.subTest(case=os.path.relpath(case, self.catalogue)):
                self.assertTrue(os.path.exists(case), f"{case} is missing")
                args_template, error = read_expectation(expect)
                with tempfile.TemporaryDirectory() as out, tempfile.TemporaryDirectory() as results:
                    args = [arg.replace("{input}", case).replace("{here}", os.path.dirname(case)).replace("{out}", out)
                            for arg in shlex.split(args_template)]
                    before = digest(case)
                    environment = dict(os.environ, HAZSIM_RESULTS=results)
                    run = subprocess.run([HAZSIM, *args], capture_output=True, text=True, env=environment,
                                         timeout=120)
                    self.assertEqual(run.returncode, 2, run.stderr)
                    self.assertEqual(run.stdout, "")
                    lines = run.stderr.splitlines()
                    self.assertEqual(len(lines), 1, run.stderr)
                    self.assertTrue(lines[0].startswith("hazsim: error: "), lines[0])
                    self.assertIn(error, lines[0])
                    self.assertEqual(digest(case), before, "the input was modified")
                    self.assertEqual(listing(out), [], "output was created")
                    self.assertEqual(listing(results), [], "results were created")


if __name__ == "__main__":
    unittest.main()
