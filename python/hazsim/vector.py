"""hazsim.VectorEnv: n missions of one cell stepped in C++ in one call (Gymnasium's vector API).

Mission i plays runs r + i, r + i + n, r + i + 2n, … (r: the seed, else `run`): the n missions
never meet the same world. A mission that ends at a step starts its next run at the following
step, whose action for it is ignored (Gymnasium's "next step" autoreset). Actions are vertex
indices, one per mission; info["action_mask"] (n × V) flags the legal ones, hazsim.NO_VERTEX gives
up, and any other action is refused (info["refused"][i]; the mission is left as it was).
"""

from typing import Optional

import numpy as np

from . import _hazsim
from .environment import checked_seed, mission_scenario
from .spaces import GYMNASIUM, Discrete, MultiDiscrete, gymnasium, mission_observation_space, seeded_generator

_Base = gymnasium.vector.VectorEnv if GYMNASIUM else object


class VectorEnv(_Base):
    """num_envs missions of the cell (modality, τ) of `scenario` (a Scenario, a file, or None: the paper's)."""

    metadata = {"autoreset_mode": "NextStep", "render_modes": []}
    spec = None
    render_mode = None

    def __init__(self, scenario=None, num_envs: int = 1, *, modality: str, tau: int, run: int = 0,
                 planner: Optional[str] = None, files: Optional[dict] = None):
        self.scenario = mission_scenario(scenario, files)
        self._missions = _hazsim._VectorEnv(self.scenario, modality, tau, planner, int(num_envs))
        self.num_envs = int(num_envs)
        vertices, step_cap = self._missions.vertex_count, self._missions.step_cap
        self.vertex_ids = self.scenario.graph.ids
        self.single_observation_space = mission_observation_space(vertices, step_cap)
        self.single_action_space = Discrete(vertices)
        self.observation_space = mission_observation_space(vertices, step_cap, batch=self.num_envs)
        self.action_space = MultiDiscrete([vertices] * self.num_envs)
        self._first_run = checked_seed(run)
        self._np_random = None
        self._np_random_seed = None
        self.closed = False

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts mission i at run seed + i (without a seed: `run` + i the first time, then each
        mission's next run of its stream): (observation, info), batched."""
        if options:
            raise ValueError(f"reset: unknown option(s) {', '.join(sorted(options))} (VectorEnv takes none)")
        if seed is not None:
            seed = checked_seed(seed)
            self._np_random, self._np_random_seed = seeded_generator(seed)
            runs = [seed + i for i in range(self.num_envs)]
        elif not self._missions.started:
            runs = [self._first_run + i for i in range(self.num_envs)]
        else:
            runs = [run + self.num_envs for run in self._missions.runs]
        return self._missions.reset(runs)

    def step(self, actions):
        """One step of every mission: (observation, reward, terminated, truncated, info), batched."""
        return self._missions.step(np.asarray(actions, dtype=np.int64))

    @property
    def np_random(self) -> np.random.Generator:
        if self._np_random is None:
            self._np_random, self._np_random_seed = seeded_generator()
        return self._np_random

    @property
    def unwrapped(self):
        return self

    def render(self):
        return None

    def close(self, **kwargs):
        self.closed = True

    def __repr__(self):
        cell = self._missions.cell
        return f"<hazsim.VectorEnv {self.scenario.name}: {self.num_envs} × ({cell['modality']}, τ = {cell['tau']})>"
