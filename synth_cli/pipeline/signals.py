"""SIGTERM and SIGHUP stop a run like Ctrl-C; every stop signal is recorded.

Batch schedulers (SLURM at the time limit), `kill` and a closed terminal send SIGTERM and
SIGHUP. Inside `stop_on_signals()` each of them raises `Stopped`, a KeyboardInterrupt, in the
main thread, so the code that keeps the finished structures on Ctrl-C handles them too; the
exit status is 128 + the signal number (143 for SIGTERM, 129 for SIGHUP, 130 for SIGINT). Only
the first such signal interrupts; later ones arrive while the run is stopping and are ignored.

SIGINT (Ctrl-C) gets the same handler where it had Python's default one: it raises `Stopped`
every time, as the default raises KeyboardInterrupt (a second Ctrl-C still interrupts the
stopping run, as before), and the first one is recorded. A process started with SIGINT
ignored (a non-interactive shell's background job, `cmd &`) keeps ignoring it, and one with
any other handler keeps that. The record is what `interrupts.check` raises again where
CasADi's IPOPT interface swallowed the exception (`--workers 1`: loop 2 runs in this process).

Test hook: with `SYNTH_TEST_HOLD=PATH` in the environment a run waits after its first finished
structure until PATH is removed or a signal arrives (at most 10 minutes), so tests can
interrupt a run that would otherwise finish first.
"""

from __future__ import annotations

import contextlib
import os
import signal
import time

from .. import interrupts
from ..interrupts import Stopped  # noqa: F401 - the pipeline's name for it

SIGNALS = (signal.SIGTERM, signal.SIGHUP)  # always handled; SIGINT where Python's default is
HOLD_ENV = "SYNTH_TEST_HOLD"


def signal_number(exc: BaseException) -> int:
    """The signal behind an interrupt: SIGINT for a plain KeyboardInterrupt."""
    return getattr(exc, "signum", int(signal.SIGINT))


def exit_status(exc: BaseException) -> int:
    return 128 + signal_number(exc)


def signal_name(signum: int) -> str:
    return signal.Signals(signum).name


@contextlib.contextmanager
def stop_on_signals():
    """Within: SIGTERM and SIGHUP raise `Stopped` (once), SIGINT (if it had Python's default
    handler) raises it every time; the first is recorded for `interrupts.check`, which raises
    it again where something swallowed it (CasADi's IPOPT interface does). Restores the old
    handlers and clears the record."""

    def handler(signum, frame):
        if interrupts.requested() is not None and signum != signal.SIGINT:
            return  # only the first SIGTERM or SIGHUP interrupts
        interrupts.request(signum)
        raise Stopped(signum)

    old = {}
    handled = SIGNALS
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:  # not SIG_IGN
        handled = (*SIGNALS, signal.SIGINT)
    for s in handled:
        try:
            old[s] = signal.signal(s, handler)
        except ValueError:  # not the main thread: leave the defaults
            pass
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        interrupts.clear()


def hold_for_tests() -> None:
    """The `SYNTH_TEST_HOLD` hook (see the module text); does nothing without it."""
    path = os.environ.get(HOLD_ENV)
    if not path:
        return
    deadline = time.monotonic() + 600.0
    while os.path.exists(path) and time.monotonic() < deadline:
        time.sleep(0.02)
