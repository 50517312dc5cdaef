"""synth bench: the methods agree with each other and with Pinocchio; the JSON schema holds.

No timing is asserted; the timing helpers are tested on synthetic data.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from chains import random_chain, random_delta
from synth_cli.bench import run as bench_run
from synth_cli.symbolic.compiled import BoundCall
from synth_cli.bench.methods import (InvDyn, Pinocchio, RegMult, RegMultBatched,
                                     relative_deviation)
from synth_cli.bench.problem import Kernels, StackLayout, make_problem, random_deltas
from synth_cli.bench.report import robot_summary
from synth_cli.bench.timing import Protocol, Stats, linear_fit, measure
from synth_cli.cli.main import main
from synth_cli.errors import SolveError
from synth_cli.robots import REFERENCE_ROBOTS
from synth_cli.symbolic import delta_to_barycentric


@pytest.fixture(scope="module", params=list(REFERENCE_ROBOTS))
def problem(request):
    kernels = Kernels(request.param)
    rng = np.random.default_rng(3)
    return make_problem(kernels, 40, rng), random_deltas(kernels.delta0, 7, rng)


def test_random_deltas_are_physical_and_differ():
    kernels = Kernels("scara")
    deltas = random_deltas(kernels.delta0, 4, np.random.default_rng(0))
    assert len({tuple(d) for d in deltas}) == 4
    for d in deltas:
        for i in range(kernels.n):
            mass, _, inertia = delta_to_barycentric(d[10 * i:10 * i + 10])
            assert mass > 0 and np.linalg.eigvalsh(inertia).min() > 0


@pytest.mark.parametrize("layout", list(StackLayout))
def test_all_methods_agree(problem, layout):
    p, deltas = problem
    ref = InvDyn(p, "delta").torques(deltas)
    assert ref.shape == (7, 40, p.n) and np.abs(ref).max() > 0.1
    # a second, independent Newton-Euler: Pinocchio's RNEA
    pin_tau = Pinocchio(p).torques(deltas) if _has_pin() else ref
    assert relative_deviation(pin_tau, ref) <= 1e-9
    small_chunks = 8 * p.n_samples * p.n * 3  # three deltas per product: three chunks
    for m in (InvDyn(p, "beta"), RegMult(p, layout), RegMultBatched(p, layout),
              RegMultBatched(p, layout, max_chunk_bytes=small_chunks),
              RegMultBatched(p, layout, block_bytes=1),  # sample blocks of 16, 16, 8
              RegMultBatched(p, layout, max_chunk_bytes=small_chunks, block_bytes=1)):
        assert relative_deviation(m.torques(deltas), ref) <= 1e-9, m.name
    # each delta's torques differ from the others' (the methods do not reuse one result)
    assert relative_deviation(ref[1:], ref[:-1]) > 1e-3


def test_nonzero_layout_drops_only_zero_columns(problem):
    p, _ = problem
    k = p.kernels
    dense = k.regressor_dense(p.q, p.qd, p.qdd, k.rho, p.gravity_mps2)
    blocks = k.regressor_nonzero(p.q, p.qd, p.qdd, k.rho, p.gravity_mps2)
    for i, cols in enumerate(k.nonzero_columns):
        np.testing.assert_allclose(blocks[i].reshape(p.n_samples, -1), dense[:, i, cols],
                                   rtol=1e-12, atol=1e-12 * np.abs(dense).max())
        dropped = np.setdiff1d(np.arange(k.base.n_beta), cols)
        assert np.abs(dense[:, i, dropped]).max(initial=0.0) <= 1e-12
    assert sum(len(c) for c in k.nonzero_columns) == k.base.zero_mask.size - k.base.zeros[0]


def _has_pin():
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


@pytest.mark.skipif(not _has_pin(), reason="pin not installed")
def test_pinocchio_loop_on_random_chains():
    """The per-delta inertia update of the Pinocchio method, on chains with P joints, offsets,
    beta/b entries and a rotated base, against the symbolic Newton-Euler."""
    from synth_cli.bench.pinref import PinocchioChain
    from synth_cli.symbolic import build_model, compiled

    rng = np.random.default_rng(11)
    for _ in range(3):
        chain, rho = random_chain(rng)
        g = np.array([0.3, -1.0, -9.7])
        f = compiled(build_model(chain).invdyn)
        q, qd, qdd = (rng.uniform(-2, 2, (5, chain.n)) for _ in range(3))
        pc = PinocchioChain(chain, rho, g, random_delta(rng, chain.n))
        for _ in range(2):
            delta = random_delta(rng, chain.n)
            pc.set_delta(delta)
            out = np.empty((5, chain.n))
            pc.rnea_loop(list(q), list(qd), list(qdd), out)
            assert relative_deviation(out, f(q, qd, qdd, rho, g, delta)) <= 1e-9


def test_bound_call_rebinds_input_and_output():
    kernels = Kernels("scara")
    p = make_problem(kernels, 25, np.random.default_rng(1))
    d1, d2 = random_deltas(kernels.delta0, 2, np.random.default_rng(2))
    args = [p.q, p.qd, p.qdd, kernels.rho, p.gravity_mps2]
    a, b = np.empty((25, 4)), np.empty((25, 4))
    call = BoundCall(kernels.invdyn, [*args, d1], [a])
    call()
    call.rebind(5, d2, 0, b)
    call()
    np.testing.assert_array_equal(a, kernels.invdyn(*args, d1))
    np.testing.assert_array_equal(b, kernels.invdyn(*args, d2))
    assert relative_deviation(a, b) > 1e-3


def test_agreement_check_rejects_a_wrong_method(problem, monkeypatch):
    p, deltas = problem

    class Wrong(RegMult):
        def torques(self, d):
            t = super().torques(d)
            t[0, 0, 0] += 1e-7 * np.abs(t).max()
            return t

    with pytest.raises(SolveError, match="deviates from invdyn"):
        bench_run._check([InvDyn(p), Wrong(p)], deltas[:2])


@pytest.mark.parametrize("protocol", list(Protocol))
def test_measure_and_linear_fit_on_synthetic_data(protocol):
    calls = []

    def record(name):
        return lambda: calls.append(name)
    stats = measure({"a": record("a"), "b": record("b")}, repeats=4, protocol=protocol)
    assert stats["a"].repeats == 4 and stats["a"].min_s <= stats["a"].max_s
    expected = {Protocol.WARM: "ab" + "aabbbbaa" * 2, Protocol.COLD: "ab" + "abba" * 2,
                Protocol.SEQUENTIAL: "aaaaabbbbb"}[protocol]
    assert "".join(calls) == expected
    assert stats["b"].min_s <= stats["b"].median_s <= stats["b"].max_s
    fixed, slope = linear_fit([1, 2, 5, 10, 100], [2 + 3 * k for k in (1, 2, 5, 10, 100)])
    assert fixed == pytest.approx(2) and slope == pytest.approx(3)


def test_break_even_and_pinocchio_factor_from_known_lines():
    ks = [1, 2, 5, 10]

    def line(fixed, slope):
        return [Stats(fixed + slope * k, fixed + slope * k, fixed + slope * k, 1) for k in ks]
    r = bench_run.RobotResult("x", 2, 3, (5, 6), 100, "delta", {}, ks,
                              {"invdyn": line(0, 1.0), "regmult": line(2, 0.5),
                               "regmult_batched": line(2, 0.1), "pinocchio": line(0, 20.0)})
    s = robot_summary(r)
    assert s["break_even_k"]["model"] == pytest.approx(4.0)
    assert s["break_even_k"]["measured"] == 5
    assert s["ratios"]["regmult"][0] == pytest.approx(2.5)
    assert s["pinocchio_over_batched_per_delta"] == pytest.approx(200 / 3)


@pytest.fixture(scope="module")
def quick_json(tmp_path_factory):
    import contextlib
    import io

    png = tmp_path_factory.mktemp("bench") / "fig4.png"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        status = main(["bench", "--quick", "--format", "json", "--plot", str(png)])
    assert status == 0
    return json.loads(buf.getvalue()), png


def test_quick_json_schema(quick_json):
    doc, png = quick_json
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert doc["schema"] == "synth-bench/1"
    cfg, env = doc["config"], doc["environment"]
    assert cfg["iterations"] == list(bench_run.QUICK["iterations"]) and cfg["threads"] == 1
    assert env["blas"]["threads"] in (1, None) and "OPENBLAS_NUM_THREADS" in env["env"]
    for key in ("python", "numpy", "casadi", "cpu", "cpu_count", "synth"):
        assert env[key]
    assert set(doc["robots"]) == set(REFERENCE_ROBOTS)
    methods = {"invdyn", "regmult", "regmult_batched"} | ({"pinocchio"} if _has_pin() else set())
    for r in doc["robots"].values():
        assert set(r["methods"]) == methods
        assert max(r["agreement"].values()) <= 1e-9
        assert r["invdyn_variant"] in ("delta", "beta")
        for series in r["methods"].values():
            assert len(series["median_s"]) == len(r["iterations"])
            for lo, mid, hi in zip(series["min_s"], series["median_s"], series["max_s"]):
                assert 0 < lo <= mid <= hi
        inv = r["methods"]["invdyn"]["median_s"]
        reg = r["methods"]["regmult"]["median_s"]
        assert r["ratios"]["regmult"] == pytest.approx([a / b for a, b in zip(reg, inv)])
        assert set(r["break_even_k"]) == {"model", "measured"}
    sw = doc["ratio_sweep"]
    assert sw["robot"] == "lwr" and sw["samples"] == list(bench_run.QUICK["ratio_samples"])
    for m in ("regmult", "regmult_batched"):
        for k in sw["iterations"]:
            assert len(sw["ratios"][m][str(k)]) == len(sw["samples"])
    assert max(sw["agreement"].values()) <= 1e-9
    assert "batched_over_invdyn_k100" in doc["summary"]


@pytest.mark.parametrize("args, words", [
    (["--iterations", "1,x"], "--iterations"),
    (["--robots", "scara,puma"], "puma"),
    (["--threads", "0"], "--threads"),
])
def test_bad_options_are_one_line_exit_2(args, words, capsys):
    assert main(["bench", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err


def test_quick_text_and_blas_threads(quick_json):
    from synth_cli.bench.report import text
    from synth_cli.bench.threads import blas_info, set_blas_threads

    doc, _ = quick_json
    out = text(doc)
    for word in ("scara", "industrial", "lwr", "regmult_batched", "N_T"):
        assert word in out
    if blas_info()["library"] is None:
        pytest.skip("no OpenBLAS loaded")
    try:
        assert set_blas_threads(2) and blas_info()["threads"] == 2
    finally:
        set_blas_threads(1)
    assert blas_info()["threads"] == 1
