"""Accuracy limits in loop 3: a tight deviation limit selects stiffer parts and every reported
design meets it when recomputed; the deflection objective alone and in a Pareto pair; bad
accuracy input is one line with exit status 2."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import yaml

from loop3_cases import sine_trajectory
from synth_cli.catalog import load_catalogs
from synth_cli.chain import Chain, Joint, JointType, Placement
from synth_cli.cli.main import main
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem, select_drivetrain
from synth_cli.selection.settings import Accuracy
from synth_cli.errors import ConfigError

from test_bad_input import TASK, _one_line_or_ok


@pytest.fixture(scope="module")
def case():
    chain = Chain("rrr", (Joint(JointType.R, theta="q", d=0.3),
                          Joint(JointType.R, alpha=math.pi / 2, theta="q"),
                          Joint(JointType.R, a=0.45, theta="q")), ee=Placement(x=0.4))
    t, q, qd, qdd = sine_trajectory(3, 60, [0.8, 0.5, 0.6], offset=[0, 0.3, -0.4])
    stack = compute_stack(chain, chain.rho_vector(), q, qd, qdd, [0, 0, -9.81], t)
    return stack, load_catalogs()


BASE = SelectionSettings(population=40, generations=40, stall_generations=15)


def _deviation(stack, cat, settings, design):
    problem = design_problem(stack, cat, Payload(2.0), replace(settings, accuracy=Accuracy()))
    return float(problem.evaluate(np.array([design.genome])).deflection_m[0])


def _stiffness(cat, design):
    g = {x.name: x for x in cat.gears}
    return [g[name].torsion_curve[2] for name in design.transmissions]


def test_tight_limit_selects_stiffer_parts_and_every_design_meets_it(case):
    stack, cat = case
    free = select_drivetrain(stack, cat, Payload(2.0), np.random.default_rng(0), BASE)
    d_free = _deviation(stack, cat, BASE, free.best)
    limit = 0.5 * d_free
    tight = replace(BASE, accuracy=Accuracy(max_deviation_m=limit))
    res = select_drivetrain(stack, cat, Payload(2.0), np.random.default_rng(0), tight)
    assert res.feasible
    for d in res.pareto:
        assert _deviation(stack, cat, BASE, d) <= limit * (1 + 1e-9)
        assert d.deflection_m == pytest.approx(_deviation(stack, cat, BASE, d), rel=1e-9)
    best = res.best
    k_free, k_tight = _stiffness(cat, free.best), _stiffness(cat, best)
    tubes_free = [od * wall for _, od, wall in free.best.tubes]
    tubes_tight = [od * wall for _, od, wall in best.tubes]
    assert (any(a > b for a, b in zip(k_tight, k_free))
            or any(a > b for a, b in zip(tubes_tight, tubes_free)))
    assert dict(best.constraints)["deviation"] <= 0


def test_deflection_objective_alone_and_in_a_pareto_pair(case):
    stack, cat = case
    alone = select_drivetrain(stack, cat, Payload(2.0), np.random.default_rng(1),
                              replace(BASE, objectives="deflection"))
    mass = select_drivetrain(stack, cat, Payload(2.0), np.random.default_rng(1), BASE)
    assert alone.best.deflection_m < _deviation(stack, cat, BASE, mass.best)
    pair = select_drivetrain(stack, cat, Payload(2.0), np.random.default_rng(1),
                             replace(BASE, objectives="mass,deflection", generations=15))
    front = [(d.mass_kg, d.deflection_m) for d in pair.pareto]
    assert len(front) >= 2
    assert all(a[0] <= b[0] and a[1] >= b[1] for a, b in zip(front, front[1:]))


def test_settings_reject_non_positive_limits():
    for bad in (0.0, -1e-3, float("nan")):
        with pytest.raises(ConfigError, match="accuracy: max_deviation_m must be positive"):
            Accuracy(max_deviation_m=bad)


@pytest.mark.parametrize("section,problem", [
    ({"max_deviation_m": 0}, "accuracy.max_deviation_m: 0 out of range"),
    ({"max_payload_deviation_m": -1e-3}, "accuracy.max_payload_deviation_m"),
    ({"min_natural_frequency_hz": "fast"}, "expected a number"),
    ({"max_deviaton_m": 1e-3}, "unknown key"),
])
def test_bad_accuracy_section_is_one_line_exit_2(tmp_path, capsys, section, problem):
    doc = yaml.safe_load(TASK.read_text())
    doc["accuracy"] = section
    target = tmp_path / "task.yaml"
    target.write_text(yaml.safe_dump(doc))
    code = main(["check", str(target)])
    err = capsys.readouterr().err
    assert code == 2 and problem in err
    _one_line_or_ok(code, err)


def test_good_accuracy_section_and_objective_load(tmp_path, capsys):
    doc = yaml.safe_load(TASK.read_text())
    doc["accuracy"] = {"max_deviation_m": 1e-3, "encoder_revolute_rad": 3.4e-5}
    doc["drivetrain"]["objective"] = "mass,deflection"
    target = tmp_path / "task.yaml"
    target.write_text(yaml.safe_dump(doc))
    assert main(["check", str(target)]) == 0
    from synth_cli.task import load_task
    t = load_task(target)
    assert t.accuracy.max_deviation_m == 1e-3 and t.accuracy.max_payload_deviation_m is None
    assert load_task(TASK).accuracy is None


def test_tube_quantity_columns_name_each_tubes_pair_of_c(case):
    """`DesignSpace.tube_quantity_columns(m)` are the rows of c holding tube m's mass and
    m (R^2 + r^2), and the columns of A that put exactly that tube's mass on its link."""
    stack, cat = case
    sp = design_problem(stack, cat, Payload(2.0), BASE).space
    assert len(sp.tube_links) >= 2
    X = np.random.default_rng(3).integers(0, sp.upper, size=(6, sp.n_genes))
    tubes = sp.tube_properties(X)
    c = sp.quantities(X, tubes=tubes)
    seen = set()
    for m, i in enumerate(sp.tube_links):
        a, b = sp.tube_quantity_columns(m)
        seen |= {a, b}
        np.testing.assert_array_equal(c[a], tubes["mass"][m])
        np.testing.assert_allclose(c[b], tubes["mass"][m] * (tubes["R"][m] ** 2
                                                             + tubes["r"][m] ** 2))
        rows = np.flatnonzero(np.any(sp.A[:, [a, b]] != 0, axis=1))
        assert set(rows // 10) == {i}                      # only link i's parameters
        assert sp.A[10 * i + 9, a] == 1.0                  # the mass entry of delta_i
    assert len(seen) == 2 * len(sp.tube_links)
    with pytest.raises(IndexError):
        sp.tube_quantity_columns(len(sp.tube_links))
