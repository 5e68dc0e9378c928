"""``smartloc plugins``: every plugin, its distribution, hooks and what it provides."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import click
from rich.table import Table
from rich.text import Text

from smartloc.cli._common import emit_json, format_option, out_console

if TYPE_CHECKING:
    from smartloc.registry import Registry

__all__ = ["plugins"]


@click.command("plugins")
@click.argument("part", required=False)
@format_option
def plugins(part: str | None, fmt: str) -> None:
    """List every plugin of the `smartloc` entry-point group and what it provides.

    Shows each plugin's distribution and version, the hooks it implements and the
    localizers, monitors, behaviours and input sources it provides (the names a robot config
    uses). With PART (a name a config writes after `plugin:`), shows that part instead: its
    plugin, its options (type, default, meaning) and the events a monitor raises or the
    actions a behaviour carries out. A plugin that does not match its hook specifications is
    refused with a message naming the plugin, the hook and the argument (exit status 2).
    SMARTLOC_TRACE_HOOKS=1 traces every hook call on standard error.

    \b
    Examples:
      smartloc plugins
      smartloc plugins --format json
      smartloc plugins dead_reckoning
      smartloc plugins smart_monitors --format json
    """
    from smartloc.registry import build_registry

    registry = build_registry()
    if part is not None:
        _show_part(registry, part, fmt)
        return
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
                "without_hooks": {k: list(v) for k, v in registry.idle_plugins().items()},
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
        table.add_row(info.name, dist, "\n".join(info.hooks) or "none", "\n".join(provides))
    console.print(table)
    for name, unmarked in sorted(registry.idle_plugins().items()):
        which = (
            f": {', '.join(unmarked)} {'is' if len(unmarked) == 1 else 'are'} not marked"
            if unmarked
            else ""
        )
        console.print(
            f"warning: plugin {name} implements no hook{which} (hint: mark each hook function"
            " with @hookimpl, from smartloc import hookimpl; docs/plugins.md)",
            markup=False,
            highlight=False,
        )


def _show_part(registry: Registry, name: str, fmt: str) -> None:
    from smartloc.plugin_parts import describe_part

    parts = describe_part(registry, name)
    if fmt == "json":
        emit_json({"parts": [p.to_json() for p in parts]})
        return
    console = out_console()
    for info in parts:
        head = f"{info.kind} {info.name} (plugin {info.plugin})"
        console.print(head + (f": {info.description}" if info.description else ""), markup=False)
        if info.events:
            console.print(f"events: {', '.join(info.events)}", markup=False)
        if info.actions:
            words = info.values or {}
            console.print(
                "actions: "
                + ", ".join(
                    f"{a} ({' | '.join(words[a])})" if a in words else a for a in info.actions
                ),
                markup=False,
            )
        if not info.options:
            console.print("options: none")
            continue
        table = Table(title=f"options of {info.name}", title_justify="left")
        for col in ("option", "type", "default", "meaning"):
            table.add_column(col, overflow="fold")
        for o in info.options:
            default = "(required)" if o.required else json.dumps(o.default, ensure_ascii=False)
            table.add_row(*(Text(cell) for cell in (o.name, o.type, default, o.description)))
        console.print(table)
