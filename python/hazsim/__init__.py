"""hazsim from Python: scenarios, sweeps and their results, planners written in Python, and a
mission stepped by hand. docs/python.md is the guide; every function calls the same library as the
`hazsim` command line, so a sweep from Python and one from the shell give the same bytes.

    import hazsim
    scenario = hazsim.load_scenario("scenarios/iros22.toml", runs=100)
    results = hazsim.sweep(scenario)
    results.summary()      # a pandas DataFrame: the columns of summary.csv
    results.records()      # one row per (cell, run)
"""

from ._hazsim import (  # noqa: F401 (re-exported)
    NO_VERTEX,
    Graph,
    InputError,
    MissionStart,
    PlannerError,
    PlannerHandle,
    Query,
    RandomStream,
    Scenario,
    UsageError,
    __version__,
    git_revision,
    load_plugin,
    make_planner,
    planner_info,
    planner_names,
)
from .environment import ESCAPE_VERSION, Env, home  # noqa: F401
from .planning import Parameter, Planner, register_planner  # noqa: F401
from .registration import ESCAPE_ID, EnvSpec, make, register_envs  # noqa: F401
from .results import Results, open_results, read_csv  # noqa: F401
from .running import Study, load_scenario, scenario_text, study, sweep  # noqa: F401
from .vector import VectorEnv  # noqa: F401

__all__ = [
    "ESCAPE_ID", "ESCAPE_VERSION", "NO_VERTEX", "Env", "EnvSpec", "Graph", "InputError", "MissionStart", "Parameter",
    "Planner", "PlannerError", "PlannerHandle", "Query", "RandomStream", "Results", "Scenario", "Study", "UsageError",
    "VectorEnv", "home", "load_plugin", "load_scenario", "make", "make_planner", "open_results", "planner_info",
    "planner_names", "read_csv", "register_envs", "register_planner", "scenario_text", "study", "sweep",
]
