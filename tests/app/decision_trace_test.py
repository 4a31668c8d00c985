"""Every decision of a traced mission re-derived from its `hazsim run --json` trace alone, by an
independent implementation in Python: the entry weights from the recorded ŝ (risk-aware:
−log clamp(ŝ, ε, 1); shortest-path: 1 per arc, or the arc's length from the trace's links with
`metric = "length"`), the cost of the best way from every candidate to an exit by Dijkstra over
the trace's links with (cost, arcs) labels, the choice as the minimum of
(weight + cost, arcs) with ties to the lower vertex index, and whether it was a tie and what
settled it. The structured keys of the same traces (every decision's beliefs, arc, observations
and danger, and `last_entry`) are checked against the rest of each trace. The traces are missions
of the paper's school (iros22) with the surrogate CNN."""

import heapq
import json
import math
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))

PLANNERS = """
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "shortest-path"
label = "shortest-length"
metric = "length"
modalities = ["no-sensor"]
"""


def checked(command, environment):
    result = subprocess.run(command, capture_output=True, text=True, env=environment)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)}: {result.stderr}")
    return result


def costs_to_exits(trace, weight_of_arc):
    """Least (cost, arcs) from every vertex to an exit, and that exit, where the arc u → w costs
    weight_of_arc(w, length); Dijkstra from the exits over the reversed links. A vertex's exit is
    the exit of its best successor (the lowest index among equally good ones), as in
    path_search.hpp."""
    ids = [v["id"] for v in trace["vertices"]]
    index = {vertex_id: i for i, vertex_id in enumerate(ids)}
    into = {i: {} for i in range(len(ids))}  # into[w][u]: the length of the arc u → w
    for source, target, length in trace["links"]:
        into[index[target]][index[source]] = length
        if not trace["directed"]:
            into[index[source]][index[target]] = length
    label = {i: (0.0, 0, i) for i, v in enumerate(trace["vertices"]) if v["exit"]}
    successor = {}
    heap = [(0.0, 0, i) for i in label]
    heapq.heapify(heap)
    settled = set()
    while heap:
        cost, arcs, vertex = heapq.heappop(heap)
        if vertex in settled or label[vertex][:2] != (cost, arcs):
            continue
        settled.add(vertex)
        if vertex in successor:  # settled after every successor as good as its label
            label[vertex] = (cost, arcs, label[successor[vertex]][2])
        for u in sorted(into[vertex]):
            candidate = (cost + weight_of_arc(vertex, into[vertex][u]), arcs + 1)
            if u not in label or candidate < label[u][:2]:
                label[u] = (*candidate, None)
                successor[u] = vertex
                heapq.heappush(heap, (*candidate, u))
            elif candidate == label[u][:2] and vertex < successor.get(u, vertex):
                successor[u] = vertex
    return label, ids, index


def rederive(trace, decision):
    """The candidates, the choice, the tie and what settled it, from the trace alone."""
    survival = decision["survival"]
    if trace["planner_name"] == "risk-aware":
        epsilon = trace["planner_parameters"]["epsilon"]
        weight = lambda w, length: -math.log(min(max(survival[w], epsilon), 1.0))  # noqa: E731
    elif trace["planner_parameters"]["metric"] == "length":
        weight = lambda w, length: length  # noqa: E731
    else:
        weight = lambda w, length: 1.0  # noqa: E731 (metric "hops")
    best, ids, index = costs_to_exits(trace, weight)
    here = index[decision["vertex"]]
    out_of_here = {index[t]: length for s, t, length in trace["links"] if index[s] == here}
    if not trace["directed"]:
        out_of_here.update({index[s]: length for s, t, length in trace["links"] if index[t] == here})
    candidates = [(w, weight(w, out_of_here[w]), best[w][0], best[w][1] + 1, ids[best[w][2]])
                  for w in sorted(out_of_here) if w in best]
    if not candidates:
        return candidates, None, False, "none"
    least = min(c[1] + c[2] for c in candidates)
    cheapest = [c for c in candidates if c[1] + c[2] == least]
    fewest = min(c[3] for c in cheapest)
    winners = [c for c in cheapest if c[3] == fewest]
    settled = "cost" if len(cheapest) == 1 else "arcs" if len(winners) == 1 else "vertex index"
    return candidates, ids[winners[0][0]], len(cheapest) > 1, settled


