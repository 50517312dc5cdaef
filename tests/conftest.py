import signal
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def example_results(tmp_path_factory):
    """name -> results file of a small run of the example task (tests/example_runs.py): every
    structure of the 2T1R example, a sample of the 3T1R example's (the slow tests run all)."""
    from example_runs import SAMPLE_3T1R, run_example

    base = tmp_path_factory.mktemp("examples")
    cache: dict = {}

    def get(name):
        if name not in cache:
            structures = SAMPLE_3T1R if name == "scara_pick_place" else None
            cache[name] = run_example(name, base / name, structures)
        return cache[name]
    return get


@pytest.fixture
def default_sigint():
    """Python's own SIGINT handler, as in a run started at a terminal (a test run started as
    a shell's background job inherits SIGINT ignored, and spawned workers start with their
    parent's disposition); the old one back afterwards."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)
