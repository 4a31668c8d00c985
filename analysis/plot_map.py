"""One mission on the map, as small multiples: what the team believed at its choices, and what
was really there.

Reads the JSON that `hazsim run … --json FILE` writes (docs/data-formats.md, "hazsim run --json
traces"): the map, the run's world, the path, and at every planner call (`decisions`) the
estimated survival ŝ_j of every vertex and whether it had been observed. Each decision panel
colours the vertices by ŝ_j at that moment (hatched: not observed yet, so ŝ_j is still the
prior's), draws the path so far, rings the team's vertex and points to the vertex chosen next. The
last panel is the run's truth: each vertex coloured by its true survival s_j = P(D ≤ τ) under its
image's PMF, with the whole path. One colour scale serves every panel. By default the decisions
shown are up to 6 spread over the mission (the first and the last included); `--step K` shows the
decision taken after K arcs instead. A surrogate vision source is named in the title when the
mission used vision.

    /usr/bin/python3 analysis/plot_map.py TRACE.json [--step K] [--out PNG]
"""

import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from hazsim_files import description, save_figure  # noqa: E402

DECISION_PANELS = 6
COLOURS = plt.cm.RdYlGn  # red: likely death, green: likely survival
NORM = Normalize(vmin=0.0, vmax=1.0)
PATH_COLOUR = "tab:blue"
CHOICE_COLOUR = "magenta"


class TraceError(Exception):
    """A file that is not a usable `hazsim run --json` trace."""


def read_trace(path):
    try:
        with open(path, encoding="utf-8") as handle:
            trace = json.load(handle)
    except (OSError, ValueError) as error:
        raise TraceError(f"{path}: {error}") from None
    if not isinstance(trace, dict):
        raise TraceError(f"{path}: not a hazsim run trace (not a JSON object)")
    for key in ("vertices", "links", "path", "tau", "record"):
        if key not in trace:
            raise TraceError(f"{path}: not a hazsim run trace (no '{key}')")
    if "decisions" not in trace:
        raise TraceError(f"{path}: the trace has no 'decisions' (written by an older hazsim): "
                         "run hazsim run --json again")
    for number, decision in enumerate(trace["decisions"]):
        if any(len(decision.get(key, ())) != len(trace["vertices"]) for key in ("survival", "observed")):
            raise TraceError(f"{path}: decisions[{number}] does not hold one survival and one observed flag per vertex")
    return trace


def spread(count, wanted):
    """Up to `wanted` indices of 0..count-1, evenly spread, the first and the last included."""
    if count <= wanted:
        return list(range(count))
    return sorted(set(int(round(i)) for i in np.linspace(0, count - 1, wanted)))


def walked(record, trace):
    """The path length as the trace measures it: metres, or arcs on a map without lengths."""
    unit = trace.get("length_unit", "m")
    if unit == "arcs":
        return ""  # the arcs are already counted beside it
    return f", {record['path_length']:.1f} {unit}"


def decision_title(decision, number, count, survival_of, time_unit="s"):
    choice = "no way to an exit" if decision["chosen"] is None else (
        f"→ {decision['chosen']} (ŝ = {survival_of(decision['chosen']):.2f})")
    return (f"decision {number}/{count}: step {decision['step']}, t = {decision['time']:.1f} {time_unit}\n"
            f"at {decision['vertex']} {choice}")


def decision_panel(trace, index):
    """Panel data of decision `index`: ŝ and observed flags as the trace has them, the path so far."""
    decision = trace["decisions"][index]
    ids = [vertex["id"] for vertex in trace["vertices"]]
    survival = [float(s) for s in decision["survival"]]
    return {
        "kind": "decision",
        "step": decision["step"],
        "survival": survival,
        "observed": [bool(o) for o in decision["observed"]],
        "path": trace["path"][:decision["step"] + 1],  # decision k is taken after k arcs
        "current": decision["vertex"],
        "chosen": decision["chosen"],
        "title": decision_title(decision, index + 1, len(trace["decisions"]), lambda v: survival[ids.index(v)],
                                trace.get("time_unit", "s")),
    }


def truth_panel(trace):
    record = trace["record"]
    return {
        "kind": "truth",
        "survival": [float(vertex["survival"]) for vertex in trace["vertices"]],
        "observed": [True] * len(trace["vertices"]),
        "path": list(trace["path"]),
        "current": None,
        "chosen": None,
        "killed": record["final_vertex"] if record["end"] == "hazard" else None,
        "title": f"truth of this run: s_j = P(D ≤ τ) of each vertex's image\nwhole path: {record['end']} after "
                 f"{record['steps']} arcs{walked(record, trace)}",
    }


