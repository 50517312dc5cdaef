"""The results writer: atomic shards, resume checks, checksums, refusing to overwrite."""

from __future__ import annotations

import os
import time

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


def _contents(path):
    """Everything a reader sees in a results file (attributes, ranking, every structure)."""
    r = ResultsReader(path)
    out = {"attrs": {k: (list(v) if isinstance(v, np.ndarray) else v)
                     for k, v in r.attrs.items()}, "ranking": r.ranking, "task": r.task_text}
    for name in sorted(n for n, _, _ in r.ranking):
        s = r.structure(name)
        out[name] = (s.status, s.message, s.objective, s.motor, s.timings_s,
                     None if s.q is None else s.q.tobytes(), s.margins["peak_torque"].tobytes()
                     if s.margins else None)
    with h5py.File(path, "r") as f:
        out["groups"] = sorted(f.keys()), sorted(f["structures"].keys())
    return out


def test_incremental_file_matches_a_file_written_from_scratch(tmp_path):
    """During a run the file on disk is updated from an in-memory file that serializes each
    structure once; after every update it must read exactly like a file rebuilt from all
    results (the pre-snapshot writer), here with a result replaced and a resumed start."""
    path, scratch = tmp_path / "r.h5", tmp_path / "s.h5"
    w = ResultsWriter(path, _header(names=("A", "B", "C", "D")), min_rebuild_interval_s=0.0)
    for r in (_result("B", 2.0), _result("A", 3.0),
              StructureResult("C", Status.INFEASIBLE, message="loop 2: no start")):
        w.add(r)  # the first add updates the file (later ones are throttled by its cost)
        assert w._snapshot is not None  # the update went through the snapshot
        w._update()
        write_atomically_scratch(w, scratch)
        assert _contents(path) == _contents(scratch)
    w.add(_result("A", 1.0))  # a structure written again replaces its group
    w._update()
    write_atomically_scratch(w, scratch)
    assert _contents(path) == _contents(scratch) and ResultsReader(path).names[0] == "A"
    assert not ResultsReader(path).attrs["complete"]
    resumed = ResultsWriter(path, _header(names=("A", "B", "C", "D")), resume=True,
                            min_rebuild_interval_s=0.0)
    assert resumed.done() == {"A", "B", "C"}
    resumed.add(_result("D", 0.5))
    resumed._update()
    write_atomically_scratch(resumed, scratch)
    assert _contents(path) == _contents(scratch)
    resumed.add(_result("B", 0.7))  # replaced after the last update: not in the snapshot yet
    resumed.finalize()  # from the snapshot
    assert resumed._snapshot is None and ResultsReader(path).attrs["complete"]
    assert ResultsReader(path).names == ["D", "B", "A", "C"]
    write_atomically_scratch(resumed, scratch, complete=True)
    assert _contents(path) == _contents(scratch)
    assert not resumed.parts.exists()


def test_final_file_without_a_snapshot_is_written_from_scratch(tmp_path):
    path, scratch = tmp_path / "r.h5", tmp_path / "s.h5"
    w = ResultsWriter(path, _header(names=("A", "B")), min_rebuild_interval_s=1e9)
    w._last_rebuild = time.monotonic()  # every add throttled: no snapshot
    w.add(_result("A", 1.0))
    w.add(_result("B", 2.0))
    assert w._snapshot is None
    w.finalize()
    write_atomically_scratch(w, scratch, complete=True)
    assert path.read_bytes() == scratch.read_bytes()
    assert ResultsReader(path).attrs["complete"]


def write_atomically_scratch(writer, target, complete=False):
    from synth_cli.results.writer import write_atomically

    write_atomically(target, lambda buffer: writer._write_file(buffer, complete))
