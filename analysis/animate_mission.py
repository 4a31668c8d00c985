"""One mission as an animation: what the team believed and met at every step, then how it ended.

Reads the JSON that `hazsim run … --json` writes (docs/data-formats.md, "hazsim run --json
traces"), with the structured keys of every decision (`beliefs`, `arc`, `observations`, `danger`)
and `last_entry`: nothing is parsed out of the events' text. One frame per decision, then one
for the outcome. Each frame draws the map as analysis/plot_map.py does (its layout and drawing
helpers): the vertices coloured by the team's estimate ŝ at that moment on one colour bar
(hatched: not observed yet, so ŝ is the prior's), the path so far, a ring where the team stands
and an arrow to the vertex it chose; the vertices just observed on arriving there are outlined.
The title names the step, the time, the danger drawn on entering the team's vertex and what was
observed; the last frame shows the beliefs after the last arrival, the whole path and the outcome
(exit, killed at X, step cap, stranded, trapped), with a cross where the team was killed. Under an evolving
hazard (the trace's `hazard`), every frame also shows the building as it is at that moment: a halo
behind each vertex at hazard level 2 or more, coloured by its level (the image's ground truth the
vertex shows then, from `vertices[].mode` and the `hazard` changes up to the frame's time), what
has closed by then (a black square on a closed vertex or exit, a dashed black line on a closed
link, from the `hazard` closures), and the
title counts the vertices at level 5.

    /usr/bin/python3 analysis/animate_mission.py TRACE.json --out FILE.gif|FILE.mp4 [--fps N] [--dpi N]

A GIF is written with matplotlib's PillowWriter (Debian's python3-pil), an MP4 with FFMpegWriter
when ffmpeg is on PATH. A file that is not a trace, a trace of an older hazsim, or an unknown
suffix is one line on stderr and exit status 2, with no output file: the animation is written
beside it under a temporary name and renamed when whole.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from hazsim_files import description  # noqa: E402
from plot_map import (COLOURS, NORM, TraceError, draw_killed, draw_panel, floor_link_handles, legend_handles,  # noqa: E402
                      map_layout, read_trace)

FIGURE_SIZE = (8.0, 7.0)  # inches: a frame is FIGURE_SIZE × dpi pixels
VERTEX_SIZE = 110
OBSERVED_COLOUR = "black"  # apart from the path's blue, the choice's magenta and the colour map
DECISION_KEYS = ("beliefs", "arc", "observations", "danger")
END_WORDS = {"exit": "escaped at {vertex}", "hazard": "killed at {vertex}", "step-cap": "step cap reached at {vertex}",
             "stranded": "stranded at {vertex}: no way to an exit",
             "trapped": "trapped at {vertex}: every way out has closed"}


def read_animation_trace(path):
    """A trace with the structured keys the animation draws; a TraceError otherwise."""
    trace = read_trace(path)
    older = "(written by an older hazsim): run hazsim run --json again"
    if "last_entry" not in trace:
        raise TraceError(f"{path}: the trace has no 'last_entry' {older}")
    for number, decision in enumerate(trace["decisions"]):
        for key in DECISION_KEYS:
            if key not in decision:
                raise TraceError(f"{path}: decisions[{number}] has no '{key}' {older}")
        if len(decision["beliefs"]) != len(trace["vertices"]) or any(len(b) != 5 for b in decision["beliefs"]):
            raise TraceError(f"{path}: decisions[{number}] does not hold one 5-level belief per vertex")
    if not trace["decisions"]:
        raise TraceError(f"{path}: the mission has no decision (it started at an exit): nothing to animate")
    return trace


def danger_text(danger, tau):
    if danger is None:
        return "at the start (no danger drawn yet)"
    relation = "≤" if danger["survived"] else ">"
    entry = "first entry" if danger["visit"] == 0 else f"entry {danger['visit'] + 1}"
    return f"entered with D = {danger['level']} {relation} τ = {tau} ({entry})"


def observed_text(observations):
    if not observations:
        return "nothing new observed"
    names = ", ".join(o["vertex"] for o in observations[:8]) + (", …" if len(observations) > 8 else "")
    return f"observed now: {names}"


HAZARD_COLOURS = {2: "#fde68a", 3: "#fdba74", 4: "#f87171", 5: "#991b1b"}  # levels 2..5 (1: no halo)


def hazard_levels(trace, time):
    """Every vertex's true level at `time` (a change at that time included), or None under the
    static hazard."""
    if "hazard" not in trace:
        return None
    levels = {vertex["id"]: vertex["mode"] for vertex in trace["vertices"]}
    for change in trace["hazard"]["changes"]:  # in time order
        if change["time"] > time:
            break
        levels[change["vertex"]] = change["level"]
    return [levels[vertex["id"]] for vertex in trace["vertices"]]


def closed_at(trace, time):
    """What has closed by `time` (docs/semantics.md §3.8): (vertex ids, links as id pairs); empty
    without closures."""
    vertices, links = [], []
    for closure in trace.get("hazard", {}).get("closures", []):  # in time order
        if closure["time"] > time:
            break
        if "link" in closure:
            links.append(tuple(closure["link"]))
        else:
            vertices.append(closure["vertex"])
    return vertices, links


def hazard_text(levels):
    return "" if levels is None else f"; hazard: {sum(level == 5 for level in levels)} vertices at level 5 now"


def decision_frame(trace, index):
    """Frame of decision `index`: ŝ and flags as the trace has them, what the team just met."""
    decision = trace["decisions"][index]
    unit = trace.get("time_unit", "s")
    choice = "no way to an exit" if decision["arc"] is None else f"→ {decision['arc']['target']}"
    levels = hazard_levels(trace, decision["time"])
    return {
        "kind": "decision",
        "step": decision["step"],
        "survival": [float(s) for s in decision["survival"]],
        "observed": [bool(o) for o in decision["observed"]],
        "path": trace["path"][:decision["step"] + 1],  # decision k is taken after k arcs
        "current": decision["vertex"],
        "chosen": decision["chosen"],
        "just_observed": [o["vertex"] for o in decision["observations"]],
        "killed": None,
        "hazard": levels,
        "closed": closed_at(trace, decision["time"]),
        "title": f"step {decision['step']}, t = {decision['time']:.1f} {unit}: at {decision['vertex']} {choice}\n"
                 f"{danger_text(decision['danger'], trace['tau'])}; {observed_text(decision['observations'])}"
                 f"{hazard_text(levels)}",
    }


def outcome_frame(trace):
    """The last frame: the beliefs after the last arrival, the whole path and how it ended."""
    record, last = trace["record"], trace["last_entry"]
    ids = [vertex["id"] for vertex in trace["vertices"]]
    final = trace["decisions"][-1]
    survival = [float(s) for s in final["survival"]]
    observed = [bool(o) for o in final["observed"]]
    observations = last["observations"] if last else []
    for observation in observations:  # what the team saw on its last arrival, if it went on observing
        index = ids.index(observation["vertex"])
        survival[index], observed[index] = float(observation["survival"]), True
    danger = last["danger"] if last else final["danger"]
    outcome = END_WORDS.get(record["end"], record["end"] + " at {vertex}").format(vertex=record["final_vertex"])
    unit = trace.get("time_unit", "s")
    levels = hazard_levels(trace, record["time"])
    return {
        "kind": "outcome",
        "step": record["steps"],
        "survival": survival,
        "observed": observed,
        "path": list(trace["path"]),
        "current": record["final_vertex"],
        "chosen": None,
        "just_observed": [o["vertex"] for o in observations],
        "killed": record["final_vertex"] if record["end"] == "hazard" else None,
        "hazard": levels,
        "closed": closed_at(trace, record["time"]),
        "title": f"outcome after {record['steps']} arcs, t = {record['time']:.1f} {unit}: {outcome}\n"
                 f"{danger_text(danger, trace['tau'])}; {observed_text(observations)}{hazard_text(levels)}",
    }


def animation_data(trace):
    """What the animation draws, from the trace only: the map and one frame per decision, then the
    outcome frame."""
    frames = [decision_frame(trace, i) for i in range(len(trace["decisions"]))] + [outcome_frame(trace)]
    return map_layout(trace) | {"frames": frames}


def draw_frame(axis, data, frame):
    """One frame on `axis` (cleared first): plot_map's decision panel, the vertices just observed
    outlined, and a cross where the team was killed."""
    axis.clear()
    draw_panel(axis, data, frame | {"kind": "decision"}, VERTEX_SIZE)  # a ring where the team is, its choice
    where = dict(zip(data["ids"], zip(data["x"], data["y"])))
    if frame.get("hazard") is not None:
        for level, colour in HAZARD_COLOURS.items():
            points = [where[v] for v, now in zip(data["ids"], frame["hazard"]) if now == level]
            if points:
                axis.scatter([p[0] for p in points], [p[1] for p in points], marker="o", s=VERTEX_SIZE * 4.5,
                             color=colour, alpha=0.75, linewidths=0, zorder=0.5, gid=f"hazard-{level}")
    closed_vertices, closed_links = frame.get("closed", ([], []))
    for a, b in closed_links:  # a closed link: a thick dashed black line over it
        axis.plot([where[a][0], where[b][0]], [where[a][1], where[b][1]], color="black", linestyle="--",
                  linewidth=2.5, zorder=4.5, gid="closed-link")
    if closed_vertices:  # a closed vertex or exit: a black square over it
        points = [where[v] for v in closed_vertices]
        axis.scatter([p[0] for p in points], [p[1] for p in points], marker="s", s=VERTEX_SIZE * 0.9,
                     facecolors="none", edgecolors="black", linewidths=2.2, zorder=5.6, gid="closed-vertex")
    if frame["just_observed"]:
        points = [where[v] for v in frame["just_observed"]]
        axis.scatter([p[0] for p in points], [p[1] for p in points], marker="o", s=VERTEX_SIZE * 1.9,
                     facecolors="none", edgecolors=OBSERVED_COLOUR, linewidths=2.0, zorder=5.5, gid="just-observed")
    if frame["killed"] is not None:
        draw_killed(axis, where[frame["killed"]], VERTEX_SIZE)
    axis.set_title(frame["title"], fontsize=9)


def animation_figure(data, hazard=False, closures=False):
    """The figure every frame is drawn on: the map's axes, a fixed colour bar, one legend (with the
    hazard's halos when `hazard`, and the closures' marks when `closures`)."""
    figure = plt.figure(figsize=FIGURE_SIZE)
    axis = figure.add_axes((0.03, 0.16, 0.82, 0.68))
    colour_axis = figure.add_axes((0.88, 0.2, 0.025, 0.6))
    colourbar = figure.colorbar(ScalarMappable(norm=NORM, cmap=COLOURS), cax=colour_axis)
    colourbar.set_label(f"estimated survival ŝ_j at τ = {data['tau']}")
    handles = legend_handles("where the team stands", floor_link_handles(data)) + [
        Line2D([], [], marker="o", linestyle="none", markerfacecolor="none", markeredgecolor=OBSERVED_COLOUR,
               markersize=11, markeredgewidth=1.8, label="observed on this arrival")]
    if hazard:
        handles += [Line2D([], [], marker="o", linestyle="none", markerfacecolor=colour, markeredgewidth=0, alpha=0.75,
                           markersize=12, label=f"hazard level {level} now") for level, colour in HAZARD_COLOURS.items()]
    if closures:
        handles += [Line2D([], [], marker="s", linestyle="none", markerfacecolor="none", markeredgecolor="black",
                           markersize=9, markeredgewidth=2, label="closed (vertex or exit)"),
                    Line2D([], [], color="black", linestyle="--", linewidth=2.5, label="closed link")]
    figure.legend(handles=handles, loc="lower center", ncol=3, fontsize=7.5, frameon=False)
    figure.suptitle(data["title"], fontsize=9)
    return figure, axis


def writer_for(out, fps):
    """The matplotlib writer of `out`'s suffix; a TraceError for another suffix or a missing ffmpeg."""
    suffix = os.path.splitext(out)[1].lower()
    if suffix == ".gif":
        return animation.PillowWriter(fps=fps)
    if suffix == ".mp4":
        if not animation.FFMpegWriter.isAvailable():
            raise TraceError(f"{out}: an MP4 needs ffmpeg, which is missing from PATH (write a .gif instead)")
        return animation.FFMpegWriter(fps=fps)
    raise TraceError(f"{out}: unknown suffix '{suffix}' (write .gif or .mp4)")


