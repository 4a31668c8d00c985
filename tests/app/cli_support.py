"""What the command-line tests in tests/app/ share: where hazsim is, running it with an expected
exit status, a temporary directory per test, and planners that need no perception cache."""

import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))


def run_hazsim(*arguments, status=0, env=None):
    """hazsim with these arguments; an AssertionError with its stderr unless it exits with `status`."""
    done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=env)
    if done.returncode != status:
        raise AssertionError(f"hazsim {' '.join(arguments)}: status {done.returncode}\n{done.stderr}")
    return done


def planners_without_perception(metric, runs=60):
    """Scenario keys for a quick sweep: risk-aware with the modalities that read no perception
    cache, and the shortest-path baseline with `metric` ("hops" on a map without lengths)."""
    return f"""
runs = {runs}

[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
metric = "{metric}"
modalities = ["no-sensor"]
"""


class TemporaryDirectoryTest(unittest.TestCase):
    """A fresh directory per test, removed after it; `self.path(name)` is a file in it."""

    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.addCleanup(self.directory.cleanup)

    def path(self, name):
        return os.path.join(self.directory.name, name)
