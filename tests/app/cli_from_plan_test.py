"""Maps from floor plans (map/floor_plan.hpp, docs/data-formats.md "Floor plans"): `hazsim map
from-plan` turns examples/plans/small-office.geojson into a map whose links are exactly its doors
and exits, in either output form; the school's room rectangles made into a plan give the authors'
rooms and adjacency (examples/plans/school_plan.py); and a scenario names the plan's rooms as its
segments (`rooms = [...]`)."""

import csv
import importlib.util
import json
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_support import ROOT, TemporaryDirectoryTest, run_hazsim  # noqa: E402

OFFICE = os.path.join(ROOT, "examples", "plans", "small-office.geojson")


def load_school_plan():
    spec = importlib.util.spec_from_file_location("school_plan", os.path.join(ROOT, "examples", "plans", "school_plan.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class FromPlan(TemporaryDirectoryTest):
    def test_the_office_plans_links_are_its_doors(self):
        with open(OFFICE, encoding="utf-8") as handle:
            features = json.load(handle)["features"]
        doors = [f for f in features if f["properties"]["kind"] == "door"]
        exits = [f for f in features if f["properties"]["kind"] == "exit"]
        rooms = [f["properties"]["name"] for f in features if f["properties"]["kind"] == "room"]
        out = self.path("office.json")
        printed = run_hazsim("map", "from-plan", OFFICE, "--out", out).stdout
        self.assertIn(f"{len(rooms)} rooms, {len(doors)} doors, {len(exits)} exits", printed)
        with open(out, encoding="utf-8") as handle:
            derived = json.load(handle)
        room_ids = {n["id"] for n in derived["nodes"] if n.get("room")}
        self.assertEqual(room_ids, set(rooms))
        # Every link joins a room's centre to a door or exit; each door has two, each exit one.
        ends = {}
        for link in derived["links"]:
            room, door = (link["source"], link["target"]) if link["source"] in room_ids else (link["target"], link["source"])
            self.assertIn(room, room_ids)
            self.assertNotIn(door, room_ids)
            ends.setdefault(door, []).append(room)
        self.assertEqual(len(ends), len(doors) + len(exits))
        self.assertEqual(sorted(len(r) for r in ends.values()), [1] * len(exits) + [2] * len(doors))
        self.assertEqual(sorted(n["id"] for n in derived["nodes"] if n.get("exit")), ["loading door", "west door"])
        run_hazsim("map", "from-plan", OFFICE, "--out", self.path("office.h5"))
        info = json.loads(run_hazsim("map", "info", self.path("office.h5"), "--json").stdout)
        self.assertEqual((info["vertices"], info["links"]), (len(derived["nodes"]), len(derived["links"])))

    def test_the_schools_plan_gives_the_authors_rooms_and_adjacency(self):
        data = run_hazsim("data", "locate").stdout.split("\t")[0]
        school_plan = load_school_plan()
        plan = self.path("school.geojson")
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "examples", "plans", "school_plan.py"), "plan", data, plan],
                       check=True, capture_output=True)
        derived = self.path("school.json")
        run_hazsim("map", "from-plan", plan, "--out", derived)
        lines, agree = school_plan.compare(data, derived)
        self.assertTrue(agree, "\n".join(lines))
        with open(derived, encoding="utf-8") as handle:
            nodes = json.load(handle)["nodes"]
        self.assertEqual(sorted(n["id"] for n in nodes if n.get("exit")), ["exit 1", "exit 54"])

    def test_a_scenario_names_the_plans_rooms_as_segments(self):
        run_hazsim("map", "from-plan", OFFICE, "--out", self.path("office.json"))
        scenario = self.path("office.toml")
        base = f"""name = "office"
seed = 3
runs = 50
taus = [2, 4]
start = "office 2"

[map]
file = "office.json"

[[segments]]
name = "fire"
rooms = {{rooms}}
scenes = ["TheFinalDestination/BurningRoom_111"]

[[segments]]
name = "intact"
vertices = "remaining"
scenes = ["Titanic/FancyInterior_59"]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "oracle"]

[[planners]]
name = "shortest-path"
metric = "length"
modalities = ["no-sensor"]
"""
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(base.replace("{rooms}", '["corridor", "store"]'))
        out = self.path("out")
        run_hazsim("sweep", scenario, "--out", out, "--quiet")
        with open(os.path.join(out, "summary.csv"), encoding="utf-8") as handle:
            self.assertEqual(len(list(csv.DictReader(handle))), 3 * 2)
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(base.replace("{rooms}", '["attic"]'))
        done = run_hazsim("sweep", scenario, "--out", self.path("bad"), "--quiet", status=2)
        self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
        self.assertIn("no vertex of the map is in room 'attic'", done.stderr)
        self.assertFalse(os.path.exists(self.path("bad")))


if __name__ == "__main__":
    unittest.main()
