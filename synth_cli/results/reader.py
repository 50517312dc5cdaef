"""Reading a results file (for `synth show`, `synth plot`, `synth export-urdf` and tests)."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from ..errors import CacheError, ConfigError
from . import layout as L
from .pareto import GlobalFront, read_global
from .record import StructureResult


class ResultsReader:
    def __init__(self, path):
        self.path = Path(path)
        if not self.path.is_file():
            raise ConfigError(f"{self.path}: no such results file")
        try:
            with h5py.File(self.path, "r") as f:
                if f.attrs.get("format") != L.FORMAT:
                    raise ConfigError(f"{self.path}: not a synth results file")
                self.format_version = int(f.attrs["format_version"])
                if self.format_version != L.FORMAT_VERSION:
                    raise ConfigError(f"{self.path}: results format version "
                                      f"{self.format_version} is not supported")
                self.attrs = {k: (v.item() if isinstance(v, np.generic) else v)
                              for k, v in f.attrs.items()}
                self.task_text = f[L.TASK][()].decode() if isinstance(f[L.TASK][()], bytes) \
                    else str(f[L.TASK][()])
                self.trajectory = {k: f[L.TRAJECTORY][k][()] for k in f[L.TRAJECTORY]}
                self.gravity = f[L.GRAVITY][()]
                rank = f[L.RANKING]
                self.ranking = [(_s(n), _s(s), float(o)) for n, s, o in
                                zip(rank["names"][()], rank["status"][()], rank["objective"][()])]
        except OSError as exc:
            raise CacheError(f"{self.path}: unreadable results file ({exc})") from None

    @property
    def names(self) -> list[str]:
        return [n for n, _, _ in self.ranking]

    def global_front(self) -> GlobalFront | None:
        """The non-dominated designs across structures (None for a single-objective run)."""
        with h5py.File(self.path, "r") as f:
            return read_global(f[L.PARETO]) if L.PARETO in f else None

    def structure(self, name: str) -> StructureResult:
        with h5py.File(self.path, "r") as f:
            if name not in f[L.STRUCTURES]:
                raise ConfigError(f"{self.path}: no structure {name!r}; it has "
                                  f"{', '.join(sorted(f[L.STRUCTURES])) or 'none'}")
            try:
                return L.read_structure(f[L.STRUCTURES][name], name)
            except ValueError as exc:
                raise CacheError(f"{self.path}: {exc}") from None


def _s(x) -> str:
    return x.decode() if isinstance(x, bytes) else str(x)
