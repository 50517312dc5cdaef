"""Loop 1: counts, the task-DoF check against the CasADi model, CLI, generated lists."""

import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from synth_cli.cli.main import main
from synth_cli.dof import TaskDoF
from synth_cli.errors import ConfigError
from synth_cli.structures import enumerate_structures, get_structure
from synth_cli.structures.dofcheck import check_jacobians
from synth_cli.structures.equivalence import structure_axes
from synth_cli.structures.generate import expected_files
from synth_cli.structures.kinematics import batch_fk, batch_jacobian
from synth_cli.structures.render import DATA_DIR
from synth_cli.symbolic import build_model


def test_counts():
    assert len(enumerate_structures(TaskDoF.PLANAR)) == 10
    assert len(enumerate_structures(TaskDoF.PLANAR, merge_base_twins=True)) == 7
    assert len(enumerate_structures(TaskDoF.SCHOENFLIES)) == 35
    assert len(enumerate_structures(TaskDoF.SCHOENFLIES, merge_base_twins=True)) == 26
    full = enumerate_structures(TaskDoF.GENERAL)
    both = enumerate_structures(TaskDoF.GENERAL, include_rank_deficient=True)
    assert not any(s.rank_deficient for s in full)
    assert len(full) == 323                       # 309 of the library + 14 (structures/README.md)
    assert len(both) - len(full) == sum(s.rank_deficient for s in both) == 42
    assert len({s.name for s in both}) == len(both)


@pytest.mark.parametrize("dof", list(TaskDoF))
def test_names_form_and_unique(dof):
    both = enumerate_structures(dof, include_rank_deficient=True)
    pattern = re.compile(rf"^S{dof.n_joints}([RP]{{{dof.n_joints}}})s?[1-9][0-9]*$")
    for s in both:
        m = pattern.match(s.name)
        assert m and m.group(1) == s.types, s.name
        assert get_structure(s.name) is s
    assert len({s.name for s in both}) == len(both)


def test_names_do_not_need_shared(tmp_path):
    """Run time names come from the committed lists: the same without ../shared."""
    code = ("from synth_cli.structures import enumerate_structures as e; "
            "print(' '.join(s.name for s in e('3T1R')))")
    env = dict(os.environ, SYNTH_SHARED=str(tmp_path / "absent"))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == [s.name for s in enumerate_structures(TaskDoF.SCHOENFLIES)]


def _rho(structure, rng):
    out = {}
    for p, lo, hi in structure.bounds:
        if p.startswith(("alpha", "theta", "beta")):
            out[p] = rng.uniform(0.3, 1.2) * rng.choice([-1, 1])
        else:
            out[p] = rng.uniform(0.2, 1.0) * rng.choice([-1, 1])
    return out


def _casadi_status(structure, rng, samples=3):
    chain = structure.chain()
    model = build_model(chain)
    jacs = []
    for _ in range(samples):
        rho = _rho(structure, rng)
        q = rng.uniform(-math.pi, math.pi, chain.n)
        jacs.append(np.array(model.jacobian(q, [rho[p] for p in chain.params])))
    return check_jacobians(jacs, structure.dof)


@pytest.mark.parametrize("dof", [TaskDoF.PLANAR, TaskDoF.SCHOENFLIES])
def test_dof_check_casadi_small(dof):
    rng = np.random.default_rng(1)
    for s in enumerate_structures(dof):
        assert s.ee_dof == dof.mask
        assert _casadi_status(s, rng) == "ok", s.name


def test_dof_check_casadi_general_subset():
    """Every 6th 3T3R structure (the rest in the slow test), rank-deficient ones flagged."""
    rng = np.random.default_rng(2)
    both = enumerate_structures(TaskDoF.GENERAL, include_rank_deficient=True)
    for s in both[::6]:
        want = "rank-deficient" if s.rank_deficient else "ok"
        assert _casadi_status(s, rng) == want, s.name


@pytest.mark.slow
def test_dof_check_casadi_general_all():
    rng = np.random.default_rng(3)
    for s in enumerate_structures(TaskDoF.GENERAL, include_rank_deficient=True):
        want = "rank-deficient" if s.rank_deficient else "ok"
        assert _casadi_status(s, rng) == want, s.name


