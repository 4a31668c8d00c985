"""Planners written in Python: subclass Planner, then register_planner(name, factory, parameters)."""

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Optional, Sequence

from . import _hazsim


class Planner:
    """A planning policy, as hazsim's C++ Planner: the mission calls begin_mission(start) before
    each mission, next_vertex(query) at every vertex, and end_mission(outcome) at the end.

    next_vertex returns an out-neighbour of query.current (query.graph.out_neighbours), or
    hazsim.NO_VERTEX (or None) when it sees no way to an exit. The query and the start are valid
    only during the call; their arrays may be kept. One instance serves one mission at a time, and
    the factory makes one per thread, so keep state on the instance, never in globals.
    """

    def begin_mission(self, start):  # noqa: D102 (documented above)
        pass

    def next_vertex(self, query):  # noqa: D102
        raise NotImplementedError(f"{type(self).__name__} does not define next_vertex(query)")

    def end_mission(self, outcome):  # noqa: D102 (outcome: dict with end, steps, final_vertex)
        pass


@dataclass(frozen=True)
class Parameter:
    """A declared planner parameter: its type is the default's (bool, int, float or str)."""

    default: Any
    doc: str = ""
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    choices: Sequence[str] = field(default_factory=tuple)


@dataclass(frozen=True)
class _Declaration:  # what the C++ side reads
    name: str
    default: Any
    doc: str
    minimum: Optional[float]
    maximum: Optional[float]
    choices: Sequence[str]


def register_planner(name: str, factory: Callable[..., Planner], parameters: Optional[Mapping[str, Any]] = None,
                     description: str = "", metrics: Optional[Mapping[str, str]] = None) -> None:
    """Registers a Python planner under `name`, beside the C++ ones.

    factory(**parameters) makes one planner; it is called with every declared parameter, at the
    scenario's value or the default. `parameters` maps each name to its default or to a Parameter.
    A scenario's [[planners]] table names the planner and sets the parameters, checked as the C++
    planners' are (unknown keys, types, ranges). `metrics` maps per-run metric names to what they
    measure; the planner then defines report_metrics() returning one float per metric.
    """
    declarations = []
    for key, value in (parameters or {}).items():
        spec = value if isinstance(value, Parameter) else Parameter(default=value)
        declarations.append(_Declaration(key, spec.default, spec.doc, spec.minimum, spec.maximum, list(spec.choices)))
    _hazsim._register_planner(name, factory, declarations, description or f"Python planner {name}",
                              list((metrics or {}).items()))
