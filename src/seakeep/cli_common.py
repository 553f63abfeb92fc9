"""What every ``seakeep`` command shares: exit codes, the error guard, common options and the
strict ``--json`` writer.

Exit codes (also in ``seakeep --help`` and the README):

==== =====================================================================================
 0   success
 1   the run failed: a simulation diverged (numerical blow-up), a batch case failed
 2   input error: a bad case, hull, record or result file, or a bad command-line option
 3   the ship capsized (a physical result, saved like any other; ``seakeep run``)
 70  internal error: a bug in seakeep or a plugin (``SEAKEEP_DEBUG=1`` shows the traceback)
 130 interrupted (Ctrl-C or SIGTERM); a run saves its partial result beside the output, a
     sweep keeps its finished cells
==== =====================================================================================

Only the project's own input-error type, :class:`seakeep.schema.CaseError`, is reported as an
input error; any other exception is a bug and is reported as internal.
"""

from __future__ import annotations

import functools
import os
import shlex
import signal
import sys
import warnings

import typer
from typer.core import TyperGroup

try:  # typer >= 0.20 carries its own copy of click
    from typer._click import exceptions as _cx
except ImportError:  # pragma: no cover - older typer on click
    from click import exceptions as _cx

from .io import check_writable
from .schema import CaseError

__all__ = ["writable", "OneLineErrors", "EXIT_OK", "EXIT_FAILED", "EXIT_CAPSIZED", "EXIT_INPUT", "sigterm_as_interrupt", "EXIT_INTERNAL", "EXIT_INTERRUPTED",
           "EXIT_CODES_HELP", "fail", "guard", "flag", "json_option", "echo_json",
           "command_line", "CaseArg", "SetOpt"]

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_INPUT = 2
EXIT_CAPSIZED = 3
EXIT_INTERNAL = 70
EXIT_INTERRUPTED = 130

EXIT_CODES_HELP = (f"Exit codes: {EXIT_OK} success; {EXIT_FAILED} run failed (divergence, a "
                   f"failed batch case); {EXIT_INPUT} input error (case, hull or record file, "
                   f"option); {EXIT_CAPSIZED} the ship capsized (result saved); {EXIT_INTERNAL} internal error (a bug: set SEAKEEP_DEBUG=1 for the "
                   f"traceback); {EXIT_INTERRUPTED} interrupted (Ctrl-C, SIGTERM; a run saves its "
                   f"partial result beside the output).")


