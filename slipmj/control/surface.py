"""The rule base compiled to a regular grid, evaluated by bilinear interpolation.

scikit-fuzzy costs milliseconds per evaluation; the control loop runs at 1 kHz for 200 s in
up to four loops. The rule base is therefore evaluated once on an n x n grid (81 x 81 by
default, one scikit-fuzzy call with array inputs) and the loop interpolates the grid with
plain Python floats (about 1 us; no numpy per call).

The compiled surface ships as package data ``slipmj/control/data/surface.npz`` together with
the SHA-256 of the definition it came from (:func:`slipmj.control.rules.definition_hash`).
:func:`load_surface` checks the hash and, when the file is missing or stale, recompiles in
memory and warns; ``python -m slipmj.control.compile`` rewrites the file.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from slipmj.control.rules import DEFAULT_RULE_BASE, RuleBase, definition_hash

DEFAULT_GRID_POINTS = 81
SURFACE_FILE = "surface.npz"


class StaleSurfaceWarning(UserWarning):
    """The shipped surface does not match the rule base; it was recompiled in memory."""


class CompiledSurface:
    """u(e, r) on a regular grid; bilinear between nodes, inputs clamped to the grid's edges.

    values: (n_error, n_rate) array of the torque rate at the nodes error_grid x rate_grid.
    Calling it with two floats returns a float; it touches no numpy.
    """

    def __init__(
        self,
        error_grid: np.ndarray,
        rate_grid: np.ndarray,
        values: np.ndarray,
        definition: str = "",
    ) -> None:
        error_grid = np.asarray(error_grid, dtype=float)
        rate_grid = np.asarray(rate_grid, dtype=float)
        values = np.asarray(values, dtype=float)
        if values.shape != (error_grid.size, rate_grid.size) or min(values.shape) < 2:
            raise ValueError("surface: values must be (len(error_grid), len(rate_grid)), >= 2x2")
        for g in (error_grid, rate_grid):
            step = np.diff(g)
            if not np.allclose(step, step[0], rtol=1e-9, atol=0.0) or step[0] <= 0:
                raise ValueError("surface: grids must be increasing and evenly spaced")
        self.error_grid = error_grid
        self.rate_grid = rate_grid
        self.values = values
        self.definition = definition
        # plain-Python copies for the hot path
        self._ne = int(error_grid.size)
        self._nr = int(rate_grid.size)
        self._e0 = float(error_grid[0])
        self._e1 = float(error_grid[-1])
        self._r0 = float(rate_grid[0])
        self._r1 = float(rate_grid[-1])
        self._ie = (self._ne - 1) / (self._e1 - self._e0)
        self._ir = (self._nr - 1) / (self._r1 - self._r0)
        self._z = [float(v) for v in values.ravel()]  # row-major: index i * nr + j
        self._cells: list | None = None  # cell_table(), made on first use
        self.output_range = (float(values.min()), float(values.max()))

    def cell_table(self) -> list[list[tuple[float, float, float, float]]]:
        """Per cell (i, j) of the grid: (z[i, j], z[i + 1, j] - z[i, j], z[i, j + 1],
        z[i + 1, j + 1] - z[i, j + 1]), the four numbers the bilinear interpolation needs,
        the differences taken once (the same doubles as taken per call). Made on first use."""
        if self._cells is None:
            z, nr = self._z, self._nr
            self._cells = [
                [
                    (z[k], z[k + nr] - z[k], z[k + 1], z[k + nr + 1] - z[k + 1])
                    for k in range(i * nr, i * nr + nr - 1)
                ]
                for i in range(self._ne - 1)
            ]
        return self._cells

    def __call__(self, error: float, rate: float) -> float:
        """Torque rate u [1] at slip error ``error`` and slip rate ``rate`` (both normalised)."""
        if error <= self._e0:
            fe = 0.0
        elif error >= self._e1:
            fe = self._ne - 1.0
        else:
            fe = (error - self._e0) * self._ie
        if rate <= self._r0:
            fr = 0.0
        elif rate >= self._r1:
            fr = self._nr - 1.0
        else:
            fr = (rate - self._r0) * self._ir
        i = int(fe)
        if i > self._ne - 2:
            i = self._ne - 2
        j = int(fr)
        if j > self._nr - 2:
            j = self._nr - 2
        ae = fe - i
        z0, d0, z1, d1 = (self._cells or self.cell_table())[i][j]
        lo = z0 + d0 * ae
        hi = z1 + d1 * ae
        return lo + (hi - lo) * (fr - j)

    def interpolator(self) -> Callable[[float, float], float]:
        """A function equal to calling this surface, bit for bit, at about half the cost of
        the call: the grid's numbers in closure variables instead of attributes, and the
        cell it used last kept, so that int() and the table are read only when the point
        moves to another cell (a controller's error and rate stay in one cell for most of a
        run's samples). Make one per look-up site (axle): each keeps its own cell."""
        e_lo, e_hi, e_scale, fe_max, a_max = (
            self._e0,
            self._e1,
            self._ie,
            self._ne - 1.0,
            self._ne - 2,
        )
        r_lo, r_hi, r_scale, fr_max, b_max = (
            self._r0,
            self._r1,
            self._ir,
            self._nr - 1.0,
            self._nr - 2,
        )
        cells = self.cell_table()
        inf = math.inf
        # the last cell: [fa, fa_end) x [fb, fb_end) in grid units, where int() and the edge
        # clamp of __call__ give that cell (the last row and column reach to inf); none yet
        fa = fa_end = fb = fb_end = inf
        z0 = d0 = z1 = d1 = 0.0

        def u(error: float, rate: float) -> float:
            nonlocal fa, fa_end, fb, fb_end, z0, d0, z1, d1
            if error <= e_lo:
                fe = 0.0
            elif error >= e_hi:
                fe = fe_max
            else:
                fe = (error - e_lo) * e_scale
            if rate <= r_lo:
                fr = 0.0
            elif rate >= r_hi:
                fr = fr_max
            else:
                fr = (rate - r_lo) * r_scale
            if not (fa <= fe < fa_end and fb <= fr < fb_end):
                a = int(fe)
                if a > a_max:
                    a = a_max
                b = int(fr)
                if b > b_max:
                    b = b_max
                z0, d0, z1, d1 = cells[a][b]
                fa, fa_end = float(a), (a + 1.0 if a < a_max else inf)
                fb, fb_end = float(b), (b + 1.0 if b < b_max else inf)
            ae = fe - fa
            lo = z0 + d0 * ae
            return lo + (z1 + d1 * ae - lo) * (fr - fb)

        return u

    def evaluate(self, error, rate) -> np.ndarray:
        """Vectorised convenience (tests, plots): the same interpolation over arrays."""
        e, r = np.broadcast_arrays(np.asarray(error, float), np.asarray(rate, float))
        out = np.fromiter((self(a, b) for a, b in zip(e.ravel(), r.ravel(), strict=True)), float)
        return out.reshape(e.shape)

    # -- storage ----------------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        path = Path(path)
        np.savez_compressed(
            path,
            error_grid=self.error_grid,
            rate_grid=self.rate_grid,
            values=self.values,
            definition=np.array(self.definition),
        )
        return path

    @classmethod
    def read(cls, path) -> CompiledSurface:
        with np.load(path, allow_pickle=False) as f:
            return cls(f["error_grid"], f["rate_grid"], f["values"], str(f["definition"]))


def compile_surface(
    rule_base: RuleBase = DEFAULT_RULE_BASE, grid_points: int = DEFAULT_GRID_POINTS
) -> CompiledSurface:
    """Evaluate the rule base with scikit-fuzzy on a grid_points x grid_points grid spanning
    both input universes (one array call; about 2 s at 81 x 81)."""
    from slipmj.control.fuzzy import SkfuzzyEvaluator

    eg = np.linspace(rule_base.error.lower, rule_base.error.upper, grid_points)
    rg = np.linspace(rule_base.rate.lower, rule_base.rate.upper, grid_points)
    e, r = np.meshgrid(eg, rg, indexing="ij")
    values = SkfuzzyEvaluator(rule_base)(e, r)
    return CompiledSurface(eg, rg, values, definition_hash(rule_base, grid_points))


def shipped_surface_path() -> Path:
    """Where the package's compiled surface lives (slipmj/control/data/surface.npz)."""
    return Path(str(resources.files("slipmj.control.data").joinpath(SURFACE_FILE)))


def write_shipped_surface(
    rule_base: RuleBase = DEFAULT_RULE_BASE, grid_points: int = DEFAULT_GRID_POINTS
) -> Path:
    """Recompile and overwrite the shipped surface; returns its path."""
    surface = compile_surface(rule_base, grid_points)
    path = surface.save(shipped_surface_path())
    load_surface.cache_clear()
    return path


@lru_cache(maxsize=4)
def load_surface(
    rule_base: RuleBase = DEFAULT_RULE_BASE, grid_points: int = DEFAULT_GRID_POINTS
) -> CompiledSurface:
    """The compiled surface for ``rule_base``: the shipped file when its hash matches,
    otherwise a fresh compile (with a :class:`StaleSurfaceWarning` saying so). Cached."""
    wanted = definition_hash(rule_base, grid_points)
    path = shipped_surface_path()
    reason = None
    try:
        surface = CompiledSurface.read(path)
    except FileNotFoundError:
        reason = f"{path} is missing"
    else:
        if surface.definition == wanted:
            return surface
        reason = f"{path} was compiled from another rule base (hash {surface.definition[:12]})"
    warnings.warn(
        f"fuzzy surface: {reason}; recompiling in memory (hash {wanted[:12]}). "
        "Run `python -m slipmj.control.compile` to update the shipped file.",
        StaleSurfaceWarning,
        stacklevel=2,
    )
    return compile_surface(rule_base, grid_points)


def surface_figure(
    surface: CompiledSurface | None = None,
    *,
    title: str = "Fuzzy slip controller: control surface",
):
    """The control surface u(e, de/dt) (the paper's Fig. 5) as a matplotlib Figure (Agg).

    Uses matplotlib's object API (no pyplot, no global backend change).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    surface = load_surface() if surface is None else surface
    e, r = np.meshgrid(surface.error_grid, surface.rate_grid, indexing="ij")
    fig = Figure(figsize=(7.0, 5.5), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(e, r, surface.values, cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel("slip error e [1]")
    ax.set_ylabel("slip rate (de/dt)/rate_scale [1]")
    ax.set_zlabel("torque rate u [1]")
    ax.set_title(title)
    ax.view_init(elev=24, azim=-50)
    return fig


def plot_surface(
    path: str | Path,
    surface: CompiledSurface | None = None,
    *,
    title: str = "Fuzzy slip controller: control surface",
) -> Path:
    """Draw the control surface (:func:`surface_figure`) to a PNG at ``path``."""
    path = Path(path)
    surface_figure(surface, title=title).savefig(path)
    return path
