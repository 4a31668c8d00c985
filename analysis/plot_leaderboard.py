"""The leaderboard's trade-off: each planner's gain over the shortest-path baseline against the time
it takes to decide, one panel per scenario set, one marker per modality.

Reads only `leaderboard.csv` (written by `hazsim study scenarios/leaderboard.toml`; columns in
docs/data-formats.md): the rows with tau = "mean" (gain averaged over τ, with its paired 95 %
interval as an error bar) and their measured µs per decision (log scale). `--reference R` draws
the gains against the leaderboard's reference planner R instead ("mine − risk-aware": the
`gain_vs_reference` columns, paired run by run with R at the same modality); a leaderboard
measures only against its baseline and its `reference`, named in DIR/leaderboard.toml.
`--planner P` keeps P's points. A surrogate vision source is named in the title (pass
--surrogate, as `make experiment` does).

    /usr/bin/python3 analysis/plot_leaderboard.py DIR [--planner P] [--reference R] [--out PNG] [--surrogate]
"""

import argparse
import csv
import math
import os
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from hazsim_files import LayoutError, description, run, save_figure  # noqa: E402

COLUMNS = ["planner", "modality", "scenario_set", "tau", "rate", "gain_vs_baseline", "gain_ci_low",
           "gain_ci_high", "gap_closed", "us_per_decision"]
MARKERS = {"no-sensor": "s", "vision": "^", "VL-10": "o", "oracle": "*"}


def read_leaderboard(path):
    if not os.path.exists(path):
        raise LayoutError(f"{path}: no such file")
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or any(column not in rows[0] for column in COLUMNS):
        raise LayoutError(f"{path}: not a hazsim leaderboard.csv (expected the columns {', '.join(COLUMNS)})")
    return rows


GAIN_COLUMNS = {"baseline": ("gain_vs_baseline", "gain_ci_low", "gain_ci_high"),
                "reference": ("gain_vs_reference", "reference_ci_low", "reference_ci_high")}


def leaderboard_reference(directory):
    """The reference planner the leaderboard measured against (its `reference`, default risk-aware)."""
    path = os.path.join(directory, "leaderboard.toml")
    if not os.path.exists(path):
        raise LayoutError(f"{path}: no such file (the leaderboard that ran names its reference)")
    with open(path, "rb") as handle:
        try:
            return tomllib.load(handle).get("reference", "risk-aware")
        except tomllib.TOMLDecodeError as error:
            raise LayoutError(f"{path}: not TOML ({error})") from None


def leaderboard_figure_data(rows, against="baseline", planner=None):
    """Per set, in the file's order: (planner, modality, gain, low, high, µs) of every mean row, in
    points, against the baseline or the reference (`against`), of every planner or of `planner`
    only; planners that never decide (µs 0) are placed at the smallest time measured."""
    sets = {}
    for row in rows:
        if row["tau"] != "mean" or (planner is not None and row["planner"] != planner):
            continue
        try:
            values = [100 * float(row[key]) for key in GAIN_COLUMNS[against]]
            micros = float(row["us_per_decision"])
        except ValueError as error:
            raise LayoutError(f"leaderboard.csv: a number does not parse ({error})") from error
        sets.setdefault(row["scenario_set"], []).append((row["planner"], row["modality"], *values, micros))
    if not sets:
        raise LayoutError("leaderboard.csv: no row with tau = mean" + (f" of planner '{planner}'" if planner else ""))
    return sets


def draw_leaderboard(sets, title, ylabel="gain over the shortest path, mean over τ (points)"):
    planners = sorted({entry[0] for entries in sets.values() for entry in entries})
    colours = {planner: plt.cm.tab10(i % 10) for i, planner in enumerate(planners)}
    figure, axes = plt.subplots(1, len(sets), figsize=(4.6 * len(sets), 4.4), squeeze=False, sharey=True)
    for axis, (name, entries) in zip(axes[0], sets.items()):
        smallest = min((e[5] for e in entries if e[5] > 0), default=1.0)
        for planner, modality, gain, low, high, micros in entries:
            x = micros if micros > 0 else smallest
            axis.errorbar(x, gain, yerr=[[gain - low], [high - gain]], fmt=MARKERS.get(modality, "D"),
                          color=colours[planner], markersize=7, capsize=2, alpha=0.85)
        axis.set_xscale("log")
        axis.axhline(0, color="grey", linewidth=0.8)
        axis.set_title(name)
        axis.set_xlabel("µs per decision (measured)")
        axis.grid(True, which="both", alpha=0.3)
    axes[0][0].set_ylabel(ylabel)
    handles = [plt.Line2D([], [], color=colours[p], marker="o", linestyle="", label=p) for p in planners]
    handles += [plt.Line2D([], [], color="black", marker=m, linestyle="", label=k) for k, m in MARKERS.items()]
    figure.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=8, frameon=False)
    figure.suptitle(title)
    figure.tight_layout(rect=(0, 0.1 + 0.03 * math.ceil(len(handles) / 6), 1, 1))
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("directory", help="a leaderboard's output directory (holding leaderboard.csv)")
    parser.add_argument("--planner", help="draw only this planner's points")
    parser.add_argument("--reference", help="the leaderboard's reference planner: gains against it, not the baseline")
    parser.add_argument("--out", help="PNG to write (default: DIRECTORY/leaderboard.png)")
    parser.add_argument("--surrogate", action="store_true", help="say that vision came from the surrogate CNN")
    args = parser.parse_args()
    against, ylabel = "baseline", "gain over the shortest path, mean over τ (points)"
    if args.reference:
        measured = leaderboard_reference(args.directory)
        if args.reference != measured:
            raise LayoutError(f"{args.directory}: this leaderboard measured its planners against its baseline and "
                              f"'{measured}' only, not '{args.reference}' (set `reference` in the leaderboard file)")
        against, ylabel = "reference", f"gain over {measured}, same modality, mean over τ (points)"
    rows = read_leaderboard(os.path.join(args.directory, "leaderboard.csv"))
    sets = leaderboard_figure_data(rows, against, args.planner)
    title = "Gain against decision time" + (" (vision: SURROGATE CNN)" if args.surrogate else "")
    out = args.out or os.path.join(args.directory, "leaderboard.png")
    save_figure(draw_leaderboard(sets, title, ylabel), out, dpi=100)
    print(out)


if __name__ == "__main__":
    run(main)
