"""``smartloc verify``: check the properties declared in net files; JUnit XML for CI."""

from __future__ import annotations

import contextlib
import shlex
from pathlib import Path
from typing import Any

import click
from rich.table import Table
from rich.text import Text

from smartloc.cli._common import (
    EXIT_CHECK_FAILED,
    EXIT_OK,
    EXIT_USER_ERROR,
    emit_json,
    err_console,
    format_option,
    out_console,
)
from smartloc.cli.junit import NetOutcome, property_explanation, write_junit
from smartloc.cli.net_check import expand_net_files
from smartloc.errors import InputFileError, NetFileError, UserError
from smartloc.net.behaviour_graph import BehaviourOptions, cycles_from_patterns
from smartloc.net.io import NET_SUFFIXES, load_net
from smartloc.net.verify import NetReport, PropertyResult, VerifyOptions, verify_file
from smartloc.resources import find_bundled_net

__all__ = ["verify"]


def _resolve(name: str) -> Path:
    """A net path as given, or a bundled net's path when only its name is given."""
    path = Path(name)
    if path.exists():
        return path
    bundled = find_bundled_net(name)
    return bundled if bundled is not None else path


def _noun(graph: str, n: int) -> str:
    word = "stable marking" if graph == "behaviour" else "state"
    return word if n == 1 else word + "s"


def _status(result: PropertyResult) -> Text:
    if not result.conclusive:
        return Text("inconclusive", style="bold yellow")
    if result.passed:
        return Text("ok", style="green")
    return Text("FAILED", style="bold red")


#: Suffixes of PNML files: they cannot hold a ``properties:`` block.
_PNML_SUFFIXES = (".pnml", ".xml")


def _how_to_give_properties(file: str) -> str:
    """What to do about a net file that declares no properties.

    A YAML net gets a ``properties:`` block. A PNML file has nowhere to put one, so the
    properties go on the command line; a net without events (a P/T net from another tool)
    is checked on its plain reachability graph.

    Args:
        file: The net file as the user named it.

    Returns:
        The advice, one clause without a final full stop.
    """
    path = Path(file)
    if path.suffix.lower() not in _PNML_SUFFIXES:
        return "add a `properties:` block, see docs/verification.md"
    try:
        has_events = bool(load_net(path).events)
    except UserError:  # it was read a moment ago; if it changed since, give the general advice
        has_events = True
    command = f"smartloc verify {shlex.quote(file)} -p deadlock_free -p live -p reversible"
    if has_events:
        example = f"`{command}`"
    else:
        example = (
            f"`{command} --graph plain` (the net has no events: check its plain reachability graph)"
        )
    return (
        f"a PNML file has no `properties:` block: give them with -p, e.g. {example}, or"
        " convert it to YAML (smartloc net convert) and add one; see docs/verification.md"
    )


def _with_formulas(file: str, how: str) -> str:
    """The advice with "or give -p FORMULA" for a YAML net (a PNML advice says it already)."""
    return how if Path(file).suffix.lower() in _PNML_SUFFIXES else f"{how}, or give -p FORMULA"


def _none_required(advice: str) -> str:
    """Why a net without properties fails under ``--require-properties``."""
    return (
        "no properties, nothing was checked, and --require-properties asks for at least one"
        f" ({advice})"
    )


def _print_report(report: NetReport, show_traces: bool, require_properties: bool, how: str) -> None:
    console = out_console()
    sizes = ", ".join(
        f"{g.states} {_noun(k, g.states)} ({k}{'' if g.complete else ', truncated'})"
        for k, g in report.graphs.items()
    )
    if not report.properties and require_properties:
        console.print(
            Text.assemble(
                (report.file or report.net, "bold"),
                ": ",
                ("FAILED", "bold red"),
                f": {_none_required(_with_formulas(report.file or report.net, how))}",
            )
        )
        return
    if not report.properties:
        console.print(
            Text.assemble(
                (report.file or report.net, "bold"),
                f": no properties, nothing was checked ({how}; `smartloc analyze` reports"
                " deadlocks, liveness and bounds without one)",
            )
        )
        return
    console.print(Text.assemble((report.file or report.net, "bold"), f": {sizes or 'no graph'}"))
    table = Table(show_edge=False, pad_edge=False, box=None)
    table.add_column("property")
    table.add_column("graph")
    table.add_column("verdict")
    table.add_column("expected")
    table.add_column("result")
    for r in report.properties:
        table.add_row(
            Text(r.name),
            r.graph,
            "holds" if r.holds else "fails",
            "holds" if r.expected else "fails",
            _status(r),
        )
    console.print(table)
    for r in report.properties:
        if show_traces or not r.passed:
            console.print(Text(f"\n{r.name}:", style="bold"))
            console.print(Text(property_explanation(r)))
    failed = sum(not r.passed for r in report.properties)
    n = len(report.properties)
    summary = f"{n} propert{'y' if n == 1 else 'ies'}, {failed} failed"
    console.print(Text(summary, style="bold red" if failed else "bold green"))


def _print_error(file: str, exc: UserError) -> None:
    console = err_console()
    if isinstance(exc, InputFileError):
        console.print(f"[bold red]error:[/] {exc.summary}", markup=True)
        for d in exc.diagnostics:
            console.print(f"  {d.format()}", markup=False, highlight=False)
    else:
        console.print(f"[bold red]error:[/] {file}: ", markup=True, end="")
        console.print(str(exc), markup=False, highlight=False)


def _error_json(file: str, exc: UserError) -> dict[str, Any]:
    out: dict[str, Any] = {"file": file, "error": str(exc).splitlines()[0]}
    if isinstance(exc, InputFileError):
        out["diagnostics"] = [d.to_dict() for d in exc.diagnostics]
    return out


