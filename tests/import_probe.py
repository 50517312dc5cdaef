"""Imported by `jobs_for_tests.warm_note`: notes the pid of every process that imports it
(in $SYNTH_TEST_PROBE, a folder), so tests see which processes imported the job's modules."""

import os
from pathlib import Path

_folder = os.environ.get("SYNTH_TEST_PROBE")
if _folder:
    (Path(_folder) / f"{os.getpid()}.imported").write_text("")
