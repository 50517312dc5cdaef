"""A process parses each catalog file once (synth_cli.catalog.load._memo): the same path and
contents give the very same records as a fresh parse, an edited file is parsed again, and a
bad file raises every time (errors are never kept)."""

from __future__ import annotations

import pytest

from synth_cli.catalog import DEFAULT_DIR, load_gears, load_motors, load_tubes
from synth_cli.errors import CatalogError
from test_catalog import _motor_file


def test_shipped_catalog_is_parsed_once_and_equals_a_fresh_parse():
    path = DEFAULT_DIR / "gears.yaml"
    first, again = load_gears(path), load_gears(str(path))
    assert again is first                                   # kept, not parsed again
    assert load_gears.__wrapped__(path) == first            # the same as a fresh parse
    assert load_tubes(DEFAULT_DIR / "tubes.yaml") == load_tubes.__wrapped__(
        DEFAULT_DIR / "tubes.yaml")


def test_an_edited_file_is_read_again(tmp_path):
    path = _motor_file(tmp_path, mass="1.2 kg")
    (before,) = load_motors(path)
    path.write_text(path.read_text().replace("1.2 kg", "1.5 kg"))
    (after,) = load_motors(path)
    assert (before.mass_kg, after.mass_kg) == (1.2, 1.5)


def test_a_bad_file_raises_every_time_and_a_fixed_one_loads(tmp_path):
    path = _motor_file(tmp_path, mass="-1 kg")
    for _ in range(2):
        with pytest.raises(CatalogError, match="positive"):
            load_motors(path)
    path.write_text(path.read_text().replace("-1 kg", "2 kg"))
    assert load_motors(path)[0].mass_kg == 2.0
    missing = tmp_path / "none.yaml"
    with pytest.raises(CatalogError, match=str(missing)):
        load_motors(missing)
