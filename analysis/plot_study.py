"""A study's gains: how much each sensing modality gains over the shortest-path baseline across the
scenarios of a family, and how that compares with what knowing the truth would gain.

Reads only a study's `study.csv` (written by `hazsim study`, columns in docs/data-formats.md). Each
scenario's gain is its mean over τ of the paired difference with the baseline. Top row, one panel
per variant: box plots of those gains per modality of a planner (`--planner`, default risk-aware;
`--planner all`: every planner but the baseline, boxes named planner/modality) (box: quartiles,
whiskers: 1.5 IQR, points: every scenario). With `--reference PLANNER[/MODALITY]` each gain is the
planner's minus that planner's, scenario by scenario and τ by τ (the same modality when none is
named): "mine − risk-aware". Bottom row: each scenario's gain against its oracle headroom (the
planner's oracle gain, minus the reference's gain when there is one), for vision, VL-10 and
VLt-10, with the diagonal where a modality would capture all of it. A surrogate vision source is
named in the title (the study's vision source is not in study.csv: pass --surrogate, as `make
experiment` does from the study's results).

    /usr/bin/python3 analysis/plot_study.py STUDY_DIR_OR_CSV [--planner P] [--reference R[/M]] [--out PNG] [--surrogate]
"""

import argparse
import csv
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hazsim_files import LayoutError, description, run, save_figure  # noqa: E402

COLUMNS = ["scenario", "variant", "planner", "modality", "tau", "gain"]
HEADROOM_MODALITIES = ("vision", "VL-10", "VLt-10")


def read_study(path):
    if not os.path.exists(path):
        raise LayoutError(f"{path}: no such file")
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or any(column not in rows[0] for column in COLUMNS):
        raise LayoutError(f"{path}: not a hazsim study.csv (expected the columns {', '.join(COLUMNS)})")
    return rows


def mean_gains(rows):
    """(variant, planner, modality, scenario) -> {τ: gain in points}, in the study's order."""
    gains = defaultdict(dict)
    for row in rows:
        if row["gain"] != "":
            key = (row["variant"], row["planner"], row["modality"], row["scenario"])
            gains[key][row["tau"]] = 100 * float(row["gain"])
    return gains


def study_figure_data(rows, planner="risk-aware", reference=None):
    """Per variant: each modality's gains (one per scenario, mean over τ, in points; with a
    reference (planner, modality or None), minus the reference's, τ by τ) and each scenario's
    oracle headroom, in the order the study lists them. `planner` "all": every planner with gains,
    keyed planner/modality."""
    gains_of = mean_gains(rows)
    planners = [planner] if planner != "all" else list(dict.fromkeys(p for (_, p, _, _) in gains_of))
    variants = list(dict.fromkeys(v for (v, _, _, _) in gains_of))
    data = {"planner": planner, "reference": reference, "variants": []}

    def against(variant, mine, modality, scenario, their_modality):
        """The mean over τ of mine − the reference at `their_modality` (unless the reference names
        its own), or mine alone without a reference; None where either is missing."""
        own = gains_of.get((variant, mine, modality, scenario))
        if not own:
            return None
        if reference is None:
            return float(np.mean(list(own.values())))
        theirs = gains_of.get((variant, reference[0], reference[1] or their_modality, scenario), {})
        differences = [own[tau] - theirs[tau] for tau in own if tau in theirs]
        return float(np.mean(differences)) if differences else None

    for variant in variants:
        scenarios = sorted({s for (v, _, _, s) in gains_of if v == variant})
        gains, headroom_of = {}, {}
        for mine in planners:
            modalities = list(dict.fromkeys(m for (v, p, m, _) in gains_of if v == variant and p == mine))
            for modality in modalities:
                if reference is not None and (mine, modality) == (reference[0], reference[1] or modality):
                    continue  # a planner minus itself
                values = [against(variant, mine, modality, s, modality) for s in scenarios]
                if any(value is not None for value in values):
                    key = modality if len(planners) == 1 else f"{mine}/{modality}"
                    gains[key] = np.array([value for value in values if value is not None])
                    # The headroom: the planner's oracle gain, minus the reference's gain at this modality.
                    oracle = [against(variant, mine, "oracle", s, modality) for s in scenarios]
                    headroom_of[key] = np.array([value if value is not None else 0.0 for value in oracle])
        first = next(iter(headroom_of.values()), np.zeros(len(scenarios)))
        headroom = headroom_of.get("oracle", first if reference is None else np.zeros(len(scenarios)))
        data["variants"].append({"name": variant, "scenarios": scenarios, "gains": gains, "headroom": headroom,
                                 "headroom_of": headroom_of})
    return data


