"""hazsim.Env: one mission of a scenario's cell as a Gymnasium environment.

An episode is a run of the cell (modality, τ): reset(seed=k) plays run k, the world the sweep's
run k meets, and reset() without a seed plays the next run of the stream the last seed started
(run, run + 1, …), so a training loop meets a fresh world every episode and replays none. The
engine's own mission loop (MissionStepper) steps it, so run r stepped with a planner's choices is
that planner's run r of the sweep, event for event. docs/python.md gives the whole contract.
"""

from pathlib import Path
from typing import Optional

import numpy as np

from . import _hazsim
from .spaces import GYMNASIUM, Discrete, gymnasium, mission_observation_space, seeded_generator

ESCAPE_VERSION = 0  # hazsim/Escape-v<N>: bumped by any change that can change an episode (tests/python)


def home() -> Path:
    """hazsim's home: the checkout, or share/hazsim of an install (its scenarios/, analysis/, docs/)."""
    return Path(_hazsim._home_directory())


def paper_scenario() -> Path:
    """The paper's scenario, scenarios/iros22.toml in hazsim's home."""
    return home() / "scenarios" / "iros22.toml"


def mission_scenario(scenario, files: Optional[dict]):
    """A Scenario as given, or read from a path (None: the paper's)."""
    if isinstance(scenario, _hazsim.Scenario):
        return scenario
    from .running import load_scenario  # running imports pandas; only a path needs it

    return load_scenario(paper_scenario() if scenario is None else scenario, files=files)


def checked_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise TypeError(f"a seed is a non-negative integer (it names a run), not {seed!r}")
    return int(seed)


_Base = gymnasium.Env if GYMNASIUM else object


