"""What a run's process imports (issue 14, start-up): structural facts, not timings.

Each check is a fresh interpreter, the module set read from ``sys.modules``. The heavy
libraries are only for what asks for them: pandas (``to_pandas``, sweeps), matplotlib
(figures), rerun/pyarrow (recordings), trimesh (building a model's meshes: a cold model
cache only), scipy.optimize (the adhesion-peak queries: a cold cache only).
"""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

HEAVY = (
    "pandas",
    "matplotlib",
    "rerun",
    "pyarrow",
    "trimesh",
    "networkx",
    "scipy.optimize",
    "scipy.spatial",
    "scipy.sparse",
)

REPORT = (
    "\nimport json, sys\n"
    f"heavy = {HEAVY!r}\n"
    # a lazy module (slipmj.lazy) sits in sys.modules unexecuted: not loaded
    "loaded = [m for m in heavy if m in sys.modules"
    " and type(sys.modules[m]).__name__ != '_LazyModule']\n"
    "print(json.dumps(loaded))\n"
)


def _loaded(code: str, cache: Path) -> list[str]:
    proc = subprocess.run(
        [sys.executable, "-c", code + REPORT],
        cwd=ROOT,
        env={"SLIPMJ_CACHE_DIR": str(cache), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_importing_the_package_and_its_run_path_loads_none_of_them(tmp_path):
    code = (
        "import slipmj, slipmj.run, slipmj.cli, slipmj.engine, slipmj.geometry\n"
        "import slipmj.mjcf.cache, slipmj.contact.peaks, slipmj.viz.recording\n"
    )
    assert _loaded(code, tmp_path) == []


def test_a_run_without_recording_loads_none_of_them_cache_cold_or_warm(tmp_path):
    run = (
        "from slipmj.cli import main\n"
        "import sys\n"
        f"assert main(['simulate', 'paper-case1', '--t-end', '0.02', '--no-rrd', '--quiet',"
        f" '--out', sys.argv[1] if len(sys.argv) > 1 else {str(tmp_path / 'run')!r}]) == 0\n"
    )
    cache = tmp_path / "cache"
    # cold: the rig's meshes built with trimesh, the peaks found with scipy.optimize
    cold_only = {"trimesh", "networkx", "scipy.optimize", "scipy.spatial", "scipy.sparse"}
    assert set(_loaded(run, cache)) <= cold_only
    assert list(cache.glob("rig-*.zip")) and list(cache.glob("peaks-*.json"))
    run = run.replace(repr(str(tmp_path / "run")), repr(str(tmp_path / "run2")))
    assert _loaded(run, cache) == []  # warm: both from the cache
