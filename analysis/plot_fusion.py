"""Fusion metrics against the number of words the human says, with ±1 sd bands over the draws.

Reads only the fusion table result (`hazsim-fusion-table`, version 2, written by
`hazsim perceive fusion --table`). m = 0 is vision alone; VL-m fuses vision with m words; the
language-only row (one word) is drawn as a dashed level with its band; the paper's Table III is
marked where it has values. A surrogate vision source is named in the title.

    /usr/bin/python3 analysis/plot_fusion.py [--table FILE] [--out PNG]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hazsim_files import description, open_layout, perception_directory, run, save_figure, text_attribute  # noqa: E402

PANELS = [("top-1 accuracy (%)", 0, 100.0), ("RMSE (levels)", 1, 1.0), ("off-by-1 accuracy (%)", 2, 100.0)]


def read_table(path):
    with open_layout(path, "hazsim-fusion-table", 2) as table:
        rows = {
            "modality": [m.decode() if isinstance(m, bytes) else m for m in table["modality"][...]],
            "words": table["words"][...],
            "mean": table["mean"][...],
            "sd": table["sd"][...],
            "paper": table["paper"][...],
        }
        rows["repeats"] = int(table.attrs["repeats"])
        rows["images"] = int(table.attrs["images"])
        rows["vision_source"] = text_attribute(table, "vision_source")
        rows["vision_label"] = text_attribute(table, "vision_label")
        rows["language_model"] = text_attribute(table, "language_model")
    return rows


def panel_data(table, curve, label, column, scale):
    """One metric: the VL-m curve (m = 0 is vision) with ±1 sd, the language row, the paper's."""
    mean = table["mean"][curve, column] * scale
    sd = table["sd"][curve, column] * scale
    paper = table["paper"][curve, column] * scale
    language = table["modality"].index("language")
    language_mean = float(table["mean"][language, column] * scale)
    language_sd = float(table["sd"][language, column] * scale)
    paper_language = float(table["paper"][language, column] * scale)
    return {
        "label": label, "mean": mean, "low": mean - sd, "high": mean + sd,
        "language": language_mean, "language_low": language_mean - language_sd,
        "language_high": language_mean + language_sd,
        "paper_known": ~np.isnan(paper), "paper": paper,
        "paper_language": None if np.isnan(paper_language) else paper_language,
    }


def figure_title(table):
    surrogate = " — vision from a SURROGATE CNN" if table["vision_source"] == "surrogate" else ""
    return (f"Bayesian fusion on {table['images']} test images{surrogate}\n"
            f"vision: {table['vision_label']}; language: {table['language_model']}; "
            f"mean ± sd over {table['repeats']} draws of words")


def fusion_figure_data(table):
    """What the figure draws, in the units of its axes (percent, levels): per metric the curve
    over m words with its ±1 sd band, the language-only level and band, the paper's values."""
    modality = table["modality"]
    fused = [i for i, name in enumerate(modality) if name.startswith("VL-")]
    curve = [modality.index("vision")] + fused  # m = 0 is vision alone
    return {
        "words": np.array([0] + [int(table["words"][i]) for i in fused]),
        "panels": [panel_data(table, curve, label, column, scale) for label, column, scale in PANELS],
        "title": figure_title(table),
    }


def draw_panel(axis, words, panel):
    axis.fill_between(words, panel["low"], panel["high"], color="tab:blue", alpha=0.25, linewidth=0)
    axis.plot(words, panel["mean"], "o-", color="tab:blue", label="vision + m words (measured, ±1 sd)")
    axis.axhspan(panel["language_low"], panel["language_high"], color="tab:orange", alpha=0.15)
    axis.axhline(panel["language"], color="tab:orange", linestyle="--", label="language only, 1 word (±1 sd)")
    known = panel["paper_known"]
    axis.plot(words[known], panel["paper"][known], "s", color="black", fillstyle="none", markersize=7,
              label="paper, Table III")
    if panel["paper_language"] is not None:
        axis.axhline(panel["paper_language"], color="black", linestyle=":", linewidth=1, label="paper, language only")
    axis.set_xticks(words)
    axis.set_xlabel("words said by the human, m (0 = vision alone)")
    axis.set_ylabel(panel["label"])
    axis.grid(alpha=0.3)


def draw_fusion(data):
    """The figure of `fusion_figure_data`: one panel per metric, one legend below them."""
    figure, axes = plt.subplots(1, len(data["panels"]), figsize=(14, 4.4), constrained_layout=True)
    for axis, panel in zip(axes, data["panels"]):
        draw_panel(axis, data["words"], panel)
    handles, labels = axes[0].get_legend_handles_labels()
    figure.legend(handles, labels, fontsize=9, loc="lower center", ncol=len(labels), bbox_to_anchor=(0.5, -0.01))
    figure.get_layout_engine().set(rect=(0, 0.07, 1, 0.93))  # room for the legend below the panels
    figure.suptitle(data["title"], fontsize=11)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("--table", default=os.path.join(perception_directory(), "fusion_table.h5"))
    parser.add_argument("--out", default=os.path.join(perception_directory(), "fusion_vs_words.png"))
    arguments = parser.parse_args()
    figure = draw_fusion(fusion_figure_data(read_table(arguments.table)))
    save_figure(figure, arguments.out, dpi=130)
    print(f"written: {arguments.out}")


if __name__ == "__main__":
    run(main)
