"""The Python module against the library it binds: a sweep from Python is the CLI's sweep byte for
byte, on any thread count even with a Python planner; a Python shortest-path gives the built-in's
records; Python planners are declared, checked and reported like C++ ones; a study runs them; bad
input raises the CLI's one-line errors. (The Env is python_env_test.py; the guide's examples
python_docs_test.py.)"""

import csv
import filecmp
import os
import shutil
import subprocess
import tempfile
import textwrap
import unittest
from collections import deque

import numpy as np

import hazsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
IROS22 = os.path.join(ROOT, "scenarios", "iros22.toml")
RUNS = 30


def python_hops(graph, exits):
    """Arcs from every vertex to the nearest exit, breadth-first backwards, in Python."""
    hops = [None] * graph.vertex_count
    queue = deque(exits)
    for exit_vertex in exits:
        hops[exit_vertex] = 0
    while queue:
        v = queue.popleft()
        for u in graph.in_neighbours(v):
            if hops[u] is None:
                hops[u] = hops[v] + 1
                queue.append(u)
    return hops


class HopsShortestPath(hazsim.Planner):
    """The built-in shortest-path (metric "hops") in Python."""

    def begin_mission(self, start):
        self.hops = python_hops(start.graph, start.exits)

    def next_vertex(self, query):
        reachable = [w for w in query.graph.out_neighbours(query.current) if self.hops[w] is not None]
        return min(reachable, key=lambda w: self.hops[w]) if reachable else hazsim.NO_VERTEX


class Checking(hazsim.Planner):
    """Walks to the out-neighbour with the best ŝ, checking the query on the way; counts its calls."""

    def __init__(self, greed):
        self.greed = greed
        self.calls = 0
        self.problems = []

    def begin_mission(self, start):
        self.calls = 0

    def next_vertex(self, query):
        self.calls += 1
        beliefs, survival, observed = query.beliefs, query.survival, query.observed
        graph = query.graph
        if beliefs.shape != (graph.vertex_count, 5) or beliefs.flags.writeable:
            self.problems.append("beliefs")
        if not np.allclose(beliefs.sum(axis=1), 1) or not np.allclose(
                np.minimum(1, beliefs[:, :query.tau].sum(axis=1)), survival):
            self.problems.append("survival")
        if observed.dtype != np.bool_ or len(observed) != graph.vertex_count:
            self.problems.append("observed")
        for v in range(graph.vertex_count):
            out, into = graph.out_neighbours(v), graph.in_neighbours(v)
            if out != sorted(out) or into != sorted(into) or any(v not in graph.out_neighbours(u) for u in into):
                self.problems.append("neighbours")
        if not 0 <= query.random.uniform() < 1:
            self.problems.append("random")
        choices = graph.out_neighbours(query.current)
        return max(choices, key=lambda w: (survival[w], -w)) if choices else None

    def end_mission(self, outcome):
        if outcome["end"] not in ("exit", "hazard", "step-cap", "stranded"):
            self.problems.append("outcome")

    def report_metrics(self):
        return [float(self.calls), float(len(self.problems))]


class Raising(hazsim.Planner):
    def next_vertex(self, query):
        raise ZeroDivisionError("a planner's bug")


class Lost(hazsim.Planner):
    def next_vertex(self, query):
        return query.current  # not an out-neighbour


hazsim.register_planner("test-hops", HopsShortestPath, {}, description="shortest path in arcs, in Python")
hazsim.register_planner("test-checking", Checking,
                        {"greed": hazsim.Parameter(0.5, "unused", minimum=0, maximum=1)},
                        metrics={"calls": "planner calls", "problems": "checks that failed"})
hazsim.register_planner("test-raising", Raising)
hazsim.register_planner("test-lost", Lost)


