"""The equality a batched run owes its single run (issue 14), shared by the rig batch's and
the reference batch's tests."""

import numpy as np


def assert_same(single, batched) -> None:
    """Each run's results identical to its single run to 1e-12 relative (issue 14). Both
    batches do the scalar step's operations in the same order (laws through libm; the rare
    redo or half steps are the single run's own code): measured 0 difference. Every summary
    value but the wall time equal."""
    assert batched.status == single.status
    sa, sb = single.series.to_dict(), batched.series.to_dict()
    assert set(sb) == set(sa)
    for key, a in sa.items():
        b = sb[key]
        assert b.shape == a.shape, key
        assert np.all(np.abs(b - a) <= 1e-12 * np.abs(a)), key
    summary = batched.summary.to_dict()
    for key, value in single.summary.to_dict().items():
        if key != "wall_time_s":
            assert summary[key] == value, key
