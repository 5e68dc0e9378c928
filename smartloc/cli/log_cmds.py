"""``smartloc log ...``: inspect robot laser logs (CARMEN, CMU, ROS bags) and convert them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from rich.table import Table

from smartloc.cli._common import emit_json, format_option, out_console

__all__ = ["log"]


@click.group()
def log() -> None:
    """Inspect robot laser logs (CARMEN, CMU Wean; plain or gzip; ROS 1 and ROS 2 bags).

    \b
    Example:
      smartloc log info ../shared/data/laser/intel-910-raw.clf.gz
      smartloc log to-rosbag ../shared/data/laser/intel-910-raw.clf.gz intel.bag --ros 1
    """


def _topic_options(fn: Any) -> Any:
    fn = click.option(
        "--odom-topic", help="ROS bags: the nav_msgs/Odometry topic (default: the only one)."
    )(fn)
    return click.option(
        "--scan-topic", help="ROS bags: the sensor_msgs/LaserScan topic (default: the only one)."
    )(fn)


@log.command()
@click.argument("log_file", type=click.Path(path_type=Path))
@click.option("--strict", is_flag=True, help="Stop at the first malformed line (file:line).")
@_topic_options
@format_option
def info(
    log_file: Path, strict: bool, scan_topic: str | None, odom_topic: str | None, fmt: str
) -> None:
    """Summarise LOG_FILE: messages by type, laser geometry, duration, path, skipped lines.

    \b
    Example:
      smartloc log info ../shared/data/laser/cmu-wean/robotdata1.log.gz --format json
    """
    from smartloc.io.robot_log import read_log, summarize_log

    data = read_log(log_file, strict=strict, scan_topic=scan_topic, odom_topic=odom_topic)
    summary = summarize_log(data)
    if fmt == "json":
        emit_json(summary)
        return
    _print_summary(summary)


def _print_summary(s: dict[str, Any]) -> None:
    console = out_console()
    table = Table(title=f"{s['file']} ({s['format']})", show_header=False)
    table.add_column("what", style="bold")
    table.add_column("value")
    for kind, n in s["messages"].items():
        table.add_row(f"{kind} lines", str(n))
    laser = s["laser"]
    if laser:
        beams = ", ".join(f"{n} beams x {k}" for n, k in laser["beams"].items())
        table.add_row("laser scans", f"{laser['scans']} ({beams})")
        table.add_row(
            "laser geometry",
            f"first beam {laser['angle_min_deg']:.1f}°, resolution "
            f"{laser['angular_resolution_deg']:.3f}°, field of view "
            f"{laser['field_of_view_deg']:.1f}°",
        )
        table.add_row(
            "max range",
            f"{laser['max_range_m']:.2f} m ({laser['no_return_readings']} no-return readings)",
        )
        if laser["scan_rate_hz"]:
            table.add_row("scan rate", f"{laser['scan_rate_hz']:.2f} Hz")
        mount = laser["mounting"]
        table.add_row(
            "laser mounting",
            f"x {mount['x_m']:.3f} m, y {mount['y_m']:.3f} m, {mount['theta_deg']:.1f}°"
            f" ({mount['source']})",
        )
        implied = mount.get("laser_poses_imply")
        if implied:
            table.add_row(
                "check the mounting",
                f"the FLASER laser poses sit x {implied['x_m']:.3f} m, y {implied['y_m']:.3f} m,"
                f" heading {implied['theta_deg']:.1f}° from the odometry, but the mounting"
                " above is used (smartloc reads it from PARAM robot_frontlaser_offset: add"
                f" `PARAM robot_frontlaser_offset {implied['x_m']:.3f}` to the log if the"
                " laser really sits there)",
            )
    table.add_row("duration", f"{s['duration_s']:.1f} s")
    table.add_row("odometry path", f"{s['odometry_path_length_m']:.1f} m")
    if s["truth_path_length_m"] is not None:
        table.add_row("true path", f"{s['truth_path_length_m']:.1f} m")
    for reason, n in s["skipped_lines"].items():
        first = s["first_line"].get(reason)
        table.add_row(
            "skipped", f"{n} line{'' if n == 1 else 's'}: {reason} (first at line {first})"
        )
    for reason, n in s["repaired_readings"].items():
        table.add_row("invalid readings", f"{n}: {reason}")
    console.print(table)


@log.command("odometry")
@click.argument("log_file", type=click.Path(path_type=Path))
@click.option(
    "-o", "--output", type=click.Path(path_type=Path), required=True, help="TUM file to write."
)
@click.option("--force", is_flag=True, help="Overwrite OUTPUT if it exists.")
@_topic_options
@format_option
def odometry(
    log_file: Path,
    output: Path,
    force: bool,
    scan_topic: str | None,
    odom_topic: str | None,
    fmt: str,
) -> None:
    """Write the odometry pose of every scan of LOG_FILE as a TUM trajectory.

    Useful to evaluate raw odometry with ``smartloc eval``.

    \b
    Example:
      smartloc log odometry ../shared/data/laser/intel-910-raw.clf.gz -o odometry.tum
    """
    from smartloc.errors import UserError
    from smartloc.io.robot_log import read_log
    from smartloc.io.tum import write_tum

    if output.exists() and not force:
        raise UserError(f"{output} exists; pass --force to overwrite it")
    data = read_log(log_file, scan_topic=scan_topic, odom_topic=odom_topic)
    scans = [s for s in data.scans if s.odometry is not None]
    if not scans:
        raise UserError(f"{log_file}: no scan carries an odometry pose")
    write_tum(
        output,
        [s.timestamp for s in scans],
        [s.odometry for s in scans if s.odometry is not None],
        comment=f"odometry of the scans of {log_file.name}",
    )
    if fmt == "json":
        emit_json({"file": str(output), "poses": len(scans), "log": str(log_file)})
    else:
        out_console().print(f"wrote {len(scans)} poses to {output}")


@log.command("to-rosbag")
@click.argument("log_file", type=click.Path(path_type=Path))
@click.argument("bag", type=click.Path(path_type=Path))
@click.option(
    "--ros",
    "version",
    type=click.Choice(["1", "2"]),
    default="2",
    show_default=True,
    help="1: a ROS 1 .bag file (Noetic types); 2: a ROS 2 bag directory (sqlite3, Humble).",
)
@click.option("--scan-topic", default="/scan", show_default=True, help="Topic of the scans.")
@click.option("--odom-topic", default="/odom", show_default=True, help="Topic of the odometry.")
@format_option
def to_rosbag(
    log_file: Path, bag: Path, version: str, scan_topic: str, odom_topic: str, fmt: str
) -> None:
    """Write the scans and odometry of LOG_FILE as a ROS bag (for rviz, ros2 bag, evo, ...).

    Scans become sensor_msgs/LaserScan, odometry nav_msgs/Odometry, and the laser mounting one
    /tf_static transform base_link -> laser. BAG must not exist (nothing is overwritten).

    \b
    Example:
      smartloc log to-rosbag ../shared/data/laser/cmu-wean/robotdata1.log.gz wean1 --ros 2
    """
    from smartloc.io.robot_log import read_log
    from smartloc.io.rosbag import write_rosbag

    data = read_log(log_file)
    written = write_rosbag(
        data, bag, version=int(version), scan_topic=scan_topic, odom_topic=odom_topic
    )
    result = {
        "bag": str(written),
        "ros": int(version),
        "scans": len(data.scans),
        "odometry": len(data.odometry) or sum(s.odometry is not None for s in data.scans),
    }
    if fmt == "json":
        emit_json(result)
        return
    out_console().print(
        f"wrote {result['scans']} scans and {result['odometry']} odometry messages to {written}"
    )
