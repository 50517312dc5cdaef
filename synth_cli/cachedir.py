"""Where synth's on-disk caches live and how large they may grow (shared by the regressor and
compiled-code caches).

A cache `NAME` lives in `$SYNTH_CACHE_DIR/NAME`, else `$XDG_CACHE_HOME/synth/NAME`, else
`~/.cache/synth/NAME`; its bound is read from an environment variable (bytes), 2 GiB by
default or when the variable is not a whole number.
"""

from __future__ import annotations

import os
from pathlib import Path

DEFAULT_MAX_BYTES = 2 * 1024**3


def cache_folder(name: str) -> Path:
    if os.environ.get("SYNTH_CACHE_DIR"):
        return Path(os.environ["SYNTH_CACHE_DIR"]) / name
    base = Path(os.environ["XDG_CACHE_HOME"]) if os.environ.get("XDG_CACHE_HOME") \
        else Path.home() / ".cache"
    return base / "synth" / name


def max_bytes(variable: str) -> int:
    try:
        return int(os.environ.get(variable, DEFAULT_MAX_BYTES))
    except ValueError:
        return DEFAULT_MAX_BYTES
