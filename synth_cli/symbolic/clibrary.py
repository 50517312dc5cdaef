"""Hand-written C kernels (loop 3's sample passes, the tool-deflection pass): built once per
machine into the checksummed compiled-code cache (`codecache.CodeCache`) and loaded with
ctypes; None where there is no compiler, SYNTH_NO_CODEGEN is set or the build fails (logged
once per kernel: the caller then stays on numpy)."""

from __future__ import annotations

import ctypes
import logging
import shutil
import subprocess
import tempfile
from pathlib import Path

log = logging.getLogger(__name__)
# -ffp-contract=off: no fusing but the source's explicit fma/fmaf (the numpy paths' rounding)
FLAGS = ("-O3", "-march=native", "-ffp-contract=off", "-fno-math-errno", "-fPIC", "-shared")


def _build(cc: str, name: str, source: str, what: str, so: Path) -> None:
    from ..errors import SolveError

    with tempfile.TemporaryDirectory(dir=so.parent) as tmp:
        (Path(tmp) / f"{name}.c").write_text(source)
        proc = subprocess.run([cc, *FLAGS, f"{name}.c", "-o", "out.so", "-lm"], cwd=tmp,
                              capture_output=True, text=True)
        if proc.returncode != 0:
            raise SolveError(f"compiling the {what} failed: {proc.stderr.strip()[:500]}")
        shutil.copyfile(Path(tmp) / "out.so", so)


def c_library(name: str, source: str, what: str) -> ctypes.CDLL | None:
    """The shared object of `source` (cache entry `name`; `what` names it in messages)."""
    from ..errors import SolveError
    from .codecache import CodeCache
    from .compiled import _compiler, cache_dir, library_key

    cc = _compiler()
    if cc is None:
        return None
    key = library_key(source, " ".join(FLAGS))
    try:
        so = CodeCache(cache_dir()).get(name, key,
                                        lambda path: _build(cc, name, source, what, path))
        return ctypes.CDLL(str(so))
    except (OSError, SolveError) as exc:  # CacheError is an OSError
        log.warning("%s not available (%s); using numpy", what,
                    str(exc).splitlines()[0][:300] if str(exc) else type(exc).__name__)
        return None
