#!/usr/bin/env python3
"""Convert a python-igraph Graph pickle (the MESPP graphs of basfora/milp_mespp) into a hazsim
node-link JSON map.

Usage: igraph_pickle_to_map.py PICKLE [--out FILE]

`hazsim` runs this script when a map path names a pickle (`hazsim map info @data/mespp_graphs/G60V.p`,
a scenario's `[map] file`) and keeps the map it prints in its cache, keyed by the pickle's SHA-256;
`hazsim data prepare` converts the data directory's graphs ahead of time. The Graph itself is read
by python-igraph (Debian: python3-igraph). A pickle can run arbitrary code when loaded, so the
unpickler below resolves exactly one global, igraph.Graph, and refuses every other.

The map: one node per igraph vertex, its id the vertex's `label` attribute (the graphs' own
numbering, 1 … n in the MESPP papers; the igraph index is label − 1 there), or index + 1 when the
graph has no labels; one undirected link per igraph edge; no coordinates (hazsim then counts one
per link). The graph's `name` and the pickle's file name and SHA-256 are kept in `graph`. Where a
vertex carries `neighbors` (as the MESPP graphs do), it must agree with the edges.

On bad input it prints one line "FILE: problem" to stderr and exits with status 2.
"""

import io
import os
import pickle
import sys

from pickle_tool import BadInput, check_opcodes, main


# Far beyond any building graph; a pickle claiming more would make igraph allocate without bound.
MAX_VERTICES = 10_000_000


def checked_graph(*args, **kwargs):
    """igraph.Graph as its pickle calls it, Graph(n, edges, directed, …), with n checked first."""
    try:
        import igraph  # pylint: disable=import-outside-toplevel
    except ImportError:
        raise BadInput("reading an igraph pickle needs python-igraph (Debian: apt-get install "
                       "python3-igraph, or `make setup`)") from None
    vertices = args[0] if args else kwargs.get("n", 0)
    if isinstance(vertices, bool) or not isinstance(vertices, int) or not 0 <= vertices <= MAX_VERTICES:
        raise BadInput(f"a graph of {vertices!r} vertices (at most {MAX_VERTICES} are read)")
    try:
        return igraph.Graph(*args, **kwargs)
    except (TypeError, ValueError, OverflowError, igraph.InternalError) as error:
        raise BadInput(f"not a valid igraph Graph ({type(error).__name__}: {error})") from None


class RestrictedUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if (module, name) == ("igraph", "Graph"):
            return checked_graph
        raise BadInput(f"refusing to load global '{module}.{name}' (only igraph.Graph is allowed): not a graph pickle")


def load_graph(data):
    check_opcodes(data)
    try:
        graph = RestrictedUnpickler(io.BytesIO(data)).load()
    except BadInput:
        raise
    except Exception as error:  # a truncated or foreign pickle fails in many ways
        raise BadInput(f"truncated or corrupt pickle ({type(error).__name__}: {error})") from None
    if type(graph).__name__ != "Graph" or not hasattr(graph, "vcount"):  # e.g. a dict or a list
        raise BadInput(f"the pickle holds a {type(graph).__name__}, not an igraph Graph")
    return graph


def vertex_ids(graph):
    if "label" not in graph.vs.attributes():
        return list(range(1, graph.vcount() + 1))
    ids = []
    for index, label in enumerate(graph.vs["label"]):
        if isinstance(label, bool) or not isinstance(label, (int, str)) or label == "":
            raise BadInput(f"vertex {index}: its label must be an integer or a text, not {label!r}")
        ids.append(label)
    seen = set()
    for index, label in enumerate(ids):
        if label in seen:
            raise BadInput(f"vertex {index}: label {label!r} is used twice")
        seen.add(label)
    return ids


def convert(graph, file_name, sha256):
    if graph.vcount() == 0:
        raise BadInput("the graph has no vertices")
    if graph.is_directed():
        raise BadInput("the graph is directed; the MESPP graphs are undirected building graphs")
    ids = vertex_ids(graph)
    links = []
    seen = set()
    for edge in graph.es:
        source, target = edge.tuple
        if source == target:
            raise BadInput(f"edge {edge.index}: a loop at vertex {ids[source]!r}")
        key = (min(source, target), max(source, target))
        if key in seen:
            raise BadInput(f"edge {edge.index}: a second link between {ids[source]!r} and {ids[target]!r}")
        seen.add(key)
        links.append({"source": ids[source], "target": ids[target]})
    if "neighbors" in graph.vs.attributes():
        for vertex in graph.vs:
            listed = vertex["neighbors"]
            if listed is not None and sorted(listed) != sorted(graph.neighbors(vertex.index)):
                raise BadInput(f"vertex {ids[vertex.index]!r}: its 'neighbors' attribute disagrees with the edges")
    name = graph["name"] if "name" in graph.attributes() and isinstance(graph["name"], str) else ""
    return {
        "directed": False,
        "multigraph": False,
        "graph": {"name": name, "source": file_name, "source_sha256": sha256,
                  "converted_by": "tools/igraph_pickle_to_map.py (python-igraph)"},
        "nodes": [{"id": vertex_id} for vertex_id in ids],
        "links": links,
    }


if __name__ == "__main__":
    sys.exit(main(sys.argv, "igraph_pickle_to_map.py",
                  lambda data, sha256, source: convert(load_graph(data), os.path.basename(source), sha256)))
