"""A SIGTERM during an IPOPT solve in the main process (`--workers 1`) stops the run.

CasADi's IPOPT interface checks for signals during a solve and turns the exception our
handler raises into a warning and an ended solve; before `synth_cli.interrupts`, the run went
on to its end after a SIGTERM. The solves here are real IPOPT solves of a small NLP.
"""

from __future__ import annotations

import os
import signal
import threading
import time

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


def _term_after(delay: float) -> threading.Timer:
    timer = threading.Timer(delay, lambda: os.kill(os.getpid(), signal.SIGTERM))
    timer.start()
    return timer


def test_casadi_swallows_the_stop_inside_a_solve():
    """The premise (if a casadi version stops swallowing it, the check is merely redundant)."""
    with stop_on_signals():
        timer = _term_after(0.3)
        try:
            assert _solves_for(1.5) > 0      # no Stopped escaped the solves
        except Stopped:
            pytest.skip("this casadi lets the stop through")
        finally:
            timer.join()


def test_an_inline_job_whose_stop_was_swallowed_is_not_kept():
    with stop_on_signals():
        timer = _term_after(0.3)
        outcomes = []
        with pytest.raises(Stopped) as err:
            for outcome in InlineExecutor().run([Job("a", _solves_for, 1.5),
                                                 Job("b", _solves_for, 1.5)]):
                outcomes.append(outcome)
        timer.join()
    assert err.value.signum == signal.SIGTERM
    assert outcomes == []                    # neither job's outcome: the run stops at once


def test_the_record_is_cleared_when_the_run_ends():
    from synth_cli import interrupts

    with stop_on_signals():
        interrupts.request(signal.SIGHUP)
        with pytest.raises(Stopped):
            interrupts.check()
    interrupts.check()                       # nothing left for the next run in this process
