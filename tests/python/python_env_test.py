"""hazsim.Env: a mission stepped by hand. Stepped with the built-in risk-aware planner's choices,
run r reproduces the sweep's record of run r exactly, in every cell tried, under the static hazard
and an evolving one; the observations are what the planner's queries say; a wrong action is refused
and changes nothing. (python_gym_rules_test.py checks Gymnasium's rules.)"""

import os
import subprocess
import tempfile
import unittest

import numpy as np

import hazsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
RUNS = 25
MODALITIES = ["no-sensor", "vision", "oracle"]


def play(env, planner, seed=None):
    """Steps the mission to its end with `planner`'s choices: the last step's outputs, and steps."""
    observation, info = env.reset(seed=seed)
    planner.begin_mission(env.start)
    outputs, steps = (observation, 0.0, info.get("record") is not None, False, info), 0
    while not (outputs[2] or outputs[3]):
        outputs = env.step(planner.next_vertex(env.query))
        steps += 1
    return outputs, steps


class SteppedMissions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        vision = cls.vision = os.path.join(cls.directory.name, "vision_cache.h5")
        made = subprocess.run([HAZSIM, "perceive", "vision", "--out", vision], capture_output=True, text=True)
        assert made.returncode == 0, made.stderr
        cls.scenario = hazsim.load_scenario(os.path.join(ROOT, "scenarios", "iros22.toml"),
                                            files={"vision_cache": vision}, runs=RUNS,
                                            planners=[{"name": "risk-aware", "modalities": MODALITIES}])
        cls.records = hazsim.sweep(cls.scenario, threads=2).records()

    def test_stepping_with_risk_aware_choices_reproduces_the_sweeps_records(self):
        self.expect_stepped_as_swept(self.scenario, self.records)

    def test_under_an_evolving_hazard_too(self):
        # The kitchen fire spreading (ignition-spread): the stepped mission meets the same fire.
        scenario = hazsim.load_scenario(os.path.join(ROOT, "scenarios", "iros22-kitchen-fire.toml"),
                                        files={"vision_cache": self.vision}, runs=RUNS,
                                        planners=[{"name": "risk-aware", "modalities": MODALITIES}])
        self.expect_stepped_as_swept(scenario, hazsim.sweep(scenario, threads=2).records())

    def expect_stepped_as_swept(self, scenario, records):
        fields = ["end", "success", "steps", "replans", "time", "path_length", "final_vertex"]
        compared = 0
        for modality in MODALITIES:
            for tau in scenario.taus:
                env = hazsim.Env(scenario, modality=modality, tau=tau)
                planner = hazsim.make_planner("risk-aware")
                for run in range(RUNS):
                    (observation, reward, terminated, truncated, info), _ = play(env, planner, seed=run)
                    swept = records[(records.modality == modality) & (records.tau == tau) &
                                    (records.run == run)].iloc[0]
                    record = info["record"]
                    stepped = {"end": record["end"], "success": record["success"], "steps": record["steps"],
                               "replans": record["replans"], "time": record["time"],
                               "path_length": record["path_length"], "final_vertex": record["final_vertex_id"]}
                    self.assertEqual(stepped, {field: swept[field].item() if hasattr(swept[field], "item")
                                               else swept[field] for field in fields}, (modality, tau, run))
                    self.assertEqual(reward, 1.0 if record["end"] == "exit" else 0.0)
                    self.assertEqual(truncated, record["end"] == "step-cap")
                    self.assertEqual(terminated, record["end"] != "step-cap")
                    compared += 1
        self.assertEqual(compared, len(MODALITIES) * len(scenario.taus) * RUNS)
        self.assertGreater(records.success.sum(), 0)

    def test_observations_are_what_the_query_says(self):
        env = hazsim.Env(self.scenario, modality="vision", tau=3, run=4)
        observation, info = env.reset()
        seen = np.zeros(len(observation["observed"]), dtype=bool)
        while True:
            query = env.query
            self.assertEqual(observation["current"], query.current)
            self.assertTrue(np.array_equal(observation["beliefs"], query.beliefs))
            self.assertTrue(np.array_equal(observation["survival"], query.survival))
            self.assertTrue(np.array_equal(observation["observed"].astype(bool), query.observed))
            newly = np.flatnonzero(observation["observed"].astype(bool) & ~seen)
            self.assertEqual(list(np.flatnonzero(observation["just_observed"])), list(newly))
            seen = observation["observed"].astype(bool)
            self.assertEqual(info["actions"], query.graph.out_neighbours(query.current))
            self.assertEqual(list(np.flatnonzero(info["action_mask"])), info["actions"])
            self.assertEqual(info["action_ids"], [query.graph.id(v) for v in info["actions"]])
            self.assertEqual(info["current_id"], query.graph.id(query.current))
            observation, reward, terminated, truncated, info = env.step(info["actions"][0])
            if terminated or truncated:
                break
            self.assertLessEqual(info["danger"], 3)  # survived the entry
        self.assertEqual(env.record, info["record"])
        if info["end"] == "hazard":
            self.assertGreater(info["danger"], 3)

    def test_a_wrong_action_is_refused_and_changes_nothing(self):
        env = hazsim.Env(self.scenario, modality="no-sensor", tau=2, run=1)
        observation, info = env.reset()
        kept = env.query
        refused = env.step(observation["current"])
        self.assertIn("is not an action at vertex", refused[4]["refused"])
        self.assertIn(f"'{info['current_id']}'", refused[4]["refused"])  # named by id as well as index
        self.assertEqual(refused[1:4], (0.0, False, False))
        self.assertTrue(all(np.array_equal(refused[0][key], observation[key]) for key in observation))
        self.assertEqual(kept.current, observation["current"])  # still the pending decision
        strict = hazsim.Env(self.scenario, modality="no-sensor", tau=2, run=1, illegal_actions="raise")
        strict.reset()
        with self.assertRaisesRegex(ValueError, "is not an action at vertex"):
            strict.step(observation["current"])
        with self.assertRaisesRegex(TypeError, "an action is a vertex index"):
            strict.step("north")
        env.step(info["actions"][0])
        with self.assertRaisesRegex(RuntimeError, "valid only during"):
            kept.beliefs  # noqa: B018 (the access is the test)

    def test_resets_without_a_seed_walk_the_runs_from_the_first_seed(self):
        """reset() without a seed is a fresh world each episode (a training loop must not replay one),
        from a stream the first seed fixes; any seed is a world, not only the scenario's runs."""
        env = hazsim.Env(self.scenario, modality="vision", tau=3, run=4)
        runs = [env.reset()[1]["run"] for _ in range(3)]
        self.assertEqual(runs, [4, 5, 6])
        self.assertEqual(env.reset(seed=10)[1]["run"], 10)
        self.assertEqual(env.reset()[1]["run"], 11)
        worlds = set()
        for _ in range(6):
            observation, _ = env.reset()
            worlds.add(observation["beliefs"].tobytes())
        self.assertGreater(len(worlds), 1)  # different worlds, not one replayed
        _, info = env.reset(seed=RUNS + 1000)  # beyond the scenario's runs: still a world
        self.assertEqual(info["run"], RUNS + 1000)
        with self.assertRaises(TypeError):
            env.reset(seed=-1)

    def test_the_query_lets_a_python_planner_simulate_sensing(self):
        env = hazsim.Env(self.scenario, modality="vision", tau=3, run=1)
        _, info = env.reset()
        query = env.query
        simulator = query.observations
        self.assertIsNotNone(simulator)
        self.assertIsNotNone(env.start.observations)
        self.assertGreater(simulator.image_count, 0)
        pool = simulator.pool(query.current)
        self.assertGreater(len(pool), 0)
        for image in pool:
            truth = simulator.truth(image)
            self.assertAlmostEqual(float(truth.sum()), 1.0, places=12)
            outcomes = simulator.outcomes(image)
            self.assertAlmostEqual(sum(p for _, p in outcomes), 1.0, places=12)
            seen = simulator.observe(image, query.random)  # one of the beliefs its outcomes list
            self.assertTrue(any(np.allclose(seen, belief, atol=1e-9) for belief, _ in outcomes))
            self.assertIn(simulator.sample_danger(image, query.random), range(1, 6))
        self.assertIn(simulator.sample_image(query.current, query.random), pool)
        self.assertEqual(len(simulator.belief_model_outcomes(3)), len(simulator.belief_model_outcomes(3)))
        with self.assertRaises(IndexError):
            simulator.truth(simulator.image_count)
        with self.assertRaises(ValueError):
            simulator.belief_model_outcomes(6)
        env.step(info["actions"][0])
        with self.assertRaisesRegex(RuntimeError, "valid only during"):
            simulator.image_count  # noqa: B018 (the access is the test): the query's lease has ended

    def test_giving_up_strands_the_mission_and_reset_plays_it_again(self):
        env = hazsim.Env(self.scenario, modality="oracle", tau=4, run=2)
        first, _ = env.reset()
        _, reward, terminated, truncated, info = env.step(hazsim.NO_VERTEX)
        self.assertEqual((reward, terminated, truncated, info["end"]), (0.0, True, False, "stranded"))
        with self.assertRaisesRegex(RuntimeError, "ended"):
            env.step(0)
        again, info = env.reset(seed=2)
        self.assertEqual(info["run"], 2)
        self.assertEqual(first["current"], again["current"])  # the same run, the same world
        self.assertTrue(np.array_equal(first["beliefs"], again["beliefs"]))
        with self.assertRaisesRegex(ValueError, "no cell with modality 'VL-10'"):
            hazsim.Env(self.scenario, modality="VL-10", tau=2)


if __name__ == "__main__":
    unittest.main()
