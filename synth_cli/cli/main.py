"""`synth`: the click group, logging levels, and the one place errors become exit status 2."""

from __future__ import annotations

import importlib.util
import logging
import sys

import click

from .. import __version__
from ..errors import SynthError

# command name -> "module:attribute"; imported only when the command runs, so --help is fast
COMMANDS = {
    "table": "synth_cli.cli.table:table",
    "structures": "synth_cli.cli.structures:structures",
    "bench": "synth_cli.cli.bench:bench",
    "run": "synth_cli.cli.run:run",
    "prepare": "synth_cli.cli.prepare:prepare",
    "check": "synth_cli.cli.check:check",
    "show": "synth_cli.cli.show:show",
    "plot": "synth_cli.cli.plot:plot",
    "export-urdf": "synth_cli.cli.export_urdf:export_urdf",
    "animate": "synth_cli.cli.animate:animate",
}


class LazyGroup(click.Group):
    def list_commands(self, ctx):
        return sorted(name for name, target in COMMANDS.items()
                      if importlib.util.find_spec(target.split(":")[0]) is not None)

    def get_command(self, ctx, name):
        target = COMMANDS.get(name)
        if target is None or name not in self.list_commands(ctx):
            return None
        module, attr = target.split(":")
        mod = __import__(module, fromlist=[attr])
        return getattr(mod, attr)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="synth")
@click.option("-v", "--verbose", count=True, help="More log output (repeat for debug).")
@click.option("-q", "--quiet", count=True, help="Less log output.")
def cli(verbose: int, quiet: int):
    """Combined structural and dimensional synthesis of serial robot manipulators."""
    level = logging.WARNING - 10 * verbose + 10 * quiet
    logging.basicConfig(level=max(logging.DEBUG, min(level, logging.CRITICAL)),
                        format="synth: %(levelname)s: %(message)s", stream=sys.stderr)


def main(argv=None) -> int:
    """Entry point: every SynthError is one line on stderr and exit status 2."""
    try:
        cli.main(args=argv, prog_name="synth", standalone_mode=False)
    except SynthError as exc:
        click.echo(f"synth: error: {exc}", err=True)
        return 2
    except click.exceptions.Abort:
        click.echo("synth: interrupted", err=True)
        return 130
    except click.UsageError as exc:
        where = exc.ctx.command_path if exc.ctx is not None else "synth"
        click.echo(f"synth: error: {exc.format_message()} (see '{where} --help')", err=True)
        return 2
    except click.ClickException as exc:
        click.echo(f"synth: error: {exc.format_message()}", err=True)
        return 2
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except KeyboardInterrupt as exc:  # also SIGTERM/SIGHUP inside `synth run` (128 + signal)
        click.echo("synth: interrupted", err=True)
        return 128 + getattr(exc, "signum", 2)
    return 0


def run() -> None:
    sys.exit(main())
