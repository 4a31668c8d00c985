"""The map drawn from its coordinates, each vertex coloured by the danger it holds in one run,
with that run's mission path.

Reads the JSON that `hazsim run … --json FILE` writes (the map, the run's world — each vertex's
image and true danger PMF — and the mission's path). A vertex's colour is P(D > τ) under its
image's true PMF: the chance that entering it kills the team. A surrogate vision source is named
in the title when the mission used vision.

    /usr/bin/python3 analysis/plot_map.py TRACE.json [--out PNG]
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402


def read_trace(path):
    try:
        with open(path, encoding="utf-8") as handle:
            trace = json.load(handle)
    except (OSError, ValueError) as error:
        print(f"plot_map.py: error: {path}: {error}", file=sys.stderr)
        sys.exit(2)
    for key in ("vertices", "links", "path", "tau", "record"):
        if key not in trace:
            print(f"plot_map.py: error: {path}: not a hazsim run trace (no '{key}')", file=sys.stderr)
            sys.exit(2)
    if not all("x" in vertex for vertex in trace["vertices"]):
        print(f"plot_map.py: error: {path}: the map has vertices without coordinates", file=sys.stderr)
        sys.exit(2)
    return trace


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace", help="JSON written by hazsim run --json")
    parser.add_argument("--out", help="PNG to write (default: the trace's name with .png)")
    arguments = parser.parse_args()
    trace = read_trace(arguments.trace)
    out = arguments.out or os.path.splitext(arguments.trace)[0] + ".png"

    position = {vertex["id"]: (vertex["x"], vertex["y"]) for vertex in trace["vertices"]}
    figure, axis = plt.subplots(figsize=(11, 6.4), constrained_layout=True)
    for source, target in trace["links"]:
        (x0, y0), (x1, y1) = position[source], position[target]
        axis.plot([x0, x1], [y0, y1], color="0.75", linewidth=1.0, zorder=1)

    path = [position[v] for v in trace["path"]]
    axis.plot([p[0] for p in path], [p[1] for p in path], color="tab:blue", linewidth=3.0, alpha=0.55, zorder=2,
              label=f"path ({trace['record']['steps']} arcs)")
    for (x0, y0), (x1, y1) in zip(path, path[1:]):
        axis.annotate("", xy=(x1, y1), xytext=(x0, y0), zorder=3,
                      arrowprops=dict(arrowstyle="->", color="tab:blue", linewidth=1.2))

    danger = [1.0 - vertex["survival"] for vertex in trace["vertices"]]
    colours = plt.cm.RdYlGn_r
    norm = Normalize(vmin=0.0, vmax=1.0)
    xs = [vertex["x"] for vertex in trace["vertices"]]
    ys = [vertex["y"] for vertex in trace["vertices"]]
    points = axis.scatter(xs, ys, c=danger, cmap=colours, norm=norm, s=110, edgecolors="black", linewidths=0.6,
                          zorder=4)
    for vertex in trace["vertices"]:
        axis.annotate(vertex["id"], (vertex["x"], vertex["y"]), textcoords="offset points", xytext=(0, 7),
                      ha="center", fontsize=6.5, zorder=5)
    exits = [vertex for vertex in trace["vertices"] if vertex["exit"]]
    axis.scatter([v["x"] for v in exits], [v["y"] for v in exits], marker="s", s=260, facecolors="none",
                 edgecolors="tab:green", linewidths=2.0, zorder=5, label="exit")
    sx, sy = position[trace["start"]]
    axis.scatter([sx], [sy], marker="o", s=300, facecolors="none", edgecolors="tab:blue", linewidths=2.0, zorder=5,
                 label="start")
    end = trace["record"]
    fx, fy = position[end["final_vertex"]]
    if end["end"] == "hazard":
        # Behind the vertex, large enough to show around it: the vertex keeps its colour.
        axis.scatter([fx], [fy], marker="x", s=520, color="black", linewidths=3.0, zorder=3.5, label="killed here")

    colourbar = figure.colorbar(points, ax=axis, shrink=0.85)
    colourbar.set_label(f"P(D > τ = {trace['tau']}) of the vertex's image in this run")
    axis.set_aspect("equal")
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)")
    axis.legend(loc="lower left", fontsize=8, markerscale=0.5)
    title = (f"{trace['scenario']}, run {trace['run']}: {trace['planner']} with {trace['modality']}, τ = {trace['tau']}"
             f" — {end['end']} after {end['steps']} arcs, {end['path_length']:.1f} m")
    uses_vision = trace["modality"] == "vision" or trace["modality"].startswith("VL-")
    if uses_vision and trace.get("vision_source") == "surrogate":
        title += "\nvision estimates: SURROGATE CNN (not a real network)"
    axis.set_title(title, fontsize=10)
    figure.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
