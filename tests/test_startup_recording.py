"""Start-up of a recorded run (issue 14): the CLI writes its recording without pyarrow
importing pandas (slipmj.viz.rrutil.pandas_probe_skipped), and the recording's content is
the same as when pandas is imported.

Structural facts only, no timings (benchmarks time things). Each case runs in its own
interpreter: pyarrow's pandas probe happens once per process, so the two ways of writing
cannot share one.
"""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

_UUID = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}")

WRITE = """
import json, sys
mode, out = sys.argv[1], sys.argv[2]
if mode == "with-pandas":
    import pandas  # noqa: F401  the probe then finds it, as in a process that uses pandas
import slipmj
from slipmj.viz.recording import write_recording
from slipmj.viz.rrutil import pandas_probe_skipped

result = slipmj.simulate("paper-case1", t_end=0.05)
if mode == "with-pandas":
    write_recording(result, out)
else:
    with pandas_probe_skipped():
        write_recording(result, out)
report = {"pandas_imported": "pandas" in sys.modules}
import pyarrow as pa
report["to_pandas_after"] = pa.table({"a": [1.0, 2.0]}).to_pandas()["a"].tolist()
print(json.dumps(report))
"""


def _python(code: str, *args: str, cache: Path) -> str:
    env = {"SLIPMJ_CACHE_DIR": str(cache), "PATH": "/usr/bin:/bin"}
    proc = subprocess.run(
        [sys.executable, "-c", code, *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def _content(path: Path, kind: str) -> list[str]:
    """Every chunk of the recording's (or blueprint's) store as text, in a canonical order:
    entity, static flag and data columns; row ids, log times, the recording's start time and
    the blueprint's random container/view ids left out (they differ between any two runs)."""
    from rerun.chunk import RrdReader

    reader = RrdReader(path)
    stores = reader.recordings() if kind == "recording" else reader.blueprints()
    out = []
    for store in stores:
        for chunk in reader.stream(store=store).to_chunks():
            batch = chunk.to_record_batch()
            cols = {}
            for f, col in zip(batch.schema, batch.columns, strict=True):
                if (f.metadata or {}).get(b"rerun:kind") == b"control":
                    continue
                if f.name in ("log_time", "RecordingInfo:start_time"):
                    continue
                if f.name == "ViewportBlueprint:root_container":
                    cols[f.name] = "root"  # a random id
                    continue
                cols[f.name] = col.to_pylist()
            out.append(_UUID.sub("id", repr((str(chunk.entity_path), chunk.is_static, cols))))
    return sorted(out)


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rec")
    cache = folder / "cache"
    reports = {}
    for mode in ("with-pandas", "probe-skipped"):
        reports[mode] = json.loads(_python(WRITE, mode, str(folder / f"{mode}.rrd"), cache=cache))
    return folder, reports


def test_the_recording_is_written_without_importing_pandas(recordings):
    _, reports = recordings
    assert reports["with-pandas"]["pandas_imported"]  # the control: the probe would load it
    assert not reports["probe-skipped"]["pandas_imported"]
    # pandas is usable again after the block, through pyarrow too
    assert reports["probe-skipped"]["to_pandas_after"] == [1.0, 2.0]


def test_the_recordings_content_does_not_depend_on_the_probe(recordings):
    # Independent reference: the same run written the usual way, pandas imported. Every
    # logged value (series, meshes, poses, texts, the blueprint's plot ranges) must match;
    # a value pyarrow failed to convert would be dropped by rerun, not raise.
    folder, _ = recordings
    for kind in ("recording", "blueprint"):
        a = _content(folder / "with-pandas.rrd", kind)
        b = _content(folder / "probe-skipped.rrd", kind)
        assert len(a) > 10 and a == b, kind
    blueprint = "".join(_content(folder / "probe-skipped.rrd", "blueprint"))
    assert "ScalarAxis:range" in blueprint and "ScalarAxis:range', [[]]" not in blueprint


def test_the_cli_simulate_process_never_imports_pandas(tmp_path):
    code = (
        "import sys\n"
        "from slipmj.cli import main\n"
        "code = main(['simulate', 'paper-case1', '--t-end', '0.02', '--out', sys.argv[1],"
        " '--quiet'])\n"
        "assert code == 0, code\n"
        "print(sorted(m for m in ('pandas', 'trimesh', 'matplotlib', 'rerun')"
        " if m in sys.modules and type(sys.modules[m]).__name__ != '_LazyModule'))\n"
    )
    out = _python(code, str(tmp_path / "run"), cache=tmp_path / "cache")
    loaded = out.strip().splitlines()[-1]
    assert (tmp_path / "run" / "recording.rrd").is_file()
    assert "'rerun'" in loaded  # the control: the recording was written in this process
    assert "'pandas'" not in loaded and "'matplotlib'" not in loaded