def figure_title(trace):
    record = trace["record"]
    title = (f"{trace['scenario']}, run {trace['run']}: {trace['planner']} with {trace['modality']},"
             f" τ = {trace['tau']}"
             f" — {record['end']} after {record['steps']} arcs{walked(record, trace)},"
             f" {len(trace['decisions'])} decisions")
    uses_vision = trace["modality"] == "vision" or trace["modality"].startswith("VL-")
    if uses_vision and trace.get("vision_source") == "surrogate":
        title += "\nvision estimates: SURROGATE CNN (not a real network)"
    return title


def spectral_layout(ids, links):
    """Positions for a map without coordinates: the eigenvectors of the second and third smallest
    eigenvalues of the links' graph Laplacian (numpy's symmetric eigensolver: deterministic), each
    signed so that its largest-magnitude entry is positive. Neighbours land near each other."""
    index = {vertex: i for i, vertex in enumerate(ids)}
    n = len(ids)
    laplacian = np.zeros((n, n))
    for source, target, *_ in links:  # a trace's links also carry their length
        a, b = index[source], index[target]
        if a != b:
            laplacian[a, b] = laplacian[b, a] = -1.0
    np.fill_diagonal(laplacian, 0.0)
    np.fill_diagonal(laplacian, -laplacian.sum(axis=1))
    if n < 3:
        return [float(i) for i in range(n)], [0.0] * n
    _, vectors = np.linalg.eigh(laplacian)
    coordinates = []
    for column in (1, 2):
        vector = vectors[:, column]
        if vector[np.argmax(np.abs(vector))] < 0:
            vector = -vector
        coordinates.append([float(v) for v in vector])
    return coordinates[0], coordinates[1]


def map_layout(trace):
    """The map as every figure of a trace draws it (here and in animate_mission.py): the figure's
    title, the vertices' positions (their coordinates, else a spectral layout of the links, which
    the title then says), the exits, the links and the start."""
    ids = [vertex["id"] for vertex in trace["vertices"]]
    title = figure_title(trace)
    if all("x" in vertex for vertex in trace["vertices"]):
        x = [float(vertex["x"]) for vertex in trace["vertices"]]
        y = [float(vertex["y"]) for vertex in trace["vertices"]]
        layout = "coordinates"
    else:
        x, y = spectral_layout(ids, trace["links"])
        layout = "spectral"
        title += "\nlayout: spectral, from the links (the map has no coordinates; lengths count arcs)"
    x, floor_labels = floors_side_by_side(trace["vertices"], x, y)
    links = [tuple(link[:2]) for link in trace["links"]]  # (source, target); the length is not drawn
    return {
        "title": title,
        "layout": layout,
        "tau": trace["tau"],
        "ids": ids,
        "x": x,
        "y": y,
        "exit": [bool(vertex["exit"]) for vertex in trace["vertices"]],
        "links": links,
        "link_kinds": trace.get("link_kinds", ["walk"] * len(links)),
        "floor_labels": floor_labels,
        "start": trace["start"],
    }


FLOOR_GAP = 0.25  # between floors drawn side by side, as a fraction of one floor's width
FLOOR_LINK_COLOURS = {"stairs": "tab:purple", "elevator": "tab:brown"}


def floors_side_by_side(vertices, x, y):
    """A building of several floors drawn as its floors side by side, the lowest on the left: each
    floor's x is shifted by its rank times the widest floor's width (plus a gap). Returns the new x
    and one label per floor, (x, y, text) above the floor's middle; a map with one floor (or none
    given) keeps its x and has no label."""
    floors = sorted({vertex["floor"] for vertex in vertices if "floor" in vertex})
    if len(floors) < 2:
        return x, []
    floor_of = [vertex.get("floor", floors[0]) for vertex in vertices]
    width = max(max(x) - min(x), 1e-9)
    step = width * (1 + FLOOR_GAP)
    rank = {floor: i for i, floor in enumerate(floors)}
    shifted = [xi + rank[f] * step for xi, f in zip(x, floor_of)]
    top = max(y) + 0.06 * max(max(y) - min(y), 1e-9)
    labels = [(min(x) + rank[f] * step + width / 2, top, f"floor {f}") for f in floors]
    return shifted, labels