class OneLineErrors(TyperGroup):
    """The command group of ``seakeep``: a bad option is one line ``error: seakeep run:
    Invalid value for '--dt': ...`` on stderr and exit 2, like every other input error (not
    click's usage box)."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode, **extra)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except _cx.NoArgsIsHelpError as exc:
            typer.echo(exc.ctx.get_help() if exc.ctx else exc.format_message(), err=True)
            sys.exit(EXIT_INPUT)
        except _cx.UsageError as exc:
            where = exc.ctx.command_path if exc.ctx else "seakeep"
            msg = " ".join(exc.format_message().split())
            typer.echo(f"error: {where}: {msg} (see {where} --help)", err=True)
            sys.exit(EXIT_INPUT)
        except typer.Abort:
            typer.echo("interrupted", err=True)
            sys.exit(EXIT_INTERRUPTED)
        except _cx.ClickException as exc:
            typer.echo(f"error: {' '.join(exc.format_message().split())}", err=True)
            sys.exit(exc.exit_code)
        sys.exit(rv if isinstance(rv, int) else EXIT_OK)

    # typer gives its own --help option no metavar, which its help then shows as ``<bool>``
    def get_help_option(self, ctx):
        return _plain(super().get_help_option(ctx))

    def get_command(self, ctx, name):
        cmd = super().get_command(ctx, name)
        if cmd is not None:
            _plain(cmd.get_help_option(ctx))
            for param in cmd.params:
                _name_free_text(param)
        return cmd


def _plain(option):
    if option is not None:
        option.metavar = ""
    return option


#: what a free-text option holds, shown in the help instead of typer's ``<str>``
_FREE_TEXT = {"scheduler": "ADDRESS", "forces": "MODELS", "coefficients": "PROVIDER",
              "speed": "SPEED", "direct": "KEY=VALUE,...", "polar": "KEY=VALUE,...",
              "x": "DIM", "y": "DIM", "var": "VARIABLE"}


def _name_free_text(param) -> None:
    if not isinstance(param, typer.core.TyperOption) or param.metavar is not None:
        return
    if param.is_flag or not _is_free_text(param):
        return
    name = (param.name or "").lower()
    param.metavar = _FREE_TEXT.get(name, "RANGE" if _is_range(param) else name.upper())


def _is_free_text(param) -> bool:
    # typer >= 0.29 describes a parameter's type itself; older ones through click's type
    show = getattr(param, "display_type", None)
    if show is not None:
        return show(None) == "<str>"
    return getattr(getattr(param, "type", None), "name", None) in ("str", "text")


def _is_range(param) -> bool:
    return "start:stop:step" in (param.help or "")


def writable(**outputs) -> None:
    """Check, before any work, that each output given (option name -> path or None) can be
    written (:func:`seakeep.io.check_writable`); ``--plot=x.png`` as ``plot=...``."""
    for option, path in outputs.items():
        if path is not None:
            check_writable(path, "-o" if option == "o" else f"--{option.replace('_', '-')}")


def fail(msg: str, code: int = EXIT_INPUT):
    """One line ``error: msg`` on stderr, then exit with ``code``."""
    typer.echo(f"error: {msg}", err=True)
    raise typer.Exit(code)


def guard(fn=None, *, on_interrupt=None):
    """Run a command body with the project's exit codes: CaseError -> 2 with its one-line
    message; KeyboardInterrupt -> 130 (``on_interrupt()`` may say what was kept); any other
    exception -> 70, reported as an internal error (no traceback unless SEAKEEP_DEBUG)."""
    if fn is None:
        return functools.partial(guard, on_interrupt=on_interrupt)

    @functools.wraps(fn)
    def wrapper(*a, **k):
        try:
            with warnings.catch_warnings():
                warnings.showwarning = _one_line_warning
                return fn(*a, **k)
        except CaseError as exc:
            fail(str(exc))
        except typer.Exit:
            raise
        except KeyboardInterrupt:
            msg = on_interrupt(*a, **k) if on_interrupt else None
            typer.echo(f"\ninterrupted{': ' + msg if msg else ''}", err=True)
            raise typer.Exit(EXIT_INTERRUPTED) from None
        except BrokenPipeError:
            # the reader closed the pipe (`seakeep plugins | head`): it has what it wanted;
            # stdout goes to /dev/null so that Python's own flush at exit stays quiet
            _quiet_stdout()
            raise typer.Exit(EXIT_OK) from None
        except Exception as exc:  # a bug, not bad input: say so in one line
            if os.environ.get("SEAKEEP_DEBUG"):
                raise
            fail(f"internal error: {type(exc).__name__}: {exc} (set SEAKEEP_DEBUG=1 for the "
                 "traceback, and please report it)", code=EXIT_INTERNAL)
    return wrapper


def _quiet_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """A Python warning as one line ``warning: ...`` on stderr (no source line)."""
    typer.echo(f"warning: {message}", err=True)


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def sigterm_as_interrupt() -> None:
    """SIGTERM is handled like Ctrl-C: a run saves its partial result, a sweep its cells."""
    try:
        signal.signal(signal.SIGTERM, _raise_interrupt)
    except ValueError:  # not the main thread (an embedding application): leave it alone
        pass


def flag(*names: str, help: str) -> bool:  # noqa: A002 - typer's keyword
    """A boolean option shown as a plain flag (no ``<bool>`` in the help)."""
    return typer.Option(False, *names, help=help, metavar="", show_default=False)


def json_option(what: str = "the numbers") -> bool:
    """``--json``: print ``what`` as strict JSON on stdout instead of the text report."""
    return flag("--json", help=f"print {what} as strict JSON (NaN and infinity as null) instead "
                               "of the text report")


def echo_json(obj) -> None:
    """Print ``obj`` as strict JSON (:func:`seakeep.io.jsonout.dumps`)."""
    from .io.jsonout import dumps

    typer.echo(dumps(obj))


def command_line() -> str:
    """This process's command line as ``seakeep ...`` (stored in result files)."""
    return "seakeep " + " ".join(shlex.quote(a) for a in sys.argv[1:])


CaseArg = typer.Argument(None, help="case TOML file (default: the embedded default case)",
                         show_default=False)
SetOpt = typer.Option(None, "--set", help="override a case key: key.path=value (repeatable)",
                      metavar="KEY=VALUE")
