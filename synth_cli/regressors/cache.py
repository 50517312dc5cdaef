"""HDF5 cache of regressor stacks, one file per key.

An entry is `<dir>/<key[:2]>/<key>.h5`, written to a temporary file in the same folder and moved
into place with `os.replace`, so a reader sees either nothing or a complete file, whatever
concurrent writers do and even when a writer is killed mid-write (its temporary file is left
behind and removed later). The joint-wrench stack is stored sparse: only the entries of its
(6n, 10n) plane that are not +0.0 at some sample (`phi_wrench_columns`, flat indices; about 20 %
of them) with their values at every sample (`phi_wrench_values`, uncompressed); reading it back
gives the same bits (-0.0 and every other value are kept, the dropped entries are +0.0 at every
sample). The LZF-compressed dense stack this replaced took 25-40 ms to decompress per planar
entry, the sparse one 1-2 ms, and it is smaller. The trajectory samples are chunked and
LZF-compressed. Entries of the dense layout written before (attribute `format` without
"-sparse") are read as well: the key is unchanged. Every entry stores its key and a SHA-256
checksum of its stored arrays; an entry that fails either check, or cannot be read at all, is
rebuilt with a warning and never used.

Default folder: `$SYNTH_CACHE_DIR/regressors`, else `$XDG_CACHE_HOME/synth/regressors`, else
`~/.cache/synth/regressors`. The folder is bounded (default 2 GiB, `$SYNTH_CACHE_MAX_BYTES`):
after a store that takes it over the bound, the least recently used entries are removed until
it is below 80 % of it (a hit counts as a use).

A store that fails (a full or read-only cache disk) does not fail the computation: the stack
is returned, one warning says so, and this process stores no further stacks in that folder.
"""

from __future__ import annotations

import hashlib
import io
import logging
import os
import tempfile
import warnings
from pathlib import Path

import h5py
import numpy as np

from .. import __version__
from ..cachedir import cache_folder, evict_lru, max_bytes, remove_stale
from ..errors import CacheError, CacheWarning
from ..symbolic import BaseParameters
from .stack import FORMAT, RegressorStack, compute_stack, stack_key

log = logging.getLogger(__name__)
_ARRAYS = ("rho", "gravity", "q", "qd", "qdd", "t", "K", "independent", "zero_mask",
           "phi_beta", "phi_wrench_shape", "phi_wrench_columns", "phi_wrench_values")
SPARSE = FORMAT + "-sparse"  # the layout written: phi_wrench sparse
# entry layouts read (attribute `format` -> stored arrays, the checksum's order); the key
# (stack.FORMAT) stays: entries written before the sparse layout are still hits
_LAYOUTS = {FORMAT: _ARRAYS[:10] + ("phi_wrench",), SPARSE: _ARRAYS}
_COMPRESSED = {"phi_beta", "q", "qd", "qdd"}
STALE_TMP_S = 3600.0


def _max_bytes() -> int:
    return max_bytes("SYNTH_CACHE_MAX_BYTES")


def default_cache_dir() -> Path:
    return cache_folder("regressors")


def _unlink(path: Path) -> bool:
    try:
        path.unlink()
        return True
    except OSError:
        return False


def _checksum(key: str, arrays: dict[str, np.ndarray | None], names=_ARRAYS) -> str:
    h = hashlib.sha256(key.encode())
    for name in names:
        a = arrays.get(name)
        h.update(f"|{name}:".encode())
        if a is not None:
            a = np.ascontiguousarray(a)
            h.update(f"{a.dtype.str}{a.shape}".encode())
            h.update(a.tobytes())
    return h.hexdigest()


def sparse_columns(phi: np.ndarray) -> dict[str, np.ndarray]:
    """A stack (N, ...) as its shape, the flat indices of the entries that are not +0.0 at
    some sample, and their values (N, k); `dense` gives the same bits back."""
    phi = np.ascontiguousarray(phi, dtype=np.float64)
    flat = phi.reshape(phi.shape[0], -1)
    columns = np.flatnonzero((flat.view(np.uint64) != 0).any(axis=0)).astype(np.int64)
    return {"phi_wrench_shape": np.asarray(phi.shape, dtype=np.int64),
            "phi_wrench_columns": columns,
            "phi_wrench_values": np.ascontiguousarray(flat[:, columns])}


def dense(shape, columns, values) -> np.ndarray:
    """The stack `sparse_columns` was given."""
    shape = tuple(int(v) for v in shape)
    out = np.zeros((shape[0], int(np.prod(shape[1:], dtype=np.int64))))
    out[:, columns] = values
    return out.reshape(shape)


def _stack_arrays(s: RegressorStack) -> dict[str, np.ndarray | None]:
    out = {"rho": s.rho, "gravity": s.gravity, "q": s.q, "qd": s.qd, "qdd": s.qdd, "t": s.t,
           "K": s.base.K, "independent": np.asarray(s.base.independent, dtype=np.int64),
           "zero_mask": np.asarray(s.base.zero_mask, dtype=bool), "phi_beta": s.phi_beta}
    if s.phi_wrench is not None:
        out.update(sparse_columns(s.phi_wrench))
    return out