def map_figure_data(trace, step=None):
    """What the figure draws, from the trace only: the map, then one panel per decision shown
    (ŝ and observed flags per vertex, in vertex order) and the truth panel last."""
    decisions = trace["decisions"]
    if step is None:
        shown = spread(len(decisions), DECISION_PANELS)
    else:
        shown = [i for i, decision in enumerate(decisions) if decision["step"] == step]
        if not shown:
            steps = f"0..{decisions[-1]['step']}" if decisions else "none"
            raise TraceError(f"no decision at step {step} (the mission's decisions are at steps {steps})")
    return map_layout(trace) | {"panels": [decision_panel(trace, i) for i in shown] + [truth_panel(trace)]}


def draw_path(axis, path, where):
    points = [where[v] for v in path]
    if len(points) > 1:
        axis.plot([p[0] for p in points], [p[1] for p in points], color=PATH_COLOUR, linewidth=2.6, alpha=0.5,
                  zorder=2, gid="path")
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        axis.annotate("", xy=(x1, y1), xytext=(x0, y0), zorder=3,
                      arrowprops=dict(arrowstyle="->", color=PATH_COLOUR, linewidth=1.0))


def draw_vertices(axis, data, panel, size):
    """Two scatters in vertex order, observed and not yet observed, both coloured by the panel's
    survival values (ŝ or s) on the one shared scale."""
    survival = np.asarray(panel["survival"])
    observed = np.asarray(panel["observed"])
    x, y = np.asarray(data["x"]), np.asarray(data["y"])
    mappable = None
    for seen, gid in ((True, "vertices-observed"), (False, "vertices-unobserved")):
        chosen = observed == seen
        if not chosen.any():
            continue
        style = dict(edgecolors="black", linewidths=0.6) if seen else dict(edgecolors="0.35", linewidths=0.5,
                                                                          hatch="//////")
        points = axis.scatter(x[chosen], y[chosen], c=survival[chosen], cmap=COLOURS, norm=NORM, s=size, zorder=4,
                              **style)
        points.set_gid(gid)
        mappable = points
    return mappable


def draw_killed(axis, point, size):
    # Behind the vertex, large enough to show around it: the vertex keeps its colour.
    axis.scatter([point[0]], [point[1]], marker="x", s=size * 4.5, color="black", linewidths=2.6, zorder=3.5,
                 gid="killed")


def draw_panel(axis, data, panel, size):
    where = dict(zip(data["ids"], zip(data["x"], data["y"])))
    for (source, target), kind in zip(data["links"], data["link_kinds"]):
        (x0, y0), (x1, y1) = where[source], where[target]
        if kind == "walk":
            axis.plot([x0, x1], [y0, y1], color="0.78", linewidth=0.9, zorder=1)
        else:  # stairs and elevators join floors drawn side by side: a dashed arc above the floors
            axis.annotate("", xy=(x1, y1), xytext=(x0, y0), zorder=0.9, gid=kind,
                          arrowprops=dict(arrowstyle="-", linestyle="--", linewidth=0.8, alpha=0.6,
                                          color=FLOOR_LINK_COLOURS[kind], connectionstyle="arc3,rad=-0.2"))
    for label_x, label_y, text in data["floor_labels"]:
        axis.text(label_x, label_y, text, ha="center", va="bottom", fontsize=7, color="0.3")
    if data["floor_labels"]:  # room above the floors for the labels and the arcs
        low, high = min(data["y"]), max(data["y"])
        axis.set_ylim(low - 0.1 * (high - low), high + 0.45 * (high - low))
    draw_path(axis, panel["path"], where)
    mappable = draw_vertices(axis, data, panel, size)
    exits = [where[v] for v, is_exit in zip(data["ids"], data["exit"]) if is_exit]
    axis.scatter([p[0] for p in exits], [p[1] for p in exits], marker="s", s=size * 2.6, facecolors="none",
                 edgecolors="tab:green", linewidths=1.8, zorder=5)
    if panel["kind"] == "decision":
        cx, cy = where[panel["current"]]
        axis.scatter([cx], [cy], marker="o", s=size * 3.2, facecolors="none", edgecolors=PATH_COLOUR, linewidths=2.2,
                     zorder=6, gid="current")
        if panel["chosen"] is not None:
            nx, ny = where[panel["chosen"]]
            axis.annotate("", xy=(nx, ny), xytext=(cx, cy), zorder=6,
                          arrowprops=dict(arrowstyle="-|>", color=CHOICE_COLOUR, linewidth=2.2, mutation_scale=14))
            axis.scatter([nx], [ny], marker="o", s=size * 3.2, facecolors="none", edgecolors=CHOICE_COLOUR,
                         linewidths=2.2, zorder=6, gid="chosen")
    else:
        sx, sy = where[data["start"]]
        axis.scatter([sx], [sy], marker="o", s=size * 3.2, facecolors="none", edgecolors=PATH_COLOUR, linewidths=2.2,
                     zorder=6, gid="start")
        if panel["killed"] is not None:
            draw_killed(axis, where[panel["killed"]], size)
        for vertex, x, y in zip(data["ids"], data["x"], data["y"]):
            axis.annotate(vertex, (x, y), textcoords="offset points", xytext=(0, 5), ha="center", fontsize=5.5,
                          zorder=7)
    axis.set_title(panel["title"], fontsize=8.5)
    axis.set_aspect("equal")
    axis.set_xticks([])
    axis.set_yticks([])
    return mappable


