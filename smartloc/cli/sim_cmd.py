"""``smartloc sim WORLD``: drive the simulated robot and write a CARMEN log and TUM ground truth."""

from __future__ import annotations

from pathlib import Path

import click

from smartloc.cli._common import emit_json, format_option, out_console
from smartloc.sim.world import CrowdEvent, KidnapEvent

__all__ = ["sim"]


def _numbers(text: str, option: str, shape: str, count: int) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", ":").split(":")]
    except ValueError:
        values = []
    if len(values) not in (count, count + 1) or (option == "--kidnap" and len(values) != count):
        raise click.BadParameter(f"{text!r} is not {shape}", param_hint=option)
    return values


def _crowd(text: str) -> CrowdEvent:
    from pydantic import ValidationError

    v = _numbers(text, "--crowd", "T:D:K or T:D:K:DIST (seconds, seconds, people, metres)", 3)
    data = {"kind": "crowd", "time_s": v[0], "duration_s": v[1], "count": int(v[2])}
    if len(v) == 4:
        data["distance_m"] = v[3]
    try:
        return CrowdEvent.model_validate(data)
    except ValidationError as exc:
        msg = exc.errors()[0]["msg"]
        raise click.BadParameter(f"{text!r}: {msg}", param_hint="--crowd") from None


def _kidnap(text: str) -> KidnapEvent:
    from pydantic import ValidationError

    v = _numbers(text, "--kidnap", "T:X,Y,DEG (seconds, metres, metres, degrees)", 4)
    try:
        return KidnapEvent.model_validate({"kind": "kidnap", "time_s": v[0], "to": v[1:]})
    except ValidationError as exc:
        msg = exc.errors()[0]["msg"]
        raise click.BadParameter(f"{text!r}: {msg}", param_hint="--kidnap") from None


@click.command()
@click.argument("world_name", metavar="WORLD")
@click.option("--steps", type=click.IntRange(min=1), default=1000, show_default=True,
              help="Frames to simulate (one per laser or sonar event).")  # fmt: skip
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of every random draw.")  # fmt: skip
@click.option("--people", type=click.IntRange(min=0), default=None,
              help="Number of people (default: the world's count).")  # fmt: skip
@click.option("--mode", type=click.Choice(["random", "planned", "stop"]), default="random",
              show_default=True, help="Motion mode of the robot.")  # fmt: skip
@click.option("--laser-rate", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Laser scans per second (default 10).")  # fmt: skip
@click.option(
    "--options",
    "options_file",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="YAML file of simulator options (laser, sonar, odometry, motion); see docs/simulator.md.",
)
@click.option("--crowd", "crowds", multiple=True, metavar="T:D:K[:DIST]",
              help="Scenario: K people surround the robot at T s for D s.")  # fmt: skip
@click.option("--kidnap", "kidnaps", multiple=True, metavar="T:X,Y,DEG",
              help="Scenario: carry the robot to (X, Y, DEG) at T s.")  # fmt: skip
@click.option("--no-world-events", is_flag=True, help="Drop the world file's own events.")
@click.option(
    "--overwrite",
    "--force",
    "overwrite",
    is_flag=True,
    help="Replace the files of an earlier run in --out.",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("sim_out"),
    show_default=True,
    help="Folder for sim.log, truth.tum, odometry.tum, frames.jsonl, summary.json.",
)
@format_option
def sim(
    world_name: str,
    steps: int,
    seed: int,
    people: int | None,
    mode: str,
    laser_rate: float | None,
    options_file: Path | None,
    crowds: tuple[str, ...],
    kidnaps: tuple[str, ...],
    no_world_events: bool,
    overwrite: bool,
    out_dir: Path,
    fmt: str,
) -> None:
    """Simulate a robot in WORLD and write its log (CARMEN) and ground truth (TUM).

    The same seed gives the same files byte for byte.

    \b
    Examples:
      smartloc sim exhibition_hall --steps 3000 --seed 7 --people 20 --out hall_run
      smartloc sim office_floor --mode planned --out office_run --format json
      smartloc sim corridor --options my_sim.yaml --out corridor_run
      smartloc sim exhibition_hall --no-world-events --crowd 30:20:10 --kidnap 80:5,25,90
    """
    from smartloc.errors import ConfigError
    from smartloc.sim.simulator import SimOptions, Simulator, write_simulation
    from smartloc.sim.world import load_world, with_events
    from smartloc.yamlfile import load_model

    world = load_world(world_name)
    events = [_crowd(text) for text in crowds] + [_kidnap(text) for text in kidnaps]
    if events or no_world_events:
        world = with_events(world, events, keep_own=not no_world_events)
    options = (
        load_model(SimOptions, options_file, filename=str(options_file))
        if options_file is not None
        else SimOptions()
    )
    updates: dict[str, object] = {"initial_mode": mode}
    if laser_rate is not None:
        updates["laser"] = options.laser.model_copy(update={"rate_hz": laser_rate})
    options = options.model_copy(update=updates)
    spec = world.model.people
    if people is not None and people > spec.max_count:
        raise ConfigError.single(
            f"--people {people} is more than world {world.name!r} has room for",
            file=world.source,
            path=("people", "max_count"),
            hint=f"use at most {spec.max_count}, or raise people.max_count in the world file",
        )
    simulator = Simulator(world, options, seed=seed, people=people)
    if fmt == "json":
        summary = write_simulation(simulator, steps, out_dir, overwrite=overwrite)
    else:
        from rich.progress import Progress

        from smartloc.cli._common import err_console

        err = err_console()
        # no bar, and no blank line left behind, when standard error is not a terminal
        with Progress(console=err, transient=True, disable=not err.is_terminal) as progress:
            task = progress.add_task(f"simulating {world.name}", total=steps)
            summary = write_simulation(
                simulator,
                steps,
                out_dir,
                on_frame=lambda _f: progress.advance(task),
                overwrite=overwrite,
            )
    if fmt == "json":
        emit_json({"out": str(out_dir), **summary})
        return
    console = out_console()
    console.print(
        f"{world.name}: {summary['frames']} frames ({summary['scans']} scans, "
        f"{summary['sonar_readings']} sonar readings) over {summary['duration_s']:.1f} s, "
        f"{summary['people']} people, robot drove {summary['distance_m']:.1f} m, "
        f"odometry off by {summary['final_odometry_error_m']:.2f} m at the end"
    )
    console.print(f"wrote {out_dir}/: " + ", ".join(summary["files"]))