class RegressorCache:
    """Regressor stacks on disk, keyed by `stack_key`."""

    def __init__(self, directory=None, max_bytes: int | None = None):
        self.directory = Path(directory) if directory is not None else default_cache_dir()
        self.max_bytes = _max_bytes() if max_bytes is None else int(max_bytes)

    def path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.h5"

    # -- reading ---------------------------------------------------------------------------
    def load(self, key: str, chain) -> RegressorStack | None:
        """The stored stack for `key`, or None when absent or unusable (with a warning)."""
        path = self.path(key)
        if not path.exists():
            return None
        try:
            with h5py.File(path, "r") as f:
                layout = _LAYOUTS.get(f.attrs.get("format"))
                if f.attrs.get("key") != key or layout is None:
                    raise CacheError(f"{path}: stored key does not match")
                present = set(f)
                arrays = {name: (f[name][()] if name in present else None) for name in layout}
                names = tuple(str(x) for x in f.attrs["names"])
                stored = f.attrs.get("checksum")
        except (OSError, KeyError, ValueError, CacheError) as exc:
            self._bad(path, f"unreadable ({exc})")
            return None
        if stored != _checksum(key, arrays, layout):
            self._bad(path, "checksum mismatch")
            return None
        try:
            os.utime(path)  # a use, for the least-recently-used bound
        except OSError:
            pass
        base = BaseParameters(tuple(int(i) for i in arrays["independent"]), names,
                              tuple(arrays["rho"].tolist()), arrays["K"], arrays["zero_mask"])
        phi_wrench = arrays.get("phi_wrench")  # the dense layout
        if arrays.get("phi_wrench_shape") is not None:
            phi_wrench = dense(arrays["phi_wrench_shape"], arrays["phi_wrench_columns"],
                               arrays["phi_wrench_values"])
        return RegressorStack(chain, arrays["rho"], arrays["gravity"], arrays["t"], arrays["q"],
                              arrays["qd"], arrays["qdd"], base, arrays["phi_beta"],
                              phi_wrench, key, from_cache=True)

    def _bad(self, path: Path, why: str) -> None:
        msg = f"regressor cache entry {path} is {why}; rebuilding it"
        log.warning(msg)
        warnings.warn(msg, CacheWarning, stacklevel=3)

    # -- writing ---------------------------------------------------------------------------
    def store(self, stack: RegressorStack) -> Path:
        path = self.path(stack.key)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._remove_stale(path.parent)
            # built in memory: HDF5 never writes to the disk itself (a write failing inside
            # HDF5, e.g. on a full disk, damages its state up to a segmentation fault)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{stack.key[:16]}.",
                                       suffix=".tmp")
            try:
                with os.fdopen(fd, "wb") as f:
                    buffer = io.BytesIO()
                    self._write(buffer, stack)
                    f.write(buffer.getbuffer())
                    f.flush()
                    os.fsync(f.fileno())
                os.replace(tmp, path)
            finally:
                if os.path.exists(tmp):
                    os.unlink(tmp)
        except OSError as exc:
            reason = exc.strerror or str(exc)
            raise CacheError(f"regressor cache {self.directory}: cannot write entry "
                             f"{stack.key[:16]} ({reason})") from None
        self._evict(keep=path)
        return path

    def _evict(self, keep: Path) -> None:
        """Remove least recently used entries while the folder is above its bound."""
        entries = []
        for sub in self.directory.glob("??"):
            try:
                for e in os.scandir(sub):
                    if e.name.endswith(".h5") and e.is_file():
                        st = e.stat()
                        entries.append((st.st_mtime, st.st_size, Path(e.path)))
            except OSError:
                continue
        evict_lru(entries, self.max_bytes, keep, _unlink)

    @staticmethod
    def _write(buffer, stack: RegressorStack) -> None:
        arrays = _stack_arrays(stack)
        with h5py.File(buffer, "w") as f:
            f.attrs["format"] = SPARSE
            f.attrs["key"] = stack.key
            f.attrs["synth_version"] = __version__
            f.attrs["chain"] = repr(stack.chain)
            f.attrs["names"] = np.array(stack.base.names, dtype=h5py.string_dtype())
            for name, a in arrays.items():
                if a is None:
                    continue
                if name in _COMPRESSED and a.size > 1024:
                    chunks = (min(a.shape[0], 128),) + a.shape[1:]
                    f.create_dataset(name, data=a, chunks=chunks, compression="lzf",
                                     shuffle=True)
                else:
                    f.create_dataset(name, data=a)
            f.attrs["checksum"] = _checksum(stack.key, arrays)

    @staticmethod
    def _remove_stale(folder: Path) -> None:
        remove_stale(folder, ".*.tmp", STALE_TMP_S)


_UNWRITABLE: set[Path] = set()  # cache folders a store failed in (warned once per process)


def _resolve(cache) -> RegressorCache | None:
    if cache is False:
        return None
    if isinstance(cache, RegressorCache):
        return cache
    return RegressorCache(cache)


def regressor_stack(chain, rho, q, qd, qdd, gravity, t=None, *, cache=None,
                    wrenches: bool = True) -> RegressorStack:
    """The regressor stacks of a candidate, from the cache when present and valid.

    cache: None (default folder), a folder path, a RegressorCache, or False (no cache).
    """
    store = _resolve(cache)
    if store is None:
        return compute_stack(chain, rho, q, qd, qdd, gravity, t, wrenches)
    key = stack_key(chain, rho, q, qd, qdd, gravity, t, wrenches)
    hit = store.load(key, chain)
    if hit is not None:
        return hit
    stack = compute_stack(chain, rho, q, qd, qdd, gravity, t, wrenches)
    if store.directory not in _UNWRITABLE:
        try:
            store.store(stack)
        except CacheError as exc:  # a full cache disk must not fail the run
            _UNWRITABLE.add(store.directory)
            log.warning("%s; going on without storing regressor stacks in this process", exc)
    return stack