class Env(_Base):
    """Run `run` of the cell (modality, τ) of `scenario` (a Scenario, a scenario file, or None for
    the paper's), stepped by hand.

    Actions are vertex indices (Discrete(V)); info["action_mask"] flags the legal ones, the
    out-neighbours of where the team stands that it does not know are closed, and None or
    hazsim.NO_VERTEX gives up. Another action is refused — the mission is left as it was and
    info["refused"] says why — or, with illegal_actions="raise", a ValueError.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 4}
    spec = None  # set by hazsim.make / gymnasium.make

    def __init__(self, scenario=None, *, modality: str, tau: int, run: int = 0, planner: Optional[str] = None,
                 render_mode: Optional[str] = None, illegal_actions: str = "refuse", files: Optional[dict] = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode '{render_mode}' is not one of {self.metadata['render_modes']}")
        if illegal_actions not in ("refuse", "raise"):
            raise ValueError(f"illegal_actions is 'refuse' or 'raise', not '{illegal_actions}'")
        self.scenario = mission_scenario(scenario, files)
        self._mission = _hazsim._MissionEnv(self.scenario, modality, tau, planner)
        self.render_mode = render_mode
        self.illegal_actions = illegal_actions
        self._next_run = checked_seed(run)
        graph = self.scenario.graph
        self.vertex_ids = graph.ids  # index → the map's id: records and traces name vertices by id
        vertices = self._mission.vertex_count
        self.observation_space = mission_observation_space(vertices, self._mission.step_cap)
        self.action_space = Discrete(vertices)
        self._np_random = None
        self._np_random_seed = None
        self._path = []  # the vertices entered so far, for render()
        self._renderer = None

    # Seeding, as gymnasium.Env does it (inherited when Gymnasium is there).
    if not GYMNASIUM:
        @property
        def np_random(self) -> np.random.Generator:
            """The environment's generator for an agent's own randomness (hazsim's worlds come from the
            run, never from it): seeded by reset(seed=…), else from the operating system's entropy."""
            if self._np_random is None:
                self._seed_np_random(None)
            return self._np_random

        @np_random.setter
        def np_random(self, generator: np.random.Generator):
            self._np_random = generator

        @property
        def np_random_seed(self) -> int:
            if self._np_random_seed is None:
                self._seed_np_random(None)
            return self._np_random_seed

        @property
        def unwrapped(self):
            return self

        def _seed_np_random(self, seed):
            self._np_random, self._np_random_seed = seeded_generator(seed)

        def __enter__(self):
            return self

        def __exit__(self, *args):
            self.close()
            return False

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts run `seed` (any non-negative integer; options={"run": r} says the same), else the
        next run of the stream, and runs to the first decision: (observation, info)."""
        unknown = set(options or {}) - {"run"}
        if unknown:
            raise ValueError(f"reset: unknown option(s) {', '.join(sorted(unknown))} (the one option is 'run')")
        if seed is not None:
            seed = checked_seed(seed)
        if GYMNASIUM:
            super().reset(seed=seed)
        elif seed is not None:
            self._seed_np_random(seed)
        run = seed if seed is not None else checked_seed(options["run"]) if options and "run" in options \
            else self._next_run
        self._mission.start(run)
        self._next_run = run + 1
        observation = self._observation()
        self._path = [int(observation["current"])]
        if self.render_mode == "human":
            self.render()
        return observation, self._info(observation)

    def step(self, action):
        """Walks to `action` and runs to the next decision: (observation, reward, terminated,
        truncated, info). reward is 1 when the step ends the mission at an exit alive, else 0;
        terminated when the mission ended (exit, danger, stranded, trapped), truncated at the step cap."""
        if action is None:
            action = _hazsim.NO_VERTEX
        elif isinstance(action, (int, np.integer)) and not isinstance(action, bool):
            action = int(action)
        elif isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
            action = int(action)
        else:
            raise TypeError(f"an action is a vertex index (an integer) or None, not {action!r}")
        refusal = self._mission.step(action)
        if refusal is not None and self.illegal_actions == "raise":
            raise ValueError(refusal)
        observation = self._observation()
        info = self._info(observation)
        if refusal is not None:
            info["refused"] = refusal
            return observation, 0.0, False, False, info
        self._path.append(int(observation["current"]))
        end = self._mission.end
        if self.render_mode == "human":
            self.render()
        return observation, 1.0 if end == "exit" else 0.0, end is not None and end != "step-cap", end == "step-cap", info

    def render(self):
        """rgb_array: the map as an H × W × 3 uint8 image (ŝ per vertex, what is observed, the path
        so far, the exits); human: the same in a matplotlib window. None without a render_mode."""
        if self.render_mode is None:
            return None
        from .rendering import MissionRenderer  # matplotlib only when drawing

        if self._renderer is None:
            self._renderer = MissionRenderer(self.scenario.graph, human=self.render_mode == "human",
                                             fps=self.metadata["render_fps"])
        observation = self._mission.observation() if self._path else None
        cell = self._mission.cell
        title = f"{self.scenario.name} · run {self._mission.run} · {cell['modality']} · τ = {cell['tau']}"
        return self._renderer.draw(observation, self._path, self._mission.end, title)

    def close(self):
        """Closes the render window, if any (calling it twice is fine)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # What planners and hand-written loops use beside the Gymnasium calls.
    @property
    def start(self):
        """The mission's MissionStart (for a planner's begin_mission), valid until the next reset."""
        return self._mission.start_view()

    @property
    def query(self):
        """The pending decision's Query (for a planner's next_vertex), valid until the next step."""
        return self._mission.query_view()

    def actions(self) -> list:
        """The legal actions now (info["actions"]): none once the mission has ended."""
        return self._mission.actions()

    @property
    def run(self) -> int:
        return self._mission.run

    @property
    def cell(self) -> dict:
        return self._mission.cell

    @property
    def record(self):
        """The mission's record once it has ended (the fields of Scenario.replay), else None."""
        return self._mission.record

    def _observation(self) -> dict:
        observation = self._mission.observation()
        observation["current"] = observation["current"][()]  # a numpy int64, as Discrete holds
        return observation

    def _info(self, observation: dict) -> dict:
        mask = self._mission.action_mask()
        actions = np.flatnonzero(mask).tolist()  # the mask's actions, in increasing index
        current = int(observation["current"])
        info = {"run": self._mission.run, "actions": actions, "action_mask": mask,
                "current_id": self.vertex_ids[current], "action_ids": [self.vertex_ids[v] for v in actions],
                "danger": self._mission.danger}
        if self._mission.finished:
            info["end"] = self._mission.end
            info["record"] = self._mission.record
        return info

    def __repr__(self):
        cell = self._mission.cell
        return f"<hazsim.Env {self.scenario.name}: {cell['modality']}, τ = {cell['tau']}, run {self._mission.run}>"
