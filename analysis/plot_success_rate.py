"""Success rate against the tolerated danger τ, one curve per planner and modality, with 95 %
Wilson error bars: the paper's Fig. 8.

Reads only a sweep's results (`hazsim-results`, version 1, written by `hazsim sweep`). The key
modalities are drawn bold; VL-2 … VL-9 (when present) are thin lines shading from VL-1 to VL-10.
A surrogate vision source is named in the title.

    /usr/bin/python3 analysis/plot_success_rate.py RESULTS.h5 [--out PNG]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hazsim_files import open_layout, run, text_attribute  # noqa: E402

# Bold curves, in legend order, with their colours and markers.
KEY_STYLES = {
    "no-sensor": ("black", "o"),
    "vision": ("tab:blue", "s"),
    "L-1": ("tab:orange", "^"),
    "VL-1": ("tab:olive", "v"),
    "VL-5": ("tab:green", "P"),
    "VL-10": ("tab:red", "D"),
    "full-knowledge": ("tab:purple", "*"),
    "oracle": ("tab:gray", "X"),
}


def strings(dataset):
    return [value.decode() if isinstance(value, bytes) else value for value in dataset[...]]


def read_cells(path):
    with open_layout(path, "hazsim-results", 1) as results:
        cells = results["cells"]
        table = {
            "planner": strings(cells["planner"]),
            "modality": strings(cells["modality"]),
            "tau": cells["tau"][...],
            "rate": cells["rate"][...],
            "low": cells["ci_low"][...],
            "high": cells["ci_high"][...],
        }
        table["scenario"] = text_attribute(results, "scenario_name")
        table["runs"] = int(results.attrs["runs"])
        table["surrogate"] = int(results.attrs["vision_is_surrogate"]) == 1
        table["baseline"] = ""
        baselines = cells["baseline"][...]
        if (baselines >= 0).any():
            table["baseline"] = table["planner"][int(baselines[baselines >= 0][0])]
    return table


def curves(table):
    """(planner, modality) → indices of its cells sorted by τ, in cell order."""
    order = []
    members = {}
    for index, key in enumerate(zip(table["planner"], table["modality"])):
        if key not in members:
            members[key] = []
            order.append(key)
        members[key].append(index)
    return [(key, sorted(members[key], key=lambda i: table["tau"][i])) for key in order]


def style(planner, modality, baseline):
    if planner == baseline:
        return dict(color="tab:brown", marker="h", linestyle="--", linewidth=2.0, label=f"{planner} (baseline)")
    if planner != "risk-aware":
        return dict(marker=".", linewidth=1.5, label=f"{planner} {modality}")
    if modality in KEY_STYLES:
        color, marker = KEY_STYLES[modality]
        return dict(color=color, marker=marker, linewidth=2.0, label=modality)
    if modality.startswith("VL-"):
        k = int(modality[3:])
        shade = plt.cm.Greens(0.35 + 0.05 * min(k, 10))
        return dict(color=shade, marker=".", linewidth=0.8, alpha=0.8, label=modality if k == 2 else None)
    return dict(marker=".", linewidth=1.0, label=modality)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", help="results.h5 of a sweep")
    parser.add_argument("--out", help="PNG to write (default: success_rate.png beside the results)")
    arguments = parser.parse_args()
    table = read_cells(arguments.results)
    out = arguments.out or os.path.join(os.path.dirname(os.path.abspath(arguments.results)), "success_rate.png")

    figure, axis = plt.subplots(figsize=(8.5, 5.6), constrained_layout=True)
    drawn = curves(table)
    # Curves pass through the exact τ; their error bars are staggered around it to stay legible.
    offsets = np.linspace(-0.12, 0.12, len(drawn))
    for (key, indices), offset in zip(drawn, offsets):
        planner, modality = key
        tau = table["tau"][indices].astype(float)
        rate = 100 * table["rate"][indices]
        error = [rate - 100 * table["low"][indices], 100 * table["high"][indices] - rate]
        kwargs = style(planner, modality, table["baseline"])
        (line,) = axis.plot(tau, rate, markersize=5, **kwargs)
        axis.errorbar(tau + offset, rate, yerr=error, fmt="none", ecolor=line.get_color(), capsize=2.0,
                      linewidth=0.9, alpha=kwargs.get("alpha", 1.0))
    taus = sorted(set(int(t) for t in table["tau"]))
    axis.set_xticks(taus)
    axis.set_xlabel("tolerated danger level τ")
    axis.set_ylabel("mission success rate (%)")
    axis.set_ylim(0, 100)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8, ncol=2, loc="upper left")
    title = (f"{table['scenario']}: success rate, {table['runs']} runs per point, 95 % Wilson intervals"
             " (staggered around each τ)")
    if table["surrogate"]:
        title += "\nvision estimates: SURROGATE CNN (not a real network)"
    axis.set_title(title, fontsize=10)
    figure.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    run(main)
