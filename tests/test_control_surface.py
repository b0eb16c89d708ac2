"""The fuzzy definition, its scikit-fuzzy evaluation and the compiled surface.

Reference: scikit-fuzzy 0.5.0's own evaluation of the same rule base (array and scalar calls).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import slipmj.control.rules as rules_module
from slipmj.control.fuzzy import SkfuzzyEvaluator
from slipmj.control.rules import DEFAULT_RULE_BASE, definition_hash
from slipmj.control.surface import (
    CompiledSurface,
    StaleSurfaceWarning,
    compile_surface,
    load_surface,
    plot_surface,
    shipped_surface_path,
)

WIDTH = DEFAULT_RULE_BASE.output.upper - DEFAULT_RULE_BASE.output.lower  # output range, 2


@pytest.fixture(scope="module")
def skfuzzy_ref():
    return SkfuzzyEvaluator()


@pytest.fixture(scope="module")
def surface():
    with warnings.catch_warnings():
        warnings.simplefilter("error", StaleSurfaceWarning)
        return load_surface()


def test_shipped_surface_matches_the_definition():
    stored = CompiledSurface.read(shipped_surface_path())
    assert stored.definition == definition_hash(DEFAULT_RULE_BASE, 81)
    assert stored.values.shape == (81, 81)


def test_compiled_surface_matches_skfuzzy(surface, skfuzzy_ref):
    # 400 seeded points over the universes and 0.2 beyond them (clamping): bilinear
    # interpolation of an 81 x 81 grid stays within 1 % of the output range (measured 0.34 %).
    rng = np.random.default_rng(20240501)
    e = rng.uniform(-1.2, 1.2, 400)
    r = rng.uniform(-1.2, 1.2, 400)
    ref = skfuzzy_ref(e, r)
    got = np.array([surface(float(a), float(b)) for a, b in zip(e, r, strict=True)])
    assert np.max(np.abs(got - ref)) < 0.01 * WIDTH


def test_skfuzzy_array_path_equals_scalar_compute(skfuzzy_ref):
    # The grid was compiled with array inputs; a scalar compute() must agree (same arithmetic).
    pts = [(-0.93, 0.41), (0.07, -0.66), (0.5, 0.5), (1.0, -1.0), (-0.31, 0.02)]
    arr = skfuzzy_ref(np.array([p[0] for p in pts]), np.array([p[1] for p in pts]))
    for (e, r), a in zip(pts, arr, strict=True):
        assert skfuzzy_ref.scalar(e, r) == pytest.approx(a, abs=1e-12)


def test_nodes_are_exact_and_inputs_clamp(surface):
    v = surface.values
    assert surface(-1.0, -1.0) == v[0, 0]
    assert surface(1.0, 1.0) == v[-1, -1]
    assert surface(0.0, 0.0) == pytest.approx(v[40, 40], abs=1e-15)
    assert surface(0.025, -0.05) == pytest.approx(v[41, 38], abs=1e-12)
    assert surface(7.0, 0.3) == surface(1.0, 0.3)
    assert surface(-450.0, -9.0) == surface(-1.0, -1.0)
    assert surface(0.2, 1e6) == surface(0.2, 1.0)


def test_stale_or_missing_surface_is_recompiled_with_a_warning():
    # A different grid size is a different definition: the shipped 81 x 81 file is stale.
    with pytest.warns(StaleSurfaceWarning, match="recompiling"):
        s = load_surface(DEFAULT_RULE_BASE, 11)
    assert s.values.shape == (11, 11)
    assert s.definition == definition_hash(DEFAULT_RULE_BASE, 11)


def test_hash_changes_with_the_rules():
    table = list(DEFAULT_RULE_BASE.table)
    table[2] = ("PS", "PS", "PS", "NS", "NM")
    changed = type(DEFAULT_RULE_BASE)(
        DEFAULT_RULE_BASE.error, DEFAULT_RULE_BASE.rate, DEFAULT_RULE_BASE.output, tuple(table)
    )
    assert definition_hash(changed) != definition_hash(DEFAULT_RULE_BASE)


def test_save_and_read_round_trip(tmp_path):
    s = compile_surface(DEFAULT_RULE_BASE, 9)
    back = CompiledSurface.read(s.save(tmp_path / "s.npz"))
    assert np.array_equal(back.values, s.values)
    assert back.definition == s.definition


def test_plot_writes_a_png(tmp_path, surface):
    path = plot_surface(tmp_path / "fig5.png", surface)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# -- the rule table's meaning ---------------------------------------------------------------
def test_table_is_documented_verbatim():
    table = DEFAULT_RULE_BASE.format_table()
    assert table in rules_module.__doc__
    rules_md = (Path(__file__).parents[1] / "slipmj" / "control" / "RULES.md").read_text()
    assert table in rules_md


def test_below_target_raises_torque(surface):
    for e in np.linspace(-1.0, -0.05, 20):
        for r in np.linspace(-1.0, 0.0, 11):  # below target and not rising
            assert surface(e, r) > 0.0
        for r in np.linspace(0.0, 1.0, 11):  # far below target: never cut
            if e <= -0.5:
                assert surface(e, r) >= -1e-9


def test_above_target_cuts_hard(surface):
    for e in np.linspace(0.05, 1.0, 20):
        for r in np.linspace(0.0, 1.0, 11):  # above target and not falling
            assert surface(e, r) < 0.0
    for e in np.linspace(0.55, 1.0, 10):
        for r in np.linspace(-1.0, 1.0, 21):  # well above target: cut whatever the rate
            assert surface(e, r) < 0.0
    assert surface(1.0, 0.0) < -0.85  # far above: the strongest cut (NB's centroid)
    for r in np.linspace(-1.0, 1.0, 21):
        assert surface(1.0, r) < -0.3  # sliding: cut even while recovering fast
    # asymmetric: cutting above target is stronger than raising the same distance below
    for d in (0.1, 0.25, 0.5, 0.75):
        assert -surface(d, 0.0) > 1.3 * surface(-d, 0.0)


def test_rate_anticipates(surface):
    assert surface(0.0, 0.0) == pytest.approx(0.0, abs=1e-9)  # on target, steady: hold
    assert surface(0.0, 1.0) < -0.5  # rising fast on target: cut before the error shows
    assert surface(0.0, -1.0) > 0.2  # falling fast: ease off
    assert surface(-0.5, 1.0) == pytest.approx(0.0, abs=1e-9)  # NS / PB -> ZE


def test_surface_is_monotone(surface):
    # The table is monotone along rows and columns; centroid defuzzification of max-aggregated
    # sets may bend that by a little (measured 0.009, 0.5 % of the output range): tolerance 0.02.
    v = surface.values
    assert np.all(np.diff(v, axis=0) <= 0.02)  # more slip -> less torque rate
    assert np.all(np.diff(v, axis=1) <= 0.02)  # faster rise -> less torque rate
    assert v[0, 0] - v[-1, -1] > 1.7  # and it spans nearly the whole output universe


def test_interpolator_is_the_surface_bit_for_bit():
    # the closure form (grid numbers in closure variables, the last cell kept) against
    # __call__: random points, walks that stay in a cell and leave it, the grid's nodes and
    # edges, points outside, and an error whose grid coordinate rounds up to the last node
    import random

    surface = load_surface()
    u = surface.interpolator()
    rng = random.Random(3)
    e_top = surface.error_grid[-1]
    points = [(float(e), float(r)) for e in surface.error_grid for r in surface.rate_grid[::7]]
    points += [(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)) for _ in range(3000)]
    x, y = 0.01, -0.02
    for _ in range(3000):
        x += rng.gauss(0.0, 0.004)
        y += rng.gauss(0.0, 0.004)
        points.append((x, y))
    points += [(math.nextafter(e_top, -math.inf), 0.0), (e_top, e_top), (-9.0, 9.0)]
    points += [(math.inf, 0.0), (-math.inf, -math.inf), (0.0, -0.0)]
    for e, r in points:
        assert u(e, r) == surface(e, r), (e, r)
    with pytest.raises(ValueError):
        u(math.nan, 0.0)  # as __call__: int(nan)
    with pytest.raises(ValueError):
        surface(math.nan, 0.0)
