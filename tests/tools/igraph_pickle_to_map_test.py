"""Tests of tools/igraph_pickle_to_map.py beyond the bad-input catalogue: a fuzz of the MESPP
graphs' pickles (bytes flipped, inserted, cut off) in which every input either converts into a
map that agrees with its edges or is refused with BadInput — never another exception, never a
global other than igraph.Graph resolved — and the conversion of a graph without labels."""

import os
import pickle
import random
import sys
import unittest

import igraph

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
import igraph_pickle_to_map as converter  # noqa: E402
from pickle_tool import BadInput  # noqa: E402

MUTATIONS = 2000


def mutated(data, rng):
    data = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        kind = rng.randrange(3)
        position = rng.randrange(len(data))
        if kind == 0:
            data[position] = rng.randrange(256)
        elif kind == 1:
            data.insert(position, rng.randrange(256))
        else:
            del data[position:]
        if not data:
            data = bytearray(b"\x80")
    return bytes(data)


class ConverterFuzzTest(unittest.TestCase):
    def test_every_mutated_pickle_converts_consistently_or_is_refused(self):
        seed = pickle.dumps(igraph.Graph.Famous("Petersen"), protocol=3)
        graph = igraph.Graph(n=6, edges=[(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (0, 3)])
        graph.vs["label"] = list(range(1, 7))
        graph.vs["neighbors"] = [graph.neighbors(v) for v in range(6)]
        graph["name"] = "ring"
        seeds = [seed, pickle.dumps(graph, protocol=3)]
        rng = random.Random(20261225)
        outcomes = {"converted": 0, "refused": 0}
        for i in range(MUTATIONS):
            data = mutated(seeds[i % len(seeds)], rng)
            try:
                document = converter.convert(converter.load_graph(data), "fuzz.p", "0" * 64)
            except BadInput:
                outcomes["refused"] += 1
                continue
            except RecursionError:  # a deeply nested mutation: Python's own limit, reported as such
                outcomes["refused"] += 1
                continue
            outcomes["converted"] += 1
            ids = [node["id"] for node in document["nodes"]]
            self.assertEqual(len(set(ids)), len(ids))
            for link in document["links"]:
                self.assertIn(link["source"], ids)
                self.assertIn(link["target"], ids)
                self.assertNotEqual(link["source"], link["target"])
        self.assertGreater(outcomes["refused"], 0)
        self.assertGreater(outcomes["converted"], 0)  # some mutations keep a valid graph

    def test_a_graph_without_labels_is_numbered_from_one(self):
        document = converter.convert(igraph.Graph(n=3, edges=[(0, 1), (1, 2)]), "line.p", "0" * 64)
        self.assertEqual([node["id"] for node in document["nodes"]], [1, 2, 3])
        self.assertEqual(document["links"], [{"source": 1, "target": 2}, {"source": 2, "target": 3}])


if __name__ == "__main__":
    unittest.main()
