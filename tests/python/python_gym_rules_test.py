"""hazsim.Env and hazsim.VectorEnv against Gymnasium's rules. Gymnasium is not installable here (no
package index, not in Debian), so every rule its check_env applies, and PettingZoo's seed test, is
written out below and run against hazsim's environments: the spaces, the reset and step return
types, what seeding must and must not change, determinism, truncation at the step cap, rendering,
closing, registration. Run with Gymnasium importable, the same tests check gymnasium.spaces."""

import copy
import inspect
import os
import subprocess
import tempfile
import unittest

import numpy as np

import hazsim
from hazsim import spaces

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
MODALITIES = ["no-sensor", "vision", "oracle"]


def equivalent(a, b) -> bool:
    """Gymnasium's data equivalence, exactly: the same types, dict keys, sequence lengths, array
    shapes and dtypes, and equal values."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(equivalent(a[key], b[key]) for key in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(equivalent(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and a.dtype == b.dtype and bool(np.all(a == b))
    return a == b


def leaves(space, value, key=""):
    """(name, subspace, value) for every leaf of a Dict space and its value."""
    if isinstance(space, spaces.Dict):
        for name, subspace in space.spaces.items():
            yield from leaves(subspace, value[name], f"{key}.{name}" if key else name)
    else:
        yield key, space, value


def masked_action(env, info):
    """A legal action drawn by the action space's own sampler, from the info's mask."""
    mask = info["action_mask"]
    return env.action_space.sample(mask) if mask.any() else hazsim.NO_VERTEX


class GymnasiumRules(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        vision = os.path.join(cls.directory.name, "vision_cache.h5")
        made = subprocess.run([HAZSIM, "perceive", "vision", "--out", vision], capture_output=True, text=True)
        assert made.returncode == 0, made.stderr
        cls.files = {"vision_cache": vision}
        cls.scenario = hazsim.load_scenario(os.path.join(ROOT, "scenarios", "iros22.toml"), files=cls.files, runs=20,
                                            planners=[{"name": "risk-aware", "modalities": MODALITIES}])
        hazsim.register_envs()

    def make(self, **kwargs):
        return hazsim.Env(self.scenario, **({"modality": "vision", "tau": 3} | kwargs))

    def check_output_types(self, env, observation, info):
        """The passive checker: the observation in its space, leaf by leaf of the space's dtype; the info a dict."""
        self.assertIn(observation, env.observation_space)
        for name, space, value in leaves(env.observation_space, observation):
            self.assertIn(value, space, name)
            if isinstance(space, spaces.Discrete):
                self.assertIsInstance(value, (int, np.int64), name)
            else:
                self.assertIsInstance(value, np.ndarray, name)
                self.assertEqual(value.dtype, space.dtype, name)
                self.assertEqual(value.shape, space.shape, name)
        self.assertIsInstance(info, dict)

    def test_the_spaces_are_spaces_with_finite_bounds(self):
        env = self.make()
        self.assertIsInstance(env.observation_space, spaces.Space)
        self.assertIsInstance(env.action_space, spaces.Discrete)
        self.assertEqual(env.action_space.n, len(self.scenario.graph))
        for name, space, _ in leaves(env.observation_space, env.observation_space.sample()):
            if isinstance(space, spaces.Box):
                self.assertTrue(np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high)), name)
        self.assertIn(env.observation_space.sample(), env.observation_space)  # the sampler stays inside
        if not spaces.GYMNASIUM:
            self.assertFalse(hasattr(env, "seed"))  # the deprecated seed() is not offered

    def test_reset_returns_an_observation_in_the_space_and_an_info_dict(self):
        env = self.make()
        result = env.reset()
        self.assertIsInstance(result, tuple)
        self.assertEqual(len(result), 2)
        self.check_output_types(env, *result)
        self.assertIsNone(inspect.signature(env.reset).parameters["seed"].default)
        self.assertNotIn("return_info", inspect.signature(env.reset).parameters)
        env.reset(options={})  # options are accepted

    def test_reset_with_a_seed_is_deterministic_and_seeds_np_random(self):
        env = self.make()
        first, _ = env.reset(seed=123)
        self.assertIsNotNone(env.unwrapped._np_random)
        generator = copy.deepcopy(env.unwrapped._np_random)
        after, _ = env.reset()
        again, _ = env.reset(seed=123)
        after_again, _ = env.reset()
        self.assertTrue(equivalent(first, again))
        self.assertTrue(equivalent(after, after_again))  # reset() after a seed continues its stream
        self.assertFalse(equivalent(first, after) and equivalent(after, env.reset(seed=124)[0]))
        env.reset(seed=123)
        self.assertEqual(generator.bit_generator.state, env.unwrapped._np_random.bit_generator.state)
        env.reset(seed=456)
        self.assertNotEqual(generator.bit_generator.state, env.unwrapped._np_random.bit_generator.state)
        for bad in (-1, 1.5, "7", True):
            with self.assertRaises(TypeError):
                env.reset(seed=bad)
        with self.assertRaisesRegex(ValueError, "unknown option"):
            env.reset(options={"difficulty": 3})

    def test_a_seed_is_the_world_of_that_run_of_a_sweep(self):
        env = self.make(modality="oracle", tau=3)
        records = hazsim.sweep(self.scenario, threads=1, planners=[{"name": "risk-aware", "modalities": ["oracle"]}])
        swept = records.records()
        for run in (0, 7, 19):
            env.reset(seed=run)
            planner = hazsim.make_planner("risk-aware")
            planner.begin_mission(env.start)
            done = False
            while not done:
                *_, terminated, truncated, info = env.step(planner.next_vertex(env.query))
                done = terminated or truncated
            row = swept[(swept.tau == 3) & (swept.run == run)].iloc[0]
            self.assertEqual((info["record"]["steps"], info["record"]["end"]), (row.steps, row.end))

    def test_step_returns_the_five_tuple_and_is_deterministic(self):
        env = self.make()
        env.action_space.seed(123)
        action = env.action_space.sample()  # any action of the space, legal or not
        env.reset(seed=123)
        first = env.step(action)
        generator = copy.deepcopy(env.unwrapped._np_random)
        env.reset(seed=123)
        second = env.step(action)
        self.assertEqual(generator.bit_generator.state, env.unwrapped._np_random.bit_generator.state)
        self.assertEqual(len(first), 5)
        observation, reward, terminated, truncated, info = first
        self.check_output_types(env, observation, info)
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertIsInstance(truncated, bool)
        self.assertFalse(first[3] or second[3])  # no truncation after one step
        for a, b in zip(first, second):
            self.assertTrue(equivalent(a, b))

    def test_every_step_of_whole_episodes_keeps_the_rules(self):
        env = self.make()
        env.action_space.seed(5)
        ends = set()
        for episode in range(6):
            observation, info = env.reset(seed=episode) if episode == 0 else env.reset()
            self.check_output_types(env, observation, info)
            done, rewards = False, []
            while not done:
                observation, reward, terminated, truncated, info = env.step(masked_action(env, info))
                self.check_output_types(env, observation, info)
                self.assertNotIn("refused", info)  # a masked action is always legal
                rewards.append(reward)
                done = terminated or truncated
            ends.add(info["end"])
            self.assertEqual(sum(rewards), 1.0 if info["end"] == "exit" else 0.0)  # 1 at the end alive, else 0
            self.assertEqual(info["run"], episode)
        self.assertGreater(len(ends), 1)

    def test_truncation_at_the_step_cap_and_termination_otherwise(self):
        capped = hazsim.load_scenario(os.path.join(ROOT, "scenarios", "iros22.toml"), files=self.files, runs=5,
                                      step_cap=3, taus=[5], planners=[{"name": "risk-aware", "modalities": ["oracle"]}])
        env = hazsim.Env(capped, modality="oracle", tau=5)  # τ = 5: every entry survives
        observation, info = env.reset(seed=0)
        start = int(observation["current"])
        outcomes = []
        for step in range(3):  # back and forth: never an exit
            target = info["actions"][0] if step % 2 == 0 else start
            self.assertFalse(self.scenario.graph.is_exit(target))
            observation, reward, terminated, truncated, info = env.step(target)
            outcomes.append((reward, terminated, truncated))
        self.assertEqual(outcomes, [(0.0, False, False), (0.0, False, False), (0.0, False, True)])
        self.assertEqual(info["end"], "step-cap")
        with self.assertRaisesRegex(RuntimeError, "ended"):
            env.step(start)
        env.reset(seed=0)
        _, reward, terminated, truncated, info = env.step(None)  # giving up terminates
        self.assertEqual((reward, terminated, truncated, info["end"]), (0.0, True, False, "stranded"))

    def test_two_environments_with_one_seed_play_the_same_episodes(self):
        """PettingZoo's seed test for one agent: two instances, one seed, action samplers seeded alike,
        several episodes through resets without a seed: every output equal."""
        trajectories = []
        for _ in range(2):
            env = self.make()
            env.action_space.seed(42)
            outputs = [env.reset(seed=42)]
            for _ in range(120):
                result = env.step(masked_action(env, outputs[-1][-1]))
                outputs.append(result)
                if result[2] or result[3]:
                    outputs.append(env.reset())
            trajectories.append(outputs)
        self.assertTrue(equivalent(trajectories[0], trajectories[1]))
        unseeded = self.make()
        self.assertFalse(equivalent(unseeded.reset(seed=43)[0], trajectories[0][0][0]))

    def test_rendering_in_every_declared_mode_and_closing_twice(self):
        self.assertIsInstance(hazsim.Env.metadata["render_modes"], list)
        self.assertIsInstance(hazsim.Env.metadata["render_fps"], int)
        env = hazsim.make(hazsim.ESCAPE_ID, scenario=self.scenario)
        self.assertIsNone(env.render_mode)
        for mode in env.metadata["render_modes"]:
            made = env.spec.make(render_mode=mode)
            made.reset()
            frame = made.render()
            if mode == "rgb_array":
                self.assertIsInstance(frame, np.ndarray)
                self.assertEqual(frame.dtype, np.uint8)
                self.assertEqual((frame.ndim, frame.shape[2]), (3, 3))
                self.assertGreater(len(np.unique(frame.reshape(-1, 3), axis=0)), 10)  # a drawing, not a blank
                made.step(masked_action(made, made.reset(seed=1)[1]))
                self.assertFalse(np.array_equal(frame, made.render()))  # the next step draws something else
            else:
                self.assertIsNone(frame)
            made.close()
            made.close()
        with self.assertRaisesRegex(ValueError, "render_mode"):
            self.make(render_mode="ascii")

    def test_registration_names_the_versioned_escape_environment(self):
        hazsim.register_envs()  # again: changes nothing
        self.assertEqual(hazsim.ESCAPE_ID, f"hazsim/Escape-v{hazsim.ESCAPE_VERSION}")
        env = hazsim.make(hazsim.ESCAPE_ID, scenario=self.scenario, tau=2)
        self.assertEqual(env.spec.id, hazsim.ESCAPE_ID)
        self.assertEqual((env.cell["modality"], env.cell["tau"]), ("vision", 2))  # the spec's defaults, overridden
        self.assertFalse(env.spec.nondeterministic)
        self.assertIs(env.unwrapped, env)
        self.assertTrue(equivalent(env.spec.make().reset(seed=3)[0], env.reset(seed=3)[0]))
        with self.assertRaises(Exception):
            hazsim.make("hazsim/Escape-v999")


