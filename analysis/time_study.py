"""A family with a spreading fire: what perception and forecasting buy, and how it depends on the rate.

Reads a study's `study.csv` (written by `hazsim study`) and the spread rate of each generated
scenario (`scenarios/NNN[-variant].toml`, its `[hazard]` `rate`). Each scenario's gain is its mean
over τ of the paired difference with the shortest-path baseline (same runs, same fires), in points;
the difference of two planners at one modality is likewise paired (the same runs). Intervals are
95 % Student t intervals over the scenarios (each scenario one paired estimate). Writes
`time_study.md` (per variant: every cell's gain; forecast − risk-aware per modality; the same by
the fire's time per link) and `time_study.png` (each scenario's differences against the fire's
mean time per link), and prints both paths.

    /usr/bin/python3 analysis/time_study.py STUDY_DIR [--surrogate]
"""

import argparse
import csv
import math
import os
import tomllib
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from hazsim_files import LayoutError, description, run, save_figure  # noqa: E402

COLUMNS = ["scenario", "variant", "planner", "modality", "tau", "rate", "gain"]
# Mean link times (1 / rate, seconds) that split the fires into bands: a link burns through
# within 30 s, within 2 minutes, or slower (the team walks one in about 5 s on the school).
BANDS = ((0, 30), (30, 120), (120, math.inf))


def student_quantile(p, dof):
    """The p-quantile of Student's t with `dof` degrees of freedom (bisection on its CDF, the CDF by
    Simpson's rule on the density; no SciPy)."""
    def density(x):
        return math.exp(math.lgamma((dof + 1) / 2) - math.lgamma(dof / 2)) / math.sqrt(dof * math.pi) * (
            1 + x * x / dof) ** (-(dof + 1) / 2)

    def cdf(x):
        steps = 2000
        h = x / steps
        total = density(0) + density(x) + sum((4 if k % 2 else 2) * density(k * h) for k in range(1, steps))
        return 0.5 + total * h / 3

    low, high = 0.0, 50.0
    for _ in range(60):
        middle = (low + high) / 2
        low, high = (middle, high) if cdf(middle) < p else (low, middle)
    return (low + high) / 2


