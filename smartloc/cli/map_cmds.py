"""``smartloc map ...``: inspect and convert occupancy maps, build a reference map from a log."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click

from smartloc.cli._common import LazyGroup, emit_json, format_option, out_console
from smartloc.errors import OutputFileError, UserError

__all__ = ["MAP_COMMANDS", "map_group"]

#: Subcommands of ``smartloc map``: name -> "module:attribute".
MAP_COMMANDS: dict[str, str] = {
    "info": "smartloc.cli.map_cmds:info",
    "convert": "smartloc.cli.map_cmds:convert",
    "from-log": "smartloc.cli.map_cmds:from_log",
    "build": "smartloc.cli.map_build:build",
    "overlay": "smartloc.cli.map_overlay:overlay",
}

_RESOLUTION = click.option(
    "--resolution",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="Metres per pixel of a plain image map (YAML and wean.dat files say it themselves).",
)


@click.group("map", cls=LazyGroup, lazy_commands=MAP_COMMANDS)
def map_group() -> None:
    """Occupancy maps: ROS map YAML + PGM/PNG, CMU wean.dat, plain images.

    \b
    Examples:
      smartloc map info ../shared/data/laser/cmu-wean/wean.dat.gz
      smartloc map convert ../shared/data/maps/basement_hallways_5cm.png basement.yaml \\
          --resolution 0.05
      smartloc map from-log ../shared/data/laser/intel-910-raw.clf.gz \\
          --poses ../shared/data/laser/intel-910-gmapping.tum.gz --out intel-map
    """


@click.command("info")
@click.argument("map_path", metavar="MAP", type=click.Path(path_type=Path))
@_RESOLUTION
@format_option
def info(map_path: Path, resolution: float | None, fmt: str) -> None:
    """Size, resolution, origin and cell counts of MAP.

    \b
    Example:
      smartloc map info ../shared/data/maps/basement_hallways_5cm.png --resolution 0.05
      smartloc map info office.yaml --format json
    """
    from smartloc.maps.formats import load_map, map_format

    grid = load_map(map_path, resolution=resolution)
    data: dict[str, Any] = {"map": str(map_path), "format": map_format(map_path)}
    data.update(grid.describe())
    if fmt == "json":
        emit_json(data)
        return
    from rich.table import Table

    table = Table(title=f"{map_path} ({data['format']})", show_header=False)
    table.add_column("key")
    table.add_column("value", justify="right")
    table.add_row("cells", f"{grid.width} x {grid.height}")
    table.add_row("resolution", f"{grid.resolution:g} m")
    table.add_row("size", f"{data['width_m']:.2f} m x {data['height_m']:.2f} m")
    o = grid.origin
    table.add_row("origin", f"x {o.x:g} m, y {o.y:g} m, yaw {o.theta:g} rad")
    table.add_row(
        "thresholds", f"free <= {grid.free_thresh:g}, occupied >= {grid.occupied_thresh:g}"
    )
    for key, n in data["cells"].items():
        table.add_row(f"{key} cells", f"{n} ({100.0 * n / (grid.width * grid.height):.1f} %)")
    out_console().print(table)


@click.command("convert")
@click.argument("source", metavar="IN", type=click.Path(path_type=Path))
@click.argument("target", metavar="OUT", type=click.Path(path_type=Path))
@_RESOLUTION
@click.option(
    "--mode",
    type=click.Choice(["trinary", "scale", "raw"]),
    default="trinary",
    show_default=True,
    help="How cells are written as pixels.",
)
@click.option("--force", is_flag=True, help="Overwrite OUT and its image if they exist.")
@format_option
def convert(
    source: Path, target: Path, resolution: float | None, mode: str, force: bool, fmt: str
) -> None:
    """Convert IN (ROS YAML, image or wean.dat) to OUT, a ROS map YAML with a PGM beside it.

    \b
    Example:
      smartloc map convert ../shared/data/laser/cmu-wean/wean.dat.gz wean.yaml
      smartloc map convert ../shared/data/maps/basement_fixed.png basement.yaml \\
          --resolution 0.05 --mode scale
    """
    from smartloc.maps.formats import load_map
    from smartloc.maps.ros_map import write_ros_map

    if target.suffix.lower() not in (".yaml", ".yml"):
        raise UserError(f"{target}: OUT must be a .yaml file (a PGM image is written beside it)")
    grid = load_map(source, resolution=resolution)
    ypath, ipath = write_ros_map(grid, target, mode=mode, overwrite=force)  # type: ignore[arg-type]
    if fmt == "json":
        emit_json({"yaml": str(ypath), "image": str(ipath), **grid.describe()})
    else:
        out_console().print(f"wrote {ypath} and {ipath} ({grid.width} x {grid.height} cells)")


@click.command("from-log")
@click.argument("log_path", metavar="LOG", type=click.Path(path_type=Path))
@click.option(
    "--poses",
    "poses_path",
    required=True,
    type=click.Path(path_type=Path),
    help="Known robot poses (TUM trajectory), matched to the scans by timestamp.",
)
@click.option(
    "--out", "out_dir", required=True, type=click.Path(path_type=Path), help="Output folder."
)
@click.option("--resolution", type=float, default=0.05, show_default=True, help="m/cell.")
@click.option("--max-usable-range", type=float, default=30.0, show_default=True, help="Metres.")
@click.option("--tolerance", type=float, default=1e-3, show_default=True, help="Stamp match, s.")
@click.option(
    "--image",
    "image_path",
    type=click.Path(path_type=Path),
    default=None,
    help="Also save a PNG picture with the reference poses (blue) and the log's own odometry "
    "aligned at the first scan (red).",
)
@click.option("--force", is_flag=True, help="Overwrite existing output files.")
@format_option
def from_log(
    log_path: Path,
    poses_path: Path,
    out_dir: Path,
    resolution: float,
    max_usable_range: float,
    tolerance: float,
    image_path: Path | None,
    force: bool,
    fmt: str,
) -> None:
    """Build an occupancy map from LOG's scans placed at known poses (hit/miss counts).

    Writes OUT/map.yaml and OUT/map.pgm, then replays the scans against the map twice: at the
    known poses and at the log's own odometry (aligned at the first scan), and reports how
    many beam endpoints land on walls (within 10 cm) and how far the odometry drifts.

    \b
    Example:
      smartloc map from-log ../shared/data/laser/intel-910-raw.clf.gz \\
          --poses ../shared/data/laser/intel-910-gmapping.tum.gz --out intel-map \\
          --image docs/images/intel_reference_map.png
    """
    import numpy as np
    from pydantic import ValidationError

    from smartloc.io.robot_log import read_log
    from smartloc.io.tum import read_tum
    from smartloc.maps.from_scans import (
        ScanMapOptions,
        align_to_first,
        endpoint_agreement,
        grid_from_scans,
    )
    from smartloc.maps.image_map import render_grid, write_image
    from smartloc.maps.ros_map import write_ros_map

    try:
        options = ScanMapOptions(resolution=resolution, max_usable_range=max_usable_range)
    except ValidationError as exc:
        first = exc.errors()[0]
        raise UserError(f"--{str(first['loc'][0]).replace('_', '-')}: {first['msg']}") from None
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputFileError(f"{out_dir} exists and is not a folder")
    planned = [out_dir / "map.yaml", out_dir / "map.pgm", *([image_path] if image_path else [])]
    for existing in planned:
        if existing.exists() and not force:
            raise OutputFileError(f"{existing} exists; pass --force to replace it")
    log = read_log(log_path)
    trajectory = read_tum(poses_path)
    idx = trajectory.index_of([s.timestamp for s in log.scans], tolerance=tolerance)
    keep = np.flatnonzero(idx >= 0)
    if keep.size == 0:
        raise UserError(
            f"no scan of {log_path} has a pose in {poses_path} within {tolerance:g} s; "
            "are they the same run? (raise --tolerance)"
        )
    scans = [log.scans[int(k)] for k in keep]
    poses = trajectory.poses[idx[keep]]
    try:
        grid = grid_from_scans(scans, poses, options)
    except ValueError as exc:
        raise UserError(f"{log_path}: {exc}") from None
    out_dir.mkdir(parents=True, exist_ok=True)
    ypath, ipath = write_ros_map(grid, out_dir / "map.yaml", overwrite=force)

    agree_ref = endpoint_agreement(grid, scans, poses)
    report: dict[str, Any] = {
        "yaml": str(ypath),
        "image": str(ipath),
        "scans_used": len(scans),
        "scans_without_pose": int(len(log.scans) - len(scans)),
        "map": grid.describe(),
        "endpoint_agreement_known_poses": round(float(np.nanmean(agree_ref)), 4),
    }
    odo = [s.odometry for s in scans]
    paths: list[tuple[Any, tuple[int, int, int]]] = []
    if all(o is not None for o in odo):
        odom = align_to_first(np.array(odo, dtype=np.float64), poses)
        agree_odo = endpoint_agreement(grid, scans, odom)
        err = np.hypot(odom[:, 0] - poses[:, 0], odom[:, 1] - poses[:, 1])
        dth = np.abs((odom[:, 2] - poses[:, 2] + math.pi) % (2 * math.pi) - math.pi)
        report["odometry_replay"] = {
            "endpoint_agreement": round(float(np.nanmean(agree_odo)), 4),
            "endpoint_agreement_first_10_scans": round(float(np.nanmean(agree_odo[:10])), 4),
            "endpoint_agreement_last_100_scans": round(float(np.nanmean(agree_odo[-100:])), 4),
            "position_error_final_m": round(float(err[-1]), 3),
            "position_error_max_m": round(float(err.max()), 3),
            "heading_error_final_deg": round(math.degrees(float(dth[-1])), 2),
            "heading_error_max_deg": round(math.degrees(float(dth.max())), 2),
        }
        paths.append((odom, (220, 30, 30)))
    paths.append((poses, (30, 80, 220)))
    if image_path is not None:
        write_image(image_path, render_grid(grid, paths))
        report["picture"] = str(image_path)
    if fmt == "json":
        emit_json(report)
        return
    console = out_console()
    console.print(
        f"wrote {ypath} and {ipath}: {grid.width} x {grid.height} cells of "
        f"{grid.resolution:g} m from {len(scans)} scans"
    )
    agree = report["endpoint_agreement_known_poses"]
    console.print(f"scan endpoints on walls at the known poses: {agree:.1%}")
    if "odometry_replay" in report:
        r = report["odometry_replay"]
        console.print(
            f"replayed with the log's odometry: {r['endpoint_agreement']:.1%} on walls "
            f"(first 10 scans {r['endpoint_agreement_first_10_scans']:.1%}, last 100 "
            f"{r['endpoint_agreement_last_100_scans']:.1%}); drift at the end "
            f"{r['position_error_final_m']:.2f} m / {r['heading_error_final_deg']:.1f}°, "
            f"worst {r['position_error_max_m']:.2f} m / {r['heading_error_max_deg']:.1f}°"
        )
    if image_path is not None:
        console.print(f"picture: {image_path}")
