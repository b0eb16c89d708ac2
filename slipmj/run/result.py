"""The typed result of one simulation: series with units, a summary, the failure, if any.

:class:`RunResult` is what :func:`slipmj.simulate` returns and what the run folder, the
figures and the recording are drawn from:

- ``.series`` — a :class:`Series`: named arrays (``t`` [s], ``omega_wheel`` [rad/s] (n, 4), ...)
  with ``.units``;
- ``.summary`` — a :class:`Summary` dataclass: the headline numbers as attributes,
  ``.to_dict()`` is summary.json;
- ``.failure`` — None, or a :class:`Failure` (when and where a run blew up);
- ``.to_pandas()``, ``.plot(kind)``, ``.save(folder)``, ``.references``.

matplotlib, pandas and rerun are imported only by the methods that need them, so that
``import slipmj`` and a simulation stay cheap (issue 14: start-up cost).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from slipmj.run.references import Reference, run_references

if TYPE_CHECKING:  # typing only: no import at run time (and no cycle)
    from matplotlib.figure import Figure
    from pandas import DataFrame

    from slipmj.plant import VisualRecord
    from slipmj.run.config import RunConfig

SERIES_UNITS: dict[str, str] = {
    "t": "s",
    "omega_wheel": "rad/s",
    "omega_rail": "rad/s",
    "creepage": "1",
    "creep_force": "N",
    "normal_load": "N",
    "torque": "N·m",
    "torque_command": "N·m",
    "coupling_torque": "N·m",
    "friction": "1",
    "available_force": "N",
    "slip_velocity": "m/s",
}
"""Units of the series a run records; a controller's telemetry (``control_*``) states its
own in its telemetry names or is shown without a unit ("")."""


def telemetry_series_units(controller: object) -> dict[str, str]:
    """Units of a run's ``control_<name>`` series: the controller's own
    (:func:`slipmj.control.traction.telemetry_units`); {} for no controller."""
    if controller is None:
        return {}
    from slipmj.control.traction import telemetry_units  # run -> control: no cycle at import

    return {f"control_{n}": u for n, u in telemetry_units(controller).items()}


class Series(Mapping[str, np.ndarray]):
    """A run's sampled series: a read-only mapping name -> array, rows = samples.

    Per-axle quantities are (n, 4) arrays, column i for axle i + 1; scalars (n,).
    ``units[name]`` is the unit as text ("" where unknown).
    """

    def __init__(self, arrays: Mapping[str, np.ndarray], units: Mapping[str, str] | None = None):
        self._arrays = {k: np.asarray(v) for k, v in arrays.items()}
        given = dict(units or {})
        self.units: dict[str, str] = {
            k: given.get(k, SERIES_UNITS.get(k, "")) for k in self._arrays
        }

    def __getitem__(self, name: str) -> np.ndarray:
        return self._arrays[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._arrays)

    def __len__(self) -> int:
        return len(self._arrays)

    def __repr__(self) -> str:
        shown = ", ".join(f"{k} {v.shape} [{self.units[k]}]" for k, v in self._arrays.items())
        return f"Series({shown})"

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns: an (n, 4) array ``x`` becomes ``x_1`` ... ``x_4`` (axle numbers)."""
        out: dict[str, np.ndarray] = {}
        for key, arr in self._arrays.items():
            if arr.ndim == 1:
                out[key] = arr
            else:
                for j in range(arr.shape[1]):
                    out[f"{key}_{j + 1}"] = arr[:, j]
        return out

    def column_units(self) -> dict[str, str]:
        """The unit of each of :meth:`columns`."""
        out: dict[str, str] = {}
        for key, arr in self._arrays.items():
            if arr.ndim == 1:
                out[key] = self.units[key]
            else:
                out.update({f"{key}_{j + 1}": self.units[key] for j in range(arr.shape[1])})
        return out

    def to_dict(self) -> dict[str, np.ndarray]:
        """A plain dict of the arrays (what series.npz holds)."""
        return dict(self._arrays)


@dataclass(frozen=True)
class Failure:
    """Why a run stopped before t_end: when (``time`` [s], ``step``), what went wrong
    (``quantity``: the first non-finite or out-of-range quantity, or a MuJoCo warning) and
    the state then (``state``: name -> value)."""

    time: float | None
    step: int | None
    quantity: str | None
    state: dict[str, Any]
    message: str
    kind: str = "diverged"

    @classmethod
    def from_exception(cls, exc: BaseException, kind: str = "diverged") -> Failure:
        """From :class:`slipmj.errors.SimulationDiverged` (its structured fields)."""
        return cls(
            time=getattr(exc, "time", None),
            step=getattr(exc, "step", None),
            quantity=getattr(exc, "quantity", None),
            state=dict(getattr(exc, "state", None) or {}),
            message=str(exc),
            kind=kind,
        )

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


_CORE = (
    "scenario",
    "model",
    "control",
    "status",
    "t_end",
    "omega_rail_end",
    "omega_wheel_end",
    "omega_rail_eq56",
    "sliding_axles",
    "adhesion_utilization",
    "energy",
)


