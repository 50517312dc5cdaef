"""The on-disk cache of compiled shared objects, checksummed, bounded, safe with concurrent
processes.

An entry is `<dir>/<name>_<key[:24]>.so` and, beside it, `<name>_<key[:24]>.sha256`: a JSON
record of the full key and the SHA-256 of the shared object's bytes. Before an entry is
returned for loading, its bytes are hashed and compared with the record, and the record's key
with the expected one; an entry that fails (damaged, truncated, written for another key, or
without a record) is rebuilt with a `CacheWarning` and never loaded. Loading a damaged shared
object can crash the process, so this check must come first.

Building happens under an exclusive lock on `<entry>.lock` (`fcntl.flock`): concurrent
processes that need the same entry wait for the first builder and then load its result; the
shared object and its record are written to temporary files and moved into place
(`os.replace`), so a reader sees a complete file or none. A reader that checks an entry
while it is being replaced finds a mismatch, waits for the lock and checks again before it
calls the entry bad.

The folder is bounded (default 2 GiB, `$SYNTH_CODEGEN_MAX_BYTES`): after a build that takes it
over the bound, the least recently used entries are removed until it is below 80 % of it (a
verified load counts as a use). A process that has loaded an evicted entry keeps using it.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import tempfile
import warnings
from pathlib import Path
from typing import Callable

from ..cachedir import cache_folder, evict_lru, max_bytes, remove_stale
from ..errors import CacheError, CacheWarning

try:
    import fcntl
except ImportError:  # pragma: no cover - not on Linux
    fcntl = None

log = logging.getLogger(__name__)
STALE_TMP_S = 3600.0
_CHUNK = 1 << 20


def _max_bytes() -> int:
    return max_bytes("SYNTH_CODEGEN_MAX_BYTES")


def default_dir() -> Path:
    """`$SYNTH_CACHE_DIR/codegen`, else `$XDG_CACHE_HOME/synth/codegen`, else
    `~/.cache/synth/codegen`."""
    return cache_folder("codegen")


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(_CHUNK), b""):
            h.update(chunk)
    return h.hexdigest()


class CodeCache:
    """Shared objects on disk keyed by (name, key); `get` returns a verified path."""

    def __init__(self, directory=None, max_bytes: int | None = None):
        self.directory = Path(directory) if directory is not None else default_dir()
        self.max_bytes = _max_bytes() if max_bytes is None else int(max_bytes)

    def path(self, name: str, key: str) -> Path:
        return self.directory / f"{name}_{key[:24]}.so"

    @staticmethod
    def record_path(so: Path) -> Path:
        return so.with_suffix(".sha256")

    def check(self, name: str, key: str) -> str | None:
        """None when the entry is present and intact, else why not ('absent' when missing)."""
        so = self.path(name, key)
        record = self.record_path(so)
        if not so.exists():
            return "absent"
        try:
            stored = json.loads(record.read_text())
        except FileNotFoundError:
            return "without its checksum record"
        except (OSError, ValueError) as exc:
            return f"with an unreadable checksum record ({exc})"
        if not isinstance(stored, dict) or stored.get("key") != key:
            return "written for another key (a foreign entry)"
        try:
            digest = file_sha256(so)
        except OSError as exc:
            return f"unreadable ({exc})"
        if stored.get("sha256") != digest:
            return "damaged (checksum mismatch)"
        return None

    def get(self, name: str, key: str, build: Callable[[Path], None]) -> Path:
        """The path of an intact shared object for (name, key). `build(path)` writes a new one
        at `path` (a temporary name) when the entry is absent or bad; it may raise."""
        so = self.path(name, key)
        if self.check(name, key) is None:
            self._touch(so)
            return so
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CacheError(f"compiled-code cache {self.directory}: cannot create it "
                             f"({exc})") from None
        with self._lock(so):
            why = self.check(name, key)  # another process may have built it meanwhile
            if why is None:
                self._touch(so)
                return so
            if why != "absent":
                msg = f"compiled-code cache entry {so} is {why}; rebuilding it"
                log.warning(msg)
                warnings.warn(msg, CacheWarning, stacklevel=2)
            self._build(so, key, build)
        self._evict(keep=so)
        return so

    # -- internals -------------------------------------------------------------------------
    def _build(self, so: Path, key: str, build: Callable[[Path], None]) -> None:
        self._remove_stale()
        fd, tmp = tempfile.mkstemp(dir=self.directory, prefix=f".{so.stem}.", suffix=".tmp")
        os.close(fd)
        rec_tmp = tmp + ".rec"
        try:
            build(Path(tmp))
            digest = file_sha256(Path(tmp))
            with open(rec_tmp, "w") as f:
                json.dump({"key": key, "sha256": digest, "size": os.path.getsize(tmp)}, f)
                f.flush()
                os.fsync(f.fileno())
            with open(tmp, "rb") as f:
                os.fsync(f.fileno())
            os.replace(tmp, so)
            os.replace(rec_tmp, self.record_path(so))
        except OSError as exc:
            raise CacheError(f"compiled-code cache {self.directory}: cannot write {so.name} "
                             f"({exc})") from None
        finally:
            for p in (tmp, rec_tmp):
                with contextlib.suppress(OSError):
                    os.unlink(p)

    @contextlib.contextmanager
    def _lock(self, so: Path):
        if fcntl is None:  # pragma: no cover
            yield
            return
        with open(so.with_suffix(".lock"), "a") as f:
            fcntl.flock(f, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(f, fcntl.LOCK_UN)

    @staticmethod
    def _touch(so: Path) -> None:
        with contextlib.suppress(OSError):
            os.utime(so)  # a use, for the least-recently-used bound

    def entries(self) -> list[tuple[float, int, Path]]:
        """(last use, bytes of shared object + record, path) of every entry."""
        out = []
        try:
            scan = list(os.scandir(self.directory))
        except OSError:
            return out
        for e in scan:
            if e.name.endswith(".so") and not e.name.startswith("."):
                try:
                    st = e.stat()
                except OSError:
                    continue
                out.append((st.st_mtime, st.st_size + 200, Path(e.path)))
        return out

    def _evict(self, keep: Path) -> None:
        def remove(path: Path) -> bool:
            for p in (path, self.record_path(path), path.with_suffix(".lock")):
                with contextlib.suppress(OSError):
                    p.unlink()
            return True

        evict_lru(self.entries(), self.max_bytes, keep, remove)

    def _remove_stale(self) -> None:
        remove_stale(self.directory, ".*.tmp*", STALE_TMP_S)
