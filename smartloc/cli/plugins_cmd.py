"""``smartloc plugins``: every plugin, its distribution, hooks and what it provides."""

from __future__ import annotations

import click
from rich.table import Table

from smartloc.cli._common import emit_json, format_option, out_console

__all__ = ["plugins"]


@click.command("plugins")
@format_option
def plugins(fmt: str) -> None:
    """List every plugin of the `smartloc` entry-point group and what it provides.

    Shows each plugin's distribution and version, the hooks it implements and the
    localizers, monitors, behaviours and input sources it provides (the names a robot config
    uses). A plugin that does not match its hook specifications is refused with a message
    naming the plugin, the hook and the argument (exit status 2). SMARTLOC_TRACE_HOOKS=1
    traces every hook call on standard error.

    \b
    Examples:
      smartloc plugins
      smartloc plugins --format json
    """
    from smartloc.registry import build_registry

    registry = build_registry()
    infos = registry.plugins()
    if fmt == "json":
        emit_json(
            {
                "plugins": [i.to_json() for i in infos],
                "localizers": {k: v.spec.description for k, v in registry.localizers.items()},
                "monitors": {
                    k: {"events": list(v.spec.events), "description": v.spec.description}
                    for k, v in registry.monitors.items()
                },
                "behaviours": {
                    k: {"actions": list(v.spec.actions), "description": v.spec.description}
                    for k, v in registry.behaviours.items()
                },
                "sources": {k: v.spec.description for k, v in registry.sources.items()},
            }
        )
        return
    console = out_console()
    table = Table(title=f"{len(infos)} smartloc plugins")
    for col in ("plugin", "distribution", "hooks", "provides"):
        # hook names stay whole in a narrow terminal; the other columns fold
        table.add_column(col, no_wrap=col == "hooks", overflow="fold")
    for info in infos:
        provides = []
        for kind, names in (
            ("localizers", info.localizers),
            ("monitors", info.monitors),
            ("behaviours", info.behaviours),
            ("sources", info.sources),
        ):
            if names:
                provides.append(f"{kind}: {', '.join(names)}")
        dist = f"{info.distribution} {info.version}" if info.distribution else "(in Python)"
        table.add_row(info.name, dist, "\n".join(info.hooks), "\n".join(provides))
    console.print(table)
