"""symbolic/clibrary.py: the hand-written C kernels' build, cache and fallback."""

from __future__ import annotations

import ctypes
import importlib
import logging

import pytest

from synth_cli.symbolic import clibrary

compiled_module = importlib.import_module("synth_cli.symbolic.compiled")

needs_cc = pytest.mark.skipif(compiled_module._compiler() is None, reason="no C compiler")
SOURCE = "double twice(double x) { return 2.0 * x; }\n"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setattr(compiled_module, "cache_dir", lambda: tmp_path)
    return tmp_path


@needs_cc
def test_builds_once_and_loads_from_the_cache(cache, monkeypatch):
    lib = clibrary.c_library("twice", SOURCE, "test kernel")
    lib.twice.restype, lib.twice.argtypes = ctypes.c_double, [ctypes.c_double]
    assert lib.twice(1.25) == 2.5
    assert list(cache.rglob("twice*"))
    monkeypatch.setattr(clibrary, "_build", lambda *a: pytest.fail("rebuilt a cached kernel"))
    again = clibrary.c_library("twice", SOURCE, "test kernel")
    again.twice.restype, again.twice.argtypes = ctypes.c_double, [ctypes.c_double]
    assert again.twice(-3.0) == -6.0


@needs_cc
def test_a_failing_build_is_none_with_one_warning(cache, caplog):
    with caplog.at_level(logging.WARNING):
        assert clibrary.c_library("broken", "this is not C;\n", "test kernel") is None
    warned = [r for r in caplog.records if "test kernel not available" in r.getMessage()]
    assert len(warned) == 1 and "compiling the test kernel failed" in warned[0].getMessage()


def test_no_compiler_is_none(cache, monkeypatch):
    monkeypatch.setattr(compiled_module, "_compiler", lambda: None)
    assert clibrary.c_library("twice", SOURCE, "test kernel") is None
