"""``smartloc conform RUN.jsonl NET``: replay a recorded run against a net (token replay)."""

from __future__ import annotations

from pathlib import Path

import click

from smartloc.cli._common import EXIT_CHECK_FAILED, emit_json, format_option, out_console

__all__ = ["conform"]

RECORD_NAMES = ("run.jsonl", "cycles.jsonl")  # smartloc run --out; replay and demo


@click.command("conform")
@click.argument("run_file", metavar="RUN.jsonl", type=click.Path(path_type=Path))
@click.argument("net_file", metavar="NET", type=click.Path(path_type=Path, dir_okay=False))
@format_option
@click.pass_context
def conform(ctx: click.Context, run_file: Path, net_file: Path, fmt: str) -> None:
    """Check that every recorded marking of a run is what the net allows.

    Token replay, as in process-mining conformance checking: from the net's start-up
    marking, each recorded cycle's events are dispatched and closed; the first cycle whose
    recorded marking differs is reported with the events, both markings and the transitions
    that should have fired. The replay then continues from the recorded marking to count
    every deviation (fitness = conforming cycles / cycles). Exit 0 when the run conforms,
    1 when it deviates, 2 for unreadable input. RUN.jsonl may also be the run directory
    (its run.jsonl from smartloc run --out, or cycles.jsonl from replay and demo).

    \b
    Examples:
      smartloc conform runs/paper/run.jsonl nets/smart_localization.yaml
      smartloc conform runs/paper/run.jsonl nets/smart_localization.yaml --format json
      smartloc conform runs/demo nets/smart_localization.yaml
    """
    from smartloc.net.io import load_net
    from smartloc.resources import find_bundled_net
    from smartloc.runtime.conform import conform_run
    from smartloc.runtime.record import file_sha256, read_run

    if not net_file.exists():
        bundled = find_bundled_net(str(net_file))
        if bundled is not None:
            net_file = bundled
    net = load_net(net_file)
    run_file = _record_in(run_file)
    run = read_run(run_file)
    report = conform_run(run, net, net_sha256=file_sha256(net_file))
    if fmt == "json":
        emit_json({"run": str(run_file), "net_file": str(net_file), **report.to_json()})
    else:
        console = out_console()
        verdict = "[green]conforms[/]" if report.ok else "[red]deviates[/]"
        console.print(
            f"{run_file}: {report.cycles} cycles replayed on net {report.net}: {verdict}"
            f" (fitness {report.fitness:.3f}, {len(report.deviations)} deviating)",
            markup=True,
        )
        if report.net_hash_matches is False:
            console.print("note: the run was recorded with a different version of this net file")
        first = report.first
        if first is not None:
            console.print(f"first deviation: cycle {first.cycle} (line {first.line})")
            console.print(f"  events: {', '.join(first.events) or '(none)'}")
            console.print(f"  net allows: {', '.join(first.expected)}", markup=False)
            recorded = "(unreadable)" if first.recorded is None else ", ".join(first.recorded)
            console.print(f"  recorded:   {recorded}", markup=False)
            console.print(
                f"  fired by the net: {' '.join(first.fired_expected) or '(none)'};"
                f" recorded: {' '.join(first.fired_recorded) or '(none)'}",
                markup=False,
            )
            console.print(f"  {first.reason}", markup=False)
    if not report.ok:
        ctx.exit(EXIT_CHECK_FAILED)


def _record_in(path: Path) -> Path:
    """The run record a path names: the file itself, or the record inside a run directory."""
    if not path.is_dir():
        return path
    for name in RECORD_NAMES:
        if (path / name).is_file():
            return path / name
    from smartloc.errors import InputFileError

    raise InputFileError.single(
        f"a run directory without a run record (looked for {' and '.join(RECORD_NAMES)})",
        file=str(path),
        hint="give the record file, or the folder `smartloc run/replay/demo --out` wrote",
    )
