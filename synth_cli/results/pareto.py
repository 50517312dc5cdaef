"""Pareto fronts in the results file: one per structure and the global one across structures.

A structure's front is every non-dominated feasible design loop 3 found for the structure's
stored kinematic design (the candidate and round whose best design is stored): per design its
objective values (named by the task's objective words, see `synth_cli.pareto`), the genes,
and the motor, gear / linear drive and tube of each joint and link. The global front is the
non-dominated subset of the union of the structures' fronts; each of its points names its
structure and its row in that structure's front.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import h5py
import numpy as np

from ..pareto import front_order, nondominated, unit

STR = h5py.string_dtype()


@dataclass(frozen=True, eq=False)
class ParetoFront:
    """P designs of one structure, best first objective first. values: P x k in the units of
    `synth_cli.pareto.OBJECTIVE_UNITS`; genome: P x n_genes catalog indices; motor, gear:
    P x n names; tube_outer_diameter_m, tube_wall_m: P x n (NaN for a link without a tube)."""

    objectives: tuple[str, ...]
    values: np.ndarray
    genome: np.ndarray
    motor: np.ndarray
    gear: np.ndarray
    tube_outer_diameter_m: np.ndarray
    tube_wall_m: np.ndarray

    def __len__(self) -> int:
        return len(self.values)

    def rows(self) -> list[dict]:
        """One dict per design (for `synth show --pareto --format json`)."""
        out = []
        for k in range(len(self)):
            out.append({"objectives": {o: float(v) for o, v in zip(self.objectives,
                                                                   self.values[k])},
                        "motor": list(self.motor[k]), "gear": list(self.gear[k]),
                        "tubes": [None if np.isnan(d) else {"outer_diameter_m": float(d),
                                                            "wall_m": float(w)}
                                  for d, w in zip(self.tube_outer_diameter_m[k],
                                                  self.tube_wall_m[k])],
                        "genome": [int(g) for g in self.genome[k]]})
        return out


def front_of(objectives, values, designs, n: int) -> ParetoFront:
    """A ParetoFront from loop 3's designs (genome, motors, transmissions, tubes as
    (1-based link, outer diameter, wall)) and their objective values (P x k)."""
    values = np.asarray(values, dtype=float).reshape(len(designs), len(objectives))
    od = np.full((len(designs), n), np.nan)
    wall = np.full((len(designs), n), np.nan)
    for k, d in enumerate(designs):
        for link, o, w in d.tubes:
            od[k, link - 1], wall[k, link - 1] = o, w
    order = front_order(values)
    return ParetoFront(tuple(objectives), values[order],
                       np.array([d.genome for d in designs], dtype=np.int64)[order],
                       np.array([d.motors for d in designs], dtype=object)[order],
                       np.array([d.transmissions for d in designs], dtype=object)[order],
                       od[order], wall[order])


@dataclass(frozen=True, eq=False)
class GlobalFront:
    """The non-dominated designs over all structures: structure names, the row in that
    structure's front, and the objective values (P x k)."""

    objectives: tuple[str, ...]
    structure: tuple[str, ...]
    index: np.ndarray
    values: np.ndarray

    def __len__(self) -> int:
        return len(self.values)


def global_front(fronts: dict[str, ParetoFront]) -> GlobalFront | None:
    """The non-dominated subset of the union of the fronts (None without any front)."""
    fronts = {k: f for k, f in fronts.items() if f is not None and len(f)}
    if not fronts:
        return None
    names = {f.objectives for f in fronts.values()}
    if len(names) != 1:
        raise ValueError(f"fronts with different objectives: {sorted(names)}")
    objectives = names.pop()
    who = [(s, k) for s in sorted(fronts) for k in range(len(fronts[s]))]
    F = np.vstack([fronts[s].values for s in sorted(fronts)])
    keep = np.flatnonzero(nondominated(F))
    keep = keep[front_order(F[keep], tie=[who[i][0] for i in keep])]
    return GlobalFront(objectives, tuple(who[i][0] for i in keep),
                       np.array([who[i][1] for i in keep], dtype=np.int64), F[keep])


# -- HDF5 -----------------------------------------------------------------------------------
def _objectives_dataset(group: h5py.Group, objectives, values) -> None:
    d = group.create_dataset("objectives", data=np.asarray(values, dtype=np.float64))
    d.attrs["names"] = json.dumps(list(objectives))
    d.attrs["units"] = json.dumps([unit(o) for o in objectives])


def _strings(group: h5py.Group, name: str, data) -> None:
    group.create_dataset(name, data=np.asarray(data, dtype=object), dtype=STR)


def _text(x) -> str:
    return x.decode() if isinstance(x, bytes) else str(x)


def write_front(group: h5py.Group, f: ParetoFront) -> None:
    _objectives_dataset(group, f.objectives, f.values)
    group.create_dataset("genome", data=np.asarray(f.genome, dtype=np.int64))
    _strings(group, "motor", f.motor)
    _strings(group, "gear", f.gear)
    group.create_dataset("tube_outer_diameter_m", data=f.tube_outer_diameter_m)
    group.create_dataset("tube_wall_m", data=f.tube_wall_m)


def read_front(group: h5py.Group) -> ParetoFront:
    text = np.vectorize(_text, otypes=[object])
    obj = group["objectives"]
    return ParetoFront(tuple(json.loads(obj.attrs["names"])), obj[()], group["genome"][()],
                       text(group["motor"][()]), text(group["gear"][()]),
                       group["tube_outer_diameter_m"][()], group["tube_wall_m"][()])


def front_digest(f: ParetoFront) -> list[bytes]:
    """Byte strings of a front for the structure's checksum."""
    return [json.dumps([list(f.objectives), f.motor.tolist(), f.gear.tolist()]).encode()] + [
        np.ascontiguousarray(a, dtype=np.float64).tobytes()
        for a in (f.values, f.genome, f.tube_outer_diameter_m, f.tube_wall_m)]


def write_global(group: h5py.Group, g: GlobalFront) -> None:
    _objectives_dataset(group, g.objectives, g.values)
    _strings(group, "structure", list(g.structure))
    group.create_dataset("index", data=np.asarray(g.index, dtype=np.int64))


def read_global(group: h5py.Group) -> GlobalFront:
    obj = group["objectives"]
    return GlobalFront(tuple(json.loads(obj.attrs["names"])),
                       tuple(_text(s) for s in group["structure"][()]), group["index"][()],
                       obj[()])
