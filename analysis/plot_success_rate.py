"""Success rate against the tolerated danger τ, one curve per planner and modality, with 95 %
Wilson intervals (the paper's Fig. 8), and under it the gain over the baseline: each cell's paired
difference with the baseline cell at the same τ, with its paired 95 % interval.

Reads only a sweep's results (`hazsim-results`, version 2, written by `hazsim sweep`): `cells/rate`,
`ci_low`, `ci_high` for the top panel, `cells/difference`, `difference_ci_low`, `difference_ci_high`
for the gain panel. Around each τ the curves are spread sideways so that their intervals do not
hide each other; a curve's markers, line and bars move together. With more than 8 curves the figure
is cut into facets, a column of (rate, gain) panels per planner, each holding at most 7 of that
planner's curves plus the baseline for reference. The title names the scenario, the runs per point
and a surrogate vision source. `--reference PLANNER[/MODALITY]` compares every cell with that
planner's cell at the same τ (and the same modality when none is named) instead of the baseline:
the run-by-run paired difference from `runs/success` with its normal 95 % interval ("mine −
risk-aware"; it needs the runs' records). `--planner P` draws P's curves and the reference's only.

    /usr/bin/python3 analysis/plot_success_rate.py RESULTS.h5 [--planner P] [--reference R[/M]] [--out PNG]
"""

import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hazsim_files import LayoutError, description, open_layout, run, save_figure, text_attribute  # noqa: E402

MAX_CURVES_PER_PANEL = 8
DODGE_SPAN = 0.36  # τ units between the leftmost and the rightmost curve around one τ

# Modalities with a fixed look, so that a modality looks the same in every figure and facet.
KEY_STYLES = {
    "no-sensor": ("black", "o"),
    "vision": ("tab:blue", "s"),
    "L-1": ("tab:orange", "^"),
    "full-knowledge": ("tab:purple", "*"),
    "oracle": ("tab:gray", "X"),
}
# VL-k and L-k (k > 1) take a marker by k and a colour along a ramp over the facet's VL (or L)
# curves: spread over the few curves of one facet, neighbours such as VL-4 and VL-5 stay distinct.
SERIES_MARKERS = ["v", "P", "D", "<", ">", "p", "h", "8", "d", "H"]
# Per planner, only when one panel holds several; never dashed, which marks the baseline.
LINE_STYLES = ["-", ":", "-.", (0, (3, 1, 1, 1, 1, 1))]
BASELINE_STYLE = dict(color="tab:brown", marker="h", linestyle="--")


def strings(dataset):
    return [value.decode() if isinstance(value, bytes) else value for value in dataset[...]]


def read_cells(path):
    """The per-cell columns the figure draws, and the attributes its title names."""
    with open_layout(path, "hazsim-results", 2) as results:
        cells = results["cells"]
        table = {
            "planner": strings(cells["planner"]),
            "modality": strings(cells["modality"]),
            "tau": cells["tau"][...],
            "rate": cells["rate"][...],
            "low": cells["ci_low"][...],
            "high": cells["ci_high"][...],
            "baseline": cells["baseline"][...],
            "difference": cells["difference"][...],
            "difference_low": cells["difference_ci_low"][...],
            "difference_high": cells["difference_ci_high"][...],
        }
        table["scenario"] = text_attribute(results, "scenario_name")
        table["runs"] = int(results.attrs["runs"])
        table["surrogate"] = int(results.attrs["vision_is_surrogate"]) == 1
    return table


