"""The results writer: atomic shards, resume checks, checksums, refusing to overwrite."""

from __future__ import annotations

import os

import h5py
import numpy as np
import pytest

from synth_cli.errors import CacheError, ConfigError
from synth_cli.results import ResultsReader, ResultsWriter, Status, StructureResult
from synth_cli.results.writer import RunHeader


def _header(seed=1, names=("A", "B", "C")):
    return RunHeader(seed=seed, task_text='{"name": "t"}', task_sha256="f00", gravity=np.array(
        [0, 0, -9.81]), trajectory={"t": np.linspace(0, 1, 11)}, structures=names)


def _result(name, objective=1.0, status=Status.OK):
    rng = np.random.default_rng(len(name))
    return StructureResult(name=name, status=status, objective=objective,
                           rho=rng.normal(size=2), rho_names=("a2", "d3"), base=np.eye(4),
                           q=rng.normal(size=(11, 3)), tau=rng.normal(size=(11, 3)),
                           motor=("m", "m", "n"), gear=("g", "h", "g"),
                           margins={"peak_torque": np.array([0.1, 0.5, 0.2])},
                           timings_s={"loop2": 1.5})


def test_round_trip_and_ranking(tmp_path):
    path = tmp_path / "r.h5"
    w = ResultsWriter(path, _header())
    w.add(_result("B", 2.0))
    w.add(_result("A", 3.0))
    w.add(StructureResult("C", Status.INFEASIBLE, message="IPOPT: locally infeasible"))
    w.finalize()
    assert not (tmp_path / "r.h5.parts").exists()
    r = ResultsReader(path)
    assert r.names == ["B", "A", "C"] and r.attrs["complete"]
    b = r.structure("B")
    np.testing.assert_array_equal(b.q, _result("B").q)
    assert b.motor == ("m", "m", "n") and b.timings_s == {"loop2": 1.5}
    assert r.structure("C").message == "IPOPT: locally infeasible"


def test_refuses_to_overwrite_and_checks_identity(tmp_path):
    path = tmp_path / "r.h5"
    w = ResultsWriter(path, _header())
    w.add(_result("A"))
    w.rebuild(complete=False)
    with pytest.raises(ConfigError, match="--overwrite"):
        ResultsWriter(path, _header())
    with pytest.raises(ConfigError, match="another task or seed"):
        ResultsWriter(path, _header(seed=2), resume=True)
    assert ResultsWriter(path, _header(), resume=True).done() == {"A"}
    assert ResultsWriter(path, _header(), overwrite=True).done() == set()


def test_unwritable_or_missing_folder(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        ResultsWriter(tmp_path / "nope" / "r.h5", _header())
    if os.geteuid() != 0:  # root can write anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        with pytest.raises(ConfigError, match="not writable"):
            ResultsWriter(ro / "r.h5", _header())


def test_corrupted_shard_is_recomputed_and_tampered_data_detected(tmp_path):
    path = tmp_path / "r.h5"
    w = ResultsWriter(path, _header(), min_rebuild_interval_s=1e9)
    w.add(_result("A"))
    w.add(_result("B"))
    shard = tmp_path / "r.h5.parts" / "B.h5"
    shard.write_bytes(shard.read_bytes()[:200])  # truncated, as by a crash of the disk
    assert ResultsWriter(path, _header(), resume=True).done() == {"A"}
    w = ResultsWriter(path, _header(), resume=True)
    w.add(_result("B"))
    w.finalize()
    with h5py.File(path, "r+") as f:
        f["structures/A/kinematics/q"][0, 0] += 1.0
    with pytest.raises(CacheError, match="checksum"):
        ResultsReader(path).structure("A")


def test_not_a_results_file(tmp_path):
    path = tmp_path / "x.h5"
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "other"
    with pytest.raises(ConfigError, match="not a synth results file"):
        ResultsReader(path)
    garbage = tmp_path / "g.h5"
    garbage.write_text("not hdf5")
    with pytest.raises(CacheError):
        ResultsReader(garbage)
