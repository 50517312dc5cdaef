"""A stop signal that code catching KeyboardInterrupt cannot lose.

`pipeline.signals.stop_on_signals` turns SIGTERM, SIGHUP and SIGINT (Ctrl-C) into `Stopped`,
raised by the signal handler wherever the main thread is. CasADi's IPOPT interface checks for
signals during a solve and turns the exception raised there into a warning
("KeyboardInterruptException") and an ended solve: with `--workers 1`, where loop 2 runs in
the main process, the run went on to the end after a SIGTERM (the handler raises only once),
and the first Ctrl-C was lost in the same way. So the handler also records the signal here,
and the places after an IPOPT solve and after each inline job call `check`, which raises it
again. This module sits at the bottom of the package: kinematics and the pipeline both use it.
"""

from __future__ import annotations

import signal

_pending: list[int] = []


class Stopped(KeyboardInterrupt):
    """A stop signal arrived (signum: which; SIGINT gives exit status 130 as a plain
    KeyboardInterrupt does)."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


def request(signum: int) -> None:
    """Record a stop signal (the first one counts)."""
    if not _pending:
        _pending.append(int(signum))


def requested() -> int | None:
    """The recorded stop signal, if any."""
    return _pending[0] if _pending else None


def clear() -> None:
    _pending.clear()


def check() -> None:
    """Raise `Stopped` if a stop signal was recorded (again, if something swallowed it)."""
    if _pending:
        raise Stopped(requested())
