import json
import subprocess
import sys

from synth_cli import __version__
from synth_cli.cli.main import main


def test_version(capsys):
    assert main(["--version"]) == 0
    assert __version__ in capsys.readouterr().out


def test_help_lists_table(capsys):
    assert main(["--help"]) == 0
    assert "table" in capsys.readouterr().out


def test_table_json(capsys):
    assert main(["table", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["scara"]["n_beta"] == 10 and data["scara"]["zeros"] == [19, 40]
    assert data["industrial"]["zeros"] == [87, 228]
    assert data["lwr"]["zeros"] == [124, 315]
    for key in ("dof", "n_rho", "n_delta", "n_beta", "zeros", "ops_regressor", "ops_dynamics",
                "ops_product"):
        assert key in data["lwr"]


def test_bad_option_is_one_line_exit_2():
    proc = subprocess.run([sys.executable, "-m", "synth_cli", "table", "--format", "xml"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr


def test_synth_error_is_one_line(monkeypatch, capsys):
    from synth_cli.errors import ConfigError
    import synth_cli.table as table_module

    def boom(*a, **k):
        raise ConfigError("task.yaml: trajectory.samples: must be at least 2")

    monkeypatch.setattr(table_module, "table", boom)
    assert main(["table"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["synth: error: task.yaml: trajectory.samples: must be at least 2"]
