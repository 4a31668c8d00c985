#!/usr/bin/env python3
"""The cost of a planner written in Python: the same shortest path in arcs as the built-in
shortest-path and as a Python hazsim.Planner, swept on iros22 (no-sensor, one thread, then two),
with identical records. Prints wall seconds and µs per decision (planner call) of each, and the
difference: what the interpreter and the GIL cost per call. One run each: a measurement, not a test.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_planner_bench.py [--runs N]
"""

import argparse
import time

import hazsim


class HopsShortestPath(hazsim.Planner):
    def begin_mission(self, start):
        self.hops = start.graph.hops_to_exits(start.exits)  # arcs to the nearest exit, None if none

    def next_vertex(self, query):
        reachable = [w for w in query.graph.out_neighbours(query.current) if self.hops[w] is not None]
        return min(reachable, key=lambda w: self.hops[w]) if reachable else hazsim.NO_VERTEX


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5000)
    arguments = parser.parse_args()
    hazsim.register_planner("bench-python-hops", HopsShortestPath)
    timings = {}
    for threads in (1, 2):
        for planner in ("shortest-path", "bench-python-hops"):
            scenario = hazsim.load_scenario("scenarios/iros22.toml", runs=arguments.runs, baseline=planner,
                                            planners=[{"name": planner, "modalities": ["no-sensor"]}])
            start = time.perf_counter()
            results = hazsim.sweep(scenario, threads=threads)
            seconds = time.perf_counter() - start
            records = results.records()
            calls = int(records.replans.sum())
            timings[threads, planner] = (seconds, calls, records[["success", "steps"]].to_numpy())
            print(f"{planner:>18}, {threads} thread(s): {seconds:6.2f} s for {len(records)} missions, {calls} calls: "
                  f"{1e6 * seconds / calls:5.2f} µs per call (whole sweep, loading included)")
        builtin, python = timings[threads, "shortest-path"], timings[threads, "bench-python-hops"]
        same = (builtin[2] == python[2]).all()
        print(f"  Python's cost per call, {threads} thread(s): {1e6 * (python[0] - builtin[0]) / python[1]:.2f} µs "
              f"({python[0] / builtin[0]:.1f} times the built-in's sweep time); records identical: {same}")


if __name__ == "__main__":
    main()