def interval(values):
    """(mean, low, high) of a 95 % t interval; no interval for fewer than two values."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, math.nan, math.nan
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = student_quantile(0.975, n - 1) * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def read_study(directory):
    path = os.path.join(directory, "study.csv")
    if not os.path.exists(path):
        raise LayoutError(f"{path}: no such file")
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or any(column not in rows[0] for column in COLUMNS):
        raise LayoutError(f"{path}: not a hazsim study.csv (expected the columns {', '.join(COLUMNS)})")
    return rows


def read_rates(directory, keys):
    """The spread rate of each (scenario, variant), from the generated scenario files."""
    rates = {}
    for scenario, variant in keys:
        name = scenario + ("" if variant == "base" else f"-{variant}") + ".toml"
        path = os.path.join(directory, "scenarios", name)
        try:
            with open(path, "rb") as handle:
                rates[(scenario, variant)] = float(tomllib.load(handle)["hazard"]["rate"])
        except (OSError, KeyError, tomllib.TOMLDecodeError) as error:
            raise LayoutError(f"{path}: no [hazard] rate of a fire-spread scenario ({error})") from None
    return rates


def per_scenario(rows):
    """(variant, planner, modality) -> {scenario: (mean rate over τ, mean gain over τ)}, in points."""
    sums = defaultdict(lambda: [0.0, 0.0, 0])
    order = []
    for row in rows:
        key = (row["variant"], row["planner"], row["modality"])
        if key not in order:
            order.append(key)
        entry = sums[key + (row["scenario"],)]
        entry[0] += 100 * float(row["rate"])
        entry[1] += 100 * float(row["gain"]) if row["gain"] != "" else 0.0
        entry[2] += 1
    cells = {key: {} for key in order}
    for (variant, planner, modality, scenario), (rate, gain, count) in sums.items():
        cells[(variant, planner, modality)][scenario] = (rate / count, gain / count)
    return cells


def paired_value(cells, scenario, variant, first, second, modality):
    """A scenario's gain of `first` over the baseline (second None), or its paired difference
    first − second at `modality`; None when a cell is missing."""
    a = cells.get((variant, first, modality), {})
    if scenario not in a:
        return None
    if second is None:
        return a[scenario][1]
    b = cells.get((variant, second, modality), {})
    return a[scenario][0] - b[scenario][0] if scenario in b else None


def signed(value):
    return "—" if math.isnan(value) else f"{value:+.1f}"


def ci_text(mean, low, high):
    return f"{signed(mean)} [{signed(low)}, {signed(high)}]"


def differences(cells, variant, first, second, modality, scenarios=None):
    a, b = cells.get((variant, first, modality)), cells.get((variant, second, modality))
    if not a or not b:
        return []
    chosen = sorted(set(a) & set(b)) if scenarios is None else scenarios
    return [a[s][0] - b[s][0] for s in chosen if s in a and s in b]


def report(cells, rates, name, surrogate):
    variants = list(dict.fromkeys(key[0] for key in cells))
    modalities = list(dict.fromkeys(key[2] for key in cells if key[1] == "forecast"))
    lines = [f"# The fire-spread study `{name}`", "",
             "Gains in points of success over the shortest-path baseline (same runs, same fires), each "
             "scenario's the mean over τ; differences of two planners at one modality are paired the same "
             "way. Intervals: 95 % Student t over the scenarios. Written by analysis/time_study.py from "
             "study.csv and the generated scenarios' spread rates."]
    if surrogate:
        lines += ["", "**Vision estimates come from a SURROGATE of the CNN, not from a real network.**"]
    for variant in variants:
        link_times = sorted(1 / r for (s, v), r in rates.items() if v == variant)
        lines += ["", f"## Variant `{variant}`", "",
                  f"The fire takes {link_times[0]:.0f}–{link_times[-1]:.0f} s per link on average "
                  f"(median {link_times[len(link_times) // 2]:.0f} s) over its {len(link_times)} scenarios.", "",
                  "| planner | modality | gain over shortest-path [95 % CI] |", "| --- | --- | --- |"]
        for (v, planner, modality), by_scenario in cells.items():
            if v != variant or planner == "shortest-path":
                continue
            gains = [g for (_, g) in by_scenario.values()]
            lines.append(f"| {planner} | {modality} | {ci_text(*interval(gains))} |")
        lines += ["", "| modality | forecast − risk-aware [95 % CI] | scenarios above / below 0 |", "| --- | --- | --- |"]
        for modality in modalities:
            values = differences(cells, variant, "forecast", "risk-aware", modality)
            if values:
                above, below = sum(v > 0 for v in values), sum(v < 0 for v in values)
                lines.append(f"| {modality} | {ci_text(*interval(values))} | {above} / {below} |")
    lines += ["", "## By the fire's time per link, every variant pooled", "",
              "| time per link | scenarios | VL-10 gain (risk-aware) | forecast − risk-aware, VL-10 | forecast − risk-aware, oracle | oracle gain (risk-aware) |",
              "| --- | ---: | --- | --- | --- | --- |"]
    for low, high in BANDS:
        picked = [(s, v) for (s, v), r in rates.items() if low <= 1 / r < high]
        if not picked:
            continue
        columns = []
        for first, second, modality in (("risk-aware", None, "VL-10"), ("forecast", "risk-aware", "VL-10"),
                                        ("forecast", "risk-aware", "oracle"), ("risk-aware", None, "oracle")):
            values = [value for scenario, variant in picked
                      if (value := paired_value(cells, scenario, variant, first, second, modality)) is not None]
            columns.append(ci_text(*interval(values)) if values else "—")
        label = f"{low:.0f}–{high:.0f} s" if high != math.inf else f"≥ {low:.0f} s"
        lines.append(f"| {label} | {len(picked)} | " + " | ".join(columns) + " |")
    return "\n".join(lines) + "\n"


def figure_of(cells, rates, title):
    figure, axis = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    series = (("VL-10 gain (risk-aware)", "risk-aware", None, "VL-10", "tab:blue"),
              ("forecast − risk-aware, VL-10", "forecast", "risk-aware", "VL-10", "tab:red"),
              ("forecast − risk-aware, oracle", "forecast", "risk-aware", "oracle", "tab:green"))
    for label, first, second, modality, colour in series:
        points = [(1 / rate, value) for (scenario, variant), rate in rates.items()
                  if (value := paired_value(cells, scenario, variant, first, second, modality)) is not None]
        xs, ys = [x for x, _ in points], [y for _, y in points]
        axis.scatter(xs, ys, s=12, alpha=0.7, color=colour, label=label)
    axis.set_xscale("log")
    axis.axhline(0, color="black", linewidth=0.8)
    axis.set_xlabel("the fire's mean time per link (s, log scale; walking one takes about 5 s)")
    axis.set_ylabel("points of success (mean over τ)")
    axis.legend(fontsize=8)
    axis.grid(alpha=0.3)
    axis.set_title(title, fontsize=10)
    return figure


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("study", help="a fire-spread study's directory (holding study.csv and scenarios/)")
    parser.add_argument("--surrogate", action="store_true", help="say that vision is a surrogate")
    arguments = parser.parse_args()
    rows = read_study(arguments.study)
    cells = per_scenario(rows)
    rates = read_rates(arguments.study, sorted({(r["scenario"], r["variant"]) for r in rows}))
    name = os.path.basename(os.path.normpath(arguments.study))
    markdown = os.path.join(arguments.study, "time_study.md")
    with open(markdown + ".tmp", "w", encoding="utf-8") as handle:
        handle.write(report(cells, rates, name, arguments.surrogate))
    os.replace(markdown + ".tmp", markdown)
    surrogate = " — vision from a SURROGATE CNN" if arguments.surrogate else ""
    png = os.path.join(arguments.study, "time_study.png")
    save_figure(figure_of(cells, rates, f"Study {name}: gains against the fire's speed{surrogate}"), png, dpi=100)
    print(markdown)
    print(png)


if __name__ == "__main__":
    run(main)