def test_dof_check_rejects():
    """Independent negatives: a chain with a tilted revolute axis is not 3T1R; four parallel
    revolute axes cannot do 3T3R (rank-deficient)."""
    rng = np.random.default_rng(4)
    s = get_structure("S4RRRP1")
    tilted = type(s)(s.name, s.dof, (s.joints[0], s.joints[1].__class__(
        s.joints[1].type, alpha=0.4, a="a2", theta="q2", d="d2"), *s.joints[2:]),
        s.free, s.bounds, s.ee_dof)
    assert _casadi_status(tilted, rng) == "failed"
    names = [x.name for x in enumerate_structures(TaskDoF.GENERAL, include_rank_deficient=True)
             if x.rank_deficient]
    four = [get_structure(n) for n in names if n.startswith("S6RRRRRR")]
    assert four and all(_casadi_status(x, rng) == "rank-deficient" for x in four)


def test_numpy_kinematics_match_casadi():
    rng = np.random.default_rng(5)
    for name in ("S6RRPRRR1", "S6PRRPPR1", "S4PPPR1", "S3PRP2"):
        s = get_structure(name)
        chain = s.chain()
        model = build_model(chain)
        rho = _rho(s, rng)
        q = rng.uniform(-1, 1, chain.n)
        frames = np.array(model.fk(q, [rho[p] for p in chain.params])[0])
        u, p = structure_axes(s, rho, q)
        for i in range(chain.n):
            np.testing.assert_allclose(frames[:3, 4 * (i + 1) + 2], u[i], atol=1e-12)
            np.testing.assert_allclose(frames[:3, 4 * (i + 1) + 3], p[i], atol=1e-12)
        keys = ("beta", "alpha", "theta", "a", "d")
        vals = {k: np.array([0.0 if isinstance(getattr(j, k), str) and getattr(j, k)[0] == "q"
                             else rho.get(getattr(j, k), getattr(j, k)) for j in s.joints],
                            dtype=float) for k in keys}
        rots, poss = batch_fk(s.types, *(vals[k] for k in keys), q)
        jac = batch_jacobian(s.types, rots, poss)
        np.testing.assert_allclose(jac, np.array(model.jacobian(q, [rho[p] for p in chain.params])),
                                   atol=1e-12)


def test_record_and_get_structure():
    s = get_structure("S4RPPR1")
    assert s.types == "RPPR" and s.dof is TaskDoF.SCHOENFLIES
    assert set(s.free) == set(s.chain().params) and [b[0] for b in s.bounds] == list(s.free)
    with pytest.raises(ConfigError):
        get_structure("S6RRRRRR999")


@pytest.mark.parametrize("text", ["S9XYZ1", "S3RR1", "S5RRRRR1", "scara", "", "S4RRPPx1"])
def test_a_text_that_is_no_name_is_rejected_without_enumerating(text, monkeypatch):
    """`synth run --structures S9XYZ1` enumerated all three task DoFs (11-16 s) to say no."""
    from synth_cli.structures import enumerate as enum

    def boom(dof):
        raise AssertionError(f"enumerated {dof} for {text!r}")

    monkeypatch.setattr(enum, "_structures", boom)
    with pytest.raises(ConfigError, match="unknown name"):
        get_structure(text)


def test_cli_json_and_errors(capsys):
    assert main(["structures", "2T1R", "--format", "json", "--merge-base-twins"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data) == 7
    first = data[0]
    assert set(first) == {"name", "ee_dof", "joints", "free"} and first["ee_dof"] == "110001"
    assert set(first["joints"][0]) == {"type", "beta", "b", "alpha", "a", "theta", "d", "offset"}
    assert [j["theta"] if j["type"] == "R" else j["d"] for j in first["joints"]] == ["q1", "q2", "q3"]
    assert main(["structures", "4T2R"]) == 2
    assert "DOF" in capsys.readouterr().err
    assert main(["structures", "3T1R"]) == 0
    assert "35 structures" in capsys.readouterr().out


def test_generated_files_up_to_date():
    for name, text in expected_files().items():
        path = DATA_DIR / name
        assert path.exists(), f"structures/{name} missing: python -m synth_cli.structures.generate"
        assert path.read_text() == text, f"structures/{name} stale: python -m synth_cli.structures.generate"