class PythonModule(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.files = {"vision_cache": os.path.join(cls.directory.name, "vision_cache.h5")}
        made = subprocess.run([HAZSIM, "perceive", "vision", "--out", cls.files["vision_cache"]],
                              capture_output=True, text=True)
        assert made.returncode == 0, made.stderr

    def path(self, name):
        return os.path.join(self.directory.name, name)

    def load(self, planners, **overrides):
        return hazsim.load_scenario(IROS22, files=self.files, runs=RUNS, planners=planners, **overrides)

    def test_a_sweep_from_python_is_the_cli_sweep_byte_for_byte(self):
        text = hazsim.scenario_text(IROS22, runs=RUNS, planners=[
            {"name": "shortest-path", "modalities": ["no-sensor"]},
            {"name": "risk-aware", "modalities": ["no-sensor", "vision", "oracle"]}])
        scenario_file = self.path("bytes.toml")
        with open(scenario_file, "w", encoding="utf-8") as handle:
            handle.write(text)
        hazsim.sweep(hazsim.load_scenario(scenario_file, files=self.files), out=self.path("bytes-python"))
        cli = subprocess.run([HAZSIM, "sweep", scenario_file, "--out", self.path("bytes-cli"), "--quiet",
                              "--vision-cache", self.files["vision_cache"]], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 0, cli.stderr)
        for name in ("results.h5", "summary.csv", "summary.md"):
            self.assertTrue(filecmp.cmp(self.path(f"bytes-python/{name}"), self.path(f"bytes-cli/{name}"),
                                        shallow=False), name)

    def test_a_python_planner_gives_the_same_bytes_on_one_and_two_threads(self):
        scenario = self.load([{"name": "shortest-path", "modalities": ["no-sensor"]},
                              {"name": "test-checking", "modalities": ["vision", "oracle"]},
                              {"name": "risk-aware", "modalities": ["vision"]}])
        one = hazsim.sweep(scenario, threads=1, out=self.path("threads-1"), block_runs=4)
        two = hazsim.sweep(scenario, threads=2, out=self.path("threads-2"), block_runs=4)
        self.assertTrue(filecmp.cmp(one.path, two.path, shallow=False))
        records = two.records()
        checking = records[records.planner == "test-checking"]
        self.assertEqual(len(checking), 2 * 4 * RUNS)
        self.assertTrue((checking.metric_problems == 0).all())  # every query looked as documented
        self.assertTrue((checking.metric_calls == checking.replans).all())  # one call per replan, per run
        self.assertTrue(records[records.planner != "test-checking"].metric_calls.isna().all())

    def test_a_python_shortest_path_gives_the_built_in_records(self):
        scenario = self.load([{"name": "shortest-path", "modalities": ["no-sensor", "vision"]},
                              {"name": "test-hops", "modalities": ["no-sensor", "vision"]}])
        records = hazsim.sweep(scenario, threads=2).records()
        fields = ["modality", "tau", "run", "start", "end", "success", "steps", "replans", "time", "path_length",
                  "final_vertex"]
        built_in = records[records.planner == "shortest-path"][fields].reset_index(drop=True)
        in_python = records[records.planner == "test-hops"][fields].reset_index(drop=True)
        self.assertEqual(len(built_in), 2 * 4 * RUNS)
        self.assertTrue(built_in.equals(in_python))
        self.assertGreater(built_in.success.sum(), 0)  # not a comparison of nothing

    def test_the_graphs_hops_to_exits_is_the_breadth_first_search(self):
        graph = self.load([{"name": "shortest-path", "modalities": ["no-sensor"]}]).graph
        self.assertEqual(graph.hops_to_exits(), python_hops(graph, graph.exits))
        one_exit = graph.hops_to_exits([graph.exits[0]])
        self.assertEqual(one_exit, python_hops(graph, [graph.exits[0]]))
        self.assertNotEqual(one_exit, graph.hops_to_exits())
        with self.assertRaises(IndexError):
            graph.hops_to_exits([graph.vertex_count])

    def test_results_read_back_as_the_summary_and_records_say(self):
        scenario = self.load([{"name": "shortest-path", "modalities": ["no-sensor"]},
                              {"name": "risk-aware", "modalities": ["vision"]}])
        results = hazsim.sweep(scenario, out=self.path("read-back"))
        again = hazsim.open_results(self.path("read-back"))
        summary, records = again.summary(), again.records()
        self.assertEqual(len(summary), 8)
        self.assertEqual(len(records), 8 * RUNS)
        per_cell = records.groupby(["planner", "modality", "tau"], sort=False).success.sum().reset_index()
        self.assertEqual(list(per_cell.success), list(summary.successes))
        self.assertTrue(results.summary().equals(summary))
        # A results.h5 alone (no summary.csv beside it) gives the same rows, from the file itself.
        os.mkdir(self.path("alone"))
        shutil.copy(self.path("read-back/results.h5"), self.path("alone/results.h5"))
        alone = hazsim.open_results(self.path("alone/results.h5")).summary()
        self.assertEqual(list(alone.columns), list(summary.columns))
        self.assertTrue(alone[["planner", "modality", "tau", "runs", "successes"]].equals(
            summary[["planner", "modality", "tau", "runs", "successes"]]))
        # The reals too, exactly: the CSV's shortest texts read back as the file's doubles.
        for column in ["rate", "ci_low", "ci_high"]:
            self.assertEqual(list(alone[column]), list(summary[column]), column)

    def test_parameters_are_declared_and_checked_like_the_cpp_planners(self):
        info = hazsim.planner_info("test-checking")
        self.assertEqual(info["parameters"][0]["name"], "greed")
        self.assertEqual([m["name"] for m in info["metrics"]], ["calls", "problems"])
        self.assertIn("test-hops", hazsim.planner_names())
        with self.assertRaisesRegex(hazsim.InputError, r"greed"):
            self.load([{"name": "test-checking", "modalities": ["vision"], "greed": 2.0}])
        with self.assertRaisesRegex(hazsim.InputError, r"gred"):
            self.load([{"name": "test-checking", "modalities": ["vision"], "gred": 0.1}])
        with self.assertRaises(ValueError):
            hazsim.register_planner("test-hops", HopsShortestPath)  # the name is taken

    def test_a_failing_python_planner_is_a_planner_error_naming_it(self):
        with self.assertRaisesRegex(hazsim.PlannerError, r"planner 'test-raising'.*ZeroDivisionError: a planner's bug"):
            hazsim.sweep(self.load([{"name": "test-raising", "modalities": ["no-sensor"]}]))
        with self.assertRaisesRegex(hazsim.PlannerError, r"planner 'test-lost'.*not a neighbour"):
            hazsim.sweep(self.load([{"name": "test-lost", "modalities": ["no-sensor"]}]))

    def test_bad_input_raises_the_one_line_errors(self):
        with self.assertRaisesRegex(hazsim.InputError, r"no-such\.toml"):
            hazsim.load_scenario(self.path("no-such.toml"))
        with self.assertRaisesRegex(hazsim.InputError, r"runs"):
            hazsim.load_scenario(IROS22, runs=0)
        with self.assertRaisesRegex(hazsim.InputError, r"sensing_rnage"):
            hazsim.load_scenario(IROS22, sensing_rnage=2)
        with self.assertRaises(TypeError):
            hazsim.load_scenario(IROS22, runs=object())
        with self.assertRaisesRegex(hazsim.InputError, r"results"):
            hazsim.open_results(self.path("nothing-here"))

    def test_a_study_runs_a_python_planner(self):
        base = self.path("study-base.toml")
        with open(base, "w", encoding="utf-8") as handle:
            handle.write(hazsim.scenario_text(os.path.join(ROOT, "scenarios", "school-rooms.toml"), runs=10, planners=[
                {"name": "shortest-path", "modalities": ["no-sensor"]},
                {"name": "test-hops", "modalities": ["no-sensor"]}]))
        family = self.path("family.toml")
        with open(family, "w", encoding="utf-8") as handle:
            handle.write(textwrap.dedent(f"""\
                name = "python-family"
                base = "{base}"
                count = 2
                [generator]
                kind = "random-blobs"
                seed = 7
                """))
        study = hazsim.study(family, out=self.path("study"), files=self.files)
        table = study.table()
        self.assertIn("test-hops", set(table.planner))
        for results in study.sweeps():
            records = results.records()
            ours = records[records.planner == "test-hops"].success.to_numpy()
            theirs = records[records.planner == "shortest-path"].success.to_numpy()
            self.assertTrue((ours == theirs).all())
        # hazsim study's --compare as a keyword: every scenario gets the key, and each sweep
        # stopped the two cells once decided (or at the cap), its decisions in comparisons.csv.
        compared = hazsim.study(family, out=self.path("study-compared"), files=self.files,
                                compare=["test-hops=shortest-path"])
        for results in compared.sweeps():
            with open(os.path.join(results.directory, "comparisons.csv"), encoding="utf-8") as handle:
                rows = list(csv.DictReader(handle))
            self.assertTrue(rows)
            self.assertEqual({row["cell"] for row in rows}, {"test-hops/no-sensor"})
            # The two planners walk the same routes: never different, so never decided before the cap.
            self.assertEqual({row["decision"] for row in rows}, {"undecided at the run cap"})
        with self.assertRaises(Exception):
            hazsim.study(family, out=self.path("never"), files=self.files, max_runs=10)


if __name__ == "__main__":
    unittest.main()