def draw_study(data, title):
    variants = data["variants"]
    figure, axes = plt.subplots(2, len(variants), figsize=(5.2 * len(variants), 8.4), squeeze=False,
                                constrained_layout=True)
    for column, variant in enumerate(variants):
        box_axis, scatter_axis = axes[0][column], axes[1][column]
        names = list(variant["gains"])
        box_axis.boxplot([variant["gains"][name] for name in names], labels=names, showfliers=False)
        for position, name in enumerate(names, start=1):
            values = variant["gains"][name]
            jitter = np.linspace(-0.15, 0.15, len(values)) if len(values) > 1 else np.zeros(1)
            box_axis.scatter(position + jitter, values, s=8, color="tab:blue", alpha=0.6, zorder=3, label=name)
        box_axis.axhline(0, color="black", linewidth=0.8)
        box_axis.set_title(f"variant {variant['name']}: gain per scenario ({len(variant['scenarios'])})", fontsize=10)
        box_axis.set_ylabel(data.get("ylabel", "gain over shortest-path (points, mean over τ)"))
        box_axis.tick_params(axis="x", labelrotation=45)
        shown = [name for name in variant["gains"] if name.split("/")[-1] in HEADROOM_MODALITIES]
        tops = [float(np.max(variant["headroom_of"][name])) for name in shown if len(variant["headroom_of"][name])]
        top = max(tops + [1.0])
        scatter_axis.plot([0, top], [0, top], color="grey", linestyle=":", linewidth=0.8)
        colours = plt.get_cmap("tab10")
        for index, name in enumerate(shown):
            values = variant["gains"][name]
            if len(values) == len(variant["headroom_of"][name]):
                scatter_axis.scatter(variant["headroom_of"][name], values, s=14, color=colours(index % 10), label=name,
                                     alpha=0.8)
        scatter_axis.axhline(0, color="black", linewidth=0.8)
        scatter_axis.set_xlabel(data.get("xlabel", "oracle headroom (the oracle's gain, points)"))
        scatter_axis.set_ylabel("gain (points)")
        scatter_axis.legend(fontsize=8, loc="upper left")
        scatter_axis.grid(alpha=0.3)
    figure.suptitle(title, fontsize=11)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("study", help="a study's directory (holding study.csv), or its study.csv")
    parser.add_argument("--planner", default="risk-aware", help="the planner label whose gains are drawn, or 'all'")
    parser.add_argument("--reference", help="PLANNER or PLANNER/MODALITY: draw each gain minus this one's")
    parser.add_argument("--out", help="PNG (default: beside study.csv, study_gains.png)")
    parser.add_argument("--surrogate", action="store_true", help="say in the title that vision is a surrogate")
    arguments = parser.parse_args()
    csv_file = arguments.study if arguments.study.endswith(".csv") else os.path.join(arguments.study, "study.csv")
    rows = read_study(csv_file)
    reference = None
    if arguments.reference:
        name, _, modality = arguments.reference.partition("/")
        reference = (name, modality or None)
        if not any(row["planner"] == name and (not modality or row["modality"] == modality) for row in rows):
            raise LayoutError(f"{csv_file}: no planner/modality {arguments.reference} to refer to")
    if arguments.planner != "all" and not any(row["planner"] == arguments.planner for row in rows):
        raise LayoutError(f"{csv_file}: no planner '{arguments.planner}' (its planners: "
                          f"{', '.join(dict.fromkeys(row['planner'] for row in rows))})")
    data = study_figure_data(rows, arguments.planner, reference)
    if not any(variant["gains"] for variant in data["variants"]):
        who = "no planner" if arguments.planner == "all" else arguments.planner
        raise LayoutError(f"{csv_file}: nothing to draw: {who} has gains here other than the reference's own")
    name = os.path.basename(os.path.dirname(os.path.abspath(csv_file)))
    surrogate = " — vision from a SURROGATE CNN" if arguments.surrogate else ""
    who = "every planner" if arguments.planner == "all" else arguments.planner
    if reference:  # what the axes show changes with it
        data["ylabel"] = f"gain over {arguments.reference} (points, mean over τ)"
        data["xlabel"] = f"oracle headroom over {arguments.reference} (points)"
        title = f"Study {name}: {who} − {arguments.reference}, paired scenario by scenario{surrogate}"
    else:
        title = f"Study {name}: {who}'s gain over the shortest-path baseline{surrogate}"
    figure = draw_study(data, title)
    out = arguments.out or os.path.join(os.path.dirname(os.path.abspath(csv_file)), "study_gains.png")
    save_figure(figure, out, dpi=100)
    print(out)


if __name__ == "__main__":
    run(main)
