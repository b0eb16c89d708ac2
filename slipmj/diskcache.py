"""The user cache folder: results that depend only on inputs and code, kept between runs.

A run's start-up is mostly work whose result is a pure function of the parameter set (and the
code): the compiled rig (:mod:`slipmj.mjcf.cache`) and the creep law's adhesion-peak queries
(:mod:`slipmj.contact.peaks`). Both are stored here under a key that hashes everything they
come from -- the inputs' values (:func:`canonical`: exact floats) and the source of the
modules that compute them (:func:`source_digest`) -- so a changed input or a changed module is
a different entry, never a stale one. Entries are written atomically (:func:`write_atomic`)
and checked on reading; one that does not check out is recomputed and rewritten. A folder that
cannot be written leaves the result uncached, never the run failed.

Folder: ``$SLIPMJ_CACHE_DIR`` if set (``off``: no cache at all), else
``$XDG_CACHE_HOME/slipmj``, else ``~/.cache/slipmj``. Deleting it is always safe.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import tempfile
import zipfile
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path
from typing import Any

CACHE_ENV = "SLIPMJ_CACHE_DIR"
"""Environment variable naming the cache folder (``off``: no cache)."""

MEMO_FORMAT = 1
"""Bumped when a memo entry's layout changes."""

_ROOT = Path(__file__).resolve().parents[1]
"""The repository (or installed tree) root: the folder holding the ``slipmj`` package."""


def cache_dir() -> Path | None:
    """The cache folder (module docstring), or None when ``SLIPMJ_CACHE_DIR=off``."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return None if env.strip().lower() == "off" else Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "slipmj"


def canonical(obj: Any) -> Any:
    """A JSON-able form of an input's value: dataclasses by their compared fields (so not a
    parameter set's provenance or raw file data) less ``source_file`` (values, not where they
    were read), floats by ``repr`` (exact), tuples as lists."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {
            f.name: canonical(getattr(obj, f.name))
            for f in dataclasses.fields(obj)
            if f.compare and f.name != "source_file"
        }
    if isinstance(obj, dict):
        return {str(k): canonical(v) for k, v in sorted(obj.items(), key=lambda kv: str(kv[0]))}
    if isinstance(obj, list | tuple):
        return [canonical(x) for x in obj]
    if isinstance(obj, float):
        return repr(obj)
    if obj is None or isinstance(obj, bool | int | str):
        return obj
    return repr(obj)


@cache
def source_digest(patterns: tuple[str, ...]) -> str:
    """sha256 of the files matching ``patterns`` (globs relative to the package's parent
    folder, e.g. ``slipmj/contact/*.py``), names and bytes, in sorted order. Once per process."""
    from slipmj import __version__  # also keys a tree whose sources are not on disk

    h = hashlib.sha256(__version__.encode())
    for pattern in patterns:
        for path in sorted(_ROOT.glob(pattern)):
            h.update(path.relative_to(_ROOT).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def digest(obj: Any) -> str:
    """sha256 (hex) of ``obj``'s JSON text (sorted keys)."""
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode("utf-8")).hexdigest()


def write_atomic(path: Path, data: bytes) -> bool:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename, so
    a reader sees the old file, the new one or none; False (nothing written) where the folder
    cannot be written."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        return False
    return True


def memo(
    kind: str,
    key: Any,
    compute: Callable[[], Any],
    *,
    code: Sequence[str],
) -> Any:
    """``compute()``'s JSON-able value, from the cache when an entry of ``kind`` for ``key``
    (JSON-able, e.g. from :func:`canonical`) and the current ``code`` (globs, see
    :func:`source_digest`) is there, else computed and stored. The value returned is always
    the JSON round trip (a hit and a miss give the same), floats exact."""
    folder = cache_dir()
    if folder is None:
        return json.loads(json.dumps(compute()))
    full_key = digest(
        {"format": MEMO_FORMAT, "kind": kind, "key": key, "code": source_digest(tuple(code))}
    )
    path = folder / f"{kind}-{full_key[:32]}.json"
    try:
        entry = json.loads(path.read_bytes())
        if entry["key"] == full_key and entry["sha256"] == digest(entry["value"]):
            return entry["value"]
    except (OSError, ValueError, KeyError, TypeError):
        pass  # absent, truncated, edited or not ours: recompute
    value = json.loads(json.dumps(compute()))
    text = json.dumps({"key": full_key, "sha256": digest(value), "value": value})
    write_atomic(path, text.encode("utf-8"))
    return value


def memo_arrays(kind: str, key: str, compute: Callable[[], Sequence[Any]]) -> list:
    """``compute()``'s list of numpy arrays, from the cache when an entry of ``kind`` for
    ``key`` (a hex digest of everything they come from) is there, else computed and stored
    (``.npz``, exact bytes and dtypes; the zip's CRCs catch a damaged file)."""
    import io

    import numpy as np

    folder = cache_dir()
    if folder is None:
        return list(compute())
    path = folder / f"{kind}-{key[:32]}.npz"
    try:
        with np.load(path, allow_pickle=False) as z:
            if str(z["key"]) == key:
                return [z[f"a{i}"] for i in range(int(z["count"]))]
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        pass  # absent, truncated or not ours: recompute
    arrays = [np.asarray(a) for a in compute()]
    buf = io.BytesIO()
    np.savez(
        buf,
        key=np.array(key),
        count=np.array(len(arrays)),
        **{f"a{i}": a for i, a in enumerate(arrays)},
    )
    write_atomic(path, buf.getvalue())
    return arrays
