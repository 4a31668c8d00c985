"""What the plot tests read back from a drawn matplotlib Figure, shared by analysis_plots_test.py
and sweep_plots_test.py: the analysis scripts imported as modules, the numbers an errorbar
container draws, and the per-vertex values, markers and path of plot_map's panels checked
against the trace they came from."""

import importlib
import os
import sys

import matplotlib
import numpy as np

ANALYSIS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "analysis")


def analysis_module(name):
    """An analysis script as a module (its drawing functions return Figures without saving)."""
    if ANALYSIS not in sys.path:
        sys.path.insert(0, ANALYSIS)
    return importlib.import_module(name)


def axes_by_gid(figure, prefix):
    """The figure's axes whose gid starts with `prefix` (the scripts tag their panels), in order."""
    return [axis for axis in figure.axes if (axis.get_gid() or "").startswith(prefix)]


def errorbar_data(container):
    """(marker x, marker y, bar x, bar bottom, bar top) of one ErrorbarContainer."""
    marker_x, marker_y = container.lines[0].get_xydata().T
    segments = np.array(container.lines[2][0].get_segments())  # [point, end, (x, y)]
    return marker_x, marker_y, segments[:, 0, 0], segments[:, :, 1].min(axis=1), segments[:, :, 1].max(axis=1)


def legend_texts(axis):
    legend = axis.get_legend()
    return [] if legend is None else [text.get_text() for text in legend.get_texts()]


def map_panel_values(axis, positions):
    """vertex index → the value its scatter point is coloured by, and the set of vertices drawn
    as not observed; `positions` maps (x, y) to the vertex index."""
    values = {}
    unobserved = set()
    for collection in axis.collections:
        gid = collection.get_gid() or ""
        if not gid.startswith("vertices-"):
            continue
        for (x, y), value in zip(collection.get_offsets(), collection.get_array()):
            vertex = positions[(float(x), float(y))]
            values[vertex] = float(value)
            if gid == "vertices-unobserved":
                unobserved.add(vertex)
    return values, unobserved


def marker_position(axis, gid):
    """(x, y) of the single point of the scatter tagged `gid`, or None when it is not drawn."""
    for collection in axis.collections:
        if collection.get_gid() == gid:
            (x, y), = collection.get_offsets()
            return float(x), float(y)
    return None


def path_points(axis):
    """The (x, y) points of the line tagged "path", [] when none is drawn (no arc walked yet)."""
    for line in axis.get_lines():
        if line.get_gid() == "path":
            return [(float(x), float(y)) for x, y in line.get_xydata()]
    return []


def face_colours(axis):
    """vertex scatter's RGBA face colours with the values they came from (after a draw)."""
    pairs = []
    for collection in axis.collections:
        if (collection.get_gid() or "").startswith("vertices-"):
            pairs.extend(zip(collection.get_array(), collection.get_facecolors()))
    return pairs


def check_map_figure(test, figure, trace, shown_steps):
    """Every decision panel colours each vertex by that decision's ŝ (hatching the unobserved),
    rings the team's vertex and the chosen one; the last panel shows the true survival."""
    positions = {(float(v["x"]), float(v["y"])): i for i, v in enumerate(trace["vertices"])}
    test.assertEqual(len(positions), len(trace["vertices"]), "vertices at distinct places")
    where = {v["id"]: (float(v["x"]), float(v["y"])) for v in trace["vertices"]}
    panels = axes_by_gid(figure, "decision:")
    test.assertEqual(len(panels), len(shown_steps))
    figure.canvas.draw()  # face colours are computed from the values at draw time
    for axis, step in zip(panels, shown_steps):
        decision = next(d for d in trace["decisions"] if d["step"] == step)
        values, unobserved = map_panel_values(axis, positions)
        test.assertEqual(values, dict(enumerate(decision["survival"])), f"step {step}: colours are ŝ")
        test.assertEqual(unobserved, {i for i, o in enumerate(decision["observed"]) if not o})
        test.assertEqual(marker_position(axis, "current"), where[decision["vertex"]])
        test.assertEqual(marker_position(axis, "chosen"),
                         None if decision["chosen"] is None else where[decision["chosen"]])
        test.assertIn(f"step {step}", axis.get_title())
        walked = [where[v] for v in trace["path"][:step + 1]]  # decision k comes after k arcs
        test.assertEqual(path_points(axis), walked if len(walked) > 1 else [])
        for value, colour in face_colours(axis):  # red (death likely) to green, 0..1
            np.testing.assert_allclose(colour, matplotlib.colormaps["RdYlGn"](value), atol=1e-12)
    (truth,) = axes_by_gid(figure, "truth:")
    values, unobserved = map_panel_values(truth, positions)
    test.assertEqual(values, {i: v["survival"] for i, v in enumerate(trace["vertices"])})
    test.assertEqual(unobserved, set())
    test.assertEqual(marker_position(truth, "start"), where[trace["start"]])
    test.assertEqual(path_points(truth), [where[v] for v in trace["path"]])