class DecisionTraces(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.environment = dict(os.environ, HAZSIM_RESULTS=cls.directory.name)
        checked([HAZSIM, "perceive", "vision"], cls.environment)
        with open(os.path.join(ROOT, "scenarios", "iros22.toml"), encoding="utf-8") as handle:
            text = handle.read()
        text = text[:text.index("[[planners]]")] + PLANNERS
        cls.scenario = os.path.join(cls.directory.name, "school.toml")
        with open(cls.scenario, "w", encoding="utf-8") as handle:
            handle.write(text)

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    traces = {}  # (planner, modality, τ, run) → trace, made once for every test

    def trace(self, planner, modality, tau, run):
        key = (planner, modality, tau, run)
        if key not in self.traces:
            out = os.path.join(self.directory.name, f"{planner}-{modality}-{tau}-{run}.json")
            checked([HAZSIM, "run", self.scenario, "--planner", planner, "--modality", modality, "--tau", str(tau),
                     "--run", str(run), "--json", out], self.environment)
            with open(out, encoding="utf-8") as handle:
                self.traces[key] = json.load(handle)
        return self.traces[key]

    def every_trace(self):
        """(what it is, trace) of every mission the tests read."""
        for planner, modality in (("risk-aware", "vision"), ("risk-aware", "no-sensor"), ("risk-aware", "oracle"),
                                  ("shortest-path", "no-sensor"), ("shortest-length", "no-sensor")):
            for tau in (2, 3):
                for run in range(6):
                    yield f"{planner}/{modality}/τ={tau} run {run}", self.trace(planner, modality, tau, run)

    def test_every_decision_follows_from_the_trace_alone(self):
        decisions = ties = settled_by_index = on_lengths = 0
        for mission, trace in self.every_trace():
            on_lengths += len(trace["decisions"]) if trace["planner_parameters"].get("metric") == "length" else 0
            for decision in trace["decisions"]:
                candidates, chosen, tie, settled = rederive(trace, decision)
                where = f"{mission} step {decision['step']}"
                self.assertEqual(decision["chosen"], chosen, where)
                self.assertEqual(decision["tie"], tie, where)
                self.assertEqual(decision["settled_by"], settled, where)
                recorded = decision["candidates"]
                self.assertEqual([c["vertex"] for c in recorded],
                                 [trace["vertices"][w]["id"] for w, *_ in candidates], where)
                for mine, theirs in zip(candidates, recorded):
                    self.assertAlmostEqual(theirs["entry_weight"], mine[1], delta=1e-12 * max(1, mine[1]))
                    self.assertAlmostEqual(theirs["cost_to_exit"], mine[2], delta=1e-9 * max(1, mine[2]))
                    self.assertEqual(theirs["arcs"], mine[3], where)
                    self.assertEqual(theirs["exit"], mine[4], where)
                decisions += 1
                ties += tie
                settled_by_index += settled == "vertex index"
        self.assertGreater(decisions, 300)
        self.assertGreater(on_lengths, 30)
        self.assertGreater(ties, 0)            # no-sensor and shortest-path tie often
        self.assertGreater(settled_by_index, 0)

    def test_the_structured_keys_agree_with_the_rest_of_the_trace(self):
        ends = set()
        for mission, trace in self.every_trace():
            tau, ids = trace["tau"], [v["id"] for v in trace["vertices"]]
            knows_map = trace["modality"] in ("full-knowledge", "oracle")
            before = [int(knows_map)] * len(ids)
            for k, decision in enumerate(trace["decisions"]):
                where = f"{mission} step {decision['step']}"
                beliefs = decision["beliefs"]
                self.assertEqual([len(b) for b in beliefs], [5] * len(ids), where)  # V × 5
                for b, survival in zip(beliefs, decision["survival"]):
                    self.assertAlmostEqual(math.fsum(b), 1.0, delta=1e-12)
                    self.assertAlmostEqual(min(1.0, math.fsum(b[:tau])), survival, delta=1e-12)
                if decision["chosen"] is None:
                    self.assertIsNone(decision["arc"], where)
                else:
                    self.assertEqual((decision["arc"]["source"], decision["arc"]["target"]),
                                     (decision["vertex"], decision["chosen"]), where)
                turned = [ids[v] for v, (now, then) in enumerate(zip(decision["observed"], before)) if now and not then]
                observations = decision["observations"]
                self.assertEqual(sorted(o["vertex"] for o in observations), sorted(turned), where)
                for observation in observations:
                    v = ids.index(observation["vertex"])
                    self.assertEqual(observation["belief"], beliefs[v], where)
                    self.assertEqual(observation["survival"], decision["survival"][v], where)
                    self.assertEqual(observation["vision"] is None, trace["modality"] != "vision", where)
                before = decision["observed"]
                if k == 0:
                    self.assertIsNone(decision["danger"], where)
                else:
                    self.assertLessEqual(decision["danger"]["level"], tau, where)
            end, last = trace["record"]["end"], trace["last_entry"]
            ends.add(end)
            if end == "stranded":
                self.assertIsNone(last, mission)
            else:
                self.assertEqual(last["vertex"], trace["record"]["final_vertex"], mission)
                self.assertEqual(last["danger"]["level"] > tau, end == "hazard", mission)
        self.assertIn("hazard", ends)
        self.assertIn("exit", ends)

    def test_the_text_trace_names_the_candidates_and_the_tie(self):
        result = checked([HAZSIM, "run", self.scenario, "--planner", "shortest-path", "--modality", "no-sensor",
                          "--tau", "2", "--run", "0", "--trace"], self.environment)
        self.assertIn("candidates:", result.stdout)
        self.assertRegex(result.stdout, r"→ \S+ \((the cheapest|a tie, settled by (arcs|vertex index))\)")


if __name__ == "__main__":
    unittest.main()
