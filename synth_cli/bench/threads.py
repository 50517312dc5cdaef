"""BLAS and OpenMP thread settings: report them, and set the BLAS thread count at run time.

threadpoolctl is not a dependency; numpy's OpenBLAS exports `*openblas_set_num_threads*`, which
is found in the shared objects this process has loaded and called through ctypes. Setting the
environment variables only helps before numpy is imported; the command does that as well.
"""

from __future__ import annotations

import ctypes
import os
from pathlib import Path

ENV_KEYS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "SYNTH_THREADS")
_SET = ("scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
        "openblas_set_num_threads64_", "openblas_set_num_threads")
_GET = ("scipy_openblas_get_num_threads64_", "scipy_openblas_get_num_threads",
        "openblas_get_num_threads64_", "openblas_get_num_threads")
_CONFIG = ("scipy_openblas_get_config64_", "scipy_openblas_get_config",
           "openblas_get_config64_", "openblas_get_config")


def set_env_threads(threads: int) -> None:
    """Thread environment for libraries not yet loaded (call before numpy is imported)."""
    for key in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[key] = str(threads)


def _loaded_openblas() -> list[str]:
    try:
        maps = Path("/proc/self/maps").read_text().splitlines()
    except OSError:
        return []
    paths = {line.split()[-1] for line in maps if "openblas" in line.lower() and "/" in line}
    return sorted(paths)


def _symbol(lib, names):
    for name in names:
        fn = getattr(lib, name, None)
        if fn is not None:
            return fn
    return None


def _libraries():
    import numpy  # noqa: F401  (loads the BLAS numpy was built with)

    for path in _loaded_openblas():
        try:
            yield path, ctypes.CDLL(path)
        except OSError:
            continue


def set_blas_threads(threads: int) -> bool:
    """Set the thread count of every loaded OpenBLAS; False when none was found."""
    done = False
    for _, lib in _libraries():
        fn = _symbol(lib, _SET)
        if fn is not None:
            fn.argtypes = [ctypes.c_int]
            fn(int(threads))
            done = True
    return done


def blas_info() -> dict:
    """{'library', 'config', 'threads'} of the first loaded OpenBLAS (None where unknown)."""
    for path, lib in _libraries():
        get, config = _symbol(lib, _GET), _symbol(lib, _CONFIG)
        if get is None:
            continue
        get.restype = ctypes.c_int
        text = None
        if config is not None:
            config.restype = ctypes.c_char_p
            text = config().decode(errors="replace").strip()
        return {"library": Path(path).name, "config": text, "threads": int(get())}
    return {"library": None, "config": None, "threads": None}


def env_threads() -> dict:
    return {key: os.environ.get(key) for key in ENV_KEYS}
