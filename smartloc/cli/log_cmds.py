"""``smartloc log ...``: inspect robot laser logs (CARMEN, CMU)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from rich.table import Table

from smartloc.cli._common import emit_json, format_option, out_console

__all__ = ["log"]


@click.group()
def log() -> None:
    """Inspect robot laser logs (CARMEN, CMU Wean; plain or gzip).

    \b
    Example:
      smartloc log info ../shared/data/laser/intel-910-raw.clf.gz
    """


@log.command()
@click.argument("log_file", type=click.Path(path_type=Path))
@click.option("--strict", is_flag=True, help="Stop at the first malformed line (file:line).")
@format_option
def info(log_file: Path, strict: bool, fmt: str) -> None:
    """Summarise LOG_FILE: messages by type, laser geometry, duration, path, skipped lines.

    \b
    Example:
      smartloc log info ../shared/data/laser/cmu-wean/robotdata1.log.gz --format json
    """
    from smartloc.io.robot_log import read_log, summarize_log

    summary = summarize_log(read_log(log_file, strict=strict))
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
    table.add_row("duration", f"{s['duration_s']:.1f} s")
    table.add_row("odometry path", f"{s['odometry_path_length_m']:.1f} m")
    if s["truth_path_length_m"] is not None:
        table.add_row("true path", f"{s['truth_path_length_m']:.1f} m")
    for reason, n in s["skipped_lines"].items():
        first = s["first_line"].get(reason)
        table.add_row("skipped", f"{n} lines: {reason} (first at line {first})")
    for reason, n in s["repaired_readings"].items():
        table.add_row("invalid readings", f"{n}: {reason}")
    console.print(table)


@log.command("odometry")
@click.argument("log_file", type=click.Path(path_type=Path))
@click.option(
    "-o", "--output", type=click.Path(path_type=Path), required=True, help="TUM file to write."
)
@click.option("--force", is_flag=True, help="Overwrite OUTPUT if it exists.")
def odometry(log_file: Path, output: Path, force: bool) -> None:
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
    data = read_log(log_file)
    scans = [s for s in data.scans if s.odometry is not None]
    if not scans:
        raise UserError(f"{log_file}: no scan carries an odometry pose")
    write_tum(
        output,
        [s.timestamp for s in scans],
        [s.odometry for s in scans if s.odometry is not None],
        comment=f"odometry of the scans of {log_file.name}",
    )
    out_console().print(f"wrote {len(scans)} poses to {output}")
