"""The lookahead planner of examples/lookahead_planner/, in Python: one arc ahead on simulated
observations. Load it into the command line or give it to a scenario:

    hazsim sweep my_scenario.toml --python examples/python/lookahead_planner.py
    python = ["…/examples/python/lookahead_planner.py"]     # in the scenario file

For each out-neighbour w of the current vertex it simulates `samples` arrivals at w: every
not-yet-observed out-neighbour of w shows an image drawn from its segment's pool and is observed
with the cell's modality (query.observations, the ObservationSimulator the C++ planners get). With
those simulated beliefs it finds the safest way from w to an exit (weights −log max(ŝ, ε), the
risk-aware planner's, by the search the built-in planners use: Graph.cheapest_to_exits) and scores
w by the mean of ŝ_w · Π ŝ along it. It enters the best-scoring w; among equal scores the one whose
ways out have fewer arcs on average, then the lower index. Every draw comes from the query's own
random stream in the C++ example's order, so the two give the same records, run for run
(tests/examples/example_planner_test.py).
"""

import math

import hazsim

EPSILON = 1e-6  # as the risk-aware planner's default


def survival(belief, tau):
    """P(d ≤ τ) of a belief over the levels 1..5, summed in level order."""
    total = 0.0
    for level in range(tau):
        total += float(belief[level])
    return total


def weight(estimate):
    return -math.log(min(max(float(estimate), EPSILON), 1.0))


class Lookahead(hazsim.Planner):
    def __init__(self, samples):
        self.samples = samples

    def next_vertex(self, query):
        cost = [weight(s) for s in query.survival]
        best, best_score = hazsim.NO_VERTEX, (0.0, 0.0)
        for w in query.graph.out_neighbours(query.current):  # increasing index
            score = self.score(query, w, cost)
            if score[0] > best_score[0] or (score[0] == best_score[0] and score[0] > 0 and score[1] < best_score[1]):
                best, best_score = w, score
        return best  # NO_VERTEX when no neighbour reaches an exit

    def score(self, query, w, cost):
        """(mean survival of entering w and leaving by the safest way, mean arcs of that way)."""
        graph, simulator, observed = query.graph, query.observations, query.observed
        revealed = []
        if simulator is not None and len(observed) > 0:
            revealed = [u for u in graph.out_neighbours(w) if not observed[u] and u != query.current]
        rounds = self.samples if revealed else 1
        total = arcs = 0.0
        for _ in range(rounds):
            simulated = list(cost)
            for u in revealed:
                image = simulator.sample_image(u, query.random)
                simulated[u] = weight(survival(simulator.observe(image, query.random), query.tau))
            to_exit, arcs_to_exit = graph.cheapest_to_exits(simulated, query.exits)
            if to_exit[w] != math.inf:
                total += math.exp(-(simulated[w] + float(to_exit[w])))
                arcs += float(arcs_to_exit[w])
        return total / rounds, arcs / rounds


hazsim.register_planner(
    "lookahead-py", Lookahead,
    {"samples": hazsim.Parameter(8, "simulated arrivals per neighbour", minimum=1, maximum=10000)},
    description="one arc ahead on simulated observations (the C++ example's rule, in Python)")
