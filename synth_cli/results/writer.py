"""Writing the results file so that a run killed at any moment loses nothing.

Each finished structure is first written to its own shard `<results>.parts/<name>.h5` under a
temporary name and moved into place (atomic). The results file itself is rebuilt from the
header and all shards into a temporary file that replaces it atomically, so the file on disk is
always a complete, readable HDF5 file; it lags behind the shards by at most a few seconds
during a run (rebuilds are throttled) and is final when the run ends, after which the shard
folder is removed. `--resume` reads both and skips every finished structure.

During a run the file is kept open in memory (`_Snapshot`): a rebuild adds only the structures
that finished since the last one and rewrites the ranking, then the whole file's bytes replace
the file on disk (a run no longer serializes every structure again at every rebuild). The final
file comes from the same snapshot (marked complete; the same datasets and attributes as a file
written from scratch, which serialized every structure again at the end of the run: 0.3-0.8 s
for the planar example at load 7); the file left by an interrupted run, and a final file
without a snapshot, are written from scratch.
"""

from __future__ import annotations

import errno
import io
import logging
import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .. import __version__
from ..errors import CacheError, ConfigError, WriteError
from . import layout as L
from .pareto import global_front, write_global
from .record import StructureResult

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunHeader:
    """What identifies a run: resuming requires the same task (by hash) and seed."""

    seed: int
    task_text: str
    task_sha256: str
    trajectory: dict[str, np.ndarray]
    gravity: np.ndarray
    structures: tuple[str, ...]
    environment: str = ""  # the task's environment and bodies as JSON (root attribute)


def _write_header(f: h5py.File, header: RunHeader, complete: bool) -> None:
    f.attrs["format"] = L.FORMAT
    f.attrs["format_version"] = L.FORMAT_VERSION
    f.attrs["synth_version"] = __version__
    f.attrs["seed"] = int(header.seed)
    f.attrs["task_sha256"] = header.task_sha256
    f.attrs["complete"] = bool(complete)
    if header.environment:
        f.attrs[L.ENVIRONMENT] = header.environment
    f.attrs["structures_requested"] = np.array(header.structures, dtype=object).astype(L.STR) \
        if header.structures else np.array([], dtype=L.STR)
    f.create_dataset(L.TASK, data=header.task_text, dtype=L.STR)
    traj = f.create_group(L.TRAJECTORY)
    for key, value in header.trajectory.items():
        traj.create_dataset(key, data=np.asarray(value, dtype=np.float64))
    f.create_dataset(L.GRAVITY, data=np.asarray(header.gravity, dtype=np.float64))


def _check_identity(path: Path, attrs, header: RunHeader) -> None:
    if attrs.get("format") != L.FORMAT:
        raise ConfigError(f"{path}: not a synth results file; use --overwrite to replace it")
    if int(attrs.get("format_version", -1)) != L.FORMAT_VERSION:
        raise ConfigError(f"{path}: results format version {attrs.get('format_version')} "
                          f"cannot be resumed by this synth (version {L.FORMAT_VERSION})")
    if attrs.get("task_sha256") != header.task_sha256 or int(attrs.get("seed")) != header.seed:
        raise ConfigError(f"{path}: written for another task or seed; resume needs the same "
                          f"task file and --seed, or use --overwrite")


def _free_bytes(folder: Path) -> int | None:
    try:
        st = os.statvfs(folder)
    except (OSError, AttributeError):
        return None
    return st.f_bavail * st.f_frsize


def _reason(exc: BaseException) -> str:
    """One line for a failed write; h5py reports a full disk as OSError or RuntimeError."""
    text = str(exc)
    if getattr(exc, "errno", None) == errno.ENOSPC or "errno = 28" in text \
            or "No space left" in text:
        return "No space left on device"
    if getattr(exc, "errno", None) == errno.EDQUOT or "errno = 122" in text:
        return "Disk quota exceeded"
    first = text.splitlines()[0] if text else type(exc).__name__
    return (getattr(exc, "strerror", None) or first)[:300]


def _size(b: float) -> str:
    return f"{b / 1e3:.0f} kB" if b < 1e6 else f"{b / 1e6:.1f} MB"