def against_reference(path, table, reference):
    """The table with every cell compared with `reference` = (planner, modality or None) at its τ:
    `baseline` the reference cell, `difference` and its interval the paired run-by-run difference."""
    planner, modality = reference
    with open_layout(path, "hazsim-results", 2) as results:
        if "runs" not in results or "success" not in results["runs"]:
            raise LayoutError(f"{path}: --reference needs the runs' records (a sweep with records = \"all\")")
        success = results["runs"]["success"][...].astype(float)  # [run, cell]
    index = {(p, m, int(t)): i for i, (p, m, t) in enumerate(zip(table["planner"], table["modality"], table["tau"]))}
    if not any(p == planner and (modality is None or m == modality) for (p, m, _) in index):
        raise LayoutError(f"{path}: no cell of {planner}{'/' + modality if modality else ''} to compare with")
    compared = dict(table, reference=True)
    size = len(table["planner"])
    compared["baseline"] = np.full(size, -1)
    for name in ("difference", "difference_low", "difference_high"):
        compared[name] = np.zeros(size)
    for cell, (p, m, t) in enumerate(zip(table["planner"], table["modality"], table["tau"])):
        other = index.get((planner, modality or m, int(t)))
        if other is None or other == cell:
            continue
        differences = success[:, cell] - success[:, other]
        mean = float(np.mean(differences))
        half = 1.96 * float(np.std(differences, ddof=1)) / math.sqrt(len(differences)) if len(differences) > 1 else 0
        compared["baseline"][cell] = other
        compared["difference"][cell] = mean
        compared["difference_low"][cell] = mean - half
        compared["difference_high"][cell] = mean + half
    return compared


def keep_planner(table, planner):
    """Only `planner`'s cells and the cells they are compared with."""
    kept = [i for i, p in enumerate(table["planner"]) if p == planner]
    kept += [int(table["baseline"][i]) for i in kept if table["baseline"][i] >= 0]
    kept = sorted(set(kept))
    if not any(table["planner"][i] == planner for i in kept):
        raise LayoutError(f"no planner '{planner}' (its planners: {', '.join(dict.fromkeys(table['planner']))})")
    renumber = {old: new for new, old in enumerate(kept)}
    filtered = dict(table)
    for name in ("planner", "modality"):
        filtered[name] = [table[name][i] for i in kept]
    for name in ("tau", "rate", "low", "high", "difference", "difference_low", "difference_high"):
        filtered[name] = np.asarray(table[name])[kept]
    filtered["baseline"] = np.array([renumber.get(int(table["baseline"][i]), -1) for i in kept])
    return filtered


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


def baseline_keys(table):
    """The (planner, modality) of the cells other cells are compared with (normally one curve)."""
    referenced = sorted(set(int(b) for b in table["baseline"] if b >= 0))
    return list(dict.fromkeys((table["planner"][b], table["modality"][b]) for b in referenced))


def series_index(modality):
    """k of `VL-k` or `L-k`, else None."""
    for prefix in ("VL-", "L-"):
        if modality.startswith(prefix) and modality[len(prefix):].isdigit():
            return int(modality[len(prefix):])
    return None


def is_series(modality):
    return modality not in KEY_STYLES and series_index(modality) is not None


def ramp_positions(keys):
    """key → 0..1: its place among the keys of the same series (VL-k or L-k) in one facet."""
    positions = {}
    for prefix in ("VL-", "L-"):
        members = [key for key in keys if is_series(key[1]) and key[1].startswith(prefix)]
        for rank, key in enumerate(members):
            positions[key] = rank / (len(members) - 1) if len(members) > 1 else 0.0
    return positions


def curve_style(modality, is_baseline, planner_rank, ramp_position):
    """Colour, marker and line of a curve: by modality, the line style telling planners apart."""
    if is_baseline:
        return dict(BASELINE_STYLE, linewidth=2.0)
    style = dict(linewidth=1.8, linestyle=LINE_STYLES[planner_rank % len(LINE_STYLES)])
    if modality in KEY_STYLES:
        style["color"], style["marker"] = KEY_STYLES[modality]
    elif is_series(modality):
        ramp = plt.cm.viridis if modality.startswith("VL-") else plt.cm.autumn
        style["color"] = ramp(0.9 * ramp_position)  # the top of viridis is too pale on white
        style["marker"] = SERIES_MARKERS[(series_index(modality) - 1) % len(SERIES_MARKERS)]
    else:
        style["color"], style["marker"] = None, "."  # matplotlib's colour cycle
    return style


