"""``smartloc net check`` and ``smartloc net show``: validate net files, and show what is in one."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

import click
from rich.table import Table

from smartloc.cli._common import EXIT_USER_ERROR, emit_json, format_option, out_console
from smartloc.errors import Diagnostic, NetFileError
from smartloc.net.model import ARC_KINDS, Net

__all__ = ["check", "expand_net_files", "net_summary", "property_formula_problems", "show"]

_PLAIN_PT_HELP = (
    "Skip the closure check (immediate transitions that would fire forever), for plain P/T"
    " nets from other tools whose unlabelled transitions are not meant as immediate."
)


@click.command("check")
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option("--plain-pt", is_flag=True, help=_PLAIN_PT_HELP)
@format_option
@click.pass_context
def check(ctx: click.Context, files: tuple[Path, ...], plain_pt: bool, fmt: str) -> None:
    """Check net files (YAML or PNML) and list every problem of every file.

    A folder stands for the net files directly inside it (*.yaml, *.yml, *.pnml, *.xml).
    Each problem has the file, line and column, the key path, what is wrong and a hint.
    Property formulas are parsed and their names checked as ``smartloc verify`` does (not
    evaluated). Exit status 0 when all files are valid, 2 when any is not.

    \b
    Examples:
      smartloc net check nets/smart_localization.yaml
      smartloc net check nets model.pnml --format json
    """
    from smartloc.net.io import NET_SUFFIXES, load_net

    expanded = expand_net_files(files)
    results: list[dict[str, Any]] = []
    console = out_console()
    for path in expanded:
        try:
            if path.is_dir():
                raise NetFileError.single(
                    "no net files in this folder",
                    file=str(path),
                    hint="net files end in " + ", ".join(NET_SUFFIXES),
                )
            net = load_net(path, closure_checks=not plain_pt)
            formula_problems = property_formula_problems(net, path)
            if formula_problems:
                raise NetFileError(formula_problems)
        except NetFileError as exc:
            results.append(
                {
                    "file": str(path),
                    "valid": False,
                    "errors": [d.to_dict() for d in exc.diagnostics],
                }
            )
            if fmt == "text":
                n = len(exc.diagnostics)
                console.print(
                    f"[bold red]✗[/] {path}: {n} problem{'s' if n != 1 else ''}", markup=True
                )
                for d in exc.diagnostics:
                    console.print(f"  {d.format()}", markup=False, highlight=False)
            continue
        results.append({"file": str(path), "valid": True, "errors": []})
        if fmt == "text":
            counts = ", ".join(
                _count(n, word)
                for n, word in (
                    (len(net.places), "place"),
                    (len(net.transitions), "transition"),
                    (len(net.events), "event"),
                    (len(net.properties), "property"),
                )
            )
            console.print(f"[bold green]✓[/] {path}: valid ({counts})", markup=True)
    if fmt == "json":
        emit_json({"files": results})
    elif len(expanded) != 1:
        bad = sum(not r["valid"] for r in results)
        console.print(f"{len(expanded) - bad} of {len(expanded)} files valid", markup=False)
    if any(not r["valid"] for r in results):
        ctx.exit(EXIT_USER_ERROR)


def expand_net_files(given: Iterable[Path]) -> list[Path]:
    """The paths given, each folder replaced by the net files directly inside it.

    A folder without net files (``*.yaml``, ``*.yml``, ``*.pnml``, ``*.xml``) is kept as it
    is, so that the caller reports it ("no net files in this folder").
    """
    from smartloc.net.io import NET_SUFFIXES

    expanded: list[Path] = []
    for path in given:
        if path.is_dir():
            inside = sorted(p for p in path.iterdir() if p.suffix.lower() in NET_SUFFIXES)
            files = [p for p in inside if p.is_file()]
            expanded.extend(files if files else [path])
        else:
            expanded.append(path)
    return expanded


def _count(n: int, word: str) -> str:
    if n == 1:
        return f"1 {word}"
    return f"{n} {word[:-1]}ies" if word.endswith("y") else f"{n} {word}s"


def property_formula_problems(net: Net, path: Path) -> list[Diagnostic]:
    """Every property formula of a net that does not parse or names something unknown.

    The formulas are parsed and their names checked exactly as ``smartloc verify`` does
    (nothing is evaluated). In a YAML file each problem is located at the formula's text.
    """
    if not net.properties:
        return []
    from smartloc.errors import FormulaError
    from smartloc.net.compiled import compile_net
    from smartloc.net.ctl.grammar import FormulaLocation, parse_formula
    from smartloc.net.verify import check_formula_names
    from smartloc.yamlfile import load_yaml

    marks = None
    lines: list[str] = []
    if path.suffix.lower() in (".yaml", ".yml"):
        marks = load_yaml(path, filename=str(path), error_cls=NetFileError).values
        lines = path.read_text(encoding="utf-8").splitlines()
    cnet = compile_net(net)
    problems: list[Diagnostic] = []
    for i, prop in enumerate(net.properties):
        key: tuple[str | int, ...] = ("properties", i, "formula")
        line = column = None
        mark = marks.get(key) if marks is not None else None
        if mark is not None:
            line, column = mark.line, mark.column
            text = lines[line - 1] if 0 < line <= len(lines) else ""
            if column - 1 < len(text) and text[column - 1] in "\"'":
                column += 1  # the formula starts after the opening quote
            if mark.end_line != mark.line:
                column = None  # a folded or multi-line scalar: no exact column
        loc = FormulaLocation(
            file=str(path), line=line, column=column, path=key, source=f"property {prop.name!r}"
        )
        try:
            formula = parse_formula(prop.formula, loc)
        except FormulaError as exc:
            problems.extend(exc.diagnostics)
            continue
        problems.extend(check_formula_names(formula, prop.formula, cnet, prop.graph, loc))
    return problems


def _arcs_text(arcs: dict[str, int]) -> str:
    return ", ".join(p if w == 1 else f"{p}×{w}" for p, w in arcs.items())


def _action_text(actions: dict[str, Any]) -> str:
    from smartloc.net.yaml_io import flow_text

    return "; ".join(f"{name}: {flow_text(value)}" for name, value in actions.items())


def net_summary(net: Net, file: str | None = None) -> dict[str, Any]:
    """The content of a net as JSON-ready data (what ``net show --format json`` prints)."""
    events: dict[str, list[str]] = {e: [] for e in net.events}
    for t in net.transitions:
        if t.event is not None:
            events[t.event].append(t.id)
    return {
        "file": file,
        "name": net.name,
        "description": net.description,
        "places": [
            {
                "id": p.id,
                "label": p.label,
                "tokens": p.tokens,
                "capacity": p.capacity,
                "actions": dict(net.actions.get(p.id, {})),
            }
            for p in net.places
        ],
        "transitions": [
            {
                "id": t.id,
                "label": t.label,
                "event": t.event,
                "priority": t.priority,
                **{key: dict(getattr(t, attr)) for attr, key in ARC_KINDS},
            }
            for t in net.transitions
        ],
        "events": events,
        "immediate": [t.id for t in net.transitions if t.event is None],
        "initial_marking": net.initial_tokens(),
        "properties": [p.model_dump() for p in net.properties],
    }


@click.command("show")
@click.argument("file", type=click.Path(path_type=Path))
@click.option("--plain-pt", is_flag=True, help=_PLAIN_PT_HELP)
@format_option
@click.pass_context
def show(ctx: click.Context, file: Path, plain_pt: bool, fmt: str) -> None:
    """Show a net file: places, transitions, events and properties as tables.

    \b
    Examples:
      smartloc net show nets/smart_localization.yaml
      smartloc net show nets/smart_localization.yaml --format json
    """
    from smartloc.net.io import load_net

    try:
        net = load_net(file, closure_checks=not plain_pt)
    except NetFileError as exc:
        if fmt != "json":
            raise
        emit_json({"error": exc.summary, "diagnostics": [d.to_dict() for d in exc.diagnostics]})
        ctx.exit(EXIT_USER_ERROR)
    data = net_summary(net, str(file))
    if fmt == "json":
        emit_json(data)
        return
    console = out_console()
    console.print(f"[bold]{net.name}[/]  ({file})", markup=True)
    if net.description:
        console.print(net.description.strip(), markup=False)
    places = Table(title="Places", title_justify="left")
    for col in ("id", "label", "tokens", "capacity", "actions"):
        places.add_column(col, justify="right" if col in ("tokens", "capacity") else "left")
    for p in data["places"]:
        places.add_row(
            p["id"],
            p["label"],
            str(p["tokens"]),
            "∞" if p["capacity"] is None else str(p["capacity"]),
            _action_text(p["actions"]),
        )
    console.print(places)
    transitions = Table(title="Transitions (file order = tie-break order)", title_justify="left")
    for col in ("id", "label", "event", "priority", "in", "out", "read", "inhibit"):
        transitions.add_column(
            col,
            justify="right" if col == "priority" else "left",
            min_width=len("(immediate)") if col == "event" else None,
        )
    for t in net.transitions:
        transitions.add_row(
            t.id,
            t.label,
            t.event if t.event is not None else "(immediate)",
            str(t.priority),
            *(_arcs_text(getattr(t, attr)) for attr, _ in ARC_KINDS),
        )
    console.print(transitions)
    events = Table(title="Events", title_justify="left")
    events.add_column("event")
    events.add_column("transitions (highest priority first)")
    for event, tids in data["events"].items():
        ordered = sorted(tids, key=lambda tid: -net.transition(tid).priority)
        events.add_row(event, ", ".join(ordered))
    if data["immediate"]:
        events.add_row("(immediate)", ", ".join(data["immediate"]))
    console.print(events)
    if net.properties:
        props = Table(title="Properties", title_justify="left")
        for col in ("name", "graph", "expected", "formula", "description"):
            props.add_column(col)
        for prop in net.properties:
            props.add_row(
                prop.name,
                prop.graph,
                "true" if prop.expected else "false",
                prop.formula,
                prop.description,
            )
        console.print(props)
    marking = ", ".join(f"{p}×{n}" if n != 1 else p for p, n in net.initial_tokens().items())
    console.print(f"initial marking: {{{marking}}}", markup=False)
