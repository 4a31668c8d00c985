"""Every ```python example of docs/python.md, run in order as one script (with the module from
the build and a surrogate vision cache): the guide's examples work, and their assertions — a Python
shortest-path gives the built-in's missions, an Env stepped with risk-aware choices is the sweep's
run — hold."""

import os
import re
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))


def examples(markdown):
    return re.findall(r"^```python\n(.*?)^```$", markdown, flags=re.MULTILINE | re.DOTALL)


class PythonGuideExamples(unittest.TestCase):
    def test_every_example_runs(self):
        with open(os.path.join(ROOT, "docs", "python.md"), encoding="utf-8") as handle:
            blocks = examples(handle.read())
        self.assertGreaterEqual(len(blocks), 5)
        with tempfile.TemporaryDirectory() as results:
            environment = dict(os.environ, HAZSIM_RESULTS=results)
            made = subprocess.run([HAZSIM, "perceive", "vision"], capture_output=True, text=True, env=environment)
            self.assertEqual(made.returncode, 0, made.stderr)
            script = os.path.join(results, "guide.py")
            with open(script, "w", encoding="utf-8") as handle:
                handle.write("\n\n".join(blocks))
            ran = subprocess.run(["/usr/bin/python3", script], capture_output=True, text=True, env=environment,
                                 cwd=ROOT)
            self.assertEqual(ran.returncode, 0, ran.stdout + ran.stderr)
            self.assertIn("<hazsim.Scenario 'iros22': 16 cells × 60 runs>", ran.stdout)


if __name__ == "__main__":
    unittest.main()
