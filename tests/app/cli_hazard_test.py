"""`hazsim hazard --json` checked from its output alone, by an independent implementation of the
authors' linear-spread recursion in Python: every step's z recomputed from the vertices' growth
and initial values and the links' spread, z_v(t) = ξ_v·t + z_v(0) + Σ_u λ_vu·z_u(t−1); every
level as Python's round (half to even) saturated to 1..5; every level change listed; and a mission's
trace (`hazsim run --json`) against it: the same changes, each entry meeting the image shown then. The scenario
is iros22-spreading (the school, the authors' smoke defaults), without the planners that need the
perception caches."""

import heapq
import json
import math
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

SCENARIO = """extends = "{base}"
runs = 20

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
"""


def level(z):
    return min(5, max(1, round(z)))


class HazardCommand(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.scenario = os.path.join(cls.directory.name, "spreading.toml")
        with open(cls.scenario, "w", encoding="utf-8") as handle:
            handle.write(SCENARIO.format(base=os.path.join(ROOT, "scenarios", "iros22-spreading.toml")))
        cls.environment = dict(os.environ, HAZSIM_RESULTS=cls.directory.name)

    def hazard(self, *arguments):
        done = subprocess.run([HAZSIM, "hazard", self.scenario, *arguments], capture_output=True, text=True,
                              env=self.environment)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done.stdout

    def test_every_step_follows_the_recursion_and_every_level_change_is_listed(self):
        documents = [json.loads(line) for line in self.hazard("--runs", "0:3", "--json").splitlines()]
        self.assertEqual([d["run"] for d in documents], [0, 1, 2])
        for document in documents:
            self.assertEqual(document["model"], "linear-spread")
            step = document["step"]
            ids = [v["id"] for v in document["vertices"]]
            index = {vertex_id: i for i, vertex_id in enumerate(ids)}
            neighbours = [[] for _ in ids]
            for link in document["links"]:
                a, b = index[link["source"]], index[link["target"]]
                neighbours[a].append((b, link["spread"]))
                neighbours[b].append((a, link["spread"]))
            growth = [v["growth"] for v in document["vertices"]]
            z = [v["initial"] for v in document["vertices"]]
            self.assertEqual(document["steps"][0]["z"], z)
            changes = [[[0.0, level(z[v])]] for v in range(len(ids))]
            for t, recorded in enumerate(document["steps"][1:], start=1):
                z = [growth[v] * t + document["vertices"][v]["initial"] + sum(lam * z[u] for u, lam in neighbours[v])
                     for v in range(len(ids))]
                self.assertAlmostEqual(recorded["time"], t * step)
                for v in range(len(ids)):
                    self.assertAlmostEqual(recorded["z"][v], z[v], places=9)
                    if level(z[v]) != changes[v][-1][1]:
                        changes[v].append([t * step, level(z[v])])
            self.assertEqual([v["changes"] for v in document["vertices"]], changes)
            # The computation stops once every level is 5 for good (no negative draw here).
            self.assertTrue(all(c[-1][1] == 5 for c in changes))

    def test_a_run_is_the_same_hazard_alone_and_in_a_range(self):
        alone = json.loads(self.hazard("--run", "2", "--json"))
        in_range = [json.loads(line) for line in self.hazard("--runs", "1:3", "--json").splitlines()][1]
        self.assertEqual(alone, in_range)

    def test_a_mission_meets_the_hazard_hazsim_hazard_prints(self):
        # Two commands, two outputs: the mission's trace lists the level changes `hazsim hazard` computed
        # for the run up to the mission's end, and every entry meets the image the vertex showed then.
        for run in (0, 3, 7):
            hazard = json.loads(self.hazard("--run", str(run), "--json"))
            done = subprocess.run([HAZSIM, "run", self.scenario, "--planner", "shortest-path", "--modality", "no-sensor",
                                   "--tau", "4", "--run", str(run), "--json"], capture_output=True, text=True,
                                  env=self.environment)
            self.assertEqual(done.returncode, 0, done.stderr)
            mission = json.loads(done.stdout)
            end = mission["record"]["time"]
            expected = sorted((time, vertex["id"], level) for vertex in hazard["vertices"]
                              for time, level in vertex["changes"][1:] if time <= end)
            changes = mission["hazard"]["changes"]
            self.assertEqual(sorted((c["time"], c["vertex"], c["level"]) for c in changes), expected)
            self.assertEqual(mission["hazard"]["model"], "linear-spread")
            entries = [(d["time"], d["vertex"], d["danger"]) for d in mission["decisions"] if d["danger"]]
            if mission["last_entry"]:
                last = mission["last_entry"]
                entries.append((last["time"], last["vertex"], last["danger"]))
            self.assertTrue(entries)
            for time, vertex, danger in entries:
                shown = next(v["image"] for v in mission["vertices"] if v["id"] == vertex)
                for change in changes: # in time order; a change at the entry's time comes first
                    if change["time"] <= time and change["vertex"] == vertex:
                        shown = change["image"]
                self.assertEqual(danger["image"], shown, (run, time, vertex))

    def test_ignition_times_are_the_earliest_arrivals_over_the_printed_delays(self):
        # ignition-spread, recomputed from its JSON alone: Dijkstra over the links' delays from the
        # vertices burning at 0 gives every vertex's ignition; the default stages (0 s → 3, 60 s → 4,
        # 180 s → 5), never below the level at the start, give every change.
        scenario = os.path.join(self.directory.name, "ignition.toml")
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(SCENARIO.format(base=os.path.join(ROOT, "scenarios", "iros22.toml")) +
                         '\n[hazard]\nmodel = "ignition-spread"\nignition_segment = "kitchen"\nrate = 0.05\n')
        done = subprocess.run([HAZSIM, "hazard", scenario, "--runs", "0:5", "--json"], capture_output=True, text=True,
                              env=self.environment)
        self.assertEqual(done.returncode, 0, done.stderr)
        stages = [(0.0, 3), (60.0, 4), (180.0, 5)]
        for line in done.stdout.splitlines():
            document = json.loads(line)
            self.assertEqual(document["model"], "ignition-spread")
            vertices = {v["id"]: v for v in document["vertices"]}
            burning = [v for v, vertex in vertices.items() if vertex["ignition"] == 0]
            self.assertEqual(len(burning), 1)
            arrival = {v: math.inf for v in vertices}
            queue = [(0.0, v) for v in burning]
            for v in burning:
                arrival[v] = 0.0
            out = {}
            for link in document["links"]:
                out.setdefault(link["source"], []).append((link["target"], link["delay"]))
            while queue:
                time, v = heapq.heappop(queue)
                if time > arrival[v]:
                    continue
                for u, delay in out.get(v, []):
                    if time + delay < arrival[u]:
                        arrival[u] = time + delay
                        heapq.heappush(queue, (arrival[u], u))
            for v, vertex in vertices.items():
                if vertex["ignition"] is None:
                    self.assertEqual(arrival[v], math.inf, v)
                    self.assertEqual(len(vertex["changes"]), 1, v)
                    continue
                self.assertAlmostEqual(vertex["ignition"], arrival[v], delta=1e-9 * max(1.0, arrival[v]))
                start = vertex["changes"][0][1]
                expected, level = [], start
                for since, stage in stages:
                    now = max(start, stage)
                    if vertex["ignition"] + since > 0 and now != level:
                        expected.append([vertex["ignition"] + since, now])
                    level = now
                self.assertEqual(vertex["changes"][1:], expected, v)

    def test_a_static_scenario_says_so(self):
        static = os.path.join(self.directory.name, "static.toml")
        with open(static, "w", encoding="utf-8") as handle:
            handle.write(SCENARIO.format(base=os.path.join(ROOT, "scenarios", "iros22.toml")))
        done = subprocess.run([HAZSIM, "hazard", static], capture_output=True, text=True, env=self.environment)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("hazard: static", done.stdout)


if __name__ == "__main__":
    unittest.main()