def _unchecked(outcome: NetOutcome) -> bool:
    """Whether a net was read and had no property to check."""
    return outcome.report is not None and not outcome.report.properties


def _outcome_json(outcome: NetOutcome, require_properties: bool) -> dict[str, Any]:
    if outcome.report is not None:
        data = outcome.report.to_dict()
        if _unchecked(outcome):
            data["hint"] = outcome.hint
        if require_properties and _unchecked(outcome):
            data["passed"] = False
            data["failure"] = _none_required(outcome.hint)
        return data
    assert outcome.error is not None
    return _error_json(outcome.file, outcome.error)


@click.command()
@click.argument("nets", nargs=-1, required=True, metavar="NET...")
@click.option(
    "--property",
    "-p",
    "selected",
    multiple=True,
    metavar="NAME_OR_FORMULA",
    help="Check only this property of the net file, or this formula (repeatable).",
)
@click.option(
    "--graph",
    type=click.Choice(["behaviour", "plain"]),
    default="behaviour",
    show_default=True,
    help="Graph for formulas given with --property.",
)
@click.option(
    "--cycle",
    "cycles",
    multiple=True,
    metavar="PATTERN",
    help="Behaviour-graph edge alphabet: the events of one cycle in dispatch order, ','"
    " between events, '|' between alternatives (repeatable). Default: each event alone.",
)
@click.option(
    "--max-states",
    type=click.IntRange(min=1),
    default=2_000_000,
    show_default=True,
    help="State budget of the plain reachability graph.",
)
@click.option(
    "--time-budget",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    help="Time budget of the plain reachability graph (s).",
)
@click.option(
    "--junit",
    "junit_path",
    type=click.Path(dir_okay=False),
    default=None,
    help="Also write a JUnit XML report here (for CI).",
)
@click.option("--traces", is_flag=True, help="Show witnesses of passing properties too.")
@click.option(
    "--require-properties",
    is_flag=True,
    help="Fail (exit 1) for a net that declares no properties when none are given with"
    " --property, instead of reporting that nothing was checked (for CI).",
)
@format_option
def verify(
    nets: tuple[str, ...],
    selected: tuple[str, ...],
    graph: str,
    cycles: tuple[str, ...],
    max_states: int,
    time_budget: float | None,
    junit_path: str | None,
    traces: bool,
    require_properties: bool,
    fmt: str,
) -> None:
    """Check the properties declared in net files (exit 0 all as expected, 1 not, 2 bad input).

    Each property of a net's `properties:` block is checked on its graph (behaviour: the
    stable markings with event-labelled cycles; plain: the P/T reachability graph); a property
    whose verdict is not the expected one is shown with a shortest counterexample from the
    initial marking. A folder stands for the net files directly inside it (*.yaml, *.yml,
    *.pnml, *.xml). A net without properties is reported as not checked (exit 0), or fails
    with --require-properties. See docs/verification.md for the formula language.

    \b
    Examples:
      smartloc verify nets/smart_localization.yaml
      smartloc verify nets/*.yaml --junit reports/verify.xml
      smartloc verify nets --require-properties
      smartloc verify nets/smart_localization.yaml -p "AG (P12 -> P9)"
      smartloc verify net.yaml --cycle "LocSucc|NotLocSucc,Obstacles|NotObstacles" --format json
    """
    behaviour = BehaviourOptions(cycles=cycles_from_patterns(cycles) if cycles else None)
    options = VerifyOptions(behaviour=behaviour, max_states=max_states, time_budget=time_budget)
    outcomes: list[NetOutcome] = []
    status_console = err_console()
    live = fmt == "text" and status_console.is_terminal
    for path in expand_net_files(_resolve(name) for name in nets):
        try:
            if path.is_dir():
                raise NetFileError.single(
                    "no net files in this folder",
                    file=str(path),
                    hint="net files end in " + ", ".join(NET_SUFFIXES),
                )
            with contextlib.ExitStack() as stack:
                progress = None
                if live:
                    status = stack.enter_context(status_console.status(f"verifying {path}"))

                    def progress(text: str, status: Any = status, path: Path = path) -> None:
                        status.update(f"verifying {path}: {text}")

                report = verify_file(
                    path,
                    select=selected,
                    adhoc_graph="plain" if graph == "plain" else "behaviour",
                    options=options,
                    progress=progress,
                )
        except UserError as exc:
            outcomes.append(NetOutcome(str(path), error=exc))
            if fmt == "text":
                _print_error(str(path), exc)
            continue
        how = "" if report.properties else _how_to_give_properties(str(path))
        advice = _with_formulas(str(path), how) if how else ""
        outcomes.append(
            NetOutcome(str(path), report=report, require_properties=require_properties, hint=advice)
        )
        if fmt == "text":
            _print_report(report, traces, require_properties, how)
    if junit_path is not None:
        written = write_junit(outcomes, junit_path)
        if fmt == "text":
            err_console().print(f"JUnit report: {written}", markup=False, highlight=False)
    missing = [o.file for o in outcomes if require_properties and _unchecked(o)]
    if fmt == "json":
        emit_json(
            {
                "nets": [_outcome_json(o, require_properties) for o in outcomes],
                "passed": not missing
                and all(o.report is not None and o.report.passed for o in outcomes),
                "without_properties": [o.file for o in outcomes if _unchecked(o)],
            }
        )
    ctx = click.get_current_context()
    if any(o.error is not None for o in outcomes):
        ctx.exit(EXIT_USER_ERROR)
    if missing or any(o.report is not None and not o.report.passed for o in outcomes):
        ctx.exit(EXIT_CHECK_FAILED)
    ctx.exit(EXIT_OK)
