"""``smartloc bench ...``: benchmarks with JSON results that can be compared between runs."""

from __future__ import annotations

import click

from smartloc.cli._common import LazyGroup

__all__ = ["bench"]

#: Benchmarks: name -> "module:attribute" of a click command.
BENCHMARKS: dict[str, str] = {
    "cycle": "smartloc.bench.cycle:command",
    "raycast": "smartloc.bench.raycast:command",
    "reach": "smartloc.bench.reach:command",
    "engine": "smartloc.bench.engine:command",
    "sim": "smartloc.bench.sim:command",
    "demo": "smartloc.bench.demo:command",
    "lem-demo": "smartloc.bench.lem_demo:command",
    "verify": "smartloc.bench.verify:command",
    "pnml": "smartloc.bench.pnml:command",
    "lem": "smartloc.bench.lem:command",
    "mcl": "smartloc.bench.mcl:command",
    "accuracy": "smartloc.bench.accuracy:command",
    "mapping": "smartloc.bench.mapping:command",
}


@click.group(cls=LazyGroup, lazy_commands=BENCHMARKS)
def bench() -> None:
    """Measure speed (results as JSON with --format json; see docs/benchmarks.md).

    \b
    Example:
      smartloc bench engine --format json > engine.json
    """
