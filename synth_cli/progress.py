"""Progress bars live here only: library code takes a factory (or None) and never draws."""

from __future__ import annotations

import sys


def bar_factory(enabled: bool, desc: str = "structures", unit: str = "structure"):
    """A tqdm factory when enabled and stderr is a terminal, else None."""
    if not enabled or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    def make(total: int, initial: int = 0):
        return tqdm(total=total, initial=initial, desc=desc, unit=unit, file=sys.stderr,
                    dynamic_ncols=True)

    return make
