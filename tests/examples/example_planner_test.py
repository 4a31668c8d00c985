"""The planner in examples/greedy_planner: built against the *installed* library with its own
CMakeLists.txt and with a plain g++ command from hazsim.pc, loaded by the installed `hazsim` with
--plugin, chosen and configured by name from a scenario. The installed package is the plug-in
API only: a planner must build with a C++ compiler alone, without Eigen, HDF5 or OpenMP."""

import glob
import json
import os
import re
import shlex
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.dirname(os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim")))
EXAMPLE = os.path.join(ROOT, "examples", "greedy_planner")
LOOKAHEAD = os.path.join(ROOT, "examples", "lookahead_planner")

# What a planner includes; the installed headers are these and what they include.
PLANNER_API_ENTRY_HEADERS = ["hazsim/planners/planner_registry.hpp", "hazsim/map/path_search.hpp",
                             "hazsim/map/incremental_target_search.hpp"]
# Headers of the dependencies a planner must not need, as paths in `g++ -H` output.
FORBIDDEN_HEADER = re.compile(r"/(eigen3|Eigen|hdf5)/|/(omp|hdf5|H5[^/]*)\.h$")
# The same dependencies as named in CMake files (targets, variables, library paths).
FORBIDDEN_WORD = re.compile(r"eigen|hdf5|openmp|gomp", re.IGNORECASE)


# A plug-in with a per-run metric, as docs/writing-a-planner.md ("Per-run metrics") describes.
METERED_PLANNER = r"""
#include <hazsim/planners/planner_registry.hpp>

#include <memory>

namespace {
class MeteredPlanner final : public hazsim::Planner {
public:
  void begin_mission(const hazsim::MissionStart&) override { calls_ = 0; }
  hazsim::VertexIndex next_vertex(const hazsim::PlanningQuery& query) override {
    ++calls_;
    const auto arcs = query.graph.out_arcs(query.current);
    return query.graph.arc(arcs[query.random.below(arcs.size())]).target;
  }
  void report_metrics(std::span<double> values) const override { values[0] = static_cast<double>(calls_); }

private:
  unsigned calls_ = 0;
};
} // namespace

extern "C" void hazsim_register_planners(hazsim::PlannerRegistry& registry) {
  registry.add("metered", "a random walk that counts its calls", {},
               [](const hazsim::PlannerParameters&) -> std::unique_ptr<hazsim::Planner> {
                 return std::make_unique<MeteredPlanner>();
               },
               {}, {{"calls", "next_vertex calls"}});
}
"""


def installed_environment(base):
    """An install knows no checkout (core/paths.hpp): it finds the data through $HAZSIM_DATA or the
    set-up's clones in the cache, and keeps its results in its own share/hazsim. Tell it where the
    build's hazsim finds the data and keeps the perception caches, unless the caller already did."""
    environment = dict(base)
    if not environment.get("HAZSIM_DATA"):
        located = subprocess.run([os.path.join(BUILD, "hazsim"), "data", "locate"], capture_output=True, text=True)
        if located.returncode == 0:
            environment["HAZSIM_DATA"] = located.stdout.split("\t")[0].strip()
    environment.setdefault("HAZSIM_RESULTS", os.path.join(ROOT, "results"))
    return environment


def run(command, **kwargs):
    kwargs["env"] = installed_environment(kwargs.get("env", os.environ))
    return subprocess.run(command, capture_output=True, text=True, **kwargs)


def planner_api_headers():
    """The entry headers and every hazsim header they include, transitively, from the sources."""
    include = os.path.join(ROOT, "sim", "include")
    found, pending = set(), list(PLANNER_API_ENTRY_HEADERS)
    while pending:
        header = pending.pop()
        if header not in found:
            found.add(header)
            with open(os.path.join(include, header), encoding="utf-8") as handle:
                pending += re.findall(r'^\s*#\s*include\s*[<"](hazsim/[^>"]+)[>"]', handle.read(), re.MULTILINE)
    return found


def included_files(h_output):
    """The files in `g++ -H` output (one per line, after as many dots as the nesting depth)."""
    return [line.split(" ", 1)[1] for line in h_output.splitlines() if re.match(r"\.+ ", line)]


class ExamplePlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.prefix = os.path.join(cls.directory.name, "prefix")
        cls.plugin_build = os.path.join(cls.directory.name, "build-greedy")
        cls.pkg_config_build = os.path.join(cls.directory.name, "build-greedy-pkg-config")
        os.mkdir(cls.pkg_config_build)
        # Finding Eigen, HDF5 or OpenMP is disabled for the example: its configuration fails if
        # hazsim's package still asks for them.
        steps = [
            ["cmake", "--install", BUILD, "--prefix", cls.prefix],
            ["cmake", "-S", EXAMPLE, "-B", cls.plugin_build, "-DCMAKE_BUILD_TYPE=Release",
             f"-DCMAKE_PREFIX_PATH={cls.prefix}", "-DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON",
             "-DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON", "-DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON"],
            ["cmake", "--build", cls.plugin_build],
        ]
        cls.lookahead_build = os.path.join(cls.directory.name, "build-lookahead")
        steps += [
            ["cmake", "-S", LOOKAHEAD, "-B", cls.lookahead_build, "-DCMAKE_BUILD_TYPE=Release",
             f"-DCMAKE_PREFIX_PATH={cls.prefix}", "-DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON",
             "-DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON", "-DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON"],
            ["cmake", "--build", cls.lookahead_build],
        ]
        for step in steps:
            cls.check(step)
        cls.pc_files = glob.glob(os.path.join(cls.prefix, "**", "pkgconfig", "hazsim.pc"), recursive=True)
        if len(cls.pc_files) != 1:
            raise AssertionError(f"expected one installed hazsim.pc, found {cls.pc_files}")
        # The command of docs/writing-a-planner.md, as a user types it.
        source = shlex.quote(os.path.join(EXAMPLE, "greedy_planner.cpp"))
        cls.check(f"g++ -std=c++20 -shared -fPIC {source} $(pkg-config --cflags --libs hazsim) -o libgreedy_planner.so",
                  shell=True, cwd=cls.pkg_config_build,
                  env=dict(os.environ, PKG_CONFIG_PATH=os.path.dirname(cls.pc_files[0])))
        cls.hazsim = os.path.join(cls.prefix, "bin", "hazsim")
        cls.plugin = os.path.join(cls.plugin_build, "libgreedy_planner.so")
        cls.pkg_config_plugin = os.path.join(cls.pkg_config_build, "libgreedy_planner.so")
        cls.summaries = {}

    @staticmethod
    def check(command, **kwargs):
        result = run(command, **kwargs)
        if result.returncode != 0:
            shown = command if isinstance(command, str) else " ".join(command)
            raise AssertionError(f"{shown} failed:\n{result.stdout}\n{result.stderr}")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def scenario(self, slack="0"):
        """The example scenario without perception caches and with few runs."""
        with open(os.path.join(EXAMPLE, "school.toml"), encoding="utf-8") as handle:
            text = handle.read()
        text = text.replace("runs = 1000", "runs = 60")
        text = text.replace('["no-sensor", "vision", "VL-10", "oracle"]', '["no-sensor", "oracle"]')
        text = text.replace("slack = 0 ", f"slack = {slack} ")
        path = os.path.join(self.directory.name, f"school-{slack}.toml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        return path

    def summary(self, plugin):
        """summary.csv of the short sweep with `plugin` loaded (once per plug-in)."""
        if plugin not in self.summaries:
            out = os.path.join(self.directory.name, f"out-{len(self.summaries)}")
            result = run([self.hazsim, "sweep", self.scenario(), "--plugin", plugin, "--out", out, "--quiet"])
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
                self.summaries[plugin] = handle.read().splitlines()
        return self.summaries[plugin]

    def test_the_installed_hazsim_runs_the_plugged_in_planner(self):
        rows = self.summary(self.plugin)
        self.assertEqual(rows[0], "planner,modality,tau,runs,successes,rate,ci_low,ci_high,cs_low,cs_high,vision_source")
        greedy = [row for row in rows if row.startswith("greedy,")]
        self.assertEqual(len(greedy), 8)  # two modalities × four τ
        self.assertTrue(all(row.split(",")[3] == "60" for row in greedy))

    def test_the_lookahead_example_plans_on_simulated_observations(self):
        # The example scenario with the lookahead planner beside (and instead of) the greedy one.
        with open(self.scenario(), encoding="utf-8") as handle:
            text = handle.read().replace('name = "greedy"', 'name = "lookahead"').replace("slack = 0 ", "samples = 4 ")
        path = os.path.join(self.directory.name, "school-lookahead.toml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        out = os.path.join(self.directory.name, "out-lookahead")
        plugin = os.path.join(self.lookahead_build, "liblookahead_planner.so")
        result = run([self.hazsim, "sweep", path, "--plugin", plugin, "--out", out, "--quiet"])
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            rows = handle.read().splitlines()
        lookahead = [row.split(",") for row in rows if row.startswith("lookahead,")]
        self.assertEqual(len(lookahead), 8)  # two modalities × four τ
        self.assertTrue(all(row[3] == "60" for row in lookahead))
        # Told every image, the oracle has nothing to simulate: the lookahead then ranks ways out
        # as the risk-aware planner does, (survival, arcs), and has its successes.
        oracle = {row[2]: row[4] for row in lookahead if row[1] == "oracle"}
        risk_aware = {row.split(",")[2]: row.split(",")[4] for row in rows if row.startswith("risk-aware,oracle,")}
        self.assertEqual(oracle, risk_aware)

    def test_the_python_port_of_the_lookahead_gives_the_c_plus_plus_records(self):
        """examples/python/lookahead_planner.py, loaded by the installed hazsim with --python, beside
        the C++ plug-in: the same records in every cell, vision (whose simulated observations both
        draw from the query's stream) included."""
        if not os.path.isdir(os.path.join(self.prefix, "lib", "python3", "dist-packages", "hazsim")):
            self.skipTest("this build has no Python module (a sanitizer build)")
        vision = os.path.join(self.directory.name, "vision_cache.h5")
        self.check([self.hazsim, "perceive", "vision", "--out", vision])
        with open(self.scenario(), encoding="utf-8") as handle:
            text = handle.read().replace('["no-sensor", "oracle"]', '["no-sensor", "vision", "oracle"]')
        text = text.replace('name = "greedy"', 'name = "lookahead"').replace("slack = 0 ", "samples = 4 ")
        text += '\n[[add_planners]]\nname = "lookahead-py"\nmodalities = ["no-sensor", "vision", "oracle"]\nsamples = 4\n'
        path = os.path.join(self.directory.name, "school-lookahead-py.toml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        out = os.path.join(self.directory.name, "out-lookahead-py")
        plugin = os.path.join(self.lookahead_build, "liblookahead_planner.so")
        port = os.path.join(ROOT, "examples", "python", "lookahead_planner.py")
        self.check([self.hazsim, "sweep", path, "--plugin", plugin, "--python", port, "--vision-cache", vision,
                    "--out", out, "--quiet"])
        records = os.path.join(self.directory.name, "lookahead-records.csv")
        self.check([self.hazsim, "export", os.path.join(out, "results.h5"), "--format", "csv", "--out", records])
        with open(records, encoding="utf-8") as handle:
            rows = [row.split(",") for row in handle.read().splitlines()]
        header, rows = rows[0], rows[1:]
        planner = header.index("planner")
        kept = [i for i, name in enumerate(header) if name not in ("planner", "planner_name", "cell")]
        by_planner = {}
        for row in rows:
            by_planner.setdefault(row[planner], []).append([row[i] for i in kept])
        self.assertEqual(len(by_planner["lookahead-py"]), 3 * 4 * 60)
        self.assertEqual(by_planner["lookahead"], by_planner["lookahead-py"])

    def test_the_installed_python_module_sweeps_with_the_plugin_as_the_cli_does(self):
        packages = os.path.join(self.prefix, "lib", "python3", "dist-packages")
        if not os.path.isdir(os.path.join(packages, "hazsim")):
            self.skipTest("this build has no Python module (a sanitizer build)")
        out = os.path.join(self.directory.name, "out-python")
        script = ("import sys, hazsim; hazsim.load_plugin(sys.argv[1]); "
                  "hazsim.sweep(hazsim.load_scenario(sys.argv[2]), out=sys.argv[3])")
        # Only the installed package on the path: not the build tree's.
        result = run(["/usr/bin/python3", "-c", script, self.plugin, self.scenario(), out],
                     env=dict(os.environ, PYTHONPATH=packages))
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            self.assertEqual(handle.read().splitlines(), self.summary(self.plugin))

    def test_the_plugin_built_with_pkg_config_runs_the_same_sweep(self):
        self.assertEqual(self.summary(self.pkg_config_plugin), self.summary(self.plugin))

    def test_only_the_planner_api_headers_are_installed(self):
        include = os.path.join(self.prefix, "include")
        installed = {os.path.relpath(os.path.join(directory, name), include)
                     for directory, _, names in os.walk(include) for name in names}
        self.assertEqual(installed, planner_api_headers())

    def test_each_installed_header_compiles_alone_without_eigen_hdf5_or_openmp(self):
        include = os.path.join(self.prefix, "include")
        for header in sorted(planner_api_headers()):
            with self.subTest(header=header):
                result = run(["g++", "-std=c++20", "-fsyntax-only", "-H", "-I", include, "-x", "c++",
                              os.path.join(include, header)])
                self.assertEqual(result.returncode, 0, result.stderr)
                files = included_files(result.stderr)
                self.assertTrue(any("/c++/" in path for path in files), result.stderr)  # -H was parsed
                self.assertEqual([path for path in files if FORBIDDEN_HEADER.search(path)], [])
                hazsim = [path for path in files if "/hazsim/" in path]
                self.assertTrue(all(path.startswith(include + os.sep) for path in hazsim), hazsim)

    def test_the_installed_package_names_no_eigen_hdf5_or_openmp(self):
        cmake_directory = os.path.dirname(glob.glob(os.path.join(self.prefix, "**", "hazsimConfig.cmake"),
                                                    recursive=True)[0])
        files = glob.glob(os.path.join(cmake_directory, "hazsimTargets*.cmake"))
        self.assertGreaterEqual(len(files), 2)  # the targets and one file per configuration
        for path in files + [os.path.join(cmake_directory, "hazsimConfig.cmake")] + self.pc_files:
            with open(path, encoding="utf-8") as handle:
                text = handle.read()
            with self.subTest(file=os.path.basename(path)):
                self.assertEqual([line for line in text.splitlines() if FORBIDDEN_WORD.search(line)], [])

    def test_its_parameters_are_checked_with_the_scenario_line(self):
        scenario = self.scenario(slack="-1")
        with open(scenario, encoding="utf-8") as handle:
            line = next(i for i, text in enumerate(handle, 1) if text.startswith("slack ="))
        result = run([self.hazsim, "sweep", scenario, "--plugin", self.plugin, "--out", self.directory.name])
        self.assertEqual(result.returncode, 2)
        self.assertIn(f"line {line} (planners[1].slack): must lie in 0..1000", result.stderr)

    def test_without_the_plugin_the_planner_is_unknown(self):
        result = run([self.hazsim, "sweep", self.scenario(), "--out", self.directory.name])
        self.assertEqual(result.returncode, 2)
        self.assertTrue(re.search(r"unknown planner 'greedy' \(known: forecast, hindsight, optimal, pomcp, risk-aware, shortest-path, spatial\)", result.stderr),
                        result.stderr)

    def test_a_plugin_declares_and_reports_per_run_metrics(self):
        # A random walk that counts its calls: the registration with metrics, from the installed API.
        source = os.path.join(self.directory.name, "metered_planner.cpp")
        with open(source, "w", encoding="utf-8") as handle:
            handle.write(METERED_PLANNER)
        plugin = os.path.join(self.directory.name, "libmetered_planner.so")
        self.check(f"g++ -std=c++20 -shared -fPIC {shlex.quote(source)} $(pkg-config --cflags --libs hazsim) "
                   f"-o {shlex.quote(plugin)}", shell=True,
                   env=dict(os.environ, PKG_CONFIG_PATH=os.path.dirname(self.pc_files[0])))
        listed = run([self.hazsim, "planners", "--plugin", plugin, "--json"])
        self.assertEqual(listed.returncode, 0, listed.stderr)
        metered = next(p for p in json.loads(listed.stdout) if p["name"] == "metered")
        self.assertEqual(metered["metrics"], [{"name": "calls", "doc": "next_vertex calls"}])
        text = run([self.hazsim, "planners", "--plugin", plugin]).stdout
        self.assertIn("  per-run metrics (results.h5 runs/metrics/<cell>/<name>):\n    calls: next_vertex calls\n", text)
        with open(self.scenario(), encoding="utf-8") as handle:
            scenario = handle.read().replace('name = "greedy"', 'name = "metered"').replace("slack = 0 ", "")
        path = os.path.join(self.directory.name, "school-metered.toml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(scenario)
        replayed = run([self.hazsim, "run", path, "--plugin", plugin, "--planner", "metered",
                        "--modality", "no-sensor", "--tau", "2", "--run", "3"])
        self.assertEqual(replayed.returncode, 0, replayed.stderr)
        replans = re.search(r"\((\d+) replans\)\nmetrics: calls = (\d+)\n", replayed.stdout)
        self.assertIsNotNone(replans, replayed.stdout)
        self.assertEqual(replans.group(1), replans.group(2))
        out = os.path.join(self.directory.name, "out-metered")
        swept = run([self.hazsim, "sweep", path, "--plugin", plugin, "--out", out, "--quiet"])
        self.assertEqual(swept.returncode, 0, swept.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "results.h5")))
        bad = METERED_PLANNER.replace('{{"calls"', '{{"Calls"')
        with open(source, "w", encoding="utf-8") as handle:
            handle.write(bad)
        self.check(f"g++ -std=c++20 -shared -fPIC {shlex.quote(source)} $(pkg-config --cflags --libs hazsim) "
                   f"-o {shlex.quote(plugin)}", shell=True,
                   env=dict(os.environ, PKG_CONFIG_PATH=os.path.dirname(self.pc_files[0])))
        refused = run([self.hazsim, "planners", "--plugin", plugin])
        self.assertEqual(refused.returncode, 2)
        self.assertIn("metric name 'Calls' does not start with a lowercase letter", refused.stderr)

    def test_a_library_without_the_entry_point_is_refused(self):
        result = run([self.hazsim, "sweep", self.scenario(), "--plugin", "/lib/x86_64-linux-gnu/libm.so.6"])
        self.assertEqual(result.returncode, 2)
        self.assertIn("not a hazsim plug-in (no symbol hazsim_register_planners)", result.stderr)


if __name__ == "__main__":
    unittest.main()
