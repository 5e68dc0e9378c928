"""``smartloc world ...``: list, check and render simulated worlds."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import click
from rich.table import Table

from smartloc.cli._common import emit_json, format_option, out_console

__all__ = ["world"]


def _count(n: int, noun: str) -> str:
    """``1 route``, ``2 routes``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _describe(name: str) -> dict[str, Any]:
    from smartloc.sim.world import load_world

    w = load_world(name)
    xmin, ymin, xmax, ymax = w.bounds
    return {
        "name": w.name,
        "source": w.source,
        "size_m": [round(xmax - xmin, 3), round(ymax - ymin, 3)],
        "segments": len(w.shapes.segments),
        "arcs": len(w.shapes.arcs),
        "discs": len(w.shapes.discs),
        "subdivisions": len(w.cells),
        "rooms": [r.id for r in w.model.rooms],
        "routes": len(w.model.routes),
        "people": w.model.people.count,
        "max_people": w.model.people.max_count,
        "events": [e.kind for e in w.model.events],
        "description": w.model.description,
    }


@click.group()
def world() -> None:
    """Simulated worlds: the bundled ones, your own YAML files.

    \b
    Examples:
      smartloc world list
      smartloc world check my_world.yaml
      smartloc world render exhibition_hall -o hall.png
    """


@world.command("list")
@format_option
def list_worlds(fmt: str) -> None:
    """List the bundled worlds.

    \b
    Example:
      smartloc world list --format json
    """
    from smartloc.sim.world import bundled_worlds

    rows = [_describe(name) for name in bundled_worlds()]
    if fmt == "json":
        emit_json({"worlds": rows})
        return
    table = Table(title="bundled worlds")
    for col in ("name", "size (m)", "segments", "arcs", "discs", "cells", "people"):
        table.add_column(col)
    for r in rows:
        table.add_row(
            r["name"],
            f"{r['size_m'][0]:g} × {r['size_m'][1]:g}",
            str(r["segments"]),
            str(r["arcs"]),
            str(r["discs"]),
            str(r["subdivisions"]),
            f"{r['people']} (max {r['max_people']})",
        )
    out_console().print(table)


@world.command("check")
@click.argument("world_name", metavar="WORLD")
@format_option
def check(world_name: str, fmt: str) -> None:
    """Validate a world file (or a bundled world); exit 2 with located errors when bad.

    \b
    Example:
      smartloc world check my_world.yaml
    """
    info = _describe(world_name)
    if fmt == "json":
        emit_json({"ok": True, "world": info})
    else:
        out_console().print(
            f"{info['source']}: ok ({info['size_m'][0]:g} m × {info['size_m'][1]:g} m, "
            f"{_count(info['subdivisions'], 'subdivision')}, {_count(info['routes'], 'route')})"
        )


@world.command("render")
@click.argument("world_name", metavar="WORLD")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Image to write (.png, .svg or .pdf).",
)
@click.option("--subdivisions/--no-subdivisions", default=True, help="Shade and label cells.")
@click.option("--routes/--no-routes", default=True, help="Draw people's routes.")
@click.option(
    "--trajectory",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="A TUM trajectory (e.g. truth.tum from smartloc sim) to draw.",
)
@click.option(
    "--at",
    "at_time",
    type=click.FloatRange(min=0),
    default=None,
    help="Snapshot: simulate to this time (s), draw the people, the robot and its scan.",
)
@click.option(
    "--people",
    type=click.IntRange(min=0),
    default=None,
    help="With --at: number of people (default: the world's).",
)
@click.option(
    "--seed", type=click.IntRange(min=0), default=0, show_default=True, help="With --at: the seed."
)
@click.option(
    "--mode",
    type=click.Choice(["random", "planned", "stop"]),
    default="stop",
    show_default=True,
    help="With --at: the robot's motion mode.",
)
@click.option(
    "--overwrite", "--force", "overwrite", is_flag=True, help="Replace OUTPUT if it exists."
)
@format_option
def render(
    world_name: str,
    output: Path,
    subdivisions: bool,
    routes: bool,
    trajectory: Path | None,
    at_time: float | None,
    people: int | None,
    seed: int,
    mode: Literal["random", "planned", "stop"],
    overwrite: bool,
    fmt: str,
) -> None:
    """Draw a world: walls, obstacles, subdivisions with their ids, people's routes.

    With --at, the world is simulated up to that time first and the picture shows the people,
    the robot and its laser scan then (e.g. the crowd of the exhibition hall at t = 90 s).

    \b
    Examples:
      smartloc world render exhibition_hall -o hall.png
      smartloc world render office_floor -o office.svg --no-routes
      smartloc world render exhibition_hall -o run.png --trajectory out/truth.tum
      smartloc world render exhibition_hall -o crowd.png --at 90 --people 20 --seed 4
    """
    from smartloc.errors import OutputFileError
    from smartloc.sim.render import render_world
    from smartloc.sim.world import load_world

    if output.exists() and not overwrite:
        raise OutputFileError(
            f"{output} exists; nothing was written (hint: choose another -o, or pass --overwrite)"
        )
    w = load_world(world_name)
    truth = None
    if trajectory is not None:
        from smartloc.io.tum import read_tum

        truth = read_tum(trajectory).poses
    crowd = robot = scan = None
    if at_time is not None:
        crowd, robot, scan = _snapshot(w, at_time, people, seed, mode)
    path = render_world(
        w,
        output,
        show_subdivisions=subdivisions,
        show_routes=routes and at_time is None,
        truth=truth,
        people=crowd,
        robot=robot,
        scan=scan,
    )
    if fmt == "json":
        emit_json({"world": w.name, "output": str(path), "subdivisions": len(w.cells)})
    else:
        out_console().print(f"wrote {path} ({w.name}, {len(w.cells)} convex subdivisions)")