def write_animation(data, out, writer, dpi):
    """Draws every frame into `out`, which appears whole or not at all: the writers pick the format
    by the suffix, so the temporary name keeps it."""
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    root, suffix = os.path.splitext(out)
    temporary = f"{root}.tmp{suffix}"
    figure, axis = animation_figure(data, hazard=data["frames"][0].get("hazard") is not None,
                                    closures=any(frame["closed"] != ([], []) for frame in data["frames"]))
    try:
        with writer.saving(figure, temporary, dpi):
            for frame in data["frames"]:
                draw_frame(axis, data, frame)
                writer.grab_frame()
        os.replace(temporary, out)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise
    finally:
        plt.close(figure)


def positive(text):
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text} is not a positive whole number")
    return value


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("trace", help="JSON written by hazsim run --json")
    parser.add_argument("--out", required=True, help="the animation to write: FILE.gif or FILE.mp4")
    parser.add_argument("--fps", type=positive, default=2, help="frames per second (default 2)")
    parser.add_argument("--dpi", type=positive, default=100,
                        help=f"pixels per inch: a frame is {FIGURE_SIZE[0]:g} × {FIGURE_SIZE[1]:g} inches (default 100)")
    arguments = parser.parse_args()
    try:
        writer = writer_for(arguments.out, arguments.fps)
        trace = read_animation_trace(arguments.trace)
        try:
            data = animation_data(trace)
        except (KeyError, TypeError, ValueError, IndexError) as error:  # a key of the wrong shape
            raise TraceError(f"{arguments.trace}: not a usable hazsim run trace ({type(error).__name__}: {error})")
    except TraceError as error:
        print(f"animate_mission.py: error: {error}", file=sys.stderr)
        sys.exit(2)
    write_animation(data, arguments.out, writer, arguments.dpi)
    print(f"{arguments.out}: {len(data['frames'])} frames")


if __name__ == "__main__":
    main()
