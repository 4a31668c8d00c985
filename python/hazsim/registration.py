"""hazsim's environments by id, as Gymnasium names environments: register_envs() registers
`hazsim/Escape-v0` (hazsim.Env) with Gymnasium when it is importable, else with hazsim's own
registry, and make(id, **kwargs) builds one either way. The version is hazsim.environment's
ESCAPE_VERSION: any change that can change an episode bumps it."""

from dataclasses import dataclass, field, replace
from typing import Optional

from .environment import ESCAPE_VERSION
from .spaces import GYMNASIUM, gymnasium

ESCAPE_ID = f"hazsim/Escape-v{ESCAPE_VERSION}"
# The default episode: the paper's scenario, vision, τ = 3 (any Env keyword overrides it).
ESCAPE_KWARGS = {"modality": "vision", "tau": 3}


@dataclass(frozen=True)
class EnvSpec:
    """What make() needs to build an environment again (gymnasium.envs.registration.EnvSpec's fields
    that hazsim uses)."""

    id: str
    entry_point: str
    kwargs: dict = field(default_factory=dict)
    nondeterministic: bool = False
    max_episode_steps: Optional[int] = None

    def make(self, **kwargs):
        """This environment again, its keywords updated by `kwargs`."""
        return make(self, **kwargs)


_REGISTRY: dict = {}


def register_envs() -> None:
    """Registers hazsim/Escape-v0 (calling it again changes nothing)."""
    entry_point = "hazsim.environment:Env"
    if GYMNASIUM:
        if ESCAPE_ID not in gymnasium.registry:
            gymnasium.register(id=ESCAPE_ID, entry_point=entry_point, kwargs=dict(ESCAPE_KWARGS))
    else:
        _REGISTRY.setdefault(ESCAPE_ID, EnvSpec(ESCAPE_ID, entry_point, dict(ESCAPE_KWARGS)))


def make(id, **kwargs):
    """The environment registered as `id` (or described by an EnvSpec), its keywords updated by `kwargs`."""
    if GYMNASIUM:
        return gymnasium.make(id, **kwargs)
    if isinstance(id, EnvSpec):
        spec = id
    elif id in _REGISTRY:
        spec = _REGISTRY[id]
    else:
        known = ", ".join(sorted(_REGISTRY)) or "none: call hazsim.register_envs() first"
        raise KeyError(f"no environment '{id}' is registered (registered: {known})")
    from .environment import Env

    arguments = {**spec.kwargs, **kwargs}
    env = Env(**arguments)
    env.spec = replace(spec, kwargs=arguments)
    return env
