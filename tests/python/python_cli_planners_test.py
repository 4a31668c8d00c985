"""Python planners on the command line: `--python FILE.py` on sweep, run, study and planners, the
scenario key `python = [...]`, and under mpirun. Each gives what the Python API gives with the same
file, byte for byte where the inputs are the same; `run --trace` shows a Python planner's explain();
a file that fails names itself in one line, exit status 2, and no output is left."""

import filecmp
import os
import shutil
import subprocess
import tempfile
import textwrap
import unittest

import hazsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

PLANNERS = textwrap.dedent('''\
    import hazsim

    class Hops(hazsim.Planner):
        """The nearest exit in arcs; with detour, the second-nearest neighbour when it is as near."""

        def __init__(self, detour):
            self.detour = detour

        def begin_mission(self, start):
            self.hops = start.graph.hops_to_exits(start.exits)

        def ways(self, query):
            return sorted((self.hops[w], w) for w in query.graph.out_neighbours(query.current)
                          if self.hops[w] is not None)

        def next_vertex(self, query):
            ways = self.ways(query)
            if not ways:
                return hazsim.NO_VERTEX
            if self.detour and len(ways) > 1 and ways[1][0] == ways[0][0]:
                return ways[1][1]
            return ways[0][1]

        def explain(self, query):
            return {"candidates": [{"vertex": w, "entry_weight": 1.0, "cost_to_exit": float(h), "arcs": h + 1}
                                   for h, w in sorted(self.ways(query), key=lambda way: way[1])]}

    hazsim.register_planner("cli-hops", Hops, {"detour": False}, description="nearest exit in arcs, in Python")
    ''')


def hazsim_cli(*arguments, **kwargs):
    return subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, **kwargs)


def has_mpi():
    return "MPI: on" in hazsim_cli("--version").stdout and shutil.which("mpirun") is not None


