"""The vision and language likelihoods l(y | D) as annotated heatmaps, like the paper's Fig. 6.

Reads only the perception caches (`hazsim-vision-cache` version 1, `hazsim-language-cache` version 2)
and
writes one PNG with a panel per cache. Rows are the sensor's estimate y, columns the true level D;
each column sums to 1. A surrogate vision source is named in its panel's title.

    /usr/bin/python3 analysis/plot_likelihoods.py [--vision FILE] [--language FILE] [--out PNG]
"""

import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hazsim_files import description, open_layout, perception_directory, run, save_figure, text_attribute  # noqa: E402

LEVELS = np.arange(1, 6)


def vision_panel(path):
    with open_layout(path, "hazsim-vision-cache", 1) as cache:
        matrix = cache["likelihood/mean"][...]
        folds = int(cache["likelihood"].attrs["folds"])
        source = text_attribute(cache, "source")
        parameters = text_attribute(cache, "source_parameters")
    if source == "surrogate":
        like = json.loads(parameters).get("like", "") if parameters else ""
        title = f"vision $l_V$ — SURROGATE CNN like {like}".rstrip()
    else:
        title = "vision $l_V$ — imported CNN outputs"
    return {"matrix": matrix, "title": title, "folds": folds, "estimate": "$y_V$"}


def language_panel(path):
    with open_layout(path, "hazsim-language-cache", 2) as cache:
        matrix = cache["likelihood/mean"][...]
        folds = int(cache["likelihood"].attrs["folds"])
        model = text_attribute(cache["model"], "name")
    return {"matrix": matrix, "title": f"language $l_L$ — {model}", "folds": folds, "estimate": "$y_L$"}


def likelihood_figure_data(vision_path, language_path):
    """What the figure draws: each cache's mean likelihood as stored (rows: estimate i, columns:
    true level d) and the top of the one colour scale both panels share."""
    panels = [vision_panel(vision_path), language_panel(language_path)]
    return {"panels": panels, "top": max(float(panel["matrix"].max()) for panel in panels)}


def draw_panel(axis, panel, top):
    matrix = panel["matrix"]
    image = axis.imshow(matrix, cmap="viridis", vmin=0, vmax=top, origin="upper")
    for i in range(5):
        for d in range(5):
            value = matrix[i, d]
            axis.text(d, i, f"{value:.2f}", ha="center", va="center", fontsize=9,
                      color="black" if value > 0.45 * image.get_clim()[1] else "white",
                      fontweight="bold" if i == d else "normal")
    axis.set_xticks(range(5), LEVELS)
    axis.set_yticks(range(5), LEVELS)
    axis.set_xlabel("true danger $D$")
    axis.set_ylabel(f"estimate {panel['estimate']}")
    axis.set_title(f"{panel['title']}\n{panel['folds']}-fold over train+val scenes", fontsize=10)
    return image


def draw_likelihoods(data):
    """The figure of `likelihood_figure_data`: one annotated heatmap per cache."""
    panels = data["panels"]
    figure, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.6), constrained_layout=True)
    for axis, panel in zip(np.atleast_1d(axes), panels):
        image = draw_panel(axis, panel, data["top"])
        figure.colorbar(image, ax=axis, shrink=0.8, label="$p(y = i \\mid D = d)$")
    figure.suptitle("Sensing likelihoods (rows: estimate, columns: truth; each column sums to 1)", fontsize=11)
    return figure


def main():
    directory = perception_directory()
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("--vision", default=os.path.join(directory, "vision_cache.h5"))
    parser.add_argument("--language", default=os.path.join(directory, "language_cache.h5"))
    parser.add_argument("--out", default=os.path.join(directory, "likelihoods.png"))
    arguments = parser.parse_args()
    figure = draw_likelihoods(likelihood_figure_data(arguments.vision, arguments.language))
    save_figure(figure, arguments.out, dpi=130)
    print(f"written: {arguments.out}")


if __name__ == "__main__":
    run(main)