def legend_handles(stands="where the team stands (truth: start)", floor_handles=()):
    ring = dict(marker="o", linestyle="none", markerfacecolor="none", markersize=9, markeredgewidth=2)
    return [
        Line2D([], [], color=PATH_COLOUR, linewidth=2.6, alpha=0.5, label="path so far"),
        Line2D([], [], markeredgecolor=PATH_COLOUR, label=stands, **ring),
        Line2D([], [], markeredgecolor=CHOICE_COLOUR, label="vertex chosen next", **ring),
        Line2D([], [], marker="s", linestyle="none", markerfacecolor="none", markeredgecolor="tab:green",
               markersize=9, markeredgewidth=2, label="exit"),
        Line2D([], [], marker="o", linestyle="none", markerfacecolor="0.85", markeredgecolor="black", markersize=7,
               label="observed: ŝ from its observation"),
        Patch(facecolor="0.85", edgecolor="0.35", hatch="//////", linewidth=0.5,
              label="not observed yet: ŝ of the prior"),
        Line2D([], [], marker="x", linestyle="none", color="black", markersize=9, markeredgewidth=2.5,
               label="killed here"),
    ] + list(floor_handles)


def floor_link_handles(data):
    """Legend entries for the kinds of link between floors that the map has."""
    return [Line2D([], [], color=FLOOR_LINK_COLOURS[kind], linestyle="--", alpha=0.6, label=f"{kind} (between floors)")
            for kind in ("stairs", "elevator") if kind in data["link_kinds"]]


def draw_map(data):
    """The figure of `map_figure_data`: a grid of panels, a shared colour bar and one legend."""
    count = len(data["panels"])
    columns = min(4, count)
    rows = math.ceil(count / columns)
    spare = rows * columns > count  # a free slot holds the legend
    figure, axes = plt.subplots(rows, columns, figsize=(4.3 * columns + 1.2, 3.7 * rows + 1.3), squeeze=False,
                                constrained_layout=True)
    size = 60 if count > 2 else 90
    mappable = None
    for number, (axis, panel) in enumerate(zip(axes.flat, data["panels"])):
        axis.set_gid(f"{panel['kind']}:{number}")
        mappable = draw_panel(axis, data, panel, size) or mappable
    for axis in list(axes.flat)[count:]:
        axis.set_axis_off()
    handles = legend_handles(floor_handles=floor_link_handles(data))
    if spare:
        list(axes.flat)[-1].legend(handles=handles, loc="center", fontsize=8, frameon=False)
    else:
        figure.legend(handles=handles, loc="lower center", ncol=4, fontsize=8, frameon=False)
        figure.get_layout_engine().set(rect=(0, 0.09, 1, 0.91))  # room for the legend below the panels
    colourbar = figure.colorbar(mappable, ax=axes, shrink=0.8, pad=0.01)
    colourbar.set_label(f"survival at τ = {data['tau']}: estimated ŝ_j (decisions), true s_j (truth)")
    figure.suptitle(data["title"], fontsize=10)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("trace", help="JSON written by hazsim run --json")
    parser.add_argument("--step", type=int, help="show only the decision taken after this many arcs")
    parser.add_argument("--out", help="PNG to write (default: the trace's name with .png)")
    arguments = parser.parse_args()
    try:
        trace = read_trace(arguments.trace)
        data = map_figure_data(trace, arguments.step)
    except TraceError as error:
        print(f"plot_map.py: error: {error}", file=sys.stderr)
        sys.exit(2)
    out = arguments.out or os.path.splitext(arguments.trace)[0] + ".png"
    figure = draw_map(data)
    save_figure(figure, out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
