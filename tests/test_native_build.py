"""The C kernels (setup.py, slipmj/csrc/) are built by the project's own install.

CI installs with pip from a clean clone, where gcc and the Python headers exist: if the
kernels were not built there, the plants silently fall back to their Python loops (the same
numbers, 2-3x slower) and every speed figure in docs/performance.md would be wrong. This test
is what makes that visible. ``SLIPMJ_NATIVE=off`` skips it (the Python-loop runs).
"""

from pathlib import Path

import pytest

from slipmj import native

SOURCES = sorted(p.stem for p in (Path(native.__file__).parent / "csrc").glob("*.c"))


@pytest.mark.skipif(not native.enabled(), reason="SLIPMJ_NATIVE=off: the Python loops")
def test_probe_kernel_is_built_and_loads():
    mod = native.kernel("probe")
    assert mod is not None, native.status()
    assert mod.abi() == 1


@pytest.mark.skipif(not native.enabled(), reason="SLIPMJ_NATIVE=off: the Python loops")
@pytest.mark.parametrize("name", SOURCES)
def test_every_kernel_source_is_built_and_known(name):
    # setup.py builds each slipmj/csrc/<name>.c; slipmj.native lists it for status()
    assert name in native.KERNELS
    assert native.kernel(name) is not None, native.status()


def test_off_switch_disables_every_kernel(monkeypatch):
    monkeypatch.setenv("SLIPMJ_NATIVE", "off")
    assert native.kernel("probe") is None
    assert all(v.startswith("disabled") for v in native.status().values())
