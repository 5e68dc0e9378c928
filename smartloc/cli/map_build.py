"""``smartloc map build``: a HIMM map from a laser log, with scan registration."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click
import numpy as np

from smartloc.cli._common import emit_json, err_console, format_option, out_console
from smartloc.errors import OutputFileError, UserError

__all__ = ["build"]

_OUTPUTS = (
    "map.yaml",
    "map.pgm",
    "map.png",
    "trajectory.tum",
    "registration.jsonl",
    "summary.json",
)


def _line_detectors() -> tuple[Any, Any]:
    """The Hough gate's line detector for scans and for expected range images."""
    from smartloc.io.records import LaserScan
    from smartloc_hough_gate.hough import detect_lines

    def scan_lines(scan: LaserScan) -> Any:
        return detect_lines(scan).lines

    def simulated(ranges: np.ndarray, angles: np.ndarray, max_range: float) -> Any:
        step = float(np.mean(np.diff(angles))) if len(angles) > 1 else 0.0
        fake = LaserScan(
            timestamp=0.0,
            ranges=ranges,
            angle_min=float(angles[0]),
            angle_increment=step,
            max_range=max_range,
        )
        return detect_lines(fake).lines

    return scan_lines, simulated


@click.command()
@click.argument("log_file", type=click.Path(path_type=Path))
@click.option(
    "--himm",
    type=click.Choice(["original", "modified"]),
    default="modified",
    show_default=True,
    help="HIMM variant: original (clamped, growth-rate operator) or modified (unbounded).",
)
@click.option("--no-register", is_flag=True, help="Place scans at their odometry poses.")
@click.option(
    "--poses",
    "poses_file",
    type=click.Path(path_type=Path),
    default=None,
    help="Place scans at these known poses (TUM trajectory matched by timestamp) instead of "
    "registering them, e.g. the GMapping poses; implies --no-register.",
)
@click.option(
    "--features/--no-features",
    default=False,
    show_default=True,
    help="Add Hough feature matching (ASF) on polygonal scans, as the mapping net decides; "
    "off by default: on the Intel log it made registration worse (docs/mapping.md).",
)
@click.option(
    "--resolution",
    type=click.FloatRange(min=0.0, min_open=True),
    default=0.05,
    show_default=True,
    help="Cell size, metres.",
)
@click.option(
    "--start-scan",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Skip the first N scans (map a later part of the log).",
)
@click.option(
    "--max-scans",
    type=click.IntRange(min=1),
    default=None,
    help="Use at most K scans (from --start-scan on).",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(path_type=Path),
    default=Path("runs/map"),
    show_default=True,
    help="Output folder.",
)
@click.option("--force", is_flag=True, help="Overwrite the outputs if they exist.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@format_option
def build(
    log_file: Path,
    himm: str,
    no_register: bool,
    poses_file: Path | None,
    features: bool,
    resolution: float,
    start_scan: int,
    max_scans: int | None,
    out_dir: Path,
    force: bool,
    quiet: bool,
    fmt: str,
) -> None:
    """Build a map from LOG_FILE (CARMEN, CMU, ROS bag): registration, mapping net, HIMM grid.

    Writes map.yaml + map.pgm (ROS map_server), map.png (with the trajectory),
    trajectory.tum (registered poses), registration.jsonl (one line per scan) and
    summary.json into --out.

    \b
    Examples:
      smartloc map build ../shared/data/laser/intel-910-raw.clf.gz --out runs/intel-map
      smartloc map build ../shared/data/laser/intel-910-raw.clf.gz \\
          --poses ../shared/data/laser/intel-910-gmapping.tum.gz --out runs/intel-gmapping
      smartloc map build ../shared/data/laser/cmu-wean/robotdata1.log.gz \\
          --start-scan 225 --out runs/wean-later
    """
    from rich.progress import Progress

    from smartloc.io.robot_log import read_log
    from smartloc.io.tum import write_tum
    from smartloc.mapping import MapBuilder, MapBuilderOptions
    from smartloc.maps.himm import HimmOptions
    from smartloc.maps.image_map import render_grid, write_image
    from smartloc.maps.ros_map import write_ros_map

    if out_dir.exists() and not out_dir.is_dir():
        raise OutputFileError(f"{out_dir} is a file; --out names the folder to write into")
    existing = [name for name in _OUTPUTS if (out_dir / name).exists()]
    if existing and not force:
        raise OutputFileError(
            f"{out_dir} already holds {', '.join(existing)}; pass --force to overwrite"
        )
    log = read_log(log_file)  # before the folder is made: a bad log leaves nothing behind
    if not log.scans:
        raise UserError(
            f"{log_file}: the log has no laser scans, nothing to map (hint: map build needs"
            " laser lines, e.g. FLASER or ROBOTLASER1 in CARMEN; `smartloc log info` lists"
            " what the log holds)"
        )
    if start_scan >= len(log.scans):
        raise UserError(
            f"{log_file}: --start-scan {start_scan} skips every scan (the log has "
            f"{len(log.scans)}); give a smaller --start-scan"
        )
    out_dir.mkdir(parents=True, exist_ok=True)
    end = None if max_scans is None else start_scan + max_scans
    scans = log.scans[start_scan:end]
    if poses_file is not None:
        scans = _at_known_poses(scans, poses_file)
    options = MapBuilderOptions(
        himm=HimmOptions(method=himm, resolution=resolution),
        register_scans=not no_register and poses_file is None,
    )
    scan_lines, simulated = _line_detectors()
    builder = MapBuilder(
        options, line_detector=scan_lines, simulated_lines=simulated if features else None
    )
    err = err_console()
    # on standard error, and only on a terminal: a disabled bar still left a blank line on stdout
    show = fmt == "text" and not quiet and err.is_terminal
    with Progress(console=err, disable=not show, transient=True) as progress:
        task = progress.add_task("registering scans", total=len(scans))
        for scan in scans:
            builder.add(scan)
            progress.advance(task)
    grid = builder.grid.to_occupancy_grid()
    write_ros_map(grid, out_dir / "map.yaml", overwrite=True)
    t, poses = builder.trajectory()
    write_image(out_dir / "map.png", render_grid(grid, [(poses, (220, 30, 30))], line_width=1))
    write_tum(out_dir / "trajectory.tum", t, poses, comment=f"registered poses of {log_file.name}")
    with (out_dir / "registration.jsonl").open("w", encoding="utf-8") as fh:
        for outcome in builder.outcomes:
            fh.write(json.dumps(outcome.to_dict()) + "\n")
    summary = {
        "log": str(log_file),
        "out": str(out_dir),
        "start_scan": start_scan,
        **builder.summary(),
        **_grid_info(grid),
        "log_issues": log.issues.to_dict(),
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    if fmt == "json":
        emit_json(summary)
        return
    out_console().print(
        f"{summary['scans']} scans: {summary['accepted']} accepted, {summary['discarded']}"
        f" discarded; {summary['polygonal_scans']} polygonal, feature matching on"
        f" {summary['feature_matching_scans']};"
        f" map {grid.width}x{grid.height} cells at {grid.resolution} m -> {out_dir}/"
    )
    for reason, count in log.issues.skipped.items():
        err_console().print(
            f"warning: {log_file}: skipped {count} malformed line{'s' if count != 1 else ''}"
            f" ({reason}, first at line {log.issues.first_line[reason]}); see"
            f" `smartloc log info --strict {log_file}`",
            markup=False,
        )


def _at_known_poses(scans: Any, poses_file: Path) -> Any:
    """The scans with their odometry replaced by the known pose of the same timestamp."""
    import dataclasses

    from smartloc.errors import InputFileError
    from smartloc.io.tum import read_tum
    from smartloc.se2 import Pose2D

    trajectory = read_tum(poses_file)
    index = trajectory.index_of([s.timestamp for s in scans])
    missing = int((index < 0).sum())
    if missing:
        first = next(s.timestamp for s, i in zip(scans, index, strict=True) if i < 0)
        raise InputFileError.single(
            f"{missing} of {len(scans)} scans have no pose within 1 ms (first at t={first})",
            file=str(poses_file),
            hint="the poses must be the same run as the log, stamped like its scans",
        )
    return [
        dataclasses.replace(s, odometry=Pose2D(*(float(v) for v in trajectory.poses[i])))
        for s, i in zip(scans, index, strict=True)
    ]


def _grid_info(grid: Any) -> dict[str, Any]:
    counts = grid.counts()
    return {"map_cells": {"width": grid.width, "height": grid.height, **counts}}