def write_atomically(target: Path, write, need_bytes: int = 0) -> None:
    """write(buffer) builds an HDF5 file in memory (h5py on a BytesIO); its bytes go to a
    temporary file beside `target`, which then replaces it. HDF5 itself never writes to the
    disk: a full disk fails a plain write (HDF5 leaves its library state damaged, up to a
    segmentation fault, when a write fails inside it). Any failure leaves no temporary file; a
    failed write becomes one WriteError line. need_bytes (a lower bound) is checked first."""
    free = _free_bytes(target.parent)
    if free is not None and need_bytes > free:
        raise WriteError(f"{target}: cannot write: No space left on device (needs at least "
                         f"{_size(need_bytes)}, {_size(free)} free)")
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        buffer = io.BytesIO()
        write(buffer)
        with open(tmp, "wb") as f:
            f.write(buffer.getbuffer())
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, WriteError):
            raise
        raise WriteError(f"{target}: cannot write: {_reason(exc)}") from None
    except BaseException:  # Ctrl-C, SIGTERM: the previous file stays, no debris
        tmp.unlink(missing_ok=True)
        raise


def _array_bytes(r: StructureResult) -> int:
    """The numbers of a result (a lower bound of its size on disk)."""
    total = 0
    for value in vars(r).values():
        values = value.values() if isinstance(value, dict) else (value,)
        total += sum(v.nbytes for v in values if isinstance(v, np.ndarray))
    return total


