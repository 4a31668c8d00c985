"""A study's gains: how much each sensing modality gains over the shortest-path baseline across the
scenarios of a family, and how that compares with what knowing the truth would gain.

Reads only a study's `study.csv` (written by `hazsim study`, columns in docs/data-formats.md). Each
scenario's gain is its mean over τ of the paired difference with the baseline. Top row, one panel
per variant: box plots of those gains per modality of the risk-aware planner (box: quartiles,
whiskers: 1.5 IQR, points: every scenario). Bottom row: each scenario's gain against its oracle
headroom (the oracle's gain), for vision, VL-10 and VLt-10, with the diagonal where a modality would
capture all of it. A surrogate vision source is named in the title (the study's vision source is
not in study.csv: pass --surrogate, as `make experiment` does from the study's results).

    /usr/bin/python3 analysis/plot_study.py STUDY_DIR [--out PNG] [--surrogate]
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


def study_figure_data(rows, planner="risk-aware"):
    """Per variant: each modality's gains (one per scenario, mean over τ, in points) and each
    scenario's oracle headroom, in the order the study lists them."""
    sums = defaultdict(lambda: [0.0, 0])  # (variant, modality, scenario) -> [sum of gains, τ count]
    variants, modalities = [], []
    for row in rows:
        if row["planner"] != planner or row["gain"] == "":
            continue
        key = (row["variant"], row["modality"], row["scenario"])
        sums[key][0] += 100 * float(row["gain"])
        sums[key][1] += 1
        if row["variant"] not in variants:
            variants.append(row["variant"])
        if row["modality"] not in modalities:
            modalities.append(row["modality"])
    data = {"planner": planner, "variants": []}
    for variant in variants:
        scenarios = sorted({s for (v, _, s) in sums if v == variant})
        gains = {}
        for modality in modalities:
            values = [sums[(variant, modality, s)][0] / sums[(variant, modality, s)][1]
                      for s in scenarios if (variant, modality, s) in sums]
            if values:
                gains[modality] = np.array(values)
        headroom = gains.get("oracle", np.zeros(len(scenarios)))
        data["variants"].append({"name": variant, "scenarios": scenarios, "gains": gains, "headroom": headroom})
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
        box_axis.set_ylabel("gain over shortest-path (points, mean over τ)")
        box_axis.tick_params(axis="x", labelrotation=45)
        headroom = variant["headroom"]
        top = max(float(np.max(headroom)) if len(headroom) else 1.0, 1.0)
        scatter_axis.plot([0, top], [0, top], color="grey", linestyle=":", linewidth=0.8)
        for name, colour in zip(HEADROOM_MODALITIES, ("tab:blue", "tab:red", "tab:green")):
            if name in variant["gains"]:
                scatter_axis.scatter(headroom, variant["gains"][name], s=14, color=colour, label=name, alpha=0.8)
        scatter_axis.axhline(0, color="black", linewidth=0.8)
        scatter_axis.set_xlabel("oracle headroom (the oracle's gain, points)")
        scatter_axis.set_ylabel("gain (points)")
        scatter_axis.legend(fontsize=8, loc="upper left")
        scatter_axis.grid(alpha=0.3)
    figure.suptitle(title, fontsize=11)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("study", help="a study's directory (holding study.csv)")
    parser.add_argument("--out", help="PNG (default: STUDY/study_gains.png)")
    parser.add_argument("--surrogate", action="store_true", help="say in the title that vision is a surrogate")
    arguments = parser.parse_args()
    rows = read_study(os.path.join(arguments.study, "study.csv"))
    data = study_figure_data(rows)
    name = os.path.basename(os.path.normpath(arguments.study))
    surrogate = " — vision from a SURROGATE CNN" if arguments.surrogate else ""
    figure = draw_study(data, f"Study {name}: risk-aware's gain over the shortest-path baseline{surrogate}")
    out = arguments.out or os.path.join(arguments.study, "study_gains.png")
    save_figure(figure, out, dpi=100)
    print(out)


if __name__ == "__main__":
    run(main)