@dataclass(frozen=True)
class Summary:
    """A run's headline numbers (summary.json). The fields below are in every summary; the
    others (metrics that apply to some runs only, e.g. braking, controller telemetry) are in
    ``extra`` and read as attributes too: ``summary.readhesion_time``. ``to_dict()`` gives
    summary.json, in its order. Definitions: README.md "The run contract"."""

    scenario: str
    model: str
    control: str
    status: str
    t_end: float
    """Time reached [s] (t_end requested unless the run failed)."""
    omega_rail_end: float
    """Large discs' speed at the end [rad/s]."""
    omega_wheel_end: list[float]
    """Small discs' speeds at the end [rad/s], axles 1-4."""
    omega_rail_eq56: float | None
    """The paper's eq 56 for this run's final friction, loads and damping [rad/s]."""
    sliding_axles: list[int]
    adhesion_utilization: float | None
    energy: dict[str, Any]
    extra: dict[str, Any] = field(default_factory=dict, repr=False)
    key_order: tuple[str, ...] = field(default=(), repr=False, compare=False)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Summary:
        core = {k: data.get(k) for k in _CORE}
        extra = {k: v for k, v in data.items() if k not in _CORE}
        return cls(**core, extra=extra, key_order=tuple(data))

    def to_dict(self) -> dict[str, Any]:
        """summary.json's content (plain types, in the order the run wrote them)."""
        merged = {k: getattr(self, k) for k in _CORE}
        merged.update(self.extra)
        order = list(self.key_order) + [k for k in merged if k not in self.key_order]
        return {k: merged[k] for k in order if k in merged}

    def __getattr__(self, name: str) -> Any:
        # Only called when normal lookup fails: the non-core metrics.
        extra = self.__dict__.get("extra", {})
        if name in extra:
            return extra[name]
        raise AttributeError(f"summary has no field {name!r}")

    # Read access by key, as summary.json's keys, for code that walks the summary.
    def __getitem__(self, key: str) -> Any:
        if key in _CORE:
            return getattr(self, key)
        return self.extra[key]

    def __contains__(self, key: object) -> bool:
        return key in _CORE or key in self.extra

    def get(self, key: str, default: Any = None) -> Any:
        return self[key] if key in self else default

    def keys(self) -> list[str]:
        return list(self.to_dict())


PLOT_KINDS = ("speeds", "creepage", "torque", "control", "surface")
"""Figures :meth:`RunResult.plot` draws (the run folder's figures/)."""


@dataclass
class RunResult:
    """A finished (or stopped) run: config, series, summary, events, failure."""

    config: RunConfig
    series: Series
    summary: Summary
    events: list[dict[str, Any]] = field(default_factory=list)
    status: str = "ok"
    message: str = ""
    derived: dict[str, Any] = field(default_factory=dict)
    """Quantities the run derived from its inputs (creep coefficients, inertias, targets)."""
    visual: VisualRecord | None = None
    """3D poses over time when the plant offers them (the rig), for the recording."""
    failure: Failure | None = None

    def __post_init__(self) -> None:
        # The run layer builds plain dicts; the result holds them typed.
        if not isinstance(self.series, Series):
            self.series = Series(self.series)
        if not isinstance(self.summary, Summary):
            self.summary = Summary.from_dict(self.summary)
        if self.failure is None and self.status != "ok":
            self.failure = Failure(
                time=self.summary.t_end,
                step=None,
                quantity=None,
                state={},
                message=self.message,
                kind=self.status,
            )

    @property
    def ok(self) -> bool:
        """True when the run reached t_end without a failure."""
        return self.failure is None

    def to_pandas(self) -> DataFrame:
        """The series as a DataFrame indexed by ``t`` [s]; per-axle columns ``x_1`` ... ``x_4``;
        units in ``df.attrs['units']``."""
        import pandas as pd  # optional dependency of this method only

        cols = self.series.columns()
        t = cols.pop("t")
        df = pd.DataFrame(cols, index=pd.Index(t, name="t"))
        units = self.series.column_units()
        units.pop("t", None)
        df.attrs["units"] = units
        return df

    def plot(self, kind: str = "speeds") -> Figure:
        """One of the run's figures as a matplotlib Figure (not saved): ``kind`` is one of
        :data:`PLOT_KINDS`."""
        from slipmj.viz.figures import make_figure  # matplotlib only when plotting

        return make_figure(self, kind)

    def save(self, folder: str | Path, *, figures: bool = True, recording: bool = True) -> Path:
        """Write the run folder (inputs.toml, series, summary.json, events.json, figures/,
        recording.rrd) at ``folder``, which must not exist; built under a temporary name and
        renamed when complete. Returns its path."""
        from slipmj.run.folder import write_run_folder

        extras = []
        if recording:
            from slipmj.viz.recording import recording_extra  # rerun only when recording

            extras.append(recording_extra())
        return write_run_folder(self, folder, figures=figures, extras=extras)

    @property
    def references(self) -> list[Reference]:
        """The papers this run used: parameter set, contact mechanics, creep law, model and
        controller, as citations."""
        return run_references(self.config)
