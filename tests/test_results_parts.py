"""The stored parts of a design (tubes per link, drives per joint, mass breakdown) rebuild the
stored delta by hand, and every exported link has a physically valid inertia."""

from __future__ import annotations

import json

import numpy as np
import pytest

from synth_cli.export.urdf import to_urdf
from synth_cli.results import ResultsReader, Status
from synth_cli.symbolic.inertia import barycentric_to_delta

pin = pytest.importorskip("pinocchio")


def _cylinder(m, r2, length, axis):
    """Inertia about its centre of a cylinder with r2 = R^2 + r^2 (outer, inner radius)."""
    u = np.asarray(axis) / np.linalg.norm(axis)
    return (m * (3 * r2 + length**2) / 12 * (np.eye(3) - np.outer(u, u))
            + m * r2 / 2 * np.outer(u, u))


def _hand_delta(s, payload):
    """delta from the stored parts: joint origins and axes from Pinocchio's model of the
    exported URDF (its joint placements), Huygens-Steiner for every body."""
    model = pin.buildModelFromXML(to_urdf(s))
    n = model.nq
    t, d = s.tubes, s.drives
    delta = np.zeros(10 * n)
    for i in range(n):                                # link i+1, frame i+1
        if i + 1 < n:                                 # the drive of joint i+2 sits on it
            place = model.jointPlacements[i + 2]
            for part in ("motor", "transmission"):
                m = d[f"{part}_mass_kg"][i + 1]
                ic = _cylinder(m, (d[f"{part}_diameter_m"][i + 1] / 2) ** 2,
                               d[f"{part}_length_m"][i + 1], place.rotation[:, 2])
                delta[10 * i:10 * i + 10] += barycentric_to_delta(m, place.translation, ic)
            end = place.translation
        else:
            end = np.asarray(s.ee)[:3, 3]
        if np.isfinite(t["outer_diameter_m"][i]):
            big = t["outer_diameter_m"][i] / 2
            small = big - t["wall_m"][i]
            assert t["length_m"][i] == pytest.approx(np.linalg.norm(end), rel=1e-12)
            m = s.tubes["mass_kg"][i]
            rho = m / (np.pi * (big**2 - small**2) * t["length_m"][i])
            assert rho == pytest.approx({"Al 6061-T6": 2700.0}.get(s.material, rho))
            ic = _cylinder(m, big**2 + small**2, t["length_m"][i], end)
            delta[10 * i:10 * i + 10] += barycentric_to_delta(m, end / 2, ic)
        else:
            assert t["mass_kg"][i] == 0 and np.linalg.norm(end) <= 1e-3
    ee = np.asarray(s.ee)
    ip = np.array(payload["inertia_kgm2"], dtype=float).reshape(3, 3)  # as the task stores it
    delta[10 * (n - 1):] += barycentric_to_delta(
        payload["mass_kg"], ee[:3, 3] + ee[:3, :3] @ np.asarray(payload["com_m"], dtype=float),
        ee[:3, :3] @ ip @ ee[:3, :3].T)
    return delta


@pytest.mark.parametrize("task", ["planar_pick_place", "scara_pick_place"])
def test_stored_parts_rebuild_the_stored_delta_and_mass(example_results, task):
    r = ResultsReader(example_results(task))
    payload = json.loads(r.task_text)["payload"]
    ok = [n for n, st, _ in r.ranking if st == Status.OK.value]
    assert ok
    for name in ok:
        s = r.structure(name)
        np.testing.assert_allclose(_hand_delta(s, payload), s.delta, rtol=1e-12, atol=1e-14)
        mb = s.mass_breakdown
        drives = s.drives["motor_mass_kg"].sum() + s.drives["transmission_mass_kg"].sum()
        assert mb["drives_kg"] == pytest.approx(drives, rel=1e-12)
        assert mb["tubes_kg"] == pytest.approx(s.tubes["mass_kg"].sum(), rel=1e-12)
        assert mb["payload_kg"] == payload["mass_kg"]
        assert mb["total_kg"] == pytest.approx(mb["drives_kg"] + mb["tubes_kg"]
                                               + mb["payload_kg"], rel=1e-12)
        # the mass objective is the drives and the tubes
        assert s.objectives["mass_kg"] == pytest.approx(mb["drives_kg"] + mb["tubes_kg"],
                                                        rel=1e-12)
        # every exported link: positive definite inertia, triangle inequality
        for link in pin.buildModelFromXML(to_urdf(s)).inertias[1:]:
            moments = np.linalg.eigvalsh(link.inertia)
            assert link.mass > 0 and moments.min() > 0, name
            assert moments[0] + moments[1] >= moments[2] * (1 - 1e-12), name