def _snapshot(
    world: Any, at_time: float, people: int | None, seed: int, mode: str
) -> tuple[Any, tuple[float, float, float], tuple[Any, Any]]:
    """People, robot pose and laser end points after simulating to ``at_time``."""
    import numpy as np

    from smartloc.sim.simulator import SimOptions, Simulator

    sim = Simulator(world, SimOptions.model_validate({"initial_mode": mode}), seed=seed,
                    people=people)  # fmt: skip
    frame = sim.step()
    while frame.time < at_time - 1e-9 or frame.scan is None:
        frame = sim.step()
    assert frame.scan is not None and frame.truth is not None
    t = frame.truth
    ok = frame.scan.valid
    ang = frame.scan.angles[ok] + t.theta
    rng = frame.scan.ranges[ok]
    return (
        sim.crowd.discs(),
        (t.x, t.y, t.theta),
        (t.x + rng * np.cos(ang), t.y + rng * np.sin(ang)),
    )


@world.command("map")
@click.argument("world_name", metavar="WORLD")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="ROS map YAML to write (the PGM image goes beside it).",
)
@click.option("--resolution", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Cell size, metres (default: the world's grid_resolution_m).")  # fmt: skip
@click.option("--overwrite", "--force", "overwrite", is_flag=True, help="Replace existing files.")
@format_option
def map_cmd(
    world_name: str, output: Path, resolution: float | None, overwrite: bool, fmt: str
) -> None:
    """Rasterise a world into a ROS map (YAML + PGM) for the localizers.

    \b
    Example:
      smartloc world map exhibition_hall -o maps/hall.yaml
    """
    from smartloc.maps.ros_map import write_ros_map
    from smartloc.sim.rasterize import rasterize_world
    from smartloc.sim.world import load_world

    w = load_world(world_name)
    grid = rasterize_world(w, resolution)
    yaml_path, image = write_ros_map(grid, output, overwrite=overwrite)
    info = {"world": w.name, "yaml": str(yaml_path), "image": str(image), **grid.describe()}
    if fmt == "json":
        emit_json(info)
    else:
        h, wd = grid.shape
        out_console().print(
            f"wrote {yaml_path} and {image} ({wd} × {h} cells of {grid.resolution:g} m)"
        )


@world.command("schema")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the schema to this file instead of standard output.",
)
@format_option
def schema(output: Path | None, fmt: str) -> None:
    """Print the JSON Schema of world files (point your editor's YAML plugin at it).

    The schema itself is JSON in both formats; with -o, --format json reports what was written.

    \b
    Example:
      smartloc world schema -o world.schema.json
    """
    import json

    from smartloc.errors import OutputFileError
    from smartloc.sim.world import world_schema

    text = json.dumps(world_schema(), indent=2, sort_keys=True) + "\n"
    if output is None:
        click.echo(text, nl=False)
        return
    try:
        output.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise OutputFileError(f"{output}: cannot write the schema: {exc.strerror}") from exc
    if fmt == "json":
        emit_json({"file": str(output), "bytes": len(text.encode("utf-8"))})
    else:
        out_console().print(f"wrote {output}", markup=False)
