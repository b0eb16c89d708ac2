"""Small pieces every part of the recording uses: the timeline, entity names, scalar series.

rerun is imported lazily by the functions that need it (importing slipmj stays cheap: the
recording is optional work at the end of a run).
"""

from __future__ import annotations

import contextlib
import math
import re
import sys
from collections.abc import Iterator
from typing import Any

import numpy as np

APP_ID = "slipmj"
TIMELINE = "sim_time"
"""The one timeline: simulated time [s] (stored by Rerun as integer nanoseconds)."""


class _NoPandas:
    """A ``sys.meta_path`` finder that refuses ``pandas`` (ModuleNotFoundError, as if it were
    not installed). Not ``sys.modules["pandas"] = None``: Cython's import (pyarrow's) takes
    that None for the module and fails later with an AttributeError that rerun swallows,
    dropping the value being logged."""

    def find_spec(self, name: str, path=None, target=None):
        if name == "pandas" or name.startswith("pandas."):
            raise ModuleNotFoundError(f"No module named {name!r} (not used here)", name=name)
        return None


@contextlib.contextmanager
def pandas_probe_skipped() -> Iterator[None]:
    """While writing a recording from a process that does not use pandas (the CLI), keep
    pyarrow from importing it (~0.3-0.6 s of a short run's start-up, issue 14).

    pyarrow probes for pandas on its first conversion of a numpy array (``pa.array``:
    every component rerun logs; its Cython ``_PandasAPIShim``), and its C++ sequence
    converter tries ``import pandas`` on each conversion until that succeeds. With pandas
    refused (:class:`_NoPandas`) pyarrow takes its no-pandas path, which converts the numpy
    and plain Python data rerun hands it the same way (the recording's content is the same:
    tests/test_startup_recording.py). After the block pandas imports normally again, and
    pyarrow's shim retries the import wherever it really needs pandas (``to_pandas``,
    ``from_pandas``); it does not retry its ``is_series``-style checks, so a pandas object
    given to ``pa.array`` later in the same process, before any of those, would be converted
    as a plain sequence: hence only for a process that then ends (the CLI's ``simulate``).
    A no-op where pandas is already imported (the probe costs nothing then)."""
    if "pandas" in sys.modules:
        yield
        return
    finder = _NoPandas()
    sys.meta_path.insert(0, finder)
    try:
        yield
    finally:
        sys.meta_path.remove(finder)


def time_column(t):
    import rerun as rr

    return rr.TimeColumn(TIMELINE, duration=np.asarray(t, dtype=np.float64))


def part(name: str) -> str:
    """A name as one entity-path part (letters, digits, '_', '-')."""
    return re.sub(r"[^A-Za-z0-9_\-]", "_", str(name)) or "_"


def scalar_style(rec, path: str, name: str, color, width: float) -> None:
    """The static look of one plotted series (its legend name, colour, width)."""
    import rerun as rr

    rec.log(path, rr.SeriesLines(colors=color, names=name, widths=width), static=True)


def send_scalars(rec, path: str, t, values) -> None:
    """One series (or a chunk of it) as one column: no log call per sample."""
    import rerun as rr

    rec.send_columns(
        path,
        indexes=[time_column(t)],
        columns=rr.Scalars.columns(scalars=np.asarray(values, np.float64)),
    )


def summary_dict(result) -> dict[str, Any]:
    """The run's summary as a plain dict (a dict, or a dataclass with ``to_dict``)."""
    s = result.summary
    return s.to_dict() if hasattr(s, "to_dict") else dict(s)


def failure_of(result) -> tuple[float, str] | None:
    """(time [s], text) of a run that stopped early, from its structured failure (the
    :class:`slipmj.errors.SimulationDiverged` fields the result carries); a result without
    one stopped at its last sample. None for a run that reached its end."""
    failure = getattr(result, "failure", None)
    t_last = float(result.series["t"][-1])
    if failure is not None:
        t = getattr(failure, "time", None)
        return (t_last if t is None else float(t)), str(getattr(failure, "message", "") or "")
    if result.status != "ok":
        return t_last, result.message or ""
    return None


def fmt(x) -> str:
    if isinstance(x, float):
        return f"{x:.4g}" if math.isfinite(x) else str(x)
    return str(x)
