"""Where synth's on-disk caches live and how large they may grow (shared by the regressor and
compiled-code caches).

A cache `NAME` lives in `$SYNTH_CACHE_DIR/NAME`, else `$XDG_CACHE_HOME/synth/NAME`, else
`~/.cache/synth/NAME`; its bound is read from an environment variable (bytes), 2 GiB by
default or when the variable is not a whole number.
"""

from __future__ import annotations

import os
import time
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


def evict_lru(entries, limit: int, keep: Path, remove) -> None:
    """Bring a cache folder below 80 % of `limit` once it is above it: entries (mtime, size,
    path) are removed least recently used first, never `keep`; `remove(path)` says whether
    the entry is gone (its size then no longer counts)."""
    total = sum(size for _, size, _ in entries)
    if total <= limit:
        return
    for _, size, path in sorted(entries):
        if total <= 0.8 * limit:
            break
        if path != keep and remove(path):
            total -= size


def remove_stale(folder: Path, pattern: str, age_s: float) -> None:
    """Remove the temporary files matching `pattern` older than `age_s` (left by a killed
    writer)."""
    now = time.time()
    for p in folder.glob(pattern):
        try:
            if now - p.stat().st_mtime > age_s:
                p.unlink()
        except OSError:
            pass
