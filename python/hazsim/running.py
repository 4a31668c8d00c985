"""Reading scenarios and running sweeps and studies: the calls `hazsim sweep` and `hazsim study` make."""

import tempfile
import tomllib
from pathlib import Path
from typing import Callable, Iterable, Optional, Union

import pandas

from . import _hazsim
from .results import Results
from .results import read_csv as _read_csv


def load_scenario(path, files: Optional[dict] = None, **overrides) -> _hazsim.Scenario:
    """Reads a scenario file, with any of its top-level keys replaced by `overrides`, in the
    shape of the TOML file: runs=100, taus=[1, 2], sensing_range=2,
    planners=[{"name": "risk-aware", "modalities": ["VL-10"], "epsilon": 1e-6}].

    `files` may name the input files as the command line's options do: dataset, language_cache,
    vision_cache, tempering. A problem is a hazsim.InputError with the CLI's one-line message.
    """
    files = dict(files or {})
    scenario = _hazsim._load_scenario(str(path), overrides, files)
    scenario._overrides = dict(overrides)
    scenario._files = files
    return scenario


def scenario_text(path, **overrides) -> str:
    """The TOML text load_scenario(path, **overrides) reads: the file with the overrides set."""
    return _hazsim._scenario_text(str(path), overrides)


def _planner_tables(scenario, planners: Iterable[Union[str, dict]]) -> list:
    """The [[planners]] tables for sweep(planners=...): labels pick the scenario's own tables,
    dicts are new tables."""
    own = tomllib.loads(scenario.text).get("planners", [])
    by_label = {table.get("label", table.get("name")): table for table in own}
    tables = []
    for planner in planners:
        if isinstance(planner, dict):
            tables.append(planner)
        elif planner in by_label:
            tables.append(by_label[planner])
        else:
            raise _hazsim.UsageError(f"planners: the scenario has no planner labelled '{planner}' "
                                     f"(it has: {', '.join(by_label)})")
    return tables


def sweep(scenario, runs: Optional[int] = None, threads: Optional[int] = None, planners=None, out=None, *,
          resume: bool = False, restart: bool = False, reuse: bool = False, block_runs: int = 0,
          progress: Optional[Callable[[int, int, float], None]] = None) -> Results:
    """Runs every (planner, modality, τ) cell of `scenario` (a Scenario or a file) and returns
    its Results.

    runs replaces the scenario's run count; planners keeps only the planners with these labels (or
    gives new [[planners]] tables as dicts); out is the output directory (default: a temporary one
    that goes with the Results). resume, restart, reuse and block_runs are `hazsim sweep`'s
    --resume, --restart, --reuse and --block-runs; progress(runs_done, runs_total, seconds) is
    called after every block. The results are the same bytes on any number of threads.
    """
    if not isinstance(scenario, _hazsim.Scenario):
        scenario = load_scenario(scenario)
    if runs is not None or planners is not None:
        overrides = dict(getattr(scenario, "_overrides", {}))
        if runs is not None:
            overrides["runs"] = runs
        if planners is not None:
            overrides["planners"] = _planner_tables(scenario, planners)
        scenario = load_scenario(scenario.file, getattr(scenario, "_files", None), **overrides)
    temporary = out is None
    directory = Path(tempfile.mkdtemp(prefix="hazsim-sweep-")) if temporary else Path(out)
    outcome = _hazsim._sweep(scenario, str(directory), threads, resume, restart, reuse, block_runs, progress)
    return Results(outcome["results"], temporary=temporary)


class Study:
    """A finished study or leaderboard: its tables as DataFrames and, for a study, each sweep's Results."""

    def __init__(self, outcome: dict):
        self.kind = outcome["kind"]
        self._outcome = outcome
        self.markdown = Path(outcome["markdown"])

    def table(self) -> pandas.DataFrame:
        """study.csv (a study) or leaderboard.csv (a leaderboard)."""
        return _read_csv(self._outcome["study_csv" if self.kind == "study" else "csv"])

    def gains(self) -> pandas.DataFrame:
        """study_gains.csv."""
        return _read_csv(self._outcome["gains_csv"])

    def claims(self) -> pandas.DataFrame:
        """study_claims.csv."""
        return _read_csv(self._outcome["claims_csv"])

    def sweeps(self) -> list:
        """The Results of every scenario × variant, in the study's order."""
        return [Results(directory) for directory in self._outcome.get("sweeps", [])]


def study(path, out=None, threads: Optional[int] = None, restart: bool = False, *, runs: Optional[int] = None,
          count: Optional[int] = None, files: Optional[dict] = None, precision: Optional[float] = None,
          max_runs: Optional[int] = None, compare=()) -> Study:
    """Runs (or continues) the family or leaderboard file `path` as `hazsim study` does, with the
    Python planners registered so far; out defaults to <results>/<name> as on the command line
    (`$HAZSIM_RESULTS`, else results/ beside hazsim's sources). precision, max_runs and compare
    (a list of "A=B" or "baseline") are `hazsim study`'s --precision, --max-runs and --compare:
    every scenario of the study gets them as its keys (docs/semantics.md §6.4, §6.5)."""
    out = "" if out is None else str(out)
    return Study(_hazsim._study(str(path), out, threads, restart, dict(files or {}), runs, count, precision,
                                max_runs, list(compare)))
