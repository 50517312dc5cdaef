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
