"""The accuracy group of a structure (tasks with `accuracy:` or the `deflection` objective).

structures/<name>/accuracy/: datasets deviation_m, gear_m, link_m, payload_m (N_T each: the
tool-point deviation norm along the trajectory, its gear and link parts and its payload-induced
part), natural_frequency_hz (n), weakest_direction (3); attributes worst_sample,
tool_stiffness_n_m, encoder_error_m, backlash_m, backlash_share. See docs/results-format.md.
"""

from __future__ import annotations

import h5py
import numpy as np

from ..stiffness.report import AccuracyReport

ACCURACY = "accuracy"
_ARRAYS = ("deviation_m", "gear_m", "link_m", "payload_m", "natural_frequency_hz",
           "weakest_direction")
_SCALARS = ("tool_stiffness_n_m", "encoder_error_m", "backlash_m", "backlash_share")


def write_accuracy(group: h5py.Group, rep: AccuracyReport) -> None:
    for name in _ARRAYS:
        group.create_dataset(name, data=np.asarray(getattr(rep, name), dtype=np.float64))
    group.attrs["worst_sample"] = int(rep.worst_sample)
    for name in _SCALARS:
        group.attrs[name] = float(getattr(rep, name))


def read_accuracy(group: h5py.Group) -> AccuracyReport:
    kw = {name: group[name][()] for name in _ARRAYS}
    kw.update({name: float(group.attrs[name]) for name in _SCALARS})
    return AccuracyReport(worst_sample=int(group.attrs["worst_sample"]), **kw)


def accuracy_digest(rep: AccuracyReport):
    """Byte strings for the structure checksum."""
    for name in _ARRAYS:
        yield name.encode() + np.ascontiguousarray(getattr(rep, name), np.float64).tobytes()
    yield np.array([rep.worst_sample, *(getattr(rep, n) for n in _SCALARS)],
                   dtype=np.float64).tobytes()
