"""Hostile YAML is refused with one line, quickly, by the task and catalog loaders."""

from __future__ import annotations

import pytest

from synth_cli.catalog import load_motors
from synth_cli.errors import CatalogError, ConfigError
from synth_cli.task import load_task
from synth_cli import yamlsafe

BOMB = "\n".join(["a: &a [x, x, x, x, x, x, x, x, x]"]
                 + [f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]"
                    for p, c in zip("abcdefgh", "bcdefghi")]) + "\n"


@pytest.mark.parametrize("loader,error", [(load_task, ConfigError), (load_motors, CatalogError)])
def test_alias_bomb_is_refused(tmp_path, loader, error):
    path = tmp_path / "bomb.yaml"
    path.write_text(BOMB)
    with pytest.raises(error, match="refused: more than 64 YAML aliases"):
        loader(path)


def test_deep_nesting_and_huge_and_binary_files(tmp_path, monkeypatch):
    deep = tmp_path / "deep.yaml"
    deep.write_text("name: " + "[" * 200 + "]" * 200 + "\n")
    with pytest.raises(ConfigError, match="nested deeper"):
        load_task(deep)
    monkeypatch.setattr(yamlsafe, "MAX_BYTES", 100)
    big = tmp_path / "big.yaml"
    big.write_text("name: x\n" + "#" * 200 + "\n")
    with pytest.raises(ConfigError, match="file too large"):
        load_task(big)
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"\xff\xfe\x00name")
    with pytest.raises(ConfigError, match="not a UTF-8 text file"):
        load_task(binary)


def test_error_names_the_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ndof: 2T1R\ntrajectory: [unclosed\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: line \d+: invalid YAML"):
        load_task(bad)


def _typed(obj):
    """obj with every value's type spelled out (1 == 1.0 == True for ==)."""
    if isinstance(obj, dict):
        return [(_typed(k), _typed(v)) for k, v in obj.items()]
    if isinstance(obj, list):
        return [_typed(v) for v in obj]
    return (type(obj).__name__, repr(obj))


def _shipped_yaml():
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    return sorted(p for d in ("catalogs", "tasks", "examples", "tests")
                  for p in (root / d).rglob("*.y*ml") if p.is_file())


@pytest.mark.skipif(yamlsafe._CLoader is None, reason="PyYAML without libyaml")
def test_libyaml_path_builds_the_pure_python_loaders_objects(tmp_path):
    import yaml
    files = _shipped_yaml()
    assert len(files) >= 10                        # the catalogs, tasks, test resources
    for path in files:
        text = path.read_text(encoding="utf-8")
        try:
            ref = yaml.load(text, Loader=yamlsafe._BoundedLoader)  # noqa: S506
        except Exception:  # noqa: BLE001 - a deliberately bad file: the fallback's business
            continue
        assert _typed(yamlsafe._load_c(text)) == _typed(ref), path
    odd = ("a: 1\nb: 1.0\nc: 1e3\nd: .inf\ne: -.nan\nf: 0x1F\ng: 0o17\nh: 017\ni: 1_000\n"
           "j: yes\nk: ~\nl: 2001-12-14\nm: '1'\nn: !!float 3\no: [1, {p: q}]\n"
           "r: &x [1, 2]\ns: *x\nt: {<<: {u: 1}, v: 2}\n")
    ref = yaml.load(odd, Loader=yamlsafe._BoundedLoader)  # noqa: S506
    assert _typed(yamlsafe._load_c(odd)) == _typed(ref)
    assert yamlsafe._load_c("") is None and yamlsafe._load_c("# nothing\n") is None


@pytest.mark.skipif(yamlsafe._CLoader is None, reason="PyYAML without libyaml")
def test_libyaml_path_enforces_the_bounds_itself():
    with pytest.raises(yamlsafe._Refused, match="more than 64 YAML aliases"):
        yamlsafe._load_c(BOMB)
    with pytest.raises(yamlsafe._Refused, match="nested deeper"):
        yamlsafe._load_c("name: " + "[" * 40 + "]" * 40 + "\n")
    few = "a: &a [1]\n" + "".join(f"b{i}: *a\n" for i in range(64))
    assert len(yamlsafe._load_c(few)) == 65                  # 64 aliases are tolerated
    with pytest.raises(yamlsafe._Refused):
        yamlsafe._load_c(few + "c: *a\n")
    # the same depth limit as the loader's (the document's mapping is level 1)
    import yaml
    for levels in (30, 31, 32):
        doc = "name: " + "[" * levels + "]" * levels + "\n"
        try:
            yaml.load(doc, Loader=yamlsafe._BoundedLoader)  # noqa: S506
        except yamlsafe._Refused:
            with pytest.raises(yamlsafe._Refused, match="nested deeper"):
                yamlsafe._load_c(doc)
        else:
            assert yamlsafe._load_c(doc) == {"name": yaml.safe_load(doc)["name"]}