def facet_groups(keys, baselines):
    """[(title, keys)]: everything in one panel when it holds at most 8 curves; else per planner,
    at most 7 of its curves per facet plus the baseline, split into near-equal parts."""
    if len(keys) <= MAX_CURVES_PER_PANEL:
        return [("", list(keys))]
    room = MAX_CURVES_PER_PANEL - len(baselines)
    groups = []
    for planner in dict.fromkeys(planner for planner, _ in keys):
        own = [key for key in keys if key[0] == planner and key not in baselines]
        if not own:
            continue  # a baseline planner with only the baseline: it is drawn in every facet
        parts = math.ceil(len(own) / room)
        for part in range(parts):
            chunk = own[part * len(own) // parts:(part + 1) * len(own) // parts]
            title = planner if parts == 1 else f"{planner} ({part + 1} of {parts})"
            groups.append((title, chunk + baselines))
    return groups


def curve_label(key, is_baseline, planners_in_facet, modalities_of_planner):
    planner, modality = key
    if is_baseline:
        return f"{planner} (baseline)" if modalities_of_planner[planner] == 1 else f"{planner} {modality} (baseline)"
    return f"{planner} {modality}" if planners_in_facet > 1 else modality


def curve_data(table, key, indices, offset, has_baseline):
    """x (τ + this curve's offset), y and asymmetric yerr in percent, for rates and for gains."""
    indices = np.asarray(indices)
    tau = table["tau"][indices].astype(float)
    rate = 100 * table["rate"][indices]
    curve = {
        "planner": key[0], "modality": key[1], "cells": indices, "tau": tau, "x": tau + offset, "y": rate,
        "yerr": np.vstack([rate - 100 * table["low"][indices], 100 * table["high"][indices] - rate]),
        "gain": None,
    }
    compared = indices[table["baseline"][indices] >= 0]
    if has_baseline and len(compared):
        difference = 100 * table["difference"][compared]
        curve["gain"] = {
            "cells": compared,
            "x": table["tau"][compared].astype(float) + offset,
            "y": difference,
            "yerr": np.vstack([difference - 100 * table["difference_low"][compared],
                               100 * table["difference_high"][compared] - difference]),
        }
    return curve


def figure_title(table, baselines):
    title = f"{table['scenario']}: mission success rate against τ, {table['runs']} runs per point"
    if baselines:
        title += (f"\nrate with its 95 % Wilson interval; gain = paired difference with {baselines[0][0]}"
                  "\nat the same τ (same runs), with its 95 % paired interval")
    else:
        title += "\nrate with its 95 % Wilson interval"
    if table["surrogate"]:
        title += "\nvision estimates: SURROGATE CNN (not a real network)"
    return title


def success_rate_figure_data(table):
    """What the figure draws, computed from the cells only: facets of curves with their x (τ plus
    the curve's offset), y, yerr (rows: below, above), labels, styles and gains."""
    drawn = curves(table)
    indices_of = dict(drawn)
    keys = [key for key, _ in drawn]
    baselines = baseline_keys(table)
    modalities_of_planner = {}
    for planner, _ in keys:
        modalities_of_planner[planner] = modalities_of_planner.get(planner, 0) + 1
    facets = []
    for title, members in facet_groups(keys, baselines):
        planners = list(dict.fromkeys(key[0] for key in members if key not in baselines))
        planners_in_facet = len(planners)
        offsets = np.linspace(-DODGE_SPAN / 2, DODGE_SPAN / 2, len(members)) if len(members) > 1 else [0.0]
        positions = ramp_positions([key for key in members if key not in baselines])
        facet = {"title": title, "curves": []}
        for key, offset in zip(members, offsets):
            is_baseline = key in baselines
            curve = curve_data(table, key, indices_of[key], float(offset), bool(baselines))
            curve["is_baseline"] = is_baseline
            curve["label"] = curve_label(key, is_baseline, planners_in_facet, modalities_of_planner)
            if table.get("reference"):  # compared with --reference, not with the scenario's baseline
                curve["label"] = curve["label"].replace("(baseline)", "(reference)")
            rank = planners.index(key[0]) if key[0] in planners else 0
            curve["style"] = curve_style(key[1], is_baseline, rank, positions.get(key, 0.0))
            facet["curves"].append(curve)
        facets.append(facet)
    return {
        "title": figure_title(table, baselines),
        "taus": sorted(set(int(t) for t in table["tau"])),
        # Up to the highest interval, in steps of 10 %: a flat 0–100 squeezes low rates together.
        "rate_top": min(100.0, 10.0 * math.ceil((100 * float(np.max(table["high"])) + 4) / 10)),
        "has_gain": bool(baselines),
        "baseline": baselines[0][0] if baselines else "",
        "facets": facets,
    }


def draw_curve(axis, x, y, yerr, style, label):
    """Markers, line and bars in one errorbar call: they share x, so the markers sit on their bars."""
    kwargs = {k: v for k, v in style.items() if v is not None}
    return axis.errorbar(x, y, yerr=yerr, label=label, markersize=5, capsize=2.0, elinewidth=0.9, **kwargs)


def draw_facet(rate_axis, gain_axis, facet, data):
    for curve in facet["curves"]:
        # The baseline underneath: it is the reference every other curve is read against.
        style = dict(curve["style"], zorder=1.5 if curve["is_baseline"] else 2)
        draw_curve(rate_axis, curve["x"], curve["y"], curve["yerr"], style, curve["label"])
        if gain_axis is not None and curve["gain"] is not None:
            gain = curve["gain"]
            draw_curve(gain_axis, gain["x"], gain["y"], gain["yerr"], style, "_" + curve["label"])
    rate_axis.set_ylim(0, data["rate_top"])
    rate_axis.set_ylabel("mission success rate (%)")
    rate_axis.set_title(facet["title"], fontsize=10)
    panels = [rate_axis] if gain_axis is None else [rate_axis, gain_axis]
    if gain_axis is not None:
        gain_axis.axhline(0.0, color=BASELINE_STYLE["color"], linestyle="--", linewidth=1.2, zorder=1)
        gain_axis.set_ylabel(f"gain over {data['baseline']}\n(percentage points)")
    for axis in panels:
        axis.set_xticks(data["taus"])
        axis.set_xlim(min(data["taus"]) - 0.5, max(data["taus"]) + 0.5)
        axis.grid(alpha=0.3)
    panels[-1].set_xlabel("tolerated danger level τ")
    if not rate_axis.get_subplotspec().is_first_col():
        for axis in panels:
            axis.set_ylabel("")  # the row shares its axis: its first panel names it
    # Below the panels, outside the data: one entry per curve of this facet.
    handles, labels = rate_axis.get_legend_handles_labels()
    panels[-1].legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=8,
                      frameon=False)


