"""examples/notebooks/first-study.ipynb, executed as a user would with Debian's
`jupyter nbconvert --execute`: every cell runs without an error, the sweep's table is shown, and
the paired plot is drawn. (In tests/python/: it needs the Python module, which a sanitizer build lacks.)"""

import os
import subprocess
import tempfile
import unittest

import nbformat

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NOTEBOOK = os.path.join(ROOT, "examples", "notebooks", "first-study.ipynb")


class FirstStudyNotebook(unittest.TestCase):
    def test_the_notebook_executes_and_draws_the_paired_plot(self):
        with tempfile.TemporaryDirectory() as directory:
            executed = os.path.join(directory, "executed.ipynb")
            # The kernel finds hazsim as this test does (its PYTHONPATH, made absolute: the kernel runs elsewhere).
            paths = [os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
            environment = dict(os.environ, PYDEVD_DISABLE_FILE_VALIDATION="1", PYTHONPATH=os.pathsep.join(paths))
            done = subprocess.run(["jupyter", "nbconvert", "--to", "notebook", "--execute", NOTEBOOK, "--output",
                                   executed], capture_output=True, text=True, env=environment, cwd=directory)
            self.assertEqual(done.returncode, 0, done.stderr[-3000:])
            notebook = nbformat.read(executed, as_version=4)
        outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.outputs]
        self.assertEqual([output for output in outputs if output.output_type == "error"], [])
        tables = [output["data"]["text/html"] for output in outputs if "text/html" in output.get("data", {})]
        self.assertEqual(len(tables), 1)
        self.assertEqual(tables[0].count("<tr") - 1, 3 * 4)  # three cells at four τ, below the header row
        images = [output for output in outputs if "image/png" in output.get("data", {})]
        self.assertEqual(len(images), 1)


if __name__ == "__main__":
    unittest.main()
