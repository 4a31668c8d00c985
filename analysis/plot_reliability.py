"""Reliability diagram of the estimated survival ŝ = Σ_(d≤τ) b(d), per modality and τ.

Reads only the reliability result (`hazsim-reliability`, version 1, written by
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

from hazsim_files import open_layout, perception_directory, run, text_attribute  # noqa: E402


def read_reliability(path):
    with open_layout(path, "hazsim-reliability", 1) as f:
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reliability", default=os.path.join(perception_directory(), "reliability.h5"))
    parser.add_argument("--out", default=os.path.join(perception_directory(), "reliability.png"))
    arguments = parser.parse_args()
    data = read_reliability(arguments.reliability)

    modality = data["modality"]
    taus = []
    for tau in data["tau"]:
        if int(tau) not in taus:
            taus.append(int(tau))  # the file's order: each τ, then 0 for the pooled rows
    names = list(dict.fromkeys(modality))
    tempered = [name for name in names if name.startswith("VLt-")]
    plain = [name for name in names if name in ("vision", "L-1") or name.startswith("VL-")]
    panels = [plain] + ([[n for n in plain if n in ("vision", "L-1")] + tempered] if tempered else [])
    largest = max([int(data["words"][i]) for i, name in enumerate(modality) if name.startswith("VL")] + [1])

    figure, axes = plt.subplots(len(panels), len(taus), figsize=(3.6 * len(taus), 3.9 * len(panels)),
                                squeeze=False, constrained_layout=True)
    for row, members in enumerate(panels):
        for column, tau in enumerate(taus):
            axis = axes[row][column]
            axis.plot([0, 1], [0, 1], color="grey", linewidth=0.8, linestyle=":")
            for name in ["no-sensor"] + members:
                index = next(i for i, m in enumerate(modality) if m == name and int(data["tau"][i]) == tau)
                count = data["bin_count"][index]
                used = count > 0
                x = data["bin_mean_estimate"][index][used]
                y = data["bin_mean_outcome"][index][used]
                share = count[used] / max(int(data["n"][index]), 1)
                label = name if tau != 0 else f"{name} (Brier {data['brier'][index]:.3f}, ECE {data['ece'][index]:.3f})"
                if name == "no-sensor":
                    axis.scatter(x, y, marker="x", color="black", s=40, zorder=3, label=label)
                    continue
                colour, line, marker = style(name, int(data["words"][index]), largest)
                axis.plot(x, y, line, color=colour, linewidth=1.2, label=label)
                axis.scatter(x, y, s=15 + 400 * share, color=colour, marker=marker, alpha=0.8, zorder=2)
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
    tempering = f"; VLt-k tempered with α_k from {os.path.basename(data['tempering_file'])}" if tempered else ""
    figure.suptitle(
        f"Reliability of the estimated survival ŝ on {data['images']} test images × {data['draws']} draws{surrogate}\n"
        f"vision: {data['vision_label']}; language: {data['language_model']}; prior {data['prior_name']}; "
        f"{data['bins']} equal-width bins{tempering}", fontsize=11)
    os.makedirs(os.path.dirname(os.path.abspath(arguments.out)), exist_ok=True)
    temporary = arguments.out + ".tmp.png"
    figure.savefig(temporary, dpi=110)
    os.replace(temporary, arguments.out)  # no half-written PNG
    print(f"written: {arguments.out}")


if __name__ == "__main__":
    run(main)
