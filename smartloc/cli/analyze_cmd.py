"""``smartloc analyze``: state space, classical verdicts and invariants of a net file."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from pathlib import Path

import click
from rich.live import Live
from rich.table import Table
from rich.text import Text

from smartloc.cli._common import emit_json, err_console, format_option, out_console
from smartloc.net.analyze import AnalysisReport, AnalyzeOptions, analyze_net
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.invariants import incidence_matrix
from smartloc.net.io import load_net
from smartloc.net.reachability import ProgressInfo
from smartloc.resources import find_bundled_net

__all__ = ["analyze"]


def _resolve(name: str) -> Path:
    path = Path(name)
    if path.exists():
        return path
    bundled = find_bundled_net(name)
    return bundled if bundled is not None else path


def _verdict(value: bool | None) -> Text:
    if value is None:
        return Text("unknown", style="yellow")
    return Text("yes" if value else "no", style="green" if value else "red")


def _count(value: int | None) -> str:
    return "unknown" if value is None else f"{value:,}"


def _print_report(report: AnalysisReport, show_liveness: bool) -> None:
    console = out_console()
    title = f"{report.net}: {report.n_places} places, {report.n_transitions} transitions"
    console.print(Text(title, style="bold"))
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column("what")
    table.add_column("value")
    table.add_row("states", _count(report.states))
    table.add_row("edges", _count(report.edges))
    table.add_row("max tokens in a place", _count(report.max_tokens_place))
    table.add_row("max tokens in a marking", _count(report.max_tokens_marking))
    table.add_row("bounded", _verdict(report.bounded))
    table.add_row("safe", _verdict(report.safe))
    table.add_row("deadlocks", _count(report.deadlocks))
    table.add_row("live", _verdict(report.live))
    table.add_row("reversible", _verdict(report.reversible))
    table.add_row("home markings", _count(report.home_markings))
    if report.dead_transitions is not None:
        table.add_row("dead transitions", ", ".join(report.dead_transitions) or "none")
    table.add_row("seconds", f"{report.seconds:.3f} (graph {report.explore_seconds:.3f})")
    console.print(table)
    for w in report.unbounded:
        text = (
            f"unbounded {w.place}: fire [{' '.join(w.prefix_names)}] then repeat"
            f" [{' '.join(w.pump_names)}]"
        )
        if not w.exact:
            text += " (after repeating the pumps above often enough)"
        console.print(Text(text, style="red"))
    for ex in report.deadlock_examples:
        marking = " ".join(f"{p}={n}" if n != 1 else p for p, n in ex["marking"].items())
        console.print(
            Text(f"deadlock {{{marking}}} after [{' '.join(ex['path'])}]", style="yellow")
        )
    if show_liveness and report.liveness:
        console.print(Text("liveness per transition:", style="bold"))
        for t, level in report.liveness.items():
            console.print(f"  {t}: {level or 'unknown'}", markup=False, highlight=False)
    for kind, invs in (("P", report.p_invariants), ("T", report.t_invariants)):
        if invs is None:
            continue
        console.print(Text(f"{kind}-invariants ({len(invs)}):", style="bold"))
        for inv in invs:
            console.print(f"  {inv.equation()}", markup=False, highlight=False)
    if report.siphons is not None:
        sr = report.siphons
        console.print(
            Text(
                f"minimal siphons: {len(sr.siphons)}, minimal traps: {len(sr.traps)};"
                f" every siphon holds a marked trap (Commoner): {'yes' if sr.commoner else 'no'}"
                + (" -> no deadlock (ordinary net)" if sr.deadlock_free_by_commoner else ""),
                style="bold",
            )
        )
        for siphon in sr.siphons_without_marked_trap[:10]:
            empty = " (empty at start)" if siphon in sr.unmarked_siphons else ""
            console.print(
                f"  siphon without a marked trap: {{{' '.join(siphon)}}}{empty}",
                markup=False,
                highlight=False,
            )
    for note in report.notes:
        err_console().print(f"note: {note}", markup=False, highlight=False)


def _print_incidence(cnet: CompiledNet) -> None:
    matrix = incidence_matrix(cnet)
    table = Table(title="incidence matrix C = post - pre", box=None, pad_edge=False)
    table.add_column("place")
    for t in cnet.transitions:
        table.add_column(t, justify="right")
    for p, row in zip(cnet.places, matrix, strict=True):
        table.add_row(p, *(str(int(v)) if v else "." for v in row))
    out_console().print(table)


@contextlib.contextmanager
def _progress_display(enabled: bool) -> Iterator[Callable[[ProgressInfo], None] | None]:
    if not enabled:
        yield None
        return
    console = err_console()
    with Live(Text(""), console=console, transient=True, refresh_per_second=4) as live:

        def show(info: ProgressInfo) -> None:
            live.update(
                Text(
                    f"exploring: {info.states:,} states, {info.edges:,} edges,"
                    f" frontier {info.frontier:,}, {info.rate:,.0f} states/s,"
                    f" {info.seconds:.1f} s"
                )
            )

        yield show


@click.command()
@click.argument("net_file", metavar="NET")
@click.option(
    "--max-states",
    type=click.IntRange(min=1),
    default=None,
    help="Stop the reachability graph after this many states (partial answer).",
)
@click.option(
    "--time-budget",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    help="Stop exploring after about this many seconds (partial answer).",
)
@click.option("--no-invariants", is_flag=True, help="Do not report P- and T-invariants.")
@click.option("--no-siphons", is_flag=True, help="Do not compute minimal siphons and traps.")
@click.option(
    "--max-invariant-rows",
    type=click.IntRange(min=1),
    default=AnalyzeOptions().max_invariant_rows,
    show_default=True,
    help="Farkas tableau row limit (the invariant computation is exponential at worst).",
)
@click.option(
    "--max-coverability-nodes",
    type=click.IntRange(min=1),
    default=AnalyzeOptions().max_coverability_nodes,
    show_default=True,
    help="Karp-Miller node budget, used when some place has no structural bound.",
)
@click.option(
    "--max-paths",
    type=click.IntRange(min=0),
    default=10,
    show_default=True,
    help="Deadlocks shown with a shortest firing sequence.",
)
@click.option("--liveness", "show_liveness", is_flag=True, help="List L0/L1/L4 per transition.")
@click.option(
    "--incidence",
    "show_incidence",
    is_flag=True,
    help="Also show the incidence matrix C = post - pre (places x transitions).",
)
@click.option("--quiet", "-q", is_flag=True, help="No progress display.")
@format_option
def analyze(
    net_file: str,
    max_states: int | None,
    time_budget: float | None,
    no_invariants: bool,
    no_siphons: bool,
    max_invariant_rows: int,
    max_coverability_nodes: int,
    max_paths: int,
    show_liveness: bool,
    show_incidence: bool,
    quiet: bool,
    fmt: str,
) -> None:
    """Reachability graph, deadlocks, liveness, reversibility, bounds and invariants of NET.

    NET is a YAML or PNML net file (or the name of a bundled net). The plain P/T net is
    analysed: every transition in every marking, events and priorities ignored (see
    docs/analysis.md). An unbounded net is reported with a pumping sequence per unbounded
    place instead of a graph. Exit 0 when the analysis ran (whatever the verdicts), 2 on bad
    input.

    \b
    Examples:
      smartloc analyze nets/smart_localization.yaml
      smartloc analyze ../shared/data/pnml/Philosophers-PT-000010/model.pnml --format json
      smartloc analyze big.pnml --max-states 1000000 --time-budget 60
    """
    path = _resolve(net_file)
    cnet = compile_net(load_net(path, closure_checks=False))
    options = AnalyzeOptions(
        max_states=max_states,
        time_budget=time_budget,
        invariants=not no_invariants,
        siphons=not no_siphons,
        max_invariant_rows=max_invariant_rows,
        max_coverability_nodes=max_coverability_nodes,
        max_paths=max_paths,
    )
    with _progress_display(not quiet and fmt == "text") as progress:
        report = analyze_net(cnet, options, progress=progress)
    if fmt == "json":
        data = report.to_dict()
        data["file"] = str(path)
        if show_incidence:
            data["incidence"] = {
                "places": list(cnet.places),
                "transitions": list(cnet.transitions),
                "matrix": incidence_matrix(cnet).tolist(),
            }
        emit_json(data)
        return
    _print_report(report, show_liveness)
    if show_incidence:
        _print_incidence(cnet)
