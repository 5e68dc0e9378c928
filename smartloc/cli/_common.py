"""Shared pieces of the command line: output format, JSON output, user-error handling."""

from __future__ import annotations

import functools
import importlib
import json
import math
import sys
from collections.abc import Callable
from typing import Any, TypeVar, cast

import click
from rich.console import Console
from rich.text import Text

from smartloc.errors import FileAccessError, InputFileError, SmartlocError, UserError

__all__ = [
    "EXIT_CHECK_FAILED",
    "EXIT_OK",
    "EXIT_USER_ERROR",
    "FORMAT_META_KEY",
    "JSON_ASKED_META_KEY",
    "LazyGroup",
    "asks_for_json",
    "emit_json",
    "err_console",
    "format_option",
    "out_console",
]

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_USER_ERROR = 2

F = TypeVar("F", bound=Callable[..., Any])


def out_console() -> Console:
    """A rich console on standard output (made per call so tests can capture output)."""
    # emoji=False: a location such as "net.yaml:100:8" must not print as "net.yaml💯8"
    return Console(file=sys.stdout, highlight=False, soft_wrap=True, emoji=False)


def err_console() -> Console:
    """A rich console on standard error."""
    return Console(file=sys.stderr, highlight=False, soft_wrap=True, emoji=False)


#: Key in ``click.Context.meta`` (shared by a whole command chain) of the chosen format.
FORMAT_META_KEY = "smartloc.format"


def _remember_format(ctx: click.Context, _param: click.Parameter, value: str) -> str:
    ctx.meta[FORMAT_META_KEY] = value
    return value


def format_option(func: F) -> F:
    """Add ``--format text|json`` (stored as ``fmt``), and refuse non-finite numbers.

    The choice is also kept in the context's ``meta``, so a user error raised anywhere in the
    command is reported as JSON when JSON was asked for. Every command has this option, so it
    also checks, before the command runs, that no float option is ``nan`` or ``inf`` (click's
    ranges let ``nan`` through: every comparison with it is false).
    """

    @functools.wraps(func)
    def checked(*args: Any, **kwargs: Any) -> Any:
        ctx = click.get_current_context(silent=True)
        if ctx is not None:  # called as a plain function (no click context): nothing to check
            _refuse_non_finite(ctx)
        return func(*args, **kwargs)

    return click.option(
        "--format",
        "fmt",
        type=click.Choice(["text", "json"]),
        default="text",
        show_default=True,
        callback=_remember_format,
        help="Output for people (text) or machines (json).",
    )(cast(F, checked))


def _refuse_non_finite(ctx: click.Context) -> None:
    for param in ctx.command.params:
        value = ctx.params.get(param.name or "")
        for item in value if isinstance(value, tuple | list) else (value,):
            if isinstance(item, float) and not math.isfinite(item):
                raise click.BadParameter(
                    f"must be a finite number, got {item}", ctx=ctx, param=param
                )


def emit_json(data: Any) -> None:
    """Write ``data`` as indented JSON on standard output."""
    sys.stdout.write(json.dumps(data, indent=2, sort_keys=False, default=_json_default) + "\n")


def _json_default(obj: Any) -> Any:
    try:
        import numpy as np

        if isinstance(obj, np.generic):
            return obj.item()
        if isinstance(obj, np.ndarray):
            return obj.tolist()
    except ImportError:  # pragma: no cover - numpy is a dependency
        pass
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def report_user_error(exc: UserError, *, as_json: bool = False) -> None:
    """Print a user error without a traceback (as JSON on standard output when asked)."""
    if as_json:
        payload: dict[str, Any] = {"error": str(exc).splitlines()[0]}
        if isinstance(exc, InputFileError):
            payload["diagnostics"] = [d.to_dict() for d in exc.diagnostics]
        sys.stdout.write(json.dumps(payload, indent=2) + "\n")
        return
    console = err_console()
    # the messages are plain text: "[x m, y m]" or "EX[LocSucc]" must not be read as markup
    if isinstance(exc, InputFileError):
        console.print(Text.assemble(("error:", "bold red"), f" {exc.summary}"))
        for d in exc.diagnostics:
            console.print(f"  {d.format()}", markup=False)
    else:
        console.print(Text.assemble(("error:", "bold red"), f" {exc}"))