def check_output_folder(path) -> None:
    """ConfigError unless the folder of the results file `path` exists and is writable."""
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise ConfigError(f"{path}: output folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise ConfigError(f"{path}: output folder {folder} is not writable")


class ResultsWriter:
    def __init__(self, path, header: RunHeader, *, resume: bool = False,
                 overwrite: bool = False, min_rebuild_interval_s: float = 2.0):
        self.path = Path(path)
        self.parts = self.path.with_name(self.path.name + ".parts")
        self.header = header
        self.min_interval = min_rebuild_interval_s
        self._last_rebuild = 0.0
        self._rebuild_cost = 0.0
        self._snapshot: _Snapshot | None = None
        self.results: dict[str, StructureResult] = {}
        check_output_folder(self.path)
        exists = self.path.exists() or self.parts.exists()
        if exists and not (resume or overwrite):
            raise ConfigError(f"{self.path} exists; use --resume to complete it or --overwrite "
                              f"to replace it")
        if overwrite and not resume:
            shutil.rmtree(self.parts, ignore_errors=True)
        elif resume:
            self._load_existing()
        try:
            self.parts.mkdir(exist_ok=True)
        except OSError as exc:
            raise WriteError(f"{self.parts}: cannot create: {_reason(exc)}") from None

    # -- resume --------------------------------------------------------------------------
    def _load_existing(self) -> None:
        if self.path.exists():
            try:
                with h5py.File(self.path, "r") as f:
                    _check_identity(self.path, f.attrs, self.header)
                    for name in f.get(L.STRUCTURES, {}):
                        try:
                            self.results[name] = L.read_structure(f[L.STRUCTURES][name], name)
                        except (ValueError, KeyError, OSError) as exc:
                            log.warning("%s: structure %s is unreadable (%s); recomputing it",
                                        self.path, name, exc)
            except OSError as exc:
                raise CacheError(f"{self.path}: unreadable results file ({exc}); use "
                                 f"--overwrite to start again") from None
        if self.parts.is_dir():
            for shard in sorted(self.parts.glob("*.h5")):
                try:
                    with h5py.File(shard, "r") as f:
                        _check_identity(shard, f.attrs, self.header)
                        name = f.attrs["name"]
                        self.results[name] = L.read_structure(f["structure"], name)
                except ConfigError:
                    raise
                except (ValueError, KeyError, OSError) as exc:
                    log.warning("%s: unreadable shard (%s); recomputing it", shard, exc)
                    shard.unlink(missing_ok=True)

    def done(self) -> set[str]:
        return set(self.results)

    # -- writing -------------------------------------------------------------------------
    def _shard_path(self, name: str) -> Path:
        return self.parts / f"{name}.h5"

    def _write_shard(self, r: StructureResult) -> None:
        def write(buffer):
            with h5py.File(buffer, "w") as f:
                f.attrs["format"] = L.FORMAT
                f.attrs["format_version"] = L.FORMAT_VERSION
                f.attrs["task_sha256"] = self.header.task_sha256
                f.attrs["seed"] = int(self.header.seed)
                f.attrs["name"] = r.name
                L.write_structure(f.create_group("structure"), r)
        write_atomically(self._shard_path(r.name), write, _array_bytes(r))

    def add(self, r: StructureResult) -> None:
        self._write_shard(r)
        self.results[r.name] = r
        if time.monotonic() - self._last_rebuild >= max(self.min_interval,
                                                        5 * self._rebuild_cost):
            self._update()

    def ranking(self) -> list[StructureResult]:
        return sorted(self.results.values(), key=lambda r: r.sort_key)

    def shards(self) -> list[Path]:
        return sorted(self.parts.glob("*.h5")) if self.parts.is_dir() else []

    def _need_bytes(self) -> int:
        need = 0  # about the shards' size: they hold the same structures
        for shard in self.shards():
            try:
                need += shard.stat().st_size
            except OSError:
                pass
        return int(0.9 * need)

    def rebuild(self, complete: bool) -> None:
        """Write the whole file from scratch (the final file, an interrupted run's file)."""
        self._drop_snapshot()
        start = time.monotonic()
        write_atomically(self.path, lambda buffer: self._write_file(buffer, complete),
                         self._need_bytes())
        self._last_rebuild = time.monotonic()
        self._rebuild_cost = self._last_rebuild - start

    def _update(self, complete: bool = False) -> None:
        """The file on disk with every result so far, from the snapshot."""
        start = time.monotonic()
        try:
            if self._snapshot is None:
                self._snapshot = _Snapshot(self.header)
            data = self._snapshot.update(self.results, self.ranking(), complete)
        except BaseException:  # a half-written snapshot is never used again
            self._drop_snapshot()
            raise
        write_atomically(self.path, lambda buffer: buffer.write(data), self._need_bytes())
        self._last_rebuild = time.monotonic()
        self._rebuild_cost = self._last_rebuild - start

    def _drop_snapshot(self) -> None:
        if self._snapshot is not None:
            self._snapshot.close()
            self._snapshot = None

    def _write_file(self, buffer, complete: bool) -> None:
        with h5py.File(buffer, "w") as f:
            _write_header(f, self.header, complete)
            group = f.create_group(L.STRUCTURES)
            for name in sorted(self.results):
                L.write_structure(group.create_group(name), self.results[name])
            _write_ranking(f, self.ranking())

    def finalize(self) -> None:
        """Write the complete file (from the snapshot when there is one) and remove the
        shards."""
        missing = set(self.header.structures) - set(self.results)
        if self._snapshot is not None:
            self._update(complete=not missing)
            self._drop_snapshot()
        else:
            self.rebuild(complete=not missing)
        if not missing:
            shutil.rmtree(self.parts, ignore_errors=True)


def _write_ranking(f: h5py.File, ranked: list[StructureResult]) -> None:
    """`ranking/` and the global Pareto front (recomputed from every structure)."""
    rank = f.create_group(L.RANKING)
    rank.create_dataset("names", data=np.array([r.name for r in ranked], dtype=object),
                        dtype=L.STR)
    rank.create_dataset("status", data=np.array([r.status.value for r in ranked],
                                                dtype=object), dtype=L.STR)
    rank.create_dataset("objective", data=np.array([r.objective for r in ranked],
                                                   dtype=np.float64))
    front = global_front({r.name: r.pareto for r in ranked})
    if front is not None:
        write_global(f.create_group(L.PARETO), front)


class _Snapshot:
    """An unfinished results file open in memory: each structure is serialized once, the
    ranking is rewritten at every update; `update` returns the bytes of a complete file."""

    def __init__(self, header: RunHeader):
        self.buffer = io.BytesIO()
        self.file = h5py.File(self.buffer, "w")
        _write_header(self.file, header, complete=False)
        self.group = self.file.create_group(L.STRUCTURES)
        self.written: dict[str, StructureResult] = {}

    def update(self, results: dict[str, StructureResult], ranked,
               complete: bool = False) -> bytes:
        self.file.attrs["complete"] = bool(complete)
        for name in sorted(results):
            if self.written.get(name) is not results[name]:
                if name in self.group:
                    del self.group[name]
                L.write_structure(self.group.create_group(name), results[name])
                self.written[name] = results[name]
        for key in (L.RANKING, L.PARETO):
            if key in self.file:
                del self.file[key]
        _write_ranking(self.file, ranked)
        self.file.flush()
        return self.buffer.getvalue()

    def close(self) -> None:
        try:
            self.file.close()
        except Exception:  # noqa: BLE001 - an interrupted snapshot is only discarded
            pass