def draw_success_rate(data):
    """The figure of `success_rate_figure_data`: a column of (rate, gain) panels per facet."""
    columns = len(data["facets"])
    rows = 2 if data["has_gain"] else 1
    figure, axes = plt.subplots(rows, columns, figsize=(max(8.5, 5.2 * columns), 3.6 * rows + 2.2),
                                sharex=True, sharey="row", squeeze=False, constrained_layout=True,
                                gridspec_kw={"height_ratios": [3, 2] if rows == 2 else [1]})
    for column, facet in enumerate(data["facets"]):
        rate_axis = axes[0, column]
        gain_axis = axes[1, column] if rows == 2 else None
        rate_axis.set_gid(f"rate:{column}")
        if gain_axis is not None:
            gain_axis.set_gid(f"gain:{column}")
        draw_facet(rate_axis, gain_axis, facet, data)
    figure.suptitle(data["title"], fontsize=10)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("results", help="results.h5 of a sweep, or the sweep's directory")
    parser.add_argument("--planner", help="draw only this planner's curves (and those they are compared with)")
    parser.add_argument("--reference", help="PLANNER or PLANNER/MODALITY: gains against it instead of the baseline")
    parser.add_argument("--out", help="PNG to write (default: success_rate.png beside the results)")
    arguments = parser.parse_args()
    if os.path.isdir(arguments.results):  # a sweep's directory, as hazsim claims and report take it
        arguments.results = os.path.join(arguments.results, "results.h5")
    table = read_cells(arguments.results)
    if arguments.reference:
        name, _, modality = arguments.reference.partition("/")
        table = against_reference(arguments.results, table, (name, modality or None))
    if arguments.planner:
        table = keep_planner(table, arguments.planner)
    out = arguments.out or os.path.join(os.path.dirname(os.path.abspath(arguments.results)), "success_rate.png")
    figure = draw_success_rate(success_rate_figure_data(table))
    save_figure(figure, out, dpi=130)
    print(out)


if __name__ == "__main__":
    run(main)
