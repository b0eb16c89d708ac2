"""``--connect`` / ``--serve`` stream a run while it computes (slipmj.viz.live).

The stream's sink is swapped for Rerun's in-memory one, so no viewer is needed: the test
checks that chunks leave during the run (not only at the end), that together they hold every
recorded sample once, and that the 3D frames arrive as well.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from slipmj.run import resolve_run, simulate
from slipmj.viz import live
from slipmj.viz.rrdread import read_component, read_scalars


def test_run_streams_in_chunks_while_it_computes(tmp_path, monkeypatch):
    # [s] a chunk at every record sample: the run (0.6 s, 60 samples) takes only ~0.1 s of
    # wall time with the C kernels, too short for chunks a wall-time interval apart
    monkeypatch.setattr(live, "CHUNK_INTERVAL_S", 0.0)
    cfg = resolve_run("paper-case1", model="rig", control="axle", t_end=0.6)
    sinks = []

    def to_memory(self, url=None, *, default_blueprint=None):  # instead of a gRPC sink
        sinks.append(self.memory_recording())

    monkeypatch.setattr(rr.RecordingStream, "connect_grpc", to_memory)
    stream = live.LiveStream(cfg, "connect", "rerun+http://127.0.0.1:9/proxy")
    (memory,) = sinks
    during: list[int] = []

    def spy(*args):
        stream(*args)
        during.append(stream.chunks_sent)

    result = simulate(cfg, live=spy)
    sent_during_run = stream.chunks_sent
    stream.finish(result)
    path = tmp_path / "live.rrd"
    path.write_bytes(memory.drain_as_bytes())
    stream.close()

    assert sent_during_run >= 3, sent_during_run
    t, values = read_scalars(path, "plots/speed/rail")
    # one sample of overlap per chunk boundary (forces interpolate across it): same values
    times, first = np.unique(np.round(t, 9), return_index=True)
    np.testing.assert_allclose(times, result.series["t"], atol=1e-9)
    np.testing.assert_array_equal(values[first], result.series["omega_rail"])
    tv, _poses = read_component(path, "rig/wheel_1", "Transform3D:translation")
    np.testing.assert_allclose(np.unique(np.round(tv, 9)), result.visual.t, atol=1e-9)
    _te, texts = read_component(path, "description", "TextDocument:text")
    assert "paper-case1" in texts[0][0]
