"""``smartloc net run`` (event cycles through the engine) and ``smartloc net render`` (pictures)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import click
from rich.table import Table
from rich.text import Text

from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console
from smartloc.errors import UnknownNameError, UserError
from smartloc.net.compiled import compile_net
from smartloc.net.engine import DEFAULT_CLOSURE_BOUND, check_events, marking_from_dict
from smartloc.net.model import Net

__all__ = ["actions_in_force", "parse_event_cycles", "parse_marking", "render", "run"]


def parse_event_cycles(text: str) -> list[list[str]]:
    """Parse ``"A,B;C"`` into ``[["A", "B"], ["C"]]`` (cycles by ``;``, events by ``,``).

    Args:
        text: The ``--events`` value.

    Returns:
        The cycles; a trailing ``;`` is allowed.

    Raises:
        UserError: An empty cycle, an empty event name, or a name with a space in it.
    """
    parts = text.split(";")
    if parts and not parts[-1].strip() and len(parts) > 1:
        parts = parts[:-1]
    cycles: list[list[str]] = []
    for i, part in enumerate(parts, start=1):
        events = [e.strip() for e in part.split(",")]
        if not part.strip():
            raise UserError(
                f"--events: cycle {i} is empty; separate cycles with ';' and events with ','"
                ' (e.g. "NotLocSucc,NotObstacles;LocSucc,NotObstacles")'
            )
        if any(not e for e in events):
            raise UserError(f"--events: cycle {i} ({part.strip()!r}) has an empty event name")
        spaced = next((e for e in events if len(e.split()) > 1), None)
        if spaced is not None:
            raise UserError(
                f"--events: cycle {i}: {spaced!r} is not one event name (names are single"
                " words); separate the events of a cycle with ',' and cycles with ';'"
                f" (e.g. {','.join(spaced.split())!r})"
            )
        cycles.append(events)
    return cycles


def parse_marking(text: str) -> dict[str, int]:
    """Parse ``"P1,P4"`` or ``"P1=2,P4"`` into ``{"P1": 1, "P4": 1}`` / ``{"P1": 2, ...}``.

    Args:
        text: The ``--marking`` value (an empty string is the empty marking).

    Returns:
        Tokens by place.

    Raises:
        UserError: A count that is not a non-negative integer.
    """
    out: dict[str, int] = {}
    for item in (s.strip() for s in text.split(",")):
        if not item:
            continue
        name, _, count = item.partition("=")
        name = name.strip()
        try:
            n = int(count) if count else 1
        except ValueError:
            raise UserError(
                f"--marking: {item!r}: the token count must be an integer (e.g. P1=2)"
            ) from None
        out[name] = out.get(name, 0) + n
    return out


def _load(path: Path) -> Net:
    from smartloc.net.io import load_net

    return load_net(path)


def actions_in_force(net: Net, marking: Mapping[str, int]) -> dict[str, Any]:
    """The actions of the marked places, merged in place order (a later place wins a clash).

    Args:
        net: The net.
        marking: Tokens by place.

    Returns:
        Action name -> options.
    """
    out: dict[str, Any] = {}
    for p in net.place_ids:
        if marking.get(p):
            out.update(net.actions.get(p, {}))
    return out


def _fmt_value(value: Any) -> str:
    return value if isinstance(value, str) else repr(value)


@click.command("run")
@click.argument("file", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--events",
    "events_text",
    metavar="CYCLES",
    help='Event cycles: ";" between cycles, "," between the events of one cycle, in'
    ' dispatch order, e.g. "NotLocSucc,NotObstacles;LocSucc,NotObstacles".',
)
@click.option(
    "--scenario",
    metavar="NAME|FILE",
    help="A shipped scenario (start, locsucc, crowd, people_leave) or a scenario file; its"
    " expected markings are checked.",
)
@click.option(
    "--bound",
    type=click.IntRange(min=1),
    default=DEFAULT_CLOSURE_BOUND,
    show_default=True,
    help="Most immediate firings in one closure before it is reported as a livelock.",
)
@format_option
def run(file: Path, events_text: str | None, scenario: str | None, bound: int, fmt: str) -> None:
    """Run event cycles through the token engine and show each stable marking.

    Cycle 0 is always the start-up closure of the initial marking (it may fire nothing);
    cycle N is the N-th cycle given. Each event is dispatched in order (every enabled
    transition with that event fires once, highest priority first), then immediate
    transitions fire until none is enabled. With --scenario, a cycle whose marking or firing
    sequence differs from the scenario's expectation makes the command exit with status 1.
    Without --events or --scenario only the start-up (cycle 0) is run.

    \b
    Examples:
      smartloc net run nets/smart_localization.yaml --scenario crowd
      smartloc net run nets/smart_localization.yaml --events "LocSucc;NotLocSucc,Obstacles"
      smartloc net run nets/smart_localization.yaml --scenario people_leave --format json
    """
    from smartloc.net.scenario import (
        ScenarioCycle,
        find_scenario,
        load_scenario,
        run_scenario,
    )

    if events_text is not None and scenario is not None:
        raise UserError("give either --events or --scenario, not both")
    net = _load(file)
    cnet = compile_net(net)
    cycles: list[ScenarioCycle] = []
    name = ""
    description = ""
    expect_start = None
    scenario_file = None
    if scenario is not None:
        scenario_file = find_scenario(scenario)
        scn = load_scenario(scenario_file, net=net)
        cycles = list(scn.cycles)
        name = scn.name
        description = scn.description
        expect_start = scn.start
    elif events_text is not None:
        for i, evs in enumerate(parse_event_cycles(events_text), start=1):
            try:
                check_events(cnet, evs)
            except UnknownNameError as exc:
                raise UnknownNameError(f"--events, cycle {i}: {exc}") from None
            cycles.append(ScenarioCycle(events=tuple(evs)))
    result = run_scenario(cnet, cycles, name=name, expect_start=expect_start, bound=bound)
    checked = any(c.expected is not None or c.expected_fired is not None for c in result.cycles)

    if fmt == "json":
        payload: dict[str, Any] = {
            "net": net.name,
            "file": str(file),
            "scenario": name or None,
            "scenario_file": str(scenario_file) if scenario_file else None,
            "cycles": [],
        }
        for c in result.cycles:
            entry = c.to_dict()
            entry["by_event"] = [{"event": e, "fired": list(ts)} for e, ts in c.by_event]
            entry["actions"] = actions_in_force(net, c.marking)
            payload["cycles"].append(entry)
        if checked:
            payload["ok"] = result.ok
            payload["failures"] = result.failures()
        emit_json(payload)
    else:
        _print_run(net, file, result, name, checked, description)
    if checked and not result.ok:
        click.get_current_context().exit(EXIT_CHECK_FAILED)


def _print_run(
    net: Net, file: Path, result: Any, name: str, checked: bool, description: str
) -> None:
    console = out_console()
    if not console.is_terminal:
        console.width = max(console.width, 110)  # piped output: no terminal to wrap for
    if description:
        console.print(Text(description, style="dim"))
    title = f"{net.name or file.stem}" + (f" — scenario {name}" if name else "")
    table = Table(title=title, title_justify="left", title_style="bold", show_lines=True)
    table.add_column("cycle", justify="right", style="bold")
    table.add_column("events → transitions fired")
    table.add_column("stable marking", style="cyan")
    table.add_column("actions in force")
    if checked:
        table.add_column("check", justify="center")
    for c in result.cycles:
        cell = Text()
        for i, (event, ts) in enumerate(c.by_event):
            if i:
                cell.append("\n")
            cell.append("start-up" if event is None else event, style="bold")
            cell.append(" → " + (" ".join(ts) if ts else "—"))
        if c.note and c.index:
            cell.append("\n" + c.note, style="dim italic")
        actions = actions_in_force(net, c.marking)
        row: list[Any] = [
            str(c.index),
            cell,
            Text(" ".join(p if n == 1 else f"{p}:{n}" for p, n in c.marking.items()) or "∅"),
            Text("\n".join(f"{k}: {_fmt_value(v)}" for k, v in actions.items())),
        ]
        if checked:
            if c.expected is None and c.expected_fired is None:
                row.append(Text(""))
            else:
                row.append(Text("✓", style="green") if c.ok else Text("✗", style="bold red"))
        table.add_row(*row)
    console.print(table)
    if checked:
        if result.ok:
            console.print(Text("✓ every expected marking and firing sequence matched", "green"))
        else:
            for line in result.failures():
                console.print(Text("✗ mismatch: " + line, style="bold red"))


@click.command("render")
@click.argument("file", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "-o",
    "--output",
    "output",
    required=True,
    type=click.Path(path_type=Path, dir_okay=False),
    help="Picture to write: .svg or .png (needs Graphviz) or .dot (always works).",
)
@click.option(
    "--marking",
    "marking_text",
    metavar="PLACES",
    help='Tokens to draw instead of the initial marking: "P1,P4,P7" or "P1=2,P4".',
)
@click.option("--labels", is_flag=True, help="Also write the long labels of places/transitions.")
@click.option("--no-actions", is_flag=True, help="Do not write the actions under the places.")
@click.option(
    "--rankdir",
    type=click.Choice(["LR", "TB", "RL", "BT"]),
    default="LR",
    show_default=True,
    help="Layout direction.",
)
@click.option("--force", is_flag=True, help="Overwrite OUTPUT if it exists.")
@format_option
def render(
    file: Path,
    output: Path,
    marking_text: str | None,
    labels: bool,
    no_actions: bool,
    rankdir: str,
    force: bool,
    fmt: str,
) -> None:
    """Draw a net as a Graphviz picture (SVG, PNG or DOT).

    Places are circles with their tokens (dots, or a count), transitions boxes with their
    event and priority (immediate ones dark), read arcs dashed without arrowhead, inhibitor
    arcs ending in a circle, weights on the arcs, actions under the places. OUTPUT is never
    overwritten unless --force is given.

    \b
    Examples:
      smartloc net render nets/smart_localization.yaml -o net.svg
      smartloc net render nets/smart_localization.yaml -o crowd.png --marking P2,P3,P6,P9,P12
      smartloc net render nets/smart_localization.yaml -o net.dot --labels --rankdir TB
    """
    from smartloc.net.render import RenderOptions, render_net

    net = _load(file)
    marking = None
    if marking_text is not None:
        cnet = compile_net(net)
        spec = parse_marking(marking_text)
        marking_from_dict(cnet, spec)  # validates names, counts and capacities
        marking = {p: n for p, n in spec.items() if n}
    written = render_net(
        net,
        output,
        marking=marking,
        options=RenderOptions(rankdir=rankdir, show_labels=labels, show_actions=not no_actions),
        force=force,
    )
    size = written.stat().st_size
    if fmt == "json":
        emit_json(
            {
                "file": str(file),
                "output": str(written),
                "format": written.suffix.lstrip(".").lower(),
                "bytes": size,
                "marking": marking if marking is not None else net.initial_tokens(),
            }
        )
        return
    out_console().print(f"wrote {written} ({size} bytes)", markup=False)