class VectorRules(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scenario = hazsim.load_scenario(os.path.join(ROOT, "scenarios", "iros22.toml"), runs=20,
                                            planners=[{"name": "risk-aware", "modalities": ["no-sensor", "oracle"]}])

    def test_each_mission_is_the_env_of_its_run_and_restarts_at_the_next_step(self):
        n = 3
        vector = hazsim.VectorEnv(self.scenario, n, modality="no-sensor", tau=3)
        singles = [hazsim.Env(self.scenario, modality="no-sensor", tau=3) for _ in range(n)]
        observation, info = vector.reset(seed=10)
        self.assertIn(observation, vector.observation_space)
        self.assertEqual(info["run"].tolist(), [10, 11, 12])
        single_outputs = [env.reset(seed=10 + i) for i, env in enumerate(singles)]
        ended = [False] * n
        restarts = 0
        choices = np.random.default_rng(7)
        for _ in range(400):
            actions = np.array([choices.choice(np.flatnonzero(mask)) if mask.any() else hazsim.NO_VERTEX
                                for mask in info["action_mask"]])
            observation, reward, terminated, truncated, info = vector.step(actions)
            self.assertIn(observation, vector.observation_space)
            for i, env in enumerate(singles):
                if ended[i]:  # next-step autoreset: the mission's next run, its action ignored
                    single = env.reset(seed=single_outputs[i][-1]["run"] + n)
                    expected_reward, expected_terminated, expected_truncated = 0.0, False, False
                    restarts += 1
                else:
                    single = env.step(int(actions[i]))
                    expected_reward, expected_terminated, expected_truncated = single[1:4]
                single_observation, single_info = single[0], single[-1]
                for key in single_observation:
                    self.assertTrue(np.array_equal(observation[key][i], single_observation[key]), (key, i))
                self.assertTrue(np.array_equal(info["action_mask"][i], single_info["action_mask"]))
                self.assertEqual((reward[i], terminated[i], truncated[i]),
                                 (expected_reward, expected_terminated, expected_truncated))
                self.assertEqual(info["run"][i], single_info["run"])
                single_outputs[i] = single
                ended[i] = bool(terminated[i] or truncated[i])
        self.assertGreater(restarts, n)  # several episodes each, not one

    def test_refused_actions_and_bad_batches(self):
        vector = hazsim.VectorEnv(self.scenario, 2, modality="oracle", tau=3)
        observation, info = vector.reset(seed=0)
        current = observation["current"]
        observation_after, _, _, _, info = vector.step(current)  # staying put is no action
        self.assertTrue(info["refused"].all())
        self.assertTrue(np.array_equal(observation_after["current"], current))
        with self.assertRaisesRegex(ValueError, "one action per mission"):
            vector.step([0, 0, 0])
        with self.assertRaisesRegex(ValueError, "at least one mission"):
            hazsim.VectorEnv(self.scenario, 0, modality="oracle", tau=3)
        self.assertEqual(vector.action_space.shape, (2,))
        self.assertEqual(vector.single_action_space.n, len(self.scenario.graph))


if __name__ == "__main__":
    unittest.main()
