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
    Env,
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
from .planning import Parameter, Planner, register_planner  # noqa: F401
from .results import Results, open_results, read_csv  # noqa: F401
from .running import Study, load_scenario, scenario_text, study, sweep  # noqa: F401

__all__ = [
    "NO_VERTEX", "Env", "Graph", "InputError", "MissionStart", "Parameter", "Planner", "PlannerError",
    "PlannerHandle", "Query", "RandomStream", "Results", "Scenario", "Study", "UsageError", "load_plugin",
    "load_scenario", "make_planner", "open_results", "planner_info", "planner_names", "read_csv",
    "register_planner", "scenario_text", "study", "sweep",
]
