"""`python3 -m pip install .` from the checkout into a fresh venv, without a package index: hazsim's
own build backend (tools/pip/hazsim_build.py) packs the library, the CLI and the module into a
wheel. Installed, `hazsim` runs from the venv's bin/ and `import hazsim` works without PYTHONPATH,
and a sweep from the installed module gives the checkout's CLI bytes."""

import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

SCENARIO = """extends = "{base}"
name = "pip-check"
runs = 30
taus = [2, 4]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "oracle"]
"""


class PipInstall(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory(prefix="hazsim-pip-")
        cls.venv = os.path.join(cls.directory.name, "venv")
        # Debian's numpy and pandas are the package's dependencies: a venv that sees them.
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", cls.venv], check=True)
        # The built tree, packed as it is: no second build, and no build while other tests run.
        environment = dict(os.environ, HAZSIM_BUILD_DIR=os.path.dirname(CLI), HAZSIM_WHEEL_AS_BUILT="1")
        environment.pop("PYTHONPATH", None)
        cls.installed = subprocess.run([os.path.join(cls.venv, "bin", "python"), "-m", "pip", "install", "--no-index",
                                        ROOT], capture_output=True, text=True, env=environment, cwd=cls.directory.name)
        located = subprocess.run([CLI, "data", "locate"], capture_output=True, text=True)
        cls.environment = {key: value for key, value in os.environ.items()
                           if key not in ("PYTHONPATH", "LD_LIBRARY_PATH", "HAZSIM_RESULTS")}
        cls.environment["HAZSIM_DATA"] = located.stdout.split("\t")[0].strip()

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def run_in_venv(self, command):
        return subprocess.run(command, capture_output=True, text=True, env=self.environment, cwd=self.directory.name)

    def test_pip_installs_the_package_the_library_and_the_cli(self):
        self.assertEqual(self.installed.returncode, 0, self.installed.stderr[-3000:])
        version = self.run_in_venv([os.path.join(self.venv, "bin", "hazsim"), "--version"])
        self.assertEqual(version.returncode, 0, version.stderr)
        self.assertTrue(version.stdout.startswith("hazsim 0."))
        imported = self.run_in_venv([os.path.join(self.venv, "bin", "python"), "-c",
                                     "import hazsim; print(hazsim.__file__)"])
        self.assertEqual(imported.returncode, 0, imported.stderr)
        self.assertTrue(imported.stdout.strip().startswith(os.path.join(self.venv, "lib")), imported.stdout)
        for shipped in ["scenarios/iros22.toml", "analysis/plot_success_rate.py", "docs/semantics.md",
                        "tools/import_dataset.py", "tools/igraph_pickle_to_map.py", "tools/pickle_tool.py"]:
            self.assertTrue(os.path.isfile(os.path.join(self.venv, "share", "hazsim", shipped)), shipped)

    def test_the_installed_cli_runs_python_planners_with_the_installed_package(self):
        self.assertEqual(self.installed.returncode, 0, self.installed.stderr[-3000:])
        planners = os.path.join(self.directory.name, "venv_planners.py")
        with open(planners, "w", encoding="utf-8") as handle:
            handle.write("import hazsim\n"
                         "class Stay(hazsim.Planner):\n"
                         "    def next_vertex(self, query):\n"
                         "        return hazsim.NO_VERTEX\n"
                         "hazsim.register_planner('venv-gives-up', Stay, description=hazsim.__file__)\n")
        listed = self.run_in_venv([os.path.join(self.venv, "bin", "hazsim"), "planners", "--python", planners])
        self.assertEqual(listed.returncode, 0, listed.stderr)
        self.assertIn("venv-gives-up", listed.stdout)
        self.assertIn(os.path.join(self.venv, "lib"), listed.stdout)  # the venv's package, not the checkout's

    def test_a_sweep_of_the_installed_module_is_the_checkouts_cli_sweep_byte_for_byte(self):
        self.assertEqual(self.installed.returncode, 0, self.installed.stderr[-3000:])
        scenario = os.path.join(self.directory.name, "pip-check.toml")
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(SCENARIO.format(base=os.path.join(self.venv, "share", "hazsim", "scenarios", "iros22.toml")))
        installed_out = os.path.join(self.directory.name, "installed")
        swept = self.run_in_venv([os.path.join(self.venv, "bin", "python"), "-c",
                                  f"import hazsim; hazsim.sweep(hazsim.load_scenario({scenario!r}), "
                                  f"threads=2, out={installed_out!r})"])
        self.assertEqual(swept.returncode, 0, swept.stderr)
        checkout_out = os.path.join(self.directory.name, "checkout")
        cli = self.run_in_venv([CLI, "sweep", scenario, "--out", checkout_out, "--threads", "2", "--quiet"])
        self.assertEqual(cli.returncode, 0, cli.stderr)
        for name in ["results.h5", "summary.csv"]:
            with open(os.path.join(installed_out, name), "rb") as a, open(os.path.join(checkout_out, name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)


if __name__ == "__main__":
    unittest.main()
