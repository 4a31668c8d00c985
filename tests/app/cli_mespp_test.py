"""The MESPP graphs (basfora/milp_mespp `graphs/`, python-igraph pickles) as maps
(map/igraph_pickle.hpp, docs/data-formats.md): `hazsim map info @data/mespp_graphs/G60V.p` gives
Hollinger's office with its 60 vertices and 65 links and the museum with 70 and 93; the converted
map's ids are the graphs' labels and its links exactly the igraph edges; the conversion is made
once per pickle and kept in the cache; a pickle that is not a graph is refused in one line, its
code never run; and the two Hollinger scenarios sweep."""

import csv
import json
import os
import pickle
import subprocess
import sys
import tempfile
import unittest

import igraph

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_support import HAZSIM, ROOT, planners_without_perception  # noqa: E402

# The Hollinger scenarios with the modalities that need no perception cache.
PLANNERS = planners_without_perception("hops")


class MesppGraphs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        # A cache of its own, so that the conversion is this test's, and the dataset the set-up made.
        cache = os.environ.get("HAZSIM_CACHE") or os.path.join(
            os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "hazsim")
        cls.cache = os.path.join(cls.directory.name, "cache")
        os.makedirs(cls.cache)
        os.symlink(os.path.join(cache, "dataset.h5"), os.path.join(cls.cache, "dataset.h5"))
        cls.environment = dict(os.environ, HAZSIM_CACHE=cls.cache, HAZSIM_RESULTS=cls.directory.name)
        located = cls.run_hazsim("data", "locate").stdout
        cls.graphs = os.path.join(located.split("\t")[0], "mespp_graphs")
        if not os.path.isdir(cls.graphs):  # an older data directory: the set-up fetched them into the cache
            cls.graphs = os.path.join(cache, "data", "mespp_graphs")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def run_hazsim(cls, *arguments, status=0):
        done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True, env=cls.environment)
        if done.returncode != status:
            raise AssertionError(f"hazsim {' '.join(arguments)}: status {done.returncode}\n{done.stderr}")
        return done

    def test_the_office_and_the_museum_have_their_published_counts(self):
        for name, vertices, links in [("G60V", 60, 65), ("G70V", 70, 93), ("G46V_ss2", 46, 51),
                                      ("G20_home", 20, 32), ("G25_home", 25, 31)]:
            info = json.loads(self.run_hazsim("map", "info", f"@data/mespp_graphs/{name}.p", "--json").stdout)
            self.assertEqual((info["vertices"], info["links"]), (vertices, links), name)

    def test_ids_are_the_labels_and_links_the_igraph_edges(self):
        out = os.path.join(self.directory.name, "G70V.json")
        self.run_hazsim("map", "convert", "@data/mespp_graphs/G70V.p", out)
        with open(out, encoding="utf-8") as handle:
            converted = json.load(handle)
        with open(os.path.join(self.graphs, "G70V.p"), "rb") as handle:
            graph = pickle.load(handle)  # the upstream file, read here with igraph itself
        labels = graph.vs["label"]
        self.assertEqual([node["id"] for node in converted["nodes"]], labels)
        expected = sorted(tuple(sorted((labels[e.source], labels[e.target]))) for e in graph.es)
        written = sorted(tuple(sorted((link["source"], link["target"]))) for link in converted["links"])
        self.assertEqual(written, expected)
        self.assertFalse(any("x" in node for node in converted["nodes"]))  # no coordinates

    def test_each_pickle_is_converted_once_and_kept_in_the_cache(self):
        self.run_hazsim("map", "info", "@data/mespp_graphs/G20_home.p")
        kept = [f for f in os.listdir(os.path.join(self.cache, "maps")) if f.startswith("G20_home-")]
        self.assertEqual(len(kept), 1)
        stamp = os.stat(os.path.join(self.cache, "maps", kept[0])).st_mtime_ns
        self.run_hazsim("map", "info", "@data/mespp_graphs/G20_home.p")
        self.assertEqual(os.stat(os.path.join(self.cache, "maps", kept[0])).st_mtime_ns, stamp)

    def test_a_pickle_that_is_not_a_graph_is_one_line_and_never_run(self):
        marker = os.path.join(self.directory.name, "ran")
        bad = {
            "text.p": b"not a pickle at all",
            "dict.p": pickle.dumps({"vertices": 3}),
            "code.p": pickle.dumps(Touch(marker)),
            "directed.p": pickle.dumps(igraph.Graph(n=2, edges=[(0, 1)], directed=True)),
            "loop.p": pickle.dumps(igraph.Graph(n=2, edges=[(0, 1), (1, 1)])),
        }
        for name, content in bad.items():
            path = os.path.join(self.directory.name, name)
            with open(path, "wb") as handle:
                handle.write(content)
            done = self.run_hazsim("map", "info", path, status=2)
            lines = done.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, done.stderr)
            self.assertIn(path, lines[0])
        self.assertFalse(os.path.exists(marker))

    def test_the_hollinger_scenarios_sweep(self):
        for name in ("hollinger-office", "hollinger-museum"):
            scenario = os.path.join(self.directory.name, f"{name}.toml")
            with open(scenario, "w", encoding="utf-8") as handle:
                handle.write(f'extends = "{os.path.join(ROOT, "scenarios", name + ".toml")}"\n' + PLANNERS)
            out = os.path.join(self.directory.name, name)
            self.run_hazsim("sweep", scenario, "--out", out, "--quiet")
            with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
                rows = list(csv.DictReader(handle))
            self.assertEqual(len(rows), 4 * 4)  # four cells × four τ
            oracle = [float(r["rate"]) for r in rows if r["modality"] == "oracle"]
            blind = [float(r["rate"]) for r in rows if r["planner"] == "shortest-path"]
            self.assertGreaterEqual(sum(oracle), sum(blind), name)


class Touch:
    """Unpickled, it would create a file: the converter must refuse it before it runs."""

    def __init__(self, path):
        self.path = path

    def __reduce__(self):
        return (open, (self.path, "w"))


if __name__ == "__main__":
    unittest.main()
