#!/usr/bin/env python3
"""From import to a plotted comparison: a planner written in Python, swept beside hazsim's own on
the paper's school, paired run by run, drawn as success rate per danger tolerance τ.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/compare_planners.py [--runs N] [--out DIR]

The Python planner, "safest-step", looks one arc ahead: among the out-neighbours that bring the team
closer to an exit (in arcs) it takes the one it believes safest (the highest ŝ), else the nearest.
It is the C++ example examples/greedy_planner without its slack, written in Python in 30 lines.
The figure and the per-cell table go to DIR (default results/python-example/).
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import hazsim  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


class SafestStep(hazsim.Planner):
    """One arc ahead: the safest neighbour that gets closer to an exit."""

    def __init__(self, closer_only):
        self.closer_only = closer_only

    def begin_mission(self, start):
        self.hops = start.graph.hops_to_exits(start.exits)  # arcs to the nearest exit, None if none

    def next_vertex(self, query):
        here = self.hops[query.current]
        out = [w for w in query.graph.out_neighbours(query.current) if self.hops[w] is not None]
        if not out:
            return hazsim.NO_VERTEX
        closer = [w for w in out if here is not None and self.hops[w] < here]
        if closer and self.closer_only:
            return max(closer, key=lambda w: (query.survival[w], -w))
        return min(out, key=lambda w: (self.hops[w], -query.survival[w], w))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=300, help="runs per cell (default 300)")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "python-example")
    parser.add_argument("--modality", default="VL-10", help="the sensing of the sensing planners (default VL-10)")
    arguments = parser.parse_args()

    hazsim.register_planner("safest-step", SafestStep,
                            {"closer_only": hazsim.Parameter(True, "only neighbours closer to an exit")},
                            description="one arc ahead: the safest neighbour closer to an exit (Python)")
    scenario = hazsim.load_scenario(ROOT / "scenarios" / "iros22.toml", runs=arguments.runs, planners=[
        {"name": "shortest-path", "modalities": ["no-sensor"]},
        {"name": "risk-aware", "modalities": [arguments.modality, "oracle"]},
        {"name": "safest-step", "modalities": [arguments.modality]},
    ])
    results = hazsim.sweep(scenario, out=arguments.out / "sweep", reuse=True)  # a second run reuses it
    summary = results.summary()

    # Paired on the run: the same worlds for every planner.
    records = results.records()
    by_cell = records.pivot_table(index=["tau", "run"], columns=["planner", "modality"], values="success")
    ours = by_cell[("safest-step", arguments.modality)]
    theirs = by_cell[("risk-aware", arguments.modality)]
    paired = (ours - theirs).groupby(level="tau").agg(["mean", "sem"])

    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    for (planner, modality), cell in summary.groupby(["planner", "modality"], sort=False):
        rates = cell["rate"].to_numpy()
        errors = [rates - cell["ci_low"].to_numpy(), cell["ci_high"].to_numpy() - rates]
        axes.errorbar(cell["tau"], rates, yerr=errors, marker="o", capsize=3, label=f"{planner} ({modality})")
    axes.set_xlabel("danger tolerance τ")
    axes.set_ylabel("success rate (95 % Wilson interval)")
    axes.set_xticks(sorted(summary["tau"].unique()))
    axes.set_ylim(0, 1)
    surrogate = " — vision from the SURROGATE CNN" if scenario.vision_source == "surrogate" else ""
    axes.set_title(f"iros22, {arguments.runs} runs per cell{surrogate}", fontsize=9)
    axes.legend(fontsize=8)
    figure.tight_layout()
    plot = arguments.out / "comparison.png"
    figure.savefig(plot, dpi=120)

    table = arguments.out / "comparison.csv"
    summary.to_csv(table, index=False)
    print(summary[["planner", "modality", "tau", "runs", "rate", "ci_low", "ci_high"]].to_string(index=False))
    print("safest-step − risk-aware, paired per run (mean, standard error):")
    print(paired.to_string())
    print(f"plot: {plot}\ntable: {table}")


if __name__ == "__main__":
    main()
