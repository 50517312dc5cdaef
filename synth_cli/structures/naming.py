"""Names of structures: `S<n><sequence><k>`.

A structure that matches an entry of the reference library (same joint sequence and relation
signature, i.e. the same MDH content up to equivalent writing) carries the library's name,
k being the library's running number. Any other structure is synth's own:
`S<n><sequence>s<k>`, k running from 1 within the sequence in emission order (e.g.
`S6RPPRRRs1`). The names are assigned by the generator, which matches against the library,
and written into the committed lists in structures/; at run time they are read back from
those lists and matched by signature, so names never depend on ../shared being present.

Emission order within a sequence: joint by joint, alpha in the order 0, pi/2, free and the
theta of a prismatic joint in the order 0, free, pi/2 (the first joint by its placement).
"""

from __future__ import annotations

import json
import math
import re
from collections import defaultdict
from functools import lru_cache

import numpy as np

from ..chain import parse_angle
from ..dof import TaskDoF
from ..errors import CatalogError
from .equivalence import Signature, signatures
from .kinematics import FREE, Spec

_ALPHA = {0.0: 0, 1.0: 1}
_THETA = {0.0: 0, 1.0: 2}
_BETA = {0: 0, 2: 1, 1: 2}   # first joint: vertical, along x (beta = pi), along y (beta = pi/2)
NAME_SEED = 4711
OWN = re.compile(r"^S(\d)([RP]+)s(\d+)$")
# every structure name, the library's (S6RRRRRR10) and synth's own (S4RRPRs1): S, the number
# of joints, one joint type per joint, a number
NAME = re.compile(r"^S(\d)([RP]+)s?(\d+)$")


def _rank(value, table, free_rank) -> float:
    if value is FREE:
        return free_rank
    k = round(value / (math.pi / 2), 9)
    return table.get(k, 3 + (k % 4))


def order_key(template: tuple[Spec, ...]) -> tuple:
    key = []
    for i, s in enumerate(template):
        beta = -1 if s.beta is FREE else _BETA.get(round(s.beta / (math.pi / 2)) % 4, 3)
        key.append((0 if i else beta, _rank(s.alpha, _ALPHA, 2),
                    _rank(s.theta, _THETA, 1) if s.type == "P" else 0))
    return tuple(key)


def own_name(seq: str, k: int) -> str:
    return f"S{len(seq)}{seq}s{k}"


def source_from(entries, world: str) -> dict[Signature, str]:
    """Signature -> name for (name, template) pairs (library entries or committed lists)."""
    by_seq = defaultdict(list)
    for name, template in entries:
        by_seq["".join(s.type for s in template)].append((name, template))
    rng = np.random.default_rng(NAME_SEED)
    out: dict[Signature, str] = {}
    for seq in sorted(by_seq):
        group = by_seq[seq]
        for (name, _), sig in zip(group, signatures([t for _, t in group], rng, world)):
            if sig is not None:
                out[sig] = name
    return out


def assign_names(rows, source: dict[Signature, str]) -> list[str]:
    """rows: (sequence, template, signature, status) in emission order. A row whose signature
    is in `source` takes that name; the others get synth-own names, numbered after the
    synth-own names `source` already holds for the sequence."""
    used: dict[str, int] = defaultdict(int)
    for name in source.values():
        m = OWN.match(name)
        if m:
            used[m.group(2)] = max(used[m.group(2)], int(m.group(3)))
    out = []
    for seq, _template, sig, _status in rows:
        if sig in source:
            out.append(source[sig])
        else:
            used[seq] += 1
            out.append(own_name(seq, used[seq]))
    return out


# -- the committed lists as a name source ------------------------------------------------------
def _value(entry):
    return FREE if isinstance(entry, str) else float(entry)


def template_of_json(joints: list[dict]) -> tuple[Spec, ...]:
    return tuple(Spec(j["type"], _value(j["beta"]), _value(j["alpha"]),
                      _value(j["theta"]) if j["type"] == "P" else 0.0) for j in joints)


_JOINT_TEXT = re.compile(r"([RP])\[([^,\]]+),([^,\]]+),([^,\]]+)\]")


def template_of_text(text: str) -> tuple[Spec, ...]:
    """Inverse of `render.joint_text`: 'R[0,pi/2,q] P[0,0,theta2] ...'."""
    def angle(text):
        x = parse_angle(text)
        return FREE if x is None else x
    return tuple(Spec(t, angle(b), angle(a), angle(th) if t == "P" else 0.0)
                 for t, b, a, th in _JOINT_TEXT.findall(text))


@lru_cache(maxsize=None)
def committed_source(dof: TaskDoF) -> dict[Signature, str]:
    """Names in structures/<DOF>.json (full rank) and <DOF>_rules.tsv (MDH column, for the
    rank-deficient ones), by signature; empty where the files are absent."""
    from .render import DATA_DIR
    world = "Z" if dof is TaskDoF.GENERAL else "XYZ"
    entries = []
    path = DATA_DIR / f"{dof.value}.json"
    if path.is_file():
        try:
            entries += [(e["name"], template_of_json(e["joints"]))
                        for e in json.loads(path.read_text())]
        except (ValueError, KeyError, TypeError) as exc:
            raise CatalogError(f"{path}: not a structure list ({exc}); regenerate with "
                               "python -m synth_cli.structures.generate") from None
    path = DATA_DIR / f"{dof.value}_rules.tsv"
    if path.is_file():
        for line in path.read_text().splitlines():
            f = line.split("\t")
            if not line.startswith("#") and len(f) >= 4 and f[1] == "deficient":
                entries.append((f[0], template_of_text(f[3])))
    return source_from(entries, world)


def library_source(dof: TaskDoF) -> dict[Signature, str]:
    """Names of the reference library by signature (generator only; needs ../shared)."""
    from .library import load
    world = "Z" if dof is TaskDoF.GENERAL else "XYZ"
    return source_from([(name, t) for name, _flags, t in load(dof)], world)
