"""The results of a sweep (results.h5, summary.csv) as pandas DataFrames."""

import os
import shutil
import weakref
from pathlib import Path

import pandas

from . import _hazsim


def read_csv(path) -> pandas.DataFrame:
    """A CSV file hazsim wrote, its reals exactly as written: hazsim writes the shortest text that
    reads back as the same double, and pandas' default parser is not correctly rounded (one value
    in seven came back one unit in the last place off), so its numbers would differ from h5py's."""
    return pandas.read_csv(path, keep_default_na=False, float_precision="round_trip")


class Results:
    """A finished sweep's results: `path` is its results.h5, `directory` where it lies."""

    def __init__(self, path, temporary=False):
        path = Path(path)
        self.path = path / "results.h5" if path.is_dir() else path
        if not self.path.is_file():
            raise _hazsim.InputError(f"{self.path}: no such results file")
        self.directory = self.path.parent
        if temporary:  # a sweep with out=None: its directory goes with this object
            self._cleanup = weakref.finalize(self, shutil.rmtree, str(self.directory), ignore_errors=True)

    def summary(self) -> pandas.DataFrame:
        """One row per cell, the columns of summary.csv (read from the summary beside results.h5,
        or made from results.h5 itself when there is none)."""
        csv = self.directory / "summary.csv"
        if csv.is_file():
            return read_csv(csv)
        return pandas.DataFrame(_hazsim._read_summary(str(self.path)))

    def records(self) -> pandas.DataFrame:
        """One row per (cell, run), cell by cell: every field of every mission's record, the
        cell's planner, modality and τ, and the planners' per-run metrics (NaN in cells whose
        planner does not declare the metric). Run r is the same world in every cell and in every
        sweep of the same scenario and seed, so two sweeps pair on the column `run`."""
        return pandas.DataFrame(_hazsim._read_run_records(str(self.path)))

    def __repr__(self):
        return f"<hazsim.Results {self.path}>"

    def __fspath__(self):
        return os.fspath(self.path)


def open_results(path) -> Results:
    """The results of an earlier sweep: its results.h5, or the directory holding it."""
    return Results(path)
