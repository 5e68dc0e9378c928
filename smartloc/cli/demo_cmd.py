"""``smartloc demo``: closed-loop smart localization in a simulated world (hall by default)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from rich.console import Group
from rich.live import Live
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

from smartloc.cli._common import (
    EXIT_CHECK_FAILED,
    emit_json,
    err_console,
    format_option,
    out_console,
)

__all__ = ["demo", "status_line"]


def status_line(record: Any) -> str:
    """The live status of one cycle: time, marking, events, pose source and error.

    Args:
        record: A :class:`~smartloc.runtime.CycleRecord`.

    Returns:
        One line of text.
    """
    from smartloc.demo import pose_error

    error = pose_error(record.to_json())
    err = "   -   " if error is None else f"{error:5.2f} m"
    said = f'  says "{record.said[0]}"' if record.said else ""
    return (
        f"t={record.time:5.1f} s  {' '.join(record.marking):<22}  "
        f"{'+'.join(record.events):<24}  pose: {record.pose_source:<9} error {err}{said}"
    )


def _story_table(story: Any, records: tuple[dict[str, Any], ...]) -> Table:
    times = {int(r["cycle"]): float(r["time"]) for r in records}

    def at(cycle: int | None) -> str:
        return "never" if cycle is None else f"cycle {cycle} ({times.get(cycle, 0.0):.1f} s)"

    table = Table(title="What happened", show_lines=False)
    table.add_column("step")
    table.add_column("when")
    lem = story.lem
    if lem is not None:

        def judged(region: str | None, right: bool | None, truth: str | None) -> str:
            if right is None:
                return ""
            return f": {region} (right)" if right else f": {region} (wrong: robot in {truth})"

        located = judged(lem.located_region, lem.located_right, lem.located_truth)
        seeded = judged(lem.seeded_region, lem.seeded_right, lem.seeded_truth)
        table.add_row("SubdivisionLocated (LEM)", at(lem.located) + located)
        table.add_row("  MCL seeded in the subdivision", at(lem.seeded) + seeded)
    s = story.start
    table.add_row("first LocSucc (planned motion)", at(s.first_locsucc))
    table.add_row("first right absolute pose", at(s.first_right_absolute))
    for i, c in enumerate(story.crowds):
        tag = f"crowd {i + 1}" if len(story.crowds) > 1 else "crowd"
        table.add_row(f"{tag} gathers", at(c.start_cycle))
        steps = [
            ("  Obstacles", c.obstacles),
            (f'  "{c.said or "Please move back."}"', c.move_back),
            ("  update skipped", c.update_skipped),
            ("  odometry pose", c.odometry_pose),
        ]
        # in the order they happened (the odometry pose often comes first: localization
        # fails as the crowd gathers, before the corruption is high enough for Obstacles)
        for label, cycle in sorted(steps, key=lambda s: (s[1] is None, s[1] or 0)):
            table.add_row(label, at(cycle))
        table.add_row(f"{tag} leaves", at(c.end_cycle))
        table.add_row("  normal localization again", at(c.normal_again))
        table.add_row("  absolute again", at(c.absolute_again))
    for i, k in enumerate(story.kidnaps):
        tag = f"kidnap {i + 1}" if len(story.kidnaps) > 1 else "kidnap"
        table.add_row(f"{tag}: robot carried away", at(k.kidnap_cycle))
        table.add_row("  detected (NotLocSucc)", at(k.detected))
        n = "" if k.cycles_to_recover is None else f", {k.cycles_to_recover} cycles later"
        table.add_row("  recovered (right absolute pose)", at(k.recovered) + n)
    return table


@click.command("demo")
@click.option("--world", help="A bundled world or world file (default: the config's); a world"
              " with a bundled demo (office_floor) brings its config and scenario; any other"
              " runs under the hall's, so give it its own --config and --scenario"
              " (docs/simulator.md, 'The demo in your own world').")  # fmt: skip
@click.option("--seed", type=click.IntRange(min=0),
              help="Seed of the whole run (simulator, localizers, behaviours); default: the"
              " config's (1 for the hall).")  # fmt: skip
@click.option("--out", "out_dir", type=click.Path(path_type=Path, file_okay=False),
              default=Path("runs/demo"), show_default=True,
              help="Run directory (cycles.jsonl, *.tum, summary.json).")  # fmt: skip
@click.option("--config", type=click.Path(path_type=Path, dir_okay=False),
              help="Robot config, simulator source (default: the world's bundled).")  # fmt: skip
@click.option("--scenario", type=click.Path(path_type=Path, dir_okay=False),
              help="Crowds, kidnappings, start and duration (default: the world's).")  # fmt: skip
@click.option("--force", is_flag=True, help="Replace an earlier run in --out.")
@format_option
@click.pass_context
def demo(
    ctx: click.Context,
    world: str | None,
    seed: int | None,
    out_dir: Path,
    config: Path | None,
    scenario: Path | None,
    force: bool,
    fmt: str,
) -> None:
    """Closed-loop smart localization in the simulated exhibition hall (or office floor).

    The robot starts lost and explores randomly; MCL converges and LocSucc switches it to
    planned motion; a crowd gathers round it and leaves (Fig. 9: update skipped, "Please move
    back.", odometry pose, then normal again); the robot is kidnapped and the net notices and
    recovers. Everything runs through the ordinary runtime with the simulator as the
    closed-loop source; the net decides. Prints what happened and when, and writes the run
    directory (refusing to replace an earlier run unless --force). Exit 1 when the story's
    checks fail (e.g. a wrong absolute pose in the crowd).

    With --world office_floor the office floor's own config and scenario run
    (nets/lem_then_mcl.yaml): the robot starts lost anywhere on the floor, the LEM localizer
    locates its subdivision from the sonar ring (SubdivisionLocated), MCL is seeded inside it,
    and LocSucc hands over to smart localization; the story says whether the located
    subdivision was the right one.

    \b
    Examples:
      smartloc demo
      smartloc demo --seed 7 --out runs/demo7 --format json
      smartloc demo --force          # run again into runs/demo
      smartloc demo --world office_floor --out runs/office
      smartloc demo --config docs/examples/my_lab/lab.robot.yaml \\
          --scenario docs/examples/my_lab/lab.scenario.yaml --out runs/lab
    """
    from smartloc.demo import prepare_demo, run_demo

    prepared = prepare_demo(config, scenario, world=world, seed=seed)
    if fmt == "text":
        err = err_console()
        progress = Progress(
            TextColumn("[bold]demo[/]"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("cycles"),
            TimeElapsedColumn(),
            console=err,
        )
        task = progress.add_task("cycles", total=prepared.cycles)
        status = Text("starting (the first cycles compile the kernels)")
        with Live(Group(progress, status), console=err, transient=True, refresh_per_second=8):

            def on_cycle(record: Any) -> None:
                progress.advance(task)
                status.plain = status_line(record)

            result = run_demo(prepared, out_dir=out_dir, overwrite=force, on_cycle=on_cycle)
    else:
        result = run_demo(prepared, out_dir=out_dir, overwrite=force)
    story = result.story
    if fmt == "json":
        emit_json({**result.summary, "out": str(out_dir)})
    else:
        console = out_console()
        s = result.summary
        console.print(
            f"{s['cycles']} cycles in {s['world']} (seed {s['seed']}, simulator seed"
            f" {s['sim_seed']}) in {s['seconds']:.1f} s"
        )
        console.print(_story_table(story, result.records))
        console.print(
            f"absolute poses: {story.absolute_cycles} of {story.cycles} cycles, median error"
            f" {story.median_absolute_error_m} m, {story.wrong_absolute} off by more than"
            f" {prepared.scenario.judge.tolerance_m} m"
        )
        for check in story.checks:
            mark = "[green]ok[/]" if check.ok else "[red]FAIL[/]"
            console.print(f"{mark} {check.name}: {check.detail}", markup=True)
        console.print(f"run directory: {out_dir}")
    if not story.ok:
        ctx.exit(EXIT_CHECK_FAILED)
