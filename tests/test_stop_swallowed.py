"""A SIGTERM or a Ctrl-C during an IPOPT solve in the main process (`--workers 1`) stops the run.

CasADi's IPOPT interface checks for signals during a solve and turns the exception our
handler raises (or Python's default SIGINT handler raises) into a warning and an ended solve;
before `synth_cli.interrupts`, the run went on to its end after a SIGTERM, and before the
SIGINT handler of `stop_on_signals` after a Ctrl-C. The solves here are real IPOPT solves of
a small NLP. A process started with SIGINT ignored keeps ignoring it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import casadi as ca
import pytest

from synth_cli.interrupts import Stopped
from synth_cli.pipeline.executor import InlineExecutor, Job
from synth_cli.pipeline.signals import stop_on_signals


def _solves_for(seconds: float) -> int:
    """IPOPT solves of one small NLP, one after the other, for about `seconds`; how many
    ended (a stop swallowed by CasADi shows as nothing at all here)."""
    x = ca.SX.sym("x", 200)
    solver = ca.nlpsol("s", "ipopt", {"x": x, "f": ca.sumsqr(x - 1) + ca.sum1(ca.sin(x) ** 4),
                                      "g": ca.sumsqr(x) - 50},
                       {"print_time": 0, "ipopt.print_level": 0, "ipopt.sb": "yes",
                        "ipopt.max_iter": 3000, "ipopt.tol": 1e-30})
    t0, n = time.perf_counter(), 0
    while time.perf_counter() - t0 < seconds:
        solver(x0=ca.DM.rand(200), lbg=0, ubg=0)
        n += 1
    return n


def _signal_after(delay: float, signum: int = signal.SIGTERM) -> threading.Timer:
    timer = threading.Timer(delay, lambda: os.kill(os.getpid(), signum))
    timer.start()
    return timer


STOPS = [signal.SIGTERM, signal.SIGINT]


@pytest.mark.parametrize("signum", STOPS, ids=lambda s: signal.Signals(s).name)
def test_casadi_swallows_the_stop_inside_a_solve(signum, default_sigint):
    """The premise (if a casadi version stops swallowing it, the check is merely redundant)."""
    with stop_on_signals():
        timer = _signal_after(0.3, signum)
        try:
            assert _solves_for(1.5) > 0      # no Stopped escaped the solves
        except Stopped:
            pytest.skip("this casadi lets the stop through")
        finally:
            timer.join()


@pytest.mark.parametrize("signum", STOPS, ids=lambda s: signal.Signals(s).name)
def test_an_inline_job_whose_stop_was_swallowed_is_not_kept(signum, default_sigint):
    with stop_on_signals():
        timer = _signal_after(0.3, signum)
        outcomes = []
        with pytest.raises(Stopped) as err:
            for outcome in InlineExecutor().run([Job("a", _solves_for, 1.5),
                                                 Job("b", _solves_for, 1.5)]):
                outcomes.append(outcome)
        timer.join()
    assert err.value.signum == signum
    assert outcomes == []                    # neither job's outcome: the run stops at once


def test_the_record_is_cleared_when_the_run_ends():
    from synth_cli import interrupts

    with stop_on_signals():
        interrupts.request(signal.SIGHUP)
        with pytest.raises(Stopped):
            interrupts.check()
    interrupts.check()                       # nothing left for the next run in this process


def test_every_ctrl_c_interrupts_but_only_the_first_sigterm(default_sigint):
    """A second Ctrl-C still interrupts a stopping run (as Python's default handler does); a
    second SIGTERM is ignored. The first signal is the one recorded."""
    from synth_cli import interrupts

    with stop_on_signals():
        for _ in range(2):
            caught = None
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(1.0)              # the handler runs before this ends
            except KeyboardInterrupt as exc:  # (not pytest.raises: a plain one ends pytest)
                caught = exc
            assert isinstance(caught, Stopped) and caught.signum == signal.SIGINT
        os.kill(os.getpid(), signal.SIGTERM)  # after a stop: ignored
        assert interrupts.requested() == signal.SIGINT
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_process_started_with_sigint_ignored_keeps_ignoring_it():
    """As a non-interactive shell's background job (`synth run ... &`) is started: a SIGINT
    inside stop_on_signals changes nothing, and SIGTERM still stops."""
    code = textwrap.dedent("""
        import os, signal, time
        from synth_cli import interrupts
        from synth_cli.pipeline.signals import Stopped, stop_on_signals
        with stop_on_signals():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.2)                  # a handler would have run by now
            print("went on", signal.getsignal(signal.SIGINT) is signal.SIG_IGN,
                  interrupts.requested())
            try:
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(1.0)
            except Stopped as exc:
                print("stopped by", exc.signum)
        print("after", signal.getsignal(signal.SIGINT) is signal.SIG_IGN)
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, cwd=Path(__file__).resolve().parents[1],
                          preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split("\n")[:3] == ["went on True None", f"stopped by {signal.SIGTERM:d}",
                                           "after True"], proc.stdout
