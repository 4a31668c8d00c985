"""Multi-floor buildings (docs/data-formats.md, "Floors, stairs and elevators"): `hazsim map
generate building` writes the committed three-storey map byte for byte, `map info` reports its
floors and stairs, the three-floors scenario sweeps, a mission's trace carries the floors and the
links' kinds, and plot_map.py draws the floors side by side."""

import csv
import json
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_support import ROOT, TemporaryDirectoryTest, planners_without_perception, run_hazsim  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "analysis"))
import plot_map  # noqa: E402

COMMITTED = os.path.join(ROOT, "scenarios", "buildings", "three-floors.json")
GENERATE = ["map", "generate", "building", "--floors", "3", "--rooms", "8", "--seed", "20261225"]

PLANNERS = planners_without_perception("length")


class Buildings(TemporaryDirectoryTest):
    def test_the_committed_map_is_the_generators(self):
        run_hazsim(*GENERATE, "--out", self.path("again.json"))
        with open(COMMITTED, "rb") as committed, open(self.path("again.json"), "rb") as again:
            self.assertEqual(committed.read(), again.read(), "regenerate it with the command in scenarios/three-floors.toml")

    def test_map_info_reports_floors_and_stairs(self):
        info = json.loads(run_hazsim("map", "info", COMMITTED, "--json").stdout)
        self.assertEqual(info["vertices"], 3 * (6 + 8) + 1)
        self.assertEqual(info["floors"], [0, 1, 2])
        self.assertEqual(info["stairs_links"], 4)
        self.assertEqual(info["elevator_links"], 0)
        self.assertEqual(info["exits"], ["0", "5", "42"])  # ids as text
        text = run_hazsim("map", "info", COMMITTED).stdout
        self.assertIn("floors              3 (0, 1, 2)", text)

    def test_an_elevator_is_timed_in_every_format(self):
        run_hazsim(*GENERATE, "--elevator-time", "12.5", "--out", self.path("lift.h5"))
        run_hazsim("map", "convert", self.path("lift.h5"), self.path("lift.json"))
        with open(self.path("lift.json"), encoding="utf-8") as handle:
            links = json.load(handle)["links"]
        rides = [link for link in links if link.get("kind") == "elevator"]
        self.assertEqual(len(rides), 2)
        self.assertTrue(all(link["time"] == 12.5 for link in rides))

    def test_bad_specifications_are_one_line(self):
        for option, value in (("--floors", "0"), ("--rooms", "0"), ("--elevator-time", "-1")):
            arguments = dict(zip(GENERATE[3::2], GENERATE[4::2]))
            arguments[option] = value
            flat = [item for pair in arguments.items() for item in pair]
            done = run_hazsim("map", "generate", "building", *flat, "--out", self.path("x.json"), status=2)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
            self.assertFalse(os.path.exists(self.path("x.json")))

    def test_the_scenario_sweeps_and_its_mission_is_drawn_by_floors(self):
        scenario = self.path("three-floors.toml")
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{os.path.join(ROOT, "scenarios", "three-floors.toml")}"\n' + PLANNERS)
        out = self.path("out")
        run_hazsim("sweep", scenario, "--out", out, "--quiet")
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
        self.assertEqual(len(rows), 4 * 4)  # four cells × four τ
        oracle = [float(r["rate"]) for r in rows if r["modality"] == "oracle"]
        blind = [float(r["rate"]) for r in rows if r["planner"] == "shortest-path"]
        self.assertGreaterEqual(sum(oracle), sum(blind))

        trace_file = self.path("mission.json")
        run_hazsim("run", scenario, "--planner", "risk-aware", "--modality", "full-knowledge", "--tau", "3",
                   "--run", "2", "--json", trace_file)
        trace = plot_map.read_trace(trace_file)
        self.assertEqual(sorted({v["floor"] for v in trace["vertices"]}), [0, 1, 2])
        self.assertEqual(trace["link_kinds"].count("stairs"), 4)
        layout = plot_map.map_layout(trace)
        floor_of = [v["floor"] for v in trace["vertices"]]
        right_of = {f: max(x for x, g in zip(layout["x"], floor_of) if g == f) for f in (0, 1, 2)}
        left_of = {f: min(x for x, g in zip(layout["x"], floor_of) if g == f) for f in (0, 1, 2)}
        self.assertLess(right_of[0], left_of[1])  # floor 0 on the left, then 1, then 2
        self.assertLess(right_of[1], left_of[2])
        self.assertEqual([text for _, _, text in layout["floor_labels"]], ["floor 0", "floor 1", "floor 2"])
        png = self.path("mission.png")
        subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "plot_map.py"), trace_file, "--out", png],
                       check=True, capture_output=True)
        self.assertGreater(os.path.getsize(png), 10_000)


if __name__ == "__main__":
    unittest.main()
