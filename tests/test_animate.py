"""`synth animate`: a GIF with the expected frames, the robot drawn to scale on its path, and
bad input refused with one line and nothing written."""

from __future__ import annotations

import os
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

from synth_cli.animation import animate, design_shapes, frame_indices
from synth_cli.animation.render import silhouette
from synth_cli.animation.shapes import endpoints
from synth_cli.cli.main import main
from synth_cli.results import ResultsReader, Status, StructureResult
from synth_cli.results.robot import chain_of
from synth_cli.results.writer import ResultsWriter, RunHeader
from synth_cli.symbolic import build_model

TINY = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A mass,energy run of one structure (its tubes are stored with the front), plus a
    structure that failed."""
    tmp = tmp_path_factory.mktemp("animate")
    raw = yaml.safe_load(TINY.read_text())
    raw["drivetrain"]["objective"] = "mass,energy"
    task = tmp / "tiny.yaml"
    task.write_text(yaml.safe_dump(raw))
    out = tmp / "r.h5"
    assert main(["run", str(task), "-o", str(out), "--structures", "S3RRP1", "--no-progress",
                 "--workers", "1", "--cache", str(tmp / "cache")]) == 0
    reader = ResultsReader(out)
    assert reader.structure("S3RRP1").status is Status.OK
    with h5py.File(out, "r") as f:
        header = RunHeader(int(f.attrs["seed"]), reader.task_text, f.attrs["task_sha256"],
                           reader.trajectory, reader.gravity, ("S3RRP1", "S3PPR1"))
    both = tmp / "both.h5"
    w = ResultsWriter(both, header)
    w.add(reader.structure("S3RRP1"))
    w.add(StructureResult("S3PPR1", Status.FAILED, message="made up for the test"))
    w.finalize()
    return both


def test_frames_are_subsampled_evenly():
    idx = frame_indices(1000)
    assert len(idx) == 100 and idx[0] == 0 and idx[-1] == 999
    assert np.all(np.diff(idx) >= 10) and np.all(np.diff(idx) <= 11)
    np.testing.assert_array_equal(frame_indices(30), np.arange(30))
    np.testing.assert_array_equal(frame_indices(1), [0])


def test_gif_with_the_expected_frame_count(results, tmp_path):
    from PIL import Image

    out = tmp_path / "robot.gif"
    assert main(["animate", str(results), "S3RRP1", "-o", str(out), "--frames", "12",
                 "--no-progress"]) == 0
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 12
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.gif"]  # no temporary left


def test_progress_is_reported_per_frame(results, tmp_path):
    r = ResultsReader(results)
    calls = []

    class Bar:
        def update(self, k):
            calls.append(k)

        def close(self):
            calls.append("closed")

    n = animate(r.structure("S3RRP1"), r.trajectory, "2T1R", tmp_path / "a.gif",
                max_frames=5, progress=lambda total: calls.append(("total", total)) or Bar())
    assert n == 5 and calls == [("total", 5)] + [1] * 5 + ["closed"]


def test_bodies_to_scale_and_on_the_path(results):
    """Links are capsules of the stored radius (the tube's outer radius); the last link ends
    at the tool point, which follows the trajectory; without stored housings the joints are
    markers."""
    reader = ResultsReader(results)
    r = reader.structure("S3RRP1")
    stored = getattr(r, "tubes", None) or {}  # design/tubes, else the front's row 0
    od = stored.get("outer_diameter_m", r.pareto.tube_outer_diameter_m[0])
    shapes = design_shapes(r, reader)
    tubes = {s.name: s for s in shapes if s.kind == "tube"}
    assert tubes, "the stored design has tubes"
    listing = {b["name"]: b["radius_m"] for b in r.bodies}
    for name, s in tubes.items():
        i = int(name[4:])
        if i >= 1 and np.isfinite(od[i - 1]):
            assert s.radius_m == pytest.approx(od[i - 1] / 2, rel=1e-15)
        if name in listing:
            assert s.radius_m == listing[name]
    if not r.drives:
        assert {s.kind for s in shapes if s.name.startswith("joint")} == {"marker"}
    chain, rho = chain_of(r)
    fk = build_model(chain).fk
    idx = frame_indices(len(r.q), 7)
    fr, te = zip(*[(np.array(f).reshape(4, 4, 4).transpose(1, 0, 2), np.array(e))
                   for f, e in (fk(r.q[k], rho) for k in idx)])
    a, b = endpoints(shapes, np.array(fr), np.array(te))
    last = [s.name for s in shapes].index("link3")
    np.testing.assert_allclose(b[:, last], reader.trajectory["position"][idx], atol=1e-8)


def test_stored_housings_are_drawn_as_cylinders(results, tmp_path):
    """With housing sizes and tubes stored per joint and link (design/drives, design/tubes),
    each drive is its motor's and its transmission's cylinder on the joint axis, on the link
    before the joint: the prismatic joint 3's housings stay put when q3 moves."""
    from PIL import Image

    reader = ResultsReader(results)
    r = reader.structure("S3RRP1")
    od = np.array([0.03, np.nan, 0.02])
    r.bodies = []  # radii from the tubes below, not from the stored body list
    r.tubes = {"outer_diameter_m": od}
    r.drives = {"motor_diameter_m": np.array([0.09, 0.09, 0.04]),
                "motor_length_m": np.array([0.03, 0.03, 0.06]),
                "transmission_diameter_m": np.array([0.05, 0.05, 0.03]),
                "transmission_length_m": np.array([0.04, 0.04, 0.2])}
    shapes = {s.name: s for s in design_shapes(r, reader)}
    assert shapes["link1"].radius_m == 0.015 and shapes["link3"].radius_m == 0.01
    chain, rho = chain_of(r)
    fk = build_model(chain).fk
    f0 = np.array(fk(np.zeros(3), rho)[0]).reshape(4, 4, 4).transpose(1, 0, 2)
    for j in (1, 2, 3):
        rel = np.linalg.inv(f0[j - 1]) @ f0[j]
        for part in ("motor", "transmission"):
            s = shapes[f"drive{j}_{part}"]
            assert s.kind == "drive" and s.frame_a == s.frame_b == j - 1
            pa, pb = np.array(s.point_a), np.array(s.point_b)
            assert 2 * s.radius_m == pytest.approx(r.drives[f"{part}_diameter_m"][j - 1])
            assert np.linalg.norm(pb - pa) == pytest.approx(r.drives[f"{part}_length_m"][j - 1])
            np.testing.assert_allclose((pa + pb) / 2, rel[:3, 3], atol=1e-12)  # O_j, q = 0
            assert abs((pb - pa) @ rel[:3, 2]) == pytest.approx(np.linalg.norm(pb - pa))
    ordered = list(shapes.values())
    q = np.array([[0.2, 0.3, -0.1], [0.2, 0.3, 0.25]])  # only the prismatic q3 moves
    fr, te = zip(*[(np.array(f).reshape(4, 4, 4).transpose(1, 0, 2), np.array(e))
                   for f, e in (fk(x, rho) for x in q)])
    a, _ = endpoints(ordered, np.array(fr), np.array(te))
    k = ordered.index(shapes["drive3_motor"])
    np.testing.assert_allclose(a[0, k], a[1, k], atol=1e-12)
    assert animate(r, reader.trajectory, "2T1R", tmp_path / "h.gif", max_frames=4,
                   stored=reader) == 4
    with Image.open(tmp_path / "h.gif") as im:
        assert im.n_frames == 4


def test_silhouettes_of_cylinders():
    basis = np.eye(3)[:2]
    # a cylinder along x seen from above: the rectangle [0, 0.3] x [-r, r]
    side = silhouette([0, 0, 0], [0.3, 0, 0], 0.02, basis)
    np.testing.assert_allclose(side.min(axis=0), [0, -0.02], atol=1e-12)
    np.testing.assert_allclose(side.max(axis=0), [0.3, 0.02], atol=1e-12)
    # along the view direction: a circle of the radius
    end = silhouette([0.1, 0.2, -0.05], [0.1, 0.2, 0.05], 0.03, basis)
    np.testing.assert_allclose(np.linalg.norm(end - [0.1, 0.2], axis=1), 0.03, rtol=1e-9)
    # tilted: the outline spans the projected axis plus the radius across it
    tilt = silhouette([0, 0, 0], [0.2, 0, 0.2], 0.01, basis)
    np.testing.assert_allclose(tilt.max(axis=0) - tilt.min(axis=0),
                               [0.2 + 2 * 0.01 / np.sqrt(2), 0.02], rtol=1e-2)


def _refused(capsys, args, folder: Path, words: str):
    before = sorted(os.listdir(folder))
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("synth: error:") and words in err[0], err
    assert sorted(os.listdir(folder)) == before


def test_bad_input_is_one_line_and_writes_nothing(results, tmp_path, capsys, monkeypatch):
    gif = str(tmp_path / "robot.gif")
    _refused(capsys, ["animate", str(results), "S9XYZ1", "-o", gif], tmp_path,
             "no structure 'S9XYZ1'")
    _refused(capsys, ["animate", str(results), "S3PPR1", "-o", gif], tmp_path, "failed")
    _refused(capsys, ["animate", str(results), "S3RRP1", "-o",
                      str(tmp_path / "missing" / "robot.gif")], tmp_path, "does not exist")
    (tmp_path / "adir.gif").mkdir()
    _refused(capsys, ["animate", str(results), "S3RRP1", "-o", str(tmp_path / "adir.gif")],
             tmp_path, "is a directory")
    _refused(capsys, ["animate", str(results), "S3RRP1", "-o", str(tmp_path / "robot.png")],
             tmp_path, ".gif or .mp4")
    monkeypatch.setattr("shutil.which", lambda name: None)
    _refused(capsys, ["animate", str(results), "S3RRP1", "-o", str(tmp_path / "robot.mp4")],
             tmp_path, "ffmpeg")


def test_full_disk_is_one_line_and_leaves_nothing(results, tmp_path, capsys, monkeypatch):
    import errno

    import synth_cli.animation.encode as encode

    def full(tmp, frames, fps):
        for _ in frames:
            pass
        tmp.write_bytes(b"partial")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(encode, "_gif", full)
    _refused(capsys, ["animate", str(results), "S3RRP1", "-o", str(tmp_path / "r.gif"),
                      "--frames", "3"], tmp_path, "No space left on device")


def test_interrupted_writing_leaves_nothing(results, tmp_path):
    class Bar:
        seen = 0

        def update(self, k):
            Bar.seen += k
            if Bar.seen == 3:
                raise KeyboardInterrupt

        def close(self):
            pass

    r = ResultsReader(results)
    with pytest.raises(KeyboardInterrupt):
        animate(r.structure("S3RRP1"), r.trajectory, "2T1R", tmp_path / "x.gif", max_frames=8,
                progress=lambda total: Bar())
    assert list(tmp_path.iterdir()) == []


def test_mp4_frames_are_piped_to_ffmpeg(results, tmp_path, monkeypatch):
    """ffmpeg is not installed here: a stand-in on the PATH records what synth sends it (raw
    RGB frames of the stated size and rate) and writes the file it is asked for."""
    bin_dir, record = tmp_path / "bin", tmp_path / "record"
    bin_dir.mkdir()
    record.mkdir()
    fake = bin_dir / "ffmpeg"
    fake.write_text('#!/bin/sh\nfor last; do :; done\necho "$@" > "$RECORD/args"\n'
                    'cat > "$RECORD/raw"\necho fake > "$last"\n')
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setenv("RECORD", str(record))
    out = tmp_path / "out" / "robot.mp4"
    out.parent.mkdir()
    assert main(["animate", str(results), "S3RRP1", "-o", str(out), "--frames", "6",
                 "--fps", "12", "--no-progress"]) == 0
    args = (record / "args").read_text().split()
    w, h = map(int, args[args.index("-s") + 1].split("x"))
    assert args[args.index("-r") + 1] == "12" and args[-1].endswith(".mp4")
    assert (record / "raw").stat().st_size == 6 * w * h * 3
    assert sorted(p.name for p in out.parent.iterdir()) == ["robot.mp4"]
