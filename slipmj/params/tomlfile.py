"""Reading a TOML input file (a parameter set, a scenario) with errors that name the file."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path
from typing import Any

from slipmj.errors import InputError

__all__ = ["read_toml"]

_PARSED: dict[bytes, dict[str, Any]] = {}
"""Parsed TOML by file content: a sweep resolves the same scenario and parameter set for
each of its runs (1000 runs: ~2 s of parsing in the main process before any runs)."""


def read_toml(path: Path, where: str | None = None) -> dict[str, Any]:
    """Read a TOML file; a syntax error becomes an InputError naming the file. A file read
    before with the same bytes is not parsed again (a fresh copy of the parsed tables)."""
    where = where or str(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
        parsed = _PARSED.get(raw)
        if parsed is None:
            parsed = tomllib.loads(raw.decode("utf-8"))
            if len(_PARSED) >= 64:  # a process rarely reads more than a few files
                _PARSED.clear()
            _PARSED[raw] = parsed
        return copy.deepcopy(parsed)
    except OSError as exc:
        raise InputError(where, "file", str(path), f"a readable file ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(where, "syntax", str(exc), "valid TOML") from None
    except UnicodeDecodeError as exc:
        raise InputError(where, "encoding", exc.reason, "a UTF-8 text file (TOML)") from None
