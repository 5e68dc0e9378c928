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
