"""``smartloc net ...``: check, show, render, run and convert net files."""

from __future__ import annotations

import click

from smartloc.cli._common import LazyGroup

__all__ = ["net"]

#: Subcommands of ``smartloc net``: name -> "module:attribute".
NET_COMMANDS: dict[str, str] = {
    "check": "smartloc.cli.net_check:check",
    "show": "smartloc.cli.net_check:show",
    "convert": "smartloc.cli.net_convert:convert",
    "run": "smartloc.cli.net_run:run",
    "render": "smartloc.cli.net_run:render",
}


@click.group(cls=LazyGroup, lazy_commands=NET_COMMANDS)
def net() -> None:
    """Work with behaviour net files (YAML or PNML).

    \b
    Examples:
      smartloc net check nets/smart_localization.yaml
      smartloc net show nets/smart_localization.yaml
    """