#: Key in ``click.Context.meta``: the command line holds ``--format json`` (seen before parsing).
JSON_ASKED_META_KEY = "smartloc.json_asked"


def asks_for_json(args: list[str]) -> bool:
    """Whether a command line asks for ``--format json`` (before the ``--`` separator)."""
    for i, arg in enumerate(args):
        if arg == "--":
            return False
        if arg == "--format=json" or (arg == "--format" and args[i + 1 : i + 2] == ["json"]):
            return True
    return False


def _json_asked(ctx: click.Context) -> bool:
    return ctx.meta.get(FORMAT_META_KEY) == "json" or bool(ctx.meta.get(JSON_ASKED_META_KEY))


def report_usage_error(exc: click.UsageError) -> None:
    """Print a click usage error (bad option value, missing argument) as JSON on standard output.

    The payload has the same ``error`` key as a user error, the command concerned and a hint.
    """
    command = exc.ctx.command_path if exc.ctx is not None else None
    payload: dict[str, Any] = {
        "error": exc.format_message(),
        "command": command,
        "hint": f"see '{command or 'smartloc'} --help'",
    }
    sys.stdout.write(json.dumps(payload, indent=2) + "\n")


class LazyGroup(click.Group):
    """A click group whose subcommands are imported only when used.

    ``lazy_commands`` maps a command name to ``"module.path:attribute"``, so ``smartloc --help``
    stays fast and a command's heavy imports (numba, matplotlib) cost only that command.
    User errors raised anywhere below are shown without a traceback and exit with status 2.
    """

    def __init__(
        self, *args: Any, lazy_commands: dict[str, str] | None = None, **kwargs: Any
    ) -> None:
        super().__init__(*args, **kwargs)
        self.lazy_commands: dict[str, str] = dict(lazy_commands or {})

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *self.lazy_commands})

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name in self.lazy_commands:
            module_name, attr = self.lazy_commands[cmd_name].split(":")
            command = getattr(importlib.import_module(module_name), attr)
            if not isinstance(command, click.Command):  # pragma: no cover - programming error
                raise TypeError(f"{self.lazy_commands[cmd_name]} is not a click command")
            return command
        return super().get_command(ctx, cmd_name)

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        # Remember whether JSON was asked for before any option is parsed, so a usage error
        # (a bad option value, a missing file) raised while parsing is JSON as well.
        if asks_for_json(args):
            ctx.meta[JSON_ASKED_META_KEY] = True
        return super().parse_args(ctx, args)

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except UserError as exc:
            report_user_error(exc, as_json=_json_asked(ctx))
            ctx.exit(EXIT_USER_ERROR)
        except SmartlocError as exc:
            if _json_asked(ctx):
                sys.stdout.write(json.dumps({"error": str(exc)}, indent=2) + "\n")
            else:
                err_console().print(f"[bold red]error:[/] {exc}", markup=True)
            ctx.exit(EXIT_USER_ERROR)
        except click.UsageError as exc:
            if not _json_asked(ctx):
                raise
            report_usage_error(exc)
            ctx.exit(EXIT_USER_ERROR)
        except MemoryError as exc:
            # Sizes come from the user (a resolution of 1e-6 m, millions of samples): say what
            # could not be allocated instead of a traceback.
            detail = str(exc) or "an allocation failed"
            report_user_error(
                UserError(
                    f"not enough memory: {detail} (hint: the options or the input ask for more"
                    " than this machine has; use a coarser --resolution or smaller counts)"
                ),
                as_json=_json_asked(ctx),
            )
            ctx.exit(EXIT_USER_ERROR)
        except OSError as exc:
            # A file the user named could not be read or written (a missing folder on an output
            # path, no permission, a full disk): a located user error, never a traceback.
            if exc.filename is None:
                raise
            report_user_error(FileAccessError.from_os_error(exc), as_json=_json_asked(ctx))
            ctx.exit(EXIT_USER_ERROR)
