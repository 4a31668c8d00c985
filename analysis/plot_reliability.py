"""Reliability diagram of the estimated survival ŝ = Σ_(d≤τ) b(d), per modality and τ.

Reads only the reliability result (`hazsim-reliability`, version 2, written by
`hazsim perceive reliability`). Each panel is one τ (and the last pools every τ): a point per
equal-width bin of ŝ at (mean ŝ in the bin, observed survival rate in the bin), its area growing
with the bin's share of the forecasts; a calibrated modality lies on the diagonal. The top row has
the plain modalities (vision, L-1, VL-k), the bottom row the tempered VLt-k with vision and L-1
again for reference; no-sensor (the prior) is the black cross. The pooled panels' legends give each
modality's Brier score and expected calibration error. A surrogate vision source is named in the
title.

    /usr/bin/python3 analysis/plot_reliability.py [--reliability FILE] [--out PNG]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hazsim_files import description, open_layout, perception_directory, run, save_figure, text_attribute  # noqa: E402


def read_reliability(path):
    with open_layout(path, "hazsim-reliability", 2) as f:
        data = {name: f[name][...] for name in ("words", "alpha", "tau", "n", "brier", "ece", "bin_count",
                                                "bin_mean_estimate", "bin_mean_outcome")}
        data["modality"] = [m.decode() if isinstance(m, bytes) else m for m in f["modality"][...]]
        for name in ("images", "draws", "bins"):
            data[name] = int(f.attrs[name])
        for name in ("vision_source", "vision_label", "language_model", "prior_name", "tempering_file"):
            data[name] = text_attribute(f, name)
    return data


def style(modality, words, largest):
    """Colour and line of a modality: vision blue, L-1 orange, VL-k / VLt-k by k on viridis."""
    if modality == "vision":
        return "tab:blue", "-", "s"
    if modality == "L-1":
        return "tab:orange", "-", "^"
    share = 0.15 + 0.75 * (words - 1) / max(largest - 1, 1)
    return plt.cm.viridis(share), "--" if modality.startswith("VLt-") else "-", "o"


def reliability_figure_data(data):
    """What the figure draws: panels (rows of modality groups × columns of τ), each with its points
    per modality — x the bins' mean ŝ, y their observed survival rate, share of forecasts per bin —
    and the pooled rows' Brier and ECE for the legends."""
    modality = data["modality"]
    taus = []
    for tau in data["tau"]:
        if int(tau) not in taus:
            taus.append(int(tau))  # the file's order: each τ, then 0 for the pooled rows
    names = list(dict.fromkeys(modality))
    tempered = [name for name in names if name.startswith("VLt-")]
    plain = [name for name in names if name in ("vision", "L-1") or name.startswith("VL-")]
    groups = [plain] + ([[n for n in plain if n in ("vision", "L-1")] + tempered] if tempered else [])
    largest = max([int(data["words"][i]) for i, name in enumerate(modality) if name.startswith("VL")] + [1])
    panels = []
    for members in groups:
        row = []
        for tau in taus:
            curves = []
            for name in ["no-sensor"] + members:
                index = next(i for i, m in enumerate(modality) if m == name and int(data["tau"][i]) == tau)
                count = data["bin_count"][index]
                used = count > 0
                curves.append({"modality": name, "words": int(data["words"][index]), "tau": tau,
                               "x": data["bin_mean_estimate"][index][used], "y": data["bin_mean_outcome"][index][used],
                               "share": count[used] / max(int(data["n"][index]), 1),
                               "brier": float(data["brier"][index]), "ece": float(data["ece"][index])})
            row.append({"tau": tau, "curves": curves})
        panels.append(row)
    return {"panels": panels, "largest": largest, "tempered": bool(tempered), "source": data}


def draw_reliability(figure_data):
    panels, largest, data = figure_data["panels"], figure_data["largest"], figure_data["source"]
    columns = len(panels[0])
    figure, axes = plt.subplots(len(panels), columns, figsize=(3.6 * columns, 3.9 * len(panels)), squeeze=False,
                                constrained_layout=True)
    for row, panel_row in enumerate(panels):
        for column, panel in enumerate(panel_row):
            axis = axes[row][column]
            tau = panel["tau"]
            axis.plot([0, 1], [0, 1], color="grey", linewidth=0.8, linestyle=":")
            for curve in panel["curves"]:
                name = curve["modality"]
                label = name if tau != 0 else f"{name} (Brier {curve['brier']:.3f}, ECE {curve['ece']:.3f})"
                if name == "no-sensor":
                    axis.scatter(curve["x"], curve["y"], marker="x", color="black", s=40, zorder=3, label=label)
                    continue
                colour, line, marker = style(name, curve["words"], largest)
                axis.plot(curve["x"], curve["y"], line, color=colour, linewidth=1.2, label=label)
                axis.scatter(curve["x"], curve["y"], s=15 + 400 * curve["share"], color=colour, marker=marker,
                             alpha=0.8, zorder=2)
            axis.set_xlim(0, 1)
            axis.set_ylim(0, 1)
            axis.set_aspect("equal")
            axis.grid(alpha=0.3)
            axis.set_title("pooled over τ" if tau == 0 else f"τ = {tau}", fontsize=10)
            axis.set_xlabel("estimated survival ŝ (bin mean)")
            if column == 0:
                axis.set_ylabel(("tempered: " if row == 1 else "") + "observed survival rate")
        axes[row][-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    surrogate = " — vision from a SURROGATE CNN" if data["vision_source"] == "surrogate" else ""
    tempering = (f"; VLt-k tempered with α_k from {os.path.basename(data['tempering_file'])}"
                 if figure_data["tempered"] else "")
    figure.suptitle(
        f"Reliability of the estimated survival ŝ on {data['images']} test images × {data['draws']} draws{surrogate}\n"
        f"vision: {data['vision_label']}; language: {data['language_model']}; prior {data['prior_name']}; "
        f"{data['bins']} equal-width bins{tempering}", fontsize=11)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("--reliability", default=os.path.join(perception_directory(), "reliability.h5"))
    parser.add_argument("--out", default=os.path.join(perception_directory(), "reliability.png"))
    arguments = parser.parse_args()
    figure = draw_reliability(reliability_figure_data(read_reliability(arguments.reliability)))
    save_figure(figure, arguments.out, dpi=110)
    print(f"written: {arguments.out}")


if __name__ == "__main__":
    run(main)