class PythonPlannersOnTheCommandLine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.planners = cls.path("cli_planners.py")
        with open(cls.planners, "w", encoding="utf-8") as handle:
            handle.write(PLANNERS)
        cls.scenario = cls.write("sweep.toml", f'''\
            extends = "{os.path.join(ROOT, "scenarios", "iros22.toml")}"
            runs = 30
            baseline = "cli-hops"
            [[planners]]
            name = "cli-hops"
            modalities = ["no-sensor", "oracle"]
            [[planners]]
            name = "cli-hops"
            label = "cli-hops-detour"
            detour = true
            modalities = ["no-sensor"]
            ''')
        cls.keyed = cls.write("keyed.toml", '''\
            extends = "sweep.toml"
            python = ["cli_planners.py"]
            ''')
        # The API's planners: the same file, run by the module for the scenario key `python`.
        hazsim.load_scenario(cls.keyed)

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def path(cls, name):
        return os.path.join(cls.directory.name, name)

    @classmethod
    def write(cls, name, text):
        with open(cls.path(name), "w", encoding="utf-8") as handle:
            handle.write(textwrap.dedent(text))
        return cls.path(name)

    def sweep(self, out, *arguments):
        result = hazsim_cli("sweep", self.scenario, "--python", self.planners, "--out", self.path(out), "--quiet",
                            *arguments)
        self.assertEqual(result.returncode, 0, result.stderr)
        return self.path(out)

    def test_a_cli_sweep_is_the_python_apis_sweep_byte_for_byte(self):
        cli = self.sweep("cli")
        api = self.path("api")
        hazsim.sweep(self.scenario, out=api)
        for name in ("results.h5", "summary.csv", "summary.md"):
            self.assertTrue(filecmp.cmp(os.path.join(cli, name), os.path.join(api, name), shallow=False), name)
        records = hazsim.open_results(cli).records()
        self.assertEqual(set(records.planner), {"cli-hops", "cli-hops-detour"})  # the parameter reached Python
        plain = records[(records.planner == "cli-hops") & (records.modality == "no-sensor")]
        detour = records[records.planner == "cli-hops-detour"]
        self.assertNotEqual(list(plain.final_vertex), list(detour.final_vertex))

    def test_the_scenario_key_python_loads_the_file_as_the_option_does(self):
        keyed = self.keyed
        out = self.path("keyed")
        result = hazsim_cli("sweep", keyed, "--python", self.planners, "--out", out, "--quiet")  # both: run once
        self.assertEqual(result.returncode, 0, result.stderr)
        keyed_records = hazsim.open_results(out).records()
        swept = hazsim.open_results(self.sweep("unkeyed")).records()
        self.assertTrue(keyed_records.equals(swept))
        alone = self.path("keyed-alone")
        result = hazsim_cli("sweep", keyed, "--out", alone, "--quiet")  # the key alone
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(filecmp.cmp(os.path.join(out, "results.h5"), os.path.join(alone, "results.h5"), shallow=False))
        from_python = hazsim.sweep(keyed).records()  # the file ran once, in setUpClass
        self.assertTrue(from_python.equals(swept))

    def test_hazard_reads_the_scenario_as_sweep_and_run_do(self):
        # The key `python` runs its file for `hazsim hazard` too, and a sweep's results name their scenario.
        keyed_sweep = self.path("keyed-for-hazard")
        swept = hazsim_cli("sweep", self.keyed, "--out", keyed_sweep, "--quiet")
        self.assertEqual(swept.returncode, 0, swept.stderr)
        for source in (self.keyed, keyed_sweep):
            result = hazsim_cli("hazard", source)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("hazard: static", result.stdout)

    def test_mpirun_ranks_run_the_python_planners(self):
        if not has_mpi():
            self.skipTest("an MPI build and mpirun are needed")
        one = self.sweep("one-process")
        ranks = self.path("ranks")
        result = subprocess.run(["env", "OMP_NUM_THREADS=1", "mpirun", "--oversubscribe", "--allow-run-as-root", "-np",
                                 "2", HAZSIM, "sweep", self.scenario, "--python", self.planners, "--out", ranks,
                                 "--quiet"], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(filecmp.cmp(os.path.join(one, "results.h5"), os.path.join(ranks, "results.h5"), shallow=False))

    def test_run_trace_shows_the_planners_explanation(self):
        result = hazsim_cli("run", self.scenario, "--python", self.planners, "--planner", "cli-hops", "--modality",
                            "no-sensor", "--tau", "3", "--run", "2", "--trace")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("candidates:", result.stdout)
        self.assertIn("arcs via —", result.stdout)  # the exit is not said: shown as such, not invented
        replayed = hazsim.load_scenario(self.scenario).replay("cli-hops", "no-sensor", 3, 2)
        self.assertIn(f"after {replayed['steps']} steps", result.stdout)

    def test_an_explanation_naming_no_vertex_is_a_planner_error(self):
        wrong = self.write("wrong_explanation.py", """\
            import hazsim
            class Wrong(hazsim.Planner):
                def next_vertex(self, query):
                    return query.graph.out_neighbours(query.current)[0]
                def explain(self, query):
                    return {"candidates": [{"vertex": 10 ** 6}]}
            hazsim.register_planner("wrong-explanation", Wrong)
            """)
        scenario = self.write("wrong.toml", f'''\
            extends = "sweep.toml"
            baseline = "wrong-explanation"
            [[planners]]
            name = "wrong-explanation"
            modalities = ["no-sensor"]
            ''')
        result = hazsim_cli("run", scenario, "--python", wrong, "--planner", "wrong-explanation", "--modality",
                            "no-sensor", "--tau", "3", "--run", "0", "--trace")
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("explained its decision with candidate index 1000000, which is not a vertex", result.stderr)

    def test_a_study_with_python_planners_is_the_python_apis_study(self):
        base = self.path("study-base.toml")
        with open(base, "w", encoding="utf-8") as handle:
            handle.write(hazsim.scenario_text(os.path.join(ROOT, "scenarios", "school-rooms.toml"), runs=10, planners=[
                {"name": "shortest-path", "modalities": ["no-sensor"]},
                {"name": "cli-hops", "modalities": ["no-sensor"]}]))
        family = self.write("family.toml", f'''\
            name = "python-planners"
            base = "{base}"
            count = 2
            [generator]
            kind = "random-blobs"
            seed = 11
            ''')
        cli = self.path("study-cli")
        result = hazsim_cli("study", family, "--python", self.planners, "--out", cli, "--quiet")
        self.assertEqual(result.returncode, 0, result.stderr)
        api = hazsim.study(family, out=self.path("study-api"))
        self.assertTrue(filecmp.cmp(os.path.join(cli, "study.csv"), str(api.markdown.with_name("study.csv")),
                                    shallow=False))
        cli_sweeps = sorted(os.listdir(os.path.join(cli, "sweeps")))
        self.assertEqual(len(cli_sweeps), len(api.sweeps()))
        for name, results in zip(cli_sweeps, api.sweeps()):
            self.assertTrue(hazsim.open_results(os.path.join(cli, "sweeps", name)).records().equals(results.records()))
        # A base scenario whose key `python` names the file needs no --python: the study runs it.
        keyed_base = self.write("study-keyed-base.toml", f'extends = "{base}"\npython = ["{self.planners}"]\n')
        keyed_family = self.write("keyed-family.toml", open(family, encoding="utf-8").read().replace(base, keyed_base))
        keyed = self.path("study-keyed")
        result = hazsim_cli("study", keyed_family, "--out", keyed, "--quiet")
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in cli_sweeps:
            self.assertTrue(hazsim.open_results(os.path.join(keyed, "sweeps", name)).records().equals(
                hazsim.open_results(os.path.join(cli, "sweeps", name)).records()))

    def test_planners_lists_the_python_planner(self):
        result = hazsim_cli("planners", "--python", self.planners)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("cli-hops", result.stdout)
        self.assertIn("nearest exit in arcs, in Python", result.stdout)

    def test_a_file_that_fails_is_one_line_and_leaves_no_output(self):
        raising = self.write("raising.py", "import hazsim\nraise ValueError('broken on purpose')\n")
        taken = self.write("taken.py", "import hazsim\nhazsim.register_planner('risk-aware', object)\n")
        cases = [(raising, "raising.py: ValueError: broken on purpose (" + raising + ":2"),
                 (self.path("missing.py"), "missing.py: no such Python file of planners"),
                 (taken, "risk-aware")]
        for file, message in cases:
            out = self.path("never-" + os.path.basename(file))
            result = hazsim_cli("sweep", self.scenario, "--python", file, "--out", out)
            self.assertEqual(result.returncode, 2, result.stderr)
            lines = result.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, result.stderr)
            self.assertIn(message, lines[0])
            self.assertFalse(os.path.exists(out))
        unknown = hazsim_cli("sweep", self.scenario, "--out", self.path("never-unknown"))  # no --python: unknown
        self.assertEqual(unknown.returncode, 2)
        self.assertIn("unknown planner 'cli-hops'", unknown.stderr)


if __name__ == "__main__":
    unittest.main()
