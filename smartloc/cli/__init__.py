"""The ``smartloc`` command line: one console script, verbs grouped by what the user does.

Every command has ``--help`` with an example and ``--format json`` for machines. Exit status:
0 success, 1 a check failed (a property, a bar, a conformance), 2 bad input or usage.
"""

from __future__ import annotations

import click

from smartloc import __version__
from smartloc.cli._common import LazyGroup

__all__ = ["main"]

#: Top-level commands: name -> "module:attribute". Each module owns its own commands.
COMMANDS: dict[str, str] = {
    "net": "smartloc.cli.net_cmds:net",
    "bench": "smartloc.cli.bench_cmds:bench",
    "schema": "smartloc.cli.schema_cmd:schema",
    "verify": "smartloc.cli.verify_cmd:verify",
    "analyze": "smartloc.cli.analyze_cmd:analyze",
    "log": "smartloc.cli.log_cmds:log",
    "eval": "smartloc.cli.eval_cmds:eval_group",
    "map": "smartloc.cli.map_cmds:map_group",
    "plugins": "smartloc.cli.plugins_cmd:plugins",
    "run": "smartloc.cli.run_cmd:run",
    "conform": "smartloc.cli.conform_cmd:conform",
    "world": "smartloc.cli.world_cmds:world",
    "sim": "smartloc.cli.sim_cmd:sim",
    "demo": "smartloc.cli.demo_cmd:demo",
    "replay": "smartloc.cli.replay_cmd:replay",
    "lem": "smartloc.cli.lem_cmds:lem",
}


@click.group(
    cls=LazyGroup, lazy_commands=COMMANDS, context_settings={"help_option_names": ["-h", "--help"]}
)
@click.version_option(__version__, prog_name="smartloc")
def main() -> None:
    """smartloc: indoor robot localization whose behaviour logic is a verified Petri net.

    \b
    Examples:
      smartloc net check nets/smart_localization.yaml
      smartloc net run nets/smart_localization.yaml --scenario crowd
    """
